//! Shared helpers of the integration tests: running the binary, validating every file it
//! writes with the official Khronos glTF-Validator, and reading outputs back.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gltf_resample::internals::Asset;
use gltf_resample::internals::{self as track, Track};

pub(crate) fn testdata(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("testdata")
        .join(name)
}

/// A fresh, empty folder for one test's outputs.
pub(crate) fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub(crate) fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs the binary with `args`, failing the test (and killing the run) if it has not ended
/// within `limit`: a guard against a run that never ends, not a measure of speed.
pub(crate) fn run_within(args: &[&str], limit: std::time::Duration) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id() as i32;
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || send.send(child.wait_with_output().unwrap()));
    match receive.recv_timeout(limit) {
        Ok(output) => output,
        Err(_) => {
            // SAFETY: signals our own child, not yet reaped: its waiter is still blocked.
            unsafe { libc::kill(pid, libc::SIGKILL) };
            panic!("{args:?} still ran after {limit:?}");
        }
    }
}

/// A path as an argument.
pub(crate) fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs the binary with `args`, asserts success and returns its standard output.
pub(crate) fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `resample` and asserts success; validates the output.
pub(crate) fn resample_ok(args: &[&str], output: &Path) -> Output {
    let mut all = vec!["resample"];
    all.extend_from_slice(args);
    let out_str = output.to_str().unwrap();
    all.extend_from_slice(&["-o", out_str]);
    let o = run(&all);
    assert!(
        o.status.success(),
        "resample {args:?} failed: {}",
        stderr(&o)
    );
    validate(&[output]);
    o
}

/// Runs `resample input -o output --report output.report.json EXTRA...`, asserts success
/// and returns what it printed and the report. Does not validate (callers batch that).
pub(crate) fn resample_reported(
    input: &Path,
    output: &Path,
    extra: &[&str],
) -> (Output, serde_json::Value) {
    resample_reported_within(input, output, extra, std::time::Duration::from_secs(600))
}

/// [`resample_reported`], the run failing the test if it has not ended within `limit`
/// ([`run_within`]).
pub(crate) fn resample_reported_within(
    input: &Path,
    output: &Path,
    extra: &[&str],
    limit: std::time::Duration,
) -> (Output, serde_json::Value) {
    let report_path = PathBuf::from(format!("{}.report.json", output.display()));
    let mut args = vec![
        "resample",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--report",
        report_path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run_within(&args, limit);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    (o, report(&report_path))
}

/// `resample INPUT -o OUTPUT --paths all --method source --tolerance SPEC EXTRA... -q`: the
/// source's own playback in the fewest keys within SPEC; validated, its report returned.
pub(crate) fn compact_bake(
    input: &Path,
    output: &Path,
    spec: &str,
    extra: &[&str],
) -> serde_json::Value {
    let mut args = vec![
        "--paths",
        "all",
        "--method",
        "source",
        "--tolerance",
        spec,
        "-q",
    ];
    args.extend_from_slice(extra);
    let (_, report) = resample_reported(input, output, &args);
    validate(&[output]);
    report
}

/// Asserts that every channel row of `report` met its tolerance: its `baking_error.max` at
/// most its `tolerance`. `what` names the run in a failure.
pub(crate) fn assert_within_tolerances(report: &serde_json::Value, what: &str) {
    for c in report["channels"].as_array().unwrap() {
        let (e, t) = (
            c["baking_error"]["max"].as_f64().unwrap(),
            c["tolerance"].as_f64().unwrap(),
        );
        assert!(e <= t, "{what}: {c}");
    }
}

/// The `.gltf` at `path` with `edit` applied to its JSON, written back in place.
pub(crate) fn edit_json(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut doc: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    edit(&mut doc);
    std::fs::write(path, serde_json::to_vec(&doc).unwrap()).unwrap();
}

/// Resamples `input` into `output` with `method` at step `du`, quietly, validates the output
/// and returns the report.
pub(crate) fn bake(input: &Path, output: &Path, method: &str, du: &str) -> serde_json::Value {
    let (_, report) = resample_reported(input, output, &["--method", method, "--du", du, "-q"]);
    validate(&[output]);
    report
}

/// A valid `.gltf` with one translation channel of three keys, to edit in tests.
pub(crate) fn one_channel_gltf(path: &Path) {
    let values = vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 2.0, 1.0, 0.0];
    synthetic_gltf(path, &[(vec![0.0, 1.0, 2.0], values, "LINEAR")]);
}

