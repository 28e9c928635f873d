//! The baking error of a LINEAR curve baked by frame rate, from the bake's own values, a
//! chunk of samples at a time.
//!
//! An interval between two consecutive samples is *plain* when no key of the curve lies
//! strictly inside it: there the curve is one lerp or slerp piece (from the curve's value
//! at one sample to its value at the next) and so is the playback (from one stored sample
//! to the next), and the error over the interval follows from its ends and its middle
//! ([`super::piecewise_error`] says how). Baking by frame rate makes most intervals plain
//! (three in four at 120 Hz over keys at 30 Hz), and with the curve's value at every
//! sample given by the bake (`exact`) nothing needs evaluating: each interval is the same
//! few dozen operations. So the samples are taken [`CHUNK`] at a time into one array per
//! component, and each step (the error at every sample, at every interval's middle, the
//! sums) is one loop over those arrays, which the compiler runs four intervals a vector.
//! The intervals that hold keys are then cut at them: those holding one key (the usual case
//! by frame rate, keys being rarer than frames) are gathered and measured side by side, four
//! a vector too ([`KeyedLanes`]), the rest piece by piece ([`add_keyed`]); the walk
//! ([`super::walk_breaks`]) is left only the slerp intervals whose keys or samples are not
//! unit.

use super::metric::{measured, middle_measured, Angle, Distance, Largest, Metric, Ratio};
use crate::asset::track::TargetPath;
use crate::bake::SampleView;
use crate::curve::{element, fraction, Keys};
use crate::measure::{larger, Accumulator};

/// Samples taken into the arrays at a time (the arrays of four components then fill about
/// 20 KB, within the first-level cache).
const CHUNK: usize = 256;
/// Samples the arrays hold: a chunk and the sample before it.
const SPAN: usize = CHUNK + 1;

/// What measures an interval between two samples.
#[derive(Clone, Copy, PartialEq)]
enum Interval {
    /// No key strictly inside: one piece of curve and one of playback ([`Sums::add`]).
    Plain,
    /// Keys inside, cutting it into pieces ([`add_keyed`]).
    Keyed,
    /// The walk ([`super::walk_breaks`]): slerp from keys or samples that are not unit.
    Walk,
}

/// The kind of every interval (k - 1, k), at `kinds[k]` (`kinds[0]` ends none): keyed if a
/// key of `key_times` after the first lies strictly inside it, and left to the walk if it
/// touches a segment that fails `fits` (for slerp: unit keys, so that it turns evenly).
///
/// Also returns the keyed intervals in order, each as (k, the first key inside it), and
/// whether any interval is left to the walk. Each key's interval is found from where a
/// uniform grid of samples would put it, then a step or two along the samples: a few
/// operations a key, none a sample, and no chain of comparisons from one to the next.
fn kinds_of(
    key_times: &[f64],
    sample_times: &[f32],
    mut fits: impl FnMut(usize) -> bool,
) -> (Vec<Interval>, Vec<(usize, usize)>, bool) {
    let n = sample_times.len();
    let last_seg = key_times.len() - 2;
    let time = |k: usize| sample_times[k] as f64;
    // The grid's rate, from the samples before the last (which is the last key, off the
    // grid of a frame rate).
    let on_grid = n.saturating_sub(2).max(1);
    let t0 = time(0);
    let span = time(on_grid) - t0;
    let per_second = if span > 0.0 {
        on_grid as f64 / span
    } else {
        0.0
    };
    // The first sample at or after time t (n if none): where the grid puts it (rounded up,
    // by truncating and adding one), then a step or two.
    let first_at = |t: f64| {
        let guess = (t - t0) * per_second;
        let mut k = if guess > 0.0 {
            (guess as usize + 1).min(n)
        } else {
            0
        };
        while k < n && time(k) < t {
            k += 1;
        }
        while k > 0 && time(k - 1) >= t {
            k -= 1;
        }
        k
    };
    let mut kinds = vec![Interval::Plain; n];
    let mut keyed: Vec<(usize, usize)> = Vec::with_capacity(key_times.len());
    for (j, &key_time) in key_times.iter().enumerate().skip(1) {
        let k = first_at(key_time);
        let inside = k > 0 && k < n && time(k) > key_time;
        if inside && kinds[k] == Interval::Plain {
            kinds[k] = Interval::Keyed;
            keyed.push((k, j));
        }
    }
    let mut walk = false;
    for seg in 0..=last_seg {
        if !fits(seg) {
            // Every interval that touches the segment (one more at either end, to be sure).
            let from = if seg == 0 {
                1
            } else {
                first_at(key_times[seg]).max(1)
            };
            let to = if seg == last_seg {
                n - 1
            } else {
                first_at(key_times[seg + 1]).min(n - 1)
            };
            if from <= to {
                kinds[from..=to].fill(Interval::Walk);
                walk = true;
            }
        }
    }
    (kinds, keyed, walk)
}

