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
    edit_json(&path, edit);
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
        listing.contains("pointer")
            && listing.contains(
                "(KHR_animation_pointer /materials/0/pbrMetallicRoughness/roughnessFactor)"
            ),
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

/// The floats of accessor `index` of the `.gltf` at `path` (its buffers files beside it or
/// data URIs), read here from the bytes.
fn floats(path: &Path, index: usize) -> Vec<f32> {
    use base64::Engine as _;
    let doc = json_of(path);
    let accessor = &doc["accessors"][index];
    let view = &doc["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let buffer = &doc["buffers"][view["buffer"].as_u64().unwrap() as usize];
    let uri = buffer["uri"].as_str().unwrap();
    let bytes = match uri.split_once(";base64,") {
        Some((_, data)) => base64::engine::general_purpose::STANDARD
            .decode(data)
            .unwrap(),
        None => std::fs::read(path.with_file_name(uri)).unwrap(),
    };
    let components = match accessor["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        _ => 4,
    };
    let start =
        view["byteOffset"].as_u64().unwrap_or(0) + accessor["byteOffset"].as_u64().unwrap_or(0);
    let count = accessor["count"].as_u64().unwrap() as usize * components;
    (0..count)
        .map(|k| {
            let at = start as usize + 4 * k;
            f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
        })
        .collect()
}

#[test]
fn pointers_to_other_properties_are_resampled_under_the_pointer_path() {
    // A material's roughness (SCALAR) and base colour (VEC4) by KHR_animation_pointer:
    // `--paths pointer` bakes them component by component; written LINEAR at the times the
    // rule takes, each key the source's own playback there (checked here from the bytes).
    let dir = out_dir("valid_pointer_other");
    let colours: Vec<f32> = [0.1, 0.9, 0.3, 0.8, 0.2]
        .iter()
        .flat_map(|&c| [c, 1.0 - c, 0.5 * c, 1.0])
        .collect();
    let input = triangle(&dir, "material.gltf", |d| {
        use base64::Engine as _;
        let times = d["animations"][0]["samplers"][0]["input"].as_u64().unwrap();
        let bytes: Vec<u8> = colours.iter().flat_map(|v| v.to_le_bytes()).collect();
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bytes)
        );
        let buffers = d["buffers"].as_array_mut().unwrap();
        buffers.push(serde_json::json!({"byteLength": bytes.len(), "uri": uri}));
        let buffer = buffers.len() - 1;
        let views = d["bufferViews"].as_array_mut().unwrap();
        views.push(serde_json::json!({"buffer": buffer, "byteLength": bytes.len()}));
        let view = views.len() - 1;
        let copy = d["accessors"][times as usize].clone();
        let accessors = d["accessors"].as_array_mut().unwrap();
        accessors.push(copy);
        accessors.push(serde_json::json!({"bufferView": view, "componentType": 5126, "count": 5, "type": "VEC4"}));
        let (roughness, colour) = (accessors.len() - 2, accessors.len() - 1);
        let samplers = d["animations"][0]["samplers"].as_array_mut().unwrap();
        samplers.push(serde_json::json!({"input": times, "output": roughness}));
        samplers.push(serde_json::json!({"input": times, "output": colour}));
        let pointer = |sampler: usize, p: &str| {
            serde_json::json!({"sampler": sampler, "target": {"path": "pointer",
            "extensions": {"KHR_animation_pointer": {"pointer": p}}}})
        };
        // An integer property, keyed by unsigned bytes: no curve passes between its values.
        let views = d["bufferViews"].as_array_mut().unwrap();
        views.push(serde_json::json!({"buffer": buffer, "byteLength": 5}));
        let bytes_view = views.len() - 1;
        let accessors = d["accessors"].as_array_mut().unwrap();
        accessors.push(serde_json::json!({"bufferView": bytes_view, "componentType": 5121, "count": 5, "type": "SCALAR"}));
        let tex_coord = accessors.len() - 1;
        d["animations"][0]["samplers"].as_array_mut().unwrap().push(
            serde_json::json!({"input": times, "output": tex_coord, "interpolation": "STEP"}),
        );
        d["animations"][0]["channels"]
            .as_array_mut()
            .unwrap()
            .extend([
                pointer(1, "/materials/0/pbrMetallicRoughness/roughnessFactor"),
                pointer(2, "/materials/0/pbrMetallicRoughness/baseColorFactor"),
                pointer(3, "/materials/0/occlusionTexture/texCoord"),
            ]);
        d["materials"] = serde_json::json!([{"pbrMetallicRoughness": {"roughnessFactor": 0.5}}]);
        d["meshes"][0]["primitives"][0]["material"] = serde_json::json!(0);
        d["extensionsUsed"] = serde_json::json!(["KHR_animation_pointer"]);
    });
    let (out, report) = resampled(
        &input,
        "material-out",
        &[
            "--paths", "pointer", "--method", "source", "--du", "0.25", "-q",
        ],
    );
    let rows = report["channels"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "{rows:?}");
    let skipped = report["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 1, "{skipped:?}");
    assert_eq!(
        skipped[0]["pointer"],
        "/materials/0/occlusionTexture/texCoord"
    );
    assert!(skipped[0]["reason"]
        .as_str()
        .unwrap()
        .contains("not a float"));
    for (row, pointer) in rows.iter().zip(["roughnessFactor", "baseColorFactor"]) {
        assert_eq!(row["path"], "pointer");
        assert_eq!(row["units"], "value");
        assert!(row.get("node").is_none(), "{row}");
        assert!(row["pointer"].as_str().unwrap().ends_with(pointer));
        assert!(row["baking_error"]["max"].as_f64().unwrap() < 1e-6, "{row}");
    }
    // The colour, by the bytes: LINEAR, VEC4, four keys a segment, each on the source's lerp.
    let out_path = dir.join("material-out.gltf");
    let channel = &out["animations"][0]["channels"][2];
    assert_eq!(
        channel["target"]["extensions"]["KHR_animation_pointer"]["pointer"],
        "/materials/0/pbrMetallicRoughness/baseColorFactor"
    );
    let sampler = &out["animations"][0]["samplers"][channel["sampler"].as_u64().unwrap() as usize];
    assert_eq!(sampler["interpolation"], "LINEAR");
    let output = sampler["output"].as_u64().unwrap() as usize;
    assert_eq!(out["accessors"][output]["type"], "VEC4");
    let (times, values) = (
        floats(&out_path, sampler["input"].as_u64().unwrap() as usize),
        floats(&out_path, output),
    );
    let key_times = [0.0f32, 0.25, 0.5, 0.75, 1.0];
    assert_eq!(times.len(), 17, "{times:?}");
    for (k, &t) in times.iter().enumerate() {
        let seg = ((t / 0.25) as usize).min(3);
        let u = (t - key_times[seg]) / 0.25;
        for c in 0..4 {
            let (a, b) = (colours[seg * 4 + c], colours[(seg + 1) * 4 + c]);
            let lerp = a + (b - a) * u;
            assert!(
                (values[k * 4 + c] - lerp).abs() < 1e-6,
                "key {k} at {t}: {} against {lerp}",
                values[k * 4 + c]
            );
        }
    }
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

/// A `.glb`'s or `.gltf`'s JSON and the bytes of its buffer 0 (the binary chunk, or the
/// `.bin` its first buffer names).
fn document_and_buffer(path: &Path) -> (serde_json::Value, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap();
    if bytes.starts_with(b"glTF") {
        let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
        let json = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
        let bin = bytes.get(28 + json_len..).unwrap_or_default().to_vec();
        (json, bin)
    } else {
        let json = json_of(path);
        let uri = json["buffers"][0]["uri"].as_str().unwrap();
        (
            json.clone(),
            std::fs::read(path.with_file_name(uri)).unwrap(),
        )
    }
}

/// The compressed streams (`EXT_meshopt_compression`) of a document's buffer views, by view
/// index; `None` for a view that is not compressed.
fn meshopt_streams(path: &Path) -> Vec<Option<Vec<u8>>> {
    let (json, bin) = document_and_buffer(path);
    let views = json["bufferViews"].as_array().cloned().unwrap_or_default();
    views
        .iter()
        .map(|v| {
            let ext = v["extensions"].get("EXT_meshopt_compression")?;
            assert_eq!(ext["buffer"], 0, "streams lie in buffer 0 here");
            let at = ext["byteOffset"].as_u64().unwrap_or(0) as usize;
            let len = ext["byteLength"].as_u64().unwrap() as usize;
            Some(bin[at..at + len].to_vec())
        })
        .collect()
}

/// The buffer views that accessors other than the animations' read: meshes, skins.
fn views_not_animated(json: &serde_json::Value) -> Vec<usize> {
    let animated: Vec<u64> = json["animations"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|a| a["samplers"].as_array().unwrap())
        .flat_map(|s| [s["input"].as_u64().unwrap(), s["output"].as_u64().unwrap()])
        .collect();
    let mut views: Vec<usize> = json["accessors"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(i, _)| !animated.contains(&(*i as u64)))
        .filter_map(|(_, a)| a["bufferView"].as_u64().map(|v| v as usize))
        .collect();
    views.sort_unstable();
    views.dedup();
    views
}

/// Each accessor the animations of `path` read, as the library decodes it (sampler by
/// sampler: input, then output).
fn animation_floats(path: &Path) -> Vec<Vec<f32>> {
    let asset = gltf_resample::Asset::open(path).unwrap();
    let samplers = asset.root.animations.iter().flat_map(|a| &a.samplers);
    samplers
        .flat_map(|s| [s.input.value(), s.output.value()])
        .map(|i| {
            let decoded =
                gltf_resample::internals::read_f32(&asset.root, &asset.buffers, i).unwrap();
            decoded.values.to_vec()
        })
        .collect()
}

#[test]
fn meshopt_compressed_animation_data_decodes_exactly() {
    // gltfpack's `-c` output of Fox and its output without `-c` hold the same quantized
    // keys: decoded from the compressed streams they are the same floats, bit for bit.
    let compressed = animation_floats(&testdata("fox_meshopt.glb"));
    let plain = animation_floats(&testdata("fox_quantized.glb"));
    assert_eq!(compressed.len(), plain.len());
    for (i, (c, p)) in compressed.iter().zip(&plain).enumerate() {
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(c), bits(p), "accessor {i} of the animations");
    }
    // With `-cc`'s filters (quaternion, exponential) the keys are the source's within the
    // filters' precision.
    let d = ok(&[
        "diff",
        s(&testdata("animations_meshopt.gltf")),
        s(&testdata("animations.gltf")),
        "--json",
        "-",
    ]);
    let d: serde_json::Value = serde_json::from_str(&d).unwrap();
    let max = |path: &str| d["by_path"][path]["error"]["max"].as_f64().unwrap();
    assert!(max("rotation") < 0.1, "{}°", max("rotation"));
    assert!(max("translation") < 2e-3 && max("scale") < 1e-3, "{d}");
}

