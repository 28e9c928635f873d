//! Keys anywhere on a LINEAR curve (`--tolerance` with neither `--fps` nor `--du`): each
//! piece's end found in closed form between the curve's own keys, with no candidates.
//!
//! From a piece's start (time t_s, written value A), the end moves along the curve segment
//! by segment. Along one segment, from key t_g to the next, it moves on a straight line,
//! E(t) = P + V (t − t_g), and so does the playback's velocity: with λ = 1/(t − t_s),
//!
//! w = (E − A) λ = V + C λ,  C = P − A − V (t_g − t_s),
//!
//! and the playback at a key k inside the piece (τ = t_k − t_s) is x_k = A + τ w = α + β λ,
//! a point moving on a line as the end moves. The tolerance bounds x_k to a convex set
//! around the curve's value there: a ball (a distance), a box (a largest component or
//! ratio), a cone (an angle; a rotation's playback taken by its chord, whose point at
//! u + bend·u(1 − u)(1 − 2u) slerp's at u all but meets, [`Chord`]). So each key gives
//! quadratics g(λ) ≤ 0. Where every key holds at the segment's end, the end moves on to
//! the next segment; else it stops at the smallest λ in every key's interval. That end is
//! then checked as any piece is ([`Piece::fits`], at the keys, exact), with the value the
//! curve gives there. On a LINEAR curve a piece's error is largest at a key
//! ([`super::tolerance::probes_needed`]), so the keys are all a piece is checked at.
//!
//! Where that check fails, where a piece spans more than [`SCAN_AT_MOST`] segments, or
//! where a rotation turns far enough for its chord to stray ([`STRAY_SHARE`]), ends at the
//! curve's keys are tried instead by doubling the reach and halving the gap, as
//! [`super::tolerance::choose_keys`] tries candidates, and the closed form finds the end
//! inside the segment after the last that fits (half way there where the check fails).

use crate::asset::track::TargetPath;
use crate::curve::{element, Chord, Curve};
use crate::measure::DEGREES_PER_RADIAN_OF_HALF;

use super::tolerance::{farthest_fitting, Piece, PointsInside};

/// The key times [`super::tolerance::choose_keys`]' greedy choice keeps on a LINEAR
/// `curve` of `path` with keys anywhere, each piece within `size` (the tolerance times its
/// share, in the path's units) of the curve at every key inside it; every key of the curve
/// where `every_key`. For curves whose error is largest at a key
/// ([`super::tolerance::probes_needed`] false); `None` for more than four components (many
/// morph weights).
pub(crate) fn linear_keys(
    curve: &Curve<'_>,
    path: TargetPath,
    size: f64,
    every_key: bool,
) -> Option<Vec<f32>> {
    let times = curve.keys.times;
    if every_key || times.len() <= 2 {
        return Some(times.iter().map(|&t| t as f32).collect());
    }
    Some(match curve.dim() {
        1 => Search::<1>::new(curve, path, size).keys(),
        2 => Search::<2>::new(curve, path, size).keys(),
        3 => Search::<3>::new(curve, path, size).keys(),
        4 => Search::<4>::new(curve, path, size).keys(),
        _ => return None,
    })
}

/// How many segments [`Search::scan`] goes through at most before the search over keys
/// takes over (whose checks grow as n log n in the keys a piece spans, the scan's as n²).
const SCAN_AT_MOST: usize = 16;

/// The share of the size the closed form holds the keys inside a piece to: the end it
/// finds is then checked with the whole size, and the rest covers what the model leaves out
/// (the end's value rounded to f32; for a rotation, slerp's arcs taken by their chords).
const MODEL_SHARE: f64 = 0.99;

/// The share of the size by which slerp may stray from a rotation's chord before a piece
/// is left to the search over keys: the closed form takes slerp by the chord, and would
/// end long turns early.
const STRAY_SHARE: f64 = 0.05;

/// The playback's velocity w = V + C λ as the end of a piece from A moves along a
/// segment from P at time t_g.
#[derive(Clone, Copy)]
struct Line<const D: usize> {
    a: [f64; D],
    p: [f64; D],
    v: [f64; D],
    c: [f64; D],
    tg: f64,
}

