//! Stage 4: sampling a curve at a step ΔU (docs/paper-notes.md, "Sampling at a step ΔU").
//!
//! Each segment is sampled at u = k·ΔU for k = 1, 2, ... while k·ΔU < 1 - 1e-9, then at
//! u = 1 exactly; the first sample of the series is key 0. So a series of n keys gives
//! `1 + (n - 1)·steps` samples with `steps` = [`steps_per_segment`], and every key is a
//! sample, unchanged.

use crate::curve::Curve;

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

/// Samples per segment, u = 1 included: ΔU = 0.1 gives 10, ΔU = 0.3 gives 4.
pub fn steps_per_segment(du: f64) -> usize {
    interior_parameters(du).len() + 1
}

/// Samples of one glTF channel, as they are written: `f32` times and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub times: Vec<f32>,
    pub values: Vec<f32>,
    pub dim: usize,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    pub fn value(&self, k: usize) -> &[f32] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }
}

/// Samples a glTF curve at step ΔU. Key values are copied, not evaluated, so every key
/// comes out bit for bit. Times are t_i + u·h_i rounded to `f32`; a sample whose rounded time
/// would not lie strictly between its neighbours (keys closer than f32 can resolve at that
/// step) is left out, since glTF key times must increase.
pub fn bake(curve: &Curve<'_>, du: f64) -> Samples {
    let keys = curve.keys;
    let dim = keys.dim;
    let us = interior_parameters(du);
    let capacity = 1 + curve.segments() * (us.len() + 1);
    let mut times = Vec::with_capacity(capacity);
    let mut values = Vec::with_capacity(capacity * dim);
    let mut scratch = vec![0.0; dim];
    let push_key = |k: usize, times: &mut Vec<f32>, values: &mut Vec<f32>| {
        times.push(keys.times[k] as f32);
        values.extend(keys.value(k).iter().map(|&v| v as f32));
    };
    push_key(0, &mut times, &mut values);
    for seg in 0..curve.segments() {
        let (t0, h) = (keys.times[seg], keys.h(seg));
        let next_key = keys.times[seg + 1] as f32;
        for &u in &us {
            let t = (t0 + u * h) as f32;
            if t <= *times.last().unwrap_or(&f32::NEG_INFINITY) || t >= next_key {
                continue;
            }
            curve.eval_segment(seg, u, &mut scratch);
            times.push(t);
            values.extend(scratch.iter().map(|&v| v as f32));
        }
        push_key(seg + 1, &mut times, &mut values);
    }
    Samples { times, values, dim }
}

/// Samples a point series at step ΔU in full precision, calling `emit` for each sample in
/// order (the paper's setting: keys at u = 0, 1, 2, ...).
pub fn for_each_series_sample(curve: &Curve<'_>, du: f64, mut emit: impl FnMut(&[f64])) {
    let keys = curve.keys;
    let us = interior_parameters(du);
    let mut scratch = vec![0.0; keys.dim];
    emit(keys.value(0));
    for seg in 0..curve.segments() {
        for &u in &us {
            curve.eval_segment(seg, u, &mut scratch);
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
        let keys = Keys {
            times: &times,
            values: &values,
            dim: 2,
        };
        let curve = Curve::new(keys, Shape::Linear);
        for du in [1.0, 0.5, 0.3, 0.1, 0.01] {
            let s = bake(&curve, du);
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
        let keys = Keys {
            times: &times,
            values: &values,
            dim: 1,
        };
        let s = bake(&Curve::new(keys, Shape::Linear), 0.01);
        assert!(s.times.windows(2).all(|w| w[1] > w[0]));
        assert!(s.times.contains(&((1000.0 + 1e-4) as f32)));
        assert!(s.len() < 1 + 2 * 100);
    }
}