#[test]
fn meshopt_compressed_files_resample_and_keep_their_other_compressed_views() {
    let dir = out_dir("valid_meshopt");
    for (input, output) in [
        ("fox_meshopt.glb", "fox.glb"),
        ("animations_meshopt.gltf", "animations.gltf"),
    ] {
        let input = testdata(input);
        let out = dir.join(output);
        resample_ok(&[s(&input), "--paths", "all", "--fps", "30", "-q"], &out);
        validate(&[&out]);
        let (before, _) = document_and_buffer(&input);
        let (after, _) = document_and_buffer(&out);
        // Every stream the mesh and skin data read comes out as it was, and no other.
        let (streams_in, streams_out) = (meshopt_streams(&input), meshopt_streams(&out));
        let kept: Vec<&Vec<u8>> = views_not_animated(&before)
            .into_iter()
            .filter_map(|v| streams_in[v].as_ref())
            .collect();
        assert!(!kept.is_empty(), "{}", input.display());
        for stream in &kept {
            assert!(
                streams_out.contains(&Some(stream.to_vec())),
                "{}",
                input.display()
            );
        }
        for stream in streams_out.iter().flatten() {
            assert!(
                streams_in.contains(&Some(stream.clone())),
                "{}",
                input.display()
            );
        }
        // The fallback buffer is carried over, and still required.
        assert_eq!(after["buffers"][1], before["buffers"][1]);
        assert_eq!(after["extensionsRequired"], before["extensionsRequired"]);
        for part in ["meshes", "materials", "nodes", "skins"] {
            assert_eq!(after[part], before[part], "{part}");
        }
    }
}

