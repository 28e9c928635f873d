//! Measuring what the resampling cost.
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
//! `rms = sqrt((1/T) ∫ |a(t) - b(t)|² dt)`.
//!
//! Where the curve is LINEAR (lerp or slerp segments), the baking error is computed between
//! the breaks of curve and playback (keys and sample times, merged), where both are single
//! pieces ([`baking_error`] says how). Elsewhere, the integral uses Simpson's rule on
//! [`SUBDIVISIONS`] sub-intervals of every key segment ([`BAKING_SUBDIVISIONS`] of every
//! interval between written samples, cut at the keys inside it for Hermite curves, whose
//! pieces are then single cubics evaluated from their coefficients, `HermitePiece`); the
//! maximum is taken over the same points and then
//! refined, in the intervals whose coarse maximum comes within 2 % of the largest, by a
//! golden-section search around their largest point, so that it is not underestimated
//! (tests check both against brute force).

use serde::Serialize;

mod exact;
mod metric;

pub(crate) use metric::DEGREES_PER_RADIAN_OF_HALF;
pub(crate) mod world;

use crate::asset::track::TargetPath;
use crate::bake::SampleView;
use crate::curve::{element, fraction, Curve, Shape, SlerpArc, Space};

/// Sub-intervals per key segment compared by [`deviation`] (even, for Simpson's rule).
pub(crate) const SUBDIVISIONS: usize = 16;
/// Sub-intervals per interval between two written samples, for [`baking_error`]: such an
/// interval is short and its error close to a parabola, on which Simpson's rule with 8 is
/// within 0.05 % of the rms (tests check both against brute force).
pub(crate) const BAKING_SUBDIVISIONS: usize = 8;

/// An error over a channel's time range.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    /// The largest difference.
    pub max: f64,
    /// The root mean square over time.
    pub rms: f64,
}

/// Accumulates an error over intervals of time.
#[derive(Default)]
pub(crate) struct Accumulator {
    max: f64,
    /// The largest squared error added by [`Accumulator::add_three_squared`].
    max_sq: f64,
    integral_sq: f64,
    duration: f64,
}

