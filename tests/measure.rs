//! The report's errors against brute force: the max is not underestimated and the rms is
//! the integral it claims to be.

mod common;

use common::testdata;
use gltf_resample::internals as kernel;
use gltf_resample::internals as measure;
use gltf_resample::internals::Asset;
use gltf_resample::internals::{self as sampling, Rule};
use gltf_resample::internals::{self as track, TargetPath};
use gltf_resample::internals::{by_name, Ends, Input, Method};

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn reported_errors_match_brute_force() {
    let asset = Asset::open(&testdata("linear_jitter.glb")).unwrap();
    let location = track::channels(&asset)
        .find(|l| l.path == track::TargetPath::Translation)
        .unwrap();
    let track = track::read(&asset, location).unwrap();
    let input = Input::from_track(&track, Ends::Paper);
    for name in ["cm", "cmp", "bp"] {
        let method: &dyn Method = by_name(name).unwrap();
        let curve = method.fit(&input).unwrap();
        let source = by_name("source").unwrap().fit(&input).unwrap();
        let samples = sampling::bake(&curve, Rule::Du(0.5), &track.values);
        let bake = measure::baking_error(&curve, samples.view(), TargetPath::Translation, None);
        let dev = measure::deviation(&curve, &source, TargetPath::Translation);

        // Brute force: 4000 points per sample interval, plain Riemann sums.
        let (mut max, mut sum, mut total) = (0.0f64, 0.0, 0.0);
        let (mut on, mut off) = ([0.0; 3], [0.0; 3]);
        let (mut dmax, mut dsum) = (0.0f64, 0.0);
        let n = 4000;
        for k in 0..samples.len() - 1 {
            let (ta, tb) = (samples.times[k] as f64, samples.times[k + 1] as f64);
            for j in 0..n {
                let s = (j as f64 + 0.5) / n as f64;
                let t = ta + s * (tb - ta);
                curve.eval(t, &mut on);
                for (c, o) in off.iter_mut().enumerate() {
                    let (a, b) = (samples.value(k)[c] as f64, samples.value(k + 1)[c] as f64);
                    *o = a + s * (b - a);
                }
                let e = dist(&on, &off);
                max = max.max(e);
                sum += e * e * (tb - ta) / n as f64;
                source.eval(t, &mut off);
                let d = dist(&on, &off);
                dmax = dmax.max(d);
                dsum += d * d * (tb - ta) / n as f64;
            }
            total += tb - ta;
        }
        let (rms, drms) = ((sum / total).sqrt(), (dsum / total).sqrt());
        assert!(
            bake.max >= max * (1.0 - 1e-6),
            "{name}: baking max {} < brute {max}",
            bake.max
        );
        assert!(
            bake.max <= max * (1.0 + 1e-3),
            "{name}: baking max {} > brute {max}",
            bake.max
        );
        assert!(
            (bake.rms - rms).abs() <= 1e-3 * rms,
            "{name}: baking rms {} vs {rms}",
            bake.rms
        );
        assert!(
            dev.max >= dmax * (1.0 - 1e-6) && dev.max <= dmax * (1.0 + 1e-3),
            "{name}: {} vs {dmax}",
            dev.max
        );
        assert!(
            (dev.rms - drms).abs() <= 1e-3 * drms,
            "{name}: deviation rms {} vs {drms}",
            dev.rms
        );
    }
}

