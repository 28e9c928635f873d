//! Error-bounded baking (`--tolerance`): of the samples a rule would take, the fewest LINEAR
//! keys whose playback stays within a tolerance of the method's curve everywhere between
//! them, not only at the keys.
//!
//! The keys are chosen greedily: from each key, the farthest candidate whose lerp (slerp for
//! rotations) from it stays within the tolerance, found by doubling the reach and then
//! halving the gap to the first that does not, so that a channel of m candidates costs
//! O(m log m) checks of pieces whose lengths sum to O(m log m) candidates. Each check compares
//! the playback with the curve at every candidate inside the piece and at [`PROBES`] points
//! of the curve inside every gap between candidates (computed once), against the values
//! the bake then writes, to the bit (a rotation's piece first against the chord between
//! its ends, which settles most without slerp's trigonometry:
//! [`Piece::by_chord`]). The report's `baking_error` then measures the written
//! keys as it measures any bake, exactly where the curve is LINEAR; where it finds a piece
//! over (its largest error between the points checked), the keys are chosen again with a
//! share of the tolerance. Keys anywhere on a LINEAR curve need no candidates:
//! [`super::farthest_end`] finds each piece's end in closed form and checks it with
//! [`Piece::fits`].

use serde::Serialize;

use crate::asset::track::TargetPath;
use crate::curve::{Chord, Curve, SlerpArc};
use crate::measure::DEGREES_PER_RADIAN_OF_HALF;

/// The share of the tolerance a piece may use when keys are chosen, where the curve bends
/// between candidates: the probes see it at [`PROBES`] points a gap, and its largest
/// error may fall between them. (The keys chosen are then measured, and chosen again with
/// a share lowered for the whole channel where they are over: a share a little under 1
/// spares most such channels that, and the keys it costs.)
pub(crate) const MARGIN: f64 = 0.995;

/// The share of the tolerance that pieces of `curve` may use: all of it where the curve is
/// LINEAR (between candidates the playback and the curve are then single lerps or slerp
/// arcs, whose difference is largest, or all but, at the points checked), else [`MARGIN`].
pub(crate) fn margin(curve: &Curve<'_>) -> f64 {
    match curve.shape {
        crate::curve::Shape::Linear => 1.0,
        _ => MARGIN,
    }
}

/// The largest error allowed per path, in each path's report units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerance {
    /// Scene units.
    pub translation: f64,
    /// Degrees.
    pub rotation: f64,
    /// Ratio.
    pub scale: f64,
    /// Weight.
    pub weights: f64,
    /// A pointer's value (`pointer=V`): the largest difference of a component.
    pub pointer: f64,
    /// `world=D`: every node's world-space error within D scene units; the paths' values
    /// are then found per channel (weights keep theirs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<f64>,
    /// The shell distance of the world-space error (`--shell`), scene units; `None`: 1 %
    /// of the skeleton's extent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shell: Option<f64>,
}

impl Default for Tolerance {
    /// 0.1 mm (for a scene in metres), 0.1°, 0.1 % and 0.001: no looser than gltfpack's.
    fn default() -> Self {
        Tolerance {
            translation: 1e-4,
            rotation: 0.1,
            scale: 1e-3,
            weights: 1e-3,
            pointer: 1e-3,
            world: None,
            shell: None,
        }
    }
}

impl Tolerance {
    /// The tolerance of `path`.
    pub fn of(&self, path: TargetPath) -> f64 {
        match path {
            TargetPath::Translation => self.translation,
            TargetPath::Rotation => self.rotation,
            TargetPath::Scale => self.scale,
            TargetPath::Weights => self.weights,
            TargetPath::Pointer => self.pointer,
        }
    }

    /// The defaults with the paths named in `spec` (`translation=X,rotation=DEG,...`, empty
    /// for the defaults alone) set.
    pub fn parse(spec: &str) -> Result<Tolerance, String> {
        let mut tolerance = Tolerance::default();
        for part in spec.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (name, value) = part
                .split_once('=')
                .ok_or_else(|| format!("{part:?}: PATH=VALUE expected"))?;
            let value: f64 = value
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("{part:?}: the tolerance must be a number above 0"))?;
            match name {
                "translation" => tolerance.translation = value,
                "rotation" => tolerance.rotation = value,
                "scale" => tolerance.scale = value,
                "weights" => tolerance.weights = value,
                "pointer" => tolerance.pointer = value,
                "world" => tolerance.world = Some(value),
                _ => {
                    return Err(format!(
                        "{name:?}: one of translation, rotation, scale, weights, pointer, world"
                    ))
                }
            }
        }
        Ok(tolerance)
    }
}

