//! Hostile surroundings: files and folders crafted around the tool, signals, concurrent runs.
//! Each test is a case that was seen to lose data, read what it must not, hang or die: the
//! run must write only what it was asked to, read only the asset's own regular files, end
//! every failure in one `error:` line with exit status 1 (or 128 + the signal), and leave
//! nothing behind.

mod common;

use std::os::unix::fs::{symlink, FileTypeExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Asserts that `args` fail with exit status 1 and one `error:` line containing `says`.
fn fails_with(args: &[&str], says: &str) {
    let o = run(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(says),
        "{args:?}: {err}"
    );
}

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
}

/// A big animated asset (1 MiB or more, so that it is mapped, and slow enough to interrupt
/// in a debug build), made by `tools/make_big_anim.py`.
fn big_asset(dir: &Path, keys: u32) -> PathBuf {
    let path = dir.join(format!("big{keys}.glb"));
    let tool = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/make_big_anim.py");
    let made = Command::new("python3")
        .args([
            s(&tool),
            s(&path),
            "--nodes",
            "100",
            "--keys",
            &keys.to_string(),
        ])
        .status()
        .expect("python3 runs");
    assert!(made.success());
    path
}

#[test]
fn no_output_may_be_an_input_or_another_output() {
    let dir = out_dir("hostile_inputs");
    let fox = dir.join("in.glb");
    std::fs::copy(testdata("Fox.glb"), &fox).unwrap();
    let before = std::fs::read(&fox).unwrap();
    let out = dir.join("o.glb");
    // The report over the input.
    fails_with(
        &["resample", s(&fox), "-o", s(&out), "--report", s(&fox)],
        "is the input file",
    );
    assert_eq!(std::fs::read(&fox).unwrap(), before);
    // The report over the input's external buffer, through another spelling of its path.
    let gltf = dir.join("fox.gltf");
    fox_as_gltf(&gltf);
    let bin_before = std::fs::read(dir.join("fox.bin")).unwrap();
    let other_spelling = dir.join(".").join("fox.bin");
    fails_with(
        &[
            "resample",
            s(&gltf),
            "-o",
            s(&out),
            "--report",
            s(&other_spelling),
        ],
        "a file the input reads",
    );
    assert_eq!(std::fs::read(dir.join("fox.bin")).unwrap(), bin_before);
    // A hard link to the input is the input.
    let linked = dir.join("linked.json");
    std::fs::hard_link(&fox, &linked).unwrap();
    fails_with(
        &["resample", s(&fox), "-o", s(&out), "--report", s(&linked)],
        "is the input file",
    );
    // Two outputs of one run.
    let same = dir.join("r.glb");
    fails_with(
        &["resample", s(&fox), "-o", s(&same), "--report", s(&same)],
        "are the same file",
    );
    let x = dir.join("x.gltf");
    fails_with(
        &[
            "resample",
            s(&fox),
            "-o",
            s(&x),
            "--report",
            s(&dir.join("x.bin")),
        ],
        "are the same file",
    );
    // compare's files and curve's output.
    fails_with(
        &["compare", s(&fox), "--repetitions", "1", "--json", s(&fox)],
        "is the input file",
    );
    fails_with(
        &[
            "compare",
            s(&gltf),
            "--repetitions",
            "1",
            "--html",
            s(&dir.join("fox.bin")),
        ],
        "a file the input reads",
    );
    let csv = dir.join("points.csv");
    std::fs::write(&csv, "0,0\n1,2\n2,1\n").unwrap();
    fails_with(&["curve", s(&csv), "-o", s(&csv)], "is the input file");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "0,0\n1,2\n2,1\n");
    assert_eq!(std::fs::read(&fox).unwrap(), before);
    for name in ["o.glb", "r.glb", "x.gltf", "x.bin"] {
        assert!(!dir.join(name).exists(), "{name} was written");
    }
}