/// Brute force of the baking error: `n` points per sample interval, the curve against the
/// spec's LINEAR playback (lerp, or slerp for rotations), plain Riemann sums.
fn brute_baking_error(
    curve: &gltf_resample::internals::Curve<'_>,
    samples: &sampling::Samples,
    path: TargetPath,
    n: usize,
) -> (f64, f64) {
    let dim = samples.dim;
    let (mut max, mut sum, mut total) = (0.0f64, 0.0, 0.0);
    let (mut on, mut off) = (vec![0.0; dim], vec![0.0; dim]);
    for k in 0..samples.len() - 1 {
        let (ta, tb) = (samples.times[k] as f64, samples.times[k + 1] as f64);
        let a: Vec<f64> = samples.value(k).iter().map(|&v| v as f64).collect();
        let b: Vec<f64> = samples.value(k + 1).iter().map(|&v| v as f64).collect();
        for j in 0..=n {
            let s = j as f64 / n as f64;
            curve.eval(ta + s * (tb - ta), &mut on);
            if path == TargetPath::Rotation {
                gltf_resample::internals::slerp(&a, &b, s, &mut off);
            } else {
                for c in 0..dim {
                    off[c] = a[c] + s * (b[c] - a[c]);
                }
            }
            let e = measure::difference(path, &off, &on);
            max = max.max(e);
            if j < n {
                sum += e * e * (tb - ta) / n as f64;
            }
        }
        total += tb - ta;
    }
    (max, (sum / total).sqrt())
}

#[test]
fn baking_error_matches_brute_force_by_frame_rate_and_by_du() {
    // Small steps between keys (jittered mocap-like motion) and large ones (a quarter turn
    // a key).
    for file in ["linear_jitter.glb", "AnimatedTriangle.gltf"] {
        let asset = Asset::open(&testdata(file)).unwrap();
        for location in track::channels(&asset) {
            let track = track::read(&asset, location.clone()).unwrap();
            let input = Input::from_track(&track, Ends::Paper);
            // source and linear are measured piecewise, cm and bp densely.
            for name in ["source", "linear", "cm", "bp"] {
                let curve = by_name(name).unwrap().fit(&input).unwrap();
                // At 47 fps the samples fall between the keys: every key is a kink to find.
                for rule in [Rule::Fps(47.0), Rule::Du(0.3)] {
                    let samples = sampling::bake(&curve, rule, &track.values);
                    let (max, rms) = brute_baking_error(&curve, &samples, location.path, 2000);
                    let what = format!("{file} {name} {:?} {rule:?}", location.path);
                    assert!(max > 0.0, "{what}: nothing to measure");
                    // The measure evaluating the curve at the samples itself, and, by frame
                    // rate, the one reading the bake's own f64 values there (the pipeline's).
                    let mut measured = vec![(
                        "evaluated",
                        measure::baking_error(&curve, samples.view(), location.path, None),
                    )];
                    if kernel::bakes_exact(&curve, rule) {
                        let mut values = vec![0.0f32; samples.values.len()];
                        let mut exact = vec![f64::NAN; values.len()];
                        assert!(kernel::bake_values_exact(
                            &curve,
                            rule,
                            &track.values,
                            &samples.times,
                            &mut values,
                            &mut exact,
                        ));
                        assert_eq!(values, samples.values, "{what}: the same bake");
                        let view = sampling::SampleView {
                            times: &samples.times,
                            values: &values,
                            dim: samples.dim,
                        };
                        let got = measure::baking_error(&curve, view, location.path, Some(&exact));
                        measured.push(("from the bake's values", got));
                    }
                    // Exact for vectors; for rotations the angle between two slerp arcs is
                    // all but a parabola across a piece, found to within 0.1 %.
                    let under = if location.path == TargetPath::Rotation {
                        1e-3
                    } else {
                        1e-9
                    };
                    for (how, got) in measured {
                        assert!(
                            got.max >= max * (1.0 - under) && got.max <= max * (1.0 + 1e-3),
                            "{what}, {how}: max {} vs brute {max}",
                            got.max
                        );
                        // (Under ΔU a LINEAR curve's samples are exact but for f32 rounding:
                        // the absolute term is for that noise.)
                        assert!(
                            (got.rms - rms).abs() <= 2e-3 * rms + 1e-9,
                            "{what}, {how}: rms {} vs brute {rms}",
                            got.rms
                        );
                    }
                }
            }
        }
    }
}
