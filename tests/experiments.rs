//! `compare` on real assets and `paper`: the JSON schemas, the files written, and the
//! properties a correct implementation must show.

mod common;

use common::*;
use serde_json::Value;

fn rows_of(v: &Value) -> &Vec<Value> {
    v["rows"].as_array().unwrap()
}

#[test]
fn compare_ranks_every_method_on_fox_and_animations() {
    let dir = out_dir("compare");
    for asset in ["Fox.glb", "animations.gltf"] {
        let json = dir.join(format!("{asset}.json"));
        let html = dir.join(format!("{asset}.html"));
        let o = run(&[
            "compare",
            testdata(asset).to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
            "--html",
            html.to_str().unwrap(),
            "--repetitions",
            "1",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let table = String::from_utf8(o.stdout).unwrap();
        assert!(table.contains("keep every 2") && table.contains("mean@dropped"));
        let v = report(&json);
        let rows = rows_of(&v);
        for r in rows {
            for key in [
                "path",
                "method",
                "keep_every",
                "error",
                "rms_error",
                "max_error",
                "ns_per_sample",
                "channels",
            ] {
                assert!(!r[key].is_null(), "{key} missing in {r}");
            }
            assert!(r["ns_per_sample"].as_f64().unwrap() > 0.0);
            assert!(r["rms_error"].as_f64().unwrap() <= r["max_error"].as_f64().unwrap());
        }
        let get = |path: &str, method: &str, k: u64| {
            rows.iter()
                .find(|r| r["path"] == path && r["method"] == method && r["keep_every"] == k)
                .unwrap_or_else(|| panic!("{asset}: no row {path} {method} {k}"))
        };
        let paths: Vec<&str> = if asset == "Fox.glb" {
            vec!["translation", "rotation"]
        } else {
            vec!["translation", "rotation", "scale"]
        };
        for path in paths {
            for method in [
                "linear",
                "cm",
                "cmp",
                "bp",
                "centripetal",
                "monotone",
                "source",
            ] {
                // Fewer kept keys, larger errors.
                let (e2, e8) = (
                    get(path, method, 2)["error"].as_f64().unwrap(),
                    get(path, method, 8)["error"].as_f64().unwrap(),
                );
                assert!(e8 > e2, "{asset} {path} {method}: {e2} then {e8}");
            }
            // On LINEAR channels `source` rebuilds with linear interpolation: the same curve.
            for k in [2, 4, 8] {
                assert_eq!(
                    get(path, "linear", k)["error"],
                    get(path, "source", k)["error"]
                );
            }
        }
        // hermite needs CUBICSPLINE tangents: no rows on these LINEAR assets.
        assert!(rows.iter().all(|r| r["method"] != "hermite"));
        let page = std::fs::read_to_string(&html).unwrap();
        assert!(
            page.starts_with("<!doctype html>") && page.contains("<table") && page.contains("<svg")
        );
        assert!(!page.contains("src=\"http"), "self-contained");
    }
}

#[test]
fn compare_includes_hermite_on_cubicspline_channels() {
    let dir = out_dir("compare_cubic");
    let json = dir.join("c.json");
    let o = run(&[
        "compare",
        testdata("cubic_jitter.glb").to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--methods",
        "hermite,source,cm",
        "--keep-every",
        "3",
        "--repetitions",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = report(&json);
    let rows = rows_of(&v);
    assert_eq!(rows.len(), 3 * 3, "3 paths x 3 methods");
    for r in rows.iter().filter(|r| r["method"] == "hermite") {
        let source = rows
            .iter()
            .find(|o| o["path"] == r["path"] && o["method"] == "source")
            .unwrap();
        assert_eq!(
            r["error"], source["error"],
            "on CUBICSPLINE, hermite is the source's curve"
        );
    }
}

#[test]
fn paper_writes_its_tables_and_figures() {
    let dir = out_dir("paper");
    let json = dir.join("paper.json");
    let out = dir.join("out");
    let o = run(&[
        "paper",
        "--quick",
        "--json",
        json.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("(287.48)"),
        "the paper's numbers are printed beside ours"
    );
    let v = report(&json);
    let accuracy = v["accuracy"].as_array().unwrap();
    assert_eq!(accuracy.len(), 3 * 4 * 3);
    for r in accuracy {
        for key in ["points", "method", "du", "error"] {
            assert!(!r[key].is_null(), "{key} in {r}");
        }
    }
    let points: Vec<u64> = accuracy
        .iter()
        .map(|r| r["points"].as_u64().unwrap())
        .collect();
    assert!(points.contains(&101) && points.contains(&51) && points.contains(&26));
    for r in v["timing"].as_array().unwrap() {
        for key in ["points", "method", "du", "seconds"] {
            assert!(!r[key].is_null(), "{key} in {r}");
        }
    }
    assert_eq!(v["settings"]["data"], "walk");
    assert!(v["settings"]["measure"]
        .as_str()
        .unwrap()
        .contains("nearest in x"));
    for file in [
        "table1.md",
        "table1.csv",
        "timing.md",
        "timing.csv",
        "timing-du0.1.svg",
        "timing-du0.5.svg",
        "timing-du0.01.svg",
        "accuracy-101.svg",
        "accuracy-51.svg",
        "accuracy-26.svg",
    ] {
        let body =
            std::fs::read_to_string(out.join(file)).unwrap_or_else(|_| panic!("{file} written"));
        assert!(!body.is_empty());
        if file.ends_with(".svg") {
            assert!(body.starts_with("<svg") && body.contains("</svg>"));
        }
    }
    // Same seed, same numbers.
    let again = dir.join("again.json");
    run(&["paper", "--quick", "--json", again.to_str().unwrap()]);
    assert_eq!(report(&again)["accuracy"], v["accuracy"]);
}