impl<const D: usize> Line<D> {
    /// Slerp's bend ([`crate::curve::Chord`]) for a piece from time `ts` ending at
    /// λ = `near` (0 but for rotations): slerp's point at u lies (all but) in the
    /// direction of the chord's at u + bend·u(1 − u)(1 − 2u).
    #[inline(always)]
    fn bend(&self, path: TargetPath, ts: f64, near: f64) -> f64 {
        if path != TargetPath::Rotation {
            return 0.0;
        }
        let end: [f64; D] =
            std::array::from_fn(|i| self.p[i] + self.v[i] * (1.0 / near + ts - self.tg));
        (1.0 - (dot(&self.a, &end) / dot(&end, &end).sqrt()).abs().min(1.0)) / 3.0
    }
}

/// How far a piece may reach into a segment, by the closed form.
enum Reach {
    /// Not past the segment's first key.
    Key,
    /// To this time inside the segment.
    Time(f64),
    /// Past its end (to the next key, at least).
    Past,
}

/// The greatest f32 at or below `t`.
fn f32_at_most(t: f64) -> f32 {
    let t32 = t as f32;
    if f64::from(t32) > t {
        t32.next_down()
    } else {
        t32
    }
}

/// Where a piece starts: its time, its value as written, and the segment it lies in (the
/// first key after it is `segment + 1`).
#[derive(Clone, Copy)]
struct Start<const D: usize> {
    time: f64,
    value: [f64; D],
    segment: usize,
}

/// The curve's keys from `first` to before `end`, as the points a piece is checked at.
struct KeysInside<'a, const D: usize> {
    times: &'a [f64],
    values: &'a [f64],
    first: usize,
    end: usize,
}

impl<const D: usize> PointsInside<D> for KeysInside<'_, D> {
    #[inline(always)]
    fn any(&self, mut off: impl FnMut(f64, [f64; D]) -> bool) -> bool {
        (self.first..self.end)
            .rev()
            .any(|k| off(self.times[k], element(self.values, k)))
    }
}

/// `value` as written: each component rounded to f32.
#[inline(always)]
fn written<const D: usize>(value: [f64; D]) -> [f64; D] {
    value.map(|x| f64::from(x as f32))
}

/// The greedy choice over one curve of `D` components.
struct Search<'c, 'a, const D: usize> {
    curve: &'c Curve<'a>,
    path: TargetPath,
    size: f64,
    /// For a rotation: tan² of the largest angle between quaternions the model allows.
    tan_sq: f64,
}

impl<'c, 'a, const D: usize> Search<'c, 'a, D> {
    fn new(curve: &'c Curve<'a>, path: TargetPath, size: f64) -> Self {
        let tan = (MODEL_SHARE * size / DEGREES_PER_RADIAN_OF_HALF)
            .min(1.5)
            .tan();
        Search {
            curve,
            path,
            size,
            tan_sq: tan * tan,
        }
    }

    /// The key times kept, the curve's first and last among them.
    fn keys(&self) -> Vec<f32> {
        let (times, values) = (self.curve.keys.times, self.curve.keys.values);
        let last = times.len() - 1;
        let mut kept = vec![times[0] as f32];
        let mut start = Start {
            time: times[0],
            value: written(element(values, 0)),
            segment: 0,
        };
        while start.segment < last {
            start = self.scan(&start).unwrap_or_else(|| {
                let good = self.farthest_key(&start);
                match (good < last).then(|| self.beyond(&start, good)).flatten() {
                    Some(end) => end,
                    None => self.at_key(good),
                }
            });
            kept.push(start.time as f32);
        }
        kept
    }

    /// A piece's start at key `k`.
    fn at_key(&self, k: usize) -> Start<D> {
        Start {
            time: self.curve.keys.times[k],
            value: written(element(self.curve.keys.values, k)),
            segment: k,
        }
    }

