//! Valid files that users have, which the tool must read and resample: optional fields left
//! out, application-specific attributes, `extras` of any JSON type, channels of
//! `KHR_animation_pointer`, and runs that mix what a method applies to with what it does
//! not. Each output passes the Khronos validator, and what the run did not change comes out
//! as it was.

mod common;

use std::path::Path;

use common::*;

fn json_of(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `path` with `edit` applied to its JSON.
fn edited(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut doc = json_of(path);
    edit(&mut doc);
    std::fs::write(path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
}

/// Resamples `input` into a `.gltf` (JSON to compare) with `extra` flags; returns the
/// output's JSON and the report, having validated the output.
fn resampled(input: &Path, name: &str, extra: &[&str]) -> (serde_json::Value, serde_json::Value) {
    let out = input.with_file_name(format!("{name}.gltf"));
    let (_, report) = resample_reported(input, &out, extra);
    validate(&[&out]);
    (json_of(&out), report)
}

#[test]
fn hermite_resamples_the_cubicspline_channels_and_skips_the_others() {
    let dir = out_dir("valid_hermite_mixed");
    let input = dir.join("mixed.gltf");
    // Key values of a CUBICSPLINE channel: in-tangent, value, out-tangent per key.
    let cubic: Vec<f32> = (0..3)
        .flat_map(|k| [[0.0; 3], [k as f32, 0.0, 1.0], [1.0, 0.0, 0.0]].concat())
        .collect();
    let linear = vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0];
    synthetic_gltf(
        &input,
        &[
            (vec![0.0, 1.0, 2.0], cubic, "CUBICSPLINE"),
            (vec![0.0, 1.0, 2.0], linear, "LINEAR"),
        ],
    );
    let (_, report) = resampled(&input, "out", &["--method", "hermite", "-q"]);
    let channels = report["channels"].as_array().unwrap();
    assert_eq!(channels.len(), 1);
    assert_eq!(channels[0]["source_interpolation"], "CUBICSPLINE");
    assert_eq!(channels[0]["keys_out"], 21);
    let skipped = report["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 1);
    assert_eq!(skipped[0]["source_interpolation"], "LINEAR");
    assert!(
        skipped[0]["reason"]
            .as_str()
            .unwrap()
            .contains("CUBICSPLINE tangents"),
        "{}",
        skipped[0]["reason"]
    );
    // A file with no CUBICSPLINE channel at all is still an error: nothing could be done.
    let o = run(&[
        "resample",
        s(&testdata("Fox.glb")),
        "-o",
        s(&dir.join("fox.glb")),
        "--method",
        "hermite",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("method hermite needs the tangents"),
        "{}",
        stderr(&o)
    );
}

/// A copy of AnimatedTriangle in `dir` named `name`, edited by `edit`.
fn triangle(
    dir: &Path,
    name: &str,
    edit: impl FnOnce(&mut serde_json::Value),
) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::copy(testdata("AnimatedTriangle.gltf"), &path).unwrap();
    edited(&path, edit);
    validate(&[&path]);
    path
}

#[test]
fn optional_and_application_specific_fields_are_read() {
    let dir = out_dir("valid_optional");
    // A scene may leave out `nodes`.
    let input = triangle(&dir, "no-nodes.gltf", |d| {
        d["scenes"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"name": "empty"}))
    });
    let (out, report) = resampled(&input, "no-nodes-out", &["--paths", "all", "-q"]);
    assert_eq!(out["scenes"][1], serde_json::json!({"name": "empty"}));
    assert_eq!(report["totals"]["channels_resampled"], 1);
    // An attribute named by the application (`_` first).
    let input = triangle(&dir, "pressure.gltf", |d| {
        let position = d["meshes"][0]["primitives"][0]["attributes"]["POSITION"].clone();
        d["meshes"][0]["primitives"][0]["attributes"]["_PRESSURE"] = position;
    });
    let (out, _) = resampled(&input, "pressure-out", &["--paths", "all", "-q"]);
    assert!(out["meshes"][0]["primitives"][0]["attributes"]["_PRESSURE"].is_u64());
    // `extras` of any JSON type, carried over as they were.
    let input = triangle(&dir, "extras.gltf", |d| {
        d["extras"] = serde_json::json!([1, "two"]);
        d["nodes"][0]["extras"] = serde_json::json!(5);
        d["animations"][0]["extras"] = serde_json::json!("text");
    });
    let (out, _) = resampled(&input, "extras-out", &["--paths", "all", "-q"]);
    assert_eq!(out["extras"], serde_json::json!([1, "two"]));
    assert_eq!(out["nodes"][0]["extras"], serde_json::json!(5));
    assert_eq!(out["animations"][0]["extras"], serde_json::json!("text"));
}

