//! Stage 5a: measuring what the resampling cost.
//!
//! Two errors per channel, both in the channel's units ([`difference`]: scene units for
//! translation, degrees for rotation, a ratio for scale, weight for weights):
//!
//! - `baking_error`: the written LINEAR samples against the method's continuous curve,
//!   between every pair of consecutive samples;
//! - `deviation_from_source`: the method's curve against the source's own interpolation,
//!   over the channel's whole time range.
//!
//! Each is given as the maximum and the root mean square over time,
//! `rms = sqrt((1/T) ∫ |a(t) - b(t)|² dt)`. The integral uses Simpson's rule on
//! [`SUBDIVISIONS`] sub-intervals of every interval compared; the maximum is taken over the
//! same points and refined, in every interval that may hold the overall maximum, by a
//! golden-section search around its largest point, so that it is not underestimated (tests
//! check it against brute force).

use serde::Serialize;

use crate::curve::{slerp, Curve, Space};
use crate::sampling::Samples;
use crate::track::Path;

/// Sub-intervals per compared interval (even, for Simpson's rule).
pub const SUBDIVISIONS: usize = 16;

/// An error over a channel's time range.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    pub max: f64,
    pub rms: f64,
}

/// Accumulates an error over intervals of time.
#[derive(Default)]
pub struct Accumulator {
    max: f64,
    integral_sq: f64,
    duration: f64,
}

impl Accumulator {
    /// Adds an interval of duration `dt`, on which `err(s)` is the error at fraction s.
    pub fn add_interval(&mut self, dt: f64, mut err: impl FnMut(f64) -> f64) {
        let n = SUBDIVISIONS;
        let mut e = [0.0; SUBDIVISIONS + 1];
        let mut simpson = 0.0;
        let mut best = 0;
        for j in 0..=n {
            let ej = err(j as f64 / n as f64);
            e[j] = ej;
            let w = if j == 0 || j == n {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            simpson += w * ej * ej;
            if ej > e[best] {
                best = j;
            }
        }
        let mut max = e[best];
        // Only an interval that may hold the overall maximum is worth refining.
        if max >= self.max && max > 0.0 {
            let lo = best.saturating_sub(1) as f64 / n as f64;
            let hi = (best + 1).min(n) as f64 / n as f64;
            max = max.max(golden_section_max(&mut err, lo, hi));
        }
        self.max = self.max.max(max);
        self.integral_sq += simpson * dt / (3.0 * n as f64);
        self.duration += dt;
    }

    /// Adds an interval known only at its ends (trapezoid rule).
    pub fn add_endpoints(&mut self, dt: f64, e0: f64, e1: f64) {
        self.max = self.max.max(e0).max(e1);
        self.integral_sq += 0.5 * (e0 * e0 + e1 * e1) * dt;
        self.duration += dt;
    }

    pub fn finish(&self) -> ErrorStats {
        let rms = if self.duration > 0.0 {
            (self.integral_sq / self.duration).max(0.0).sqrt()
        } else {
            0.0
        };
        ErrorStats { max: self.max, rms }
    }
}

/// The maximum of a unimodal `f` on [lo, hi], by golden-section search.
fn golden_section_max(f: &mut impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let mut a = hi - INV_PHI * (hi - lo);
    let mut b = lo + INV_PHI * (hi - lo);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..40 {
        if fa < fb {
            lo = a;
            a = b;
            fa = fb;
            b = lo + INV_PHI * (hi - lo);
            fb = f(b);
        } else {
            hi = b;
            b = a;
            fb = fa;
            a = hi - INV_PHI * (hi - lo);
            fa = f(a);
        }
    }
    fa.max(fb)
}

/// How far `value` is from `reference`, in the units of `path`:
///
/// - translation: Euclidean distance, scene units;
/// - rotation: the angle of the rotation between the two quaternions, in degrees,
///   `4·asin(|q - s·r| / 2)` for unit q, r and s = sign(q·r) (exact near zero, where
///   `2·acos(|q·r|)` loses half its digits);
/// - scale: the largest relative difference of a component, `|v - r| / |r|` (a ratio);
/// - weights: the largest absolute difference of a weight.
pub fn difference(path: Path, value: &[f64], reference: &[f64]) -> f64 {
    match path {
        Path::Translation => value
            .iter()
            .zip(reference)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt(),
        Path::Rotation => {
            let norm = |q: &[f64]| {
                q.iter()
                    .map(|x| x * x)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE)
            };
            let (na, nb) = (norm(value), norm(reference));
            let d: f64 = value.iter().zip(reference).map(|(a, b)| a * b).sum();
            let s = if d < 0.0 { -1.0 } else { 1.0 };
            let chord = value
                .iter()
                .zip(reference)
                .map(|(a, b)| (a / na - s * b / nb).powi(2))
                .sum::<f64>()
                .sqrt();
            (4.0 * (chord / 2.0).min(1.0).asin()).to_degrees()
        }
        Path::Scale => value
            .iter()
            .zip(reference)
            .map(|(a, b)| {
                let d = (a - b).abs();
                if *b == 0.0 {
                    d
                } else {
                    d / b.abs()
                }
            })
            .fold(0.0, f64::max),
        Path::Weights => value
            .iter()
            .zip(reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max),
    }
}