    /// The end of a piece from `start` by the closed form alone, segment after segment
    /// while it reaches past the segment's end, up to [`SCAN_AT_MOST`] of them, then
    /// checked; `None` where the check fails or the scan goes on too long, for the search
    /// over keys to decide.
    fn scan(&self, start: &Start<D>) -> Option<Start<D>> {
        let times = self.curve.keys.times;
        let last = times.len() - 1;
        let first = start.segment + 1;
        let mut good = first;
        while good < last {
            if good - first >= SCAN_AT_MOST {
                return None;
            }
            match self.reach(start, good) {
                Reach::Past => good += 1,
                Reach::Key => break,
                Reach::Time(t) => {
                    return self
                        .end_in_segment(start, good, t)
                        .filter(|end| self.short(start, end));
                }
            }
        }
        let end = self.at_key(good);
        (self.short(start, &end) && self.fits(start, end.value, end.time, good)).then_some(end)
    }

    /// Whether the closed form may be trusted with the end of a piece from `start` to
    /// `end`: always but for a rotation whose slerp may stray from the chord that stands in
    /// for it ([`Chord::stray`]) by more than [`STRAY_SHARE`] of the size.
    fn short(&self, start: &Start<D>, end: &Start<D>) -> bool {
        self.path != TargetPath::Rotation
            || Chord::between(&start.value, &end.value).is_some_and(|chord| {
                chord.stray() * DEGREES_PER_RADIAN_OF_HALF <= STRAY_SHARE * self.size
            })
    }

    /// The piece from `start` ending at time `t` (rounded down to f32) of segment
    /// `segment`, where it lies after the segment's first key and fits.
    fn end_in_segment(&self, start: &Start<D>, segment: usize, t: f64) -> Option<Start<D>> {
        let times = self.curve.keys.times;
        let tried =
            f32_at_most(t.min(times[segment + 1])).min((times[segment + 1] as f32).next_down());
        if tried <= times[segment] as f32 {
            return None;
        }
        let time = f64::from(tried);
        let mut value = [0.0; D];
        self.curve.eval_near(segment, time, &mut value);
        let value = written(value);
        self.fits(start, value, time, segment + 1).then_some(Start {
            time,
            value,
            segment,
        })
    }

    /// Whether the piece from `start` to `end` at `time` fits, checked at the keys from
    /// the first after `start` to before `inside_end`.
    fn fits(&self, start: &Start<D>, end: [f64; D], time: f64, inside_end: usize) -> bool {
        let piece = Piece {
            path: self.path,
            ends: (start.value, end),
            times: (start.time, time),
            limit: self.size * self.size,
            by_chord: true,
        };
        piece.fits(&KeysInside {
            times: self.curve.keys.times,
            values: self.curve.keys.values,
            first: start.segment + 1,
            end: inside_end,
        })
    }

    /// The farthest key a piece from `start` may end at, by doubling the reach and then
    /// halving the gap to the first that does not fit.
    fn farthest_key(&self, start: &Start<D>) -> usize {
        let (times, values) = (self.curve.keys.times, self.curve.keys.values);
        // (The first key after the start has no key inside, so it fits.)
        farthest_fitting(start.segment, times.len() - 1, |e| {
            self.fits(start, written(element(values, e)), times[e], e)
        })
    }

    /// The end of a piece from `start` past key `good` (where one fits) and before the
    /// next (where none does): the farthest the closed form finds, checked; half way there
    /// where that fails; `None` where neither fits or the closed form finds no room.
    fn beyond(&self, start: &Start<D>, good: usize) -> Option<Start<D>> {
        let times = self.curve.keys.times;
        let proposed = match self.reach(start, good) {
            Reach::Key => return None,
            Reach::Past => times[good + 1],
            Reach::Time(t) => t,
        };
        self.end_in_segment(start, good, proposed).or_else(|| {
            let half = (times[good] + proposed.min(times[good + 1])) / 2.0;
            self.end_in_segment(start, good, half)
        })
    }

    /// How far in segment `good` (after key `good`) the playback from `start` may end
    /// with every key from the first after `start` to `good` within the size, by the
    /// closed form of the module's doc.
    fn reach(&self, start: &Start<D>, good: usize) -> Reach {
        let times = self.curve.keys.times;
        let (ts, tg, tn) = (start.time, times[good], times[good + 1]);
        let (known, past) = (1.0 / (tg - ts), 1.0 / (tn - ts));
        let time = |lowest: f64| Reach::Time(ts + 1.0 / lowest.max(past));
        let line = self.line(start, good);
        if self.holds_at(start, good, &line, past) {
            return Reach::Past;
        }
        if self.path != TargetPath::Rotation {
            return match self.lowest_near(start, good, &line, known) {
                None => Reach::Key,
                Some(lowest) => time(lowest),
            };
        }
        // Slerp's bend depends on where the piece ends: taken for an end at the segment's
        // start, then where the end was found.
        let Some(first) = self.lowest_near(start, good, &line, known) else {
            return Reach::Key;
        };
        let first = first.max(past);
        time(self.lowest_near(start, good, &line, first).unwrap_or(first))
    }

