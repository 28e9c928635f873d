//! `diff A B`: a file against itself is 0, against a bake of it is the bake's measured
//! error, against a known change is that change.

mod common;

use std::path::Path;

use common::*;

fn diff_json(a: &Path, b: &Path) -> serde_json::Value {
    let o = run(&["diff", s(a), s(b), "--json", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn a_file_against_itself_differs_by_nothing() {
    let fox = testdata("Fox.glb");
    let d = diff_json(&fox, &fox);
    assert_eq!(d["channels"].as_array().unwrap().len(), 63);
    // Zero up to the rounding of the rotation metric (an angle from f64 quaternions).
    for row in d["channels"].as_array().unwrap() {
        assert!(row["error"]["max"].as_f64().unwrap() < 1e-9, "{row}");
        assert_eq!(row["exact"], true);
    }
    assert!(d["unmatched"].as_array().unwrap().is_empty());
}

#[test]
fn against_a_bake_it_is_the_bakes_measured_error() {
    let dir = out_dir("diff_bake");
    let baked = dir.join("fox-30.glb");
    let (_, report) = resample_reported(
        &testdata("Fox.glb"),
        &baked,
        &["--paths", "all", "--method", "source", "--fps", "30", "-q"],
    );
    let d = diff_json(&testdata("Fox.glb"), &baked);
    let rows = d["channels"].as_array().unwrap();
    let channels = report["channels"].as_array().unwrap();
    assert_eq!(rows.len(), channels.len());
    for (row, channel) in rows.iter().zip(channels) {
        assert_eq!(
            (row["animation"].clone(), row["channel"].clone()),
            (channel["animation"].clone(), channel["channel"].clone())
        );
        let (got, want) = (
            row["error"]["max"].as_f64().unwrap(),
            channel["baking_error"]["max"].as_f64().unwrap(),
        );
        assert!(
            (got - want).abs() <= 1e-9 * want.max(1.0),
            "{got} against {want}: {row}"
        );
    }
    // The rotation error that a 30 Hz grid costs Fox is large: the keys between frames.
    assert!(d["by_path"]["rotation"]["error"]["max"].as_f64().unwrap() > 5.0);
}

#[test]
fn against_a_known_change_it_is_that_change() {
    let dir = out_dir("diff_change");
    let a = dir.join("a.gltf");
    let b = dir.join("b.gltf");
    let keys = vec![0.0, 1.0, 2.0, 3.0];
    let values = |lift: f32| {
        vec![
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            2.0 + lift,
            0.0,
            0.0,
            3.0,
            0.0,
            0.0,
        ]
    };
    synthetic_gltf(&a, &[(keys.clone(), values(0.0), "LINEAR")]);
    // The third key moved by 0.5 along x: the largest difference is 0.5, at that key, and
    // the rms over 3 s of the two triangles of height 0.5 and width 1 on each side is
    // sqrt(2 · ∫₀¹ (0.5 t)² dt / 3) = 0.5 · sqrt(2 / 9).
    synthetic_gltf(&b, &[(keys.clone(), values(0.5), "LINEAR")]);
    let d = diff_json(&a, &b);
    let e = &d["channels"][0]["error"];
    assert!((e["max"].as_f64().unwrap() - 0.5).abs() < 1e-6, "{e}");
    let rms = 0.5 * (2.0f64 / 9.0).sqrt();
    assert!(
        (e["rms"].as_f64().unwrap() - rms).abs() < 1e-6,
        "{e} against {rms}"
    );
    // B one second shorter: compared over the time both span, the difference said.
    let c = dir.join("c.gltf");
    synthetic_gltf(
        &c,
        &[(keys[..3].to_vec(), values(0.0)[..9].to_vec(), "LINEAR")],
    );
    let d = diff_json(&a, &c);
    let row = &d["channels"][0];
    assert_eq!(row["error"]["max"], 0.0);
    assert_eq!(
        (row["start"].as_f64(), row["end"].as_f64()),
        (Some(0.0), Some(2.0))
    );
    assert_eq!(row["duration_difference"].as_f64(), Some(-1.0));
    assert_eq!(row["exact"], false);
}

#[test]
fn unnamed_nodes_renumbered_are_followed_by_their_place_in_the_skin() {
    // SimpleSkin's nodes are unnamed; write them in the reverse order (as a tool that
    // prunes and renumbers nodes does) and diff still finds the animated joint.
    let dir = out_dir("diff_renumbered");
    let input = testdata("SimpleSkin.gltf");
    let mut doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&input).unwrap()).unwrap();
    let n = doc["nodes"].as_array().unwrap().len() as u64;
    let moved = |v: &serde_json::Value| serde_json::json!(n - 1 - v.as_u64().unwrap());
    let mut nodes: Vec<serde_json::Value> = doc["nodes"].as_array().unwrap().clone();
    nodes.reverse();
    for node in &mut nodes {
        if let Some(children) = node.get_mut("children") {
            *children = children.as_array().unwrap().iter().map(moved).collect();
        }
    }
    doc["nodes"] = serde_json::json!(nodes);
    for (a, b) in [("scenes", "nodes"), ("skins", "joints")] {
        let list = &mut doc[a][0][b];
        *list = list.as_array().unwrap().iter().map(moved).collect();
    }
    for channel in doc["animations"][0]["channels"].as_array_mut().unwrap() {
        channel["target"]["node"] = moved(&channel["target"]["node"]);
    }
    let renumbered = dir.join("renumbered.gltf");
    std::fs::write(&renumbered, serde_json::to_vec(&doc).unwrap()).unwrap();
    validate(&[&renumbered]);
    let d = diff_json(&input, &renumbered);
    let rows = d["channels"].as_array().unwrap();
    assert_eq!(rows.len(), 1, "{d}");
    assert_eq!(rows[0]["node"], 2);
    assert!(rows[0]["error"]["max"].as_f64().unwrap() < 1e-9);
    assert!(d["unmatched"].as_array().unwrap().is_empty(), "{d}");
}