/// Points of `curve` inside each gap between two candidates, where the playback between
/// chosen keys is checked besides the candidates themselves: [`PROBES`] a gap, at equal
/// steps of its time.
pub(crate) const PROBES: usize = 3;

/// Whether the playback between candidates at `times` must be checked inside their gaps
/// too. Not where `curve` is LINEAR and `times` hold every key (so each gap lies inside one
/// segment, where the curve is a straight line or one slerp arc) and the path's error
/// along a piece is largest at its ends: a distance or a largest component (translation,
/// weights, pointer), whose error is linear across a gap; a scale ratio where no component
/// of the curve changes sign inside a segment (the ratio of two linear functions is
/// monotone where the divisor keeps its sign); and a rotation, whose angle between two
/// slerp arcs is all but linear across a segment (what little it bends, the measure of the
/// chosen keys sees: it looks at each piece's middle too).
pub(crate) fn probes_needed(
    curve: &Curve<'_>,
    path: TargetPath,
    times_hold_every_key: bool,
) -> bool {
    let keeps_sign = || {
        let (values, dim) = (curve.keys.values, curve.keys.dim);
        values
            .chunks_exact(dim)
            .zip(values.chunks_exact(dim).skip(1))
            .all(|(a, b)| a.iter().zip(b).all(|(x, y)| x * y > 0.0))
    };
    let ends_bound = path != TargetPath::Scale || keeps_sign();
    !(ends_bound && times_hold_every_key && matches!(curve.shape, crate::curve::Shape::Linear))
}

/// The curve at [`PROBES`] points inside every gap of `times`: their times and values
/// (`dim` each), gap after gap.
pub(crate) fn probes(curve: &Curve<'_>, times: &[f32]) -> (Vec<f64>, Vec<f64>) {
    let dim = curve.dim();
    let gaps = times.len().saturating_sub(1);
    let (mut at, mut values) = (
        Vec::with_capacity(gaps * PROBES),
        vec![0.0; gaps * PROBES * dim],
    );
    let mut seg = 0;
    for (g, gap) in times.windows(2).enumerate() {
        let (t0, t1) = (f64::from(gap[0]), f64::from(gap[1]));
        for p in 0..PROBES {
            let t = t0 + (t1 - t0) * (p + 1) as f64 / (PROBES + 1) as f64;
            let k = g * PROBES + p;
            let keys = curve.keys.times;
            while seg + 2 < keys.len() && keys[seg + 1] <= t {
                seg += 1;
            }
            curve.eval_near(seg, t, &mut values[k * dim..(k + 1) * dim]);
            at.push(t);
        }
    }
    (at, values)
}

/// The candidates of a channel and the curve between them, as the key choice reads them.
#[derive(Clone, Copy)]
pub(crate) struct Candidates<'a> {
    /// The curve's path (the units of the tolerance) and its space (slerp for rotations).
    pub path: TargetPath,
    pub dim: usize,
    pub times: &'a [f32],
    /// `dim` values a candidate: the curve's, as they will be written (the ends of a
    /// piece).
    pub values: &'a [f32],
    /// Where set, the curve's own values at the candidates, that a piece's playback is
    /// held to inside it, where `values` are rounded further (to 16 bits): the rounding of
    /// a point the piece passes over is not the playback's error.
    /// ([`Candidates::with_reference`]; else `values` are both.)
    pub reference: Option<&'a [f32]>,
    /// [`probes`] of the curve; none where the candidates' own points bound the error
    /// ([`probes_needed`]).
    pub probe_times: &'a [f64],
    pub probe_values: &'a [f64],
    /// The share of the tolerance a piece may use ([`margin`] at first, less where a
    /// choice is made again).
    pub margin: f64,
    /// Where set, the only candidates a piece is checked at (and no probes): the keys of
    /// a curve that is a straight line between them ([`Candidates::with_corners`]).
    pub corners: Option<&'a Corners>,
    /// Whether a rotation's pieces are settled by their chord where it can
    /// ([`Piece::by_chord`]; always, but where a test compares the two).
    pub by_chord: bool,
}

/// Candidates a piece is checked at alone ([`Candidates::with_corners`]). The search reads
/// them from a cursor that follows the start of the pieces it checks, so that the corners
/// inside a piece are found near where the last were, in a few steps.
pub(crate) struct Corners {
    /// Increasing candidate indices.
    at: Vec<usize>,
    /// Where the first corner after the last piece's start is in `at`.
    cursor: std::cell::Cell<usize>,
}

