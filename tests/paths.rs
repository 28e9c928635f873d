//! Every animation path and source interpolation on real assets: quaternions stay unit,
//! normalized integers decode as the spec says, STEP jumps stay exact, `--fps` counts,
//! weights layouts, end conditions.

mod common;

use common::*;
use gltf_resample::internals::REGISTRY;
use gltf_resample::internals::{Interpolation, TargetPath as Prop};

#[test]
fn every_method_writes_unit_quaternions_and_keeps_rotation_keys() {
    let dir = out_dir("unit_quaternions");
    for method in REGISTRY.iter().map(|m| m.name()) {
        // hermite needs CUBICSPLINE tangents: the cubic asset; the rest on Fox's rotations.
        let input = testdata(if method == "hermite" {
            "cubic_jitter.glb"
        } else {
            "Fox.glb"
        });
        let output = dir.join(format!("{method}.glb"));
        let (_, r) = resample_reported(
            &input,
            &output,
            &["--method", method, "--paths", "rotation", "-q"],
        );
        validate(&[&output]);
        let before = tracks(&input);
        let after = tracks(&output);
        let mut checked = 0;
        for (a, b) in before.iter().zip(&after) {
            if a.location.path != Prop::Rotation {
                assert_eq!(
                    (a.times.clone(), a.values.clone()),
                    (b.times.clone(), b.values.clone())
                );
                continue;
            }
            for k in 0..b.len() {
                let norm = b.value(k).iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!(
                    (norm - 1.0).abs() < 2e-6,
                    "{method} {}: |q| = {norm} at {k}",
                    a.location
                );
            }
            for k in 0..a.len() {
                assert_eq!(b.value(k * 10), a.value(k), "{method}: key {k} kept");
            }
            checked += 1;
        }
        assert!(checked > 0);
        let units = &r["totals"]["by_path"]["rotation"]["units"];
        assert_eq!(units, "degrees");
    }
}

