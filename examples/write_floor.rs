//! Writes the bytes of SRC to DST as `gltf-resample resample` writes an output, and nothing
//! else: with the same writer ([`gltf_resample::atomic::Staged`]: a temporary file next to
//! DST, its data synced in the background as it grows, `fsync`, renamed over DST), from
//! SRC read 4 MiB at a time. What it takes is the least a run that leaves those bytes
//! durably on disk pays on this machine (`bench/compare.sh`'s `floor`), plus one copy of
//! them from the page cache.
//!
//!   cargo run --release --example write_floor -- SRC DST

use std::io::{Read, Write};
use std::path::Path;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [src, dst] = args.as_slice() else {
        anyhow::bail!("usage: write_floor SRC DST");
    };
    let dst = Path::new(dst);
    let mut input = std::fs::File::open(src)?;
    let mut staged = gltf_resample::atomic::Staged::default();
    let mut output = staged.create(dst)?;
    let mut piece = vec![0u8; 4 << 20];
    loop {
        let n = input.read(&mut piece)?;
        if n == 0 {
            break;
        }
        output.write_all(&piece[..n])?;
    }
    staged.finish(dst, output)?;
    staged.commit()?;
    Ok(())
}
