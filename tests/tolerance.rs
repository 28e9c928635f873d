//! `--tolerance`: the fewest LINEAR keys whose playback stays within a tolerance of the
//! method's curve everywhere between them. Checked against playback written out here
//! independently (lerp, and slerp by glTF's Appendix C with angles between quaternions),
//! on a real asset and on curves built to be hard.

mod common;

use std::path::Path;

use common::*;

/// The value of LINEAR keys at `t` (slerp for 4 components), written out independently.
fn play(times: &[f64], values: &[f64], dim: usize, t: f64) -> Vec<f64> {
    let n = times.len();
    let k = match times.iter().position(|&x| x > t) {
        Some(0) => return values[..dim].to_vec(),
        Some(k) => k - 1,
        None => return values[(n - 1) * dim..].to_vec(),
    };
    let u = (t - times[k]) / (times[k + 1] - times[k]);
    let (a, b) = (
        &values[k * dim..(k + 1) * dim],
        &values[(k + 1) * dim..(k + 2) * dim],
    );
    if dim != 4 {
        return a.iter().zip(b).map(|(x, y)| x + (y - x) * u).collect();
    }
    let mut d: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let sign = if d < 0.0 { -1.0 } else { 1.0 };
    d = d.abs().min(1.0);
    let angle = d.acos();
    let (w0, w1) = if angle < 1e-9 {
        (1.0 - u, u)
    } else {
        (
            ((1.0 - u) * angle).sin() / angle.sin(),
            (u * angle).sin() / angle.sin(),
        )
    };
    a.iter()
        .zip(b)
        .map(|(x, y)| w0 * x + sign * w1 * y)
        .collect()
}