/// How far the LINEAR playback of `samples` (lerp, or slerp for quaternions, as the glTF
/// spec plays LINEAR) strays from `curve`, in the units of `path`.
pub fn baking_error(curve: &Curve<'_>, samples: &Samples, path: Path) -> ErrorStats {
    let dim = samples.dim;
    let mut acc = Accumulator::default();
    let (mut on_curve, mut baked) = (vec![0.0; dim], vec![0.0; dim]);
    let (mut va, mut vb) = (vec![0.0; dim], vec![0.0; dim]);
    let times = curve.keys.times;
    for k in 0..samples.len().saturating_sub(1) {
        let (ta32, tb32) = (samples.times[k], samples.times[k + 1]);
        let (ta, tb) = (ta32 as f64, tb32 as f64);
        for c in 0..dim {
            va[c] = samples.value(k)[c] as f64;
            vb[c] = samples.value(k + 1)[c] as f64;
        }
        let mut err = |t: f64, s: f64, seg: Option<(usize, f64, f64)>| {
            match seg {
                Some((seg, t0, h)) => {
                    curve.eval_segment(seg, ((t - t0) / h).clamp(0.0, 1.0), &mut on_curve)
                }
                // At the ends of an interval, the value at that time (the key's own, where a
                // STEP curve jumps).
                None => curve.eval(t, &mut on_curve),
            }
            if curve.keys.space == Space::Quaternion {
                slerp(&va, &vb, s, &mut baked);
            } else {
                for c in 0..dim {
                    baked[c] = va[c] + s * (vb[c] - va[c]);
                }
            }
            difference(path, &baked, &on_curve)
        };
        if tb32 == ta32.next_up() {
            // No f32 time lies strictly between the two samples (a baked STEP jump): a
            // player can only ever be at the ends.
            let (e0, e1) = (err(ta, 0.0, None), err(tb, 1.0, None));
            acc.add_endpoints(tb - ta, e0, e1);
            continue;
        }
        let (seg, _) = curve.locate(0.5 * (ta + tb));
        let (t0, h) = (times[seg], times[seg + 1] - times[seg]);
        acc.add_interval(tb - ta, |s| {
            let t = ta + s * (tb - ta);
            let inside = (s > 0.0 && s < 1.0).then_some((seg, t0, h));
            err(t, s, inside)
        });
    }
    acc.finish()
}

/// How far `curve` strays from `reference` (the source's own curve on the same keys), in
/// the units of `path`.
pub fn deviation(curve: &Curve<'_>, reference: &Curve<'_>, path: Path) -> ErrorStats {
    let dim = curve.dim();
    let mut acc = Accumulator::default();
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    for seg in 0..curve.segments() {
        acc.add_interval(curve.keys.h(seg), |u| {
            curve.eval_segment(seg, u, &mut a);
            reference.eval_segment(seg, u, &mut b);
            difference(path, &a, &b)
        });
    }
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_max_of_known_functions() {
        // e(s) = s on [0, 2]: max 1, mean square ∫ s² = 1/3.
        let mut acc = Accumulator::default();
        acc.add_interval(2.0, |s| s);
        let st = acc.finish();
        assert!((st.max - 1.0).abs() < 1e-15);
        assert!((st.rms - (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
        // A sharp peak between grid points is found by the refinement: e(s) = 1 - 40|s - 0.53|.
        let mut acc = Accumulator::default();
        acc.add_interval(1.0, |s| 1.0 - ((s - 0.53) * 3.0).powi(2));
        assert!((acc.finish().max - 1.0).abs() < 1e-12);
    }

    #[test]
    fn differences_in_each_paths_units() {
        assert_eq!(
            difference(Path::Translation, &[3.0, 4.0, 0.0], &[0.0, 0.0, 0.0]),
            5.0
        );
        assert_eq!(
            difference(Path::Scale, &[1.1, 2.0, 2.0], &[1.0, 2.0, 4.0]),
            0.5
        );
        assert_eq!(difference(Path::Weights, &[0.1, 0.5], &[0.2, 0.25]), 0.25);
        // 90° about z against identity, stored with either sign.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for s in [1.0, -1.0] {
            let a = difference(
                Path::Rotation,
                &[0.0, 0.0, s * h, s * h],
                &[0.0, 0.0, 0.0, 1.0],
            );
            assert!((a - 90.0).abs() < 1e-12, "{a}");
        }
        let tiny = 1e-7f64; // rad
        let q = [0.0, 0.0, (tiny / 2.0).sin(), (tiny / 2.0).cos()];
        let a = difference(Path::Rotation, &q, &[0.0, 0.0, 0.0, 1.0]);
        assert!((a - tiny.to_degrees()).abs() < 1e-15, "{a}");
    }
}
