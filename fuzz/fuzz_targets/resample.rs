//! Load + resample + write on arbitrary bytes: must end in Ok or Err, never a panic, an
//! abort, unbounded memory or a hang.
#![no_main]

use gltf_resample::methods::{by_name, Ends};
use gltf_resample::{
    resample_asset_into, Asset, Durability, Options, Rule, Steps, TargetPath, Tolerance,
};
use libfuzzer_sys::fuzz_target;
use std::path::Path as FsPath;

fuzz_target!(|data: &[u8]| {
    // A folder with no files in it: external URIs resolve to nothing.
    let Ok(asset) = Asset::from_bytes(FsPath::new("/nonexistent-fuzz-dir/in.gltf"), data) else {
        return;
    };
    let selector = data.first().copied().unwrap_or(0);
    // The second byte: no tolerance, one per path, or world-space (with keys anywhere).
    let compact = data.get(1).copied().unwrap_or(0) % 3;
    let method = ["source", "cm", "bp", "monotone"][(selector & 3) as usize];
    let options = Options {
        method: by_name(method).unwrap(),
        rule: if selector & 4 == 0 { Rule::Du(0.25) } else { Rule::Fps(30.0) },
        paths: TargetPath::ALL.to_vec(),
        ends: Ends::Auto,
        steps: if selector & 8 == 0 { Steps::Keep } else { Steps::Bake },
        skip_invalid: selector & 32 != 0,
        measure: selector & 64 == 0,
        durability: Durability::Synced,
        tolerance: match compact {
            0 => None,
            1 => Some(Tolerance::default()),
            _ => Some(Tolerance {
                world: Some(0.01),
                ..Tolerance::default()
            }),
        },
        keep_keys: false,
        keys_anywhere: compact == 2,
        quantize: selector & 128 != 0,
        channel_tolerances: Default::default(),
    };
    // Streamed into sinks, not held: an input may ask for an output of gigabytes within
    // the tool's bounds on samples, which the CLI streams to disk in a few batches.
    let (mut main, mut bin) = (std::io::sink(), std::io::sink());
    let (out, bin) = if selector & 16 == 0 {
        ("out.glb", None)
    } else {
        ("out.gltf", Some(&mut bin as &mut dyn std::io::Write))
    };
    let _ = resample_asset_into(&asset, FsPath::new(out), &options, &mut main, bin);
});