impl Corners {
    /// The corners `at` (increasing candidate indices).
    pub(crate) fn new(at: Vec<usize>) -> Self {
        Corners {
            at,
            cursor: std::cell::Cell::new(0),
        }
    }

    /// The corners strictly between candidates `i` and `j` (`i < j`).
    fn inside(&self, i: usize, j: usize) -> &[usize] {
        let at = &self.at;
        // The first corner after `i`: from the cursor, which moves as `i` does.
        let mut lo = self.cursor.get().min(at.len());
        while lo > 0 && at[lo - 1] > i {
            lo -= 1;
        }
        while lo < at.len() && at[lo] <= i {
            lo += 1;
        }
        self.cursor.set(lo);
        // The corners from there below `j`: a window doubled until it ends at or past `j`,
        // then searched.
        let rest = &at[lo..];
        let mut window = 1;
        while window < rest.len() && rest[window - 1] < j {
            window *= 2;
        }
        let window = &rest[..window.min(rest.len())];
        &window[..window.partition_point(|&c| c < j)]
    }
}

impl<'a> Candidates<'a> {
    /// The candidates of a channel of `path`, `dim` values each, with the curve's `probes`
    /// and `margin`, the share of the tolerance its pieces may use.
    pub(crate) fn new(
        path: TargetPath,
        dim: usize,
        times: &'a [f32],
        values: &'a [f32],
        probes: &'a (Vec<f64>, Vec<f64>),
        margin: f64,
    ) -> Self {
        Candidates {
            path,
            dim,
            times,
            values,
            probe_times: &probes.0,
            probe_values: &probes.1,
            margin,
            reference: None,
            corners: None,
            by_chord: true,
        }
    }

    /// These candidates with the playback inside a piece held to `reference`, the curve's
    /// values at the candidates before `values` were rounded to 16 bits.
    pub(crate) fn with_reference(self, reference: &'a [f32]) -> Self {
        Candidates {
            reference: Some(reference),
            ..self
        }
    }

    /// These candidates with pieces checked at `corners` alone (increasing candidate
    /// indices): where the curve is a straight line (or a slerp arc) from each corner to the
    /// next and [`probes_needed`] says no probes are, the playback's error is linear (or all
    /// but) from corner to corner, and from a piece's end, where it is nought, to the
    /// first, so its size is largest at a corner.
    pub(crate) fn with_corners(self, corners: &'a Corners) -> Self {
        Candidates {
            corners: Some(corners),
            ..self
        }
    }

    /// Whether the playback (lerp, slerp for rotations) from candidate `i` to candidate `j`
    /// stays within its margin of `tolerance` of the curve at every candidate and probe
    /// between them. (The points are looked at from `j` back, where a piece that has grown
    /// too long fails first; the answer is the same in any order.)
    pub(crate) fn piece_fits(&self, i: usize, j: usize, tolerance: f64) -> bool {
        match self.dim {
            1 => self.components_fit::<1>(i, j, tolerance, 0),
            2 => self.components_fit::<2>(i, j, tolerance, 0),
            3 => self.components_fit::<3>(i, j, tolerance, 0),
            4 => self.components_fit::<4>(i, j, tolerance, 0),
            // Many morph weights, measured by their largest difference: the piece fits
            // where each weight's does.
            _ => {
                assert_eq!(
                    self.path,
                    TargetPath::Weights,
                    "only weights have > 4 components"
                );
                (0..self.dim).all(|c| self.components_fit::<1>(i, j, tolerance, c))
            }
        }
    }

    /// [`Candidates::piece_fits`] for the `D` components from `first` on of each value
    /// (all of them, but for many weights).
    fn components_fit<const D: usize>(
        &self,
        i: usize,
        j: usize,
        tolerance: f64,
        first: usize,
    ) -> bool {
        let dim = self.dim;
        let value = |values: &[f32], k: usize| -> [f64; D] {
            std::array::from_fn(|c| f64::from(values[k * dim + first + c]))
        };
        // A piece with no point inside to check (no corner where checked at corners alone,
        // else no candidate and no probe) fits: no arc to find.
        let inside = self.corners.map(|corners| corners.inside(i, j));
        let nothing_inside = match inside {
            Some(inside) => inside.is_empty(),
            None => j == i + 1 && self.probe_times.is_empty(),
        };
        if nothing_inside {
            return true;
        }
        let piece = Piece {
            path: self.path,
            ends: (value(self.values, i), value(self.values, j)),
            times: (f64::from(self.times[i]), f64::from(self.times[j])),
            // Squared sizes compared: the same order as the sizes', with no root taken.
            limit: (self.margin * tolerance).powi(2),
            by_chord: self.by_chord,
        };
        piece.fits(&CandidatesInside {
            candidates: self,
            i,
            j,
            first,
            inside,
        })
    }
}

