//! How each path measures the difference between a played value and the curve's: the
//! squared difference at a point and at the middle of a piece, written once for every
//! caller (the walk, the loops over arrays, [`super::difference`]).

use crate::asset::track::TargetPath;
use crate::curve::SlerpArc;
use crate::measure::larger;

/// How one path measures the difference between a played value and the curve's, on `D`
/// components (see [`super::difference`] for each path's units).
pub(super) trait Metric<const D: usize> {
    /// The squared difference, for the loops: free of branches, so that the compiler can
    /// run it on four intervals at once. It may give a stand-in at or above [`Self::FAR`]
    /// where [`Self::exact`] has the value.
    fn squared(value: &[f64; D], reference: &[f64; D]) -> f64;
    /// Whether the squared error across a piece may bend down inside it (so that its
    /// largest value may lie between its ends and middle); not for a distance that changes
    /// linearly, whose square is convex.
    const MAY_BEND: bool = true;
    /// Where [`Self::squared`] gives a stand-in (never, by default).
    const FAR: f64 = f64::INFINITY;
    /// The squared difference where [`Self::squared`] is at or above [`Self::FAR`].
    fn exact(value: &[f64; D], reference: &[f64; D]) -> f64 {
        Self::squared(value, reference)
    }
    /// The squared difference at the middle of a plain interval, from the played values and
    /// the curve's values at its ends and the squared differences there.
    fn middle(
        played: (&[f64; D], &[f64; D]),
        curve: (&[f64; D], &[f64; D]),
        ends: (f64, f64),
    ) -> f64;
    /// [`Self::middle`] where it is at or above [`Self::FAR`].
    fn middle_exact(
        played: (&[f64; D], &[f64; D]),
        curve: (&[f64; D], &[f64; D]),
        ends: (f64, f64),
    ) -> f64 {
        Self::middle(played, curve, ends)
    }
    /// The LINEAR playback from `a` to `b`, by fraction: lerp (slerp for rotations, its arc
    /// found once for every fraction taken).
    #[inline(always)]
    fn playback(a: [f64; D], b: [f64; D]) -> impl Fn(f64) -> [f64; D] {
        move |s| std::array::from_fn(|c| a[c] + s * (b[c] - a[c]))
    }
    /// [`Self::playback`] free of branches, for the loops that run four intervals a vector,
    /// and whether it holds there (always, but for slerp on arcs too long for its series).
    #[inline(always)]
    fn played_in_lanes(a: &[f64; D], b: &[f64; D], s: f64) -> ([f64; D], bool) {
        (Self::playback(*a, *b)(s), true)
    }
    /// Whether a played value can be measured by [`Self::middle`] (slerp turns evenly only
    /// from unit quaternions).
    fn measurable(_played: &[f64; D]) -> bool {
        true
    }
}

/// Translation: Euclidean distance, in scene units.
pub(super) struct Distance;
/// Rotation: the angle between two quaternions, in degrees.
pub(super) struct Angle;
/// Scale: the largest relative difference of a component.
pub(super) struct Ratio;
/// Weights: the largest difference of a weight.
pub(super) struct Largest;

impl<const D: usize> Metric<D> for Distance {
    const MAY_BEND: bool = false;
    #[inline(always)]
    fn squared(value: &[f64; D], reference: &[f64; D]) -> f64 {
        (0..D)
            .map(|c| (value[c] - reference[c]) * (value[c] - reference[c]))
            .sum()
    }
    #[inline(always)]
    fn middle(
        played: (&[f64; D], &[f64; D]),
        curve: (&[f64; D], &[f64; D]),
        ends: (f64, f64),
    ) -> f64 {
        // The error vector is linear across the interval: its square at the middle is
        // (|e_a|² + 2·e_a·e_b + |e_b|²) / 4, with no value to evaluate.
        let dot: f64 = (0..D)
            .map(|c| (played.0[c] - curve.0[c]) * (played.1[c] - curve.1[c]))
            .sum();
        0.25 * (ends.0 + ends.1 + 2.0 * dot)
    }
}

