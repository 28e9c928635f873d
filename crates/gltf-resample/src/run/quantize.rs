//! `--quantize`: rotations and morph weights written as normalized 16-bit integers (core
//! glTF 2.0, 3.11), what may be so written, and how values are rounded to what a player
//! reads back: to the nearest code, keeping slerp's way round, and, for keys chosen by
//! `--tolerance`, to the codes whose playback stays nearest the curve.

use crate::asset::track::{CheckedChannel, TargetPath};
use crate::asset::write;
use crate::curve::{Curve, SlerpArc};
use crate::measure;
use crate::run::options::Options;

/// Whether the values of `channel` may be written as normalized 16-bit integers, under
/// `--quantize`: rotations (their components lie in [-1, 1]), and morph weights whose keys
/// all lie in [-1, 1] (a curve that overshoots between them is clamped there, which the
/// baking error measures).
pub(crate) fn quantizable(options: &Options, channel: &CheckedChannel) -> bool {
    use TargetPath::{Rotation, Weights};
    options.quantize
        && match channel.location.path {
            Rotation => true,
            Weights => channel.within_unit,
            _ => false,
        }
}

/// Whether [`quantizable`] `channel`'s tolerance leaves room for its rounding: at least
/// twice the most rounding moves a value ([`ROUNDING_DEGREES`], [`ROUNDING_WEIGHT`]).
/// Below that, the rounding may leave too little of it to the curve, and more keys be
/// needed than the integers save.
fn roomy(options: &Options, channel: &CheckedChannel) -> bool {
    let rounding = match channel.location.path {
        TargetPath::Rotation => ROUNDING_DEGREES,
        _ => ROUNDING_WEIGHT,
    };
    options
        .tolerance_of(&channel.location)
        .is_none_or(|t| t >= 2.0 * rounding)
}

/// Whether a channel whose keys are not chosen by `--tolerance` (`plan::chosen_times`
/// decides for its own) is written in 16 bits: [`quantizable`] and [`roomy`].
pub(crate) fn quantizes(options: &Options, channel: &CheckedChannel) -> bool {
    quantizable(options, channel) && roomy(options, channel)
}

/// The most [`quantize`] turns a unit quaternion, in degrees: each component moves by at
/// most half a step, 0.5/32767, so the quaternion by e ≤ 1/32767, and the angle
/// `2·atan2(|q∧r|, |q·r|)` by at most 2·atan(e / (1 - e)) = 0.003497°, plus f32 rounding.
const ROUNDING_DEGREES: f64 = 0.0035;
/// The most [`quantize`] moves a weight: half a step, 0.5/32767, plus f32 rounding.
const ROUNDING_WEIGHT: f64 = 1.53e-5;

/// `values` (of `path`, `dim` components each) rounded as [`write::write_i16s`] writes
/// them: what a player reads back. Rotations keep the sign of each two consecutive keys'
/// dot product, by which slerp chooses the way round (glTF 2.0, Appendix C): a half turn
/// whose dot is -5e-11 goes the other way at 0 after rounding. Where it would flip, the
/// component of the later key that is the earlier key's largest moves a step at a time
/// towards the right sign (beyond the nearest code, so by more than [`ROUNDING_DEGREES`]
/// in such a rare key: the baking error measures it).
pub(crate) fn quantize(values: &mut [f32], dim: usize, path: TargetPath) {
    let round = |v: f32| write::from_i16(write::to_i16(v));
    if path != TargetPath::Rotation || dim != 4 {
        for v in values {
            *v = round(*v);
        }
        return;
    }
    let dot = |a: &[f32], b: &[f32]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| f64::from(*x) * f64::from(*y))
            .sum()
    };
    let mut previous: Option<([f32; 4], [f32; 4])> = None;
    for key in values.chunks_exact_mut(4) {
        let plain: [f32; 4] = [key[0], key[1], key[2], key[3]];
        let mut rounded = plain.map(round);
        if let Some((plain_before, rounded_before)) = previous {
            let behind = dot(&plain_before, &plain) < 0.0;
            let c = (0..4)
                .max_by(|&a, &b| rounded_before[a].abs().total_cmp(&rounded_before[b].abs()))
                .expect("four components");
            let step = if behind { -1 } else { 1 } * if rounded_before[c] < 0.0 { -1 } else { 1 };
            for _ in 0..8 {
                if (dot(&rounded_before, &rounded) < 0.0) == behind {
                    break;
                }
                let code = i32::from(write::to_i16(rounded[c])) + step;
                rounded[c] = write::from_i16(code.clamp(-32767, 32767) as i16);
            }
        }
        key.copy_from_slice(&rounded);
        previous = Some((plain, rounded));
    }
}

