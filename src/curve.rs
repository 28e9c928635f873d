//! A fitted curve: the keys, plus how each segment between two keys is shaped.
//!
//! Every method of the paper yields, on each segment i (from key i to key i+1, local
//! parameter u in [0, 1]), a polynomial of degree at most three. Such a polynomial is fixed
//! by its end values and end derivatives, so every method is stored the same way: the keys
//! and, per segment, the derivative dP/du at its start (`outgoing`) and end (`incoming`).
//! Evaluation is then the Hermite form of eq. 5-8,
//!
//! ```text
//! P(u) = [u³ u² u 1] · M · [P_i, P_{i+1}, P'_i, P'_{i+1}]ᵀ,
//!        M = [[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]]     (eq. 7)
//! ```
//!
//! Tangents are per unit of u, i.e. already scaled by the segment's duration, which is what
//! makes one evaluator serve uniform (paper) and real (glTF) key times alike.

/// How the components of a key combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// Independent components (translation, scale, weights, point series).
    Vector,
    /// A unit quaternion (x, y, z, w): Linear segments are slerp along the shortest arc
    /// (glTF 2.0 spec, Appendix C) and Hermite segments are normalized.
    Quaternion,
}

/// Key times and values, borrowed from a track or a point series.
#[derive(Clone, Copy, Debug)]
pub struct Keys<'a> {
    /// Strictly increasing. For a point series these are 0, 1, 2, ... (the paper's uniform
    /// parameterisation).
    pub times: &'a [f64],
    /// `times.len() * dim` values, key after key.
    pub values: &'a [f64],
    pub dim: usize,
    pub space: Space,
}

impl<'a> Keys<'a> {
    /// Vector-space keys.
    pub fn new(times: &'a [f64], values: &'a [f64], dim: usize) -> Self {
        Keys {
            times,
            values,
            dim,
            space: Space::Vector,
        }
    }

    /// Rotation keys: quaternions (x, y, z, w), four components a key.
    pub fn rotations(times: &'a [f64], values: &'a [f64]) -> Self {
        Keys {
            times,
            values,
            dim: 4,
            space: Space::Quaternion,
        }
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    pub fn value(&self, k: usize) -> &'a [f64] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }

    /// Duration h_i = t_{i+1} - t_i of segment i.
    pub fn h(&self, i: usize) -> f64 {
        self.times[i + 1] - self.times[i]
    }

    /// The chord Δ_i = P_{i+1} - P_i of segment i, component `c`.
    pub fn chord(&self, i: usize, c: usize) -> f64 {
        self.values[(i + 1) * self.dim + c] - self.values[i * self.dim + c]
    }
}

/// The Hermite basis of eq. 7 at one u: h00, h01 (weights of P_i, P_{i+1}) and h10, h11
/// (weights of the tangents). Sampling at a step ΔU uses the same u on every segment, so the
/// basis is computed once per u rather than once per sample.
#[derive(Clone, Copy, Debug)]
pub struct Basis {
    pub u: f64,
    h00: f64,
    h01: f64,
    h10: f64,
    h11: f64,
}

impl Basis {
    pub fn at(u: f64) -> Basis {
        let u2 = u * u;
        let u3 = u2 * u;
        Basis {
            u,
            h00: 2.0 * u3 - 3.0 * u2 + 1.0,
            h01: -2.0 * u3 + 3.0 * u2,
            h10: u3 - 2.0 * u2 + u,
            h11: u3 - u2,
        }
    }

    /// (h00, h01, h10, h11).
    pub fn weights(&self) -> [f64; 4] {
        [self.h00, self.h01, self.h10, self.h11]
    }

    /// h00·p0 + h01·p1 + h10·m0 + h11·m1: one component of eq. 7 at this u.
    #[inline(always)]
    pub fn combine(&self, p0: f64, p1: f64, m0: f64, m1: f64) -> f64 {
        self.h00 * p0 + self.h01 * p1 + self.h10 * m0 + self.h11 * m1
    }
}

/// How the segments between keys are shaped.
#[derive(Clone, Debug)]
pub enum Shape {
    /// Hold P_i until the next key (glTF STEP).
    Step,
    /// Eq. 1: (1 - u) P_i + u P_{i+1}.
    Linear,
    /// Eq. 6-8 with per-segment tangents dP/du, `(n - 1) * dim` each: `outgoing` at the
    /// segment's start, `incoming` at its end.
    Hermite {
        outgoing: Vec<f64>,
        incoming: Vec<f64>,
    },
}

/// A curve through keys.
#[derive(Clone, Debug)]
pub struct Curve<'a> {
    pub keys: Keys<'a>,
    pub shape: Shape,
    /// For slerp segments (Linear in quaternion space): each segment's arc, computed once.
    arcs: Vec<Arc>,
}

impl<'a> Curve<'a> {
    pub fn new(keys: Keys<'a>, shape: Shape) -> Self {
        if let Shape::Hermite { outgoing, incoming } = &shape {
            let len = keys.len().saturating_sub(1) * keys.dim;
            debug_assert_eq!(outgoing.len(), len);
            debug_assert_eq!(incoming.len(), len);
        }
        let arcs = if keys.space == Space::Quaternion && matches!(shape, Shape::Linear) {
            Arc::of_segments(&keys)
        } else {
            Vec::new()
        };
        Curve { keys, shape, arcs }
    }

    pub fn dim(&self) -> usize {
        self.keys.dim
    }

    pub fn segments(&self) -> usize {
        self.keys.len().saturating_sub(1)
    }

    /// Writes P(u) on segment `seg` into `out` (`dim` values). At u = 0 this is key `seg`
    /// exactly; callers that need key `seg + 1` exactly take it from the keys.
    #[inline]
    pub fn eval_segment(&self, seg: usize, u: f64, out: &mut [f64]) {
        self.eval_basis(seg, &Basis::at(u), out);
    }

    /// [`Curve::eval_segment`] with the basis at u computed beforehand.
    #[inline]
    pub fn eval_basis(&self, seg: usize, b: &Basis, out: &mut [f64]) {
        let dim = self.keys.dim;
        let p = &self.keys.values[seg * dim..(seg + 2) * dim];
        let (p0, p1) = p.split_at(dim);
        let out = &mut out[..dim];
        match &self.shape {
            Shape::Step => out.copy_from_slice(p0),
            Shape::Linear if self.keys.space == Space::Quaternion => {
                self.arcs[seg].eval(p0, p1, b.u, out)
            }
            Shape::Linear => {
                for ((o, &a), &c) in out.iter_mut().zip(p0).zip(p1) {
                    *o = a + b.u * (c - a);
                }
            }
            Shape::Hermite { outgoing, incoming } => {
                let m0 = &outgoing[seg * dim..(seg + 1) * dim];
                let m1 = &incoming[seg * dim..(seg + 1) * dim];
                // The basis of eq. 7, applied column by column.
                for c in 0..dim {
                    out[c] = b.combine(p0[c], p1[c], m0[c], m1[c]);
                }
                if self.keys.space == Space::Quaternion {
                    normalize(out);
                }
            }
        }
    }

