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

pub(crate) mod methods;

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
    /// Components a key.
    pub dim: usize,
    /// How the components combine.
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

    /// The number of keys.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no keys.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The value of key `k`, `dim` components.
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
        /// dP/du at the start of each segment, `dim` components a segment.
        outgoing: Vec<f64>,
        /// dP/du at the end of each segment, `dim` components a segment.
        incoming: Vec<f64>,
    },
}

/// A curve through keys.
#[derive(Clone, Debug)]
pub struct Curve<'a> {
    /// The keys the curve passes through.
    pub keys: Keys<'a>,
    /// How each segment between two keys is shaped.
    pub shape: Shape,
    /// For slerp segments (Linear in quaternion space): each segment's arc, computed once.
    arcs: Vec<SlerpArc>,
}

impl<'a> Curve<'a> {
    /// A curve through `keys`, shaped by `shape`.
    pub fn new(keys: Keys<'a>, shape: Shape) -> Self {
        if let Shape::Hermite { outgoing, incoming } = &shape {
            let len = keys.len().saturating_sub(1) * keys.dim;
            debug_assert_eq!(outgoing.len(), len);
            debug_assert_eq!(incoming.len(), len);
        }
        let arcs = if keys.space == Space::Quaternion && matches!(shape, Shape::Linear) {
            SlerpArc::of_segments(&keys)
        } else {
            Vec::new()
        };
        Curve { keys, shape, arcs }
    }

    /// Components a value.
    pub fn dim(&self) -> usize {
        self.keys.dim
    }

    /// The number of segments: one less than the keys (none for a single key).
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
    pub fn slerp_parts<const D: usize>(&self, seg: usize) -> (&[f64; D], &[f64; D], &SlerpArc) {
        debug_assert!(self.keys.space == Space::Quaternion && matches!(self.shape, Shape::Linear));
        let q = &self.keys.values[seg * D..(seg + 2) * D];
        let (q0, q1) = q.split_at(D);
        let q0 = q0.try_into().expect("D components");
        let q1 = q1.try_into().expect("D components");
        (q0, q1, &self.arcs[seg])
    }

    /// The `L + 1` keys of slerp segments `first..first + L`, and their arcs.
    #[inline(always)]
    pub fn slerp_lanes<const D: usize, const L: usize>(
        &self,
        first: usize,
    ) -> (&[f64], &[SlerpArc; L]) {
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
pub(crate) fn fraction(t: f64, ta: f64, tb: f64) -> f64 {
    ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
}

/// Element `k` of `values`, `D` components an element, as an array.
#[inline(always)]
pub(crate) fn element<const D: usize>(values: &[f64], k: usize) -> [f64; D] {
    let v: &[f64; D] = values[k * D..(k + 1) * D].try_into().expect("D components");
    *v
}

/// Scales `q` to unit length (left alone if it is zero).
#[inline(always)]
pub(crate) fn normalize(q: &mut [f64]) {
    let len_sq: f64 = q.iter().map(|x| x * x).sum();
    if len_sq > 0.0 {
        let inv = unit_scale(len_sq);
        q.iter_mut().for_each(|x| *x *= inv);
    }
}

mod slerp;

pub use slerp::slerp;
pub(crate) use slerp::SlerpArc;
pub(crate) use slerp::{slerp_by_series, unit_scale, Chord};

#[cfg(test)]
mod tests {
    use super::slerp::*;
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
                assert!(is_unit_to_f32(&q0) && is_unit_to_f32(&q1));
                let arc = SlerpArc::between(&q0, &q1);
                for k in 0..=64 {
                    let (w0, w1) = arc.weights(k as f64 / 64.0);
                    let len_sq: f64 = (0..4).map(|c| (w0 * q0[c] + w1 * q1[c]).powi(2)).sum();
                    worst = worst.max((1.0 - len_sq).abs());
                }
            }
        }
        assert!(worst < 1e-6, "{worst}");
        assert!(!is_unit_to_f32(&[0.0, 0.0, 0.0, 1.001]));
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
            let arcs: [SlerpArc; 4] =
                std::array::from_fn(|l| SlerpArc::between(&ends[l].0, &ends[l].1));
            if arcs.iter().any(|a| a.angle == 0.0) {
                continue;
            }
            groups += 1;
            let q0: [[f64; 4]; 4] = std::array::from_fn(|c| std::array::from_fn(|l| ends[l].0[c]));
            let q1: [[f64; 4]; 4] = std::array::from_fn(|c| std::array::from_fn(|l| ends[l].1[c]));
            for (du, n) in [(0.5, 1), (0.25, 3), (0.1, 9), (0.03, 33), (0.007, 142)] {
                let mut lanes: [Vec<[f64; 4]>; 4] = Default::default();
                let ran = SlerpArc::run_lanes(&arcs, &q0, &q1, du, n, |j, points| {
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
        let mut arcs = [SlerpArc::between(&q, &[0.0, 0.1, 0.0, 0.995]); 4];
        arcs[2] = SlerpArc::between(&q, &q);
        let rows = [[0.0; 4]; 4];
        assert!(!SlerpArc::run_lanes(
            &arcs,
            &rows,
            &rows,
            0.1,
            9,
            |_, _| panic!("put")
        ));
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
                let arc = SlerpArc::between(&q0, &q1);
                for du in [0.5, 0.1, 0.03, 0.001] {
                    let n = crate::bake::rule::interior_parameters(du).len();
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
        let bits = |a: &SlerpArc| {
            let fields = [a.angle, a.inv_sin, a.cos, a.sign].map(f64::to_bits);
            (fields, a.normalizes)
        };
        let (mut short, mut normalized) = (0, 0);
        for (k, arc) in curve.arcs.iter().enumerate() {
            let one = SlerpArc::between(keys.value(k), keys.value(k + 1));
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