/// The points a piece is checked at: each one's time and the curve's `D` components there.
pub(crate) trait PointsInside<const D: usize> {
    /// Whether `off` holds at some point. The points are looked at from the piece's end
    /// back, where a piece that has grown too long fails first; the answer is the same in
    /// any order.
    fn any(&self, off: impl FnMut(f64, [f64; D]) -> bool) -> bool;
}

/// The points a piece from candidate `i` to candidate `j` is checked at, of the `D`
/// components from `first` on: the corners `inside` it where given, else every candidate
/// and probe inside it.
struct CandidatesInside<'c, 'a> {
    candidates: &'c Candidates<'a>,
    i: usize,
    j: usize,
    first: usize,
    inside: Option<&'c [usize]>,
}

impl<const D: usize> PointsInside<D> for CandidatesInside<'_, '_> {
    #[inline(always)]
    fn any(&self, mut off: impl FnMut(f64, [f64; D]) -> bool) -> bool {
        let Candidates {
            dim, times, values, ..
        } = *self.candidates;
        let (i, j, first) = (self.i, self.j, self.first);
        let reference = self.candidates.reference.unwrap_or(values);
        let at = |k: usize| -> [f64; D] {
            std::array::from_fn(|c| f64::from(reference[k * dim + first + c]))
        };
        if let Some(inside) = self.inside {
            return inside
                .iter()
                .rev()
                .any(|&k| off(f64::from(times[k]), at(k)));
        }
        let (probe_times, probe_values) =
            (self.candidates.probe_times, self.candidates.probe_values);
        let probes = if probe_times.is_empty() { 0 } else { PROBES };
        for k in (i..j).rev() {
            for p in (0..probes).rev() {
                let q = k * PROBES + p;
                let on = std::array::from_fn(|c| probe_values[q * dim + first + c]);
                if off(probe_times[q], on) {
                    return true;
                }
            }
            if k > i && off(f64::from(times[k]), at(k)) {
                return true;
            }
        }
        false
    }
}

/// One piece of playback, as a check sees it: LINEAR (slerp for rotations) from `ends.0` at
/// `times.0` to `ends.1` at `times.1`, held to `limit`, a squared size in the path's units.
pub(crate) struct Piece<const D: usize> {
    pub path: TargetPath,
    pub ends: ([f64; D], [f64; D]),
    pub times: (f64, f64),
    pub limit: f64,
    /// Whether a rotation is settled by its chord where it can ([`Piece::by_chord`]).
    pub by_chord: bool,
}

impl<const D: usize> Piece<D> {
    /// The piece's parameter at time t.
    #[inline(always)]
    fn along(&self, t: f64) -> f64 {
        let (ti, tj) = self.times;
        ((t - ti) / (tj - ti)).clamp(0.0, 1.0)
    }

    /// Whether the playback stays within the limit of the curve at every point `inside`.
    #[inline(always)]
    pub(crate) fn fits(&self, inside: &impl PointsInside<D>) -> bool {
        if self.path == TargetPath::Rotation && self.by_chord {
            if let Some(fits) = self.by_chord(inside) {
                return fits;
            }
        }
        let (a, b) = &self.ends;
        // `slerp` is this arc's `eval`: the arc found once for the piece.
        let arc = (self.path == TargetPath::Rotation).then(|| SlerpArc::between(a, b));
        let play = |t: f64| -> [f64; D] {
            let u = self.along(t);
            match &arc {
                Some(arc) => arc.eval_fixed(a, b, u),
                None => std::array::from_fn(|c| a[c] + (b[c] - a[c]) * u),
            }
        };
        !inside
            .any(|t, on| crate::measure::difference_squared(self.path, &play(t), &on) > self.limit)
    }