#[test]
fn a_file_compressed_only_in_its_animations_comes_out_without_the_extension() {
    let dir = out_dir("valid_meshopt_only_animations");
    let out = dir.join("jitter.glb");
    resample_ok(
        &[
            s(&testdata("linear_jitter_meshopt.glb")),
            "--paths",
            "all",
            "-q",
        ],
        &out,
    );
    validate(&[&out]);
    let (after, _) = document_and_buffer(&out);
    assert_eq!(
        after["buffers"].as_array().unwrap().len(),
        1,
        "{}",
        after["buffers"]
    );
    for key in ["extensionsUsed", "extensionsRequired"] {
        let names = after[key].as_array().cloned().unwrap_or_default();
        assert!(!names.contains(&"EXT_meshopt_compression".into()), "{key}");
    }
}

#[test]
fn a_broken_meshopt_stream_is_one_error_naming_its_view() {
    let dir = out_dir("valid_meshopt_broken");
    for name in ["animations_meshopt.gltf", "animations_meshopt.bin"] {
        std::fs::copy(testdata(name), dir.join(name)).unwrap();
    }
    let input = dir.join("animations_meshopt.gltf");
    // The first animation data view: its stream cut to a few bytes.
    let doc = json_of(&input);
    let sampler = &doc["animations"][0]["samplers"][0];
    let view = doc["accessors"][sampler["output"].as_u64().unwrap() as usize]["bufferView"]
        .as_u64()
        .unwrap();
    edit_json(&input, |doc| {
        doc["bufferViews"][view as usize]["extensions"]["EXT_meshopt_compression"]["byteLength"] =
            40.into();
    });
    let o = run(&["resample", s(&input), "-o", s(&dir.join("out.glb"))]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: ") && err.contains(&format!("buffer view {view}")),
        "{err}"
    );
    assert!(!dir.join("out.glb").exists());
}