/// Fox.glb laid out again as `.gltf` + `.bin` at `output` (`source` at ΔU = 1 writes exactly
/// the keys, so nothing else changes).
pub(crate) fn fox_as_gltf(output: &Path) {
    let fox = testdata("Fox.glb");
    resample_ok(
        &[
            fox.to_str().unwrap(),
            "--method",
            "source",
            "--du",
            "1",
            "-q",
        ],
        output,
    );
}

/// Runs the Khronos glTF-Validator (npm `gltf-validator`) and fails on any error.
pub(crate) fn validate(files: &[&Path]) {
    let o = validator(files);
    assert!(
        o.status.success(),
        "glTF-Validator found errors:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
}

pub(crate) fn validator(files: &[&Path]) -> Output {
    let interop = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/interop");
    assert!(
        interop.join("node_modules/gltf-validator").is_dir(),
        "the validator is not installed: run `bash tools/setup.sh` (see README)"
    );
    Command::new("node")
        .arg(interop.join("validate.mjs"))
        .args(files)
        .output()
        .expect("node runs")
}

/// Every channel of a file, read back with the library.
pub(crate) fn tracks(path: &Path) -> Vec<Track> {
    let asset = Asset::open(path).unwrap();
    track::channels(&asset)
        .map(|l| track::read(&asset, l).unwrap())
        .collect()
}

pub(crate) fn report(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Writes a `.gltf` with one node per channel, each channel a translation, with the data in
/// a data URI. `channels`: (times, values, interpolation); CUBICSPLINE values hold
/// in-tangent, value, out-tangent per key as the spec lays them out.
pub(crate) fn synthetic_gltf(path: &Path, channels: &[(Vec<f32>, Vec<f32>, &str)]) {
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut samplers, mut chans, mut nodes) =
        (vec![], vec![], vec![], vec![], vec![]);
    for (i, (times, values, interp)) in channels.iter().enumerate() {
        for (data, ty) in [(times, "SCALAR"), (values, "VEC3")] {
            let offset = bin.len();
            bin.extend(data.iter().flat_map(|v| v.to_le_bytes()));
            views.push(serde_json::json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4}));
            let count = if ty == "SCALAR" {
                data.len()
            } else {
                data.len() / 3
            };
            let mut acc = serde_json::json!({"bufferView": views.len() - 1, "componentType": 5126, "count": count, "type": ty});
            if ty == "SCALAR" {
                acc["min"] = serde_json::json!([times[0]]);
                acc["max"] = serde_json::json!([times[times.len() - 1]]);
            }
            accessors.push(acc);
        }
        samplers.push(
            serde_json::json!({"input": 2 * i, "output": 2 * i + 1, "interpolation": interp}),
        );
        chans.push(serde_json::json!({"sampler": i, "target": {"node": i, "path": "translation"}}));
        nodes.push(serde_json::json!({"name": format!("n{i}")}));
    }
    let doc = serde_json::json!({
        "scene": 0, "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "animations": [{"name": "synthetic", "samplers": samplers, "channels": chans}],
        "accessors": accessors, "bufferViews": views,
    });
    write_gltf(path, doc, &bin);
}

/// Writes `doc` as a `.gltf` with its `asset` and one buffer, `bin`, in a data URI.
pub(crate) fn write_gltf(path: &Path, mut doc: serde_json::Value, bin: &[u8]) {
    use base64::Engine as _;
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bin)
    );
    doc["asset"] = serde_json::json!({"version": "2.0", "generator": "gltf-resample tests"});
    doc["buffers"] = serde_json::json!([{"byteLength": bin.len(), "uri": uri}]);
    std::fs::write(path, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
}
