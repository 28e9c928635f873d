//! Writes the bytes of SRC to DST as `gltf-resample resample` writes an output, and nothing
//! else: with the same writer ([`gltf_resample::internals::Staged`]: a temporary file next to
//! DST, its data synced in the background as it grows, `fsync`, renamed over DST), 4 MiB at
//! a time from SRC mapped, not read, so that the only copy of the bytes is the writer's own,
//! as in a run (whose bytes are computed in memory). What it takes is the least a run that
//! leaves those bytes durably on disk pays on a machine (`bench/compare.sh`'s `floor`).
//!
//!   cargo run --release --example write_floor -- SRC DST

use std::io::Write;
use std::path::Path;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [src, dst] = args.as_slice() else {
        anyhow::bail!("usage: write_floor SRC DST");
    };
    let dst = Path::new(dst);
    let input = std::fs::File::open(src)?;
    // SAFETY: read-only and private; nothing else writes SRC while this runs (compare.sh
    // hands it the last run's output).
    let source = unsafe { memmap2::MmapOptions::new().populate().map(&input)? };
    let mut staged = gltf_resample::internals::Staged::default();
    let mut output = staged.create(dst)?;
    for piece in source.chunks(4 << 20) {
        output.write_all(piece)?;
    }
    staged.finish(dst, output)?;
    staged.commit()?;
    Ok(())
}
