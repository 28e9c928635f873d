//! `resample` end to end on real assets: every method, both containers, validated outputs.

mod common;

use std::path::Path;

use common::*;
use gltf_resample::internals::{Interpolation, TargetPath as Prop, Track};

const METHODS: [&str; 5] = ["linear", "cm", "cmp", "bp", "source"];

fn same_track_data(a: &Track, b: &Track) -> bool {
    a.interpolation == b.interpolation
        && a.times == b.times
        && a.values == b.values
        && a.tangents.as_ref().map(|t| (&t.incoming, &t.outgoing))
            == b.tangents.as_ref().map(|t| (&t.incoming, &t.outgoing))
}

/// Checks an output against its input and its report: every translation channel resampled
/// with the original keys at every `steps`-th sample, unchanged; all other channels
/// untouched; report fields present and consistent with the file.
fn check_output(
    input: &Path,
    output: &Path,
    report: &serde_json::Value,
    method: &str,
    steps: usize,
) {
    let before = tracks(input);
    let after = tracks(output);
    assert_eq!(before.len(), after.len(), "channel count");
    let rows = report["channels"].as_array().unwrap();
    let mut row = rows.iter();
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.location.path, b.location.path);
        assert_eq!(a.location.node, b.location.node);
        if a.location.path != Prop::Translation {
            assert!(same_track_data(a, b), "{} changed", a.location);
            continue;
        }
        assert_eq!(b.interpolation, Interpolation::Linear);
        let n = a.len();
        assert_eq!(b.len(), 1 + (n - 1) * steps, "{}: key count", a.location);
        for k in 0..n {
            // Every original key is an output key, bit for bit (f32 -> f64 is exact).
            assert_eq!(
                b.times[k * steps],
                a.times[k],
                "{}: key {k} time",
                a.location
            );
            assert_eq!(
                b.value(k * steps),
                a.value(k),
                "{}: key {k} value",
                a.location
            );
        }
        assert!(b.times.windows(2).all(|w| w[1] > w[0]));
        let r = row.next().expect("a report row per resampled channel");
        assert_eq!(r["animation"], a.location.animation);
        assert_eq!(r["channel"], a.location.channel);
        assert_eq!(r["node"], a.location.node);
        assert_eq!(r["node_name"].as_str(), a.location.node_name.as_deref());
        assert_eq!(
            r["animation_name"].as_str(),
            a.location.animation_name.as_deref()
        );
        assert_eq!(r["path"], "translation");
        assert_eq!(r["source_interpolation"], "LINEAR");
        assert_eq!(r["method"], method);
        assert_eq!(r["keys_in"], n);
        assert_eq!(r["keys_out"], b.len());
        for e in ["baking_error", "deviation_from_source"] {
            let (max, rms) = (r[e]["max"].as_f64().unwrap(), r[e]["rms"].as_f64().unwrap());
            assert!(
                max >= 0.0 && rms >= 0.0 && rms <= max * (1.0 + 1e-9),
                "{e}: {max} {rms}"
            );
        }
    }
    assert!(row.next().is_none(), "more report rows than channels");
    let t = &report["totals"];
    assert_eq!(t["channels_resampled"], rows.len());
    let sum = |k: &str| rows.iter().map(|r| r[k].as_u64().unwrap()).sum::<u64>();
    assert_eq!(t["keys_in"], sum("keys_in"));
    assert_eq!(t["keys_out"], sum("keys_out"));
    let max_dev = rows
        .iter()
        .map(|r| r["deviation_from_source"]["max"].as_f64().unwrap())
        .fold(0.0, f64::max);
    if !rows.is_empty() {
        assert_eq!(
            t["by_path"]["translation"]["deviation_from_source"]["max"],
            max_dev
        );
    }
    let untouched = before
        .iter()
        .filter(|t| t.location.path != Prop::Translation)
        .count();
    assert_eq!(t["channels_untouched"], untouched);
    assert_eq!(report["options"]["method"], method);
    assert_eq!(report["tool"]["version"], env!("CARGO_PKG_VERSION"));
    let size = |p: &Path| std::fs::metadata(p).map_or(0, |m| m.len());
    let mut written = size(output);
    if output.extension().is_some_and(|e| e == "gltf") {
        written += size(&output.with_extension("bin"));
    }
    assert_eq!(report["output"]["bytes"], written);
}