    /// [`Curve::eval_segment`] of a slerp curve (Linear, in quaternion space) of `D`
    /// components, without the general evaluator's dispatch.
    #[inline(always)]
    pub fn slerp_segment<const D: usize>(&self, seg: usize, u: f64) -> [f64; D] {
        let (q0, q1, arc) = self.slerp_parts::<D>(seg);
        arc.eval_fixed(q0, q1, u)
    }

    /// The keys of slerp segment `seg` and the arc between them.
    #[inline(always)]
    pub fn slerp_parts<const D: usize>(&self, seg: usize) -> (&[f64; D], &[f64; D], &Arc) {
        debug_assert!(self.keys.space == Space::Quaternion && matches!(self.shape, Shape::Linear));
        let q = &self.keys.values[seg * D..(seg + 2) * D];
        let (q0, q1) = q.split_at(D);
        let q0 = q0.try_into().expect("D components");
        let q1 = q1.try_into().expect("D components");
        (q0, q1, &self.arcs[seg])
    }

    /// The `L + 1` keys of slerp segments `first..first + L`, and their arcs.
    #[inline(always)]
    pub fn slerp_lanes<const D: usize, const L: usize>(&self, first: usize) -> (&[f64], &[Arc; L]) {
        debug_assert!(self.keys.space == Space::Quaternion && matches!(self.shape, Shape::Linear));
        let keys = &self.keys.values[first * D..(first + L + 1) * D];
        let arcs = self.arcs[first..first + L].try_into().expect("L arcs");
        (keys, arcs)
    }

    /// The segment holding time `t` and the local parameter there. Times before the first
    /// key map to u = 0 of segment 0, after the last to u = 1 of the last segment.
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let times = self.keys.times;
        let seg = self.segment_at(t);
        (seg, fraction(t, times[seg], times[seg + 1]))
    }

    /// The segment holding time `t` (segment 0 before the first key, the last after the
    /// last key), by a search over every key.
    fn segment_at(&self, t: f64) -> usize {
        let last = self.segments().saturating_sub(1);
        self.keys
            .times
            .partition_point(|&k| k <= t)
            .saturating_sub(1)
            .min(last)
    }

    /// [`Curve::eval`] for a time known to lie in or near segment `hint`: the segment is
    /// found by stepping from there rather than by a search over every key.
    pub fn eval_near(&self, hint: usize, t: f64, out: &mut [f64]) {
        let times = self.keys.times;
        let n = self.keys.len();
        if n == 1 || t >= times[n - 1] {
            out.copy_from_slice(self.keys.value(n - 1));
            return;
        }
        let mut seg = hint.min(n - 2);
        while seg > 0 && t < times[seg] {
            seg -= 1;
        }
        while seg + 2 < n && t >= times[seg + 1] {
            seg += 1;
        }
        self.eval_segment(seg, fraction(t, times[seg], times[seg + 1]), out);
    }

    /// P(t) at a time. The value at the last key is that key.
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        self.eval_near(self.segment_at(t), t, out);
    }
}

/// The parameter of time `t` between `ta` and `tb`, within [0, 1].
#[inline(always)]
pub fn fraction(t: f64, ta: f64, tb: f64) -> f64 {
    ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
}

/// Element `k` of `values`, `D` components an element, as an array.
#[inline(always)]
pub fn element<const D: usize>(values: &[f64], k: usize) -> [f64; D] {
    let v: &[f64; D] = values[k * D..(k + 1) * D].try_into().expect("D components");
    *v
}

/// Scales `q` to unit length (left alone if it is zero).
#[inline(always)]
pub fn normalize(q: &mut [f64]) {
    let len_sq: f64 = q.iter().map(|x| x * x).sum();
    if len_sq > 0.0 {
        let inv = unit_scale(len_sq);
        q.iter_mut().for_each(|x| *x *= inv);
    }
}

/// [`normalize`] on each of `L` points, with no branch: each point's scale is chosen by a
/// select between [`unit_scale`]'s series and its root (the root only computed when some
/// point strays too far for the series), 1 for a point of zero length, which `normalize`
/// leaves alone. The same operations on each point as `normalize`, so the same bits.
#[inline(always)]
fn normalize_lanes<const D: usize, const L: usize>(points: &mut [[f64; D]; L]) {
    // (Summed from the first square on, as `normalize`'s `sum` is: adding its -0.0 start
    // to a square changes no bit.)
    let (mut len_sq, mut stray, mut scale) = ([0.0; L], [0.0; L], [0.0; L]);
    let mut near = true;
    for l in 0..L {
        for x in &points[l] {
            len_sq[l] += x * x;
        }
        stray[l] = 1.0 - len_sq[l];
        scale[l] = scale_for_stray(stray[l]);
        near &= stray[l].abs() < UNIT_STRAY;
    }
    if !near {
        for l in 0..L {
            let root = 1.0 / len_sq[l].sqrt();
            if stray[l].abs() >= UNIT_STRAY {
                scale[l] = root;
            }
            scale[l] = if len_sq[l] > 0.0 { scale[l] } else { 1.0 };
        }
    }
    for (point, scale) in points.iter_mut().zip(scale) {
        for x in point {
            *x *= scale;
        }
    }
}

/// The stray from unit length, 1 − |q|², below which [`unit_scale`] takes its series.
const UNIT_STRAY: f64 = 1e-6;

/// 1/√len_sq for a positive squared length, as [`normalize`] scales by it. For a point
/// within 1e-6 of unit length (a Hermite sample at its key, slerp from keys just past
/// [`slerps_near_unit`]'s bound) 1/√(1 - r) = 1 + r/2 + 3r²/8 + O(r³) is exact to f64,
/// with no root or division.
#[inline(always)]
pub(crate) fn unit_scale(len_sq: f64) -> f64 {
    let stray = 1.0 - len_sq;
    if stray.abs() < UNIT_STRAY {
        scale_for_stray(stray)
    } else {
        1.0 / len_sq.sqrt()
    }
}

/// 1/√(1 − r) for a stray `r` = 1 − |q|² within 1e-6 of 0: [`unit_scale`]'s series.
#[inline(always)]
fn scale_for_stray(r: f64) -> f64 {
    1.0 + r * (0.5 + 0.375 * r)
}

/// Whether slerp between this key and another such key lands within 1e-6 of unit length at
/// every parameter, so that its points need no normalizing ([`Arc::normalizes`]): with the arc's angle a =
/// acos(|q0·q1|), the weights w0, w1 (in [0, 1] on arcs up to π/2) satisfy w0² + w1² +
/// 2·w0·w1·cos a = 1, so |w0·q0 + w1·q1|² = 1 + w0²·(|q0|² - 1) + w1²·(|q1|² - 1) strays
/// from 1 by at most the larger of the keys' own strays, here under 5e-7 (stored f32 unit
/// quaternions stray by about 1e-7). Keys so close that slerp takes the lerp limit
/// (q0·q1 within 1e-12 of 1, or above it for keys a little long) add at most half of
/// |q0·q1 - 1| to that: still under 1e-6.
#[inline(always)]
pub(crate) fn slerps_near_unit(q: &[f64]) -> bool {
    let mut len_sq = 0.0;
    for x in q {
        len_sq += x * x;
    }
    (1.0 - len_sq).abs() < 5e-7
}