    /// Whether the playback from `start` ending in segment `good` at λ holds every key
    /// from the first after `start` to `good` within the size, by the closed form's model
    /// ([`Search::lowest_near`] at λ alone).
    fn holds_at(&self, start: &Start<D>, good: usize, line: &Line<D>, lambda: f64) -> bool {
        let Line { a, v, c, .. } = *line;
        let w: [f64; D] = std::array::from_fn(|i| v[i] + c[i] * lambda);
        let size = self.size * MODEL_SHARE;
        for (tau, on) in self.keys_inside(start, good, line, lambda) {
            let x: [f64; D] = std::array::from_fn(|i| a[i] + tau * w[i]);
            let off: [f64; D] = std::array::from_fn(|i| x[i] - on[i]);
            let holds = match self.path {
                TargetPath::Translation => dot(&off, &off) <= size * size,
                TargetPath::Scale => (0..D).all(|i| {
                    off[i].abs()
                        <= if on[i] != 0.0 {
                            size * on[i].abs()
                        } else {
                            size
                        }
                }),
                TargetPath::Weights | TargetPath::Pointer => off.iter().all(|o| o.abs() <= size),
                TargetPath::Rotation => {
                    // Inside the cone: across `on` at most tan times along it.
                    let along = dot(&x, &on);
                    let (xx, oo) = (dot(&x, &x), dot(&on, &on));
                    xx * oo - along * along <= self.tan_sq * along * along
                }
            };
            if !holds {
                return false;
            }
        }
        true
    }

    /// The line the playback's velocity moves on as the end of a piece from `start`
    /// moves along segment `good`.
    fn line(&self, start: &Start<D>, good: usize) -> Line<D> {
        let (times, values) = (self.curve.keys.times, self.curve.keys.values);
        let ts = start.time;
        let (tg, tn) = (times[good], times[good + 1]);
        let a = start.value;
        let rotation = self.path == TargetPath::Rotation;
        let mut p: [f64; D] = element(values, good);
        let mut q: [f64; D] = element(values, good + 1);
        // Slerp's shorter ways round: from the start to the segment, along the segment.
        if rotation && dot(&a, &p) < 0.0 {
            p = p.map(|x| -x);
        }
        if rotation && dot(&p, &q) < 0.0 {
            q = q.map(|x| -x);
        }
        let per_second = 1.0 / (tn - tg);
        let v: [f64; D] = std::array::from_fn(|c| (q[c] - p[c]) * per_second);
        let c: [f64; D] = std::array::from_fn(|i| p[i] - a[i] - v[i] * (tg - ts));
        Line { a, p, v, c, tg }
    }

    /// The lowest λ, from `near` down, at which the playback from `start` ending in
    /// segment `good` holds every key from the first after `start` to `good` within the
    /// size, with slerp's bend taken for an end at λ = `near` (`past`, the λ of the
    /// segment's end, where it holds there too); `None` where it does not hold at `near`.
    fn lowest_near(&self, start: &Start<D>, good: usize, line: &Line<D>, near: f64) -> Option<f64> {
        let Line { a, v, c, .. } = *line;
        let past = 1.0 / (self.curve.keys.times[good + 1] - start.time);
        let mut lowest = f64::NEG_INFINITY;
        for (tau, on) in self.keys_inside(start, good, line, near) {
            let alpha: [f64; D] = std::array::from_fn(|i| a[i] + tau * v[i]);
            let beta: [f64; D] = c.map(|x| tau * x);
            lowest = lowest.max(self.lowest_lambda(alpha, beta, on, (past, near))?);
        }
        Some(lowest)
    }

