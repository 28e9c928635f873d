//! Baking: where samples go (the [`rule`]: `--du` or `--fps`)
//! and the curve's values there, as `f32`, into the output's buffer.
//!
//! The plain rule is [`rule::walk`]; [`fast`] holds the tuned variants that fill the output
//! (sample times in blocks, the kernels), each tested equal to it, and this file is the one
//! place that chooses them.

mod fast;
pub(crate) mod rule;
mod samples;

pub use fast::kernel::{bake_values, bake_values_exact, bakes_exact};
pub(crate) use fast::times::walk_samples;
pub use rule::steps_per_segment;
pub use rule::Rule;
pub(crate) use rule::{frame_times, planned_samples, MAX_SAMPLES, MAX_TOTAL_SAMPLES};
pub use samples::{SampleView, Samples};

use crate::curve::{Curve, Keys};
use fast::times::du_times;
use rule::{du_bases, fps_times};

/// Samples a glTF curve by `rule`. `stored` holds the key values as the file stores them
/// (the curve's keys may be hemisphere-aligned quaternions); keys are copied from it, not
/// evaluated, so every key kept comes out bit for bit. Times are rounded to `f32`; a sample
/// whose rounded time would not lie strictly between its neighbours (keys closer than f32
/// resolves at that step) is left out, since glTF key times must increase.
pub fn bake(curve: &Curve<'_>, rule: Rule, stored: &[f64]) -> Samples {
    let times = sample_times(curve.keys.times, rule);
    let mut values = vec![0.0; times.len() * curve.dim()];
    crate::bake::bake_values(curve, rule, stored, &times, &mut values);
    Samples {
        times,
        values,
        dim: curve.dim(),
    }
}

/// The times [`bake`] samples at, computed without evaluating anything: the output's size
/// is known before a single value is written.
pub fn sample_times(key_times: &[f64], rule: Rule) -> Vec<f32> {
    let planned = planned_samples(
        rule,
        key_times.len(),
        key_times[0],
        key_times[key_times.len() - 1],
    );
    let mut times = Vec::with_capacity(planned.min(MAX_SAMPLES) as usize);
    sample_times_into(key_times, rule, &mut times);
    times
}

/// [`sample_times`] into a buffer the caller keeps (cleared first).
pub fn sample_times_into(key_times: &[f64], rule: Rule, out: &mut Vec<f32>) {
    out.clear();
    let du = match rule {
        Rule::Du(du) => du,
        Rule::Fps(fps) => return fps_times(key_times[0], key_times[key_times.len() - 1], fps, out),
        Rule::FpsAndKeys(fps) => {
            rule::grid_and_keys(key_times, fps, |t| out.push(t));
            out.push(key_times[key_times.len() - 1] as f32);
            return;
        }
    };
    let bases = du_bases(du);
    crate::lanes::widest(
        #[inline(always)]
        || du_times(key_times, &bases, out),
    )
}

/// Bakes a STEP channel to LINEAR without smearing its jumps: each key is held until the
/// f32 time just before the next key, where the value jumps (two keys one f32 step apart,
/// the second at the original key's own time, so every key is kept and the value at a key
/// time is still that key's). A hold key is left out where the value does not change.
pub(crate) fn bake_step(keys: &Keys<'_>) -> Samples {
    let n = keys.len();
    let mut out = Samples::with_capacity(2 * n, keys.dim);
    for k in 0..n {
        let t = keys.times[k] as f32;
        if k > 0 {
            let hold = t.next_down();
            if hold > out.last_time() && keys.value(k) != keys.value(k - 1) {
                out.push(hold, keys.value(k - 1));
            }
        }
        out.push(t, keys.value(k));
    }
    out
}

/// Samples a point series at step ΔU in full precision, calling `emit` for each sample in
/// order (the paper's setting: keys at u = 0, 1, 2, ...).
#[cfg(feature = "lab")]
pub(crate) fn for_each_series_sample(curve: &Curve<'_>, du: f64, mut emit: impl FnMut(&[f64])) {
    let keys = curve.keys;
    let bases = du_bases(du);
    let mut scratch = vec![0.0; keys.dim];
    emit(keys.value(0));
    for seg in 0..curve.segments() {
        for b in &bases {
            curve.eval_basis(seg, b, &mut scratch);
            emit(&scratch);
        }
        emit(keys.value(seg + 1));
    }
}