/// Whether slerp from `q0` to `q1` is the formula as it stands, not normalized: both ends
/// unit to f32 ([`Arc::normalizes`] has the why). Both tested, with no branch between, for
/// the lanes and selects that ask.
#[inline(always)]
fn slerps_plain(q0: &[f64], q1: &[f64]) -> bool {
    slerps_near_unit(q0) & slerps_near_unit(q1)
}

/// sin x for 0 <= x <= π/2 (the angles of a slerp arc): by its Taylor series below 0.5 rad,
/// through x⁹ below 0.125 rad and through x¹⁵ above, each leaving a remainder below f64's
/// rounding (adjacent keys are rarely further apart, and this is several times cheaper
/// than the library call), by the library above.
#[inline(always)]
fn sin(x: f64) -> f64 {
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
fn acos(x: f64) -> f64 {
    if x < ACOS_SERIES_FROM {
        return x.acos();
    }
    acos_series(x)
}

/// Where [`acos`] takes its series: at and above cos 0.125 rad, rounded to a float.
const ACOS_SERIES_FROM: f64 = 0.992_187_5;

/// |q0·q1| above which [`Arc::between`] takes slerp's lerp limit.
const LERP_LIMIT: f64 = 1.0 - 1e-12;

/// [`acos`] by its series, for x >= [`ACOS_SERIES_FROM`] (below, a number of no use).
#[inline(always)]
fn acos_series(x: f64) -> f64 {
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
const SMALL_ANGLE: f64 = 0.125;

/// sin x for |x| <= [`SMALL_ANGLE`] (the usual case: keys a few degrees apart): through x⁹
/// the remainder, under x¹¹/11! < 3e-17·x, is below f64's rounding.
#[inline(always)]
fn sin_small(x: f64) -> f64 {
    let x2 = x * x;
    let p = -1.0 / 5_040.0 + x2 * (1.0 / 362_880.0);
    x + x * x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * p))
}

/// Spherical linear interpolation along the shorter arc, as glTF 2.0 Appendix C defines it:
/// with a = acos(|q0·q1|) and s = sign(q0·q1),
/// `slerp = sin(a(1-u))/sin(a)·q0 + s·sin(a·u)/sin(a)·q1`, normalized unless both ends are
/// unit to f32 ([`Arc::normalizes`]).
pub fn slerp(q0: &[f64], q1: &[f64], u: f64, out: &mut [f64]) {
    Arc::between(q0, q1).eval(q0, q1, u, out);
}

/// The arc between two quaternions, computed once so that slerp at many u costs two sines
/// and no inverse cosine.
#[derive(Clone, Copy, Debug)]
pub struct Arc {
    /// a = acos(|q0·q1|); 0 when the two are (nearly) equal.
    angle: f64,
    inv_sin: f64,
    /// cos a = |q0·q1|.
    cos: f64,
    /// sign(q0·q1): -1 takes q1's antipode, the shorter way.
    sign: f64,
    /// Whether the arc's points are normalized: unless both ends are unit to f32
    /// ([`slerps_near_unit`]). Between such ends the formula's points are unit to within
    /// the ends' own stray (under 5e-7), as the stored keys themselves are: normalizing
    /// them would move each by at most that, a few f32 ulps, and cost each point a sum of
    /// squares and a scale. So there slerp is the formula as it stands, which is also what
    /// players compute (three.js normalizes only its lerp fallback), and it passes through
    /// the stored keys; from keys further off unit length (an asset stored carelessly) its
    /// points are normalized, so that what is written is unit all the same.
    normalizes: bool,
}

/// Segments whose arcs [`Arc::of_segments`] computes side by side.
const ARC_LANES: usize = 4;

impl Arc {
    /// The arc of every segment of quaternion keys, as [`Arc::between`] gives it: for
    /// quaternions of four components, [`ARC_LANES`] segments side by side
    /// ([`Arc::between_lanes`]).
    fn of_segments(keys: &Keys<'_>) -> Vec<Arc> {
        let segments = keys.len().saturating_sub(1);
        let one_by_one = |range: std::ops::Range<usize>| {
            range.map(|i| Arc::between(keys.value(i), keys.value(i + 1)))
        };
        if keys.dim != 4 {
            return one_by_one(0..segments).collect();
        }
        let mut arcs = Vec::with_capacity(segments);
        crate::lanes::widest(
            #[inline(always)]
            || {
                let whole = segments - segments % ARC_LANES;
                for first in (0..whole).step_by(ARC_LANES) {
                    arcs.extend(Arc::between_lanes::<4, ARC_LANES>(keys.values, first));
                }
                arcs.extend(one_by_one(whole..segments));
            },
        );
        arcs
    }

    /// [`Arc::between`] for the `L` segments from `first` of keys `values` (`D` components a
    /// key), by the same operations in the same order (so the same bits): in lanes the
    /// compiler runs as vectors for arcs whose inverse cosine and sine both take their
    /// first series (angles up to [`SMALL_ANGLE`], keys a few degrees apart: nearly every
    /// arc of a sampled motion), one by one for the others.
    #[inline(always)]
    fn between_lanes<const D: usize, const L: usize>(values: &[f64], first: usize) -> [Arc; L] {
        let keys = &values[first * D..(first + L + 1) * D];
        let (mut sign, mut cos, mut angle, mut inv_sin) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
        let mut short = [false; L];
        for l in 0..L {
            // (From -0.0, as `sum` starts.)
            let mut d = -0.0;
            for c in 0..D {
                d += keys[l * D + c] * keys[(l + 1) * D + c];
            }
            sign[l] = if d < 0.0 { -1.0 } else { 1.0 };
            cos[l] = d.abs().min(1.0);
            angle[l] = acos_series(cos[l]);
            inv_sin[l] = 1.0 / sin_small(angle[l]);
            short[l] = (cos[l] >= ACOS_SERIES_FROM)
                & (cos[l] <= LERP_LIMIT)
                & (angle[l].abs() <= SMALL_ANGLE);
        }
        let mut plain = [false; L];
        for (l, plain) in plain.iter_mut().enumerate() {
            *plain = slerps_plain(&keys[l * D..(l + 1) * D], &keys[(l + 1) * D..(l + 2) * D]);
        }
        std::array::from_fn(|l| {
            if short[l] {
                Arc {
                    angle: angle[l],
                    inv_sin: inv_sin[l],
                    cos: cos[l],
                    sign: sign[l],
                    normalizes: !plain[l],
                }
            } else {
                let k = first + l;
                Arc::between(
                    &values[k * D..(k + 1) * D],
                    &values[(k + 1) * D..(k + 2) * D],
                )
            }
        })
    }