/// Rotation keys at `times`, whose f32 `values` (4 each) are the curve's, rounded to 16
/// bits as [`quantize`] rounds them; then each key one of whose two pieces strays beyond
/// the `tolerance`, given its neighbours' codes, moved to the one of its 16 neighbouring
/// codes (each component's floor or ceiling) whose pieces stray least from `curve`, where
/// slerp's way round is kept. Slerp between quaternions of unequal norms leans towards
/// the longer one, so a code a step from the nearest can bring a piece nearer the curve.
/// Each move lowers the larger error of the two pieces it changes (at the points
/// [`Piece`] looks at) and changes no other, so the largest of all never grows. Other
/// paths are rounded by [`quantize`] alone. Deterministic: the bake and the key choice
/// round alike.
pub(crate) fn round_keys(
    curve: &Curve<'_>,
    path: TargetPath,
    dim: usize,
    times: &[f32],
    values: &mut [f32],
    tolerance: f64,
) {
    if path != TargetPath::Rotation || dim != 4 || times.len() < 2 {
        quantize(values, dim, path);
        return;
    }
    let plain = values.to_vec();
    quantize(values, dim, path);
    let pieces: Vec<Piece> = times
        .windows(2)
        .map(|w| Piece::new(curve, f64::from(w[0]), f64::from(w[1])))
        .collect();
    let key =
        |v: &[f32], k: usize| -> [f64; 4] { std::array::from_fn(|c| f64::from(v[4 * k + c])) };
    let dot = |a: &[f64; 4], b: &[f64; 4]| -> f64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
    let n = times.len();
    for k in 0..n {
        let left = (k > 0).then(|| (key(values, k - 1), key(&plain, k - 1)));
        let right = (k + 1 < n).then(|| (key(values, k + 1), key(&plain, k + 1)));
        let own = key(&plain, k);
        let cost = |q: &[f64; 4]| {
            let l = left.map_or(0.0, |(a, _)| pieces[k - 1].error(&a, q));
            let r = right.map_or(0.0, |(b, _)| pieces[k].error(q, &b));
            l.max(r)
        };
        let same_way = |q: &[f64; 4]| {
            [left, right]
                .iter()
                .flatten()
                .all(|(rounded, plain)| (dot(rounded, q) < 0.0) == (dot(plain, &own) < 0.0))
        };
        let mut best = key(values, k);
        let mut least = cost(&best);
        if least <= tolerance {
            continue;
        }
        for combo in 0..16 {
            let q: [f64; 4] = std::array::from_fn(|c| {
                let x = own[c] * 32767.0;
                let code = if combo >> c & 1 == 1 {
                    x.ceil()
                } else {
                    x.floor()
                };
                f64::from(write::from_i16(code.clamp(-32767.0, 32767.0) as i16))
            });
            if !same_way(&q) {
                continue;
            }
            let c = cost(&q);
            if c < least {
                (least, best) = (c, q);
            }
        }
        for c in 0..4 {
            values[4 * k + c] = best[c] as f32;
        }
    }
}

/// The curve between two keys as [`round_keys`] compares a piece's playback with it: at
/// both ends, at every key of the curve inside, and at [`PIECE_POINTS`] points between.
struct Piece {
    /// The fraction of the piece (0 to 1) of each point, and the curve there.
    points: Vec<(f64, [f64; 4])>,
}

/// Points at equal steps inside a piece where [`Piece`] looks besides the curve's keys.
const PIECE_POINTS: usize = 7;

impl Piece {
    fn new(curve: &Curve<'_>, t0: f64, t1: f64) -> Piece {
        let keys = curve.keys.times;
        let inside = &keys[keys.partition_point(|&t| t <= t0)..keys.partition_point(|&t| t < t1)];
        let steps =
            (1..=PIECE_POINTS).map(|i| t0 + (t1 - t0) * i as f64 / (PIECE_POINTS + 1) as f64);
        let points = [t0, t1]
            .into_iter()
            .chain(inside.iter().copied())
            .chain(steps)
            .map(|t| {
                let mut value = [0.0; 4];
                curve.eval(t, &mut value);
                ((t - t0) / (t1 - t0), value)
            })
            .collect();
        Piece { points }
    }

