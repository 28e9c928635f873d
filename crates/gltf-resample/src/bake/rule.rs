//! The sampling rule: sampling a curve at a step ΔU (docs/paper-notes.md, "Sampling at a step ΔU").
//!
//! Each segment is sampled at u = k·ΔU for k = 1, 2, ... while k·ΔU < 1 - 1e-9, then at
//! u = 1 exactly; the first sample of the series is key 0. So a series of n keys gives
//! `1 + (n - 1)·steps` samples with `steps` = [`steps_per_segment`], and every key is a
//! sample, unchanged.

use crate::curve::Basis;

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
pub(crate) const MAX_SAMPLES: u64 = 100_000_000;
/// The most samples one run may produce over all its channels (so that a small file with
/// many channels over a huge time span cannot ask for unbounded memory either).
pub(crate) const MAX_TOTAL_SAMPLES: u64 = 200_000_000;

/// How many samples `rule` gives for keys spanning `first..=last` with `keys` keys, computed
/// without sampling (an upper bound for `--fps`, exact for `--du` unless keys are closer
/// than f32 resolves).
pub(crate) fn planned_samples(rule: Rule, keys: usize, first: f64, last: f64) -> u64 {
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
        Rule::FpsAndKeys(fps) => {
            planned_samples(Rule::Fps(fps), keys, first, last).saturating_add(keys as u64)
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
    /// (keys in between are not kept unless they fall on the grid). Each sample is the
    /// curve's value at its time as stored (rounded to f32), where a player reaches it.
    Fps(f64),
    /// The frame grid of [`Rule::Fps`] and every key besides (`--fps F --keep-keys`): no
    /// key is lost, and every frame is still a sample.
    FpsAndKeys(f64),
}

impl Rule {
    /// The frame rate, for the rules that sample by one.
    pub fn frame_rate(self) -> Option<f64> {
        match self {
            Rule::Du(_) => None,
            Rule::Fps(fps) | Rule::FpsAndKeys(fps) => Some(fps),
        }
    }

    /// Whether every key is a sample.
    pub fn keeps_keys(self) -> bool {
        !matches!(self, Rule::Fps(_))
    }
}

/// The basis at each interior parameter of a ΔU segment.
pub(crate) fn du_bases(du: f64) -> Vec<Basis> {
    interior_parameters(du).into_iter().map(Basis::at).collect()
}

/// The interior samples the ΔU rule keeps on the segment from `t0` (duration `h`) to the
/// key at f32 time `next_key`, after a sample at f32 time `last`: those whose f32 time lies
/// strictly between the previous kept sample and the next key. Calls `keep` with each one's
/// basis and time, in order.
#[inline(always)]
pub(crate) fn du_interior(
    bases: &[Basis],
    t0: f64,
    h: f64,
    next_key: f32,
    mut last: f32,
    mut keep: impl FnMut(&Basis, f32),
) {
    for b in bases {
        let t = (t0 + b.u * h) as f32;
        if t > last && t < next_key {
            keep(b, t);
            last = t;
        }
    }
}

/// What a walk over the samples of a rule sees, in order.
pub(crate) trait Visit {
    /// A sample at key `k` (at time `t`, the key's own time rounded to f32).
    fn key(&mut self, k: usize, t: f32);
    /// A sample inside segment `seg`, at the basis `b` of its local parameter.
    fn inner(&mut self, seg: usize, b: &Basis, t: f32);
}

/// Visits every sample `rule` takes over keys at `times`, in order. The one place that
/// decides where samples go, shared by [`crate::bake::sample_times`] and the kernels
/// ([`crate::bake::bake_values`]); by frame rate, [`frame_grid`] decides, and
/// [`crate::bake::sample_times`] runs it alone.
pub(crate) fn walk(times: &[f64], rule: Rule, visit: &mut impl Visit) {
    let n = times.len();
    match rule {
        Rule::Du(du) => {
            let bases = du_bases(du);
            visit.key(0, times[0] as f32);
            for seg in 0..n - 1 {
                let (t0, h) = (times[seg], times[seg + 1] - times[seg]);
                let next_key = times[seg + 1] as f32;
                du_interior(&bases, t0, h, next_key, times[seg] as f32, |b, t| {
                    visit.inner(seg, b, t)
                });
                visit.key(seg + 1, next_key);
            }
        }
        Rule::Fps(fps) => {
            let mut place = FramePlace::new(times);
            frame_grid(times[0], times[n - 1], fps, |t32| place.visit(t32, visit));
            visit.key(n - 1, times[n - 1] as f32);
        }
        Rule::FpsAndKeys(fps) => {
            let mut place = FramePlace::new(times);
            grid_and_keys(times, fps, |t32| place.visit(t32, visit));
            visit.key(n - 1, times[n - 1] as f32);
        }
    }
}

/// [`frame_grid`] and every key before the last, merged in order (a key on a grid point is
/// one sample): a key's f32 time is its own, so the walk there visits the key.
pub(super) fn grid_and_keys(times: &[f64], fps: f64, mut keep: impl FnMut(f32)) {
    let n = times.len();
    let mut next = 0;
    let mut last = f32::NEG_INFINITY;
    let mut emit = |t: f32, keep: &mut dyn FnMut(f32)| {
        if t > last {
            keep(t);
            last = t;
        }
    };
    frame_grid(times[0], times[n - 1], fps, |t32| {
        while next < n - 1 && (times[next] as f32) <= t32 {
            emit(times[next] as f32, &mut keep);
            next += 1;
        }
        emit(t32, &mut keep);
    });
    let end32 = times[n - 1] as f32;
    for &t in &times[next..n - 1] {
        if (t as f32) < end32 {
            emit(t as f32, &mut keep);
        }
    }
}

/// The frame-rate rule's samples before the last key: the times t_0 + k/fps rounded to
/// f32, each strictly after the one before and before the last key's f32 time, handed to
/// `keep` in order. (The last key itself always follows.)
#[inline(always)]
pub(super) fn frame_grid(first: f64, end: f64, fps: f64, mut keep: impl FnMut(f32)) {
    let end32 = end as f32;
    let mut last = f32::NEG_INFINITY;
    for k in 0.. {
        let t = first + k as f64 / fps;
        // Grid points within a millionth of a frame of the end are the end.
        if t >= end - 1e-6 / fps {
            break;
        }
        let t32 = t as f32;
        if t32 <= last || t32 >= end32 {
            continue;
        }
        keep(t32);
        last = t32;
    }
}

/// [`crate::bake::sample_times_into`] by frame rate: [`frame_grid`] and the last key, with nothing else
/// to work out a sample (a walk would also find each sample's segment, which the times do
/// not need). The room for them is reserved first, up to the bound a bake is refused above.
pub(super) fn fps_times(first: f64, end: f64, fps: f64, out: &mut Vec<f32>) {
    // (By frame rate the count does not depend on the keys between the first and last.)
    let planned = planned_samples(Rule::Fps(fps), 2, first, end);
    out.reserve(planned.min(MAX_SAMPLES) as usize);
    frame_grid(first, end, fps, |t| out.push(t));
    out.push(end as f32);
}

/// [`crate::bake::sample_times`] by frame rate `fps` over keys from `first` to `last` (seconds): the
/// frame grid depends on those two times alone, so planning a run need not hold every key
/// time of a channel to know its samples.
pub(crate) fn frame_times(first: f64, last: f64, fps: f64) -> Vec<f32> {
    let mut times = Vec::new();
    fps_times(first, last, fps, &mut times);
    times
}

/// Where the frame-rate walk is among the keys: the current segment, its key times and
/// 1 / its duration, kept at hand so that a sample that stays in it costs one comparison.
pub(super) struct FramePlace<'a> {
    times: &'a [f64],
    last_seg: usize,
    seg: usize,
    seg_start: f64,
    seg_end: f64,
    inv_h: f64,
}