    pub fn between(q0: &[f64], q1: &[f64]) -> Arc {
        let d: f64 = q0.iter().zip(q1).map(|(a, b)| a * b).sum();
        let sign = if d < 0.0 { -1.0 } else { 1.0 };
        let cos = d.abs().min(1.0);
        let normalizes = !slerps_plain(q0, q1);
        if cos > LERP_LIMIT {
            Arc {
                angle: 0.0,
                inv_sin: 0.0,
                cos,
                sign,
                normalizes,
            }
        } else {
            let angle = acos(cos);
            Arc {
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
    fn weights(&self, u: f64) -> (f64, f64) {
        if self.angle == 0.0 {
            (1.0 - u, self.sign * u) // nearly equal: the limit of the formula
        } else {
            (
                sin((1.0 - u) * self.angle) * self.inv_sin,
                self.sign * sin(u * self.angle) * self.inv_sin,
            )
        }
    }

    /// slerp(q0, q1, u) ([`Arc::normalizes`] says whether normalized).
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

    /// Whether the arc's points are normalized ([`Arc`]'s field says when).
    #[inline(always)]
    pub fn normalizes(&self) -> bool {
        self.normalizes
    }

    /// [`Arc::eval`] on quaternions of a size known at compile time (the hot loops').
    #[inline(always)]
    pub fn eval_fixed<const D: usize>(&self, q0: &[f64; D], q1: &[f64; D], u: f64) -> [f64; D] {
        let mut out = self.combination(q0, q1, u);
        if self.normalizes {
            normalize(&mut out);
        }
        out
    }

    /// [`Arc::eval_fixed`] at `L` parameters at once, by the same operations in the same
    /// order on each (so the same bits), in lanes the compiler runs as vectors: free of
    /// branches on arcs up to [`SMALL_ANGLE`] (where every weight's sine, its argument at
    /// most the arc's angle, takes [`sin_small`]) and on the lerp limit; one by one on
    /// longer arcs. Where the arc normalizes ([`Arc::normalizes`]), [`normalize`] picks its
    /// series or its root per lane by a select.
    #[inline(always)]
    pub(crate) fn eval_lanes<const D: usize, const L: usize>(
        &self,
        q0: &[f64; D],
        q1: &[f64; D],
        us: &[f64; L],
    ) -> [[f64; D]; L] {
        // (Loops over arrays rather than `map`, which is not always inlined, and a call
        // would leave the lanes to the baseline build one at a time.)
        let (mut w0, mut w1) = ([0.0; L], [0.0; L]);
        if self.angle == 0.0 {
            for l in 0..L {
                (w0[l], w1[l]) = (1.0 - us[l], self.sign * us[l]);
            }
        } else if self.angle <= SMALL_ANGLE {
            for l in 0..L {
                w0[l] = sin_small((1.0 - us[l]) * self.angle) * self.inv_sin;
                w1[l] = self.sign * sin_small(us[l] * self.angle) * self.inv_sin;
            }
        } else {
            for l in 0..L {
                (w0[l], w1[l]) = self.weights(us[l]);
            }
        }
        let mut points = [[0.0; D]; L];
        for l in 0..L {
            for c in 0..D {
                points[l][c] = w0[l] * q0[c] + w1[l] * q1[c];
            }
        }
        if self.normalizes {
            normalize_lanes(&mut points);
        }
        points
    }

    /// `w0·q0 + w1·q1` at u, never normalized: slerp's point where the arc does not
    /// normalize ([`Arc::normalizes`]).
    #[inline(always)]
    pub fn combination<const D: usize>(&self, q0: &[f64; D], q1: &[f64; D], u: f64) -> [f64; D] {
        let (w0, w1) = self.weights(u);
        std::array::from_fn(|c| w0 * q0[c] + w1 * q1[c])
    }

    /// Calls `put` with [`Arc::combination`] at u = du, 2·du, …, n·du in turn, by the
    /// recurrence of sines rather than two sines a point.
    ///
    /// Written as a turn in the arc's plane, w0(u)·q0 + w1(u)·q1 = cos(u·a)·q0 + sin(u·a)·r
    /// with r = (±q1 − cos a·q0)/sin a (sin((1-u)a) = sin a·cos(ua) − cos a·sin(ua)), so
    /// each component is A·sin(u·a) + B·cos(u·a) and at equal steps
    /// p_{j+1} = 2cos(du·a)·p_j − p_{j−1}: one multiply and one subtraction a component.
    /// (On the lerp limit, p_j = q0 + j·d, the same with 2cos(du·a) = 2.) It starts from
    /// p_0 = q0 and p_1 = cos(du·a)·q0 + sin(du·a)·r, and its rounding, growing as j², is
    /// cut off by restarting from points computed directly every [`RESTART`] steps: under
    /// 10⁻¹² of the result, far below the f32 it is written in.
    #[inline(always)]
    pub fn run<const D: usize>(
        &self,
        q0: &[f64; D],
        q1: &[f64; D],
        du: f64,
        n: usize,
        mut put: impl FnMut([f64; D]),
    ) {
        if n == 0 {
            return;
        }
        // cos(du·a) as 1 - 2·sin²(du·a/2), exact to f64 however small the step.
        let half = sin(0.5 * du * self.angle);
        let cos_step = 1.0 - 2.0 * half * half;
        let factor = 2.0 * cos_step;
        let mut before = *q0;
        // The first point after q0.
        let mut at = if self.angle == 0.0 {
            // (nearly) equal ends: weights linear in u
            self.combination(q0, q1, du)
        } else {
            let k = sin(du * self.angle) * self.inv_sin;
            // cos(du·a)·q0 + sin(du·a)·r.
            std::array::from_fn(|c| cos_step * q0[c] + k * (self.sign * q1[c] - self.cos * q0[c]))
        };
        // Two chains, odd and even steps, each by the recurrence at twice the step
        // (2cos(2·du·a) = factor² − 2): independent, so a core runs them side by side
        // instead of waiting on one multiply and subtraction after another.
        let factor2 = factor * factor - 2.0;
        let mut j = 0;
        loop {
            // From p_j (`before`) and p_{j+1} (`at`): the odd chain p_{j−1}, p_{j+1} and
            // the even chain p_j, p_{j+2}.
            let behind: [f64; D] = std::array::from_fn(|c| factor * before[c] - at[c]);
            let ahead: [f64; D] = std::array::from_fn(|c| factor * at[c] - before[c]);
            let mut odd = (behind, at);
            let mut even = (before, ahead);
            let stop = (j + RESTART).min(n);
            while j + 2 <= stop {
                put(odd.1);
                put(even.1);
                odd = (
                    odd.1,
                    std::array::from_fn(|c| factor2 * odd.1[c] - odd.0[c]),
                );
                even = (
                    even.1,
                    std::array::from_fn(|c| factor2 * even.1[c] - even.0[c]),
                );
                j += 2;
            }
            if j < stop {
                // The last of an odd count (a restart follows only after an even one).
                put(odd.1);
                j += 1;
            }
            if j == n {
                return;
            }
            // Restart from two points computed directly.
            before = self.combination(q0, q1, j as f64 * du);
            at = self.combination(q0, q1, (j + 1) as f64 * du);
        }
    }

    /// [`Arc::run`] on `L` arcs side by side, `arcs[l]` from `q0[·][l]` to `q1[·][l]` (the
    /// keys component by component, each a row of lanes), each at the same `n` steps of
    /// `du`: the same operations in the same order in every lane, so the same points, bit
    /// for bit, but in lanes the compiler runs as vectors. One arc's recurrence is a chain
    /// of steps each waiting on the one before; the chains of four arcs side by side fill
    /// the vector units one chain leaves idle.
    ///
    /// `put(j, points)` takes every lane's point j (at u = (j + 1)·du), component by
    /// component. Returns false, putting nothing, if an arc is on the lerp limit (which
    /// [`Arc::run`] handles apart).
    #[inline(always)]
    pub fn run_lanes<const D: usize, const L: usize>(
        arcs: &[Arc; L],
        p0: &[[f64; L]; D],
        p1: &[[f64; L]; D],
        du: f64,
        n: usize,
        mut put: impl FnMut(usize, &[[f64; L]; D]),
    ) -> bool {
        if arcs.iter().any(|arc| arc.angle == 0.0) {
            return false;
        }
        if n == 0 {
            return true;
        }
        // (Plain loops throughout: `map` on arrays is not inlined, and would keep the lanes
        // from running as vectors.)
        let (mut angle, mut inv_sin, mut cos, mut sign) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
        for l in 0..L {
            (angle[l], inv_sin[l]) = (arcs[l].angle, arcs[l].inv_sin);
            (cos[l], sign[l]) = (arcs[l].cos, arcs[l].sign);
        }
        let (mut half, mut sin_step) = ([0.0; L], [0.0; L]);
        if angle.iter().all(|&a| du * a <= SMALL_ANGLE) {
            // `sin` takes its first tier in every lane: the same, free of branches. (One
            // call a loop, so that each runs as vectors.)
            for l in 0..L {
                half[l] = sin_small(0.5 * du * angle[l]);
            }
            for l in 0..L {
                sin_step[l] = sin_small(du * angle[l]);
            }
        } else {
            for l in 0..L {
                half[l] = sin(0.5 * du * angle[l]);
                sin_step[l] = sin(du * angle[l]);
            }
        }
        // As in `run`, lane by lane.
        let (mut factor, mut factor2) = ([0.0; L], [0.0; L]);
        let mut at = [[0.0; L]; D];
        for l in 0..L {
            let cos_step = 1.0 - 2.0 * half[l] * half[l];
            factor[l] = 2.0 * cos_step;
            factor2[l] = factor[l] * factor[l] - 2.0;
            let k = sin_step[l] * inv_sin[l];
            for c in 0..D {
                let toward = sign[l] * p1[c][l] - cos[l] * p0[c][l];
                at[c][l] = cos_step * p0[c][l] + k * toward;
            }
        }
        /// p_{j+1}[c] = f·p_j[c] − p_{j−1}[c], every lane.
        #[inline(always)]
        fn step<const D: usize, const L: usize>(
            f: &[f64; L],
            p: &[[f64; L]; D],
            before: &[[f64; L]; D],
        ) -> [[f64; L]; D] {
            let mut next = [[0.0; L]; D];
            for c in 0..D {
                for l in 0..L {
                    next[c][l] = f[l] * p[c][l] - before[c][l];
                }
            }
            next
        }
        let mut before = *p0;
        let mut j = 0;
        loop {
            let behind = step(&factor, &before, &at);
            let ahead = step(&factor, &at, &before);
            let (mut odd, mut even) = ((behind, at), (before, ahead));
            let stop = (j + RESTART).min(n);
            while j + 2 <= stop {
                put(j, &odd.1);
                put(j + 1, &even.1);
                odd = (odd.1, step(&factor2, &odd.1, &odd.0));
                even = (even.1, step(&factor2, &even.1, &even.0));
                j += 2;
            }
            if j < stop {
                put(j, &odd.1);
                j += 1;
            }
            if j == n {
                return true;
            }
            for l in 0..L {
                let q0: [f64; D] = std::array::from_fn(|c| p0[c][l]);
                let q1: [f64; D] = std::array::from_fn(|c| p1[c][l]);
                let b = arcs[l].combination(&q0, &q1, j as f64 * du);
                let a = arcs[l].combination(&q0, &q1, (j + 1) as f64 * du);
                for c in 0..D {
                    before[c][l] = b[c];
                    at[c][l] = a[c];
                }
            }
        }
    }
}

/// Steps of [`Arc::run`]'s recurrence between two points computed directly.
pub const RESTART: usize = 64;

/// The largest `1 - |q0·q1|` for which [`slerp_by_series`] holds: arcs up to about 2.5°
/// (consecutive samples of a bake by frame rate are rarely further apart).
pub(crate) const SERIES_ARC: f64 = 1.0 / 1024.0;

/// [`Arc::eval_fixed`] with no branch, for the loops that run four slerps a vector, and
/// whether it holds: for arcs with y = 1 - |q0·q1| up to [`SERIES_ARC`] (elsewhere the point
/// is meaningless). With a = acos(1 - y), the weights are
/// `sin(u·a)/sin(a) = u·S(u²a²)/S(a²)`, S(z) = sin(√z)/√z, by series in y alone: no inverse
/// cosine, root or sine, and at a = 0 the lerp limit itself. The normalization is
/// [`normalize`]'s ([`unit_scale`]; the points of such short arcs are never zero).
#[inline(always)]
pub(crate) fn slerp_by_series<const D: usize>(
    q0: &[f64; D],
    q1: &[f64; D],
    u: f64,
) -> ([f64; D], bool) {
    let mut d = 0.0;
    for c in 0..D {
        d += q0[c] * q1[c];
    }
    let sign = if d < 0.0 { -1.0 } else { 1.0 };
    let y = 1.0 - d.abs().min(1.0);
    // acos(1 - y)² = 2·Σ (2y)ⁿ / (n²·C(2n, n)), through y⁵: each term is under y/2 of the
    // one before, so the first left out is below 3e-17 of the sum for y <= 2⁻¹⁰.
    let a_sq =
        y * (2.0 + y * (1.0 / 3.0 + y * (4.0 / 45.0 + y * (1.0 / 35.0 + y * (16.0 / 1575.0)))));
    let inv = 1.0 / sinc_of_squared(a_sq);
    let v = 1.0 - u;
    let w0 = v * sinc_of_squared(v * v * a_sq) * inv;
    let w1 = sign * u * sinc_of_squared(u * u * a_sq) * inv;
    let p: [f64; D] = std::array::from_fn(|c| w0 * q0[c] + w1 * q1[c]);
    let mut len_sq = 0.0;
    for x in &p {
        len_sq += x * x;
    }
    // Normalized only as `Arc::between` would have it (a select, not a branch).
    let scale = if slerps_plain(q0, q1) {
        1.0
    } else {
        unit_scale(len_sq)
    };
    (p.map(|x| x * scale), y <= SERIES_ARC)
}

/// sin(√z)/√z for 0 <= z <= 2·[`SERIES_ARC`]: through z⁴, the first term left out below
/// 1e-21.
#[inline(always)]
fn sinc_of_squared(z: f64) -> f64 {
    1.0 - z * (1.0 / 6.0 - z * (1.0 / 120.0 - z * (1.0 / 5_040.0 - z * (1.0 / 362_880.0))))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `q` turned by 2·`half` about `axis` (of any length): r·q, with r = (axis·sin half,
    /// cos half) for the unit axis.
    fn turned(q: &[f64; 4], axis: [f64; 3], half: f64) -> [f64; 4] {
        let l = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
        let (sh, ch) = half.sin_cos();
        let r = [axis[0] / l * sh, axis[1] / l * sh, axis[2] / l * sh, ch];
        [
            r[3] * q[0] + r[0] * q[3] + r[1] * q[2] - r[2] * q[1],
            r[3] * q[1] - r[0] * q[2] + r[1] * q[3] + r[2] * q[0],
            r[3] * q[2] + r[0] * q[1] - r[1] * q[0] + r[2] * q[3],
            r[3] * q[3] - r[0] * q[0] - r[1] * q[1] - r[2] * q[2],
        ]
    }

    #[test]
    fn hermite_basis_is_eq_7() {
        // U^T M B with M from eq. 7, multiplied out independently of the basis functions.
        let m = [
            [2.0, -2.0, 1.0, 1.0],
            [-3.0, 3.0, -2.0, -1.0],
            [0.0, 0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ];
        let (p0, p1, t0, t1) = (0.3, -1.2, 2.5, 0.7);
        let values = [p0, p1];
        let keys = Keys::new(&[0.0, 1.0], &values, 1);
        let curve = Curve::new(
            keys,
            Shape::Hermite {
                outgoing: vec![t0],
                incoming: vec![t1],
            },
        );
        for k in 0..=10 {
            let u = k as f64 / 10.0;
            let uv = [u * u * u, u * u, u, 1.0];
            let b = [p0, p1, t0, t1];
            let mut expect = 0.0;
            for r in 0..4 {
                for c in 0..4 {
                    expect += uv[r] * m[r][c] * b[c];
                }
            }
            let mut got = [0.0];
            curve.eval_segment(0, u, &mut got);
            assert!(
                (got[0] - expect).abs() < 1e-12,
                "u={u}: {} vs {expect}",
                got[0]
            );
        }
    }

    #[test]
    fn locate_and_eval_at_times() {
        let keys = Keys::new(&[0.0, 1.0, 3.0], &[0.0, 10.0, 30.0], 1);
        let c = Curve::new(keys, Shape::Linear);
        assert_eq!(c.locate(2.0), (1, 0.5));
        assert_eq!(c.locate(1.0), (1, 0.0));
        let mut v = [0.0];
        c.eval(2.0, &mut v);
        assert_eq!(v[0], 20.0);
        c.eval(5.0, &mut v);
        assert_eq!(v[0], 30.0);
        let s = Curve::new(keys, Shape::Step);
        s.eval(2.9, &mut v);
        assert_eq!(v[0], 10.0);
        s.eval(3.0, &mut v);
        assert_eq!(v[0], 30.0);
    }

    #[test]
    fn eval_near_is_eval_from_any_hint() {
        let times = [0.0, 0.5, 1.0, 3.0, 3.25];
        let keys = Keys::new(&times, &[0.0, 10.0, 30.0, 5.0, 7.0], 1);
        for shape in [Shape::Linear, Shape::Step] {
            let c = Curve::new(keys, shape);
            for k in -4..=40 {
                let t = k as f64 * 0.1;
                let mut want = [0.0];
                c.eval(t, &mut want);
                for hint in 0..8 {
                    let mut got = [0.0];
                    c.eval_near(hint, t, &mut got);
                    assert_eq!(got, want, "t {t}, hint {hint}");
                }
            }
        }
    }

    #[test]
    fn normalizing_near_and_far_from_unit_length() {
        for scale in [1.0 + 9e-7, 1.0 - 3e-7, 1.0, 0.707, 2.5, 1e-3] {
            let mut q = [0.1 * scale, -0.7 * scale, 0.3 * scale, 0.2 * scale];
            let l = (0.01f64 + 0.49 + 0.09 + 0.04).sqrt();
            q.iter_mut().for_each(|x| *x /= l);
            normalize(&mut q);
            let len: f64 = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((len - 1.0).abs() < 4.0 * f64::EPSILON, "{scale}: {len}");
        }
    }

    #[test]
    fn slerp_between_keys_near_unit_stays_near_unit() {
        // Keys whose squared lengths stray from 1 by up to the bound (either way), on arcs
        // from none to past π/2 (taken the short way): every slerp sum is then within 1e-6
        // of unit length, where `normalize` takes its series.
        let mut rng = crate::rng::SplitMix64::new(3);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let mut key = || {
                let q: [f64; 4] = std::array::from_fn(|_| rng.next_f64() - 0.5);
                let len = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                let stray = 4.99e-7 * (2.0 * rng.next_f64() - 1.0);
                q.map(|x| x / len * (1.0 + stray).sqrt())
            };
            let (q0, far) = (key(), key());
            // The same direction but for a millionth, with a stray of its own: the lerp
            // limit of slerp.
            let len = far.iter().map(|x| x * x).sum::<f64>().sqrt();
            let near: [f64; 4] = std::array::from_fn(|c| q0[c] + 1e-6 * far[c] / len);
            let near_len = near.iter().map(|x| x * x).sum::<f64>().sqrt();
            let near = near.map(|x| x / near_len * (1.0 - 4.99e-7f64).sqrt());
            for q1 in [far, near] {
                assert!(slerps_near_unit(&q0) && slerps_near_unit(&q1));
                let arc = Arc::between(&q0, &q1);
                for k in 0..=64 {
                    let (w0, w1) = arc.weights(k as f64 / 64.0);
                    let len_sq: f64 = (0..4).map(|c| (w0 * q0[c] + w1 * q1[c]).powi(2)).sum();
                    worst = worst.max((1.0 - len_sq).abs());
                }
            }
        }
        assert!(worst < 1e-6, "{worst}");
        assert!(!slerps_near_unit(&[0.0, 0.0, 0.0, 1.001]));
    }

    #[test]
    fn arc_run_lanes_gives_the_bits_of_arc_run_in_every_lane() {
        // Groups of four arcs, each lane its own: half-turns from 5e-4 rad to 0.75 (with
        // steps past the sine's first tier), keys unit, 1.5e-6 long and 0.1 % long, q1 on
        // either hemisphere; steps from one to past two restarts, odd and even counts.
        let mut rng = crate::rng::SplitMix64::new(3);
        let mut key = |half: f64, stretch: f64, far: bool| -> ([f64; 4], [f64; 4]) {
            let axis: [f64; 3] = std::array::from_fn(|_| rng.next_f64() - 0.5);
            let (s, c) = f64::sin_cos(rng.next_f64() * 3.0);
            let q0 = [0.6 * s * stretch, 0.0, 0.8 * s * stretch, c * stretch];
            let q1 = turned(&q0, axis, half);
            let sign = if far { -1.0 } else { 1.0 };
            (
                q0.map(|x| x as f32 as f64),
                q1.map(|x| (sign * x) as f32 as f64),
            )
        };
        // (Keys 0.1 % long only on long arcs: on short ones, |q0·q1| reaches 1, the lerp
        // limit.)
        let kinds = [
            (5e-4, 1.0),
            (0.004, 1.0),
            (0.03, 1.0),
            (0.2, 1.0),
            (0.75, 1.0),
            (0.004, 1.0 + 1.5e-6),
            (0.03, 1.0 + 1.5e-6),
            (0.2, 1.001),
            (0.75, 1.001),
        ];
        let mut groups = 0;
        for g in 0..60 {
            let ends: [([f64; 4], [f64; 4]); 4] = std::array::from_fn(|l| {
                let i = 4 * g + l;
                let (half, stretch) = kinds[(i * 5 + g) % kinds.len()];
                key(half, stretch, i % 7 == 0)
            });
            let arcs: [Arc; 4] = std::array::from_fn(|l| Arc::between(&ends[l].0, &ends[l].1));
            if arcs.iter().any(|a| a.angle == 0.0) {
                continue;
            }
            groups += 1;
            let q0: [[f64; 4]; 4] = std::array::from_fn(|c| std::array::from_fn(|l| ends[l].0[c]));
            let q1: [[f64; 4]; 4] = std::array::from_fn(|c| std::array::from_fn(|l| ends[l].1[c]));
            for (du, n) in [(0.5, 1), (0.25, 3), (0.1, 9), (0.03, 33), (0.007, 142)] {
                let mut lanes: [Vec<[f64; 4]>; 4] = Default::default();
                let ran = Arc::run_lanes(&arcs, &q0, &q1, du, n, |j, points| {
                    for l in 0..4 {
                        assert_eq!(lanes[l].len(), j);
                        lanes[l].push(std::array::from_fn(|c| points[c][l]));
                    }
                });
                assert!(ran);
                for l in 0..4 {
                    let mut one = Vec::new();
                    arcs[l].run(&ends[l].0, &ends[l].1, du, n, |p| one.push(p));
                    let bits =
                        |v: &[[f64; 4]]| v.iter().map(|p| p.map(f64::to_bits)).collect::<Vec<_>>();
                    assert_eq!(bits(&lanes[l]), bits(&one), "group {g}, lane {l}, ΔU {du}");
                }
            }
        }
        assert!(groups > 40, "{groups}");
        // An arc on the lerp limit: nothing put, and false.
        let q = [0.0, 0.0, 0.0, 1.0];
        let mut arcs = [Arc::between(&q, &[0.0, 0.1, 0.0, 0.995]); 4];
        arcs[2] = Arc::between(&q, &q);
        let rows = [[0.0; 4]; 4];
        assert!(!Arc::run_lanes(&arcs, &rows, &rows, 0.1, 9, |_, _| panic!(
            "put"
        )));
    }

    #[test]
    fn arc_run_is_the_textbook_slerp_at_every_step() {
        // Arcs in each tier of the sine, and none; keys unit and 0.1 % long (the recurrence
        // is linear: it needs no unit keys); steps from one per segment to a thousand
        // (several restarts).
        for angle in [0.0, 1e-5, 0.01, 0.125, 0.13, 0.3, 1.0, 1.5] {
            // Each key's own length, as f32 rounding gives them, too.
            for (stretch, stretch1) in [(1.0, 1.0), (1.001, 1.001), (1.0 + 1e-7, 1.0 - 1.2e-7)] {
                let (s, c) = f64::sin_cos(0.5 * angle);
                let q0 = [0.0, 0.0, 0.0, stretch];
                let q1 = [0.0, s * stretch1, 0.0, -c * stretch1];
                let arc = Arc::between(&q0, &q1);
                for du in [0.5, 0.1, 0.03, 0.001] {
                    let n = crate::sampling::interior_parameters(du).len();
                    let mut got = Vec::new();
                    arc.run(&q0, &q1, du, n, |p| got.push(p));
                    assert_eq!(got.len(), n);
                    for (j, p) in got.iter().enumerate() {
                        let u = (j + 1) as f64 * du;
                        // Independently: sin((1-u)a)/sin a·q0 - sin(ua)/sin a·q1 (q1 is
                        // stored on the far hemisphere), by the library's sines, or the
                        // lerp for equal ends.
                        let a = (q0[3] * q1[3] + q0[1] * q1[1]).abs().min(1.0).acos();
                        let (w0, w1) = if arc.angle == 0.0 {
                            (1.0 - u, -u)
                        } else {
                            (((1.0 - u) * a).sin() / a.sin(), -(u * a).sin() / a.sin())
                        };
                        let what = format!("angle {angle}, stretch {stretch}, du {du}, step {j}");
                        let want: [f64; 4] = std::array::from_fn(|k| w0 * q0[k] + w1 * q1[k]);
                        for k in 0..4 {
                            assert!((p[k] - want[k]).abs() < 1e-12, "{what}: {p:?} vs {want:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn slerp_is_the_formula_between_unit_keys_and_normalized_between_others() {
        // Keys as an asset stores them (unit, rounded to f32: |q|² off 1 by about 1e-7),
        // arcs from 0.5° to 60°, and the same keys 0.1 % long. Against the textbook formula
        // by the library's inverse cosine and sines: as it stands between the unit keys
        // (and so the first key itself, to the bit, at its time), divided by its length
        // between the long ones; the last key is that key, as stored.
        let mut rng = crate::rng::SplitMix64::new(11);
        for degrees in [0.5, 3.0, 20.0, 60.0] {
            let axis: [f64; 3] = std::array::from_fn(|_| rng.next_f64() - 0.5);
            let q0 = [0.5, -0.5, 0.5, 0.5];
            let q1 = turned(&q0, axis, 0.5 * f64::to_radians(degrees));
            for stretch in [1.0, 1.001] {
                let stored: Vec<f64> = q0
                    .iter()
                    .chain(&q1)
                    .map(|&x| (x * stretch) as f32 as f64)
                    .collect();
                let (k0, k1) = (&stored[..4], &stored[4..]);
                let normalized = stretch != 1.0;
                let curve = Curve::new(Keys::rotations(&[0.0, 2.0], &stored), Shape::Linear);
                let d: f64 = (0..4).map(|i| k0[i] * k1[i]).sum();
                let a = d.min(1.0).acos();
                for u in [0.0, 0.1, 0.25, 0.5, 0.9, 1.0] {
                    let mut got = [0.0; 4];
                    curve.eval(2.0 * u, &mut got);
                    if u == 1.0 {
                        assert_eq!(&got[..], k1, "{degrees}°: the last key is that key");
                        continue;
                    }
                    // (The long keys' dot product passes 1 on short arcs: the lerp limit.)
                    let (w0, w1) = if a == 0.0 {
                        (1.0 - u, u)
                    } else {
                        (((1.0 - u) * a).sin() / a.sin(), (u * a).sin() / a.sin())
                    };
                    let mut want: [f64; 4] = std::array::from_fn(|i| w0 * k0[i] + w1 * k1[i]);
                    let len = want.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if normalized {
                        want.iter_mut().for_each(|x| *x /= len);
                    } else {
                        assert!((len - 1.0).abs() < 2.5e-7, "{degrees}°, u {u}: |q| {len}");
                    }
                    for i in 0..4 {
                        let what = format!("{degrees}°, stretch {stretch}, u {u}");
                        assert!((got[i] - want[i]).abs() < 1e-15, "{what}: {got:?} {want:?}");
                    }
                    if !normalized && u == 0.0 {
                        assert_eq!(&got[..], k0, "{degrees}°: the first key itself");
                    }
                }
            }
        }
    }

    #[test]
    fn series_slerp_is_the_textbook_slerp_on_short_arcs() {
        // Arcs from none to just past the series' limit, keys unit and 1e-7 or 1e-3 long
        // (stored f32 keys, and not quite unit ones), the second on either hemisphere, at
        // fractions across [0, 1]: against slerp by the library's inverse cosine and sines,
        // normalized unless both keys are within 5e-7 of unit length in |q|²; and not
        // claimed past the limit.
        let limit = (1.0 - SERIES_ARC).acos();
        let mut worst: f64 = 0.0;
        for k in 0..=400 {
            let angle = 1.01 * limit * (k as f64 / 400.0).powi(2);
            for stretch in [1.0, 1.0 + 1e-7, 1.0 + 1e-3] {
                for far_side in [1.0, -1.0] {
                    let (s, c) = f64::sin_cos(angle);
                    let q0 = [0.6 * stretch, 0.0, 0.0, 0.8 * stretch];
                    // A turn of `angle` from q0 in the plane of q0 and (0, 1, 0, 0).
                    let q1 = [0.6 * c, s, 0.0, 0.8 * c].map(|x| x * far_side);
                    for u in [0.0, 0.01, 0.3, 0.5, 0.77, 1.0] {
                        let (got, holds) = slerp_by_series(&q0, &q1, u);
                        let d: f64 = (0..4).map(|i| q0[i] * q1[i]).sum();
                        assert_eq!(holds, 1.0 - d.abs().min(1.0) <= SERIES_ARC, "{angle}");
                        if !holds {
                            continue;
                        }
                        let a = d.abs().min(1.0).acos();
                        let (w0, w1) = if a == 0.0 {
                            (1.0 - u, u)
                        } else {
                            (((1.0 - u) * a).sin() / a.sin(), (u * a).sin() / a.sin())
                        };
                        let mut want: [f64; 4] =
                            std::array::from_fn(|i| w0 * q0[i] + far_side * w1 * q1[i]);
                        let unit =
                            |q: &[f64; 4]| (q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs();
                        if unit(&q0).max(unit(&q1)) >= 5e-7 {
                            let len = want.iter().map(|x| x * x).sum::<f64>().sqrt();
                            want.iter_mut().for_each(|x| *x /= len);
                        }
                        for i in 0..4 {
                            worst = worst.max((got[i] - want[i]).abs());
                        }
                    }
                }
            }
        }
        assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
    }

    #[test]
    fn arcs_in_lanes_are_the_arcs_one_by_one() {
        // Turns about random axes by angles from nothing to past π, many about the series'
        // bounds (arcs of 0.125 rad, half the turn, where sin leaves its first tier, and
        // 0.12505, where acos's series starts), keys repeated (the lerp limit), turned to
        // the far hemisphere and not unit: every lane of a batch takes either path in turn.
        let mut rng = crate::rng::SplitMix64::new(5);
        let mut values = Vec::new();
        let mut q = [0.0, 0.0, 0.0, 1.0];
        for k in 0..4003 {
            let step = match k % 7 {
                0 => 0.0,
                1 => 0.25 * (1.0 + 1e-6 * (rng.next_f64() - 0.5)),
                2 => 0.2501 * (1.0 + 1e-4 * (rng.next_f64() - 0.5)),
                3 => 4.0 * rng.next_f64(),
                _ => 0.2 * rng.next_f64(),
            };
            let axis = [
                rng.next_f64() - 0.5,
                rng.next_f64() - 0.5,
                rng.next_f64() - 0.5,
            ];
            q = turned(&q, axis, 0.5 * step);
            let sign = if rng.next_f64() < 0.2 { -1.0 } else { 1.0 };
            let stretch = if k % 5 == 0 { 1.001 } else { 1.0 };
            values.extend(q.iter().map(|x| (sign * stretch * x) as f32 as f64));
        }
        let times: Vec<f64> = (0..values.len() / 4).map(|k| k as f64).collect();
        let keys = Keys::rotations(&times, &values);
        let curve = Curve::new(keys, Shape::Linear);
        let bits = |a: &Arc| {
            let fields = [a.angle, a.inv_sin, a.cos, a.sign].map(f64::to_bits);
            (fields, a.normalizes)
        };
        let (mut short, mut normalized) = (0, 0);
        for (k, arc) in curve.arcs.iter().enumerate() {
            let one = Arc::between(keys.value(k), keys.value(k + 1));
            assert_eq!(bits(arc), bits(&one), "segment {k}");
            short += usize::from(arc.angle > 0.0 && arc.angle <= SMALL_ANGLE);
            normalized += usize::from(arc.normalizes);
        }
        assert_eq!(curve.arcs.len(), times.len() - 1);
        // Both paths were taken, and arcs from long keys normalize (every fifth key is
        // long, so two segments in five), the others not.
        assert!(short > 1000 && short < 3000, "{short}");
        assert_eq!(
            normalized,
            (0..times.len() - 1)
                .filter(|k| k % 5 == 0 || k % 5 == 4)
                .count()
        );
    }

    #[test]
    fn series_arc_cosine_matches_the_library() {
        // Across the series' range (angles up to 0.125 rad, down to the 1e-12 below which
        // an arc counts as none) and just past it, against the library's acos.
        let mut worst: f64 = 0.0;
        for k in 0..=20_000 {
            let angle = 0.126 * (k as f64 / 20_000.0).powi(3) + 1.5e-6;
            let x = angle.cos();
            let (got, want) = (acos(x), x.acos());
            worst = worst.max((got - want).abs() / want);
        }
        assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
        assert_eq!(acos(0.5), 0.5f64.acos());
    }

    #[test]
    fn series_sine_matches_the_library() {
        for k in 0..=2000 {
            let x = k as f64 * (std::f64::consts::FRAC_PI_2 / 2000.0);
            let (got, want) = (sin(x), x.sin());
            assert!(
                (got - want).abs() <= 2.0 * f64::EPSILON * want.max(1e-300),
                "{x}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn slerp_takes_the_shorter_arc_at_constant_speed() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let q0 = [0.0, 0.0, 0.0, 1.0];
        // 90° about z, stored with a negative w: the same rotation as its negation.
        let q1 = [0.0, 0.0, -h, -h];
        let mut q = [0.0; 4];
        slerp(&q0, &q1, 0.5, &mut q);
        // Halfway is 45° about z (sign of the result aside).
        let want = [
            0.0,
            0.0,
            (std::f64::consts::PI / 8.0).sin(),
            (std::f64::consts::PI / 8.0).cos(),
        ];
        let dot: f64 = q.iter().zip(&want).map(|(a, b)| a * b).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{q:?}");
        let values = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -h, -h];
        let keys = Keys::rotations(&[0.0, 1.0], &values);
        let c = Curve::new(keys, Shape::Linear);
        c.eval_segment(0, 0.5, &mut q);
        let dot: f64 = q.iter().zip(&want).map(|(a, b)| a * b).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12);
    }
}
