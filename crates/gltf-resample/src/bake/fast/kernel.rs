//! The sampling kernels, which fill the output buffer with a curve's values at the
//! samples of a rule ([`crate::bake::rule`] decides where the samples go; this file only
//! evaluates there).
//!
//! The hot loops are monomorphised over the number of components (1 to 4: weights of one
//! target, translation and scale, rotation), so that a sample is a handful of
//! multiply-adds into a fixed-size array with no call, dispatch or allocation. Under ΔU every
//! segment has the same interior parameters, so the Hermite basis of eq. 7 is computed once
//! per parameter and each segment is one block of samples; the rare segment where f32 times
//! collide (and samples were left out) takes the general path.

use glam::Vec4;

use crate::bake::rule::{du_bases, du_interior, Rule, Visit};
use crate::bake::walk_samples;
use crate::curve::{element, normalize, Basis, Curve, Shape, SlerpArc, Space};

/// A curve's value on one segment at one basis, as `D` components.
trait Kernel<const D: usize> {
    fn eval(&mut self, seg: usize, b: &Basis) -> [f64; D];

    /// The values at every basis of `bases` on segment `seg`, into the first `bases.len() *
    /// D` floats of `out`: one block of a ΔU bake. Floats after those may be overwritten
    /// (the caller writes them afterwards).
    #[inline(always)]
    fn block(&mut self, seg: usize, bases: &[Basis], out: &mut [f32]) {
        for (slot, b) in out.chunks_exact_mut(D).zip(bases) {
            write_f32(slot, self.eval(seg, b));
        }
    }

    /// Whether a ΔU bake hands this kernel [`LANES`] segments at a time
    /// ([`Kernel::blocks`]): where filling their blocks side by side beats one by one.
    const BLOCKS_IN_LANES: bool = false;

    /// [`Kernel::block`] of segments `first..first + LANES`, segment `first + i`'s block at
    /// `out[i * stride..]`, the same values. Floats after each block may be overwritten, up
    /// to the next.
    #[inline(always)]
    fn blocks(&mut self, first: usize, bases: &[Basis], out: &mut [f32], stride: usize) {
        for i in 0..LANES {
            self.block(first + i, bases, &mut out[i * stride..]);
        }
    }
}

/// Segments a ΔU bake fills side by side ([`Kernel::blocks`]): four f64 lanes, an AVX2
/// vector. (Eight segments, two vectors, were slower: more than the registers hold.)
const LANES: usize = 4;

/// The weights of `N` terms at each interior parameter of a ΔU segment, each repeated over
/// four f32 lanes: a sample of up to four components is then `N` whole-lane multiplies
/// and `N - 1` adds, whatever its number of components, which is what lets a ΔU bake run
/// near memory speed.
struct BlockWeights<const N: usize> {
    per_sample: Vec<[Vec4; N]>,
}

impl<const N: usize> BlockWeights<N> {
    fn new(bases: &[Basis], weights: impl Fn(&Basis) -> [f64; N]) -> Self {
        let per_sample = bases
            .iter()
            .map(|b| weights(b).map(|w| Vec4::splat(w as f32)))
            .collect();
        BlockWeights { per_sample }
    }

    /// `Σ_i w_i(u_j)·terms[i][c]` into `out[j·D + c]` for every sample j of a block, the
    /// terms' components in four lanes (zero past `D`). In f32: accurate to a few ulps of
    /// the largest |term| (the baking error in the report is measured on these very
    /// samples); each float is `((w0·t0 + w1·t1) + w2·t2) + w3·t3`.
    ///
    /// Each sample is stored as four lanes while `out` has room, the lanes past `D` landing
    /// where the next sample, or whatever follows the block, is written afterwards.
    #[inline(always)]
    fn block<const D: usize>(&self, terms: &[Vec4; N], out: &mut [f32]) {
        // The samples whose four lanes fit in `out`, then the rest component by component.
        let fit = (out.len() + D).saturating_sub(4) / D;
        let (whole, rest) = self.per_sample.split_at(fit.min(self.per_sample.len()));
        let mut at = 0;
        for w in whole {
            let lanes: &mut [f32; 4] = (&mut out[at..at + 4]).try_into().expect("four lanes");
            *lanes = weighted_sum(w, terms);
            at += D;
        }
        for w in rest {
            out[at..at + D].copy_from_slice(&weighted_sum(w, terms)[..D]);
            at += D;
        }
    }
}

/// `Σ_i w[i]·terms[i]`, summed from the first term.
#[inline(always)]
fn weighted_sum<const N: usize>(w: &[Vec4; N], terms: &[Vec4; N]) -> [f32; 4] {
    let mut sum = w[0] * terms[0];
    for i in 1..N {
        sum += w[i] * terms[i];
    }
    sum.to_array()
}

/// Key `k` of `values` (`D` components each) in four f32 lanes, zero past `D`.
#[inline(always)]
fn key_lanes<const D: usize>(values: &[f64], k: usize) -> Vec4 {
    let key = element::<D>(values, k);
    let mut lanes = [0.0f32; 4];
    for c in 0..D {
        lanes[c] = key[c] as f32;
    }
    Vec4::from_array(lanes)
}

