//! `view A [B]`: the page, opened in a real browser (headless Chromium with software WebGL,
//! driven by `tests/interop/view.mjs`), reports from its own `view-state` element that both
//! files loaded, that time advances, that it plots as many points as it was given and
//! exactly the maxima that `diff` and the report measure, and that a screenshot shows
//! something in both halves. The test fails, never skips, without a browser.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;
use serde_json::{json, Value};

/// The JSON the page carries in its element `id`.
fn page_json(page: &Path, id: &str) -> Value {
    let html = std::fs::read_to_string(page).unwrap();
    let open = format!("<script type=\"application/json\" id=\"{id}\">");
    let start = html.find(&open).unwrap() + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

/// The largest `error.max` per path over `rows` of animation `animation`, read by `max`.
fn max_by_path(rows: &Value, animation: u64, max: impl Fn(&Value) -> f64) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for r in rows.as_array().unwrap() {
        if r["animation"].as_u64() != Some(animation) || r.get("skipped").is_some() {
            continue;
        }
        let e = out
            .entry(r["path"].as_str().unwrap().to_string())
            .or_insert(0.0f64);
        *e = e.max(max(r));
    }
    out
}

fn assert_same_maxima(page: &Value, measured: &BTreeMap<String, f64>, what: &str) {
    let shown: BTreeMap<String, f64> = page
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, v)| (k.clone(), v.as_f64().unwrap()))
        .collect();
    assert_eq!(
        shown.keys().collect::<Vec<_>>(),
        measured.keys().collect::<Vec<_>>(),
        "paths plotted and {what}"
    );
    for (path, m) in measured {
        let p = shown[path];
        // The page's points are the measure's own, its maximum refined as the measure
        // refines it: equal but for rounding.
        assert!(
            (p - m).abs() <= 1e-6 * m + 1e-9,
            "{path}: page plots {p}, {what} {m}"
        );
    }
}

