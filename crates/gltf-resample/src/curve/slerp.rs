//! Slerp, glTF 2.0 Appendix C: the arc between two quaternions and the points along it.
//!
//! This file is the plain form, one point at a time; [`lanes`] holds the same arithmetic
//! run several arcs or parameters side by side, and the recurrence of sines, for the bakes.

mod lanes;

pub(crate) use lanes::slerp_by_series;
#[cfg(test)]
pub(crate) use lanes::SERIES_ARC;

use super::normalize;

/// The stray from unit length, 1 − |q|², below which [`unit_scale`] takes its series.
pub(super) const UNIT_STRAY: f64 = 1e-6;

/// 1/√len_sq for a positive squared length, as [`normalize`] scales by it. For a point
/// within 1e-6 of unit length (a Hermite sample at its key, slerp from keys just past
/// [`is_unit_to_f32`]'s bound) 1/√(1 - r) = 1 + r/2 + 3r²/8 + O(r³) is exact to f64,
/// with no root or division.
#[inline(always)]
pub(crate) fn unit_scale(len_sq: f64) -> f64 {
    let stray = 1.0 - len_sq;
    if stray.abs() < UNIT_STRAY {
        inv_sqrt_near_one(stray)
    } else {
        1.0 / len_sq.sqrt()
    }
}

/// 1/√(1 − r) for a stray `r` = 1 − |q|² within 1e-6 of 0: [`unit_scale`]'s series.
#[inline(always)]
pub(super) fn inv_sqrt_near_one(r: f64) -> f64 {
    1.0 + r * (0.5 + 0.375 * r)
}

/// Whether slerp between this key and another such key lands within 1e-6 of unit length at
/// every parameter, so that its points need no normalizing ([`SlerpArc::normalizes`]): with the arc's angle a =
/// acos(|q0·q1|), the weights w0, w1 (in [0, 1] on arcs up to π/2) satisfy w0² + w1² +
/// 2·w0·w1·cos a = 1, so |w0·q0 + w1·q1|² = 1 + w0²·(|q0|² - 1) + w1²·(|q1|² - 1) strays
/// from 1 by at most the larger of the keys' own strays, here under 5e-7 (stored f32 unit
/// quaternions stray by about 1e-7). Keys so close that slerp takes the lerp limit
/// (q0·q1 within 1e-12 of 1, or above it for keys a little long) add at most half of
/// |q0·q1 - 1| to that: still under 1e-6.
#[inline(always)]
pub(crate) fn is_unit_to_f32(q: &[f64]) -> bool {
    let mut len_sq = 0.0;
    for x in q {
        len_sq += x * x;
    }
    (1.0 - len_sq).abs() < 5e-7
}

/// Whether slerp from `q0` to `q1` is the formula as it stands, not normalized: both ends
/// unit to f32 ([`SlerpArc::normalizes`] has the why). Both tested, with no branch between, for
/// the lanes and selects that ask.
#[inline(always)]
pub(super) fn both_unit_to_f32(q0: &[f64], q1: &[f64]) -> bool {
    is_unit_to_f32(q0) & is_unit_to_f32(q1)
}

/// sin x for 0 <= x <= π/2 (the angles of a slerp arc): by its Taylor series below 0.5 rad,
/// through x⁹ below 0.125 rad and through x¹⁵ above, each leaving a remainder below f64's
/// rounding (adjacent keys are rarely further apart, and this is several times cheaper
/// than the library call), by the library above.
#[inline(always)]
pub(super) fn sin(x: f64) -> f64 {
    if x.abs() <= SMALL_ANGLE {
        return sin_small(x);
    }
    if x.abs() <= 0.5 {
        let x2 = x * x;
        let mut p = -1.0 / 1_307_674_368_000.0;
        for c in [
            1.0 / 6_227_020_800.0,
            -1.0 / 39_916_800.0,
            1.0 / 362_880.0,
            -1.0 / 5_040.0,
            1.0 / 120.0,
            -1.0 / 6.0,
        ] {
            p = p * x2 + c;
        }
        x + x * x2 * p
    } else {
        x.sin()
    }
}

/// acos x for 0 <= x <= 1 (the angle of a slerp arc from |q0·q1|). Adjacent keys are
/// rarely more than a few degrees apart, so for x >= 0.9921875 (angles up to 0.125 rad) it
/// is 2·asin(y) with y = √((1 - x)/2) <= 1/16, by asin's series through y¹³ (the first term
/// left out, 143/10240·y¹⁵, is under 1e-19 of the sum); 1 - x and the halving are exact
/// there, so the result is within a couple of ulps of the library's, at a fifth of its
/// cost. Farther apart, the library.
#[inline]
pub(super) fn acos(x: f64) -> f64 {
    if x < ACOS_SERIES_FROM {
        return x.acos();
    }
    acos_series(x)
}

/// Where [`acos`] takes its series: at and above cos 0.125 rad, rounded to a float.
pub(super) const ACOS_SERIES_FROM: f64 = 0.992_187_5;

/// |q0·q1| above which [`SlerpArc::between`] takes slerp's lerp limit.
pub(super) const LERP_LIMIT: f64 = 1.0 - 1e-12;

/// [`acos`] by its series, for x >= [`ACOS_SERIES_FROM`] (below, a number of no use).
#[inline(always)]
pub(super) fn acos_series(x: f64) -> f64 {
    let y = (0.5 * (1.0 - x)).sqrt();
    let z = y * y;
    let mut p = 231.0 / 13_312.0;
    for c in [
        63.0 / 2_816.0,
        35.0 / 1_152.0,
        5.0 / 112.0,
        3.0 / 40.0,
        1.0 / 6.0,
    ] {
        p = p * z + c;
    }
    2.0 * (y + y * z * p)
}