/// Eq. 1 on vector keys.
struct LinearVector<'a> {
    values: &'a [f64],
    /// (1 - u, u) at each ΔU parameter.
    weights: BlockWeights<2>,
}

impl<const D: usize> Kernel<D> for LinearVector<'_> {
    #[inline(always)]
    fn eval(&mut self, seg: usize, b: &Basis) -> [f64; D] {
        let p = &self.values[seg * D..(seg + 2) * D];
        let mut v = [0.0; D];
        for c in 0..D {
            v[c] = p[c] + b.u * (p[D + c] - p[c]);
        }
        v
    }

    #[inline(always)]
    fn block(&mut self, seg: usize, _: &[Basis], out: &mut [f32]) {
        let v = [
            key_lanes::<D>(self.values, seg),
            key_lanes::<D>(self.values, seg + 1),
        ];
        self.weights.block::<D>(&v, out);
    }
}

/// Eq. 5-8 on vector keys.
struct HermiteVector<'a> {
    values: &'a [f64],
    outgoing: &'a [f64],
    incoming: &'a [f64],
    /// (h00, h01, h10, h11) of eq. 7 at each ΔU parameter.
    weights: BlockWeights<4>,
}

impl<const D: usize> Kernel<D> for HermiteVector<'_> {
    #[inline(always)]
    fn eval(&mut self, seg: usize, b: &Basis) -> [f64; D] {
        let p = &self.values[seg * D..(seg + 2) * D];
        let m0 = &self.outgoing[seg * D..(seg + 1) * D];
        let m1 = &self.incoming[seg * D..(seg + 1) * D];
        let mut v = [0.0; D];
        for c in 0..D {
            v[c] = b.combine(p[c], p[D + c], m0[c], m1[c]);
        }
        v
    }

    #[inline(always)]
    fn block(&mut self, seg: usize, _: &[Basis], out: &mut [f32]) {
        let v = [
            key_lanes::<D>(self.values, seg),
            key_lanes::<D>(self.values, seg + 1),
            key_lanes::<D>(self.outgoing, seg),
            key_lanes::<D>(self.incoming, seg),
        ];
        self.weights.block::<D>(&v, out);
    }
}

/// Slerp between quaternion keys (glTF LINEAR rotations), each segment's samples turned to
/// the stored key's hemisphere.
struct Slerp<'c> {
    curve: &'c Curve<'c>,
    signs: StoredSigns<'c>,
    /// The ΔU step (0 by frame rate, where blocks are not used).
    du: f64,
}

/// The sign of each segment's samples ([`stored_sign`]), found once a segment.
struct StoredSigns<'c> {
    curve: &'c Curve<'c>,
    stored: &'c [f64],
    last: (usize, f64),
}

impl<'c> StoredSigns<'c> {
    fn new(curve: &'c Curve<'c>, stored: &'c [f64]) -> Self {
        StoredSigns {
            curve,
            stored,
            last: (usize::MAX, 1.0),
        }
    }

    /// The sign of segment `seg`, of `D` components.
    #[inline(always)]
    fn of<const D: usize>(&mut self, seg: usize) -> f64 {
        if self.last.0 != seg {
            self.last = (seg, stored_sign::<D>(self.curve, self.stored, seg));
        }
        self.last.1
    }
}