/// Runs the browser on `jobs` and returns one result per job.
fn browse(dir: &Path, jobs: Value) -> Vec<Value> {
    let interop = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/interop");
    assert!(
        interop.join("node_modules/playwright-core").is_dir(),
        "playwright-core is not installed: run `bash tools/setup.sh` (see README)"
    );
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    assert!(
        Path::new(&chromium).exists(),
        "no Chromium at {chromium}: run `bash tools/setup.sh` (see README)"
    );
    let jobs_path = dir.join("jobs.json");
    std::fs::write(&jobs_path, jobs.to_string()).unwrap();
    let o = Command::new("node")
        .arg(interop.join("view.mjs"))
        .arg(&jobs_path)
        .output()
        .expect("node runs");
    assert!(
        o.status.success(),
        "view.mjs failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

struct Case {
    page: PathBuf,
    diff: Option<Value>,
    report: Option<Value>,
}

/// `resample A -o B EXTRA --report`, then `diff A B --json` and `view A B -o page`.
fn case(dir: &Path, input: &Path, name: &str, extra: &[&str]) -> Case {
    let b = dir.join(format!("{name}.glb"));
    let report_path = dir.join(format!("{name}.json"));
    let mut args = vec![
        "resample",
        s(input),
        "-o",
        s(&b),
        "--report",
        s(&report_path),
    ];
    args.extend_from_slice(extra);
    ok(&args);
    let diff: Value = serde_json::from_str(&ok(&["diff", s(input), s(&b), "--json", "-"])).unwrap();
    let page = dir.join(format!("{name}.html"));
    ok(&[
        "view",
        s(input),
        s(&b),
        "--report",
        s(&report_path),
        "-o",
        s(&page),
    ]);
    Case {
        page,
        diff: Some(diff),
        report: Some(report(&report_path)),
    }
}

#[test]
fn the_page_plays_both_files_and_plots_the_measured_error_in_a_browser() {
    let dir = out_dir("view_browser");
    let fox = case(
        &dir,
        &testdata("Fox.glb"),
        "fox",
        &["--method", "source", "--fps", "30", "--paths", "all"],
    );
    let morph = case(
        &dir,
        &testdata("MorphStressTest.gltf"),
        "morph",
        &["--method", "cm", "--du", "0.25", "--paths", "weights"],
    );
    // No meshes: the node hierarchy is drawn as a skeleton.
    let bones = case(
        &dir,
        &testdata("linear_jitter.glb"),
        "bones",
        &["--method", "cm", "--du", "0.5", "--paths", "all"],
    );
    // A compressed by gltfpack (EXT_meshopt_compression), decoded by three.js's decoder
    // that the page carries.
    let meshopt = case(
        &dir,
        &testdata("fox_meshopt.glb"),
        "meshopt",
        &["--method", "source", "--tolerance", "--paths", "all"],
    );
    // A alone, a .gltf whose buffer is a file beside it.
    let alone = Case {
        page: dir.join("alone.html"),
        diff: None,
        report: None,
    };
    ok(&[
        "view",
        s(&testdata("animations_external.gltf")),
        "-o",
        s(&alone.page),
    ]);
    // compare's page: the same page, A playing, the methods ranked under it.
    let compare = Case {
        page: dir.join("compare.html"),
        diff: None,
        report: None,
    };
    ok(&[
        "compare",
        s(&testdata("Fox.glb")),
        "--repetitions",
        "1",
        "--html",
        s(&compare.page),
    ]);

    let shot = |name: &str| Value::from(s(&dir.join(name)).to_string());
    let jobs = json!([
        {"page": fox.page, "waits": [600, 2600], "screenshot": shot("fox.png"), "click": true},
        {"page": morph.page, "waits": [800], "screenshot": shot("morph.png")},
        {"page": bones.page, "waits": [800], "screenshot": shot("bones.png")},
        {"page": meshopt.page, "waits": [800], "screenshot": shot("meshopt.png")},
        {"page": alone.page, "waits": [500]},
        {"page": fox.page, "waits": [500], "webgl": false},
        {"page": compare.page, "waits": [500], "screenshot": shot("compare.png")},
    ]);
    let results = browse(&dir, jobs);

    for (result, case) in results
        .iter()
        .zip([&fox, &morph, &bones, &meshopt, &alone, &fox, &compare])
    {
        let name = case.page.display();
        assert_eq!(result["console"], json!([]), "{name}: console errors");
        assert_eq!(
            result["requests"],
            json!([]),
            "{name}: fetched from outside the page"
        );
        let data = page_json(&case.page, "view-data");
        let files = data["files"].as_array().unwrap().len();
        for state in result["runs"].as_array().unwrap() {
            assert_eq!(state["errors"], json!([]), "{name}: {state}");
            assert_eq!(state["loaded"], json!(vec![true; files]), "{name}: {state}");
            let clip = &data["clips"][0];
            assert_eq!(state["clip"], clip["name"], "{name}");
            // As many points as the page was given for the clip shown.
            let given: u64 = clip["series"]
                .as_object()
                .unwrap()
                .values()
                .map(|s| s["t"].as_array().unwrap().len() as u64)
                .sum();
            assert_eq!(state["error_points"].as_u64(), Some(given), "{name}");
            if let (Some(diff), Some(report)) = (&case.diff, &case.report) {
                assert!(given > 0, "{name}: nothing plotted");
                let from_diff = max_by_path(&diff["channels"], 0, |r| {
                    r["error"]["max"].as_f64().unwrap()
                });
                assert_same_maxima(&state["max_error"], &from_diff, "diff reports");
                // B baked from A by `--method source`: the report's baking error is the
                // same measure of the same thing.
                if report["options"]["method"] == "source" {
                    let from_report = max_by_path(&report["channels"], 0, |r| {
                        r["baking_error"]["max"].as_f64().unwrap()
                    });
                    assert_same_maxima(
                        &state["max_error"],
                        &from_report,
                        "the report's baking_error",
                    );
                }
            }
        }
        if let Some(shot) = result["screenshot"].as_object() {
            let halves: Vec<u64> = shot["halves"]
                .as_array()
                .unwrap()
                .iter()
                .map(|h| h.as_u64().unwrap())
                .collect();
            // Pixels off the background in each half of the stage: the model, or the
            // skeleton's joints (8 px squares) and bones.
            for h in &halves {
                assert!(
                    *h >= 100,
                    "{name}: a blank half in the screenshot: {halves:?}"
                );
            }
        }
    }

    // Fox: time advances between a short run and a longer one, and the page answers clicks.
    let fox_runs = results[0]["runs"].as_array().unwrap();
    let (short, long) = (&fox_runs[0], &fox_runs[1]);
    for state in [short, long] {
        assert_eq!(state["webgl"], true);
        let (t, d) = (
            state["time"].as_f64().unwrap(),
            state["duration"].as_f64().unwrap(),
        );
        assert!((0.0..d).contains(&t), "{state}");
    }
    let played = |s: &Value| s["played"].as_f64().unwrap();
    assert!(
        played(long) - played(short) > 1.0,
        "2 s more of playing advanced the clock by {} s",
        played(long) - played(short)
    );
    let clicks = &results[0]["clicks"];
    let row = &clicks["row"];
    let after = &clicks["after_row"];
    assert_eq!(after["selected"]["node"], row["node"]);
    assert_eq!(after["selected"]["path"], row["path"]);
    assert_eq!(
        after["playing"], false,
        "selecting a channel pauses on its worst moment"
    );
    let worst = after["selected"]["worst_at"].as_f64().unwrap();
    assert!(
        (after["time"].as_f64().unwrap() - worst).abs() < 1e-9,
        "{after}"
    );
    let quarter = &clicks["at_quarter"];
    let d = quarter["duration"].as_f64().unwrap();
    assert!(
        (quarter["time"].as_f64().unwrap() - 0.25 * d).abs() < 0.01 * d,
        "a click at a quarter of the plot seeks to a quarter of the clip: {quarter}"
    );

    // Without WebGL: the same plots and figures, no motion.
    let flat = &results[5]["runs"][0];
    assert_eq!(flat["webgl"], false);
    assert_eq!(flat["max_error"], long["max_error"]);
    assert_eq!(flat["error_points"], long["error_points"]);
    // A alone: nothing compared.
    assert_eq!(results[4]["runs"][0]["error_points"], 0);
    // compare's ranking under the file playing: a table per path and kept fraction.
    assert!(
        results[6]["extra_headings"].as_u64().unwrap() >= 3,
        "{}",
        results[6]
    );
    assert_eq!(results[0]["extra_headings"], 0);
}

#[test]
fn vendored_three_is_the_pinned_package() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let vendored = root.join("crates/gltf-resample/src/view/three");
    let package = root.join("tests/interop/node_modules/three");
    assert!(
        package.is_dir(),
        "three is not installed: run `bash tools/setup.sh` (see README)"
    );
    let version: Value =
        serde_json::from_slice(&std::fs::read(package.join("package.json")).unwrap()).unwrap();
    let readme = std::fs::read_to_string(vendored.join("README.md")).unwrap();
    assert!(
        readme.contains(&format!("**{}**", version["version"].as_str().unwrap())),
        "the vendored README names the installed version"
    );
    for (here, there) in [
        ("three.core.js", "build/three.core.js"),
        ("three.module.js", "build/three.module.js"),
        ("GLTFLoader.js", "examples/jsm/loaders/GLTFLoader.js"),
        (
            "BufferGeometryUtils.js",
            "examples/jsm/utils/BufferGeometryUtils.js",
        ),
        ("SkeletonUtils.js", "examples/jsm/utils/SkeletonUtils.js"),
        ("OrbitControls.js", "examples/jsm/controls/OrbitControls.js"),
        (
            "meshopt_decoder.module.js",
            "examples/jsm/libs/meshopt_decoder.module.js",
        ),
        ("LICENSE", "LICENSE"),
    ] {
        assert!(
            std::fs::read(vendored.join(here)).unwrap()
                == std::fs::read(package.join(there)).unwrap(),
            "{here} differs from three's {there}"
        );
    }
}

#[test]
fn the_page_never_replaces_what_it_reads() {
    let dir = out_dir("view_guarded");
    let a = dir.join("a.gltf");
    let bin = dir.join("animations_external.bin");
    std::fs::copy(testdata("animations_external.gltf"), &a).unwrap();
    std::fs::copy(testdata("animations_external.bin"), &bin).unwrap();
    let before = (std::fs::read(&a).unwrap(), std::fs::read(&bin).unwrap());
    for target in [&a, &bin] {
        let o = run(&["view", s(&a), "-o", s(target)]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).starts_with("error: "), "{}", stderr(&o));
    }
    assert_eq!(
        before,
        (std::fs::read(&a).unwrap(), std::fs::read(&bin).unwrap())
    );
}