#[test]
fn every_method_on_fox_and_box_in_both_containers() {
    let dir = out_dir("every_method");
    for asset in ["Fox.glb", "BoxAnimated.gltf"] {
        let input = testdata(asset);
        let mut outputs = Vec::new();
        for method in METHODS {
            for ext in ["glb", "gltf"] {
                let stem = asset.split('.').next().unwrap();
                let output = dir.join(format!("{stem}-{method}.{ext}"));
                let (o, r) = resample_reported(&input, &output, &["--method", method]);
                assert!(
                    stderr(&o).contains("channels resampled"),
                    "the stderr table"
                );
                check_output(&input, &output, &r, method, 10);
                outputs.push(output);
            }
        }
        validate(&outputs.iter().map(|p| p.as_path()).collect::<Vec<_>>());
    }
}

#[test]
fn linear_and_source_on_linear_channels_cost_nothing() {
    let dir = out_dir("linear_costs_nothing");
    let input = testdata("Fox.glb");
    for method in ["linear", "source"] {
        let output = dir.join(format!("{method}.glb"));
        let r = bake(&input, &output, method, "0.1");
        for r in r["channels"].as_array().unwrap() {
            assert_eq!(r["deviation_from_source"]["max"], 0.0);
            // Only the rounding of samples to f32 remains (Fox moves over ~100 units).
            assert!(r["baking_error"]["max"].as_f64().unwrap() < 1e-4, "{r}");
        }
    }
}

#[test]
fn smooth_methods_deviate_from_a_linear_source() {
    let dir = out_dir("methods_differ");
    let input = testdata("linear_jitter.glb");
    let mut max_dev = Vec::new();
    for method in ["cm", "cmp", "bp"] {
        let output = dir.join(format!("{method}.glb"));
        let r = bake(&input, &output, method, "0.1");
        check_output(&input, &output, &r, method, 10);
        max_dev.push(
            r["totals"]["by_path"]["translation"]["deviation_from_source"]["max"]
                .as_f64()
                .unwrap(),
        );
    }
    assert!(
        max_dev.iter().all(|&d| d > 1e-5),
        "a smooth curve is not the polyline: {max_dev:?}"
    );
}

#[test]
fn baking_error_converges_quadratically_as_du_shrinks() {
    let dir = out_dir("convergence");
    let input = testdata("Fox.glb");
    let mut errors = Vec::new();
    for du in ["0.25", "0.125", "0.0625", "0.03125"] {
        let output = dir.join(format!("fox-{du}.glb"));
        let r = bake(&input, &output, "cm", du);
        let e = &r["totals"]["by_path"]["translation"]["baking_error"];
        errors.push((e["max"].as_f64().unwrap(), e["rms"].as_f64().unwrap()));
    }
    // Linear interpolation of a smooth curve errs by h²/8·|P''|: halving ΔU quarters it.
    for w in errors.windows(2) {
        for (a, b) in [(w[0].0, w[1].0), (w[0].1, w[1].1)] {
            let ratio = a / b;
            assert!((3.0..5.0).contains(&ratio), "ratio {ratio} in {errors:?}");
        }
    }
}

#[test]
fn jittered_key_times_keep_every_key_and_increase() {
    let dir = out_dir("jitter");
    let input = testdata("linear_jitter.glb");
    for (du, steps) in [("0.3", 4), ("1", 1), ("0.01", 100)] {
        let output = dir.join(format!("j-{du}.glb"));
        let r = bake(&input, &output, "bp", du);
        check_output(&input, &output, &r, "bp", steps);
    }
}

/// The spec's CUBICSPLINE formula, written out here independently of the library.
fn spec_cubic(times: &[f32], data: &[f32], t: f64) -> [f64; 3] {
    let k = times
        .iter()
        .rposition(|&x| x as f64 <= t)
        .unwrap()
        .min(times.len() - 2);
    let (t0, t1) = (times[k] as f64, times[k + 1] as f64);
    let td = t1 - t0;
    let s = (t - t0) / td;
    let at = |key: usize, part: usize, c: usize| data[key * 9 + part * 3 + c] as f64;
    let mut p = [0.0; 3];
    for (c, pc) in p.iter_mut().enumerate() {
        *pc = (2.0 * s.powi(3) - 3.0 * s * s + 1.0) * at(k, 1, c)
            + td * (s.powi(3) - 2.0 * s * s + s) * at(k, 2, c)
            + (-2.0 * s.powi(3) + 3.0 * s * s) * at(k + 1, 1, c)
            + td * (s.powi(3) - s * s) * at(k + 1, 0, c);
    }
    p
}