impl<const D: usize> Kernel<D> for Slerp<'_> {
    #[inline(always)]
    fn eval(&mut self, seg: usize, b: &Basis) -> [f64; D] {
        let sign = self.signs.of::<D>(seg);
        self.curve.slerp_segment::<D>(seg, b.u).map(|x| x * sign)
    }

    /// Under ΔU: the arc's points at the block's equally spaced parameters by the recurrence
    /// of [`crate::curve::SlerpArc::run`], within an ulp of [`Kernel::eval`]'s f32: as they come
    /// where both keys are unit to f32, normalized where [`SlerpArc::normalizes`] says so.
    #[inline(always)]
    fn block(&mut self, seg: usize, bases: &[Basis], out: &mut [f32]) {
        let sign = self.signs.of::<D>(seg);
        let (q0, q1, arc) = self.curve.slerp_parts::<D>(seg);
        let mut slots = out[..bases.len() * D].chunks_exact_mut(D);
        let mut put = |v: [f64; D]| {
            if let Some(slot) = slots.next() {
                write_f32(slot, v);
            }
        };
        // The segment's sign on both keys (exact, and the arc between them the same): the
        // points come out in the stored key's hemisphere.
        let (q0, q1) = (&scaled(*q0, sign), &scaled(*q1, sign));
        if arc.normalizes() {
            arc.run(q0, q1, self.du, bases.len(), |mut p| {
                normalize(&mut p);
                put(p);
            });
        } else {
            arc.run(q0, q1, self.du, bases.len(), put);
        }
    }

    /// Four segments' recurrences side by side ([`SlerpArc::run_lanes`]), where all four turn
    /// from unit keys (their points written as they come) and none is on the lerp limit;
    /// the others one by one. The same bits either way.
    const BLOCKS_IN_LANES: bool = true;

    #[inline(always)]
    fn blocks(&mut self, first: usize, bases: &[Basis], out: &mut [f32], stride: usize) {
        let (keys, arcs) = self.curve.slerp_lanes::<D, LANES>(first);
        // Each segment's sign, and the keys turned by it, component by component.
        let mut sign = [0.0; LANES];
        for (l, sign) in sign.iter_mut().enumerate() {
            *sign = stored_sign::<D>(self.curve, self.signs.stored, first + l);
        }
        let unit = arcs.iter().all(|arc| !arc.normalizes());
        let (mut q0, mut q1) = ([[0.0; LANES]; D], [[0.0; LANES]; D]);
        for c in 0..D {
            for l in 0..LANES {
                q0[c][l] = keys[l * D + c] * sign[l];
                q1[c][l] = keys[(l + 1) * D + c] * sign[l];
            }
        }
        let ran = unit
            && SlerpArc::run_lanes(
                arcs,
                &q0,
                &q1,
                self.du,
                bases.len(),
                #[inline(always)]
                |j, points| {
                    // Rounded a component (every lane) at a time, as vectors; then each
                    // lane's point stored whole.
                    let mut rounded = [[0.0f32; LANES]; D];
                    for c in 0..D {
                        for l in 0..LANES {
                            rounded[c][l] = points[c][l] as f32;
                        }
                    }
                    for l in 0..LANES {
                        let mut point = [0.0f32; D];
                        for (x, row) in point.iter_mut().zip(&rounded) {
                            *x = row[l];
                        }
                        let at = l * stride + j * D;
                        out[at..at + D].copy_from_slice(&point);
                    }
                },
            );
        if !ran {
            for l in 0..LANES {
                Kernel::<D>::block(self, first + l, bases, &mut out[l * stride..]);
            }
        }
    }
}

/// `v·k`.
#[inline(always)]
fn scaled<const D: usize>(v: [f64; D], k: f64) -> [f64; D] {
    v.map(|x| x * k)
}

/// Anything else (quaternions: normalized Hermite; STEP) through the curve's own
/// evaluator, each segment's samples turned to the stored key's hemisphere.
struct ThroughCurve<'c> {
    curve: &'c Curve<'c>,
    signs: StoredSigns<'c>,
}

impl<const D: usize> Kernel<D> for ThroughCurve<'_> {
    #[inline]
    fn eval(&mut self, seg: usize, b: &Basis) -> [f64; D] {
        let sign = self.signs.of::<D>(seg);
        let mut v = [0.0; D];
        self.curve.eval_basis(seg, b, &mut v);
        v.map(|x| x * sign)
    }
}

