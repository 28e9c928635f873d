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

/// Slerp's arc between two quaternions stood in for by their chord: the point
/// `(1 - v)·q0 + v·s·q1` (s = sign(q0·q1)) at a parameter v bent from u toward slerp's,
/// with a bound on the angle between it and slerp's point at u. No inverse cosine or sine:
/// a check that is far enough inside or outside a limit by the chord is so by the arc.
///
/// For unit keys an angle a apart (a <= π/2, the shorter arc) the chord's point at v lies
/// at atan2(v·sin a, 1 - v + v·cos a) from `q0`, slerp's at u·a. The v that meets it is
/// sin(u·a) / (sin(u·a) + sin((1 - u)·a)) = u + (a²/6)·u·(1 - u)·(1 - 2u) + O(a⁴); taken
/// with a² ≈ 2·(1 - cos a), the angles differ by at most 0.00223·a⁵ (found on a dense grid
/// of a in (0, π/2] and u; the unit test checks it), bounded by 0.0025·a⁵, where
/// a² <= 2.47·(1 - cos a) on [0, π/2] (1 - cos a = 2·sin²(a/2), and sin x >= 0.9·x up to
/// π/4). Keys off unit length by up to 5e-7 in |q|² (those slerp does not normalize) move
/// cos a by about as much (taken in with 1e-6 more of 1 - cos a) and the points'
/// directions by a small part of 1e-6 of a (taken in as 2e-6·a).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Chord {
    /// a²/6, by 1 - cos a.
    bend: f64,
    sign: f64,
    /// The bound, in radians of the angle between quaternions (half the rotation's).
    stray: f64,
}

impl Chord {
    /// The chord from `q0` to `q1`, where both are unit to f32 ([`is_unit_to_f32`]; else
    /// `None`: slerp then normalizes, and no bound is given).
    #[inline(always)]
    pub(crate) fn between<const D: usize>(q0: &[f64; D], q1: &[f64; D]) -> Option<Chord> {
        if !both_unit_to_f32(q0, q1) {
            return None;
        }
        let d: f64 = q0.iter().zip(q1).map(|(a, b)| a * b).sum();
        let off_one = 1.0 - d.abs();
        let angle_sq = (2.52 * (off_one + 1e-6)).max(0.0);
        let angle = angle_sq.sqrt();
        Some(Chord {
            bend: off_one / 3.0,
            sign: if d < 0.0 { -1.0 } else { 1.0 },
            stray: angle * (0.0025 * angle_sq * angle_sq + 2e-6) + 1e-12,
        })
    }

    /// The chord's point standing in for slerp's at u (not normalized).
    #[inline(always)]
    pub(crate) fn at<const D: usize>(&self, q0: &[f64; D], q1: &[f64; D], u: f64) -> [f64; D] {
        let v = u + self.bend * u * (1.0 - u) * (1.0 - 2.0 * u);
        let (w0, w1) = (1.0 - v, self.sign * v);
        std::array::from_fn(|c| w0 * q0[c] + w1 * q1[c])
    }

    /// The most the angle between [`Chord::at`] and slerp's point at the same u can be,
    /// radians of the angle between quaternions.
    #[inline(always)]
    pub(crate) fn stray(&self) -> f64 {
        self.stray
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The angle between the lines of two quaternions, radians: atan2(|x∧y|, |x·y|).
    fn angle_between(x: &[f64; 4], y: &[f64; 4]) -> f64 {
        let mut wedge_sq = 0.0;
        for i in 0..4 {
            for j in i + 1..4 {
                let w = x[i] * y[j] - x[j] * y[i];
                wedge_sq += w * w;
            }
        }
        let dot: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
        wedge_sq.sqrt().atan2(dot.abs())
    }

    #[test]
    fn the_chord_stays_within_its_bound_of_slerp() {
        // Pairs of keys from 1e-7 rad to π/2 apart (either sign of their dot), unit or off
        // unit length by up to 4.9e-7 in |q|² (slerp does not normalize those), at 201
        // parameters each: the angle between slerp's point (as the bake and the checks
        // compute it) and the chord's is within the bound, which is near the angle where
        // the keys are far apart (it is not loose by orders there).
        let mut rng = crate::rng::SplitMix64::new(5);
        let mut tightest = 0.0_f64;
        for pair in 0..4000 {
            let random = |rng: &mut crate::rng::SplitMix64| -> [f64; 4] {
                let q: [f64; 4] = std::array::from_fn(|_| rng.next_f64() - 0.5);
                let len = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                q.map(|x| x / len)
            };
            let q0 = random(&mut rng);
            // A unit direction orthogonal to q0, and the second key `angle` away along it.
            let r = random(&mut rng);
            let d: f64 = q0.iter().zip(&r).map(|(a, b)| a * b).sum();
            let mut w: [f64; 4] = std::array::from_fn(|c| r[c] - d * q0[c]);
            let len = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            w = w.map(|x| x / len);
            let angle = 1e-7 * (std::f64::consts::FRAC_PI_2 / 1e-7).powf(rng.next_f64());
            let mut q1: [f64; 4] =
                std::array::from_fn(|c| angle.cos() * q0[c] + angle.sin() * w[c]);
            if pair % 2 == 1 {
                q1 = q1.map(|x| -x);
            }
            // Off unit length: |q|² = 1 + s, |s| < 4.9e-7.
            let stretch = |q: [f64; 4], s: f64| q.map(|x| x * (1.0 + s).sqrt());
            let (q0, q1) = match pair % 4 {
                0 | 1 => (q0, q1),
                _ => (
                    stretch(q0, 4.9e-7 * (2.0 * rng.next_f64() - 1.0)),
                    stretch(q1, 4.9e-7 * (2.0 * rng.next_f64() - 1.0)),
                ),
            };
            let arc = SlerpArc::between(&q0, &q1);
            let chord = Chord::between(&q0, &q1).expect("unit to f32");
            for k in 0..=200 {
                let u = f64::from(k) / 200.0;
                let off = angle_between(&arc.eval_fixed(&q0, &q1, u), &chord.at(&q0, &q1, u));
                assert!(
                    off <= chord.stray(),
                    "{angle} rad apart, u = {u}: {off} > {}",
                    chord.stray()
                );
                if angle > 0.5 {
                    tightest = tightest.max(off / chord.stray());
                }
            }
        }
        assert!(tightest > 0.5, "{tightest}");
        // Keys off unit length by more get no chord.
        let long = [1.0 + 1e-6, 0.0, 0.0, 0.0];
        assert!(Chord::between(&long, &[1.0, 0.0, 0.0, 0.0]).is_none());
    }
}
