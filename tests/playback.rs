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
        "fox_meshopt.glb",
        "animations_meshopt.gltf",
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
    // BoxAnimated turns half a turn between two keys whose dot is -4.5e-11: rounded to
    // 16 bits without care, the dot became 0 and slerp went the other way round (180° off).
    for asset in [
        "Fox.glb",
        "cubic_jitter.glb",
        "linear_jitter.glb",
        "MorphStressTest.gltf",
        "BoxAnimated.gltf",
    ] {
        let stem = asset.split('.').next().unwrap();
        let output = dir.join(format!("{stem}-compact.glb"));
        assert_plays_within_baking_error(&testdata(asset), &output, &["--tolerance", "--quantize"]);
        let report = report(&std::path::PathBuf::from(format!(
            "{}.report.json",
            output.display()
        )));
        assert_within_tolerances(&report, asset);
        assert_eq!(report["options"]["quantize"], true);
        // Rotations and morph weights (in [-1, 1] here) went to 16 bits.
        let doc = json_of(&output);
        for a in doc["animations"][0]["samplers"].as_array().unwrap() {
            let accessor = &doc["accessors"][a["output"].as_u64().unwrap() as usize];
            let quantized = accessor["componentType"] == 5122 && accessor["normalized"] == true;
            let rotation_or_weights =
                matches!(accessor["type"].as_str(), Some("VEC4") | Some("SCALAR"));
            assert_eq!(quantized, rotation_or_weights, "{asset}: {accessor}");
        }
    }
}

/// A file's JSON, from a `.glb` or a `.gltf`.
fn json_of(path: &Path) -> serde_json::Value {
    let bytes = std::fs::read(path).unwrap();
    if bytes.starts_with(b"glTF") {
        let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        serde_json::from_slice(&bytes[20..20 + len]).unwrap()
    } else {
        serde_json::from_slice(&bytes).unwrap()
    }
}

#[test]
fn weights_beyond_one_stay_float_under_quantize() {
    // Two morph-weight channels, one within [0, 1], one up to 1.5: only the first can be a
    // normalized integer; the other is written as floats, and both play as the source.
    let dir = out_dir("playback_weights");
    let input = dir.join("weights.gltf");
    morph_gltf(&input, &[&[0.0, 1.0, 0.25, 0.0], &[0.0, 1.5, -0.5, 0.2]]);
    validate(&[&input]);
    let output = dir.join("weights-q.glb");
    assert_plays_within_baking_error(&input, &output, &["--quantize", "--du", "0.25"]);
    let doc = json_of(&output);
    let outputs: Vec<&serde_json::Value> = doc["animations"][0]["samplers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| &doc["accessors"][s["output"].as_u64().unwrap() as usize])
        .collect();
    assert_eq!(outputs[0]["componentType"], 5122);
    assert_eq!(outputs[0]["normalized"], true);
    assert_eq!(outputs[1]["componentType"], 5126);
}

/// A `.gltf` of one triangle with one morph target, and one node a channel of `weights`
/// keyed at 0, 1, 2, ... s.
fn morph_gltf(path: &Path, channels: &[&[f32]]) {
    let mut bin: Vec<u8> = Vec::new();
    let mut push = |data: &[f32]| {
        let at = bin.len();
        bin.extend(data.iter().flat_map(|v| v.to_le_bytes()));
        (at, data.len() * 4)
    };
    let positions = push(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let target = push(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
    let mut views = vec![
        serde_json::json!({"buffer": 0, "byteOffset": positions.0, "byteLength": positions.1}),
        serde_json::json!({"buffer": 0, "byteOffset": target.0, "byteLength": target.1}),
    ];
    let mut accessors = vec![
        serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]}),
        serde_json::json!({"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0.0, 0.0, 1.0], "max": [0.0, 0.0, 1.0]}),
    ];
    let (mut samplers, mut chans, mut nodes) = (vec![], vec![], vec![]);
    for (i, weights) in channels.iter().enumerate() {
        let times: Vec<f32> = (0..weights.len()).map(|k| k as f32).collect();
        for (data, extremes) in [(&times[..], true), (weights, false)] {
            let (at, len) = push(data);
            views.push(serde_json::json!({"buffer": 0, "byteOffset": at, "byteLength": len}));
            let mut acc = serde_json::json!({"bufferView": views.len() - 1, "componentType": 5126, "count": data.len(), "type": "SCALAR"});
            if extremes {
                acc["min"] = serde_json::json!([data[0]]);
                acc["max"] = serde_json::json!([data[data.len() - 1]]);
            }
            accessors.push(acc);
        }
        samplers.push(serde_json::json!({"input": accessors.len() - 2, "output": accessors.len() - 1, "interpolation": "LINEAR"}));
        chans.push(serde_json::json!({"sampler": i, "target": {"node": i, "path": "weights"}}));
        nodes.push(serde_json::json!({"name": format!("m{i}"), "mesh": 0}));
    }
    let doc = serde_json::json!({
        "scene": 0, "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}]}], "weights": [0.0]}],
        "animations": [{"name": "weights", "samplers": samplers, "channels": chans}],
        "accessors": accessors, "bufferViews": views,
    });
    write_gltf(path, doc, &bin);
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