/// The sign that takes the curve's (hemisphere-aligned) key `k` to the stored one: interior
/// samples of segment k are written in the stored key's hemisphere, so the output reads like
/// the input. Always 1 for vectors.
#[inline(always)]
fn stored_sign<const D: usize>(curve: &Curve<'_>, stored: &[f64], k: usize) -> f64 {
    if curve.keys.space != Space::Quaternion {
        return 1.0;
    }
    let (key, as_stored) = (element::<D>(curve.keys.values, k), element::<D>(stored, k));
    let mut d = 0.0;
    for c in 0..D {
        d += key[c] * as_stored[c];
    }
    if d < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Writes the values at the samples `rule` takes into `out`: `times` are those samples'
/// times ([`crate::bake::sample_times`]), `out` holds `times.len() * dim` floats. Keys
/// are copied from `stored` (the values as the file stores them), not evaluated.
pub fn bake_values(curve: &Curve<'_>, rule: Rule, stored: &[f64], times: &[f32], out: &mut [f32]) {
    let written = bake_into(curve, rule, stored, times, out, ());
    debug_assert_eq!(written, times.len());
}

/// Whether [`bake_values_exact`] gives exact values for `curve` under `rule`: by frame rate,
/// up to four components. (Under ΔU the vector kernels compute in f32; more components go
/// through the curve's general evaluator.)
pub fn bakes_exact(curve: &Curve<'_>, rule: Rule) -> bool {
    rule.frame_rate().is_some() && curve.dim() <= 4
}

/// [`bake_values`] by frame rate, also writing into `exact` (`times.len() * dim` f64s) each
/// sample's value before it is rounded to f32: the curve's value at the sample's time (up
/// to the sign of a quaternion), which measuring the baking error then reads instead of
/// evaluating the curve again. Returns false, `exact` left as it was, where the bake has no
/// such values to give ([`bakes_exact`]).
pub fn bake_values_exact(
    curve: &Curve<'_>,
    rule: Rule,
    stored: &[f64],
    times: &[f32],
    out: &mut [f32],
    exact: &mut [f64],
) -> bool {
    if !bakes_exact(curve, rule) {
        bake_values(curve, rule, stored, times, out);
        return false;
    }
    assert_eq!(exact.len(), out.len(), "one exact value per value");
    let written = bake_into(curve, rule, stored, times, out, exact);
    debug_assert_eq!(written, times.len());
    true
}

/// Where a bake also puts each sample's value in f64: nowhere (`()`), or a slice.
trait Exact {
    fn put<const D: usize>(&mut self, at: usize, v: &[f64; D]);
}

impl Exact for () {
    #[inline(always)]
    fn put<const D: usize>(&mut self, _: usize, _: &[f64; D]) {}
}

impl Exact for &mut [f64] {
    #[inline(always)]
    fn put<const D: usize>(&mut self, at: usize, v: &[f64; D]) {
        let slot: &mut [f64; D] = (&mut self[at * D..(at + 1) * D])
            .try_into()
            .expect("D values");
        *slot = *v;
    }
}

/// [`bake_values`], each value also handed to `exact` (by frame rate); returns the samples
/// written.
#[inline(always)]
fn bake_into(
    curve: &Curve<'_>,
    rule: Rule,
    stored: &[f64],
    times: &[f32],
    out: &mut [f32],
    exact: impl Exact,
) -> usize {
    assert_eq!(
        out.len(),
        times.len() * curve.dim(),
        "one value per sample and component"
    );
    let dim = curve.dim();
    if (1..=4).contains(&dim) {
        let bases = bases_for(rule);
        let target = Fill::new(curve, rule, &bases, stored, times);
        crate::lanes::widest(
            #[inline(always)]
            || match dim {
                1 => target.by_shape::<1>(out, exact),
                2 => target.by_shape::<2>(out, exact),
                3 => target.by_shape::<3>(out, exact),
                _ => target.by_shape::<4>(out, exact),
            },
        )
    } else {
        // Weights of many morph targets: one target at a time would need the keys
        // regrouped, so go component-generic (the curve's evaluator, one sample at a time).
        let mut scratch = vec![0.0; dim];
        let mut writer = DynamicWriter {
            curve,
            stored,
            out,
            at: 0,
            scratch: &mut scratch,
        };
        walk_samples(curve.keys.times, rule, times, &mut writer);
        writer.at / dim
    }
}

/// Under ΔU, the basis at each interior parameter (the same on every segment); none by
/// frame rate.
fn bases_for(rule: Rule) -> Vec<Basis> {
    match rule {
        Rule::Du(du) => du_bases(du),
        Rule::Fps(_) | Rule::FpsAndKeys(_) => Vec::new(),
    }
}

/// Sample `at` of `out` (`D` floats a sample): `v` rounded to f32.
#[inline(always)]
fn put<const D: usize>(out: &mut [f32], at: usize, v: [f64; D]) {
    write_f32(&mut out[at * D..(at + 1) * D], v);
}

/// `v` rounded to f32 into `slot`, `D` floats long.
#[inline(always)]
fn write_f32<const D: usize>(slot: &mut [f32], v: [f64; D]) {
    for (o, x) in slot.iter_mut().zip(v) {
        *o = x as f32;
    }
}

/// What every kernel fills: the samples of `rule` at `times` on `curve`, with the keys
/// copied from `stored`; `bases` are [`du_bases`] under ΔU (empty by frame rate).
struct Fill<'a> {
    curve: &'a Curve<'a>,
    rule: Rule,
    bases: &'a [Basis],
    stored: &'a [f64],
    times: &'a [f32],
}

impl<'a> Fill<'a> {
    fn new(
        curve: &'a Curve<'a>,
        rule: Rule,
        bases: &'a [Basis],
        stored: &'a [f64],
        times: &'a [f32],
    ) -> Self {
        Fill {
            curve,
            rule,
            bases,
            stored,
            times,
        }
    }

    /// Fills `out` by the kernel of the curve's shape and space.
    #[inline(always)]
    fn by_shape<const D: usize>(&self, out: &mut [f32], exact: impl Exact) -> usize {
        let (curve, bases) = (self.curve, self.bases);
        let values = curve.keys.values;
        match (&curve.shape, curve.keys.space) {
            (Shape::Linear, Space::Vector) => {
                let weights = BlockWeights::new(bases, |b| [1.0 - b.u, b.u]);
                self.fill::<D, _>(&mut LinearVector { values, weights }, out, exact)
            }
            (Shape::Hermite { outgoing, incoming }, Space::Vector) => {
                let weights = BlockWeights::new(bases, Basis::weights);
                let mut kernel = HermiteVector {
                    values,
                    outgoing,
                    incoming,
                    weights,
                };
                self.fill::<D, _>(&mut kernel, out, exact)
            }
            (Shape::Linear, Space::Quaternion) => {
                let mut kernel = Slerp {
                    curve,
                    signs: StoredSigns::new(curve, self.stored),
                    du: match self.rule {
                        Rule::Du(du) => du,
                        Rule::Fps(_) | Rule::FpsAndKeys(_) => 0.0,
                    },
                };
                self.fill::<D, _>(&mut kernel, out, exact)
            }
            _ => {
                let signs = StoredSigns::new(curve, self.stored);
                self.fill::<D, _>(&mut ThroughCurve { curve, signs }, out, exact)
            }
        }
    }