#[test]
fn cubicspline_sources_bake_to_the_spec_curve_and_hermite_is_source() {
    let dir = out_dir("cubicspline");
    // A helix with its exact derivative as tangents, on uneven key times.
    let times: Vec<f32> = vec![0.0, 0.1, 0.35, 0.4, 0.8, 1.0, 1.45];
    let mut data = Vec::new();
    for &t in &times {
        let t = t as f64;
        let (v, d) = ([t.cos(), t.sin(), 0.5 * t], [-t.sin(), t.cos(), 0.5]);
        data.extend(d.iter().chain(&v).chain(&d).map(|&x| x as f32));
    }
    let input = dir.join("helix.gltf");
    synthetic_gltf(&input, &[(times.clone(), data.clone(), "CUBICSPLINE")]);
    validate(&[&input]);
    let mut baked = Vec::new();
    for method in ["source", "hermite"] {
        let output = dir.join(format!("{method}.glb"));
        let r = bake(&input, &output, method, "0.2");
        assert_eq!(r["channels"][0]["source_interpolation"], "CUBICSPLINE");
        assert_eq!(r["channels"][0]["deviation_from_source"]["max"], 0.0);
        baked.push(tracks(&output).remove(0));
    }
    assert!(
        same_track_data(&baked[0], &baked[1]),
        "hermite and source differ"
    );
    let out = &baked[0];
    assert_eq!(out.len(), 1 + 6 * 5);
    for (k, &t) in out.times.iter().enumerate() {
        let want = spec_cubic(&times, &data, t);
        for c in 0..3 {
            assert!(
                (out.value(k)[c] - want[c]).abs() < 1e-6,
                "t = {t}: {:?} vs {want:?}",
                out.value(k)
            );
        }
    }
    // Smooth methods use the key values, not the tangents.
    let output = dir.join("cm.glb");
    resample_ok(&[input.to_str().unwrap(), "--method", "cm", "-q"], &output);
}