/// The angle (rad) below which [`sin`] takes its first tier.
pub(super) const SMALL_ANGLE: f64 = 0.125;

/// sin x for |x| <= [`SMALL_ANGLE`] (the usual case: keys a few degrees apart): through x⁹
/// the remainder, under x¹¹/11! < 3e-17·x, is below f64's rounding.
#[inline(always)]
pub(super) fn sin_small(x: f64) -> f64 {
    let x2 = x * x;
    let p = -1.0 / 5_040.0 + x2 * (1.0 / 362_880.0);
    x + x * x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * p))
}

/// Spherical linear interpolation along the shorter arc, as glTF 2.0 Appendix C defines it:
/// with a = acos(|q0·q1|) and s = sign(q0·q1),
/// `slerp = sin(a(1-u))/sin(a)·q0 + s·sin(a·u)/sin(a)·q1`, normalized unless both ends are
/// unit to f32 (`SlerpArc::normalizes`).
pub fn slerp(q0: &[f64], q1: &[f64], u: f64, out: &mut [f64]) {
    SlerpArc::between(q0, q1).eval(q0, q1, u, out);
}

/// The arc between two quaternions, computed once so that slerp at many u costs two sines
/// and no inverse cosine.
#[derive(Clone, Copy, Debug)]
pub struct SlerpArc {
    /// a = acos(|q0·q1|); 0 when the two are (nearly) equal.
    pub(super) angle: f64,
    pub(super) inv_sin: f64,
    /// cos a = |q0·q1|.
    pub(super) cos: f64,
    /// sign(q0·q1): -1 takes q1's antipode, the shorter way.
    pub(super) sign: f64,
    /// Whether the arc's points are normalized: unless both ends are unit to f32
    /// ([`is_unit_to_f32`]). Between such ends the formula's points are unit to within
    /// the ends' own stray (under 5e-7), as the stored keys themselves are: normalizing
    /// them would move each by at most that, a few f32 ulps, and cost each point a sum of
    /// squares and a scale. So there slerp is the formula as it stands, which is also what
    /// players compute (three.js normalizes only its lerp fallback), and it passes through
    /// the stored keys; from keys further off unit length (an asset stored carelessly) its
    /// points are normalized, so that what is written is unit all the same.
    pub(super) normalizes: bool,
}

impl SlerpArc {
    /// The arc of every segment of quaternion keys, as [`SlerpArc::between`] gives it.
    pub(crate) fn of_segments(keys: &crate::curve::Keys<'_>) -> Vec<SlerpArc> {
        let segments = keys.len().saturating_sub(1);
        (0..segments)
            .map(|i| SlerpArc::between(keys.value(i), keys.value(i + 1)))
            .collect()
    }

    /// The arc from `q0` to `q1`: its angle, sign and whether its points are normalized.
    pub fn between(q0: &[f64], q1: &[f64]) -> SlerpArc {
        let d: f64 = q0.iter().zip(q1).map(|(a, b)| a * b).sum();
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        let cos = d.abs().min(1.0);
        let normalizes = !both_unit_to_f32(q0, q1);
        if cos > LERP_LIMIT {
            SlerpArc {
                angle: 0.0,
                inv_sin: 0.0,
                cos,
                sign,
                normalizes,
            }
        } else {
            let angle = acos(cos);
            SlerpArc {
                angle,
                inv_sin: 1.0 / sin(angle),
                cos,
                sign,
                normalizes,
            }
        }
    }

    /// The weights of q0 and q1 at u, the second with the arc's sign.
    #[inline(always)]
    pub(super) fn weights(&self, u: f64) -> (f64, f64) {
        if self.angle == 0.0 {
            (1.0 - u, self.sign * u) // nearly equal: the limit of the formula
        } else {
            (
                sin((1.0 - u) * self.angle) * self.inv_sin,
                self.sign * sin(u * self.angle) * self.inv_sin,
            )
        }
    }

    /// slerp(q0, q1, u) ([`SlerpArc::normalizes`] says whether normalized).
    #[inline]
    pub fn eval(&self, q0: &[f64], q1: &[f64], u: f64, out: &mut [f64]) {
        let (w0, w1) = self.weights(u);
        for c in 0..q0.len() {
            out[c] = w0 * q0[c] + w1 * q1[c];
        }
        if self.normalizes {
            normalize(out);
        }
    }

    /// Whether the arc's points are normalized ([`SlerpArc`]'s field says when).
    #[inline(always)]
    pub fn normalizes(&self) -> bool {
        self.normalizes
    }

    /// [`SlerpArc::eval`] on quaternions of a size known at compile time (the hot loops').
    #[inline(always)]
    pub fn eval_fixed<const D: usize>(&self, q0: &[f64; D], q1: &[f64; D], u: f64) -> [f64; D] {
        let mut out = self.combination(q0, q1, u);
        if self.normalizes {
            normalize(&mut out);
        }
        out
    }

    /// `w0·q0 + w1·q1` at u, never normalized: slerp's point where the arc does not
    /// normalize ([`SlerpArc::normalizes`]).
    #[inline(always)]
    pub fn combination<const D: usize>(&self, q0: &[f64; D], q1: &[f64; D], u: f64) -> [f64; D] {
        let (w0, w1) = self.weights(u);
        std::array::from_fn(|c| w0 * q0[c] + w1 * q1[c])
    }
}