impl Accumulator {
    /// Adds an interval of duration `dt`, on which `err_sq(s)` is the squared error at
    /// fraction s, sampled at `n` + 1 points (n even): squared, as the integral needs it,
    /// so that no point pays for a square root that the sum would square again. Returns the
    /// largest error (the root of the largest square, the same float as the largest root)
    /// and its index, for [`Accumulator::refine`].
    pub(crate) fn add_interval(
        &mut self,
        dt: f64,
        n: usize,
        mut err_sq: impl FnMut(f64) -> f64,
    ) -> (f64, usize) {
        let mut simpson = 0.0;
        let (mut best_sq, mut best_j) = (0.0, 0);
        for j in 0..=n {
            let e_sq = err_sq(j as f64 / n as f64);
            let w = if j == 0 || j == n {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            simpson += w * e_sq;
            if e_sq > best_sq {
                (best_sq, best_j) = (e_sq, j);
            }
        }
        let best = best_sq.sqrt();
        self.max = self.max.max(best);
        self.integral_sq += simpson * dt / (3.0 * n as f64);
        self.duration += dt;
        (best, best_j)
    }

    /// Refines the maximum around sample `best_j` of an interval already added, by a
    /// golden-section search between its neighbours.
    pub(crate) fn refine(&mut self, best_j: usize, n: usize, err: impl FnMut(f64) -> f64) {
        let lo = best_j.saturating_sub(1) as f64 / n as f64;
        let hi = (best_j + 1).min(n) as f64 / n as f64;
        let mut err = err;
        self.max = self.max.max(golden_section_max(&mut err, lo, hi));
    }

    /// Adds an interval of duration `dt` on which the squared error is `a`, `m` and `b` at
    /// its start, middle and end and smooth in between: Simpson's rule for its integral
    /// (exact where it is a polynomial of degree up to three), and for the maximum the three
    /// values and, where they bend down, the vertex of their parabola.
    #[inline]
    pub(crate) fn add_three_squared(&mut self, dt: f64, a: f64, m: f64, b: f64) {
        let (max, integral) = three_squared(dt, a, m, b, true);
        self.max_sq = larger(self.max_sq, max);
        self.integral_sq += integral;
        self.duration += dt;
    }

    /// Adds an interval known only at its ends (trapezoid rule).
    pub(crate) fn add_endpoints(&mut self, dt: f64, e0: f64, e1: f64) {
        self.max = self.max.max(e0).max(e1);
        self.integral_sq += 0.5 * (e0 * e0 + e1 * e1) * dt;
        self.duration += dt;
    }

    /// Adds what `other` accumulated.
    pub(crate) fn absorb(&mut self, other: &Accumulator) {
        self.max = self.max.max(other.max);
        self.max_sq = larger(self.max_sq, other.max_sq);
        self.integral_sq += other.integral_sq;
        self.duration += other.duration;
    }

    pub(crate) fn finish(&self) -> ErrorStats {
        let rms = if self.duration > 0.0 {
            (self.integral_sq / self.duration).max(0.0).sqrt()
        } else {
            0.0
        };
        ErrorStats {
            max: self.max.max(self.max_sq.sqrt()),
            rms,
        }
    }
}

/// [`Accumulator::add_three_squared`]'s largest value and integral of an interval; the
/// vertex is looked at only if the squared error `may_bend` down inside (it cannot where
/// it is a convex function of time, the square of a distance that changes linearly).
#[inline(always)]
fn three_squared(dt: f64, a: f64, m: f64, b: f64, may_bend: bool) -> (f64, f64) {
    let mut max = larger(larger(a, m), b);
    if !may_bend {
        return (max, (a + 4.0 * m + b) * dt * (1.0 / 6.0));
    }
    // p(s) = a + lin·s + quad·s² through the three values; its vertex is computed whether
    // or not it counts, and chosen by `&`, not `&&`, so that this is free of branches: four
    // intervals run as one vector, and a piece on its own is not held up by a test that
    // follows no pattern the CPU could predict.
    let (lin, quad) = (4.0 * m - 3.0 * a - b, 2.0 * (a + b) - 4.0 * m);
    let s = -lin / (2.0 * quad);
    let vertex = a + lin * s + quad * s * s;
    let bends = (quad < 0.0) & (s > 0.0) & (s < 1.0) & (vertex > max);
    max = if bends { vertex } else { max };
    (max, (a + 4.0 * m + b) * dt * (1.0 / 6.0))
}

/// The larger of two errors, as one comparison (`f64::max` also orders NaN, which the
/// errors of finite keys never are, at several instructions a call in the hottest loop).
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The maximum of a unimodal `f` on [lo, hi], by golden-section search.
fn golden_section_max(f: &mut impl FnMut(f64) -> f64, lo: f64, hi: f64) -> f64 {
    golden_section_argmax(f, lo, hi).1
}

/// Where on [lo, hi] a unimodal `f` is largest, and its value there.
fn golden_section_argmax(f: &mut impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> (f64, f64) {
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
    if fa >= fb {
        (a, fa)
    } else {
        (b, fb)
    }
}

/// How far `value` is from `reference`, in the units of `path`:
///
/// - translation: Euclidean distance, scene units;
/// - rotation: the angle of the rotation between the two quaternions, in degrees,
///   `2·atan2(|q∧r|, |q·r|)` (exact near zero, where `2·acos(|q·r|)` loses half its
///   digits, and for quaternions that are not quite unit);
/// - scale: the largest relative difference of a component, `|v - r| / |r|` (a ratio);
/// - weights: the largest absolute difference of a weight.
#[inline(always)]
pub fn difference(path: TargetPath, value: &[f64], reference: &[f64]) -> f64 {
    difference_squared(path, value, reference).sqrt()
}

/// The square of [`difference`], without its square root (and, for small angles, without
/// an inverse sine): what integrals of squared error and comparisons need.
#[inline(always)]
pub(crate) fn difference_squared(path: TargetPath, value: &[f64], reference: &[f64]) -> f64 {
    // One formula for every caller: that of the plain intervals' loops.
    #[inline(always)]
    fn by_path<const D: usize>(path: TargetPath, value: &[f64], reference: &[f64]) -> f64 {
        let (v, r): (&[f64; D], &[f64; D]) = match (value.try_into(), reference.try_into()) {
            (Ok(v), Ok(r)) => (v, r),
            _ => panic!("{D} components each"),
        };
        match path {
            TargetPath::Translation => metric::measured::<D, metric::Distance>(v, r),
            TargetPath::Rotation => {
                assert!(D == 4, "a rotation has four components");
                metric::measured::<D, metric::Angle>(v, r)
            }
            TargetPath::Scale => metric::measured::<D, metric::Ratio>(v, r),
            TargetPath::Weights | TargetPath::Pointer => {
                metric::measured::<D, metric::Largest>(v, r)
            }
        }
    }
    match value.len() {
        1 => by_path::<1>(path, value, reference),
        2 => by_path::<2>(path, value, reference),
        3 => by_path::<3>(path, value, reference),
        4 => by_path::<4>(path, value, reference),
        _ => {
            // Many morph weights (a rotation has four components).
            assert!(
                path == TargetPath::Weights,
                "{path:?} of {} components",
                value.len()
            );
            value
                .iter()
                .zip(reference)
                .fold(0.0, |so_far, (a, b)| larger(so_far, (a - b) * (a - b)))
        }
    }
}

/// Intervals whose coarse maximum is within this fraction of the largest one are refined:
/// 16 samples an interval cannot miss the maximum by more than a few parts in a thousand.
const REFINE_WITHIN: f64 = 0.98;
/// At most this many intervals are refined (ties beyond it hold the same maximum).
const REFINE_AT_MOST: usize = 64;

/// The intervals that may hold the maximum, gathered as they are measured for
/// [`refine_top`]: each as (coarse max, the interval, the index of its largest sample).
/// Only those within [`REFINE_WITHIN`] of the largest coarse maximum so far are kept (the
/// largest only grows, so an interval below it then is below it at the end), and of those
/// at most twice [`REFINE_AT_MOST`]: memory does not grow with a channel's samples.
struct Candidates<P> {
    kept: Vec<(f64, P, usize)>,
    /// The largest coarse maximum offered.
    top: f64,
}

impl<P> Default for Candidates<P> {
    fn default() -> Self {
        Candidates {
            kept: Vec::new(),
            top: 0.0,
        }
    }
}

impl<P> Candidates<P> {
    fn offer(&mut self, best: f64, interval: P, j: usize) {
        if best < REFINE_WITHIN * self.top {
            return;
        }
        self.top = self.top.max(best);
        self.kept.push((best, interval, j));
        if self.kept.len() > 2 * REFINE_AT_MOST {
            self.select();
        }
    }

    /// Those within [`REFINE_WITHIN`] of the top, largest first, at most
    /// [`REFINE_AT_MOST`] (the first offered among equals).
    fn select(&mut self) {
        let top = self.top;
        self.kept.retain(|c| c.0 >= REFINE_WITHIN * top);
        self.kept.sort_by(|a, b| b.0.total_cmp(&a.0));
        self.kept.truncate(REFINE_AT_MOST);
    }
}

/// Refines the accumulated maximum in the intervals that may hold it; `err(interval, s)`
/// evaluates the error again.
fn refine_top<P>(
    acc: &mut Accumulator,
    n: usize,
    mut candidates: Candidates<P>,
    mut err: impl FnMut(&P, f64) -> f64,
) {
    if candidates.top == 0.0 {
        return;
    }
    candidates.select();
    for (_, interval, j) in &candidates.kept {
        acc.refine(*j, n, |s| err(interval, s));
    }
}

/// The baked playback and the curve on one interval between two samples, set up once per
/// interval (its arc, its segment) so that each evaluation inside it is cheap.
struct BakeProbe<'c, 's> {
    curve: &'c Curve<'c>,
    samples: SampleView<'s>,
    path: TargetPath,
    interval: usize,
    ta: f64,
    tb: f64,
    va: Vec<f64>,
    vb: Vec<f64>,
    arc: Option<SlerpArc>,
    segment: (usize, f64, f64),
    straddles: bool,
    on_curve: Vec<f64>,
    baked: Vec<f64>,
}

impl<'c, 's> BakeProbe<'c, 's> {
    fn new(curve: &'c Curve<'c>, samples: SampleView<'s>, path: TargetPath) -> Self {
        let dim = samples.dim;
        BakeProbe {
            curve,
            samples,
            path,
            interval: usize::MAX,
            ta: 0.0,
            tb: 0.0,
            va: vec![0.0; dim],
            vb: vec![0.0; dim],
            arc: None,
            segment: (0, 0.0, 1.0),
            straddles: false,
            on_curve: vec![0.0; dim],
            baked: vec![0.0; dim],
        }
    }

    /// Moves to the interval between samples k and k + 1.
    fn at(&mut self, k: usize) {
        if self.interval == k {
            return;
        }
        self.interval = k;
        let s = self.samples;
        (self.ta, self.tb) = (s.times[k] as f64, s.times[k + 1] as f64);
        for c in 0..s.dim {
            self.va[c] = s.value(k)[c] as f64;
            self.vb[c] = s.value(k + 1)[c] as f64;
        }
        self.arc = (self.curve.keys.space == Space::Quaternion)
            .then(|| SlerpArc::between(&self.va, &self.vb));
        let (seg, _) = self.curve.locate(0.5 * (self.ta + self.tb));
        let times = self.curve.keys.times;
        self.segment = (seg, times[seg], times[seg + 1] - times[seg]);
        // An interval between samples may hold keys (sampling by frame rate): then each
        // evaluation finds its own segment.
        self.straddles = times[seg] > self.ta || times[seg + 1] < self.tb;
    }

    /// The error at fraction s of the current interval.
    fn err(&mut self, s: f64) -> f64 {
        self.err_squared(s).sqrt()
    }

    /// The squared error at fraction s of the current interval.
    fn err_squared(&mut self, s: f64) -> f64 {
        let t = self.ta + s * (self.tb - self.ta);
        if s == 0.0 || s == 1.0 || self.straddles {
            // At the ends of an interval, the value at that time (the key's own, where a
            // STEP curve jumps).
            self.curve.eval_near(self.segment.0, t, &mut self.on_curve);
        } else {
            let (seg, t0, h) = self.segment;
            self.curve
                .eval_segment(seg, ((t - t0) / h).clamp(0.0, 1.0), &mut self.on_curve);
        }
        match &self.arc {
            Some(arc) => arc.eval(&self.va, &self.vb, s, &mut self.baked),
            None => {
                for c in 0..self.va.len() {
                    self.baked[c] = self.va[c] + s * (self.vb[c] - self.va[c]);
                }
            }
        }
        difference_squared(self.path, &self.baked, &self.on_curve)
    }
}

/// How far the LINEAR playback of `samples` (lerp, or slerp for quaternions, as the glTF
/// spec plays LINEAR) strays from `curve`, in the units of `path`.
///
/// Where the curve itself is LINEAR (lerp or slerp segments) the two are piecewise linear
/// with breaks only at the curve's keys and the samples' times, and `piecewise_error`
/// measures them exactly between consecutive breaks; other curves are sampled densely
/// (`BAKING_SUBDIVISIONS` per interval, refined).
///
/// `exact`, if given, holds the curve's value at each sample's time, in f64, as the bake
/// computed it before rounding it to f32 ([`crate::bake::bake_values_exact`]): the
/// LINEAR measure then reads it rather than evaluating the curve there again.
pub fn baking_error(
    curve: &Curve<'_>,
    samples: SampleView<'_>,
    path: TargetPath,
    exact: Option<&[f64]>,
) -> ErrorStats {
    let pieces = curve.keys.len() >= 2;
    match (&curve.shape, curve.keys.space, samples.dim) {
        (Shape::Linear, _, _) if pieces => piecewise_error(curve, samples, path, exact),
        (Shape::Hermite { outgoing, incoming }, space, dim)
            if pieces && samples.len() >= 2 && dim <= 4 =>
        {
            let tangents = (outgoing.as_slice(), incoming.as_slice());
            let keys = &curve.keys;
            match (space, dim) {
                (Space::Quaternion, 4) => dense_hermite::<4>(keys, tangents, samples, path),
                (Space::Quaternion, _) => dense_baking_error(curve, samples, path),
                (_, 1) => dense_hermite::<1>(keys, tangents, samples, path),
                (_, 2) => dense_hermite::<2>(keys, tangents, samples, path),
                (_, 3) => dense_hermite::<3>(keys, tangents, samples, path),
                _ => dense_hermite::<4>(keys, tangents, samples, path),
            }
        }
        _ => dense_baking_error(curve, samples, path),
    }
}

/// One piece of the playback between two samples that lies inside one Hermite segment,
/// from time `start` to `end`: there the curve is a cubic in the piece's own parameter
/// s ∈ [0, 1] (eq. 7 with u = u_start + s·(end - start)/h, shifted to s once; normalized
/// for quaternions) and the playback a lerp (slerp for quaternions) between the two
/// samples, so each point of the dense measure is a few multiply-adds rather than a call
/// of the curve's evaluator.
struct HermitePiece<const D: usize> {
    /// Σ_i `curve[c][i]`·sⁱ, component c.
    curve: [[f64; 4]; D],
    /// The samples at either end of the playback, and the fractions of it at which the
    /// piece starts and ends.
    va: [f64; D],
    vb: [f64; D],
    fractions: (f64, f64),
    /// The playback's arc, for quaternions.
    arc: Option<SlerpArc>,
}

impl<const D: usize> HermitePiece<D> {
    /// The piece of segment `seg` from `start` to `end`, inside the playback from sample
    /// (`ta`, `va`) to (`tb`, `vb`).
    #[inline(always)]
    fn new(
        keys: &crate::curve::Keys<'_>,
        (outgoing, incoming): (&[f64], &[f64]),
        seg: usize,
        (start, end): (f64, f64),
        (ta, va): (f64, [f64; D]),
        (tb, vb): (f64, [f64; D]),
    ) -> Self {
        let (t0, h) = (keys.times[seg], keys.times[seg + 1] - keys.times[seg]);
        let (ua, r) = ((start - t0) / h, (end - start) / h);
        let p0: [f64; D] = key_at(keys, seg);
        let p1: [f64; D] = key_at(keys, seg + 1);
        let curve = std::array::from_fn(|c| {
            let (m0, m1) = (outgoing[seg * D + c], incoming[seg * D + c]);
            // Eq. 7 multiplied out: P(u) = a0 + a1·u + a2·u² + a3·u³.
            let (a0, a1) = (p0[c], m0);
            let a2 = 3.0 * (p1[c] - p0[c]) - 2.0 * m0 - m1;
            let a3 = 2.0 * (p0[c] - p1[c]) + m0 + m1;
            // Taylor shift to u = ua + r·s: P and its derivatives at ua.
            [
                a0 + ua * (a1 + ua * (a2 + ua * a3)),
                r * (a1 + ua * (2.0 * a2 + 3.0 * ua * a3)),
                r * r * (a2 + 3.0 * ua * a3),
                r * r * r * a3,
            ]
        });
        let quaternion = keys.space == Space::Quaternion;
        HermitePiece {
            curve,
            va,
            vb,
            fractions: (fraction(start, ta, tb), fraction(end, ta, tb)),
            arc: quaternion.then(|| SlerpArc::between(&va, &vb)),
        }
    }

    /// The baking error at fraction s of the piece: the playback against the curve.
    #[inline(always)]
    fn err(&self, path: TargetPath, s: f64) -> f64 {
        self.err_squared(path, s).sqrt()
    }

    /// The square of [`HermitePiece::err`].
    #[inline(always)]
    fn err_squared(&self, path: TargetPath, s: f64) -> f64 {
        let (on_curve, played) = self.at(s);
        difference_squared(path, &played, &on_curve)
    }

    /// The curve and the playback at fraction s of the piece.
    #[inline(always)]
    fn at(&self, s: f64) -> ([f64; D], [f64; D]) {
        let mut on_curve: [f64; D] = std::array::from_fn(|c| {
            let b = &self.curve[c];
            b[0] + s * (b[1] + s * (b[2] + s * b[3]))
        });
        let (f0, f1) = self.fractions;
        let f = f0 + s * (f1 - f0);
        let played = match &self.arc {
            Some(arc) => {
                crate::curve::normalize(&mut on_curve);
                arc.eval_fixed(&self.va, &self.vb, f)
            }
            None => lerp(&self.va, &self.vb, f),
        };
        (on_curve, played)
    }
}

/// [`dense_baking_error`] of a Hermite curve of up to four components (vectors, or
/// quaternions normalized): the same points, Simpson's rule and refinement, on
/// [`HermitePiece`]s (an interval between samples that holds keys is
/// cut at them, so that each piece is one cubic).
fn dense_hermite<const D: usize>(
    keys: &crate::curve::Keys<'_>,
    tangents: (&[f64], &[f64]),
    samples: SampleView<'_>,
    path: TargetPath,
) -> ErrorStats {
    let key_times = keys.times;
    let last_seg = key_times.len() - 2;
    let mut acc = Accumulator::default();
    // The pieces that may hold the maximum, (segment, start, end, sample interval), for the
    // refinement: a few, however many samples.
    let mut candidates = Candidates::default();
    let piece_of = |&(seg, start, end, k): &(usize, f64, f64, usize)| {
        let (ta, tb) = (samples.times[k] as f64, samples.times[k + 1] as f64);
        let (va, vb) = (sample_at::<D>(&samples, k), sample_at::<D>(&samples, k + 1));
        HermitePiece::<D>::new(keys, tangents, seg, (start, end), (ta, va), (tb, vb))
    };
    // The next key strictly after the current time.
    let mut key = 1;
    for k in 0..samples.len() - 1 {
        let (ta32, tb32) = (samples.times[k], samples.times[k + 1]);
        let (ta, tb) = (ta32 as f64, tb32 as f64);
        while key < key_times.len() && key_times[key] <= ta {
            key += 1;
        }
        let mut start = ta;
        loop {
            let end = if key < key_times.len() && key_times[key] < tb {
                key_times[key]
            } else {
                tb
            };
            let place = ((key - 1).min(last_seg), start, end, k);
            let piece = piece_of(&place);
            if tb32 == ta32.next_up() {
                // No f32 time lies strictly between the two samples: a player can only
                // ever be at the ends.
                acc.add_endpoints(end - start, piece.err(path, 0.0), piece.err(path, 1.0));
            } else {
                let (best, j) = acc.add_interval(end - start, BAKING_SUBDIVISIONS, |s| {
                    piece.err_squared(path, s)
                });
                candidates.offer(best, place, j);
            }
            if end == tb {
                break;
            }
            start = end;
            key += 1;
        }
    }
    refine_top(&mut acc, BAKING_SUBDIVISIONS, candidates, |place, s| {
        piece_of(place).err(path, s)
    });
    acc.finish()
}

/// [`baking_error`] by sampling every interval between samples densely.
fn dense_baking_error(curve: &Curve<'_>, samples: SampleView<'_>, path: TargetPath) -> ErrorStats {
    let mut acc = Accumulator::default();
    let mut probe = BakeProbe::new(curve, samples, path);
    let mut candidates = Candidates::default();
    for k in 0..samples.len().saturating_sub(1) {
        let (ta32, tb32) = (samples.times[k], samples.times[k + 1]);
        let dt = tb32 as f64 - ta32 as f64;
        probe.at(k);
        if tb32 == ta32.next_up() {
            // No f32 time lies strictly between the two samples (a baked STEP jump): a
            // player can only ever be at the ends.
            let (e0, e1) = (probe.err(0.0), probe.err(1.0));
            acc.add_endpoints(dt, e0, e1);
            continue;
        }
        let (best, j) = acc.add_interval(dt, BAKING_SUBDIVISIONS, |s| probe.err_squared(s));
        candidates.offer(best, k, j);
    }
    refine_top(&mut acc, BAKING_SUBDIVISIONS, candidates, |&k, s| {
        probe.at(k);
        probe.err(s)
    });
    acc.finish()
}

/// A point where the curve or the playback changes direction: its time, the value of each
/// there, and the squared error between them.
#[derive(Clone, Copy)]
struct Break<const D: usize> {
    t: f64,
    curve: [f64; D],
    played: [f64; D],
    err: f64,
}

impl<const D: usize> Break<D> {
    #[inline(always)]
    fn new(path: TargetPath, t: f64, curve: [f64; D], played: [f64; D]) -> Self {
        let err = difference_squared(path, &played, &curve);
        Break {
            t,
            curve,
            played,
            err,
        }
    }
}

/// `a + s·(b - a)`, component by component.
#[inline(always)]
fn lerp<const D: usize>(a: &[f64; D], b: &[f64; D], s: f64) -> [f64; D] {
    std::array::from_fn(|c| a[c] + s * (b[c] - a[c]))
}

/// Whether a quaternion is unit to f32 precision (so that slerp from it turns evenly).
fn is_unit(q: &[f64]) -> bool {
    (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-6
}

/// The LINEAR playback between two samples, from `va` at `ta` to `vb` at `tb`. Vectors lerp
/// between the two ([`piecewise_vector`]); [`Playback::at`] slerps, on an arc (an inverse
/// cosine) computed only if evaluated.
#[derive(Clone)]
struct Playback<const D: usize> {
    ta: f64,
    tb: f64,
    va: [f64; D],
    vb: [f64; D],
    arc: std::cell::OnceCell<SlerpArc>,
}

impl<const D: usize> Playback<D> {
    /// The played rotation at time `t`.
    #[inline(always)]
    fn at(&self, t: f64) -> [f64; D] {
        let (va, vb) = (&self.va, &self.vb);
        self.arc
            .get_or_init(|| SlerpArc::between(va, vb))
            .eval_fixed(va, vb, fraction(t, self.ta, self.tb))
    }
}

/// [`baking_error`] of a LINEAR curve. Between two consecutive breaks (keys of the curve
/// and times of the samples, merged) both the curve and the playback are single lerp or
/// slerp pieces, so each piece's error is known from its ends and its middle:
///
/// - vectors ([`piecewise_vector`]): the error is a linear function of time, so the largest
///   distance is at an end and its square a quadratic, which Simpson's rule on ends and
///   middle integrates exactly (translation). Scale's relative difference is a ratio of
///   linear functions and the largest component of scale or weights has a kink where
///   another component takes over: there the same three points give the integral to within
///   a few parts in a thousand at errors of 10 % (a test checks it against brute force),
///   and the vertex of their parabola refines the largest value;
/// - quaternions ([`piecewise_rotation`]): the angle between two slerp arcs between unit
///   quaternions, smooth and all but linear across a piece; it is taken at the ends and the
///   middle (each arc's middle is the normalized sum of its ends), its largest value refined
///   by the vertex of the parabola through the three, and its square integrated by Simpson's
///   rule. Pieces of slerp from keys that are not unit are measured densely instead.
///
/// The cost is a few operations per break, against dozens of evaluations per interval for
/// dense sampling. Given the bake's values at the samples (`exact`, by frame rate), the
/// intervals are measured a chunk of samples at a time, as vectors ([`exact`]), and
/// the walk over the breaks is left only slerp from keys or samples that are not unit.
fn piecewise_error(
    curve: &Curve<'_>,
    samples: SampleView<'_>,
    path: TargetPath,
    exact: Option<&[f64]>,
) -> ErrorStats {
    if samples.is_empty() {
        return ErrorStats::default();
    }
    let keys = &curve.keys;
    match (keys.space, samples.dim) {
        (Space::Quaternion, 4) => piecewise_rotation::<4>(curve, samples, path, exact),
        (Space::Vector, 1) => piecewise_vector::<1>(keys, samples, path, exact),
        (Space::Vector, 2) => piecewise_vector::<2>(keys, samples, path, exact),
        (Space::Vector, 3) => piecewise_vector::<3>(keys, samples, path, exact),
        (Space::Vector, 4) => piecewise_vector::<4>(keys, samples, path, exact),
        _ => {
            // Many morph weights: one target at a time, each a 1-component curve of its
            // own; the channel's error (the largest weight difference) is then bounded by
            // the largest of theirs, but its rms is not theirs: measure densely instead.
            dense_baking_error(curve, samples, path)
        }
    }
}

/// Sample `k` of `samples`, as `D` f64 components.
#[inline(always)]
fn sample_at<const D: usize>(samples: &SampleView<'_>, k: usize) -> [f64; D] {
    let v: &[f32; D] = samples.values[k * D..(k + 1) * D]
        .try_into()
        .expect("D components");
    v.map(f64::from)
}

/// Key `k` of `keys`, as `D` components.
#[inline(always)]
fn key_at<const D: usize>(keys: &crate::curve::Keys<'_>, k: usize) -> [f64; D] {
    element(keys.values, k)
}

/// Walks the breaks of a LINEAR curve and its playback in time order: every sample, and
/// every key strictly between two samples. For each break after the first it calls
/// `piece(x, y, seg, playback)` with the previous break `x`, the new one `y`, the curve's
/// segment `seg` and the `playback` between them. A key's curve value is the key, a
/// sample's played value the sample; the others are `curve_at(seg, t)` (at a sample's
/// time, or sample k's value in `exact` if given) and `played_at(playback, t)` (at a key's).
/// Returns the squared error at the first sample, which no piece ends at.
///
/// Intervals (k - 1, k) with `measured[k]` set, measured already by [`exact`] (plain,
/// or cut at the keys inside them), are passed over; `measured` is empty or one flag a
/// sample, and only given with `exact`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn walk_breaks<const D: usize>(
    keys: &crate::curve::Keys<'_>,
    samples: SampleView<'_>,
    path: TargetPath,
    exact: Option<&[f64]>,
    measured: &[bool],
    curve_at: impl Fn(usize, f64) -> [f64; D],
    played_at: impl Fn(&Playback<D>, f64) -> [f64; D],
    mut piece: impl FnMut(&Break<D>, &Break<D>, usize, &Playback<D>),
) -> f64 {
    debug_assert!(measured.is_empty() || (exact.is_some() && measured.len() == samples.len()));
    let key_times = keys.times;
    let last_seg = key_times.len() - 2;
    // The next key strictly after the current break.
    let mut key = 1;
    let t0 = samples.times[0] as f64;
    let mut x = Break::new(path, t0, curve_at(0, t0), sample_at(&samples, 0));
    let first_err = x.err;
    // Whether `x` is behind: the last interval was passed over.
    let mut passed = false;
    for k in 1..samples.len() {
        let t = samples.times[k] as f64;
        if !measured.is_empty() && measured[k] {
            // Measured already: the keys inside it, and one at t, are passed with it.
            while key < key_times.len() && key_times[key] <= t {
                key += 1;
            }
            passed = true;
            continue;
        }
        if let (true, Some(exact)) = (passed, exact) {
            let before = samples.times[k - 1] as f64;
            x = Break::new(
                path,
                before,
                element(exact, k - 1),
                sample_at(&samples, k - 1),
            );
            passed = false;
        }
        // The playback from the previous sample (the last break) to this one.
        let playback = Playback {
            ta: x.t,
            tb: t,
            va: x.played,
            vb: sample_at(&samples, k),
            arc: std::cell::OnceCell::new(),
        };
        // Keys strictly inside (t_{k-1}, t_k): breaks of the curve only.
        while key < key_times.len() && key_times[key] < t {
            let tk = key_times[key];
            let y = Break::new(path, tk, key_at(keys, key), played_at(&playback, tk));
            piece(&x, &y, key - 1, &playback);
            x = y;
            key += 1;
        }
        // `key` is the first key at or after t (or the last key): the piece ending at t
        // lies in segment key - 1.
        let seg = (key - 1).min(last_seg);
        let on_curve = if key < key_times.len() && key_times[key] == t {
            key += 1;
            key_at(keys, key - 1)
        } else if let Some(exact) = exact {
            element(exact, k)
        } else {
            curve_at(seg, t)
        };
        let y = Break::new(path, t, on_curve, playback.vb);
        piece(&x, &y, seg, &playback);
        x = y;
    }
    first_err
}

/// What [`exact`] measures of a LINEAR curve, where the bake gave its values at the
/// samples (`exact`), into `acc`: the flags of the intervals it measured, for the walk to
/// pass over (none without `exact`), or `None` if it measured them all.
fn measure_from_exact<const D: usize>(
    acc: &mut Accumulator,
    path: TargetPath,
    keys: &crate::curve::Keys<'_>,
    samples: SampleView<'_>,
    exact: Option<&[f64]>,
    fits: impl FnMut(usize) -> bool,
) -> Option<Vec<bool>> {
    match exact {
        Some(exact) => exact::add_from_exact::<D>(acc, path, keys, samples, exact, fits),
        None => Some(Vec::new()),
    }
}

/// [`piecewise_error`] of a vector curve: between consecutive breaks the error
/// e(t) = played(t) - curve(t) is one linear function of time.
fn piecewise_vector<const D: usize>(
    keys: &crate::curve::Keys<'_>,
    samples: SampleView<'_>,
    path: TargetPath,
    exact: Option<&[f64]>,
) -> ErrorStats {
    let key_times = keys.times;
    let mut acc = Accumulator::default();
    let Some(measured) = measure_from_exact::<D>(&mut acc, path, keys, samples, exact, |_| true)
    else {
        return acc.finish();
    };
    let first = walk_breaks::<D>(
        keys,
        samples,
        path,
        exact,
        &measured,
        #[inline(always)]
        |seg, t| {
            let u = fraction(t, key_times[seg], key_times[seg + 1]);
            lerp(&key_at(keys, seg), &key_at(keys, seg + 1), u)
        },
        #[inline(always)]
        |p, t| lerp(&p.va, &p.vb, fraction(t, p.ta, p.tb)),
        #[inline(always)]
        |x, y, _, _| {
            let ends = (x.err, y.err);
            let em =
                metric::middle_squared(path, (&x.played, &y.played), (&x.curve, &y.curve), ends);
            acc.add_three_squared(y.t - x.t, x.err, em, y.err);
        },
    );
    acc.max_sq = acc.max_sq.max(first);
    acc.finish()
}

/// [`piecewise_error`] of a slerp curve: the angle between two slerp arcs, from the ends
/// and middle of each piece (see there).
fn piecewise_rotation<const D: usize>(
    curve: &Curve<'_>,
    samples: SampleView<'_>,
    path: TargetPath,
    exact: Option<&[f64]>,
) -> ErrorStats {
    let keys = &curve.keys;
    let key_times = keys.times;
    // The curve at time t, on segment `seg`.
    let curve_at = |seg: usize, t: f64| {
        curve.slerp_segment::<D>(seg, fraction(t, key_times[seg], key_times[seg + 1]))
    };
    let played_at = |p: &Playback<D>, t: f64| p.at(t);
    // Whether the keys of the last segment seen are unit (keys are read once a segment).
    let mut unit_keys = (usize::MAX, false);
    let mut acc = Accumulator::default();
    // Dense pieces that may hold the maximum, refined once the walk is done (refining every
    // piece as it came cost five times its measure: one input of 3.9 M samples a channel
    // from keys that were not unit took minutes), as the dense measures refine theirs.
    let mut dense = Candidates::default();
    // A dense piece's squared error at fraction s: what the walk samples and the
    // refinement evaluates again.
    let dense_err_sq = |piece: &DensePiece<D>, s: f64| {
        let t = piece.t + s * piece.dt;
        difference_squared(
            path,
            &played_at(&piece.playback, t),
            &curve_at(piece.seg, t),
        )
    };
    // Whether each key is unit, found once a key (each ends two segments).
    let unit: Vec<bool> = keys.values.chunks_exact(D).map(is_unit).collect();
    let unit_segment = |seg: usize| unit[seg] & unit[seg + 1];
    let Some(measured) =
        measure_from_exact::<D>(&mut acc, path, keys, samples, exact, unit_segment)
    else {
        return acc.finish();
    };
    let first = walk_breaks::<D>(
        keys,
        samples,
        path,
        exact,
        &measured,
        curve_at,
        played_at,
        |x, y, seg, playback| {
            let dt = y.t - x.t;
            if unit_keys.0 != seg {
                unit_keys = (seg, unit_segment(seg));
            }
            // A slerp between unit quaternions turns at constant speed, so the middles of both
            // arcs are the normalized sums of their ends (no sines). Keys that are not quite
            // unit (0.707 for 1/√2) make slerp uneven: such pieces, few, are measured densely
            // on the arcs' own formulas.
            if !(unit_keys.1 && is_unit(&playback.va) && is_unit(&playback.vb)) {
                let piece = DensePiece {
                    t: x.t,
                    dt,
                    seg,
                    playback: playback.clone(),
                };
                let (best, j) = acc.add_interval(dt, SUBDIVISIONS, |s| dense_err_sq(&piece, s));
                dense.offer(best, piece, j);
                return;
            }
            // (Ends unit to 1e-6 tilt the sum by under 1e-6 of the piece's angle; `difference`
            // normalizes, so the sums serve as they are.)
            let ends = (x.err, y.err);
            let em =
                metric::middle_squared(path, (&x.played, &y.played), (&x.curve, &y.curve), ends);
            acc.add_three_squared(dt, x.err, em, y.err);
        },
    );
    acc.max_sq = acc.max_sq.max(first);
    refine_top(&mut acc, SUBDIVISIONS, dense, |piece, s| {
        dense_err_sq(piece, s).sqrt()
    });
    acc.finish()
}

/// A piece of the walk measured densely: where it starts, how long it is, its segment, and
/// its playback.
struct DensePiece<const D: usize> {
    t: f64,
    dt: f64,
    seg: usize,
    playback: Playback<D>,
}

/// How far `curve` strays from `reference` between times `start` and `end`, in the units of
/// `path`, where the two have keys of their own (another tool's output against its input,
/// say). The interval is cut at every key of either, where each may bend; each piece is
/// measured at [`SUBDIVISIONS`] + 1 points (Simpson's rule for the rms) and the largest
/// refined by golden-section search, as [`deviation`] measures.
pub(crate) fn between(
    curve: &Curve<'_>,
    reference: &Curve<'_>,
    path: TargetPath,
    start: f64,
    end: f64,
) -> ErrorStats {
    let breaks = breaks_between(curve, reference, start, end);
    let mut err_sq = squared_error_at(curve, reference, path);
    let mut acc = Accumulator::default();
    let mut candidates = Candidates::default();
    for (i, piece) in breaks.windows(2).enumerate() {
        let (t0, h) = (piece[0], piece[1] - piece[0]);
        let (best, j) = acc.add_interval(h, SUBDIVISIONS, |u| err_sq(t0 + u * h));
        candidates.offer(best, i, j);
    }
    refine_top(&mut acc, SUBDIVISIONS, candidates, |&i, u| {
        let (t0, h) = (breaks[i], breaks[i + 1] - breaks[i]);
        err_sq(t0 + u * h).sqrt()
    });
    acc.finish()
}

/// The squared difference of `curve` from `reference` at a time, in the units of `path`.
fn squared_error_at<'c>(
    curve: &'c Curve<'c>,
    reference: &'c Curve<'c>,
    path: TargetPath,
) -> impl FnMut(f64) -> f64 + 'c {
    let dim = curve.dim();
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    move |t| {
        curve.eval(t, &mut a);
        reference.eval(t, &mut b);
        difference_squared(path, &a, &b)
    }
}

