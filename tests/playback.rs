//! Faithful baking, checked by a real player: three.js (GLTFLoader + AnimationMixer) plays
//! the original and the `--method source` output of every bundled asset at hundreds of
//! times per clip, and the two differ by no more than the report's `baking_error` (plus
//! float noise) for every animated node and path.

mod common;

use std::path::Path;
use std::process::Output;

use common::*;

fn playback(original: &Path, output: &Path, report: &Path) -> Output {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/interop/playback.mjs");
    assert!(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/interop/node_modules/three")
            .is_dir(),
        "three.js is not installed: run `bash tools/setup.sh` (see README)"
    );
    std::process::Command::new("node")
        .arg(script)
        .args([original, output, report])
        .arg("300")
        .output()
        .expect("node runs")
}

fn assert_plays_within_baking_error(input: &Path, output: &Path, extra: &[&str]) {
    let mut args = vec!["--method", "source", "--paths", "all", "-q"];
    args.extend_from_slice(extra);
    resample_reported(input, output, &args);
    validate(&[output]);
    let report = std::path::PathBuf::from(format!("{}.report.json", output.display()));
    let o = playback(input, output, &report);
    assert!(
        o.status.success(),
        "{} {extra:?}: three.js playback differs beyond the reported baking error:\n{}{}",
        input.display(),
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
}

#[test]
fn every_asset_plays_in_three_js_like_the_original_within_the_baking_error() {
    let dir = out_dir("playback");
    for asset in [
        "Fox.glb",
        "BoxAnimated.gltf",
        "AnimatedTriangle.gltf",
        "SimpleSkin.gltf",
        "MorphStressTest.gltf",
        "animations.gltf",
        "multiple_morph_target_meshes.gltf",
        "linear_jitter.glb",
        "cubic_jitter.glb",
        "fox_quantized.glb",
        "animations_external.gltf",
    ] {
        let stem = asset.split('.').next().unwrap();
        assert_plays_within_baking_error(
            &testdata(asset),
            &dir.join(format!("{stem}-du.glb")),
            &["--du", "0.25"],
        );
        assert_plays_within_baking_error(
            &testdata(asset),
            &dir.join(format!("{stem}-fps.glb")),
            &["--fps", "24"],
        );
    }
    // STEP baked with its jumps: three.js's discrete playback of the original and linear
    // playback of the output agree at every time.
    assert_plays_within_baking_error(
        &testdata("step.glb"),
        &dir.join("step.glb"),
        &["--steps", "bake"],
    );
}

#[test]
fn compact_and_quantized_bakes_play_in_three_js_within_their_tolerance() {
    // `--tolerance` keys, rotations as normalized 16-bit integers: three.js decodes them
    // and plays the output within the reported baking error, which the tolerance bounds.
    let dir = out_dir("playback_compact");
    for asset in ["Fox.glb", "cubic_jitter.glb", "linear_jitter.glb"] {
        let stem = asset.split('.').next().unwrap();
        let output = dir.join(format!("{stem}-compact.glb"));
        assert_plays_within_baking_error(&testdata(asset), &output, &["--tolerance", "--quantize"]);
        let report = report(&std::path::PathBuf::from(format!(
            "{}.report.json",
            output.display()
        )));
        for c in report["channels"].as_array().unwrap() {
            let (e, t) = (
                c["baking_error"]["max"].as_f64().unwrap(),
                c["tolerance"].as_f64().unwrap(),
            );
            assert!(e <= t, "{asset}: {c}");
        }
        assert_eq!(report["options"]["quantize"], true);
    }
}

#[test]
fn the_playback_check_fails_when_the_output_moves_differently() {
    // cm deviates from the LINEAR source by its deviation_from_source, which the baking
    // error does not cover: the check must notice.
    let dir = out_dir("playback_negative");
    let output = dir.join("fox-cm.glb");
    resample_reported(
        &testdata("Fox.glb"),
        &output,
        &["--method", "cm", "--paths", "all", "-q"],
    );
    let report = std::path::PathBuf::from(format!("{}.report.json", output.display()));
    let o = playback(&testdata("Fox.glb"), &output, &report);
    assert!(
        !o.status.success(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("\"ok\": false"));
}
