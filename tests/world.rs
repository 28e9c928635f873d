//! World-space error: `--tolerance world=D` keeps every node of a skinned character within D
//! (by the report, by `diff --shell`, and by three.js's own node world matrices, evaluated
//! in `tests/interop/world.mjs`), in fewer bytes than a tolerance per path that meets the
//! same D; `diff --shell` of a file against itself is 0 and against a known move is that
//! move.

mod common;

use std::path::Path;
use std::process::Command;

use common::*;
use serde_json::Value;

/// `diff A B --shell S --json -`'s world part.
fn world_diff(a: &Path, b: &Path, shell: f64) -> Value {
    let out = ok(&[
        "diff",
        s(a),
        s(b),
        "--shell",
        &shell.to_string(),
        "--json",
        "-",
    ]);
    let d: Value = serde_json::from_str(&out).unwrap();
    d["world"].clone()
}

/// three.js's largest world-space error of B against A at shell distance `shell`.
fn three_world(a: &Path, b: &Path, shell: f64) -> f64 {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/interop/world.mjs");
    let o = Command::new("node")
        .arg(script)
        .args([s(a), s(b), &shell.to_string()])
        .output()
        .expect("node runs");
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v["max"].as_f64().unwrap()
}

fn animation_bytes(report: &Value) -> u64 {
    report["totals"]["animation_bytes_out"].as_u64().unwrap()
}

#[test]
fn world_tolerance_holds_for_every_node_in_fewer_bytes_than_per_path_tolerances() {
    let dir = out_dir("world_fox");
    let fox = testdata("Fox.glb");
    let d = 0.5;
    let out = dir.join("world.glb");
    let report = compact_bake(&fox, &out, "world=0.5", &["--quantize"]);
    let world = &report["world"];
    let shell = world["shell"].as_f64().unwrap();
    // 1 % of the skeleton's extent by default.
    assert!(shell > 0.5 && shell < 5.0, "{world}");
    assert_eq!(world["tolerance"], d);
    let nodes = world["nodes"].as_array().unwrap();
    assert!(nodes.len() >= 20, "{world}");
    for n in nodes {
        assert!(n["error"]["max"].as_f64().unwrap() <= d, "{n}");
    }
    // diff measures the same, and three.js's own world matrices agree.
    let measured = world_diff(&fox, &out, shell);
    let by_diff = measured["error"]["max"].as_f64().unwrap();
    assert!(by_diff <= d, "{measured}");
    assert!((by_diff - world["error"]["max"].as_f64().unwrap()).abs() < 1e-9);
    let by_three = three_world(&fox, &out, shell);
    assert!(by_three <= d, "three.js: {by_three}");
    assert!(
        (by_three - by_diff).abs() < 0.01 * d,
        "three.js {by_three}, diff {by_diff}"
    );
    // It uses the budget: not far under D.
    assert!(by_diff > 0.8 * d, "{by_diff}");

    // Tolerances per path that meet the same D take more bytes.
    let mut lightest_local = u64::MAX;
    for (translation, rotation) in [
        (0.1, 0.15),
        (0.1, 0.2),
        (0.3, 0.2),
        (0.1, 0.25),
        (0.3, 0.25),
        (0.1, 0.3),
    ] {
        let spec = format!("translation={translation},rotation={rotation}");
        let local = dir.join("local.glb");
        let r = compact_bake(&fox, &local, &spec, &["--quantize"]);
        let e = world_diff(&fox, &local, shell)["error"]["max"]
            .as_f64()
            .unwrap();
        if e <= d {
            lightest_local = lightest_local.min(animation_bytes(&r));
        }
    }
    assert!(
        lightest_local < u64::MAX,
        "no per-path tolerance tried meets D"
    );
    assert!(
        animation_bytes(&report) < lightest_local,
        "world {} bytes, per path {lightest_local}",
        animation_bytes(&report)
    );
}

#[test]
fn world_tolerance_holds_on_a_small_skin_with_a_given_shell() {
    let dir = out_dir("world_skin");
    let skin = testdata("SimpleSkin.gltf");
    let out = dir.join("skin.glb");
    let (_, report) = resample_reported(
        &skin,
        &out,
        &[
            "--paths",
            "all",
            "--method",
            "cm",
            "--tolerance",
            "world=0.002",
            "--shell",
            "0.5",
            "-q",
        ],
    );
    validate(&[&out]);
    assert_eq!(report["world"]["shell"], 0.5);
    assert!(report["world"]["error"]["max"].as_f64().unwrap() <= 0.002);
    // Against the cm curve, not the source: the source's own playback differs by cm's
    // deviation, which `diff` sees and the tolerance does not bound.
    assert!(report["channels"][0]["keys_out"].as_u64().unwrap() > 2);
}

#[test]
fn diff_in_world_space_is_zero_against_itself_and_a_known_move_against_a_move() {
    let dir = out_dir("world_diff");
    let fox = testdata("Fox.glb");
    let same = world_diff(&fox, &fox, 1.0);
    assert!(same["error"]["max"].as_f64().unwrap() < 1e-9, "{same}");
    // Node 2 (_rootJoint, not animated) moved 1 unit along x: every node under it moves
    // by exactly 1 at every point.
    let bytes = std::fs::read(&fox).unwrap();
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut doc: Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    doc["nodes"][2]["translation"] = serde_json::json!([1.0, 0.0, 0.0]);
    let mut json = serde_json::to_vec(&doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin = &bytes[20 + json_len..];
    let mut glb = Vec::new();
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&((12 + 8 + json.len() + bin.len()) as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(bin);
    let moved = dir.join("moved.glb");
    std::fs::write(&moved, glb).unwrap();
    let world = world_diff(&fox, &moved, 1.0);
    let nodes = world["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 22, "{world}");
    for n in nodes {
        let e = &n["error"];
        assert!((e["max"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{n}");
        assert!((e["rms"].as_f64().unwrap() - 1.0).abs() < 1e-9, "{n}");
    }
}