/// The times from `start` to `end` where `curve` or `reference` has a key: the pieces on
/// which both are single pieces.
fn breaks_between(curve: &Curve<'_>, reference: &Curve<'_>, start: f64, end: f64) -> Vec<f64> {
    let mut breaks: Vec<f64> = curve
        .keys
        .times
        .iter()
        .chain(reference.keys.times)
        .copied()
        .filter(|&t| t > start && t < end)
        .chain([start, end])
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    breaks
}

/// [`between`]'s error as a function of time: `(t, error)` at the points it measures
/// ([`SUBDIVISIONS`] + 1 on each piece between keys, in time order), with the points its
/// refinement finds inserted where they rise above their neighbours, so that the largest
/// error of the series is the maximum [`between`] reports.
#[cfg(feature = "view")]
pub(crate) fn error_over_time(
    curve: &Curve<'_>,
    reference: &Curve<'_>,
    path: TargetPath,
    start: f64,
    end: f64,
) -> Vec<(f64, f64)> {
    let breaks = breaks_between(curve, reference, start, end);
    let mut err_sq = squared_error_at(curve, reference, path);
    let mut err = |t: f64| err_sq(t).sqrt();
    let mut points = Vec::with_capacity(breaks.len() * SUBDIVISIONS + 1);
    for (i, piece) in breaks.windows(2).enumerate() {
        let (t0, h) = (piece[0], piece[1] - piece[0]);
        let first = if i == 0 { 0 } else { 1 };
        for j in first..=SUBDIVISIONS {
            let t = t0 + h * j as f64 / SUBDIVISIONS as f64;
            points.push((t, err(t)));
        }
    }
    // Refine, as `between` does, every local peak near the largest.
    let top = points.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut found = Vec::new();
    for k in 0..points.len() {
        let e = points[k].1;
        let left = if k > 0 { points[k - 1].1 } else { f64::MIN };
        let right = points.get(k + 1).map_or(f64::MIN, |p| p.1);
        if top > 0.0 && e >= REFINE_WITHIN * top && e >= left && e >= right {
            let lo = points[k.saturating_sub(1)].0;
            let hi = points[(k + 1).min(points.len() - 1)].0;
            let (t, e_best) = golden_section_argmax(&mut err, lo, hi);
            if e_best > e {
                found.push((t, e_best));
            }
        }
    }
    points.extend(found);
    points.sort_by(|x, y| x.0.total_cmp(&y.0));
    points
}

