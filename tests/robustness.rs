//! Hostile input: every file of the Khronos validator's corpus and a set of mutations end in
//! a correct output or one line `error: FILE: ...`, exit status 1. Never a panic, no partial
//! output, the input untouched.

mod common;

use std::path::{Path, PathBuf};

use common::*;

fn corpus_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut stack = vec![testdata("validator-tests")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("gltf" | "glb")
            ) {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

/// Runs `resample` on `input` and checks the contract: success with a valid output, or
/// exit 1 with one line naming the file and no output. Returns whether it succeeded.
fn contract(input: &Path, output: &Path, extra: &[&str]) -> bool {
    let before = std::fs::read(input).unwrap();
    let mut args = vec![
        "resample",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert_eq!(
        std::fs::read(input).unwrap(),
        before,
        "{}: input changed",
        input.display()
    );
    match o.status.code() {
        Some(0) => {
            assert!(output.exists());
            true
        }
        Some(1) => {
            let err = stderr(&o);
            assert_eq!(err.lines().count(), 1, "{}: {err}", input.display());
            assert!(err.starts_with("error: "), "{err}");
            let name = input.file_name().unwrap().to_str().unwrap();
            assert!(
                err.contains(name),
                "{}: error does not name the file: {err}",
                input.display()
            );
            assert!(!output.exists(), "{}: partial output", input.display());
            false
        }
        other => panic!("{}: exit {other:?}: {}", input.display(), stderr(&o)),
    }
}

#[test]
fn every_file_of_the_validator_corpus_is_answered_cleanly() {
    let dir = out_dir("corpus");
    let files = corpus_files();
    assert!(files.len() > 300, "the corpus is there");
    let mut written = Vec::new();
    let mut refused = 0;
    // Every file the validator passes (its official report beside it has no error) loads.
    let mut valid_refused = Vec::new();
    for (i, input) in files.iter().enumerate() {
        let output = dir.join(format!("{i}.glb"));
        if contract(
            input,
            &output,
            &["--paths", "all", "--method", "cm", "--steps", "bake"],
        ) {
            written.push((input.clone(), output));
        } else {
            refused += 1;
            if official_errors(input).is_empty() {
                valid_refused.push(input.display().to_string());
            }
        }
    }
    assert_eq!(valid_refused, Vec::<String>::new(), "valid files refused");
    // The corpus holds both: files broken past reading, and files read.
    assert!(
        refused > 50 && written.len() > 200,
        "{refused} refused, {} written",
        written.len()
    );
    // What was accepted comes out with no validator error that its input did not already
    // have (per the official report beside each corpus file): zero for valid inputs, and
    // nothing added to invalid ones whose broken parts this tool carries over untouched.
    let interop = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/interop/validate.mjs");
    let mut clean_inputs = 0;
    for chunk in written.chunks(80) {
        let o = std::process::Command::new("node")
            .arg(&interop)
            .arg("--codes")
            .args(chunk.iter().map(|(_, out)| out))
            .output()
            .unwrap();
        let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), chunk.len(), "{}", stderr(&o));
        for ((input, _), line) in chunk.iter().zip(&lines) {
            let input_errors = official_errors(input);
            if input_errors.is_empty() {
                clean_inputs += 1;
            }
            for code in line["errors"].as_array().unwrap() {
                assert!(
                    input_errors.iter().any(|e| e == code.as_str().unwrap()),
                    "{}: output has {code}, which the input did not",
                    input.display()
                );
            }
        }
    }
    assert!(
        clean_inputs > 50,
        "valid corpus inputs came out valid: {clean_inputs}"
    );
}

/// The error codes of the corpus file `input`'s official validator report (beside it).
fn official_errors(input: &Path) -> Vec<String> {
    let official = report(&PathBuf::from(format!("{}.report.json", input.display())));
    official["issues"]["messages"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["severity"] == 0)
        .map(|m| m["code"].as_str().unwrap().to_string())
        .collect()
}