    /// [`Piece::fits`] for a rotation, decided by the chord between the piece's ends
    /// instead of slerp's arc where that settles it (`None` where it does not): slerp's
    /// point at each u lies within [`Chord::stray`] of the chord's, so where the chord's
    /// angle to the curve is under the limit by more than that at every point, the arc's is
    /// under it too, and where it is over by more at some point, so is the arc's there. The
    /// chord needs no inverse cosine or sines; the angle to it, as to the arc, is that of
    /// any norm. A margin of 1e-9 of the limit covers the rounding of both. Tested equal to
    /// the arc's answer wherever it gives one.
    #[inline(always)]
    fn by_chord(&self, inside: &impl PointsInside<D>) -> Option<bool> {
        let (a, b) = &self.ends;
        let chord = Chord::between(a, b)?;
        let stray = chord.stray() * DEGREES_PER_RADIAN_OF_HALF;
        let size = self.limit.sqrt();
        let (below, above) = (size * (1.0 - 1e-9) - stray, size * (1.0 + 1e-9) + stray);
        let surely_within = if below > 0.0 { below * below } else { -1.0 };
        let surely_off = above * above;
        let mut unsettled = false;
        let off = inside.any(|t, on: [f64; D]| {
            let chord = chord.at(a, b, self.along(t));
            let size = crate::measure::difference_squared(TargetPath::Rotation, &chord, &on);
            if size > surely_off {
                return true;
            }
            unsettled = size.is_nan() || size > surely_within;
            unsettled
        });
        (!unsettled).then_some(!off)
    }
}

/// The candidates to keep, as indices (increasing, the first and the last always among
/// them): the fewest the greedy choice finds such that the playback between each two
/// stays within `tolerance` of the curve. `required` (increasing indices) are candidates
/// that must be kept (the original keys, with `--keep-keys`).
pub(crate) fn choose_keys(
    candidates: &Candidates<'_>,
    required: &[usize],
    tolerance: f64,
) -> Vec<usize> {
    let m = candidates.times.len();
    if m <= 2 {
        return (0..m).collect();
    }
    let fits = |i: usize, j: usize| candidates.piece_fits(i, j, tolerance);
    let mut kept = vec![0];
    let mut i = 0;
    // The first required candidate after `i` (or the last).
    let mut next_required = 0;
    while i < m - 1 {
        while next_required < required.len() && required[next_required] <= i {
            next_required += 1;
        }
        let limit = required.get(next_required).map_or(m - 1, |&k| k.min(m - 1));
        let good = farthest_fitting(i, limit, |j| fits(i, j));
        kept.push(good);
        i = good;
    }
    kept
}