/// The error between two values of a path, in the report's units.
fn error(dim: usize, a: &[f64], b: &[f64]) -> f64 {
    if dim == 4 {
        let norm = |q: &[f64]| q.iter().map(|x| x * x).sum::<f64>().sqrt();
        let d: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / (norm(a) * norm(b));
        2.0 * d.abs().min(1.0).acos().to_degrees()
    } else {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

/// The largest error, over 40 points between every two keys of either, of `output`'s
/// channels against `input`'s (LINEAR both), channel by channel.
fn largest_errors(input: &Path, output: &Path) -> Vec<(usize, f64)> {
    let (a, b) = (tracks(input), tracks(output));
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(&b)
        .map(|(ta, tb)| {
            let mut breaks: Vec<f64> = ta.times.iter().chain(&tb.times).copied().collect();
            breaks.sort_by(f64::total_cmp);
            let mut worst: f64 = 0.0;
            for w in breaks.windows(2) {
                for s in 0..=40 {
                    let t = w[0] + (w[1] - w[0]) * f64::from(s) / 40.0;
                    let (x, y) = (
                        play(&ta.times, &ta.values, ta.dim, t),
                        play(&tb.times, &tb.values, tb.dim, t),
                    );
                    worst = worst.max(error(ta.dim, &x, &y));
                }
            }
            (ta.dim, worst)
        })
        .collect()
}

#[test]
fn fox_baked_by_its_own_playback_stays_within_the_tolerance_in_fewer_keys() {
    let dir = out_dir("tolerance_fox");
    let out = dir.join("fox.glb");
    let report = compact_bake(
        &testdata("Fox.glb"),
        &out,
        "translation=0.01,rotation=0.1",
        &[],
    );
    let totals = &report["totals"];
    assert!(
        totals["keys_out"].as_u64().unwrap() * 2 < totals["keys_in"].as_u64().unwrap(),
        "{totals}"
    );
    assert_within_tolerances(&report, "Fox");
    // Independently: Fox's LINEAR keys against the written ones.
    assert_fox_within(&out, 0.01, 0.1);
}

#[test]
fn channels_of_one_key_accessor_share_their_times_where_that_weighs_less() {
    // At a tight tolerance nearly every key of Fox stays: the channels that read one
    // key-time accessor then weigh less keyed alike, sharing one time accessor, and each
    // still stays within its tolerance, checked independently.
    let dir = out_dir("tolerance_shared");
    let out = dir.join("fox.glb");
    let report = compact_bake(
        &testdata("Fox.glb"),
        &out,
        "translation=1e-5,rotation=0.01",
        &[],
    );
    let doc = gltf_json(&out);
    let inputs: std::collections::BTreeSet<u64> = doc["animations"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|a| a["samplers"].as_array().unwrap())
        .map(|s| s["input"].as_u64().unwrap())
        .collect();
    let channels = report["channels"].as_array().unwrap().len();
    assert!(
        inputs.len() * 2 < channels,
        "{} time accessors for {channels} channels",
        inputs.len()
    );
    assert_fox_within(&out, 1e-5, 0.01);
    // The report's errors are those of the keys written, shared times and all: each
    // channel's max is the one found here between its keys (which holds every key and
    // 40 points a gap), to a part in a thousand of its tolerance.
    let found = largest_errors(&testdata("Fox.glb"), &out);
    for (row, (dim, worst)) in report["channels"].as_array().unwrap().iter().zip(found) {
        let tolerance = if dim == 4 { 0.01 } else { 1e-5 };
        let reported = row["baking_error"]["max"].as_f64().unwrap();
        assert!(
            (reported - worst).abs() <= 1e-3 * tolerance,
            "channel {}: {reported} reported, {worst} found",
            row["channel"]
        );
    }
}

/// Asserts that the keys at `out`, played against Fox's own (both LINEAR, measured here by
/// [`largest_errors`]), stay within `translation` (3 components) and `rotation` (degrees).
fn assert_fox_within(out: &Path, translation: f64, rotation: f64) {
    for (dim, worst) in largest_errors(&testdata("Fox.glb"), out) {
        let tolerance = if dim == 4 { rotation } else { translation };
        assert!(worst <= tolerance * 1.001, "{worst} over {tolerance}");
    }
}

/// The JSON of a `.glb`.
fn gltf_json(path: &Path) -> serde_json::Value {
    let bytes = std::fs::read(path).unwrap();
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

#[test]
fn hard_curves_keep_their_keys_where_they_need_them() {
    let dir = out_dir("tolerance_hard");
    let input = dir.join("hard.gltf");
    let n = 400;
    let times: Vec<f32> = (0..n).map(|k| k as f32 / 30.0).collect();
    let channel =
        |f: &dyn Fn(f32) -> [f32; 3]| -> Vec<f32> { times.iter().flat_map(|&t| f(t)).collect() };
    // A straight run, near-constant noise under the tolerance, and fast turns.
    let straight = channel(&|t| [t, 2.0 * t, -t]);
    let noise = channel(&|t| [1.0 + 1e-5 * (t * 977.0).sin(), 2.0, 3.0]);
    let turns = channel(&|t| {
        [
            (t * 9.0).sin() * 5.0,
            (t * 7.0).cos() * 5.0,
            if (t * 3.0) as i32 % 2 == 0 { 0.0 } else { 4.0 },
        ]
    });
    synthetic_gltf(
        &input,
        &[
            (times.clone(), straight, "LINEAR"),
            (times.clone(), noise, "LINEAR"),
            (times.clone(), turns, "LINEAR"),
        ],
    );
    let out = dir.join("hard-out.gltf");
    let tolerance = "0.001";
    let (_, report) = resample_reported(
        &input,
        &out,
        &[
            "--method",
            "source",
            "--tolerance",
            &format!("translation={tolerance}"),
            "-q",
        ],
    );
    validate(&[&out]);
    let keys: Vec<u64> = report["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["keys_out"].as_u64().unwrap())
        .collect();
    // A straight line and noise below the tolerance: their two ends; the turns: most keys.
    assert_eq!(&keys[..2], &[2, 2], "{keys:?}");
    assert!(keys[2] > 100, "{keys:?}");
    for (_, worst) in largest_errors(&input, &out) {
        assert!(worst <= 0.001 * 1.001, "{worst}");
    }
    // A smooth method's curve, keys anywhere: within the tolerance of that curve, as the
    // report measures it, in fewer keys than a dense bake that strays further from it.
    let (_, smooth) = resample_reported(
        &input,
        &dir.join("cm.glb"),
        &["--method", "cm", "--tolerance", "translation=0.01", "-q"],
    );
    let (_, dense) =
        resample_reported(&input, &dir.join("cm-dense.glb"), &["--method", "cm", "-q"]);
    assert_within_tolerances(&smooth, "cm");
    let max = |r: &serde_json::Value| {
        r["totals"]["by_path"]["translation"]["baking_error"]["max"]
            .as_f64()
            .unwrap()
    };
    assert!(
        max(&dense) > max(&smooth),
        "{} {}",
        max(&dense),
        max(&smooth)
    );
    assert!(smooth["totals"]["keys_out"].as_u64() < dense["totals"]["keys_out"].as_u64());
    // On a grid too coarse for the tolerance: a warning, with --quiet too.
    let o = run(&[
        "resample",
        s(&input),
        "-o",
        s(&dir.join("grid.glb")),
        "--method",
        "cm",
        "--fps",
        "5",
        "--tolerance",
        "-q",
    ]);
    assert!(o.status.success());
    assert!(
        stderr(&o).starts_with("warning: ") && stderr(&o).contains("exceed --tolerance"),
        "{}",
        stderr(&o)
    );
    // In a batch too, one line per file, naming it.
    let folder = dir.join("batch-in");
    std::fs::create_dir_all(&folder).unwrap();
    for name in ["a.gltf", "b.gltf"] {
        std::fs::copy(&input, folder.join(name)).unwrap();
    }
    let o = run(&[
        "resample",
        s(&folder),
        "-o",
        s(&dir.join("batch-out")),
        "--method",
        "cm",
        "--fps",
        "5",
        "--tolerance",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    for name in ["a.gltf", "b.gltf"] {
        assert!(
            err.lines().any(|l| l.starts_with("warning: ")
                && l.contains(&format!("{name}: "))
                && l.contains("exceed --tolerance")),
            "{err}"
        );
    }
}

#[test]
fn a_tolerance_below_16_bit_rounding_keeps_floats_and_holds() {
    // 16-bit rounding turns a rotation by up to 0.0035°: at 0.001° most 16-bit keys
    // cannot hold, and choosing them once halved every gap for ever (minutes, gigabytes).
    // Most rotations stay floats, and all meet the tolerance, the curve's keys anywhere.
    let dir = out_dir("tolerance_below_rounding");
    let out = dir.join("fox.glb");
    let (o, report) = resample_reported_within(
        &testdata("Fox.glb"),
        &out,
        &[
            "--paths",
            "all",
            "--method",
            "cm",
            "--tolerance",
            "rotation=0.001",
            "--quantize",
            "-q",
        ],
        std::time::Duration::from_secs(120),
    );
    assert_eq!(
        stderr(&o),
        "",
        "every channel within its tolerance, no warning"
    );
    validate(&[&out]);
    assert_within_tolerances(&report, "Fox at 0.001°");
    // Floats where the rounding cannot hold it (16 bits only where a channel's values
    // round within it: a still pose of round numbers).
    let doc = gltf_json(&out);
    let types: Vec<u64> = doc["animations"][0]["samplers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            doc["accessors"][s["output"].as_u64().unwrap() as usize]["componentType"]
                .as_u64()
                .unwrap()
        })
        .collect();
    let floats = types.iter().filter(|&&t| t == 5126).count();
    assert!(floats * 4 > types.len() * 3, "{types:?}");
    // At 0.1° they are 16-bit.
    let loose = dir.join("loose.glb");
    compact_bake(
        &testdata("Fox.glb"),
        &loose,
        "rotation=0.1",
        &["--quantize"],
    );
    let doc = gltf_json(&loose);
    let rotation = doc["animations"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["target"]["path"] == "rotation")
        .unwrap();
    let sampler = &doc["animations"][0]["samplers"][rotation["sampler"].as_u64().unwrap() as usize];
    assert_eq!(
        doc["accessors"][sampler["output"].as_u64().unwrap() as usize]["componentType"],
        5122
    );
}

#[test]
fn a_tolerance_finer_than_f32_ends_with_a_warning() {
    // Positions near 10 000 are f32 values 0.001 apart: 1e-9 cannot be met by any keys.
    // The run ends with the keys as near as f32 allows (not 4096 between every two, as
    // halving chased the rounding before) and says so.
    let dir = out_dir("tolerance_below_f32");
    let input = dir.join("far.gltf");
    let times: Vec<f32> = (0..200).map(|k| k as f32 / 30.0).collect();
    let values: Vec<f32> = times
        .iter()
        .flat_map(|&t| [1e4 + (t * 3.0).sin(), 1e4 + (t * 2.0).cos(), 1e4])
        .collect();
    synthetic_gltf(&input, &[(times.clone(), values, "LINEAR")]);
    let out = dir.join("far-out.glb");
    let (o, report) = resample_reported_within(
        &input,
        &out,
        &["--method", "cm", "--tolerance", "translation=1e-9", "-q"],
        std::time::Duration::from_secs(60),
    );
    assert!(
        stderr(&o).starts_with("warning: ") && stderr(&o).contains("exceed --tolerance"),
        "{}",
        stderr(&o)
    );
    validate(&[&out]);
    let row = &report["channels"][0];
    let (keys, error) = (
        row["keys_out"].as_u64().unwrap(),
        row["baking_error"]["max"].as_f64().unwrap(),
    );
    assert!(keys <= 16 * times.len() as u64, "{keys} keys");
    // Within a few of f32's steps there (2^-10 near 10 000).
    assert!(error < 4.0 * 2f64.powi(-10), "{error}");
}

#[test]
fn a_weight_curve_beyond_one_is_not_clamped_past_its_tolerance() {
    // MorphStressTest's weights lie in [0, 1]; the centripetal curve through them
    // overshoots 1 by more than the tolerance, 0.001, where 16 bits clamp it to 1 (that
    // channel was 1.0135e-3 off). Where 16 bits cannot meet the tolerance, floats do.
    let dir = out_dir("tolerance_overshoot");
    let out = dir.join("morph.glb");
    let (o, report) = resample_reported(
        &testdata("MorphStressTest.gltf"),
        &out,
        &[
            "--paths",
            "all",
            "--method",
            "centripetal",
            "--tolerance",
            "--quantize",
            "-q",
        ],
    );
    assert_eq!(stderr(&o), "", "no channel over its tolerance");
    validate(&[&out]);
    assert_within_tolerances(&report, "MorphStressTest, centripetal");
}

#[test]
fn sixteen_bit_codes_are_chosen_for_the_playback_not_only_the_keys() {
    // SimpleSkin's one channel: 12 LINEAR keys, of which glTF-Transform drops 4 at a cost
    // of 0.0318°. In floats, 8 keys meet that; in 16 bits with each component's nearest
    // code, the slerp between the kept keys leans off by 0.0321° (their norms change), so
    // all 12 stayed. Codes a step from the nearest bring the 8 within it: 96 bytes.
    let dir = out_dir("tolerance_codes");
    let out = dir.join("skin.glb");
    let tolerance = 0.0318064;
    let report = compact_bake(
        &testdata("SimpleSkin.gltf"),
        &out,
        &format!("rotation={tolerance}"),
        &["--quantize"],
    );
    assert_within_tolerances(&report, "SimpleSkin");
    let row = &report["channels"][0];
    assert_eq!(row["keys_out"], 8, "{row}");
    assert_eq!(report["totals"]["animation_bytes_out"], 96);
    // Independently: the written keys, read back, against the source's own.
    for (_, worst) in largest_errors(&testdata("SimpleSkin.gltf"), &out) {
        assert!(worst <= tolerance * 1.001, "{worst}");
    }
}
