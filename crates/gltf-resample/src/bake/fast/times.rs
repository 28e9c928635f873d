//! The sample times of [`crate::bake::rule`] computed fast: ΔU segments as blocks where f32
//! resolves every sample, and a walk over times already taken. The same samples as
//! [`crate::bake::rule::walk`], which the tests check.

use crate::bake::rule::{du_interior, walk, FramePlace, Rule, Visit};
use crate::curve::Basis;

/// The smallest step between the parameters 0, `us`..., 1 of a ΔU segment.
fn smallest_gap(us: &[f64]) -> f64 {
    let mut gap: f64 = 1.0;
    let mut before = 0.0;
    for &u in us.iter().chain([&1.0]) {
        gap = gap.min(u - before);
        before = u;
    }
    gap
}

/// Two f32 ulps of `m` or more: exact times this far apart, at most `m` in magnitude,
/// still increase strictly once rounded to f32 (each moves by at most half an ulp; the
/// f64 arithmetic that gets them there is a billion times finer).
const F32_SEPARATION: f64 = 1.0 / (1u32 << 22) as f64;

/// The ΔU sample times over `key_times`, `bases` at the interior parameters, appended to
/// `out`.
#[inline(always)]
pub(crate) fn du_times(key_times: &[f64], bases: &[Basis], out: &mut Vec<f32>) {
    let us: Vec<f64> = bases.iter().map(|b| b.u).collect();
    let gap = smallest_gap(&us);
    // Written by index into spare capacity for every sample the rule can keep, then the
    // length set once: `push` and `extend` keep the length up to date at every element,
    // which keeps the compiler from vectorizing.
    let most = 1 + (key_times.len() - 1) * (us.len() + 1);
    let len = out.len();
    out.reserve(most);
    let spare = &mut out.spare_capacity_mut()[..most];
    let mut last = key_times[0] as f32;
    spare[0].write(last);
    let mut at = 1;
    for seg in 0..key_times.len() - 1 {
        let (t0, t1) = (key_times[seg], key_times[seg + 1]);
        let h = t1 - t0;
        let next_key = t1 as f32;
        // max(|t0|, |t1|), as the times increase.
        let largest = if t1 > -t0 { t1 } else { -t0 };
        if h * gap > F32_SEPARATION * largest {
            // The rounded times increase strictly between the two keys, so the rule keeps
            // them all: one block.
            for (slot, u) in spare[at..at + us.len()].iter_mut().zip(&us) {
                slot.write((t0 + u * h) as f32);
            }
            at += us.len();
        } else {
            // Keys too close for f32 to tell every sample apart: the rule, sample by sample.
            du_interior(bases, t0, h, next_key, last, |_, t| {
                spare[at].write(t);
                at += 1;
            });
        }
        spare[at].write(next_key);
        at += 1;
        last = next_key;
    }
    // SAFETY: `spare[..at]`, the `at` elements past the old length, were all written above.
    unsafe { out.set_len(len + at) };
}

/// [`walk`] over sample times already taken by the same rule over the same keys
/// ([`crate::bake::sample_times`]), as a bake is given them: the same visits in the same order, without
/// working out the frame grid again (a division and its checks a sample) when the rule is
/// a frame rate.
///
/// Inlined into its callers, so that a bake compiled with wider vector lanes
/// ([`crate::lanes::widest`]) evaluates its samples with them too.
#[inline(always)]
pub(crate) fn walk_samples(key_times: &[f64], rule: Rule, samples: &[f32], visit: &mut impl Visit) {
    if rule.frame_rate().is_none() {
        return walk(key_times, rule, visit);
    }
    // The last sample is the last key; every one before it is one `walk` took off the grid.
    let Some((&end32, grid)) = samples.split_last() else {
        return;
    };
    let mut place = FramePlace::new(key_times);
    for &t32 in grid {
        place.visit(t32, visit);
    }
    visit.key(key_times.len() - 1, end32);
}