/// The farthest end a piece from `from` may reach, of `from + 1` (taken to fit) to
/// `limit`: the reach doubled while `fits` holds there, then the gap to the first end where
/// it does not halved.
pub(crate) fn farthest_fitting(
    from: usize,
    limit: usize,
    mut fits: impl FnMut(usize) -> bool,
) -> usize {
    let mut good = from + 1;
    let mut bad = None;
    let mut reach = 2;
    while good < limit {
        let j = (from + reach).min(limit);
        if fits(j) {
            good = j;
            reach *= 2;
        } else {
            bad = Some(j);
            break;
        }
    }
    if let Some(mut bad) = bad {
        while bad - good > 1 {
            let mid = good + (bad - good) / 2;
            if fits(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
    }
    good
}

/// A channel whose keys were chosen on their own, among those that read one key-time
/// accessor: its key times and the bytes of one key's value.
pub(crate) struct Chosen<'a> {
    /// The times its keys were chosen at.
    pub times: &'a [f32],
    /// Bytes of one key's value (4 a float component, 2 a quantized one).
    pub value_bytes: usize,
}

/// Whether some of `channels` (which read one key-time accessor) cost fewer bytes keyed at
/// one series of times, sharing one time accessor, than each keyed at its own: the series
/// and the channels that take it, or `None`. Two series are tried: the union of the
/// channels' own times, and `keys` (the accessor's own times, where the rule allows keys
/// there). A channel takes a series where its values there weigh less than its own keys
/// with their times; a union is then that of the channels that take it, until they no
/// longer change. Each taker must still be checked against its tolerance at the series'
/// times (more keys on the curve, but a curve's chord is not always closer on a shorter
/// piece).
pub(crate) fn shared_times(
    channels: &[Chosen<'_>],
    keys: Option<&[f32]>,
) -> Option<(Vec<f32>, Vec<usize>)> {
    let mut takers: Vec<usize> = (0..channels.len()).collect();
    let mut union = Vec::new();
    for _ in 0..8 {
        union = union_of(takers.iter().map(|&i| channels[i].times));
        let still = takers_of(channels, &union, &takers);
        if still.len() == takers.len() {
            break;
        }
        takers = still;
    }
    let all: Vec<usize> = (0..channels.len()).collect();
    let from_keys = keys.map(|keys| (keys.to_vec(), takers_of(channels, keys, &all)));
    [(union, takers)]
        .into_iter()
        .chain(from_keys)
        .filter_map(|(series, takers)| {
            let saved = saving(channels, &series, &takers)?;
            Some((saved, series, takers))
        })
        .max_by_key(|(saved, _, _)| *saved)
        .map(|(_, series, takers)| (series, takers))
}

/// Bytes a channel's own keys weigh: times and values.
fn own_bytes(c: &Chosen<'_>) -> usize {
    c.times.len() * (4 + c.value_bytes)
}

/// Those of `candidates` whose values at `series` weigh less than their own keys.
fn takers_of(channels: &[Chosen<'_>], series: &[f32], candidates: &[usize]) -> Vec<usize> {
    candidates
        .iter()
        .copied()
        .filter(|&i| series.len() * channels[i].value_bytes < own_bytes(&channels[i]))
        .collect()
}

/// The bytes `takers` save keyed at `series` (its times written once), if two or more
/// save any.
pub(crate) fn saving(channels: &[Chosen<'_>], series: &[f32], takers: &[usize]) -> Option<usize> {
    let shared = 4 * series.len()
        + takers
            .iter()
            .map(|&i| series.len() * channels[i].value_bytes)
            .sum::<usize>();
    let own: usize = takers.iter().map(|&i| own_bytes(&channels[i])).sum();
    (takers.len() >= 2 && shared < own).then(|| own - shared)
}

/// The times of all `series`, increasing, each once.
fn union_of<'a>(series: impl Iterator<Item = &'a [f32]>) -> Vec<f32> {
    let mut all: Vec<f32> = series.flatten().copied().collect();
    all.sort_by(f32::total_cmp);
    all.dedup();
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_share_a_union_only_where_it_weighs_less() {
        // Translation and scale keep nearly every key: keyed at the union they drop their
        // times (4 bytes a key) for a few more values; a rotation keeping a third of the
        // keys would weigh more at the union and keeps its own.
        let all: Vec<f32> = (0..30).map(|k| k as f32).collect();
        let most: Vec<f32> = all.iter().copied().filter(|t| *t != 7.0).collect();
        let third: Vec<f32> = all.iter().copied().step_by(3).collect();
        let channels = [
            Chosen {
                times: &all,
                value_bytes: 12,
            },
            Chosen {
                times: &most,
                value_bytes: 12,
            },
            Chosen {
                times: &third,
                value_bytes: 8,
            },
        ];
        let (union, takers) = shared_times(&channels, None).unwrap();
        assert_eq!((union, takers), (all.clone(), vec![0, 1]));
        // Alone, or where nothing is gained, nothing is shared.
        assert!(shared_times(&channels[..1], None).is_none());
        let apart = [
            Chosen {
                times: &third,
                value_bytes: 12,
            },
            Chosen {
                times: &all[1..2],
                value_bytes: 12,
            },
        ];
        assert!(shared_times(&apart, None).is_none());
        // Channels keyed off the accessor's times (between keys) share those instead where
        // that weighs less.
        let off: Vec<f32> = all.iter().map(|t| t + 0.5).collect();
        let near = [
            Chosen {
                times: &off[..29],
                value_bytes: 12,
            },
            Chosen {
                times: &most,
                value_bytes: 12,
            },
        ];
        assert!(shared_times(&near, None).is_none());
        let (series, takers) = shared_times(&near, Some(&all)).unwrap();
        assert_eq!((series, takers), (all.clone(), vec![0, 1]));
    }
    use crate::curve::{Keys, Shape, Space};

    #[test]
    fn the_corners_inside_a_piece_are_those_strictly_between_its_ends() {
        let at = vec![0, 3, 4, 9, 15];
        let corners = Corners::new(at.clone());
        // In any order of the pieces' starts: the cursor follows them either way.
        let pieces = (0..16).flat_map(|i| (i + 1..16).map(move |j| (i, j)));
        let backwards: Vec<(usize, usize)> = pieces.clone().rev().collect();
        for (i, j) in pieces.chain(backwards) {
            let between: Vec<usize> = at.iter().copied().filter(|&c| i < c && c < j).collect();
            assert_eq!(corners.inside(i, j), between, "{i}..{j}");
        }
    }

    #[test]
    fn specs_set_the_paths_they_name() {
        let t = Tolerance::parse("rotation=0.5, translation=1e-3").unwrap();
        assert_eq!((t.rotation, t.translation), (0.5, 1e-3));
        assert_eq!((t.scale, t.weights), (1e-3, 1e-3));
        assert_eq!(Tolerance::parse("").unwrap(), Tolerance::default());
        assert_eq!(Tolerance::parse("world=0.01").unwrap().world, Some(0.01));
        for bad in ["rotation", "rotation=-1", "speed=1", "world=0", "scale=nan"] {
            assert!(Tolerance::parse(bad).is_err(), "{bad}");
        }
    }

    /// A sine sampled densely: the chosen keys are far fewer than the candidates, and the
    /// lerp between each two stays within the tolerance at 200 points of every piece,
    /// against the sine itself, evaluated independently.
    #[test]
    fn a_smooth_curve_needs_few_keys_and_stays_within_the_tolerance() {
        let n = 2001;
        let times: Vec<f32> = (0..n).map(|k| k as f32 / 100.0).collect();
        let key_times: Vec<f64> = times.iter().map(|&t| f64::from(t)).collect();
        let key_values: Vec<f64> = key_times.iter().map(|t| t.sin()).collect();
        let curve = Curve::new(
            Keys {
                times: &key_times,
                values: &key_values,
                dim: 1,
                space: Space::Vector,
            },
            Shape::Linear,
        );
        let values: Vec<f32> = key_values.iter().map(|&v| v as f32).collect();
        let tolerance = 1e-3;
        let (probe_times, probe_values) = probes(&curve, &times);
        let candidates = Candidates {
            path: TargetPath::Weights,
            dim: 1,
            times: &times,
            values: &values,
            probe_times: &probe_times,
            probe_values: &probe_values,
            margin: 1.0,
            reference: None,
            corners: None,
            by_chord: true,
        };
        let kept = choose_keys(&candidates, &[], tolerance);
        assert_eq!((kept[0], *kept.last().unwrap()), (0, n - 1));
        // sin'' <= 1: a chord of length h strays h²/8 at most, so about 20 / sqrt(8e-3)
        // ≈ 224 keys at the least; greedy on a grid of 0.01 s needs a few more.
        assert!(kept.len() < 400, "{} keys", kept.len());
        for w in kept.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (ta, tb) = (key_times[a], key_times[b]);
            for s in 0..=200 {
                let t = ta + (tb - ta) * f64::from(s) / 200.0;
                let lerp =
                    values[a] as f64 + (values[b] as f64 - values[a] as f64) * (t - ta) / (tb - ta);
                let on = if t >= key_times[n - 1] {
                    key_values[n - 1]
                } else {
                    // The LINEAR curve through the samples of the sine, independently.
                    let k = ((t * 100.0).floor() as usize).min(n - 2);
                    let u = (t - key_times[k]) / (key_times[k + 1] - key_times[k]);
                    key_values[k] + (key_values[k + 1] - key_values[k]) * u
                };
                assert!(
                    (lerp - on).abs() <= tolerance,
                    "{t}: {} off",
                    (lerp - on).abs()
                );
            }
        }
        // Required candidates are kept.
        let kept = choose_keys(&candidates, &[777], tolerance);
        assert!(kept.contains(&777));
    }

    #[test]
    fn a_rotations_chord_settles_a_piece_as_its_arc_does() {
        // A random walk of unit quaternions (steps up to 0.3 rad), written in f32; every
        // piece up to 16 candidates long, at tolerances 10 % apart from 0.001° to 60°,
        // checked at every candidate and probe, and at every third candidate alone: the
        // answer with the chord's shortcut is the arc's.
        let mut rng = crate::rng::SplitMix64::new(11);
        let n = 100;
        let mut q = [1.0f64, 0.0, 0.0, 0.0];
        let mut values = Vec::with_capacity(4 * n);
        let mut exact = Vec::with_capacity(4 * n);
        for _ in 0..n {
            let step: [f64; 4] = std::array::from_fn(|_| 0.3 * (rng.next_f64() - 0.5));
            for c in 0..4 {
                q[c] += step[c];
            }
            let len = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            q = q.map(|x| x / len);
            values.extend(q.map(|x| x as f32));
            exact.extend(q);
        }
        let times: Vec<f32> = (0..n).map(|k| k as f32).collect();
        let key_times: Vec<f64> = times.iter().map(|&t| f64::from(t)).collect();
        let curve = Curve::new(
            Keys {
                times: &key_times,
                values: &exact,
                dim: 4,
                space: Space::Quaternion,
            },
            Shape::Linear,
        );
        let probed = probes(&curve, &times);
        let corners = Corners::new((0..n).step_by(3).collect());
        let everywhere = Candidates::new(TargetPath::Rotation, 4, &times, &values, &probed, 1.0);
        let (mut fitting, mut checks) = (0, 0);
        for checked in [everywhere, everywhere.with_corners(&corners)] {
            let by_arc = Candidates {
                by_chord: false,
                ..checked
            };
            for i in 0..n - 1 {
                for j in i + 1..(i + 16).min(n) {
                    let mut tolerance = 0.001;
                    while tolerance < 60.0 {
                        let fits = by_arc.piece_fits(i, j, tolerance);
                        assert_eq!(checked.piece_fits(i, j, tolerance), fits, "{i}..{j}");
                        checks += 1;
                        fitting += usize::from(fits);
                        tolerance *= 1.1;
                    }
                }
            }
        }
        // Both answers are common.
        assert!(
            fitting > checks / 10 && fitting < checks * 9 / 10,
            "{fitting} of {checks}"
        );
    }

    #[test]
    fn a_piece_is_held_to_the_curve_not_to_the_rounding_of_points_it_passes() {
        // A straight curve through three candidates, the middle one's written value rounded
        // 0.01 off it: the piece over it plays the curve exactly, and fits within 0.005
        // when held to the curve's value there, not when held to the rounded one.
        let times = [0.0, 1.0, 2.0];
        let (rounded, plain) = ([0.0, 0.51, 1.0], [0.0, 0.5, 1.0]);
        let none = (Vec::new(), Vec::new());
        let rounded_only = Candidates::new(TargetPath::Weights, 1, &times, &rounded, &none, 1.0);
        assert!(!rounded_only.piece_fits(0, 2, 0.005));
        let held_to_the_curve =
            Candidates::new(TargetPath::Weights, 1, &times, &rounded, &none, 1.0)
                .with_reference(&plain);
        assert!(held_to_the_curve.piece_fits(0, 2, 0.005));
    }

    #[test]
    fn probes_and_points_inside_a_linear_curves_segments_change_nothing() {
        // Noisy 3-D keys in (0.2, 1), LINEAR, candidates at every key and between: probes
        // are not needed for translation (the error is linear across a gap) nor for scale
        // (no component changes sign), and the keys chosen with them, without them and at
        // the keys alone are the same. A scale through 0 needs them.
        let mut rng = crate::rng::SplitMix64::new(7);
        let n = 400;
        let key_times: Vec<f64> = (0..n)
            .map(|k| k as f64 * 0.1 + 0.03 * rng.next_f64())
            .collect();
        let key_values: Vec<f64> = (0..3 * n).map(|_| 0.2 + 0.8 * rng.next_f64()).collect();
        let curve = Curve::new(
            Keys {
                times: &key_times,
                values: &key_values,
                dim: 3,
                space: Space::Vector,
            },
            Shape::Linear,
        );
        assert!(!probes_needed(&curve, TargetPath::Translation, true));
        assert!(probes_needed(&curve, TargetPath::Translation, false));
        assert!(!probes_needed(&curve, TargetPath::Scale, true));
        let mut through_nought = key_values.clone();
        through_nought[3 * 7] = -0.5;
        let bent = Curve::new(
            Keys {
                values: &through_nought,
                ..curve.keys
            },
            Shape::Linear,
        );
        assert!(probes_needed(&bent, TargetPath::Scale, true));
        let times: Vec<f32> = crate::bake::sample_times(&key_times, crate::bake::Rule::Du(0.25));
        let mut values = vec![0.0; 3 * times.len()];
        for (k, &t) in times.iter().enumerate() {
            let seg = key_times
                .partition_point(|&x| x <= f64::from(t))
                .clamp(1, n - 1)
                - 1;
            let mut v = [0.0; 3];
            curve.eval_near(seg, f64::from(t), &mut v);
            for c in 0..3 {
                values[3 * k + c] = v[c] as f32;
            }
        }
        let probed = probes(&curve, &times);
        let none = (Vec::new(), Vec::new());
        let margin = 1.0;
        for (path, tolerance) in [
            (TargetPath::Translation, 0.05),
            (TargetPath::Translation, 0.2),
            (TargetPath::Translation, 0.6),
            (TargetPath::Scale, 0.1),
            (TargetPath::Scale, 0.4),
        ] {
            let with = Candidates::new(path, 3, &times, &values, &probed, margin);
            let without = Candidates::new(path, 3, &times, &values, &none, margin);
            let required = [];
            let kept = choose_keys(&with, &required, tolerance);
            assert!(kept.len() < times.len() / 2, "keys are dropped");
            assert_eq!(
                kept,
                choose_keys(&without, &required, tolerance),
                "{tolerance}"
            );
            // Checked at the keys alone, the same.
            let corners: Vec<usize> = (0..times.len())
                .filter(|&k| key_times.iter().any(|&t| t as f32 == times[k]))
                .collect();
            assert_eq!(corners.len(), n);
            let corners = Corners::new(corners);
            let at_keys = without.with_corners(&corners);
            assert_eq!(
                kept,
                choose_keys(&at_keys, &required, tolerance),
                "{tolerance}"
            );
        }
    }
}