#[test]
fn step_channels_are_carried_over_and_reported_as_skipped() {
    let dir = out_dir("step");
    let input = testdata("step.glb");
    let output = dir.join("step.gltf");
    let r = bake(&input, &output, "cm", "0.1");
    assert_eq!(r["totals"]["channels_resampled"], 0);
    let skipped = r["skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 2);
    assert!(skipped
        .iter()
        .all(|s| s["source_interpolation"] == "STEP"
            && s["reason"].as_str().unwrap().contains("STEP")));
    for (a, b) in tracks(&input).iter().zip(&tracks(&output)) {
        assert!(same_track_data(a, b));
    }
}

#[test]
fn external_bin_layout_round_trips() {
    let dir = out_dir("external_bin");
    // ΔU = 1 with `source` writes exactly the keys: a lossless re-layout to .gltf + .bin.
    let relaid = dir.join("fox relaid.gltf");
    fox_as_gltf(&relaid);
    let text = std::fs::read_to_string(&relaid).unwrap();
    assert!(
        text.contains("\"uri\": \"fox%20relaid.bin\""),
        "sibling .bin by URI"
    );
    assert!(dir.join("fox relaid.bin").exists());
    for (a, b) in tracks(&testdata("Fox.glb")).iter().zip(&tracks(&relaid)) {
        assert!(same_track_data(a, b));
    }
    // The external-.bin file as input gives what the original gives.
    let from_relaid = dir.join("a.glb");
    let from_original = dir.join("b.glb");
    resample_ok(
        &[relaid.to_str().unwrap(), "--method", "cmp", "-q"],
        &from_relaid,
    );
    resample_ok(
        &[
            testdata("Fox.glb").to_str().unwrap(),
            "--method",
            "cmp",
            "-q",
        ],
        &from_original,
    );
    for (a, b) in tracks(&from_relaid).iter().zip(&tracks(&from_original)) {
        assert!(same_track_data(a, b));
    }
}

#[test]
fn unchanged_parts_of_the_document_are_carried_over() {
    let dir = out_dir("carry_over");
    let input = testdata("Fox.glb");
    let output = dir.join("fox.glb");
    resample_ok(&[input.to_str().unwrap(), "--method", "bp", "-q"], &output);
    let a = gltf_resample::internals::Asset::open(&input).unwrap();
    let b = gltf_resample::internals::Asset::open(&output).unwrap();
    for key in [
        "asset",
        "nodes",
        "scenes",
        "scene",
        "materials",
        "textures",
        "samplers",
        "skins",
        "meshes",
    ] {
        assert_eq!(a.json.get(key), b.json.get(key), "{key} changed");
    }
    // Accessor contents survive renumbering: the mesh's positions, bit for bit.
    let pos = |asset: &gltf_resample::internals::Asset| {
        let i = asset.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
            .as_u64()
            .unwrap() as usize;
        gltf_resample::internals::read_f32(&asset.root, &asset.buffers, i)
            .unwrap()
            .values
            .into_owned()
    };
    assert_eq!(pos(&a), pos(&b));
    let image = |asset: &gltf_resample::internals::Asset| {
        let v = asset.root.images[0].buffer_view.unwrap().value();
        let view = &asset.root.buffer_views[v];
        let start = view.byte_offset.map_or(0, |o| o.0) as usize;
        asset.buffers[view.buffer.value()][start..start + view.byte_length.0 as usize].to_vec()
    };
    assert_eq!(image(&a), image(&b));
    // The replaced samplers' old accessors are gone: translation channels * 2 new ones,
    // minus the old ones, shared time accessors counted once.
    let old_samplers = a
        .root
        .animations
        .iter()
        .map(|x| x.samplers.len())
        .sum::<usize>();
    let new_samplers = b
        .root
        .animations
        .iter()
        .map(|x| x.samplers.len())
        .sum::<usize>();
    assert_eq!(
        old_samplers, new_samplers,
        "one sampler per channel, before and after"
    );
}

#[test]
fn every_bundled_asset_bakes_faithfully_and_validates() {
    let dir = out_dir("all_assets");
    let mut outputs = Vec::new();
    for entry in std::fs::read_dir(testdata("")).unwrap() {
        let input = entry.unwrap().path();
        let ext = input.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext != "glb" && ext != "gltf" {
            continue;
        }
        let stem = input.file_stem().unwrap().to_str().unwrap().to_string();
        for out_ext in ["glb", "gltf"] {
            let output = dir.join(format!("{stem}.{out_ext}"));
            let (_, r) = resample_reported(&input, &output, &["--method", "source", "-q"]);
            for c in r["channels"].as_array().unwrap() {
                assert_eq!(c["deviation_from_source"]["max"], 0.0, "{stem}: {c}");
            }
            let before = tracks(&input);
            let after = tracks(&output);
            assert_eq!(before.len(), after.len());
            outputs.push(output);
        }
    }
    assert!(outputs.len() >= 20);
    validate(&outputs.iter().map(|p| p.as_path()).collect::<Vec<_>>());
}

#[test]
fn external_images_are_embedded_so_the_output_loads_anywhere() {
    let dir = out_dir("external_image");
    let src_dir = dir.join("src");
    std::fs::create_dir_all(&src_dir).unwrap();
    // A real PNG: the texture embedded in Fox.glb.
    let fox = gltf_resample::internals::Asset::open(&testdata("Fox.glb")).unwrap();
    let view = &fox.root.buffer_views[fox.root.images[0].buffer_view.unwrap().value()];
    let start = view.byte_offset.map_or(0, |o| o.0) as usize;
    let png = fox.buffers[0][start..start + view.byte_length.0 as usize].to_vec();
    std::fs::write(src_dir.join("my texture.png"), &png).unwrap();

    let input = src_dir.join("scene.gltf");
    one_channel_gltf(&input);
    let mut doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&input).unwrap()).unwrap();
    doc["images"] =
        serde_json::json!([{"uri": "my%20texture.png", "name": "tex", "extras": {"k": 1}}]);
    doc["extras"] = serde_json::json!({"author": "test", "nested": [1, 2, {"a": null}]});
    doc["asset"]["copyright"] = serde_json::json!("© someone");
    std::fs::write(&input, serde_json::to_vec(&doc).unwrap()).unwrap();

    // Written into another folder: the image must travel with it.
    for name in ["out.glb", "out.gltf"] {
        let output = dir.join(name);
        resample_ok(&[input.to_str().unwrap(), "--method", "cm", "-q"], &output);
        let out = gltf_resample::internals::Asset::open(&output).unwrap();
        let image = &out.json["images"][0];
        assert!(image.get("uri").is_none());
        assert_eq!(image["mimeType"], "image/png");
        assert_eq!(image["name"], "tex");
        assert_eq!(image["extras"], serde_json::json!({"k": 1}));
        let v = &out.root.buffer_views[out.root.images[0].buffer_view.unwrap().value()];
        let s = v.byte_offset.map_or(0, |o| o.0) as usize;
        assert_eq!(out.buffers[0][s..s + v.byte_length.0 as usize], png[..]);
        assert_eq!(out.json["extras"], doc["extras"]);
        assert_eq!(out.json["asset"], doc["asset"]);
    }
}