    /// Fills `out` by `kernel` (and `exact`, by frame rate); returns the samples written.
    #[inline(always)]
    fn fill<const D: usize, K: Kernel<D>>(
        &self,
        kernel: &mut K,
        out: &mut [f32],
        exact: impl Exact,
    ) -> usize {
        match self.rule {
            // (No exact values under ΔU: `bake_values_exact` does not ask.)
            Rule::Du(_) => self.fill_by_du(kernel, out),
            Rule::Fps(_) | Rule::FpsAndKeys(_) => self.fill_by_frame_rate(kernel, out, exact),
        }
    }

    /// [`Fill::fill`] under ΔU: block after block of segments, with their end keys.
    #[inline(always)]
    fn fill_by_du<const D: usize, K: Kernel<D>>(&self, kernel: &mut K, out: &mut [f32]) -> usize {
        let Fill {
            curve,
            bases,
            stored,
            times,
            ..
        } = *self;
        let key_times = curve.keys.times;
        let nb = bases.len();
        let segments = key_times.len() - 1;
        put::<D>(out, 0, element::<D>(stored, 0));
        if times.len() == 1 + segments * (nb + 1) {
            // No segment lost a sample to colliding f32 times (each has at most
            // nb + 1): one block and its end key after another, nothing to check.
            let mut at = 1;
            let mut first = 0;
            if K::BLOCKS_IN_LANES {
                let stride = (nb + 1) * D;
                while first + LANES <= segments {
                    kernel.blocks(first, bases, &mut out[at * D..], stride);
                    for i in 0..LANES {
                        let key = element::<D>(stored, first + i + 1);
                        put::<D>(out, at + i * (nb + 1) + nb, key);
                    }
                    at += LANES * (nb + 1);
                    first += LANES;
                }
            }
            for seg in first..segments {
                kernel.block(seg, bases, &mut out[at * D..]);
                at += nb;
                put::<D>(out, at, element::<D>(stored, seg + 1));
                at += 1;
            }
            return at;
        }
        let mut at = 1;
        for seg in 0..segments {
            let next_key = key_times[seg + 1] as f32;
            if times.get(at + nb) == Some(&next_key) {
                // Every interior sample was kept: one block.
                kernel.block(seg, bases, &mut out[at * D..]);
                at += nb;
            } else {
                // Some f32 times collided: the samples the rule kept, one by one.
                let (t0, h) = (key_times[seg], key_times[seg + 1] - key_times[seg]);
                du_interior(bases, t0, h, next_key, times[at - 1], |b, _| {
                    put::<D>(out, at, kernel.eval(seg, b));
                    at += 1;
                });
            }
            put::<D>(out, at, element::<D>(stored, seg + 1));
            at += 1;
        }
        at
    }

    /// [`Fill::fill`] by frame rate: the walk over the samples, evaluated one by one.
    #[inline(always)]
    fn fill_by_frame_rate<const D: usize, K: Kernel<D>>(
        &self,
        kernel: &mut K,
        out: &mut [f32],
        exact: impl Exact,
    ) -> usize {
        let Fill {
            curve,
            rule,
            stored,
            times,
            ..
        } = *self;
        let (key_times, key_values) = (curve.keys.times, curve.keys.values);
        let mut writer = FrameWriter {
            kernel,
            stored,
            keys: key_values,
            key_times,
            out,
            exact,
            at: 0,
        };
        walk_samples(key_times, rule, times, &mut writer);
        writer.at
    }
}

/// The frame-rate bake's writer: each sample the walk visits, by `kernel`, into `out` (and
/// `exact`).
struct FrameWriter<'o, 'k, K, X, const D: usize> {
    kernel: &'k mut K,
    stored: &'o [f64],
    /// The curve's keys and their times, for the exact values at keys.
    keys: &'o [f64],
    key_times: &'o [f64],
    out: &'o mut [f32],
    exact: X,
    at: usize,
}

impl<K: Kernel<D>, X: Exact, const D: usize> Visit for FrameWriter<'_, '_, K, X, D> {
    #[inline(always)]
    fn key(&mut self, k: usize, t32: f32) {
        put::<D>(self.out, self.at, element::<D>(self.stored, k));
        // The last key's time may round down to the f32 the sample is
        // stored at: the curve there is just short of the key.
        let t = t32 as f64;
        let on_curve = if k > 0 && t < self.key_times[k] {
            let (start, end) = (self.key_times[k - 1], self.key_times[k]);
            let u = ((t - start) / (end - start)).clamp(0.0, 1.0);
            self.kernel.eval(k - 1, &Basis::at(u))
        } else {
            element::<D>(self.keys, k)
        };
        self.exact.put(self.at, &on_curve);
        self.at += 1;
    }
    #[inline(always)]
    fn inner(&mut self, seg: usize, b: &Basis, _: f32) {
        let v = self.kernel.eval(seg, b);
        put::<D>(self.out, self.at, v);
        self.exact.put(self.at, &v);
        self.at += 1;
    }
}