    /// The keys inside a piece from `start` ending in segment `good` (from the first after
    /// `start` to `good`): each one's τ (its time from the start, moved by slerp's bend for
    /// an end at λ = `near`) and its value.
    #[inline(always)]
    fn keys_inside<'s>(
        &'s self,
        start: &Start<D>,
        good: usize,
        line: &Line<D>,
        near: f64,
    ) -> impl Iterator<Item = (f64, [f64; D])> + 's {
        let (times, values) = (self.curve.keys.times, self.curve.keys.values);
        let (ts, first) = (start.time, start.segment + 1);
        let bend = line.bend(self.path, ts, near);
        times[first..=good]
            .iter()
            .zip(values[first * D..].chunks_exact(D))
            .map(move |(&tk, on)| {
                let u = (tk - ts) * near;
                let tau = tk - ts + bend * u * (1.0 - u) * (1.0 - 2.0 * u) / near;
                (tau, on.try_into().expect("D components"))
            })
    }

    /// The lowest λ of the interval around `known` in which the playback at a key,
    /// α + β λ, stays within the size of the curve's value `on` there, or `past` where
    /// that holds at `past` too (the interval then spans the segment); `None` where it does
    /// not hold at `known`.
    fn lowest_lambda(
        &self,
        alpha: [f64; D],
        beta: [f64; D],
        on: [f64; D],
        (past, known): (f64, f64),
    ) -> Option<f64> {
        let size = self.size * MODEL_SHARE;
        let off: [f64; D] = std::array::from_fn(|i| alpha[i] - on[i]);
        match self.path {
            // A ball: |off + β λ|² ≤ size².
            TargetPath::Translation => lower_end(
                dot(&beta, &beta),
                2.0 * dot(&off, &beta),
                dot(&off, &off) - size * size,
                (past, known),
            ),
            // A box: |off_c + β_c λ| ≤ size (scaled by the curve's component for a ratio).
            TargetPath::Scale | TargetPath::Weights | TargetPath::Pointer => (0..D)
                .map(|i| {
                    let r = match self.path == TargetPath::Scale && on[i] != 0.0 {
                        true => size * on[i].abs(),
                        false => size,
                    };
                    lower_end(
                        beta[i] * beta[i],
                        2.0 * off[i] * beta[i],
                        off[i] * off[i] - r * r,
                        (past, known),
                    )
                })
                .try_fold(f64::NEG_INFINITY, |lowest, end| Some(lowest.max(end?))),
            // A cone around `on` (its sign towards the playback): the component of
            // α + β λ across `on` at most tan(half the angle) times the one along it.
            TargetPath::Rotation => {
                let on = match dot(&on, &alpha) < 0.0 {
                    true => on.map(|x| -x),
                    false => on,
                };
                let (alpha_on, beta_on) = (dot(&alpha, &on), dot(&beta, &on));
                // Not on the cone's side at `known`: nothing known; not at `past`: `past`
                // cannot count as inside (NaN: no shortcut).
                if alpha_on + beta_on * known <= 0.0 {
                    return None;
                }
                let past = match alpha_on + beta_on * past > 0.0 {
                    true => past,
                    false => f64::NAN,
                };
                let across = |x: &[f64; D], along: f64| -> [f64; D] {
                    std::array::from_fn(|i| x[i] - along * on[i])
                };
                let (alpha_x, beta_x) = (across(&alpha, alpha_on), across(&beta, beta_on));
                let t2 = self.tan_sq;
                lower_end(
                    dot(&beta_x, &beta_x) - t2 * beta_on * beta_on,
                    2.0 * (dot(&alpha_x, &beta_x) - t2 * alpha_on * beta_on),
                    dot(&alpha_x, &alpha_x) - t2 * alpha_on * alpha_on,
                    (past, known),
                )
            }
        }
    }
}

/// The dot product of two values.
#[inline(always)]
fn dot<const D: usize>(x: &[f64; D], y: &[f64; D]) -> f64 {
    (0..D).map(|i| x[i] * y[i]).sum()
}