fn mutated(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// A valid one-channel .gltf whose JSON is then edited by `edit`.
fn edited(dir: &Path, name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let path = dir.join(name);
    one_channel_gltf(&path);
    edit_json(&path, edit);
    path
}

fn refused_with(input: &Path, says: &str, extra: &[&str]) {
    let output = input.with_extension("out.glb");
    assert!(
        !contract(input, &output, extra),
        "{} was accepted",
        input.display()
    );
    let mut args = vec![
        "resample",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let err = stderr(&run(&args));
    assert!(
        err.contains(says),
        "{}: expected {says:?} in {err}",
        input.display()
    );
}

#[test]
fn mutations_are_refused_with_the_place_named() {
    let dir = out_dir("mutations");
    let fox = std::fs::read(testdata("Fox.glb")).unwrap();

    // Truncated GLBs at many lengths, and every cut in the headers.
    for cut in (0..64).chain((64..fox.len()).step_by(7919)) {
        let p = mutated(&dir, &format!("cut{cut}.glb"), &fox[..cut]);
        let output = dir.join(format!("cut{cut}.out.glb"));
        assert!(!contract(&p, &output, &[]) || cut == fox.len());
    }
    // Wrong chunk lengths.
    let mut bad = fox.clone();
    bad[12..16].copy_from_slice(&(u32::MAX - 3).to_le_bytes());
    refused_with(&mutated(&dir, "json-chunk.glb", &bad), "GLB chunk 0", &[]);
    let mut bad = fox.clone();
    bad[8..12].copy_from_slice(&((fox.len() + 100) as u32).to_le_bytes());
    refused_with(&mutated(&dir, "total-length.glb", &bad), "GLB header", &[]);
    // Flipped bytes anywhere: a valid output or a clean refusal, never anything else.
    let mut rng = gltf_resample::internals::SplitMix64::new(99);
    for i in 0..30 {
        let mut bad = fox.clone();
        for _ in 0..4 {
            let at = (rng.next_u64() % fox.len() as u64) as usize;
            bad[at] ^= 1 << (rng.next_u64() % 8);
        }
        let p = mutated(&dir, &format!("flip{i}.glb"), &bad);
        let _ = contract(
            &p,
            &dir.join(format!("flip{i}.out.glb")),
            &["--paths", "all"],
        );
    }

    refused_with(
        &mutated(&dir, "not-json.gltf", b"this is not JSON"),
        "not glTF JSON",
        &[],
    );
    refused_with(
        &edited(&dir, "bad-base64.gltf", |d| {
            d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@".into()
        }),
        "buffer 0: data URI",
        &[],
    );
    refused_with(
        &edited(&dir, "past-buffer.gltf", |d| {
            d["bufferViews"][1]["byteLength"] = 4000.into()
        }),
        "buffer view 1",
        &[],
    );
    refused_with(
        &edited(&dir, "huge-count.gltf", |d| {
            d["accessors"][1]["count"] = 4_000_000_000u64.into()
        }),
        "accessor 1",
        &[],
    );
    refused_with(
        &edited(&dir, "missing-sampler.gltf", |d| {
            d["animations"][0]["channels"][0]["sampler"] = 7.into()
        }),
        "animations[0].channels[0].sampler",
        &[],
    );
    refused_with(
        &edited(&dir, "missing-node.gltf", |d| {
            d["animations"][0]["channels"][0]["target"]["node"] = 9.into()
        }),
        "animations[0].channels[0].target.node",
        &[],
    );
    refused_with(
        &edited(&dir, "count-mismatch.gltf", |d| {
            d["accessors"][0]["count"] = 2.into()
        }),
        "animation 0 \"synthetic\", channel 0",
        &[],
    );
    refused_with(
        &edited(&dir, "escape.gltf", |d| {
            d["buffers"][0]["uri"] = "../secret.bin".into()
        }),
        "URI \"../secret.bin\" refused",
        &[],
    );
    refused_with(
        &edited(&dir, "absolute.gltf", |d| {
            d["buffers"][0]["uri"] = "/etc/passwd".into()
        }),
        "refused",
        &[],
    );
    refused_with(
        &edited(&dir, "scheme.gltf", |d| {
            d["buffers"][0]["uri"] = "http://example.com/x.bin".into()
        }),
        "refused",
        &[],
    );
}

/// A one-channel asset whose key data is `times`, `values` (written as floats).
fn with_keys(dir: &Path, name: &str, times: Vec<f32>, values: Vec<f32>) -> PathBuf {
    let path = dir.join(name);
    synthetic_gltf(
        &path,
        &[
            (times, values, "LINEAR"),
            (vec![0.0, 1.0], vec![0.0; 6], "LINEAR"),
        ],
    );
    path
}

#[test]
fn invalid_animation_data_names_the_channel_or_is_skipped_on_request() {
    let dir = out_dir("invalid_data");
    let cases = [
        (
            "nan-key.gltf",
            vec![0.0, f32::NAN, 2.0],
            vec![0.0; 9],
            "key time 1 is not finite",
        ),
        (
            "inf-value.gltf",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 0.0, f32::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            "value 2 of key 0 is not finite",
        ),
        (
            "duplicate-times.gltf",
            vec![0.0, 1.0, 1.0],
            vec![0.0; 9],
            "key times must increase",
        ),
        (
            "decreasing-times.gltf",
            vec![0.0, 2.0, 1.0],
            vec![0.0; 9],
            "key times must increase",
        ),
    ];
    for (name, times, values, says) in cases {
        let input = with_keys(&dir, name, times, values);
        refused_with(
            &input,
            "animation 0 \"synthetic\", channel 0 (node 0 \"n0\" translation), accessor",
            &[],
        );
        refused_with(&input, says, &[]);
        // --skip-invalid: carried over unchanged, a warning, the other channel resampled.
        let output = dir.join(name.replace(".gltf", ".out.glb"));
        let report = dir.join(name.replace(".gltf", ".json"));
        let o = run(&[
            "resample",
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
            "--skip-invalid",
            "-q",
            "--report",
            report.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stderr(&o).starts_with("warning: animation 0 channel 0: invalid animation data"),
            "{}",
            stderr(&o)
        );
        let r = common::report(&report);
        assert_eq!(r["totals"]["channels_resampled"], 1);
        assert!(r["skipped"][0]["reason"].as_str().unwrap().contains(says));
    }
}

#[test]
fn the_output_never_overwrites_the_inputs_resources() {
    let dir = out_dir("resources");
    // Fox as .gltf with an external `fox.bin`: writing `fox.gltf` next to it would replace
    // the input's own buffer.
    let relaid = dir.join("fox.gltf");
    fox_as_gltf(&relaid);
    let input = dir.join("in.gltf");
    std::fs::rename(&relaid, &input).unwrap();
    let bin_before = std::fs::read(dir.join("fox.bin")).unwrap();
    let o = run(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        dir.join("fox.gltf").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("a file the input reads"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(dir.join("fox.bin")).unwrap(), bin_before);
}

#[test]
fn a_failed_run_keeps_an_existing_output() {
    let dir = out_dir("keep_existing");
    let output = dir.join("good.glb");
    std::fs::write(&output, b"previous good output").unwrap();
    let o = run(&[
        "resample",
        testdata("Fox.glb").to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "--method",
        "hermite",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(std::fs::read(&output).unwrap(), b"previous good output");
}

#[test]
fn fuzz_regressions_end_cleanly() {
    // timeout-16e4a88c.glb: a mutated Fox whose key times span 3413 s; at 30 fps that is
    // ~100 000 samples for each of 60 channels: large but bounded work, which libFuzzer's
    // instrumented build took over 10 s for. It must end in a result or a clean error.
    let dir = out_dir("fuzz_regressions");
    let input = testdata("fuzz-regressions/timeout-16e4a88c.glb");
    let output = dir.join("out.glb");
    let _ = contract(
        &input,
        &output,
        &[
            "--paths",
            "all",
            "--method",
            "monotone",
            "--fps",
            "30",
            "--skip-invalid",
        ],
    );
    let _ = contract(
        &input,
        &dir.join("strict.glb"),
        &["--paths", "all", "--method", "monotone", "--fps", "30"],
    );
}

#[test]
fn world_tolerance_leaves_invalid_channels_to_skip_invalid() {
    // slow-85abc088.glb: a mutated Fox (libFuzzer) whose first two clips have key times
    // that are not finite or do not increase. `--skip-invalid` carries those 42 channels
    // over; the world-space measure then read them as it read the resampled ones, and the
    // run failed on the first. It must bake the other 21 within D.
    let dir = out_dir("fuzz_world_skip");
    let out = dir.join("out.glb");
    let (_, report) = resample_reported_within(
        &testdata("fuzz-regressions/slow-85abc088.glb"),
        &out,
        &[
            "--paths",
            "all",
            "--method",
            "source",
            "--tolerance",
            "world=0.01",
            "--skip-invalid",
            "-q",
        ],
        std::time::Duration::from_secs(120),
    );
    assert_eq!(report["skipped"].as_array().unwrap().len(), 42);
    assert_eq!(report["channels"].as_array().unwrap().len(), 21);
    assert_within_tolerances(&report, "slow-85abc088.glb");
    assert!(report["world"]["error"]["max"].as_f64().unwrap() <= 0.01);
}

#[test]
fn a_small_file_cannot_ask_for_unbounded_output() {
    // 40 channels of 2 keys 10⁷ s apart: at 1 fps each is within the per-channel bound,
    // but together they would be 4·10⁸ samples. Refused before anything is sampled.
    let dir = out_dir("unbounded");
    let input = dir.join("span.gltf");
    let channels: Vec<(Vec<f32>, Vec<f32>, &str)> = (0..40)
        .map(|_| (vec![0.0, 1e7], vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], "LINEAR"))
        .collect();
    synthetic_gltf(&input, &channels);
    let start = std::time::Instant::now();
    refused_with(&input, "samples in all, over the limit", &["--fps", "1"]);
    assert!(start.elapsed().as_secs() < 20, "refused without sampling");
    // One such channel alone is fine.
    let one = dir.join("one.gltf");
    synthetic_gltf(
        &one,
        &[(
            vec![0.0, 1000.0],
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            "LINEAR",
        )],
    );
    assert!(contract(&one, &dir.join("one.glb"), &["--fps", "1"]));
}