/// How far `curve` strays from `reference` (the source's own curve on the same keys), in
/// the units of `path`.
pub fn deviation(curve: &Curve<'_>, reference: &Curve<'_>, path: TargetPath) -> ErrorStats {
    if let (Shape::Hermite { outgoing, incoming }, Shape::Linear) = (&curve.shape, &reference.shape)
    {
        let tangents = (outgoing.as_slice(), incoming.as_slice());
        let quaternion = curve.keys.space == Space::Quaternion;
        match (quaternion, curve.dim()) {
            (true, 4) => return hermite_deviation::<4>(curve, tangents, reference, path),
            (false, 1) => return hermite_deviation::<1>(curve, tangents, reference, path),
            (false, 2) => return hermite_deviation::<2>(curve, tangents, reference, path),
            (false, 3) => return hermite_deviation::<3>(curve, tangents, reference, path),
            (false, 4) => return hermite_deviation::<4>(curve, tangents, reference, path),
            _ => {}
        }
    }
    dense_deviation(curve, reference, path)
}

/// [`deviation`] through the curves' own evaluators, for any shapes.
fn dense_deviation(curve: &Curve<'_>, reference: &Curve<'_>, path: TargetPath) -> ErrorStats {
    let dim = curve.dim();
    let mut acc = Accumulator::default();
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    let mut err_sq = |seg: usize, u: f64| {
        curve.eval_segment(seg, u, &mut a);
        reference.eval_segment(seg, u, &mut b);
        difference_squared(path, &a, &b)
    };
    let mut candidates = Candidates::default();
    for seg in 0..curve.segments() {
        let (best, j) = acc.add_interval(curve.keys.h(seg), SUBDIVISIONS, |u| err_sq(seg, u));
        candidates.offer(best, seg, j);
    }
    refine_top(&mut acc, SUBDIVISIONS, candidates, |&seg, u| {
        err_sq(seg, u).sqrt()
    });
    acc.finish()
}