#[test]
fn every_output_is_checked_before_any_is_written() {
    let dir = out_dir("hostile_checked_first");
    let out = dir.join("o.glb");
    let folder = dir.join("a-folder");
    std::fs::create_dir(&folder).unwrap();
    // A symlink to a device is not replaced either: neither written through nor swapped for
    // a file.
    let device_link = dir.join("to-null");
    symlink("/dev/null", &device_link).unwrap();
    let fox = testdata("Fox.glb");
    for report in [&folder, &device_link] {
        let args = ["resample", s(&fox), "-o", s(&out), "--report", s(report)];
        fails_with(&args, "is not a regular file");
        assert!(
            !out.exists(),
            "the output was renamed into place before the report failed"
        );
    }
    assert!(std::fs::symlink_metadata(&device_link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(listing(&dir), ["a-folder", "to-null"]);
}

#[test]
fn a_dash_writes_to_standard_output() {
    let dir = out_dir("hostile_stdout");
    let out = dir.join("o.glb");
    let o = run(&[
        "resample",
        s(&testdata("Fox.glb")),
        "-o",
        s(&out),
        "--report",
        "-",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        report["output"]["bytes"],
        std::fs::metadata(&out).unwrap().len()
    );
    assert!(!dir.join("-").exists());
    let csv = dir.join("points.csv");
    std::fs::write(&csv, "0,0\n1,2\n2,1\n3,3\n").unwrap();
    let o = run(&[
        "curve",
        s(&csv),
        "--method",
        "linear",
        "--du",
        "0.5",
        "-o",
        "-",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 7);
    assert!(!dir.join("-").exists());
}

#[test]
fn a_planted_symlink_cannot_redirect_the_temporary_file() {
    let dir = out_dir("hostile_planted");
    let input = big_asset(&dir, 3000);
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let out = dir.join("out.glb");
    let mut child = binary()
        .args([
            "resample",
            s(&input),
            "-o",
            s(&out),
            "--paths",
            "all",
            "--fps",
            "30",
            "-q",
        ])
        .spawn()
        .unwrap();
    // The name the temporary file once had, planted while the run reads its input.
    let planted = dir.join(format!(".out.glb.{}.tmp", child.id()));
    symlink(&victim, &planted).unwrap();
    assert!(child.wait().unwrap().success());
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(&planted)
        .unwrap()
        .file_type()
        .is_symlink());
    validate(&[&out]);
}

#[test]
fn a_long_output_name_that_fits_is_written() {
    let dir = out_dir("hostile_long_name");
    let name = format!("{}.glb", "a".repeat(251 - 4));
    let out = dir.join(&name);
    let o = run(&["resample", s(&testdata("Fox.glb")), "-o", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(listing(&dir), [name]);
}

/// Starts baking every path of `input` by `source` at 120 fps into `out`, its stderr piped.
fn start_big_bake(input: &Path, out: &Path) -> std::process::Child {
    binary()
        .args([
            "resample",
            s(input),
            "-o",
            s(out),
            "--paths",
            "all",
            "--method",
            "source",
        ])
        .args(["--fps", "120"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn signals_end_the_run_cleanly_and_leave_nothing() {
    let dir = out_dir("hostile_signals");
    let input = big_asset(&dir, 3000);
    for (signal, code) in [("INT", 130), ("TERM", 143), ("HUP", 129), ("KILL", -1)] {
        let child = start_big_bake(&input, &dir.join("out.glb"));
        std::thread::sleep(Duration::from_millis(300));
        let sent = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        if code > 0 {
            assert_eq!(o.status.code(), Some(code), "SIG{signal}: {err}");
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(err.starts_with("error: interrupted by SIG"), "{err}");
        } else {
            assert_eq!(o.status.code(), None, "killed");
        }
        // Nothing of the run's is left: no output, no temporary file holding its room.
        assert_eq!(listing(&dir), ["big3000.glb"], "after SIG{signal}");
    }
}

#[test]
fn a_mapped_input_cut_short_ends_in_one_error_line() {
    let dir = out_dir("hostile_truncated");
    let input = big_asset(&dir, 3000);
    let out = dir.join("out.glb");
    let child = start_big_bake(&input, &out);
    std::thread::sleep(Duration::from_millis(200));
    std::fs::OpenOptions::new()
        .write(true)
        .open(&input)
        .unwrap()
        .set_len(0)
        .unwrap();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    // Read before the cut: a clean result. Cut while being read: one line, exit 1.
    if !o.status.success() {
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with("error: ") && err.contains("big3000.glb"),
            "{err}"
        );
        assert!(!out.exists());
    }
    assert_eq!(listing(&dir).len(), 1 + usize::from(o.status.success()));
}

#[test]
fn concurrent_runs_never_mix_their_outputs() {
    let dir = out_dir("hostile_concurrent");
    let (out, report) = (dir.join("o.glb"), dir.join("o.json"));
    let fox = testdata("Fox.glb");
    for _ in 0..15 {
        let children: Vec<_> = ["0.1", "0.5"]
            .iter()
            .map(|du| {
                binary()
                    .args(["resample", s(&fox), "-o", s(&out), "--report", s(&report)])
                    .args(["--paths", "all", "--du", du, "--no-sync", "-q"])
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut child in children {
            assert!(child.wait().unwrap().success());
        }
        // The report is the one of the run whose output is in place.
        let r = common::report(&report);
        assert_eq!(r["output"]["bytes"], std::fs::metadata(&out).unwrap().len());
    }
    assert_eq!(listing(&dir), ["o.glb", "o.json"]);
}

#[test]
fn resources_are_only_the_assets_own_regular_files() {
    let dir = out_dir("hostile_reads");
    let asset_dir = dir.join("asset");
    std::fs::create_dir(&asset_dir).unwrap();
    let gltf = asset_dir.join("anim.gltf");
    std::fs::copy(testdata("animations_external.gltf"), &gltf).unwrap();
    let bin = asset_dir.join("animations_external.bin");
    let secret = dir.join("secret.bin");
    std::fs::copy(testdata("animations_external.bin"), &secret).unwrap();
    let out = dir.join("o.glb");
    let resample = ["resample", s(&gltf), "-o", s(&out), "-q"];
    // A symlink out of the folder, to a file and to a device.
    symlink(&secret, &bin).unwrap();
    fails_with(&resample, "outside the asset's folder");
    std::fs::remove_file(&bin).unwrap();
    symlink("/dev/zero", &bin).unwrap();
    fails_with(&resample, "outside the asset's folder");
    std::fs::remove_file(&bin).unwrap();
    // A subfolder that is a symlink elsewhere.
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    std::fs::copy(&secret, elsewhere.join("animations_external.bin")).unwrap();
    symlink(&elsewhere, asset_dir.join("sub")).unwrap();
    let text = std::fs::read_to_string(testdata("animations_external.gltf")).unwrap();
    let nested = asset_dir.join("nested.gltf");
    std::fs::write(
        &nested,
        text.replace(
            "\"animations_external.bin\"",
            "\"sub/animations_external.bin\"",
        ),
    )
    .unwrap();
    fails_with(
        &["resample", s(&nested), "-o", s(&out), "-q"],
        "outside the asset's folder",
    );
    // A FIFO with no writer is refused at once, not waited on.
    let fifo = Command::new("mkfifo").arg(&bin).status().unwrap();
    assert!(fifo.success());
    assert!(std::fs::metadata(&bin).unwrap().file_type().is_fifo());
    let start = Instant::now();
    fails_with(&resample, "not a regular file");
    assert!(start.elapsed() < Duration::from_secs(30));
    // A device as the input itself.
    fails_with(
        &["resample", "/dev/zero", "-o", s(&out), "-q"],
        "not a regular file",
    );
    assert!(!out.exists());
    // Nor as any other file a command reads: `view`'s report, `curve`'s points (the FIFO
    // among them, refused at once).
    let page = dir.join("page.html");
    let fox = testdata("Fox.glb");
    for report in ["/dev/zero", s(&bin)] {
        let start = Instant::now();
        fails_with(
            &["view", s(&fox), "-o", s(&page), "--report", report],
            "not a regular file",
        );
        assert!(start.elapsed() < Duration::from_secs(30));
    }
    fails_with(&["curve", "/dev/zero", "--du", "0.5"], "not a regular file");
    assert!(!page.exists());
}

#[test]
fn batch_mode_does_not_follow_symlinked_folders() {
    let dir = out_dir("hostile_batch_loop");
    let tree = dir.join("tree");
    std::fs::create_dir(&tree).unwrap();
    std::fs::copy(testdata("BoxAnimated.gltf"), tree.join("box.gltf")).unwrap();
    symlink(".", tree.join("x")).unwrap();
    symlink("..", tree.join("y")).unwrap();
    let out = dir.join("out");
    let o = run_within(
        &["resample", s(&tree), "-o", s(&out), "-q"],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(listing(&out), ["box.bin", "box.gltf"]);
}

/// `asset` edited by `edit`, resampled: refused with one `error:` line that says `says`,
/// nothing written.
fn edited_asset_fails(
    test: &str,
    asset: &str,
    edit: impl FnOnce(&mut serde_json::Value),
    says: &str,
) {
    let dir = out_dir(test);
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(testdata(asset)).unwrap()).unwrap();
    edit(&mut doc);
    let path = dir.join(asset);
    std::fs::write(&path, doc.to_string()).unwrap();
    let out = dir.join("o.glb");
    fails_with(
        &["resample", s(&path), "-o", s(&out), "--paths", "all"],
        says,
    );
    assert!(!out.exists());
}

#[test]
fn indices_past_32_bits_are_errors() {
    for (name, edit) in [
        ("node", "/animations/0/channels/0/target/node"),
        ("sampler", "/animations/0/channels/0/sampler"),
        ("input", "/animations/0/samplers/0/input"),
    ] {
        edited_asset_fails(
            &format!("hostile_wide_indices_{name}"),
            "AnimatedTriangle.gltf",
            |doc| *doc.pointer_mut(edit).unwrap() = serde_json::json!(4_294_967_296u64),
            "is an index of 2^32 or more",
        );
    }
}

#[test]
fn a_buffer_view_past_every_buffer_is_an_error_however_large_its_numbers() {
    // Offsets and lengths near 2^64 (which a sum would wrap) are refused, naming the view.
    let huge = serde_json::json!({"buffer": 0, "byteOffset": 1u64 << 63, "byteLength": 1u64 << 63});
    edited_asset_fails(
        "hostile_huge_view",
        "BoxAnimated.gltf",
        |doc| doc["bufferViews"].as_array_mut().unwrap().push(huge),
        // BoxAnimated has 5 views: the new one is view 5.
        "buffer view 5: bytes 9223372036854775808..",
    );
}

#[test]
fn an_accessor_count_past_its_view_is_an_error_however_large() {
    // A strided view and a count whose byte span passes 2^64: BoxAnimated's first
    // sampler's output is accessor 7, over view 3.
    edited_asset_fails(
        "hostile_huge_count",
        "BoxAnimated.gltf",
        |doc| {
            assert_eq!(doc["animations"][0]["samplers"][0]["output"], 7);
            doc["bufferViews"][3]["byteStride"] = 252.into();
            doc["accessors"][7]["count"] = 100_000_000_000_000_000u64.into();
        },
        "accessor 7: needs 18446744073709551615 bytes",
    );
}

#[test]
fn a_curve_that_leaves_f32_is_an_error_naming_the_channel() {
    let dir = out_dir("hostile_overflow");
    let input = dir.join("huge.gltf");
    let big = 3.4e38f32;
    let values = vec![
        big, big, big, -big, -big, -big, big, big, big, -big, -big, -big,
    ];
    synthetic_gltf(&input, &[(vec![0.0, 1.0, 2.0, 3.0], values, "LINEAR")]);
    let out = dir.join("o.glb");
    fails_with(
        &["resample", s(&input), "-o", s(&out), "--method", "cm"],
        "leaves the range of f32",
    );
    assert!(!out.exists());
    // `linear` stays within its keys: written, and every value finite.
    let o = run(&[
        "resample",
        s(&input),
        "-o",
        s(&out),
        "--method",
        "linear",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tracks(&out)
        .iter()
        .all(|t| t.values.iter().all(|v| v.is_finite())));
}

#[test]
fn names_and_paths_reach_the_terminal_escaped_and_short() {
    let dir = out_dir("hostile_printing");
    let input = dir.join("named.gltf");
    one_channel_gltf(&input);
    edit_json(&input, |doc| {
        doc["nodes"][0]["name"] = serde_json::json!("evil\u{1b}[2J\r\nname");
        doc["animations"][0]["name"] = serde_json::json!("x".repeat(1_000_000));
    });
    let o = run(&["resample", s(&input), "-o", s(&dir.join("o.glb"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stderr(&o);
    assert!(
        !table.contains('\u{1b}') && !table.contains('\r'),
        "{table:?}"
    );
    assert!(table.contains("evil\\u{1b}[2J\\r\\n"), "{table}");
    assert!(table.len() < 10_000, "{} characters", table.len());
    // A newline in a path does not split the error line; a huge value is cut short.
    let odd = dir.join("odd\nname.gltf");
    std::fs::write(&odd, "{\"asset\": [").unwrap();
    let o = run(&["resample", s(&odd), "-o", s(&dir.join("p.glb"))]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(err.contains("odd\\nname.gltf"), "{err}");
    // An error naming the animation (its name a megabyte long): decreasing key times.
    let bad = dir.join("bad.gltf");
    synthetic_gltf(&bad, &[(vec![0.0, 2.0, 1.0], vec![0.0; 9], "LINEAR")]);
    edit_json(&bad, |doc| {
        doc["animations"][0]["name"] = serde_json::json!("y".repeat(1_000_000));
    });
    let o = run(&["resample", s(&bad), "-o", s(&dir.join("q.glb"))]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(err.lines().count(), 1);
    assert!(err.len() < 2_000, "{} characters", err.len());
    assert!(err.contains("key times must increase"), "{err}");
}

#[test]
fn a_resource_named_many_times_is_read_and_written_once() {
    let dir = out_dir("hostile_repeated");
    let gltf = dir.join("fox.gltf");
    fox_as_gltf(&gltf);
    let bin_len = std::fs::metadata(dir.join("fox.bin")).unwrap().len();
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&gltf).unwrap()).unwrap();
    // One image file named by 200 images, and 2 000 more views over the whole buffer,
    // each used by an accessor so that it is kept.
    std::fs::write(
        dir.join("tex.png"),
        [&b"\x89PNG\r\n\x1a\n"[..], &[0u8; 100_000]].concat(),
    )
    .unwrap();
    doc["images"] = serde_json::json!((0..200)
        .map(|_| serde_json::json!({"uri": "tex.png"}))
        .collect::<Vec<_>>());
    let views = doc["bufferViews"].as_array_mut().unwrap();
    let first_new = views.len();
    for _ in 0..2000 {
        views.push(serde_json::json!({"buffer": 0, "byteLength": bin_len}));
    }
    let accessors = doc["accessors"].as_array_mut().unwrap();
    for v in first_new..first_new + 2000 {
        accessors.push(serde_json::json!({"bufferView": v, "componentType": 5121, "count": 1, "type": "SCALAR"}));
    }
    let input = dir.join("many.gltf");
    std::fs::write(&input, doc.to_string()).unwrap();
    let out = dir.join("out.glb");
    let o = run(&["resample", s(&input), "-o", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let written = std::fs::metadata(&out).unwrap().len();
    // The buffer and the image once each, plus the JSON and the new samples.
    assert!(
        written < 2 * (bin_len + 100_008) + 2_000_000,
        "{written} bytes"
    );
}

#[test]
fn a_reader_that_goes_away_ends_the_output_quietly() {
    // `inspect big.gltf | head -1`: the pipe closes while the listing is written. The
    // run ends with exit 0 and nothing on stderr, not a panic.
    let dir = out_dir("hostile_closed_pipe");
    let input = dir.join("many.gltf");
    let o = Command::new("python3")
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/make_many_animations.py"))
        .args(["20000", s(&input)])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", stderr(&o));
    for args in [
        vec!["inspect", s(&input)],
        vec!["diff", s(&input), s(&input), "--json", "-"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
}

/// The peak memory (resident set, bytes) of the binary run with `args`, and whether it
/// succeeded: its own, as a fresh `python3` that runs it reads it from its children's
/// usage. (Spawned from this process, the binary's peak would count the test harness's:
/// Linux carries the high-water mark of the address space that `exec` replaces, which
/// `vfork` shares with the parent, into the new program's. From python3 that is a few
/// megabytes, the same for every run.)
fn peak_memory(args: &[&str]) -> (u64, bool) {
    let script = "import resource, subprocess, sys\n\
        run = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)\n\
        print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, run.returncode)";
    let o = Command::new("python3")
        .args(["-c", script, env!("CARGO_BIN_EXE_gltf-resample")])
        .args(args)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let (kib, status) = out.trim().split_once(' ').expect("peak and status");
    (kib.parse::<u64>().expect("KiB") * 1024, status == "0")
}

#[test]
fn a_huge_name_is_held_a_few_times_not_once_a_copy() {
    // One node named with 20 MB, resampled with a report (which names it) and the summary
    // table: the peak memory beyond that of the same file with a short name is at most 2.5
    // times the name's size (the file's text while it is read and the document, then the
    // document and the name shared by the report's rows; the output's and the report's
    // texts are written as they are made, the table shows a few characters).
    let dir = out_dir("hostile_huge_name");
    let size = 20_000_000;
    let mut peaks = Vec::new();
    for (file, length) in [("short.gltf", 1), ("huge.gltf", size)] {
        let input = dir.join(file);
        one_channel_gltf(&input);
        edit_json(&input, |doc| {
            doc["nodes"][0]["name"] = serde_json::json!("n".repeat(length))
        });
        let (out, report) = (dir.join("o.glb"), dir.join("r.json"));
        let (peak, ok) = peak_memory(&[
            "resample",
            s(&input),
            "-o",
            s(&out),
            "--report",
            s(&report),
            "--no-sync",
        ]);
        assert!(ok, "{file}");
        peaks.push(peak);
    }
    let beyond = peaks[1].saturating_sub(peaks[0]);
    assert!(
        beyond as f64 <= 2.5 * size as f64,
        "{beyond} bytes more for a {size}-byte name ({:.1} times)",
        beyond as f64 / size as f64
    );
}

#[test]
fn a_node_cycle_cannot_hang_the_world_space_error() {
    // The spec forbids cycles in the node tree; a file with one (the animated node its own
    // grandparent, and the validator corpus's two node loops) once hung
    // `--tolerance world=D`, which walks up the tree (`diff --shell` does too). Its nodes
    // now count as roots: the runs end, and promptly.
    let dir = out_dir("hostile_node_cycle");
    let input = dir.join("cycle.gltf");
    one_channel_gltf(&input);
    edit_json(&input, |doc| {
        doc["nodes"][0]["children"] = serde_json::json!([1]);
        doc["nodes"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"children": [0], "translation": [1.0, 0.0, 0.0]}));
    });
    let corpus = testdata("validator-tests/base/data/node");
    let out = dir.join("o.glb");
    for input in [
        input,
        corpus.join("node_loop.gltf"),
        corpus.join("node_loop_scene.gltf"),
    ] {
        for args in [
            vec![
                "resample",
                s(&input),
                "-o",
                s(&out),
                "--paths",
                "all",
                "--tolerance",
                "world=0.01",
            ],
            vec!["diff", s(&input), s(&input), "--shell", "1"],
        ] {
            // The run takes milliseconds.
            let o = run_within(&args, Duration::from_secs(60));
            assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        }
    }
}
