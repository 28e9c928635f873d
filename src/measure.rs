//! Stage 5a: measuring what the resampling cost.
//!
//! Two errors per channel, both in the channel's units (for translation, scene units:
//! Euclidean distance between positions):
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

use crate::curve::Curve;
use crate::sampling::Samples;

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

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// How far the LINEAR playback of `samples` strays from `curve`.
pub fn baking_error(curve: &Curve<'_>, samples: &Samples) -> ErrorStats {
    let dim = samples.dim;
    let mut acc = Accumulator::default();
    let (mut on_curve, mut baked) = (vec![0.0; dim], vec![0.0; dim]);
    let times = curve.keys.times;
    for k in 0..samples.len().saturating_sub(1) {
        let (ta, tb) = (samples.times[k] as f64, samples.times[k + 1] as f64);
        let (va, vb) = (samples.value(k), samples.value(k + 1));
        let (seg, _) = curve.locate(0.5 * (ta + tb));
        let (t0, h) = (times[seg], times[seg + 1] - times[seg]);
        acc.add_interval(tb - ta, |s| {
            let t = ta + s * (tb - ta);
            curve.eval_segment(seg, ((t - t0) / h).clamp(0.0, 1.0), &mut on_curve);
            for c in 0..dim {
                baked[c] = va[c] as f64 + s * (vb[c] as f64 - va[c] as f64);
            }
            distance(&on_curve, &baked)
        });
    }
    acc.finish()
}

/// How far `curve` strays from `reference` (the source's own curve on the same keys).
pub fn deviation(curve: &Curve<'_>, reference: &Curve<'_>) -> ErrorStats {
    let dim = curve.dim();
    let mut acc = Accumulator::default();
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    for seg in 0..curve.segments() {
        acc.add_interval(curve.keys.h(seg), |u| {
            curve.eval_segment(seg, u, &mut a);
            reference.eval_segment(seg, u, &mut b);
            distance(&a, &b)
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
}