impl<const D: usize> Metric<D> for Ratio {
    #[inline(always)]
    fn squared(value: &[f64; D], reference: &[f64; D]) -> f64 {
        (0..D).fold(0.0, |so_far, c| {
            let (a, b) = (value[c], reference[c]);
            let d = (a - b) * (a - b);
            larger(so_far, if b == 0.0 { d } else { d / (b * b) })
        })
    }
    #[inline(always)]
    fn middle(played: (&[f64; D], &[f64; D]), curve: (&[f64; D], &[f64; D]), _: (f64, f64)) -> f64 {
        Self::squared(&mean(played), &mean(curve))
    }
}

impl<const D: usize> Metric<D> for Largest {
    #[inline(always)]
    fn squared(value: &[f64; D], reference: &[f64; D]) -> f64 {
        (0..D).fold(0.0, |so_far, c| {
            let d = value[c] - reference[c];
            larger(so_far, d * d)
        })
    }
    #[inline(always)]
    fn middle(played: (&[f64; D], &[f64; D]), curve: (&[f64; D], &[f64; D]), _: (f64, f64)) -> f64 {
        Self::squared(&mean(played), &mean(curve))
    }
}

/// The middle of a lerp piece from `ends.0` to `ends.1`.
#[inline(always)]
fn mean<const D: usize>(ends: (&[f64; D], &[f64; D])) -> [f64; D] {
    std::array::from_fn(|c| 0.5 * (ends.0[c] + ends.1[c]))
}

/// The parts of the angle between quaternions q and r: |q∧r|², q·r and sin²φ =
/// |q∧r|² / (|q|²·|r|²). The rotation between them turns by 2φ, φ = atan2(|q∧r|, |q·r|):
/// exact for any norms and, through the wedge's own components (Lagrange's identity), with
/// no cancellation at small angles, where 1 - (q·r)² would lose half the digits.
#[inline(always)]
fn wedge<const D: usize>(q: &[f64; D], r: &[f64; D]) -> (f64, f64, f64) {
    let w = |i: usize, j: usize| q[i] * r[j] - q[j] * r[i];
    let (w01, w02, w03, w12, w13, w23) = (w(0, 1), w(0, 2), w(0, 3), w(1, 2), w(1, 3), w(2, 3));
    let wedge_sq = (w01 * w01 + w02 * w02) + (w03 * w03 + w12 * w12) + (w13 * w13 + w23 * w23);
    let dot4 =
        |a: &[f64; D], b: &[f64; D]| (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]);
    let sin_sq = wedge_sq / (dot4(q, q) * dot4(r, r)).max(f64::MIN_POSITIVE);
    (wedge_sq, dot4(q, r), sin_sq)
}

/// sin²φ below which φ² comes from asin's series (errors are mostly tiny angles: four
/// terms are exact to f64 there, with no root or inverse sine).
const SERIES_BELOW: f64 = 1e-4;

/// 2 · 180/π: degrees of rotation a radian of the angle φ between two quaternions makes (the
/// rotation turns by 2φ), the rotation path's report unit.
pub(crate) const DEGREES_PER_RADIAN_OF_HALF: f64 = 2.0 * 180.0 / std::f64::consts::PI;

/// (2 · 180/π)²: (2φ)² in degrees squared from φ² in radians squared.
const DEGREES_SQ: f64 = DEGREES_PER_RADIAN_OF_HALF * DEGREES_PER_RADIAN_OF_HALF;

/// asin(x)² from x², by its series (exact to f64 below [`SERIES_BELOW`]).
#[inline(always)]
const fn asin_squared(x_sq: f64) -> f64 {
    // asin²(x) = x² + x⁴/3 + 8x⁶/45 + 4x⁸/35 + ...
    x_sq * (1.0 + x_sq * (1.0 / 3.0 + x_sq * (8.0 / 45.0 + x_sq * (4.0 / 35.0))))
}