    /// The largest angle, in degrees, between the slerp from `a` to `b` and the curve at
    /// the piece's points.
    fn error(&self, a: &[f64; 4], b: &[f64; 4]) -> f64 {
        let arc = SlerpArc::between(a, b);
        self.points.iter().fold(0.0, |most: f64, (u, on)| {
            most.max(measure::difference(
                TargetPath::Rotation,
                &arc.eval_fixed(a, b, *u),
                on,
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::{Keys, Shape};

    #[test]
    fn a_half_turn_keeps_its_way_round() {
        // BoxAnimated's keys: their dot is -4.5e-11, so slerp turns one way; rounded to
        // the nearest codes the dot is 0, and it would turn the other.
        let mut values = [-0.0, -0.0, -0.0, -1.0, 1.0, 0.0, 0.0, 4.4896593e-11];
        let nearest: Vec<f32> = values
            .iter()
            .map(|&v| write::from_i16(write::to_i16(v)))
            .collect();
        let dot =
            |v: &[f32]| -> f64 { (0..4).map(|c| f64::from(v[c]) * f64::from(v[4 + c])).sum() };
        assert_eq!(dot(&nearest), 0.0);
        quantize(&mut values, 4, TargetPath::Rotation);
        assert!(dot(&values) < 0.0, "{values:?}");
        // Each component within a step of its own.
        for (v, n) in values.iter().zip(&nearest) {
            assert!((v - n).abs() <= 1.0 / 32767.0 + 1e-7);
        }
    }

    #[test]
    fn chosen_codes_never_take_the_playback_further_from_the_curve() {
        // A wandering rotation of 200 LINEAR keys, not quite unit, keyed every 4th key:
        // with every key searched (tolerance 0), the largest error of any piece at its
        // points is no more than with the nearest codes, and lower somewhere.
        let mut rng = crate::rng::SplitMix64::new(11);
        let n = 200;
        let times: Vec<f64> = (0..n).map(|k| k as f64 / 30.0).collect();
        let mut values = Vec::with_capacity(4 * n);
        let mut q = [0.0, 0.0, 0.0, 1.0f64];
        for _ in 0..n {
            for c in &mut q {
                *c += 0.08 * (rng.next_f64() - 0.5);
            }
            let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
            let stretch = 1.0 + 2e-4 * (rng.next_f64() - 0.5);
            values.extend(q.iter().map(|c| c / norm * stretch));
        }
        let curve = Curve::new(Keys::rotations(&times, &values), Shape::Linear);
        let key_times: Vec<f32> = times.iter().step_by(4).map(|&t| t as f32).collect();
        let plain: Vec<f32> = key_times
            .iter()
            .flat_map(|&t| {
                let mut v = [0.0; 4];
                curve.eval(f64::from(t), &mut v);
                v.map(|x| x as f32)
            })
            .collect();
        let worst = |rounded: &[f32]| -> Vec<f64> {
            key_times
                .windows(2)
                .enumerate()
                .map(|(p, w)| {
                    let piece = Piece::new(&curve, f64::from(w[0]), f64::from(w[1]));
                    let at = |k: usize| std::array::from_fn(|c| f64::from(rounded[4 * k + c]));
                    piece.error(&at(p), &at(p + 1))
                })
                .collect()
        };
        let mut nearest = plain.clone();
        quantize(&mut nearest, 4, TargetPath::Rotation);
        let mut chosen = plain.clone();
        round_keys(
            &curve,
            TargetPath::Rotation,
            4,
            &key_times,
            &mut chosen,
            0.0,
        );
        let (before, after) = (worst(&nearest), worst(&chosen));
        let largest = |e: &[f64]| e.iter().fold(0.0f64, |a, &b| a.max(b));
        assert!(
            largest(&after) <= largest(&before),
            "{} {}",
            largest(&after),
            largest(&before)
        );
        assert!(after.iter().zip(&before).any(|(a, b)| a < b));
        // Each code within a step of the nearest.
        for (c, n) in chosen.iter().zip(&nearest) {
            assert!((c - n).abs() <= 1.0 / 32767.0 + 1e-7);
        }
    }
}