#[test]
fn normalized_short_rotations_decode_as_the_spec_says() {
    // gltfpack stores Fox's rotations as normalized SHORT: c / 32767, clamped at -1.
    let input = testdata("fox_quantized.glb");
    let asset = gltf_resample::internals::Asset::open(&input).unwrap();
    let anim = &asset.json["animations"][0];
    let ch = anim["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["target"]["path"] == "rotation")
        .unwrap();
    let sampler = &anim["samplers"][ch["sampler"].as_u64().unwrap() as usize];
    let acc = &asset.json["accessors"][sampler["output"].as_u64().unwrap() as usize];
    assert_eq!(
        (acc["componentType"].as_u64(), acc["normalized"].as_bool()),
        (Some(5122), Some(true))
    );
    let view = &asset.json["bufferViews"][acc["bufferView"].as_u64().unwrap() as usize];
    let start = (view["byteOffset"].as_u64().unwrap_or(0) + acc["byteOffset"].as_u64().unwrap_or(0))
        as usize;
    let raw: Vec<f64> = (0..4)
        .map(|c| {
            let b = &asset.buffers[0][start + 2 * c..start + 2 * c + 2];
            (i16::from_le_bytes([b[0], b[1]]) as f64 / 32767.0).max(-1.0)
        })
        .collect();

    let dir = out_dir("quantized");
    let output = dir.join("fox.glb");
    bake(&input, &output, "cm", "0.1");
    let baked = tracks(&output);
    let track = baked
        .iter()
        .find(|t| t.location.animation == 0 && t.location.channel == ch_index(anim, ch))
        .unwrap();
    for (c, &want) in raw.iter().enumerate() {
        assert_eq!(track.values[c], want as f32 as f64, "component {c}");
    }
}

fn ch_index(anim: &gltf_resample::Json, ch: &gltf_resample::Json) -> usize {
    anim["channels"]
        .as_array()
        .unwrap()
        .iter()
        .position(|c| c == ch)
        .unwrap()
}

#[test]
fn fps_samples_every_channel_on_a_uniform_grid_ending_at_its_last_key() {
    let dir = out_dir("fps");
    let input = testdata("animations.gltf");
    for fps in ["24", "60", "29.97"] {
        let output = dir.join(format!("a-{fps}.glb"));
        let (_, r) = resample_reported(
            &input,
            &output,
            &["--paths", "all", "--method", "cm", "--fps", fps, "-q"],
        );
        validate(&[&output]);
        assert_eq!(r["options"]["fps"].as_f64(), Some(fps.parse().unwrap()));
        assert!(r["options"]["du"].is_null());
        let f: f64 = fps.parse().unwrap();
        for (a, b) in tracks(&input).iter().zip(&tracks(&output)) {
            let (first, last) = (a.times[0], a.times[a.len() - 1]);
            // Grid times short of the end; one that rounds to the last key's f32 time is the
            // last key.
            let grid = (0..)
                .take_while(|&k| first + k as f64 / f < last - 1e-6 / f)
                .filter(|&k| ((first + k as f64 / f) as f32) < last as f32)
                .count();
            assert_eq!(b.len(), grid + 1, "{}", a.location);
            assert_eq!(b.times[b.len() - 1], last);
            assert_eq!(b.value(b.len() - 1), a.value(a.len() - 1));
            for k in 0..grid {
                assert_eq!(b.times[k], (first + k as f64 / f) as f32 as f64);
            }
        }
    }
    let o = run(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        "x.glb",
        "--fps",
        "30",
        "--du",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(2), "--fps and --du together");
    let o = run(&[
        "resample",
        input.to_str().unwrap(),
        "-o",
        "x.glb",
        "--fps",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn baked_step_channels_jump_within_one_f32_step_and_keep_every_key() {
    let dir = out_dir("step_bake");
    let input = testdata("step.glb");
    let output = dir.join("step.glb");
    let (_, r) = resample_reported(
        &input,
        &output,
        &["--paths", "all", "--steps", "bake", "--method", "bp", "-q"],
    );
    validate(&[&output]);
    assert!(r["skipped"].as_array().unwrap().is_empty());
    for row in r["channels"].as_array().unwrap() {
        assert_eq!(
            row["method"], "source",
            "STEP is baked with its own interpolation"
        );
        assert!(row["baking_error"]["max"].as_f64().unwrap() < 1e-9, "{row}");
    }
    for (a, b) in tracks(&input).iter().zip(&tracks(&output)) {
        assert_eq!(a.interpolation, Interpolation::Step);
        assert_eq!(b.interpolation, Interpolation::Linear);
        let mut j = 0;
        for k in 0..a.len() {
            while b.times[j] < a.times[k] {
                j += 1;
            }
            assert_eq!(
                (b.times[j], b.value(j)),
                (a.times[k], a.value(k)),
                "key {k} kept"
            );
            if k > 0 && a.value(k) != a.value(k - 1) {
                // The hold key: the previous value, one f32 step before the jump.
                assert_eq!(b.times[j - 1] as f32, (a.times[k] as f32).next_down());
                assert_eq!(b.value(j - 1), a.value(k - 1));
            }
        }
    }
}

#[test]
fn weights_are_resampled_together_as_scalar_accessors() {
    let dir = out_dir("weights");
    for asset in ["MorphStressTest.gltf", "multiple_morph_target_meshes.gltf"] {
        let input = testdata(asset);
        let output = dir.join(asset.replace(".gltf", ".glb"));
        let (_, r) = resample_reported(
            &input,
            &output,
            &["--paths", "weights", "--method", "monotone", "-q"],
        );
        validate(&[&output]);
        let rows = r["channels"].as_array().unwrap();
        assert!(!rows.is_empty());
        assert!(rows
            .iter()
            .all(|c| c["path"] == "weights" && c["units"] == "weight"));
        let out = gltf_resample::internals::Asset::open(&output).unwrap();
        for (a, b) in tracks(&input).iter().zip(&tracks(&output)) {
            assert_eq!(a.dim, b.dim, "one value per morph target");
            assert_eq!(b.len(), 1 + (a.len() - 1) * 10);
            // Monotone never leaves the range of its neighbouring keys: weights keyed in
            // [0, 1] stay there.
            assert!(
                b.values.iter().all(|&w| (-1e-6..=1.0 + 1e-6).contains(&w)),
                "{}",
                a.location
            );
            let sampler =
                &out.json["animations"][b.location.animation]["samplers"][b.location.sampler];
            let acc = &out.json["accessors"][sampler["output"].as_u64().unwrap() as usize];
            assert_eq!(acc["type"], "SCALAR");
            assert_eq!(acc["count"].as_u64().unwrap() as usize, b.len() * b.dim);
        }
    }
}

#[test]
fn paths_select_what_is_resampled() {
    let dir = out_dir("paths");
    let input = testdata("animations.gltf");
    for (paths, want) in [
        ("scale", vec![Prop::Scale]),
        (
            "rotation,translation",
            vec![Prop::Rotation, Prop::Translation],
        ),
        ("all", Prop::ALL.to_vec()),
    ] {
        let output = dir.join(format!("{}.glb", paths.replace(',', "-")));
        let (_, r) = resample_reported(&input, &output, &["--paths", paths, "-q"]);
        validate(&[&output]);
        for (a, b) in tracks(&input).iter().zip(&tracks(&output)) {
            let resampled = b.len() != a.len();
            assert_eq!(
                resampled,
                want.contains(&a.location.path),
                "{paths}: {}",
                a.location
            );
        }
        let untouched = tracks(&input)
            .iter()
            .filter(|t| !want.contains(&t.location.path))
            .count();
        assert_eq!(r["totals"]["channels_untouched"], untouched);
    }
}

#[test]
fn faithful_baking_error_vanishes_as_du_shrinks() {
    let dir = out_dir("faithful_convergence");
    let input = testdata("cubic_jitter.glb");
    let mut last = [f64::INFINITY; 3];
    for du in ["0.25", "0.125", "0.0625", "0.03125"] {
        let output = dir.join(format!("c-{du}.glb"));
        let (_, r) = resample_reported(
            &input,
            &output,
            &["--paths", "all", "--method", "source", "--du", du, "-q"],
        );
        for (i, path) in ["translation", "rotation", "scale"].iter().enumerate() {
            let e = r["totals"]["by_path"][path]["baking_error"]["max"]
                .as_f64()
                .unwrap();
            assert!(
                e < last[i] / 3.0,
                "{path} at ΔU {du}: {e} after {}",
                last[i]
            );
            last[i] = e;
        }
    }
    assert!(
        last[1] < 0.01,
        "rotation error at ΔU 1/32: {} degrees",
        last[1]
    );
}

#[test]
fn auto_ends_loop_cyclic_channels_and_report_it() {
    let dir = out_dir("auto_ends");
    let output = dir.join("fox.glb");
    let (_, r) = resample_reported(
        &testdata("Fox.glb"),
        &output,
        &["--paths", "all", "--method", "cm", "-q"],
    );
    let rows = r["channels"].as_array().unwrap();
    let loops = rows.iter().filter(|c| c["ends"] == "loop").count();
    let papers = rows.iter().filter(|c| c["ends"] == "paper").count();
    assert_eq!(loops + papers, rows.len());
    // Fox's three clips are cycles: every channel ends where it starts.
    assert_eq!((loops, papers), (rows.len(), 0));
    assert_eq!(r["options"]["ends"], "auto");
    // Random motion does not: the paper's ends.
    let (_, r) = resample_reported(
        &testdata("linear_jitter.glb"),
        &dir.join("j.glb"),
        &["--paths", "all", "--method", "cm", "-q"],
    );
    assert!(r["channels"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["ends"] == "paper"));
    let (_, r) = resample_reported(
        &testdata("Fox.glb"),
        &dir.join("fox-src.glb"),
        &["--paths", "all", "--method", "source", "-q"],
    );
    assert!(
        r["channels"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["ends"].is_null()),
        "source has no ends"
    );
}
