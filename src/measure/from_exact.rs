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
//! The intervals that hold keys are then cut at them, piece by piece ([`add_keyed`]); the
//! walk ([`super::walk_breaks`]) is left only the slerp intervals whose keys or samples are
//! not unit.

use super::metric::{measured, middle_measured, Angle, Distance, Largest, Metric, Ratio};
use crate::curve::{element, fraction, Keys};
use crate::measure::{larger, Accumulator};
use crate::sampling::SampleView;
use crate::track::Path;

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
    let mut keyed: Vec<(usize, usize)> = Vec::new();
    let mut starts = Vec::with_capacity(key_times.len());
    for (j, &key_time) in key_times.iter().enumerate() {
        let k = first_at(key_time);
        starts.push(k);
        let inside = j > 0 && k > 0 && k < n && time(k) > key_time;
        if inside && kinds[k] == Interval::Plain {
            kinds[k] = Interval::Keyed;
            keyed.push((k, j));
        }
    }
    let mut walk = false;
    for seg in 0..=last_seg {
        if !fits(seg) {
            // Every interval that touches the segment (one more at either end, to be sure).
            let from = if seg == 0 { 1 } else { starts[seg].max(1) };
            let to = if seg == last_seg {
                n - 1
            } else {
                starts[seg + 1].min(n - 1)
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
    path: Path,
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
            Path::Translation => add_chunks::<D, Distance>(acc, keys, samples, exact, intervals),
            Path::Rotation => add_chunks::<D, Angle>(acc, keys, samples, exact, intervals),
            Path::Scale => add_chunks::<D, Ratio>(acc, keys, samples, exact, intervals),
            Path::Weights => add_chunks::<D, Largest>(acc, keys, samples, exact, intervals),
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
    let mut keyed = intervals.keyed;
    // Each chunk takes samples first - 1 ..= last and measures the intervals ending at
    // first..=last.
    let mut first = 1;
    while first < n {
        let last = (first + CHUNK - 1).min(n - 1);
        arrays.measure::<M>(samples, exact, first - 1, last);
        let times = &samples.times[first - 1..=last];
        left |= sums.add::<D, M>(&arrays, times, &mut intervals.kinds[first..=last]);
        let in_chunk = keyed.partition_point(|&(k, _)| k <= last);
        for &(k, key) in &keyed[..in_chunk] {
            let kind = &mut intervals.kinds[k];
            if *kind == Interval::Keyed
                && !add_keyed::<D, M>(&mut pieces, &arrays, times, k - (first - 1), (keys, key))
            {
                *kind = Interval::Walk;
                left = true;
            }
        }
        keyed = &keyed[in_chunk..];
        first = last + 1;
    }
    sums.add_to(acc);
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

/// Adds the keyed interval ending at sample `j` of `arrays` (`times` from sample 0), whose
/// first key inside is `key` of `keys`, as its pieces between samples and keys. Returns
/// false, adding nothing, if `M` cannot measure its samples.
#[inline(always)]
fn add_keyed<const D: usize, M: Metric<D>>(
    acc: &mut Accumulator,
    arrays: &Arrays<D>,
    times: &[f32],
    j: usize,
    (keys, mut key): (&Keys<'_>, usize),
) -> bool {
    if !(arrays.measurable[j - 1] && arrays.measurable[j]) {
        return false;
    }
    let end_at = |j: usize| End {
        t: times[j] as f64,
        played: arrays.played(j),
        curve: arrays.curve(j),
        err: arrays.at_sample[j],
    };
    let (mut x, last) = (end_at(j - 1), end_at(j));
    let (start, from) = (x.t, x.played);
    let key_times = keys.times;
    while key < key_times.len() && key_times[key] < last.t {
        let t = key_times[key];
        let played = M::played_at(&from, &last.played, fraction(t, start, last.t));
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
    /// stand-ins runs over the whole arrays, a count known when compiled (so that it runs
    /// without bounds checks, as vectors); what lies past `len` (zeros, or the last chunk's
    /// samples) is never summed.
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
        let taken = played
            .chunks_exact(D)
            .zip(curve.chunks_exact(D))
            .zip(0..SPAN);
        for ((played, curve), j) in taken {
            for c in 0..D {
                self.played[c][j] = played[c] as f64;
                self.curve[c][j] = curve[c];
            }
        }
        for j in 0..SPAN {
            self.at_sample[j] = M::squared(&self.played(j), &self.curve(j));
            self.measurable[j] = M::measurable(&self.played(j));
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
    max_sq: [f64; LANES],
    integral_sq: [f64; LANES],
    duration: [f64; LANES],
    /// Whether each interval of the chunk is summed.
    take: [bool; SPAN],
    /// Each interval's duration, then the part of it summed.
    dt: [f64; SPAN],
    part_max_sq: [f64; SPAN],
    part_integral_sq: [f64; SPAN],
}

impl Default for Sums {
    fn default() -> Self {
        Sums {
            max_sq: [0.0; LANES],
            integral_sq: [0.0; LANES],
            duration: [0.0; LANES],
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
    /// Adds the plain intervals ending at samples 1.. of `arrays` (`times` their times,
    /// from sample 0; `kinds` theirs), and hands to the walk those whose samples are not
    /// measurable. Returns whether it did.
    #[inline(always)]
    fn add<const D: usize, M: Metric<D>>(
        &mut self,
        arrays: &Arrays<D>,
        times: &[f32],
        kinds: &mut [Interval],
    ) -> bool {
        debug_assert!(times.len() == arrays.len && kinds.len() == arrays.len - 1);
        let mut left = false;
        // Interval j ends at sample j of the arrays; none past the chunk's end is taken.
        let (take, dt) = (&mut self.take, &mut self.dt);
        for ((kind, pair), j) in kinds.iter_mut().zip(times.windows(2)).zip(1..SPAN) {
            // (`&`, not `&&`: no branch on kinds that follow no pattern.)
            let measurable = arrays.measurable[j - 1] & arrays.measurable[j];
            let plain = *kind == Interval::Plain;
            if plain & !measurable {
                *kind = Interval::Walk;
                left = true;
            }
            take[j] = plain & measurable;
            dt[j] = pair[1] as f64 - pair[0] as f64;
        }
        take[kinds.len() + 1..].fill(false);
        // Each interval's part, then the parts summed four lanes at a time: both loops of
        // a count known when compiled, and free of branches, so they run as vectors.
        let (max_sq, integral_sq) = (&mut self.part_max_sq, &mut self.part_integral_sq);
        for j in 1..SPAN {
            let (max, integral) = super::three_squared(
                dt[j],
                arrays.at_sample[j - 1],
                arrays.at_middle[j],
                arrays.at_sample[j],
                M::MAY_BEND,
            );
            let weight = if take[j] { 1.0 } else { 0.0 };
            max_sq[j] = weight * max;
            integral_sq[j] = weight * integral;
            dt[j] *= weight;
        }
        for group in 0..CHUNK / LANES {
            for lane in 0..LANES {
                let j = 1 + group * LANES + lane;
                self.max_sq[lane] = larger(self.max_sq[lane], max_sq[j]);
                self.integral_sq[lane] += integral_sq[j];
                self.duration[lane] += dt[j];
            }
        }
        left
    }

    fn add_to(&self, acc: &mut Accumulator) {
        for l in 0..LANES {
            acc.max_sq = larger(acc.max_sq, self.max_sq[l]);
            acc.integral_sq += self.integral_sq[l];
            acc.duration += self.duration[l];
        }
    }
}
