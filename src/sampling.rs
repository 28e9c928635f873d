//! Stage 4: sampling a curve at a step ΔU (docs/paper-notes.md, "Sampling at a step ΔU").
//!
//! Each segment is sampled at u = k·ΔU for k = 1, 2, ... while k·ΔU < 1 - 1e-9, then at
//! u = 1 exactly; the first sample of the series is key 0. So a series of n keys gives
//! `1 + (n - 1)·steps` samples with `steps` = [`steps_per_segment`], and every key is a
//! sample, unchanged.

use crate::curve::{Basis, Curve, Keys, Space};

/// Tolerance of the rule "while k·ΔU < 1 - 1e-9".
const END_TOLERANCE: f64 = 1e-9;

/// The interior parameters u = k·ΔU (k >= 1) of every segment; u = 1 is not included.
pub fn interior_parameters(du: f64) -> Vec<f64> {
    assert!(du > 0.0 && du <= 1.0, "ΔU must be in (0, 1]");
    (1..)
        .map(|k| k as f64 * du)
        .take_while(|&u| u < 1.0 - END_TOLERANCE)
        .collect()
}

/// The most samples one channel (or point series) may produce: 100 million, 400 MB of f32
/// per component. More is refused before anything is allocated.
pub const MAX_SAMPLES: u64 = 100_000_000;
/// The most samples one run may produce over all its channels (so that a small file with
/// many channels over a huge time span cannot ask for unbounded memory either).
pub const MAX_TOTAL_SAMPLES: u64 = 200_000_000;

/// How many samples `rule` gives for keys spanning `first..=last` with `keys` keys, computed
/// without sampling (an upper bound for `--fps`, exact for `--du` unless keys are closer
/// than f32 resolves).
pub fn planned_samples(rule: Rule, keys: usize, first: f64, last: f64) -> u64 {
    match rule {
        Rule::Du(du) => {
            let steps = (1.0 / du).ceil().min(u64::MAX as f64) as u64;
            1u64.saturating_add((keys.saturating_sub(1) as u64).saturating_mul(steps))
        }
        Rule::Fps(fps) => {
            let frames = ((last - first) * fps).ceil();
            if frames.is_finite() && frames < u64::MAX as f64 {
                (frames as u64).saturating_add(2)
            } else {
                u64::MAX
            }
        }
    }
}

/// Samples per segment, u = 1 included: ΔU = 0.1 gives 10, ΔU = 0.3 gives 4.
pub fn steps_per_segment(du: f64) -> usize {
    interior_parameters(du).len() + 1
}

/// Where to sample a glTF channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Step ΔU in (0, 1] of every segment's local parameter; every key is kept.
    Du(f64),
    /// Uniform times t_0 + k/F from the first key to the last, which is always included
    /// (keys in between are not kept unless they fall on the grid).
    Fps(f64),
}

/// Samples of one glTF channel, as they are written: `f32` times and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub times: Vec<f32>,
    pub values: Vec<f32>,
    pub dim: usize,
}

impl Samples {
    fn with_capacity(count: usize, dim: usize) -> Self {
        Samples {
            times: Vec::with_capacity(count),
            values: Vec::with_capacity(count * dim),
            dim,
        }
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    pub fn value(&self, k: usize) -> &[f32] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }

    fn last_time(&self) -> f32 {
        *self.times.last().unwrap_or(&f32::NEG_INFINITY)
    }

    /// Appends a sample, times `sign` (±1: a quaternion's hemisphere).
    fn push(&mut self, t: f32, value: &[f64], sign: f64) {
        self.times.push(t);
        self.values.extend(value.iter().map(|&v| (sign * v) as f32));
    }
}