impl<'a> FramePlace<'a> {
    pub(super) fn new(times: &'a [f64]) -> Self {
        let (seg_start, seg_end) = (times[0], times[1]);
        FramePlace {
            times,
            last_seg: times.len() - 2,
            seg: 0,
            seg_start,
            seg_end,
            inv_h: 1.0 / (seg_end - seg_start),
        }
    }

    /// Visits the sample at `t32` (after the previous one, before the last key).
    #[inline(always)]
    pub(super) fn visit(&mut self, t32: f32, visit: &mut impl Visit) {
        // The sample is stored at t32, so it is the curve's value at t32 (a player reaches
        // it there), not at the grid time it rounds from, up to half an f32 ulp of the time
        // away: at 100 s that is 4 µs, on a joint turning at one turn a second 5e-4 degrees.
        let at = t32 as f64;
        if at >= self.seg_end && self.seg < self.last_seg {
            while self.seg < self.last_seg && self.times[self.seg + 1] <= at {
                self.seg += 1;
            }
            (self.seg_start, self.seg_end) = (self.times[self.seg], self.times[self.seg + 1]);
            self.inv_h = 1.0 / (self.seg_end - self.seg_start);
        }
        if at == self.seg_start {
            visit.key(self.seg, t32);
        } else {
            let u = ((at - self.seg_start) * self.inv_h).clamp(0.0, 1.0);
            visit.inner(self.seg, &Basis::at(u), t32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::{bake, bake_step, sample_times, walk_samples};
    use crate::curve::{Curve, Keys, Shape};

    /// A walk that only collects the sample times: the reference [`du_times`] is checked
    /// against (by frame rate, `Visits` compares the walks themselves).
    impl Visit for Vec<f32> {
        fn key(&mut self, _: usize, t: f32) {
            self.push(t);
        }

        fn inner(&mut self, _: usize, _: &Basis, t: f32) {
            self.push(t);
        }
    }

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
    fn block_times_are_the_walks_times() {
        // Uneven keys, some closer than f32 resolves at the step: both paths of the block
        // pass, against the one walk that defines where samples go.
        let mut rng = crate::rng::SplitMix64::new(3);
        let mut t = 1000.0;
        let times: Vec<f64> = (0..500)
            .map(|k| {
                t += if k % 7 == 3 {
                    1e-4
                } else {
                    0.03 * (0.5 + rng.next_f64())
                };
                t as f32 as f64
            })
            .collect();
        for du in [1.0, 0.5, 0.3, 0.1, 0.01] {
            let mut walked = Vec::new();
            walk(&times, Rule::Du(du), &mut walked);
            assert_eq!(sample_times(&times, Rule::Du(du)), walked, "ΔU {du}");
        }
    }

    #[test]
    fn walking_the_taken_samples_visits_what_the_grid_walk_visits() {
        // Every visit (key or inner, segment, parameter, time) of the frame-grid walk, and
        // of the walk over the samples it took, on uneven keys (some closer than f32
        // resolves, some on the grid), at rates that put samples on, between and around
        // keys.
        #[derive(Debug, PartialEq)]
        enum Seen {
            Key(usize, f32),
            Inner(usize, u64, f32),
        }
        #[derive(Debug, Default, PartialEq)]
        struct Visits(Vec<Seen>);
        impl Visit for Visits {
            fn key(&mut self, k: usize, t: f32) {
                self.0.push(Seen::Key(k, t));
            }
            fn inner(&mut self, seg: usize, b: &Basis, t: f32) {
                self.0.push(Seen::Inner(seg, b.u.to_bits(), t));
            }
        }
        let mut rng = crate::rng::SplitMix64::new(11);
        let mut t = 3.0;
        let times: Vec<f64> = (0..400)
            .map(|k| {
                t += match k % 9 {
                    4 => 1e-7,
                    6 => 0.25,
                    _ => 0.04 * (0.5 + rng.next_f64()),
                };
                t as f32 as f64
            })
            .collect();
        for fps in [4.0, 24.0, 30.0, 120.0, 1000.0] {
            let rule = Rule::Fps(fps);
            let mut on_grid = Visits::default();
            walk(&times, rule, &mut on_grid);
            let mut on_samples = Visits::default();
            walk_samples(&times, rule, &sample_times(&times, rule), &mut on_samples);
            assert_eq!(on_grid, on_samples, "{fps} fps");
            // The times the walk visits are the frame grid of the first and last key alone.
            let visited: Vec<f32> = (on_grid.0.iter())
                .map(|seen| match seen {
                    Seen::Key(_, t) | Seen::Inner(_, _, t) => *t,
                })
                .collect();
            let ends = (times[0], times[times.len() - 1]);
            assert_eq!(frame_times(ends.0, ends.1, fps), visited, "{fps} fps");
            // Keys inside the span that fall on a sample are visited as keys.
            let inner_keys = on_grid
                .0
                .iter()
                .filter(|s| matches!(s, Seen::Key(k, _) if *k > 0 && *k < 399));
            assert!(fps < 1000.0 || inner_keys.count() > 0, "{fps} fps");
        }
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
    fn fps_samples_are_the_curve_at_their_stored_f32_times() {
        // Late in a long clip f32 times are 8 µs apart, and a grid time k/30 lies up to
        // 4 µs from its f32 time: on a channel moving 1000 units a second, that would put
        // a sample 4e-3 units off the curve at the time it is stored at.
        let times = [1000.0, 1001.0, 1002.0];
        let values = [0.0, 1000.0, 0.0];
        let curve = Curve::new(Keys::new(&times, &values, 1), Shape::Linear);
        let s = bake(&curve, Rule::Fps(30.0), &values);
        assert_eq!(s.len(), 61);
        let mut off_grid = 0;
        for (k, (&t32, &v)) in s.times.iter().zip(&s.values).enumerate() {
            let t = t32 as f64;
            // The lerp of eq. 1, written out.
            let want = if t <= 1001.0 {
                1000.0 * (t - 1000.0)
            } else {
                1000.0 - 1000.0 * (t - 1001.0)
            };
            assert_eq!(v, want as f32, "sample {k} at {t}");
            off_grid += usize::from(t != 1000.0 + k as f64 / 30.0);
        }
        // The case this is about: most grid times are not f32 times.
        assert!(off_grid > 50, "{off_grid}");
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