/// Adds to `acc` the baking error over every interval between `samples` it can measure from
/// `exact`, the curve's value at each sample, and `keys`, the curve's own (`fits` as for
/// [`kinds_of`]). Returns which intervals it measured, one flag a sample, for the walk to
/// pass over; `None` if it measured all.
pub(super) fn add_from_exact<const D: usize>(
    acc: &mut Accumulator,
    path: TargetPath,
    keys: &Keys<'_>,
    samples: SampleView<'_>,
    exact: &[f64],
    fits: impl FnMut(usize) -> bool,
) -> Option<Vec<bool>> {
    let n = samples.len();
    debug_assert!(samples.values.len() == n * D && exact.len() == n * D);
    if n < 2 {
        return Some(vec![false; n]);
    }
    let (mut kinds, keyed, mut left) = kinds_of(keys.times, samples.times, fits);
    let intervals = Intervals {
        kinds: &mut kinds,
        keyed: &keyed,
    };
    left |= crate::lanes::widest(
        #[inline(always)]
        || match path {
            TargetPath::Translation => {
                add_chunks::<D, Distance>(acc, keys, samples, exact, intervals)
            }
            TargetPath::Rotation => add_chunks::<D, Angle>(acc, keys, samples, exact, intervals),
            TargetPath::Scale => add_chunks::<D, Ratio>(acc, keys, samples, exact, intervals),
            TargetPath::Weights | TargetPath::Pointer => {
                add_chunks::<D, Largest>(acc, keys, samples, exact, intervals)
            }
        },
    );
    left.then(|| {
        let mut measured: Vec<bool> = kinds.iter().map(|&kind| kind != Interval::Walk).collect();
        measured[0] = false;
        measured
    })
}

/// Every interval's kind ([`kinds_of`]), and the keyed ones.
struct Intervals<'a> {
    kinds: &'a mut [Interval],
    keyed: &'a [(usize, usize)],
}

/// [`add_from_exact`] by metric `M`, [`CHUNK`] samples at a time.
#[inline(always)]
fn add_chunks<const D: usize, M: Metric<D>>(
    acc: &mut Accumulator,
    keys: &Keys<'_>,
    samples: SampleView<'_>,
    exact: &[f64],
    intervals: Intervals<'_>,
) -> bool {
    let n = samples.len();
    // Whether any interval was left to the walk.
    let mut left = false;
    let mut arrays = Arrays::<D>::new();
    let mut sums = Sums::default();
    let mut pieces = Accumulator::default();
    let mut lanes = KeyedLanes::<D>::new();
    let mut keyed = intervals.keyed;
    // Each chunk takes samples first - 1 ..= last and measures the intervals ending at
    // first..=last.
    let mut first = 1;
    while first < n {
        let last = (first + CHUNK - 1).min(n - 1);
        arrays.measure::<M>(samples, exact, first - 1, last);
        left |= sums.add::<D, M>(&arrays, &mut intervals.kinds[first..=last]);
        let in_chunk = keyed.partition_point(|&(k, _)| k <= last);
        for &(k, key) in &keyed[..in_chunk] {
            let kind = &mut intervals.kinds[k];
            if *kind != Interval::Keyed {
                continue;
            }
            let j = k - (first - 1);
            if lanes.takes(&arrays, j, (keys, key)) {
                lanes.push(&arrays, j, (keys, key));
                if lanes.len == KEYED {
                    lanes.add::<M>(&mut pieces, &arrays, keys);
                }
            } else if !add_keyed::<D, M>(&mut pieces, &arrays, j, (keys, key)) {
                *kind = Interval::Walk;
                left = true;
            }
        }
        // (Before the arrays take the next chunk: the lanes measure some intervals one by
        // one, from the arrays.)
        lanes.add::<M>(&mut pieces, &arrays, keys);
        keyed = &keyed[in_chunk..];
        first = last + 1;
    }
    sums.lanes.add_to(acc);
    lanes.sums.add_to(acc);
    acc.absorb(&pieces);
    left
}