/// [`deviation`] of a Hermite curve from a LINEAR one (lerp or slerp between the same keys):
/// the same points, each segment one [`HermitePiece`] whose "playback" is the reference
/// (against which the curve is measured: scale's difference is relative to it).
fn hermite_deviation<const D: usize>(
    curve: &Curve<'_>,
    tangents: (&[f64], &[f64]),
    reference: &Curve<'_>,
    path: TargetPath,
) -> ErrorStats {
    let times = curve.keys.times;
    let piece_of = |seg: usize| {
        let (t0, t1) = (times[seg], times[seg + 1]);
        let (r0, r1) = (
            key_at(&reference.keys, seg),
            key_at(&reference.keys, seg + 1),
        );
        HermitePiece::<D>::new(&curve.keys, tangents, seg, (t0, t1), (t0, r0), (t1, r1))
    };
    let err_sq = |piece: &HermitePiece<D>, u: f64| {
        let (on_curve, on_reference) = piece.at(u);
        difference_squared(path, &on_curve, &on_reference)
    };
    let mut acc = Accumulator::default();
    let mut candidates = Candidates::default();
    for seg in 0..curve.segments() {
        let piece = piece_of(seg);
        let (best, j) = acc.add_interval(curve.keys.h(seg), SUBDIVISIONS, |u| err_sq(&piece, u));
        candidates.offer(best, seg, j);
    }
    refine_top(&mut acc, SUBDIVISIONS, candidates, |&seg, u| {
        err_sq(&piece_of(seg), u).sqrt()
    });
    acc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_pruned_as_they_come_are_those_chosen_from_all() {
        // Errors rising and falling, with many ties (a rounding to 1/50): what `offer`
        // keeps, pruning as it goes, then `select`, must be what choosing among all of
        // them at the end gives (within 2 % of the largest, largest first, the first
        // offered among equals, at most REFINE_AT_MOST).
        let mut rng = crate::rng::SplitMix64::new(11);
        for case in 0..20 {
            let n = 50 + 400 * case;
            let all: Vec<(f64, usize, usize)> = (0..n)
                .map(|i| {
                    let rise = (i as f64 / n as f64) * if case % 2 == 0 { 1.0 } else { 0.2 };
                    let best = ((rise + 0.9 * rng.next_f64()) * 50.0).round() / 50.0;
                    (best, i, i % 8)
                })
                .collect();
            let mut candidates = Candidates::default();
            for &(best, i, j) in &all {
                candidates.offer(best, i, j);
            }
            candidates.select();
            let top = all.iter().fold(0.0f64, |m, c| m.max(c.0));
            let mut chosen: Vec<_> = all
                .iter()
                .copied()
                .filter(|c| c.0 >= REFINE_WITHIN * top)
                .collect();
            chosen.sort_by(|a, b| b.0.total_cmp(&a.0));
            chosen.truncate(REFINE_AT_MOST);
            assert_eq!(candidates.kept, chosen, "case {case}, {n} offered");
        }
    }

    /// The baking error by 4000 points an interval between samples (midpoint sums), the
    /// maximum also at the keys inside (where the curve may kink).
    fn brute_baking_error(
        curve: &Curve<'_>,
        samples: SampleView<'_>,
        path: TargetPath,
    ) -> ErrorStats {
        let dim = samples.dim;
        let (mut max, mut sum, mut total) = (0.0f64, 0.0, 0.0);
        let (mut on, mut played) = (vec![0.0; dim], vec![0.0; dim]);
        let n = 4000;
        for k in 0..samples.len() - 1 {
            let (ta, tb) = (samples.times[k] as f64, samples.times[k + 1] as f64);
            let va: Vec<f64> = samples.value(k).iter().map(|&x| x as f64).collect();
            let vb: Vec<f64> = samples.value(k + 1).iter().map(|&x| x as f64).collect();
            let inside = curve.keys.times.iter().filter(|&&t| t > ta && t < tb);
            let at_keys = inside.map(|&t| (t - ta) / (tb - ta)).collect::<Vec<_>>();
            for j in 0..n + at_keys.len() {
                let s = match j.checked_sub(n) {
                    None => (j as f64 + 0.5) / n as f64,
                    Some(i) => at_keys[i],
                };
                curve.eval(ta + s * (tb - ta), &mut on);
                if curve.keys.space == Space::Quaternion {
                    crate::curve::slerp(&va, &vb, s, &mut played);
                } else {
                    for c in 0..dim {
                        played[c] = va[c] + s * (vb[c] - va[c]);
                    }
                }
                let e = difference(path, &played, &on);
                max = max.max(e);
                if j < n {
                    sum += e * e * (tb - ta) / n as f64;
                }
            }
            total += tb - ta;
        }
        ErrorStats {
            max,
            rms: (sum / total).sqrt(),
        }
    }

    /// A Hermite curve and the LINEAR one on the same keys, 3-D (or quaternions), with keys
    /// between the frames of a 7 fps bake.
    fn hermite_and_linear(quaternion: bool) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = 12;
        let times: Vec<f64> = (0..n)
            .map(|k| 0.3 * k as f64 + 0.05 * (k % 3) as f64)
            .collect();
        let mut values = Vec::new();
        for k in 0..n {
            let a = 0.4 * k as f64;
            if quaternion {
                let (s, c) = (0.5 * a).sin_cos();
                let l = (1.0f64 + 0.25 * a.cos() * a.cos()).sqrt();
                values.extend([s / l, s * 0.5 * a.cos() / l, 0.0, c].map(|x| (x as f32) as f64));
            } else {
                values.extend([1.0 + a.sin(), 2.0 + 0.5 * a, 1.5 + (2.0 * a).cos()]);
            }
        }
        let tangents: Vec<f64> = (0..(n - 1) * 4)
            .map(|i| 0.2 * ((i % 7) as f64 - 3.0))
            .collect();
        (times, values, tangents)
    }

    #[test]
    fn hermite_fast_paths_agree_with_the_general_evaluators() {
        for quaternion in [false, true] {
            let (times, values, tangents) = hermite_and_linear(quaternion);
            let dim = if quaternion { 4 } else { 3 };
            let space = if quaternion {
                Space::Quaternion
            } else {
                Space::Vector
            };
            let keys = crate::curve::Keys {
                times: &times,
                values: &values,
                dim,
                space,
            };
            let m = &tangents[..(times.len() - 1) * dim];
            let shape = Shape::Hermite {
                outgoing: m.to_vec(),
                incoming: m.iter().map(|x| -0.5 * x).collect(),
            };
            let curve = Curve::new(keys, shape);
            let linear = Curve::new(keys, Shape::Linear);
            let paths: &[TargetPath] = if quaternion {
                &[TargetPath::Rotation]
            } else {
                &[
                    TargetPath::Translation,
                    TargetPath::Scale,
                    TargetPath::Weights,
                ]
            };
            for &path in paths {
                let fast = deviation(&curve, &linear, path);
                let general = dense_deviation(&curve, &linear, path);
                for (a, b) in [(fast.max, general.max), (fast.rms, general.rms)] {
                    assert!((a - b).abs() <= 1e-12 * b, "{path:?} deviation: {a} vs {b}");
                }
                let rule = crate::bake::Rule::Fps(7.0);
                let samples = crate::bake::bake(&curve, rule, &values);
                let fast = baking_error(&curve, samples.view(), path, None);
                let general = dense_baking_error(&curve, samples.view(), path);
                let brute = brute_baking_error(&curve, samples.view(), path);
                // Within the 0.05 % of the rms the module promises, the maximum to 1e-6
                // (this curve kinks at its keys and strays by degrees: a hard case). The
                // general path, which does not cut intervals at keys, misses by up to 0.1 %.
                assert!(
                    (fast.max - brute.max).abs() <= 1e-6 * brute.max,
                    "{path:?} baking max: {} vs {} by brute force",
                    fast.max,
                    brute.max
                );
                assert!(
                    (fast.rms - brute.rms).abs() <= 5e-4 * brute.rms,
                    "{path:?} baking rms: {} ({} general) vs {} by brute force",
                    fast.rms,
                    general.rms,
                    brute.rms
                );
            }
        }
    }

    /// `curve` baked at `fps` as the pipeline bakes it: the samples, and their f64 values
    /// before rounding.
    fn baked_by_frame_rate(curve: &Curve<'_>, fps: f64) -> (crate::bake::Samples, Vec<f64>) {
        let rule = crate::bake::Rule::Fps(fps);
        let times = crate::bake::sample_times(curve.keys.times, rule);
        let mut values = vec![0.0f32; times.len() * curve.dim()];
        let mut exact = vec![f64::NAN; values.len()];
        let stored = curve.keys.values;
        assert!(crate::bake::bake_values_exact(
            curve,
            rule,
            stored,
            &times,
            &mut values,
            &mut exact
        ));
        let dim = curve.dim();
        (crate::bake::Samples { times, values, dim }, exact)
    }

    /// The paths a LINEAR curve of quaternions, or of vectors, is measured as.
    /// The keys of a test curve: quaternions, or vectors of `dim` components.
    fn linear_keys<'a>(
        times: &'a [f64],
        values: &'a [f64],
        dim: usize,
        quaternion: bool,
    ) -> crate::curve::Keys<'a> {
        crate::curve::Keys {
            times,
            values,
            dim,
            space: if quaternion {
                Space::Quaternion
            } else {
                Space::Vector
            },
        }
    }

    /// The baking error of `samples` (baked from `curve` by frame rate, `exact` the bake's
    /// values) measured from the bake, checked against the walk that evaluates the curve
    /// everywhere.
    fn from_bake_as_walked(
        curve: &Curve<'_>,
        samples: SampleView<'_>,
        exact: &[f64],
        path: TargetPath,
        what: &str,
    ) -> ErrorStats {
        let given = baking_error(curve, samples, path, Some(exact));
        let walked = baking_error(curve, samples, path, None);
        for (a, b) in [(given.max, walked.max), (given.rms, walked.rms)] {
            assert!((a - b).abs() <= 1e-9 * b + 1e-300, "{what}: {a} vs {b}");
        }
        given
    }

    fn linear_paths(quaternion: bool) -> &'static [TargetPath] {
        if quaternion {
            &[TargetPath::Rotation]
        } else {
            &[
                TargetPath::Translation,
                TargetPath::Scale,
                TargetPath::Weights,
            ]
        }
    }

    #[test]
    fn the_bakes_exact_values_measure_as_the_curve_evaluated_again() {
        // LINEAR curves baked by frame rate (keys between the frames): the measure reading
        // the bake's f64 values at the samples against the one evaluating the curve there.
        for quaternion in [false, true] {
            let (times, values, _) = hermite_and_linear(quaternion);
            let (dim, space) = if quaternion {
                (4, Space::Quaternion)
            } else {
                (3, Space::Vector)
            };
            let keys = crate::curve::Keys {
                times: &times,
                values: &values,
                dim,
                space,
            };
            let curve = Curve::new(keys, Shape::Linear);
            let (baked, exact) = baked_by_frame_rate(&curve, 7.0);
            assert!(exact.iter().all(|x| x.is_finite()), "every value written");
            let samples = baked.view();
            for &path in linear_paths(quaternion) {
                let given = baking_error(&curve, samples, path, Some(&exact));
                let evaluated = baking_error(&curve, samples, path, None);
                assert!(given.max > 0.0, "{path:?}: keys between frames cut corners");
                for (a, b) in [(given.max, evaluated.max), (given.rms, evaluated.rms)] {
                    assert!((a - b).abs() <= 1e-12 * b, "{path:?}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn long_takes_measure_from_the_bake_as_the_walk() {
        // Motion-capture-like LINEAR channels: 1500 keys about 1/30 s apart (jittered),
        // baked at 120 and 240 fps, so that chunks hold many keyed intervals (more than the
        // vector lanes take at once), and at 24 fps, where most intervals hold several keys.
        // Rotations turn smoothly with a few fast stretches (arcs between samples past the
        // slerp series' reach); keys are stored f32 values.
        let mut rng = crate::rng::SplitMix64::new(11);
        let n = 1500;
        let mut times = Vec::with_capacity(n);
        for k in 0..n {
            times.push((k as f64 + 0.3 * (rng.next_f64() - 0.5)) / 30.0);
        }
        for quaternion in [false, true] {
            let dim = if quaternion { 4 } else { 3 };
            let mut values = Vec::with_capacity(n * dim);
            for (k, &t) in times.iter().enumerate() {
                let speed = if (k / 100) % 5 == 4 { 40.0 } else { 1.0 };
                let a = speed * 0.7 * t + 0.05 * rng.next_f64();
                if quaternion {
                    let (s, c) = (0.5 * a).sin_cos();
                    let axis = [0.6 * (0.3 * t).cos(), 0.6 * (0.3 * t).sin(), 0.8];
                    let q = [s * axis[0], s * axis[1], s * axis[2], c];
                    let len = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                    values.extend(q.map(|x| (x / len) as f32 as f64));
                } else {
                    values.extend(
                        [2.0 + a.sin(), 2.0 + 0.5 * a.cos(), 2.5 + 0.1 * a]
                            .map(|x| x as f32 as f64),
                    );
                }
            }
            let curve = Curve::new(linear_keys(&times, &values, dim, quaternion), Shape::Linear);
            for fps in [24.0, 120.0, 240.0] {
                let (baked, exact) = baked_by_frame_rate(&curve, fps);
                let samples = baked.view();
                for &path in linear_paths(quaternion) {
                    let what = format!("{path:?} at {fps} fps");
                    let given = from_bake_as_walked(&curve, samples, &exact, path, &what);
                    assert!(given.max > 0.0, "{what}");
                }
            }
        }
    }

    #[test]
    fn intervals_measured_from_the_bake_measure_as_the_walk() {
        // Random LINEAR curves of every path and width, keys at jittered times (some on the
        // frames, some closer than the frames), baked at rates giving more and fewer samples
        // than keys; quaternion keys unit or, in one segment in three, not quite. Measured
        // from the bake's values (plain and keyed intervals by `exact`, the rest by the
        // walk) against the walk evaluating the curve everywhere, and against brute force.
        let mut rng = crate::rng::SplitMix64::new(5);
        for case in 0..40 {
            let quaternion = case % 4 == 3;
            let dim = if quaternion { 4 } else { 1 + case % 4 };
            let n = 3 + (rng.next_u64() % 40) as usize;
            let mut times = vec![0.25 * (rng.next_f64() - 0.5)];
            for k in 1..n {
                let step = match rng.next_u64() % 4 {
                    0 => 1.0 / 30.0,
                    1 => 0.004 + 0.01 * rng.next_f64(),
                    _ => 0.02 + 0.1 * rng.next_f64(),
                };
                // Every other case puts its keys on a 1/30 s grid, where frames fall on them.
                let t = times[k - 1] + step;
                times.push(if case % 2 == 0 {
                    (t * 30.0).round().max(k as f64) / 30.0
                } else {
                    t
                });
            }
            times.dedup();
            let n = times.len();
            if n < 2 {
                continue;
            }
            let mut values: Vec<f64> = Vec::new();
            for k in 0..n {
                let mut v: Vec<f64> = (0..dim).map(|_| 2.0 * rng.next_f64() - 1.0).collect();
                if quaternion {
                    // A turn of up to about 25 degrees from the key before.
                    if k > 0 {
                        let before = &values[(k - 1) * 4..k * 4];
                        v.iter_mut()
                            .zip(before)
                            .for_each(|(x, b)| *x = b + 0.1 * *x);
                    }
                    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    let off = if k % 3 == 1 { 1.0 + 1e-3 } else { 1.0 };
                    v.iter_mut()
                        .for_each(|x| *x = (*x / norm * off) as f32 as f64);
                } else {
                    // (Away from zero: a relative scale error is a ratio, which Simpson's rule
                    // integrates well only where it changes slowly.)
                    v.iter_mut().for_each(|x| *x = 2.0 + 0.3 * *x);
                }
                values.extend(v);
            }
            let curve = Curve::new(linear_keys(&times, &values, dim, quaternion), Shape::Linear);
            for fps in [7.0, 30.0, 120.0] {
                let (baked, exact) = baked_by_frame_rate(&curve, fps);
                let samples = baked.view();
                for &path in linear_paths(quaternion) {
                    let what = format!("case {case}, {path:?}, {dim} wide, {n} keys, {fps} fps");
                    let given = from_bake_as_walked(&curve, samples, &exact, path, &what);
                    if fps > 7.0 {
                        // (Brute force at the lowest rate only: it is slow.)
                        continue;
                    }
                    let brute = brute_baking_error(&curve, samples, path);
                    assert!(
                        given.max >= brute.max * (1.0 - 1e-9),
                        "{what}: {given:?} {brute:?}"
                    );
                    // Simpson's rule on ends and middle is exact for a distance; a ratio
                    // (scale) and the largest of several components (scale, weights, whose
                    // square has a kink where the largest changes) are not parabolas
                    // across a piece: within 2 % here, where errors reach 25 %.
                    // (Brute force sums midpoints across the kinks at keys: 1e-4 of its own.)
                    let within = if path == TargetPath::Translation {
                        1e-4
                    } else {
                        2e-2
                    };
                    let off = (given.rms - brute.rms).abs();
                    assert!(
                        off <= within * brute.rms + 1e-12,
                        "{what}: {given:?} {brute:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn hermite_pieces_are_the_curve_on_their_times() {
        // Two 2-D segments with tangents of all signs; pieces cut anywhere inside them.
        let times = [0.0, 0.7, 2.0];
        let values = [0.0, 1.0, 2.0, -1.0, 0.5, 3.0];
        let (outgoing, incoming) = (vec![1.0, -2.0, 0.3, 4.0], vec![-0.5, 2.5, 1.5, -1.0]);
        let keys = crate::curve::Keys::new(&times, &values, 2);
        let curve = Curve::new(
            keys,
            Shape::Hermite {
                outgoing: outgoing.clone(),
                incoming: incoming.clone(),
            },
        );
        let (va, vb) = ([0.25, -0.5], [1.5, 2.0]);
        for (seg, start, end) in [(0, 0.0, 0.7), (0, 0.1, 0.33), (1, 0.7, 1.9), (1, 1.2, 2.0)] {
            let piece = HermitePiece::<2>::new(
                &keys,
                (&outgoing, &incoming),
                seg,
                (start, end),
                (start - 0.05, va),
                (end + 0.05, vb),
            );
            for j in 0..=10 {
                let s = j as f64 / 10.0;
                let t = start + s * (end - start);
                let mut on = [0.0; 2];
                curve.eval_segment(
                    seg,
                    (t - times[seg]) / (times[seg + 1] - times[seg]),
                    &mut on,
                );
                let f = (t - (start - 0.05)) / (end - start + 0.1);
                let played = [va[0] + f * (vb[0] - va[0]), va[1] + f * (vb[1] - va[1])];
                let want = difference(TargetPath::Translation, &played, &on);
                let got = piece.err(TargetPath::Translation, s);
                assert!(
                    (got - want).abs() < 1e-12,
                    "seg {seg}, s {s}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn rms_and_max_of_known_functions() {
        // e(s) = s on [0, 2]: max 1, mean square ∫ s² = 1/3.
        let mut acc = Accumulator::default();
        acc.add_interval(2.0, SUBDIVISIONS, |s| s * s);
        let st = acc.finish();
        assert!((st.max - 1.0).abs() < 1e-15);
        assert!((st.rms - (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
        // A sharp peak between grid points is found by the refinement: e(s) = 1 / (1 +
        // 100 (s - 0.53)²), 0.92 at the nearest grid point.
        let mut acc = Accumulator::default();
        let f = |s: f64| 1.0 / (1.0 + 100.0 * (s - 0.53) * (s - 0.53));
        let (_, j) = acc.add_interval(1.0, SUBDIVISIONS, |s| f(s) * f(s));
        assert!(
            acc.finish().max < 1.0 - 1e-4,
            "the grid alone misses the peak"
        );
        acc.refine(j, SUBDIVISIONS, f);
        assert!((acc.finish().max - 1.0).abs() < 1e-12);
    }

    #[test]
    fn differences_in_each_paths_units() {
        assert_eq!(
            difference(TargetPath::Translation, &[3.0, 4.0, 0.0], &[0.0, 0.0, 0.0]),
            5.0
        );
        assert_eq!(
            difference(TargetPath::Scale, &[1.1, 2.0, 2.0], &[1.0, 2.0, 4.0]),
            0.5
        );
        assert_eq!(
            difference(TargetPath::Weights, &[0.1, 0.5], &[0.2, 0.25]),
            0.25
        );
        // 90° about z against identity, stored with either sign.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for s in [1.0, -1.0] {
            let a = difference(
                TargetPath::Rotation,
                &[0.0, 0.0, s * h, s * h],
                &[0.0, 0.0, 0.0, 1.0],
            );
            assert!((a - 90.0).abs() < 1e-12, "{a}");
        }
        let tiny = 1e-7f64; // rad
        let q = [0.0, 0.0, (tiny / 2.0).sin(), (tiny / 2.0).cos()];
        let a = difference(TargetPath::Rotation, &q, &[0.0, 0.0, 0.0, 1.0]);
        assert!((a - tiny.to_degrees()).abs() < 1e-15, "{a}");
    }
}
