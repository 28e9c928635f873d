//! The command line as a user meets it: exit codes, one-line errors naming file and place,
//! no partial output, `curve` and `inspect`.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use common::*;

fn one_error_line(o: &std::process::Output) -> String {
    let err = stderr(o);
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(err.starts_with("error: "), "{err}");
    err
}

#[test]
fn help_and_version() {
    let o = run(&["--version"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains(env!("CARGO_PKG_VERSION")));
    let o = run(&["resample", "--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("Examples:") && help.contains("--du") && help.contains("blended parabolas")
    );
}

#[test]
fn usage_errors_exit_2() {
    let fox = testdata("Fox.glb");
    let fox = fox.to_str().unwrap();
    for args in [
        vec!["resample", fox, "-o", "x.glb", "--du", "0"],
        vec!["resample", fox, "-o", "x.glb", "--du", "1.5"],
        vec!["resample", fox, "-o", "x.glb", "--du", "NaN"],
        vec!["resample", fox, "-o", "x.glb", "--method", "spline"],
        vec!["resample", fox, "-o", "x.glb", "--paths", "color"],
        vec!["resample", fox, "-o", "x.obj"],
        vec!["resample", fox],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    assert!(!std::path::Path::new("x.glb").exists());
}

#[test]
fn runtime_errors_name_file_and_place_and_leave_no_output() {
    let dir = out_dir("runtime_errors");
    let out = dir.join("out.glb");
    let out_s = out.to_str().unwrap();

    // A method that cannot apply: names the animation, channel and node.
    let o = run(&[
        "resample",
        testdata("Fox.glb").to_str().unwrap(),
        "-o",
        out_s,
        "--method",
        "hermite",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = one_error_line(&o);
    assert!(
        err.contains(
            "Fox.glb: animation 0 \"Survey\", channel 19 (node 4 \"b_Hip_01\" translation)"
        ),
        "{err}"
    );
    assert!(err.contains("CUBICSPLINE"));

    // Missing file, truncated GLB, not glTF at all.
    let truncated = dir.join("truncated.glb");
    std::fs::write(
        &truncated,
        &std::fs::read(testdata("Fox.glb")).unwrap()[..5000],
    )
    .unwrap();
    let junk = dir.join("junk.gltf");
    std::fs::write(&junk, b"{\"asset\": ").unwrap();
    for (input, says) in [
        (dir.join("missing.glb"), "missing.glb: "),
        (truncated, "truncated.glb: GLB header"),
        (junk, "junk.gltf: not glTF JSON"),
    ] {
        let o = run(&["resample", input.to_str().unwrap(), "-o", out_s]);
        assert_eq!(o.status.code(), Some(1));
        let err = one_error_line(&o);
        assert!(err.contains(says), "{err}");
    }

    // Bad animation data: the key count of the output does not match the input.
    let bad = dir.join("bad-counts.gltf");
    synthetic_gltf(&bad, &[(vec![0.0, 1.0, 2.0], vec![0.0; 6], "LINEAR")]);
    let o = run(&["resample", bad.to_str().unwrap(), "-o", out_s]);
    assert_eq!(o.status.code(), Some(1));
    let err = one_error_line(&o);
    assert!(
        err.contains(
            "animation 0 \"synthetic\", channel 0 (node 0 \"n0\" translation), accessor 1"
        ),
        "{err}"
    );

    // Decreasing key times.
    let bad = dir.join("bad-times.gltf");
    synthetic_gltf(&bad, &[(vec![0.0, 2.0, 1.0], vec![0.0; 9], "LINEAR")]);
    let o = run(&["resample", bad.to_str().unwrap(), "-o", out_s]);
    let err = one_error_line(&o);
    assert!(
        err.contains("accessor 0: key times must increase: key 1 is at 2 s, key 2 at 1 s"),
        "{err}"
    );
    // Times too tiny for plain decimals are given in scientific notation.
    synthetic_gltf(&bad, &[(vec![0.0, 2.5e-40, 1e-41], vec![0.0; 9], "LINEAR")]);
    let o = run(&["resample", bad.to_str().unwrap(), "-o", out_s]);
    let err = one_error_line(&o);
    assert!(
        err.contains("key 1 is at 2.5e-40 s, key 2 at 1e-41 s"),
        "{err}"
    );

    // Writing over the input is refused and the input is untouched.
    let copy = dir.join("copy.glb");
    std::fs::copy(testdata("Fox.glb"), &copy).unwrap();
    let o = run(&[
        "resample",
        copy.to_str().unwrap(),
        "-o",
        copy.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(one_error_line(&o).contains("is the input file"));
    assert_eq!(
        std::fs::read(&copy).unwrap(),
        std::fs::read(testdata("Fox.glb")).unwrap()
    );

    // Nothing was written by any failed run, not even a temporary file.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(!out.exists(), "partial output");
    assert!(
        left.iter().all(|n| !n.to_string_lossy().contains(".tmp")),
        "{left:?}"
    );
}

#[test]
fn quiet_prints_nothing() {
    let dir = out_dir("quiet");
    let out = dir.join("q.glb");
    let o = resample_ok(
        &[testdata("BoxAnimated.gltf").to_str().unwrap(), "-q"],
        &out,
    );
    assert!(o.stderr.is_empty() && o.stdout.is_empty());
}

/// With `--quiet` and no `--report` nobody sees the errors, so they are not measured
/// (most of the work); the output must not change, and `--report` still gets them measured.
#[test]
fn quiet_runs_write_the_same_file_and_measure_only_for_a_report() {
    let dir = out_dir("quiet-measure");
    let fox = testdata("Fox.glb");
    let args = [
        fox.to_str().unwrap(),
        "--method",
        "cm",
        "--paths",
        "all",
        "--du",
        "0.25",
        "-q",
    ];
    let unseen = dir.join("unseen.glb");
    resample_ok(&args, &unseen);
    let reported = dir.join("reported.glb");
    let (o, report) = resample_reported(&fox, &reported, &args[1..]);
    assert!(o.stderr.is_empty() && o.stdout.is_empty());
    assert_eq!(
        std::fs::read(&unseen).unwrap(),
        std::fs::read(&reported).unwrap()
    );
    let channels = report["channels"].as_array().unwrap();
    let measured = |field: &str| {
        channels
            .iter()
            .filter(|c| c[field]["max"].as_f64().unwrap() > 0.0)
            .count()
    };
    // cm moves every channel off its LINEAR source, and baking at ΔU 0.25 costs something.
    assert_eq!(measured("deviation_from_source"), channels.len());
    assert_eq!(measured("baking_error"), channels.len());
}

/// The summary's table ranks the channels by what the user should look at first: with
/// `--method source` nothing deviates, so by the baking error, largest first.
#[test]
fn the_summary_ranks_channels_by_baking_error_when_none_deviates() {
    let dir = out_dir("summary-rank");
    let o = resample_ok(
        &[
            testdata("Fox.glb").to_str().unwrap(),
            "--method",
            "source",
            "--paths",
            "all",
            "--du",
            "0.25",
        ],
        &dir.join("fox.glb"),
    );
    // The summary goes to stderr, so that stdout stays free for pipes.
    let text = stderr(&o);
    assert!(text.contains("channels that baking changed most"), "{text}");
    // The "bake max" column of the table rows, in order.
    let bake: Vec<f64> = text
        .lines()
        .filter(|l| l.contains(" LINEAR "))
        .map(|l| l.split_whitespace().rev().nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(bake.len(), 20, "{text}");
    assert!(bake.windows(2).all(|w| w[0] >= w[1]), "{bake:?}");
}

fn curve_stdin(args: &[&str], input: &str) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
        .arg("curve")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn curve_interpolates_a_series_with_the_papers_formulas() {
    // Blended parabolas on 4 points at ΔU = 0.5, worked out by hand from eq. 14:
    // R_0 through (0, 0), (0.5, 2), (1, 1): R_0(w) = 7w - 6w²; R_1 through 2, 1, 3:
    // R_1(w) = 2 - 5w + 6w². Segment 0 at u = 0.5: R_0(0.25) = 1.375.
    // Segment 1 at u = 0.5: 0.5 R_0(0.75) + 0.5 R_1(0.25) = 0.5·1.875 + 0.5·1.125 = 1.5.
    // Segment 2 at u = 0.5: R_1(0.75) = 1.625.
    let o = curve_stdin(
        &["--method", "bp", "--du", "0.5"],
        "t,y\n0,0\n1,2\n2,1\n3,3\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "t,y", "header kept");
    let y: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(y, vec![0.0, 1.375, 2.0, 1.5, 1.0, 1.625, 3.0]);

    // CM1/2 with eq. 10's end tangent: T_0 = (P1 - (P2 - P1) - P0)/2 = 1.5, T_1 = (1 - 0)/2 = 0.5
    // on 0, 2, 1: segment 0 at u = 0.5 is 0.5·0 + 0.5·2 + 0.125·1.5 - 0.125·0.5 = 1.125.
    let o = curve_stdin(&["--method", "cm", "--du", "0.5"], "0\n2\n1\n");
    let y: Vec<f64> = String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(y[1], 1.125);
    assert_eq!(y.len(), 5);

    // File in, file out, and a bad cell.
    let dir = out_dir("curve");
    let input = dir.join("econ.csv");
    std::fs::write(&input, "1.5,2\n2.5,3\n4,1\n").unwrap();
    let out = dir.join("out.csv");
    let o = run(&[
        "curve",
        input.to_str().unwrap(),
        "--method",
        "cmp",
        "--du",
        "0.1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 21);
    std::fs::write(&input, "1,2\n3,x\n").unwrap();
    let o = run(&["curve", input.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(one_error_line(&o).contains("econ.csv: line 2, column 2"));
    let o = curve_stdin(&["--method", "source"], "0\n1\n");
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn inspect_lists_animations_and_channels() {
    let o = run(&["inspect", testdata("Fox.glb").to_str().unwrap()]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("3 animations, 63 channels"), "{text}");
    for name in ["\"Survey\"", "\"Walk\"", "\"Run\""] {
        assert!(text.contains(name));
    }
    assert!(text.contains("b_Hip_01") && text.contains("rotation") && text.contains("LINEAR"));
}

#[test]
fn the_validator_harness_catches_a_broken_file() {
    // A sampler whose output count does not match its input: the validator must say so,
    // or the other tests' "zero errors" would mean nothing.
    let dir = out_dir("validator_harness");
    let bad = dir.join("bad.gltf");
    synthetic_gltf(&bad, &[(vec![0.0, 1.0, 2.0], vec![0.0; 6], "LINEAR")]);
    let o = validator(&[&bad]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout)
        .contains("ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT"));
}