/// One end of a piece: its time, the played value and the curve's there, and the squared
/// error between them.
struct End<const D: usize> {
    t: f64,
    played: [f64; D],
    curve: [f64; D],
    err: f64,
}

/// Adds the keyed interval ending at sample `j` of `arrays`, whose
/// first key inside is `key` of `keys`, as its pieces between samples and keys. Returns
/// false, adding nothing, if `M` cannot measure its samples.
#[inline(always)]
fn add_keyed<const D: usize, M: Metric<D>>(
    acc: &mut Accumulator,
    arrays: &Arrays<D>,
    j: usize,
    (keys, mut key): (&Keys<'_>, usize),
) -> bool {
    if !(arrays.measurable[j - 1] && arrays.measurable[j]) {
        return false;
    }
    let end_at = |j: usize| End {
        t: arrays.time[j],
        played: arrays.played(j),
        curve: arrays.curve(j),
        err: arrays.at_sample[j],
    };
    let (mut x, last) = (end_at(j - 1), end_at(j));
    let start = x.t;
    let playback = M::playback(x.played, last.played);
    let key_times = keys.times;
    while key < key_times.len() && key_times[key] < last.t {
        let t = key_times[key];
        let played = playback(fraction(t, start, last.t));
        let curve = element::<D>(keys.values, key);
        let err = measured::<D, M>(&played, &curve);
        let y = End {
            t,
            played,
            curve,
            err,
        };
        add_piece::<D, M>(acc, &x, &y);
        x = y;
        key += 1;
    }
    add_piece::<D, M>(acc, &x, &last);
    true
}

/// Adds the piece from `x` to `y`: one piece of curve and one of playback.
#[inline(always)]
fn add_piece<const D: usize, M: Metric<D>>(acc: &mut Accumulator, x: &End<D>, y: &End<D>) {
    let ends = (x.err, y.err);
    let middle = middle_measured::<D, M>((&x.played, &y.played), (&x.curve, &y.curve), ends);
    let (max, integral) = super::three_squared(y.t - x.t, x.err, middle, y.err, M::MAY_BEND);
    acc.max_sq = larger(acc.max_sq, max);
    acc.integral_sq += integral;
    acc.duration += y.t - x.t;
}

/// One chunk of samples, one array per component, and the errors measured on it.
struct Arrays<const D: usize> {
    /// How many samples the arrays hold.
    len: usize,
    /// Each sample's time, its played value and the curve's, one array per component.
    time: [f64; SPAN],
    played: [[f64; SPAN]; D],
    curve: [[f64; SPAN]; D],
    /// The squared error at each sample.
    at_sample: [f64; SPAN],
    /// The squared error at the middle of the interval ending at each sample (from 1).
    at_middle: [f64; SPAN],
    /// Whether each sample is measurable.
    measurable: [bool; SPAN],
}

impl<const D: usize> Arrays<D> {
    fn new() -> Self {
        Arrays {
            len: 0,
            time: [0.0; SPAN],
            played: [[0.0; SPAN]; D],
            curve: [[0.0; SPAN]; D],
            at_sample: [0.0; SPAN],
            at_middle: [0.0; SPAN],
            measurable: [false; SPAN],
        }
    }

    #[inline(always)]
    fn played(&self, j: usize) -> [f64; D] {
        std::array::from_fn(|c| self.played[c][j])
    }

    #[inline(always)]
    fn curve(&self, j: usize) -> [f64; D] {
        std::array::from_fn(|c| self.curve[c][j])
    }

    /// Takes samples `from..=to` and measures them. Every loop but the two that replace
    /// stand-ins (and, in the last chunk, the one that takes the samples) runs over the
    /// whole arrays, a count known when compiled (so that it runs without bounds checks, as
    /// vectors); what lies past `len` (zeros, or an earlier chunk's samples) is never
    /// summed.
    #[inline(always)]
    fn measure<M: Metric<D>>(
        &mut self,
        samples: SampleView<'_>,
        exact: &[f64],
        from: usize,
        to: usize,
    ) {
        self.len = to - from + 1;
        let played = &samples.values[from * D..(to + 1) * D];
        let curve = &exact[from * D..(to + 1) * D];
        let times = &samples.times[from..=to];
        // Takes sample j and measures it.
        #[inline(always)]
        fn take<const D: usize, M: Metric<D>>(
            arrays: &mut Arrays<D>,
            (times, played, curve): (&[f32], &[f32], &[f64]),
            j: usize,
        ) {
            let p: [f64; D] = std::array::from_fn(|c| played[j * D + c] as f64);
            let q: [f64; D] = std::array::from_fn(|c| curve[j * D + c]);
            arrays.time[j] = times[j] as f64;
            for c in 0..D {
                arrays.played[c][j] = p[c];
                arrays.curve[c][j] = q[c];
            }
            arrays.at_sample[j] = M::squared(&p, &q);
            arrays.measurable[j] = M::measurable(&p);
        }
        if self.len == SPAN {
            // A whole chunk (all but the last): a count known when compiled.
            let taken = (&times[..SPAN], &played[..SPAN * D], &curve[..SPAN * D]);
            for j in 0..SPAN {
                take::<D, M>(self, taken, j);
            }
        } else {
            for j in 0..self.len {
                take::<D, M>(self, (times, played, curve), j);
            }
        }
        for j in 1..SPAN {
            self.at_middle[j] = M::middle(
                (&self.played(j - 1), &self.played(j)),
                (&self.curve(j - 1), &self.curve(j)),
                (self.at_sample[j - 1], self.at_sample[j]),
            );
        }
        // The few errors the loops gave stand-ins for.
        if M::FAR == f64::INFINITY {
            return;
        }
        for j in 0..self.len {
            if self.at_sample[j] >= M::FAR {
                self.at_sample[j] = M::exact(&self.played(j), &self.curve(j));
            }
        }
        for j in 1..self.len {
            if self.at_middle[j] >= M::FAR {
                self.at_middle[j] = M::middle_exact(
                    (&self.played(j - 1), &self.played(j)),
                    (&self.curve(j - 1), &self.curve(j)),
                    (self.at_sample[j - 1], self.at_sample[j]),
                );
            }
        }
    }
}

/// Per-lane sums of [`Accumulator::add_three_squared`], four intervals a vector, and each
/// chunk's parts (kept from chunk to chunk, so that they are not zeroed for every one).
struct Sums {
    lanes: LaneSums,
    /// Whether each interval of the chunk is plain, and whether it is summed.
    plain: [bool; SPAN],
    take: [bool; SPAN],
    /// The part of each interval's duration summed.
    dt: [f64; SPAN],
    part_max_sq: [f64; SPAN],
    part_integral_sq: [f64; SPAN],
}

impl Default for Sums {
    fn default() -> Self {
        Sums {
            lanes: LaneSums::default(),
            plain: [false; SPAN],
            take: [false; SPAN],
            dt: [0.0; SPAN],
            part_max_sq: [0.0; SPAN],
            part_integral_sq: [0.0; SPAN],
        }
    }
}

/// Intervals summed side by side.
const LANES: usize = 4;

impl Sums {
    /// Adds the plain intervals ending at samples 1.. of `arrays` (`kinds` their kinds), and
    /// hands to the walk those whose samples are not measurable. Returns whether it did.
    #[inline(always)]
    fn add<const D: usize, M: Metric<D>>(
        &mut self,
        arrays: &Arrays<D>,
        kinds: &mut [Interval],
    ) -> bool {
        debug_assert!(kinds.len() == arrays.len - 1);
        // Interval j ends at sample j of the arrays; none past the chunk's end is taken.
        // Every loop is of a count known when compiled, and free of branches, so that it
        // runs as vectors; only an interval whose samples cannot be measured (rare: slerp
        // from samples that are not unit) takes a second look.
        let plain = &mut self.plain;
        for (plain, kind) in plain[1..].iter_mut().zip(kinds.iter()) {
            *plain = *kind == Interval::Plain;
        }
        plain[kinds.len() + 1..].fill(false);
        let mut unmeasurable = false;
        let intervals = arrays.measurable.windows(2).zip(&plain[1..]);
        for ((ends, &plain), take) in intervals.zip(&mut self.take[1..]) {
            let measurable = ends[0] & ends[1];
            unmeasurable |= plain & !measurable;
            *take = plain & measurable;
        }
        if unmeasurable {
            for (kind, j) in kinds.iter_mut().zip(1..) {
                if !self.take[j] && *kind == Interval::Plain {
                    *kind = Interval::Walk;
                }
            }
        }
        // Each interval's part, then the parts summed four lanes at a time.
        let (max_sq, integral_sq, dt) = (
            &mut self.part_max_sq,
            &mut self.part_integral_sq,
            &mut self.dt,
        );
        for j in 1..SPAN {
            let duration = arrays.time[j] - arrays.time[j - 1];
            let (max, integral) = super::three_squared(
                duration,
                arrays.at_sample[j - 1],
                arrays.at_middle[j],
                arrays.at_sample[j],
                M::MAY_BEND,
            );
            let weight = if self.take[j] { 1.0 } else { 0.0 };
            max_sq[j] = weight * max;
            integral_sq[j] = weight * integral;
            dt[j] = weight * duration;
        }
        self.lanes.add(&max_sq[1..], &integral_sq[1..], &dt[1..]);
        unmeasurable
    }
}

/// Sums of [`Accumulator::add_three_squared`]'s parts in [`LANES`] lanes, four intervals a
/// vector.
#[derive(Default)]
struct LaneSums {
    max_sq: [f64; LANES],
    integral_sq: [f64; LANES],
    duration: [f64; LANES],
}

impl LaneSums {
    /// Adds intervals' parts, given in whole groups of [`LANES`] (any left over are not).
    #[inline(always)]
    fn add(&mut self, max_sq: &[f64], integral_sq: &[f64], duration: &[f64]) {
        let groups = max_sq
            .chunks_exact(LANES)
            .zip(integral_sq.chunks_exact(LANES))
            .zip(duration.chunks_exact(LANES));
        for ((max_sq, integral_sq), duration) in groups {
            for lane in 0..LANES {
                self.max_sq[lane] = larger(self.max_sq[lane], max_sq[lane]);
                self.integral_sq[lane] += integral_sq[lane];
                self.duration[lane] += duration[lane];
            }
        }
    }

    fn add_to(&self, acc: &mut Accumulator) {
        for l in 0..LANES {
            acc.max_sq = larger(acc.max_sq, self.max_sq[l]);
            acc.integral_sq += self.integral_sq[l];
            acc.duration += self.duration[l];
        }
    }
}

/// Keyed intervals held by [`KeyedLanes`] at a time.
const KEYED: usize = 64;

/// Keyed intervals with one key inside, gathered to be measured side by side, four a
/// vector: each is two pieces (sample to key, key to sample), the same steps as a plain
/// interval's twice, after the playback's value at the key. Those whose steps meet a
/// stand-in ([`Metric::FAR`]) or a slerp too long for its series are measured one by one
/// ([`add_keyed`]).
struct KeyedLanes<const D: usize> {
    /// How many lanes are taken.
    len: usize,
    /// The played and the curve's values at the samples before (`0`) and after (`1`),
    /// and the key's.
    played0: [[f64; KEYED]; D],
    played1: [[f64; KEYED]; D],
    curve0: [[f64; KEYED]; D],
    curve1: [[f64; KEYED]; D],
    key: [[f64; KEYED]; D],
    /// The key's fraction of the interval, and the pieces' durations.
    fraction: [f64; KEYED],
    before: [f64; KEYED],
    after: [f64; KEYED],
    /// The squared errors at the two samples.
    err0: [f64; KEYED],
    err1: [f64; KEYED],
    /// Each lane's interval (its sample in the chunk) and key.
    at: [(usize, usize); KEYED],
    /// Each lane's parts, then those summed.
    part_max_sq: [f64; KEYED],
    part_integral_sq: [f64; KEYED],
    part_duration: [f64; KEYED],
    sums: LaneSums,
}

impl<const D: usize> KeyedLanes<D> {
    fn new() -> Self {
        // Lanes past `len` keep what they held (at first, unit vectors): finite values,
        // whose parts are computed and not summed.
        let unit = std::array::from_fn(|c| [if c == 0 { 1.0 } else { 0.0 }; KEYED]);
        KeyedLanes {
            len: 0,
            played0: unit,
            played1: unit,
            curve0: unit,
            curve1: unit,
            key: unit,
            fraction: [0.5; KEYED],
            before: [0.0; KEYED],
            after: [0.0; KEYED],
            err0: [0.0; KEYED],
            err1: [0.0; KEYED],
            at: [(0, 0); KEYED],
            part_max_sq: [0.0; KEYED],
            part_integral_sq: [0.0; KEYED],
            part_duration: [0.0; KEYED],
            sums: LaneSums::default(),
        }
    }

    /// Whether the lanes take the keyed interval ending at sample `j` of `arrays` (whose
    /// first key inside is `key`): if it holds only that key and its samples are measurable.
    #[inline(always)]
    fn takes(&self, arrays: &Arrays<D>, j: usize, (keys, key): (&Keys<'_>, usize)) -> bool {
        let alone = keys
            .times
            .get(key + 1)
            .is_none_or(|&next| next >= arrays.time[j]);
        alone && arrays.measurable[j - 1] && arrays.measurable[j]
    }

    /// Takes the keyed interval ending at sample `j` of `arrays` into the next lane.
    #[inline(always)]
    fn push(&mut self, arrays: &Arrays<D>, j: usize, (keys, key): (&Keys<'_>, usize)) {
        let i = self.len;
        let value = element::<D>(keys.values, key);
        for (c, v) in value.into_iter().enumerate() {
            self.played0[c][i] = arrays.played[c][j - 1];
            self.played1[c][i] = arrays.played[c][j];
            self.curve0[c][i] = arrays.curve[c][j - 1];
            self.curve1[c][i] = arrays.curve[c][j];
            self.key[c][i] = v;
        }
        let (t0, t, t1) = (arrays.time[j - 1], keys.times[key], arrays.time[j]);
        self.fraction[i] = fraction(t, t0, t1);
        self.before[i] = t - t0;
        self.after[i] = t1 - t;
        self.err0[i] = arrays.at_sample[j - 1];
        self.err1[i] = arrays.at_sample[j];
        self.at[i] = (j, key);
        self.len += 1;
    }

    /// Measures the intervals taken, adds them, and empties the lanes; those the loop
    /// cannot measure go to [`add_keyed`], into `pieces`, from `arrays` (still the chunk
    /// they were taken from).
    #[inline(always)]
    fn add<M: Metric<D>>(&mut self, pieces: &mut Accumulator, arrays: &Arrays<D>, keys: &Keys<'_>) {
        if self.len == 0 {
            return;
        }
        let lane =
            |a: &[[f64; KEYED]; D], i: usize| -> [f64; D] { std::array::from_fn(|c| a[c][i]) };
        let mut measured = [false; KEYED];
        for (i, measured) in measured.iter_mut().enumerate() {
            let (p0, p1) = (lane(&self.played0, i), lane(&self.played1, i));
            let (c0, c1, key) = (
                lane(&self.curve0, i),
                lane(&self.curve1, i),
                lane(&self.key, i),
            );
            let (e0, e1) = (self.err0[i], self.err1[i]);
            let (at_key, holds) = M::played_in_lanes(&p0, &p1, self.fraction[i]);
            let e = M::squared(&at_key, &key);
            let m0 = M::middle((&p0, &at_key), (&c0, &key), (e0, e));
            let m1 = M::middle((&at_key, &p1), (&key, &c1), (e, e1));
            let (max0, integral0) = super::three_squared(self.before[i], e0, m0, e, M::MAY_BEND);
            let (max1, integral1) = super::three_squared(self.after[i], e, m1, e1, M::MAY_BEND);
            // (`&`, not `&&`, and selects, not branches: this runs as vectors.)
            let take = holds & (e < M::FAR) & (m0 < M::FAR) & (m1 < M::FAR) & (i < self.len);
            *measured = take;
            self.part_max_sq[i] = if take { larger(max0, max1) } else { 0.0 };
            self.part_integral_sq[i] = if take { integral0 + integral1 } else { 0.0 };
            self.part_duration[i] = if take {
                self.before[i] + self.after[i]
            } else {
                0.0
            };
        }
        self.sums.add(
            &self.part_max_sq,
            &self.part_integral_sq,
            &self.part_duration,
        );
        for (&(j, key), _) in self.at[..self.len]
            .iter()
            .zip(&measured)
            .filter(|(_, &measured)| !measured)
        {
            let added = add_keyed::<D, M>(pieces, arrays, j, (keys, key));
            debug_assert!(added, "the lanes take measurable samples only");
        }
        self.len = 0;
    }
}