/// The sign that takes the curve's (hemisphere-aligned) key `k` to the stored one: interior
/// samples of segment k are written in the stored key's hemisphere, so the output reads like
/// the input. Always 1 for vectors.
fn stored_sign(curve: &Curve<'_>, stored: &[f64], k: usize) -> f64 {
    if curve.keys.space != Space::Quaternion {
        return 1.0;
    }
    let dim = curve.dim();
    let d: f64 = curve
        .keys
        .value(k)
        .iter()
        .zip(&stored[k * dim..(k + 1) * dim])
        .map(|(a, b)| a * b)
        .sum();
    if d < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Samples a glTF curve by `rule`. `stored` holds the key values as the file stores them
/// (the curve's keys may be hemisphere-aligned quaternions); keys are copied from it, not
/// evaluated, so every key kept comes out bit for bit. Times are rounded to `f32`; a sample
/// whose rounded time would not lie strictly between its neighbours (keys closer than f32
/// resolves at that step) is left out, since glTF key times must increase.
pub fn bake(curve: &Curve<'_>, rule: Rule, stored: &[f64]) -> Samples {
    let keys = curve.keys;
    let dim = keys.dim;
    let n = keys.len();
    let mut scratch = vec![0.0; dim];
    let key = |k: usize| &stored[k * dim..(k + 1) * dim];
    match rule {
        Rule::Du(du) => {
            let us = interior_parameters(du);
            let bases: Vec<Basis> = us.iter().map(|&u| Basis::at(u)).collect();
            let mut out = Samples::with_capacity(1 + curve.segments() * (us.len() + 1), dim);
            out.push(keys.times[0] as f32, key(0), 1.0);
            for seg in 0..curve.segments() {
                let (t0, h) = (keys.times[seg], keys.h(seg));
                let next_key = keys.times[seg + 1] as f32;
                let sign = stored_sign(curve, stored, seg);
                let fast = curve.vector_segment(seg);
                for b in &bases {
                    let t = (t0 + b.u * h) as f32;
                    if t <= out.last_time() || t >= next_key {
                        continue;
                    }
                    match &fast {
                        // The hot loop: no call, no dispatch, straight into the output.
                        Some(segment) => {
                            out.times.push(t);
                            for c in 0..dim {
                                out.values.push(segment.component(b, c) as f32);
                            }
                        }
                        None => {
                            curve.eval_basis(seg, b, &mut scratch);
                            out.push(t, &scratch, sign);
                        }
                    }
                }
                out.push(next_key, key(seg + 1), 1.0);
            }
            out
        }
        Rule::Fps(fps) => {
            let (first, last) = (keys.times[0], keys.times[n - 1]);
            let frames = ((last - first) * fps).ceil().max(0.0) as usize;
            let mut out = Samples::with_capacity(frames + 2, dim);
            let mut seg = 0;
            for k in 0.. {
                let t = first + k as f64 / fps;
                // Grid points within a millionth of a frame of the end are the end.
                if t >= last - 1e-6 / fps {
                    break;
                }
                let t32 = t as f32;
                if t32 <= out.last_time() || t32 >= last as f32 {
                    continue;
                }
                while seg + 1 < curve.segments() && keys.times[seg + 1] <= t {
                    seg += 1;
                }
                let u = ((t - keys.times[seg]) / keys.h(seg)).clamp(0.0, 1.0);
                curve.eval_segment(seg, u, &mut scratch);
                let sign = stored_sign(curve, stored, seg);
                out.push(t32, &scratch, sign);
            }
            out.push(last as f32, key(n - 1), 1.0);
            out
        }
    }
}

/// Bakes a STEP channel to LINEAR without smearing its jumps: each key is held until the
/// f32 time just before the next key, where the value jumps (two keys one f32 step apart,
/// the second at the original key's own time, so every key is kept and the value at a key
/// time is still that key's). A hold key is left out where the value does not change.
pub fn bake_step(keys: &Keys<'_>) -> Samples {
    let n = keys.len();
    let mut out = Samples::with_capacity(2 * n, keys.dim);
    for k in 0..n {
        let t = keys.times[k] as f32;
        if k > 0 {
            let hold = t.next_down();
            if hold > out.last_time() && keys.value(k) != keys.value(k - 1) {
                out.push(hold, keys.value(k - 1), 1.0);
            }
        }
        out.push(t, keys.value(k), 1.0);
    }
    out
}

/// Samples a point series at step ΔU in full precision, calling `emit` for each sample in
/// order (the paper's setting: keys at u = 0, 1, 2, ...).
pub fn for_each_series_sample(curve: &Curve<'_>, du: f64, mut emit: impl FnMut(&[f64])) {
    let keys = curve.keys;
    let bases: Vec<Basis> = interior_parameters(du).into_iter().map(Basis::at).collect();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::{Keys, Shape};

    #[test]
    fn the_rule_of_notes_md() {
        assert_eq!(steps_per_segment(0.1), 10);
        assert_eq!(steps_per_segment(1.0), 1);
        assert_eq!(steps_per_segment(0.5), 2);
        assert_eq!(steps_per_segment(0.01), 100);
        let us = interior_parameters(0.3);
        assert_eq!(us.len(), 3);
        for (u, want) in us.iter().zip([0.3, 0.6, 0.9]) {
            assert!((u - want).abs() < 1e-15);
        }
        // 1/3 is not exact in binary; 3 * (1/3) must not produce a sample at u ≈ 1.
        assert_eq!(steps_per_segment(1.0 / 3.0), 3);
    }

    #[test]
    fn bake_keeps_keys_and_counts() {
        let times = [0.0, 0.5, 1.25, 2.0];
        let values = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
        let keys = Keys::new(&times, &values, 2);
        let curve = Curve::new(keys, Shape::Linear);
        for du in [1.0, 0.5, 0.3, 0.1, 0.01] {
            let s = bake(&curve, Rule::Du(du), &values);
            assert_eq!(s.len(), 1 + 3 * steps_per_segment(du));
            let steps = steps_per_segment(du);
            for k in 0..4 {
                assert_eq!(s.times[k * steps], times[k] as f32);
                assert_eq!(
                    s.value(k * steps),
                    &[values[2 * k] as f32, values[2 * k + 1] as f32]
                );
            }
            assert!(s.times.windows(2).all(|w| w[1] > w[0]));
        }
    }

    #[test]
    fn keys_closer_than_f32_resolution_still_give_increasing_times() {
        let times = [1000.0, 1000.0 + 1e-4, 1001.0];
        let values = [0.0, 1.0, 2.0];
        let keys = Keys::new(&times, &values, 1);
        let s = bake(&Curve::new(keys, Shape::Linear), Rule::Du(0.01), &values);
        assert!(s.times.windows(2).all(|w| w[1] > w[0]));
        assert!(s.times.contains(&((1000.0 + 1e-4) as f32)));
        assert!(s.len() < 1 + 2 * 100);
    }

    #[test]
    fn fps_samples_a_uniform_grid_and_ends_on_the_last_key() {
        let times = [0.0, 0.3, 1.0];
        let values = [0.0, 3.0, 10.0];
        let keys = Keys::new(&times, &values, 1);
        let curve = Curve::new(keys, Shape::Linear);
        let s = bake(&curve, Rule::Fps(30.0), &values);
        // 0, 1/30, ..., 29/30, then the last key: 31 samples.
        assert_eq!(s.len(), 31);
        assert_eq!(s.times[10], (10.0f64 / 30.0) as f32);
        assert!((s.values[10] as f64 - (3.0 + (10.0 / 30.0 - 0.3) * 10.0)).abs() < 1e-5);
        assert_eq!((s.times[30], s.values[30]), (1.0, 10.0));
        // A grid that does not land on the end still ends on the last key.
        // 7.5 fps on 1 s: 0, 2/15, ..., 14/15, then 1.
        let s = bake(&curve, Rule::Fps(7.5), &values);
        assert_eq!(s.len(), 8 + 1);
        assert_eq!(s.times[8], 1.0);
        assert!(s.times[7] < 1.0 && s.times[7] > 0.9);
    }

    #[test]
    fn step_baking_keeps_keys_and_jumps_within_one_f32_step() {
        let times = [0.0, 0.5, 1.0, 2.0];
        let values = [1.0, 4.0, 4.0, -2.0];
        let s = bake_step(&Keys::new(&times, &values, 1));
        // The hold key before 1.0 is left out: 4 -> 4 does not jump.
        assert_eq!(
            s.times,
            vec![0.0, 0.5f32.next_down(), 0.5, 1.0, 2.0f32.next_down(), 2.0]
        );
        assert_eq!(s.values, vec![1.0, 1.0, 4.0, 4.0, 4.0, -2.0]);
    }
}