impl<const D: usize> Metric<D> for Angle {
    #[inline(always)]
    fn squared(value: &[f64; D], reference: &[f64; D]) -> f64 {
        // The series everywhere; it grows with sin²φ (every step a product or sum of
        // positive numbers, each rounding monotonic), so at or above FAR, and only there,
        // sin²φ was at or above SERIES_BELOW.
        DEGREES_SQ * asin_squared(wedge(value, reference).2)
    }
    const FAR: f64 = DEGREES_SQ * asin_squared(SERIES_BELOW);
    #[inline(always)]
    fn exact(value: &[f64; D], reference: &[f64; D]) -> f64 {
        let (wedge_sq, dot, sin_sq) = wedge(value, reference);
        let phi_sq = if sin_sq < SERIES_BELOW {
            asin_squared(sin_sq)
        } else {
            wedge_sq.sqrt().atan2(dot.abs()).powi(2)
        };
        DEGREES_SQ * phi_sq
    }
    #[inline(always)]
    fn middle(played: (&[f64; D], &[f64; D]), curve: (&[f64; D], &[f64; D]), _: (f64, f64)) -> f64 {
        // Slerp between unit quaternions turns at constant speed: the middle of each arc is
        // the sum of its ends, taken in one hemisphere (the angle is that of any norms).
        Self::squared(&arc_middle(played), &arc_middle(curve))
    }
    #[inline(always)]
    fn middle_exact(
        played: (&[f64; D], &[f64; D]),
        curve: (&[f64; D], &[f64; D]),
        _: (f64, f64),
    ) -> f64 {
        Self::exact(&arc_middle(played), &arc_middle(curve))
    }
    #[inline(always)]
    fn playback(a: [f64; D], b: [f64; D]) -> impl Fn(f64) -> [f64; D] {
        let arc = SlerpArc::between(&a, &b);
        move |s| arc.eval_fixed(&a, &b, s)
    }
    #[inline(always)]
    fn played_in_lanes(a: &[f64; D], b: &[f64; D], s: f64) -> ([f64; D], bool) {
        crate::curve::slerp_by_series(a, b, s)
    }
    #[inline(always)]
    fn measurable(played: &[f64; D]) -> bool {
        super::is_unit(played)
    }
}

/// The direction of the middle of a slerp piece between unit quaternions `ends.0` and
/// `ends.1`: their sum, taken in one hemisphere.
#[inline(always)]
fn arc_middle<const D: usize>(ends: (&[f64; D], &[f64; D])) -> [f64; D] {
    let (a, b) = ends;
    let dot: f64 = (0..D).map(|c| a[c] * b[c]).sum();
    let sign = if dot < 0.0 { -1.0 } else { 1.0 };
    std::array::from_fn(|c| a[c] + sign * b[c])
}

/// [`Metric::middle`] by `path`'s metric, its stand-in replaced: what the walk uses.
#[inline(always)]
pub(super) fn middle_squared<const D: usize>(
    path: TargetPath,
    played: (&[f64; D], &[f64; D]),
    curve: (&[f64; D], &[f64; D]),
    ends: (f64, f64),
) -> f64 {
    match path {
        TargetPath::Translation => middle_measured::<D, Distance>(played, curve, ends),
        TargetPath::Rotation => middle_measured::<D, Angle>(played, curve, ends),
        TargetPath::Scale => middle_measured::<D, Ratio>(played, curve, ends),
        TargetPath::Weights | TargetPath::Pointer => {
            middle_measured::<D, Largest>(played, curve, ends)
        }
    }
}

/// [`Metric::middle`], its stand-in replaced.
#[inline(always)]
pub(super) fn middle_measured<const D: usize, M: Metric<D>>(
    played: (&[f64; D], &[f64; D]),
    curve: (&[f64; D], &[f64; D]),
    ends: (f64, f64),
) -> f64 {
    let middle = M::middle(played, curve, ends);
    if middle >= M::FAR {
        M::middle_exact(played, curve, ends)
    } else {
        middle
    }
}

/// The squared difference by `M`, its stand-in replaced: what every caller outside the
/// loops uses.
#[inline(always)]
pub(super) fn measured<const D: usize, M: Metric<D>>(
    value: &[f64; D],
    reference: &[f64; D],
) -> f64 {
    let squared = M::squared(value, reference);
    if squared >= M::FAR {
        M::exact(value, reference)
    } else {
        squared
    }
}