#[test]
fn pointer_channels_to_nodes_are_resampled_and_the_others_carried_over() {
    let dir = out_dir("valid_pointer");
    let input = triangle(&dir, "pointer.gltf", |d| {
        // Roughness keyed at the rotation's times: a copy of the times' accessor as output.
        let times = d["animations"][0]["samplers"][0]["input"].clone();
        let copy = d["accessors"][times.as_u64().unwrap() as usize].clone();
        let accessors = d["accessors"].as_array_mut().unwrap();
        accessors.push(copy);
        let roughness = accessors.len() - 1;
        d["animations"][0]["samplers"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"input": times, "output": roughness}));
        let node = serde_json::json!({"sampler": 0, "target": {"path": "pointer",
            "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/0/rotation"}}}});
        let material = serde_json::json!({"sampler": 1, "target": {"path": "pointer",
            "extensions": {"KHR_animation_pointer":
                {"pointer": "/materials/0/pbrMetallicRoughness/roughnessFactor"}}}});
        d["animations"][0]["channels"]
            .as_array_mut()
            .unwrap()
            .extend([node, material]);
        d["materials"] = serde_json::json!([{"pbrMetallicRoughness": {"roughnessFactor": 0.5}}]);
        d["meshes"][0]["primitives"][0]["material"] = serde_json::json!(0);
        d["extensionsUsed"] = serde_json::json!(["KHR_animation_pointer"]);
    });
    let (out, report) = resampled(&input, "pointer-out", &["--paths", "rotation", "-q"]);
    // The node channel and the pointer to the node's rotation, resampled; the report names
    // the pointer.
    let channels = report["channels"].as_array().unwrap();
    assert_eq!(channels.len(), 2, "{channels:?}");
    assert!(channels[0].get("pointer").is_none());
    assert_eq!(channels[1]["pointer"], "/nodes/0/rotation");
    assert_eq!(channels[1]["node"], 0);
    assert_eq!(channels[0]["keys_out"], channels[1]["keys_out"]);
    // The material's pointer is carried over, its sampler's data as it was.
    let before = json_of(&input);
    let out_channels = out["animations"][0]["channels"].as_array().unwrap();
    assert_eq!(out_channels.len(), 3);
    assert_eq!(
        out_channels[2]["target"],
        before["animations"][0]["channels"][2]["target"]
    );
    let sampler =
        &out["animations"][0]["samplers"][out_channels[2]["sampler"].as_u64().unwrap() as usize];
    let keys = &out["accessors"][sampler["output"].as_u64().unwrap() as usize]["count"];
    assert_eq!(
        keys,
        &before["accessors"][before["accessors"].as_array().unwrap().len() - 1]["count"]
    );
    // `inspect` lists both, with their pointers.
    let o = run(&["inspect", s(&input)]);
    let listing = String::from_utf8_lossy(&o.stdout);
    assert!(
        listing.contains("(KHR_animation_pointer /nodes/0/rotation)"),
        "{listing}"
    );
    assert!(
        listing.contains("KHR_animation_pointer /materials/0/pbrMetallicRoughness/roughnessFactor (carried over unchanged)"),
        "{listing}"
    );
    // `--paths` applies to pointers to nodes as to node channels.
    let (_, report) = resampled(
        &input,
        "translation-only",
        &["--paths", "translation", "-q"],
    );
    assert_eq!(report["channels"].as_array().unwrap().len(), 0);
}

#[test]
fn numbers_carried_over_keep_their_text() {
    let dir = out_dir("valid_numbers");
    let out = dir.join("fox.gltf");
    resample_ok(&[s(&testdata("Fox.glb")), "--paths", "all", "-q"], &out);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("0.9998484004655261"),
        "nodes[6].rotation[3] kept to the digit"
    );
    // Every part the run does not change, as text (numbers as they were written).
    let input = testdata("Fox.glb");
    let bytes = std::fs::read(&input).unwrap();
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let before: serde_json::Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let after: serde_json::Value = serde_json::from_str(&text).unwrap();
    for part in [
        "nodes",
        "materials",
        "scenes",
        "asset",
        "textures",
        "samplers",
    ] {
        assert_eq!(
            serde_json::to_string(&before[part]).unwrap(),
            serde_json::to_string(&after[part]).unwrap(),
            "{part}"
        );
    }
}

#[test]
fn keep_keys_makes_a_frame_rate_bake_faithful() {
    let dir = out_dir("valid_keep_keys");
    let input = dir.join("off-grid.gltf");
    // A jump at a key between 60 Hz frames: t = 0.025 s lies between 1/60 and 2/60.
    let times = vec![0.0, 0.02, 0.025, 0.03, 0.1];
    let values = vec![
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    synthetic_gltf(&input, &[(times.clone(), values, "LINEAR")]);
    let faithful = ["--method", "source", "--fps", "60", "-q"];
    let (_, lossy) = resampled(&input, "grid-only", &faithful);
    let (out, kept) = resampled(
        &input,
        "grid-and-keys",
        &[&faithful[..], &["--keep-keys"]].concat(),
    );
    // On the grid alone the peak at 0.025 s is missed; with the keys, nothing is lost.
    let missed = lossy["channels"][0]["baking_error"]["max"]
        .as_f64()
        .unwrap();
    let met = kept["channels"][0]["baking_error"]["max"].as_f64().unwrap();
    assert!(missed > 1.0, "{missed}");
    assert!(met < 1e-5, "{met}");
    assert_eq!(kept["options"]["keep_keys"], true);
    assert_eq!(lossy["options"]["keep_keys"], false);
    // Every key time is an output time, and every frame too.
    let written = tracks(&dir.join("grid-and-keys.gltf"));
    let out_times: Vec<f32> = written[0].times.iter().map(|&t| t as f32).collect();
    for t in &times {
        assert!(out_times.contains(t), "key {t} lost: {out_times:?}");
    }
    for k in 0..=6 {
        let frame = (k as f64 / 60.0) as f32;
        assert!(out_times.contains(&frame), "frame {k} lost: {out_times:?}");
    }
    assert!(out_times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(
        out["animations"][0]["samplers"][0]["interpolation"],
        "LINEAR"
    );
}