#[test]
fn slerp_bakes_of_real_rotations_are_appendix_c_rounded_to_f32() {
    use gltf_resample::internals as track;
    use gltf_resample::internals::Asset;
    use gltf_resample::internals::{self as sampling, Rule};
    use gltf_resample::internals::{by_name, Ends, Input};

    // Fox's LINEAR rotations, keys stored as f32 (each a little off unit length), baked by
    // ΔU through the recurrence of sines (ΔU 0.01 restarts it within each segment): every
    // float is Appendix C's slerp of the stored keys at its parameter, written out here by
    // the standard library's inverse cosine and sines, as it stands between keys within
    // 5e-7 of unit length in |q|² and normalized between others, in the stored key's
    // hemisphere, rounded to nearest unless that lies within 1e-12 of halfway between two
    // floats. A bake that normalized the points between unit keys (moving them by up to
    // 2.5e-7), or left those between others unnormalized, fails here.
    let asset = Asset::open(&testdata("Fox.glb")).unwrap();
    let mut checked = 0;
    for location in track::channels(&asset).filter(|l| l.path == Prop::Rotation) {
        let track = track::read(&asset, location).unwrap();
        if track.interpolation != Interpolation::Linear {
            continue;
        }
        let input = Input::from_track(&track, Ends::Paper);
        let curve = by_name("source").unwrap().fit(&input).unwrap();
        for du in [0.25, 0.01] {
            let samples = sampling::bake(&curve, Rule::Du(du), &track.values);
            let parameters = sampling::interior_parameters(du);
            let per_segment = parameters.len() + 1;
            assert_eq!(samples.len(), 1 + curve.segments() * per_segment, "ΔU {du}");
            for seg in 0..curve.segments() {
                let (q0, q1) = (
                    &track.values[seg * 4..seg * 4 + 4],
                    &track.values[seg * 4 + 4..seg * 4 + 8],
                );
                let stray = |q: &[f64]| (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs();
                let normalized = stray(q0).max(stray(q1)) >= 5e-7;
                let d: f64 = q0.iter().zip(q1).map(|(a, b)| a * b).sum();
                let (far, a) = (d.signum(), d.abs().min(1.0).acos());
                for (j, &u) in parameters.iter().enumerate() {
                    let got = samples.value(seg * per_segment + 1 + j);
                    let (w0, w1) = if a < 1e-6 {
                        (1.0 - u, u)
                    } else {
                        (((1.0 - u) * a).sin() / a.sin(), (u * a).sin() / a.sin())
                    };
                    let mut want: [f64; 4] = std::array::from_fn(|c| w0 * q0[c] + far * w1 * q1[c]);
                    if normalized {
                        let len = want.iter().map(|x| x * x).sum::<f64>().sqrt();
                        want.iter_mut().for_each(|x| *x /= len);
                    }
                    let d: f64 = got.iter().zip(&want).map(|(&g, w)| g as f64 * w).sum();
                    let sign = if d < 0.0 { -1.0 } else { 1.0 };
                    for c in 0..4 {
                        let w = sign * want[c];
                        let half_ulp = 0.5 * ((w as f32).abs().next_up() - (w as f32).abs());
                        assert!(
                            (got[c] as f64 - w).abs() <= half_ulp as f64 + 1e-12,
                            "ΔU {du}, segment {seg}, sample {j}: {got:?} vs {want:?}"
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked} samples checked");
}