#[test]
fn draco_basisu_and_quantized_meshes_carry_over_untouched() {
    let dir = out_dir("valid_compressed_meshes");
    // Draco (glTF-Transform's `draco`): accessors without buffer views, the mesh in the
    // extension's view; gltfpack's quantized meshes (KHR_mesh_quantization).
    for (asset, out) in [
        ("fox_draco.glb", "draco.glb"),
        ("fox_quantized.glb", "quantized.glb"),
    ] {
        let (input, out) = (testdata(asset), dir.join(out));
        resample_ok(&[s(&input), "--paths", "all", "-q"], &out);
        validate(&[&out]);
        let (before, bin_in) = document_and_buffer(&input);
        let (after, bin_out) = document_and_buffer(&out);
        assert_eq!(after["extensionsRequired"], before["extensionsRequired"]);
        assert_eq!(
            after["meshes"][0]["extensions"],
            before["meshes"][0]["extensions"]
        );
        let draco_view = |doc: &serde_json::Value, bin: &[u8]| {
            let ext =
                &doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
            let view = &doc["bufferViews"][ext["bufferView"].as_u64()? as usize];
            let at = view["byteOffset"].as_u64().unwrap_or(0) as usize;
            Some(bin[at..at + view["byteLength"].as_u64().unwrap() as usize].to_vec())
        };
        assert_eq!(
            draco_view(&before, &bin_in),
            draco_view(&after, &bin_out),
            "{asset}"
        );
    }
    // KHR_texture_basisu: a KTX2 image beside the PNG fallback, as the extension has it
    // (the validator does not look into KTX2 data; these bytes only carry its signature).
    let fox = dir.join("fox.gltf");
    fox_as_gltf(&fox);
    let ktx2: Vec<u8> = b"\xABKTX 20\xBB\r\n\x1A\n"
        .iter()
        .copied()
        .chain((0..64).map(|i| i as u8))
        .collect();
    let uri = format!(
        "data:image/ktx2;base64,{}",
        base64::Engine::encode(&base64::engine::general_purpose::STANDARD, &ktx2)
    );
    edit_json(&fox, |doc| {
        let images = doc["images"].as_array_mut().unwrap();
        images.push(serde_json::json!({"uri": uri, "mimeType": "image/ktx2"}));
        let ktx2_image = images.len() - 1;
        doc["textures"][0]["extensions"] =
            serde_json::json!({"KHR_texture_basisu": {"source": ktx2_image}});
        let used = doc["extensionsUsed"].as_array_mut();
        match used {
            Some(used) => used.push("KHR_texture_basisu".into()),
            None => doc["extensionsUsed"] = serde_json::json!(["KHR_texture_basisu"]),
        }
    });
    let (after, _) = resampled(&fox, "basisu", &["--paths", "all", "-q"]);
    let before = json_of(&fox);
    assert_eq!(after["textures"], before["textures"]);
    // A data URI stays as it was.
    assert_eq!(after["images"][1], before["images"][1]);
}