/// Any number of components, one sample at a time through the curve.
struct DynamicWriter<'o> {
    curve: &'o Curve<'o>,
    stored: &'o [f64],
    out: &'o mut [f32],
    /// The next float of `out` to write (samples times components).
    at: usize,
    scratch: &'o mut [f64],
}

impl Visit for DynamicWriter<'_> {
    fn key(&mut self, k: usize, _: f32) {
        let d = self.scratch.len();
        for c in 0..d {
            self.out[self.at + c] = self.stored[k * d + c] as f32;
        }
        self.at += d;
    }

    fn inner(&mut self, seg: usize, b: &Basis, _: f32) {
        self.curve.eval_basis(seg, b, self.scratch);
        for (o, v) in self.out[self.at..].iter_mut().zip(self.scratch.iter()) {
            *o = *v as f32;
        }
        self.at += self.scratch.len();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::rule::walk;
    use crate::bake::sample_times;
    use crate::curve::{fraction, Keys};

    /// Unit quaternions about varied axes, apart by angles from nothing to past π/2
    /// (one pair opposite in sign: the shorter arc).
    fn rotations() -> (Vec<f64>, Vec<f64>) {
        let halves = [0.0, 0.2, 0.2 + 1e-7, 0.21, 0.5, 1.3, 2.9, 3.0, 0.4];
        let mut values = Vec::new();
        for (k, &h) in halves.iter().enumerate() {
            let axis = [(k as f64).sin(), (0.7 * k as f64).cos(), 1.0];
            let l = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            let (s, c) = f64::sin_cos(h);
            let q = [s * axis[0] / l, s * axis[1] / l, s * axis[2] / l, c];
            let sign = if k == 5 { -1.0 } else { 1.0 };
            values.extend(q.iter().map(|x| sign * (*x as f32) as f64));
        }
        let times = (0..halves.len()).map(|k| 0.4 * k as f64 + 0.01 * (k * k) as f64);
        (times.collect(), values)
    }

    /// Everything the rule samples over keys at `times`, by the walk (not the blocks):
    /// `key(k, t)` at each key, `inner(seg, b)` at each inner sample, in order.
    fn collected(
        times: &[f64],
        rule: Rule,
        key: impl FnMut(usize, f32) -> Vec<f64>,
        inner: impl FnMut(usize, &Basis) -> Vec<f64>,
    ) -> Vec<f64> {
        struct Collect<K, I> {
            key: K,
            inner: I,
            out: Vec<f64>,
        }
        impl<K, I> Visit for Collect<K, I>
        where
            K: FnMut(usize, f32) -> Vec<f64>,
            I: FnMut(usize, &Basis) -> Vec<f64>,
        {
            fn key(&mut self, k: usize, t: f32) {
                let v = (self.key)(k, t);
                self.out.extend(v);
            }
            fn inner(&mut self, seg: usize, b: &Basis, _: f32) {
                let v = (self.inner)(seg, b);
                self.out.extend(v);
            }
        }
        let mut collect = Collect {
            key,
            inner,
            out: Vec::new(),
        };
        walk(times, rule, &mut collect);
        collect.out
    }

    /// Everything the rule samples, by the walk: keys from `stored`, interior samples by
    /// the curve's own f64 evaluator.
    fn walked(curve: &Curve<'_>, rule: Rule, stored: &[f64]) -> Vec<f64> {
        let d = curve.dim();
        collected(
            curve.keys.times,
            rule,
            |k, _| stored[k * d..(k + 1) * d].to_vec(),
            |seg, b| {
                let mut v = vec![0.0; d];
                curve.eval_basis(seg, b, &mut v);
                v
            },
        )
    }

    #[test]
    fn vector_blocks_match_the_curve_sample_by_sample() {
        let mut rng = crate::rng::SplitMix64::new(11);
        // Uneven times; in the second series two keys closer than f32 tells apart at t ≈
        // 1000 (the rule drops samples there, so that segment takes the one-by-one path
        // between blocks).
        for close in [None, Some(17)] {
            let mut times = vec![1000.0];
            for k in 1..40 {
                let gap = if Some(k) == close {
                    1e-9
                } else {
                    0.01 + 0.05 * rng.next_f64()
                };
                times.push(times[k - 1] + gap);
            }
            blocks_match_the_curve(&times, &mut rng);
        }
    }

    fn blocks_match_the_curve(times: &[f64], rng: &mut crate::rng::SplitMix64) {
        let n = times.len();
        for dim in 1..=4 {
            let values: Vec<f64> = (0..n * dim)
                .map(|_| (10.0 * (rng.next_f64() - 0.5)) as f32 as f64)
                .collect();
            let tangents: Vec<Vec<f64>> = (0..2)
                .map(|_| (0..(n - 1) * dim).map(|_| rng.next_f64() - 0.5).collect())
                .collect();
            let keys = Keys::new(times, &values, dim);
            let shapes = [
                Shape::Linear,
                Shape::Hermite {
                    outgoing: tangents[0].clone(),
                    incoming: tangents[1].clone(),
                },
            ];
            for shape in shapes {
                let curve = Curve::new(keys, shape);
                for du in [1.0, 0.5, 0.3, 0.1, 0.01] {
                    let rule = Rule::Du(du);
                    let times32 = sample_times(times, rule);
                    let mut out = vec![f32::NAN; times32.len() * dim];
                    bake_values(&curve, rule, &values, &times32, &mut out);
                    let want = walked(&curve, rule, &values);
                    assert_eq!(want.len(), out.len(), "dim {dim}, ΔU {du}");
                    for (k, (got, want)) in out.iter().zip(&want).enumerate() {
                        // f32 sums of four products of terms up to 5 and weights up to
                        // 1.2: a few f32 ulps of 6.
                        assert!(
                            (*got as f64 - want).abs() <= 4e-6,
                            "dim {dim}, ΔU {du}, float {k}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_wide_build_writes_the_same_bits() {
        // `bake_values` runs the AVX2 build where the CPU has it; `by_shape` called here is
        // the baseline build. Same operations in the same order: the same floats.
        let (times, quaternions) = rotations();
        let values: Vec<f64> = (0..times.len() * 3)
            .map(|k| (k as f64 * 0.37).sin())
            .collect();
        let tangents = vec![0.25; (times.len() - 1) * 3];
        let vectors = Keys::new(&times, &values, 3);
        let rotation_keys = Keys::rotations(&times, &quaternions);
        let curves = [
            (Curve::new(vectors, Shape::Linear), &values),
            (
                Curve::new(
                    vectors,
                    Shape::Hermite {
                        outgoing: tangents.clone(),
                        incoming: tangents.clone(),
                    },
                ),
                &values,
            ),
            (Curve::new(rotation_keys, Shape::Linear), &quaternions),
        ];
        for (curve, stored) in &curves {
            for rule in [Rule::Du(0.1), Rule::Du(0.03), Rule::Fps(30.0)] {
                let times32 = sample_times(&times, rule);
                let mut wide = vec![0.0f32; times32.len() * curve.dim()];
                let mut baseline = wide.clone();
                bake_values(curve, rule, stored, &times32, &mut wide);
                let bases = bases_for(rule);
                let target = Fill::new(curve, rule, &bases, stored, &times32);
                let written = match curve.dim() {
                    3 => target.by_shape::<3>(&mut baseline, ()),
                    _ => target.by_shape::<4>(&mut baseline, ()),
                };
                assert_eq!(written, times32.len());
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&wide),
                    bits(&baseline),
                    "{rule:?}, dim {}",
                    curve.dim()
                );
            }
        }
    }

    #[test]
    fn frame_rate_slerp_in_lanes_writes_what_one_by_one_writes() {
        let (times, unit) = rotations();
        // Keys stored unit to f32 (every lane by the series); 0.1 % long (every lane by the
        // root); every other key 1.5e-6 long, so that lanes of one batch differ in which
        // they take. The arcs run from the lerp limit through short to past π/2.
        let stretches: [&dyn Fn(usize) -> f64; 3] = [&|_| 1.0, &|_| 1.001, &|k| {
            if k % 8 < 4 {
                1.0
            } else {
                1.0 + 1.5e-6
            }
        }];
        for stretch in stretches {
            let values: Vec<f64> = unit
                .iter()
                .enumerate()
                .map(|(k, x)| x * stretch(k))
                .collect();
            let keys = Keys::rotations(&times, &values);
            let curve = Curve::new(keys, Shape::Linear);
            for fps in [1.0, 7.0, 30.0, 119.0] {
                let rule = Rule::Fps(fps);
                let times32 = sample_times(&times, rule);
                let mut out = vec![f32::NAN; times32.len() * 4];
                let mut exact = vec![f64::NAN; out.len()];
                assert!(bake_values_exact(
                    &curve, rule, &values, &times32, &mut out, &mut exact
                ));
                // One by one: each inner sample the curve's own slerp at its parameter,
                // turned to the stored key's hemisphere, as `Kernel::eval` gives it.
                let turned = |seg: usize, u: f64| {
                    let sign = stored_sign::<4>(&curve, &values, seg);
                    curve.slerp_segment::<4>(seg, u).map(|x| x * sign).to_vec()
                };
                let one_by_one = collected(
                    &times,
                    rule,
                    |k, t32| {
                        if k > 0 && (t32 as f64) < times[k] {
                            turned(k - 1, fraction(t32 as f64, times[k - 1], times[k]))
                        } else {
                            element::<4>(&values, k).to_vec()
                        }
                    },
                    |seg, b| turned(seg, b.u),
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&exact), bits(&one_by_one), "{fps} fps");
                // What is written: the stored keys, and between them the values rounded.
                let mut written: Vec<f32> = one_by_one.iter().map(|&x| x as f32).collect();
                let mut k = 0;
                for (j, &t) in times32.iter().enumerate() {
                    while k < times.len() && (times[k] as f32) < t {
                        k += 1;
                    }
                    if k < times.len() && t == times[k] as f32 {
                        for c in 0..4 {
                            written[4 * j + c] = values[4 * k + c] as f32;
                        }
                        k += 1;
                    }
                }
                let bits32 = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits32(&out), bits32(&written), "{fps} fps");
            }
        }
    }

    #[test]
    fn du_slerp_in_lanes_writes_what_one_by_one_writes() {
        // Segments of every kind, at random, so that groups of four mix them: most turn a
        // few degrees between unit keys (the lanes); the others take the lanes' fallback
        // for their whole group: a repeated key (the lerp limit), a key 0.1 % long (not
        // unit to f32), a turn of 1.5 rad (past the sine's first tier, under ΔU 0.1 and
        // above). Some keys are stored on the far hemisphere (the segment's sign).
        let mut rng = crate::rng::SplitMix64::new(11);
        let keys = 4_004;
        let times: Vec<f64> = (0..keys)
            .map(|k| k as f64 / 30.0 + 0.01 * rng.next_f64())
            .collect();
        let (mut aligned, mut stored) = (Vec::new(), Vec::new());
        let mut half = 0.0;
        for k in 0..keys {
            let kind = rng.next_u64() % 24;
            half += match kind {
                0 => 0.0,
                1 => 0.75,
                _ => 0.005 + 0.03 * rng.next_f64(),
            };
            let stretch = if kind == 2 { 1.001 } else { 1.0 };
            let axis = [(0.01 * k as f64).sin(), (0.007 * k as f64).cos(), 1.0];
            let l = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            let (s, c) = f64::sin_cos(half);
            let q = [s * axis[0] / l, s * axis[1] / l, s * axis[2] / l, c];
            let q = q.map(|x| (x * stretch) as f32 as f64);
            let far = if kind == 3 { -1.0 } else { 1.0 };
            aligned.extend(q);
            stored.extend(q.map(|x| far * x));
        }
        for (du, segments) in [(0.5, 4_003), (0.1, 4_003), (0.03, 1_003), (0.001, 43)] {
            let times = &times[..=segments];
            let curve = Curve::new(Keys::rotations(times, &aligned), Shape::Linear);
            let rule = Rule::Du(du);
            let times32 = sample_times(times, rule);
            let bases = du_bases(du);
            let nb = bases.len();
            assert_eq!(times32.len(), 1 + segments * (nb + 1), "every block whole");
            let mut in_lanes = vec![f32::NAN; times32.len() * 4];
            bake_values(&curve, rule, &stored, &times32, &mut in_lanes);
            let mut kernel = Slerp {
                curve: &curve,
                signs: StoredSigns::new(&curve, &stored),
                du,
            };
            let mut one_by_one = vec![f32::NAN; in_lanes.len()];
            put::<4>(&mut one_by_one, 0, element::<4>(&stored, 0));
            for seg in 0..segments {
                let at = 1 + seg * (nb + 1);
                Kernel::<4>::block(&mut kernel, seg, &bases, &mut one_by_one[at * 4..]);
                put::<4>(&mut one_by_one, at + nb, element::<4>(&stored, seg + 1));
            }
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&in_lanes), bits(&one_by_one), "ΔU {du}");
        }
    }

    #[test]
    fn slerp_blocks_match_slerp_sample_by_sample() {
        let (times, unit) = rotations();
        // Keys stored unit to f32 (the blocks' series path), and keys 0.1 % long (the
        // general path, which normalizes by a root).
        for stretch in [1.0, 1.001] {
            let values: Vec<f64> = unit.iter().map(|x| x * stretch).collect();
            slerp_blocks_match(&times, &values);
        }
    }

    fn slerp_blocks_match(times: &[f64], values: &[f64]) {
        let keys = Keys::rotations(times, values);
        let curve = Curve::new(keys, Shape::Linear);
        for du in [0.5, 0.1, 0.03, 0.001] {
            let rule = Rule::Du(du);
            let sample_times = sample_times(times, rule);
            let mut out = vec![0.0; sample_times.len() * 4];
            bake_values(&curve, rule, values, &sample_times, &mut out);
            // Independently: the curve's own slerp at each sample's parameter.
            let mut expected: Vec<[f64; 4]> = vec![element::<4>(values, 0)];
            for seg in 0..times.len() - 1 {
                for (j, _) in du_bases(du).iter().enumerate() {
                    let u = (j + 1) as f64 * du;
                    let sign = stored_sign::<4>(&curve, values, seg);
                    expected.push(curve.slerp_segment::<4>(seg, u).map(|x| x * sign));
                }
                expected.push(element::<4>(values, seg + 1));
            }
            assert_eq!(expected.len(), sample_times.len(), "ΔU {du}");
            // The recurrence is the same slerp to f64 rounding: each float is the f64 value
            // rounded to nearest, unless that value lies within 1e-12 of halfway between
            // two floats.
            for (k, want) in expected.iter().enumerate() {
                for c in 0..4 {
                    let (got, want) = (out[4 * k + c], want[c]);
                    let half_ulp = 0.5 * ((want as f32).abs().next_up() - (want as f32).abs());
                    assert!(
                        (got as f64 - want).abs() <= half_ulp as f64 + 1e-12,
                        "ΔU {du}, sample {k}: {got} vs {want}"
                    );
                }
            }
        }
    }
}