#[test]
fn diff_writes_the_page_of_view() {
    let dir = out_dir("view_from_diff");
    let fox = testdata("Fox.glb");
    let b = dir.join("b.glb");
    ok(&[
        "resample",
        s(&fox),
        "-o",
        s(&b),
        "--method",
        "cm",
        "--du",
        "0.5",
        "--quiet",
    ]);
    let (from_diff, from_view) = (dir.join("diff.html"), dir.join("view.html"));
    ok(&["diff", s(&fox), s(&b), "--html", s(&from_diff)]);
    ok(&["view", s(&fox), s(&b), "-o", s(&from_view)]);
    assert_eq!(
        page_json(&from_diff, "view-data"),
        page_json(&from_view, "view-data")
    );
    // The page's rows are diff's rows.
    let diff: Value = serde_json::from_str(&ok(&["diff", s(&fox), s(&b), "--json", "-"])).unwrap();
    let data = page_json(&from_view, "view-data");
    let rows: Vec<&Value> = data["clips"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c["channels"].as_array().unwrap())
        .collect();
    assert_eq!(rows.len(), diff["channels"].as_array().unwrap().len());
    for (row, d) in rows.iter().zip(diff["channels"].as_array().unwrap()) {
        assert_eq!(row["error"], d["error"]);
        assert_eq!((&row["node"], &row["path"]), (&d["node"], &d["path"]));
    }
}