/// The lower end of the interval around `known` where g(λ) = a λ² + b λ + c ≤ 0, a
/// convex set's on a line: `past` where g(past) ≤ 0 too and no root lies between (`past` <
/// `known`; NaN: not looked at), −∞ where it reaches down without end; `None` where
/// g(known) > 0.
fn lower_end(a: f64, b: f64, c: f64, (past, known): (f64, f64)) -> Option<f64> {
    let g = |x: f64| (a * x + b) * x + c;
    let at_known = g(known);
    if at_known.is_nan() || at_known > 0.0 {
        return None;
    }
    // Both on one side of the vertex where g bends down (two rays hold, one each side).
    let one_side = a >= 0.0 || (past + b / (2.0 * a)) * (known + b / (2.0 * a)) > 0.0;
    if one_side && g(past) <= 0.0 {
        return Some(past);
    }
    if a == 0.0 {
        // A line: rising (or flat), it holds all the way down.
        return Some(if b < 0.0 { -c / b } else { f64::NEG_INFINITY });
    }
    let discriminant = b * b - 4.0 * a * c;
    if discriminant < 0.0 {
        // No root: g ≤ 0 everywhere (a < 0 here: a > 0 cannot hold at `known`).
        return Some(f64::NEG_INFINITY);
    }
    // The roots, without the cancellation of −b ± √D.
    let half = -0.5 * (b + b.signum() * discriminant.sqrt());
    let (r1, r2) = (half / a, if half != 0.0 { c / half } else { 0.0 });
    let (low, high) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
    Some(if a > 0.0 {
        // Holds between the roots.
        low.min(known)
    } else if known >= high {
        // Holds outside them: from the higher up.
        high
    } else {
        f64::NEG_INFINITY
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::{Keys, Shape, Space};
    use crate::rng::SplitMix64;

    #[test]
    fn the_lower_end_bounds_the_interval_around_the_known_point() {
        let mut n = SplitMix64::new(7);
        for _ in 0..20_000 {
            let mut r = || 4.0 * n.next_f64() - 2.0;
            let (a, b, c) = (r(), r(), r());
            let (past, known) = (r().min(0.0) - 0.1, r().max(0.0) + 0.1);
            let g = |x: f64| a * x * x + b * x + c;
            let end = lower_end(a, b, c, (past, known));
            let Some(end) = end else {
                assert!(g(known) > 0.0);
                continue;
            };
            // On a fine grid from `known` down: g ≤ 0 above the end (to `past` where the
            // end is `past` or below), and g > 0 just below it where it lies between.
            let steps = 2000;
            let below_end = |x: f64| x < end - 1e-9 * (1.0 + end.abs());
            for s in 0..=steps {
                let x = known + (past - known) * f64::from(s) / f64::from(steps);
                if !below_end(x) {
                    assert!(g(x) <= 1e-12, "{a} {b} {c}: g({x}) > 0 above the end {end}");
                }
            }
            if end > past && end < known {
                let x = end - 1e-6 * (1.0 + end.abs());
                assert!(g(x) > 0.0, "{a} {b} {c}: the end {end} is not the lowest");
            }
        }
    }

    /// A LINEAR curve of `dim` components at `times`.
    fn curve<'a>(times: &'a [f64], values: &'a [f64], dim: usize, path: TargetPath) -> Curve<'a> {
        let space = match path {
            TargetPath::Rotation => Space::Quaternion,
            _ => Space::Vector,
        };
        let keys = Keys {
            times,
            values,
            dim,
            space,
        };
        Curve::new(keys, Shape::Linear)
    }

    /// The curve's value at t, independently: lerp between its keys (slerp, the shorter
    /// way, for rotations).
    fn on_curve(times: &[f64], values: &[f64], dim: usize, path: TargetPath, t: f64) -> Vec<f64> {
        let k = times.partition_point(|&x| x <= t).clamp(1, times.len() - 1) - 1;
        let u = ((t - times[k]) / (times[k + 1] - times[k])).clamp(0.0, 1.0);
        let (p, q) = (
            &values[k * dim..(k + 1) * dim],
            &values[(k + 1) * dim..(k + 2) * dim],
        );
        between(p, q, u, path)
    }

    /// lerp from `p` to `q` at u, or slerp by its textbook formula for rotations.
    fn between(p: &[f64], q: &[f64], u: f64, path: TargetPath) -> Vec<f64> {
        if path != TargetPath::Rotation {
            return p.iter().zip(q).map(|(a, b)| a + (b - a) * u).collect();
        }
        let d: f64 = p.iter().zip(q).map(|(a, b)| a * b).sum();
        let (sign, d) = if d < 0.0 { (-1.0, -d) } else { (1.0, d) };
        let angle = d.min(1.0).acos();
        let (w0, w1) = if angle < 1e-9 {
            (1.0 - u, u)
        } else {
            (
                ((1.0 - u) * angle).sin() / angle.sin(),
                (u * angle).sin() / angle.sin(),
            )
        };
        p.iter()
            .zip(q)
            .map(|(a, b)| w0 * a + sign * w1 * b)
            .collect()
    }

    /// The error of `played` against `on`, by each path's textbook formula: a distance,
    /// the angle between two rotations in degrees, the largest relative difference of a
    /// component (scale) or the largest difference (weights).
    fn error(path: TargetPath, played: &[f64], on: &[f64]) -> f64 {
        match path {
            TargetPath::Translation => played
                .iter()
                .zip(on)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt(),
            TargetPath::Rotation => {
                let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
                let d: f64 = played.iter().zip(on).map(|(a, b)| a * b).sum();
                let cos = (d.abs() / (norm(played) * norm(on))).min(1.0);
                2.0 * cos.acos().to_degrees()
            }
            TargetPath::Scale => played
                .iter()
                .zip(on)
                .map(|(a, b)| (a - b).abs() / b.abs())
                .fold(0.0, f64::max),
            _ => played
                .iter()
                .zip(on)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max),
        }
    }

    /// Hard curves of each path: fast turns, near-constant noise and long straight runs,
    /// `n` keys at jittered times.
    fn hard_curves(path: TargetPath, n: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
        let dim = if path == TargetPath::Rotation { 4 } else { 3 };
        let mut r = SplitMix64::new(seed);
        let times: Vec<f64> = {
            let mut t = 0.0;
            (0..n)
                .map(|_| {
                    let now = f64::from(t as f32);
                    t += 1.0 / 30.0 * (0.7 + 0.6 * r.next_f64());
                    now
                })
                .collect()
        };
        let mut curves = Vec::new();
        for kind in 0..3 {
            let mut values = Vec::with_capacity(n * dim);
            let mut x = vec![0.0; 3];
            let mut velocity = vec![0.0; 3];
            for k in 0..n {
                match kind {
                    // Fast turns: the velocity redrawn every few keys.
                    0 => {
                        if k % 5 == 0 {
                            velocity = (0..3).map(|_| r.next_f64() - 0.5).collect();
                        }
                        for (x, v) in x.iter_mut().zip(&velocity) {
                            *x += 0.3 * v;
                        }
                    }
                    // Near-constant noise.
                    1 => x = (0..3).map(|_| 1e-4 * (r.next_f64() - 0.5)).collect(),
                    // A long straight run in time, a bend, then another.
                    _ => {
                        let (t, bend) = (times[k], times[n / 2]);
                        let along = if t < bend { t } else { bend - 2.0 * (t - bend) };
                        x = vec![0.3 * along, -0.1 * along, 0.05 * along];
                    }
                }
                match path {
                    // A straight run: about one axis, at a steady speed.
                    TargetPath::Rotation if kind == 2 => {
                        let half = x[0];
                        let w = [0.6 * half.sin(), 0.0, 0.8 * half.sin(), half.cos()];
                        values.extend(w.iter().map(|&a| f64::from(a as f32)));
                    }
                    TargetPath::Rotation => {
                        // Small angles: a vector part of x, normalized.
                        let w = [x[0] * 0.5, x[1] * 0.5, x[2] * 0.5, 1.0];
                        let norm = w.iter().map(|a| a * a).sum::<f64>().sqrt();
                        values.extend(w.iter().map(|a| f64::from((a / norm) as f32)));
                    }
                    // Positive, as a scale must stay for its error to be largest at a key
                    // (`probes_needed`).
                    TargetPath::Scale if kind == 2 => {
                        values.extend(x.iter().map(|a| f64::from((5.0 + a) as f32)))
                    }
                    TargetPath::Scale => {
                        values.extend(x.iter().map(|a| f64::from((0.5 * a).exp() as f32)))
                    }
                    _ => values.extend(x.iter().map(|&a| f64::from(a as f32))),
                }
            }
            curves.push((times.clone(), values));
        }
        curves
    }

    /// The greatest error of the playback from keys at `kept` against the curve, at the
    /// curve's keys and 40 points between every two, and the ends' values written in f32.
    fn greatest_error(
        times: &[f64],
        values: &[f64],
        dim: usize,
        path: TargetPath,
        kept: &[f32],
    ) -> f64 {
        let written = |t: f64| -> Vec<f64> {
            on_curve(times, values, dim, path, t)
                .iter()
                .map(|&v| f64::from(v as f32))
                .collect()
        };
        let mut greatest: f64 = 0.0;
        for w in kept.windows(2) {
            let (ta, tb) = (f64::from(w[0]), f64::from(w[1]));
            let (a, b) = (written(ta), written(tb));
            let first = times.partition_point(|&t| t <= ta).saturating_sub(1);
            let last = times.partition_point(|&t| t < tb);
            for k in first..last.min(times.len() - 1) {
                for s in 0..=40 {
                    let t = times[k] + (times[k + 1] - times[k]) * f64::from(s) / 40.0;
                    if t <= ta || t >= tb {
                        continue;
                    }
                    let played = between(&a, &b, (t - ta) / (tb - ta), path);
                    let on = on_curve(times, values, dim, path, t);
                    greatest = greatest.max(error(path, &played, &on));
                }
            }
        }
        greatest
    }

    #[test]
    fn pieces_stay_within_the_size_between_keys_on_hard_curves() {
        for (path, size) in [
            (TargetPath::Translation, 1e-3),
            (TargetPath::Translation, 1e-5),
            (TargetPath::Rotation, 0.1),
            (TargetPath::Rotation, 0.01),
            (TargetPath::Scale, 1e-3),
        ] {
            let dim = if path == TargetPath::Rotation { 4 } else { 3 };
            for (kind, (times, values)) in hard_curves(path, 600, 11).iter().enumerate() {
                let curve = curve(times, values, dim, path);
                let kept = linear_keys(&curve, path, size, false).unwrap();
                assert_eq!(kept[0], times[0] as f32);
                assert_eq!(*kept.last().unwrap(), times[times.len() - 1] as f32);
                assert!(kept.windows(2).all(|w| w[0] < w[1]));
                let greatest = greatest_error(times, values, dim, path, &kept);
                // Largest at a key for a distance or a component; all but for an angle.
                let allowed = match path {
                    TargetPath::Rotation => size * 1.001,
                    _ => size * (1.0 + 1e-9),
                };
                assert!(
                    greatest <= allowed,
                    "{path:?} {size} curve {kind}: {greatest} over, {} keys",
                    kept.len()
                );
                // Keys are dropped where the curve allows: the near-constant noise and the
                // straight runs at the coarser sizes.
                if kind > 0 && size >= 1e-3 {
                    assert!(
                        kept.len() < 20,
                        "{path:?} curve {kind}: {} keys {kept:?}",
                        kept.len()
                    );
                }
            }
        }
    }

    /// A sine sampled densely: the greedy choice of ends anywhere needs fewer keys than
    /// that of the candidates 1/16 of a segment apart, and not many more than a chord's
    /// bound allows.
    #[test]
    fn a_smooth_curve_needs_near_the_fewest_keys() {
        let n = 2001;
        let times: Vec<f64> = (0..n).map(|k| f64::from(k as f32 / 100.0)).collect();
        let values: Vec<f64> = times.iter().map(|t| f64::from(t.sin() as f32)).collect();
        let tolerance = 1e-3;
        let line = curve(&times, &values, 1, TargetPath::Weights);
        let kept = linear_keys(&line, TargetPath::Weights, tolerance, false).unwrap();
        // sin'' <= 1: a chord of length h strays h²/8 at most, so about 20 / sqrt(8e-3)
        // ≈ 224 keys at the least.
        assert!(kept.len() < 260, "{} keys", kept.len());
        let greatest = greatest_error(&times, &values, 1, TargetPath::Weights, &kept);
        assert!(greatest <= tolerance * (1.0 + 1e-9), "{greatest}");
        // Every key kept with `every_key`.
        let every = linear_keys(&line, TargetPath::Weights, tolerance, true).unwrap();
        assert_eq!(every.len(), n);
    }
}
