//! Error-bounded baking (`--tolerance`): of the samples a rule would take, the fewest LINEAR
//! keys whose playback stays within a tolerance of the method's curve everywhere between
//! them, not only at the keys.
//!
//! The keys are chosen greedily: from each key, the farthest candidate whose lerp (slerp for
//! rotations) from it stays within the tolerance, found by doubling the reach and then
//! halving the gap to the first that does not, so that a channel of m candidates costs
//! O(m log m) checks of pieces whose lengths sum to O(m log m) candidates. Each check is the
//! dense measure of [`crate::measure::between`] (every key of the curve a break, 17 points a
//! piece, the largest refined), held to [`MARGIN`] of the tolerance so that the values the
//! bake then writes, within a few f32 ulps of those checked, stay within it; the report's
//! `baking_error` then measures the written keys as it measures any bake.

use serde::Serialize;

use crate::asset::track::TargetPath;
use crate::curve::{Curve, Keys, Shape};

/// The share of the tolerance a piece may use when keys are chosen.
pub(crate) const MARGIN: f64 = 0.95;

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
}

impl Default for Tolerance {
    /// 0.1 mm (for a scene in metres), 0.1°, 0.1 % and 0.001: no looser than gltfpack's.
    fn default() -> Self {
        Tolerance {
            translation: 1e-4,
            rotation: 0.1,
            scale: 1e-3,
            weights: 1e-3,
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
                "world" => {
                    return Err("world-space tolerance (world=D) is not available yet: \
                                give a tolerance per path"
                        .into())
                }
                _ => {
                    return Err(format!(
                        "{name:?}: one of translation, rotation, scale, weights"
                    ))
                }
            }
        }
        Ok(tolerance)
    }
}

/// Whether the playback (lerp, slerp for rotations) from candidate `i` to candidate `j` of
/// `times` and `values` (`dim` a candidate) stays within [`MARGIN`] of `tolerance` of
/// `curve` between them.
pub(crate) fn piece_fits(
    curve: &Curve<'_>,
    path: TargetPath,
    times: &[f32],
    values: &[f32],
    i: usize,
    j: usize,
    tolerance: f64,
) -> bool {
    let dim = curve.dim();
    let (ti, tj) = (f64::from(times[i]), f64::from(times[j]));
    let piece_times = [ti, tj];
    let piece_values: Vec<f64> = values[i * dim..(i + 1) * dim]
        .iter()
        .chain(&values[j * dim..(j + 1) * dim])
        .map(|&v| f64::from(v))
        .collect();
    let keys = Keys {
        times: &piece_times,
        values: &piece_values,
        dim,
        space: curve.keys.space,
    };
    let playback = Curve::new(keys, Shape::Linear);
    crate::measure::between(curve, &playback, path, ti, tj).max <= MARGIN * tolerance
}

/// The candidates to keep, as indices into `times` (increasing, the first and the last
/// always among them): the fewest the greedy choice finds such that the playback between
/// each two stays within `tolerance` of `curve`, measured in the units of `path`.
/// `values` holds `dim` values a candidate (the curve's, as baked); `required[k]` marks a
/// candidate that must be kept (an original key, with `--keep-keys`).
pub(crate) fn choose_keys(
    curve: &Curve<'_>,
    path: TargetPath,
    times: &[f32],
    values: &[f32],
    required: &[bool],
    tolerance: f64,
) -> Vec<usize> {
    let m = times.len();
    if m <= 2 {
        return (0..m).collect();
    }
    let fits = |i: usize, j: usize| piece_fits(curve, path, times, values, i, j, tolerance);
    // The first required candidate after each one (or the last).
    let mut next_required = vec![m - 1; m];
    for k in (0..m - 1).rev() {
        next_required[k] = if required[k + 1] {
            k + 1
        } else {
            next_required[k + 1]
        };
    }
    let mut kept = vec![0];
    let mut i = 0;
    while i < m - 1 {
        let limit = next_required[i];
        // Reach doubled while the piece fits, then the gap to the first that does not halved.
        let mut good = i + 1;
        let mut bad = None;
        let mut reach = 2;
        while good < limit {
            let j = (i + reach).min(limit);
            if fits(i, j) {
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
                if fits(i, mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
        }
        kept.push(good);
        i = good;
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Space;

    #[test]
    fn specs_set_the_paths_they_name() {
        let t = Tolerance::parse("rotation=0.5, translation=1e-3").unwrap();
        assert_eq!((t.rotation, t.translation), (0.5, 1e-3));
        assert_eq!((t.scale, t.weights), (1e-3, 1e-3));
        assert_eq!(Tolerance::parse("").unwrap(), Tolerance::default());
        for bad in [
            "rotation",
            "rotation=-1",
            "speed=1",
            "world=0.01",
            "scale=nan",
        ] {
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
        let kept = choose_keys(
            &curve,
            TargetPath::Weights,
            &times,
            &values,
            &vec![false; n],
            tolerance,
        );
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
        let mut required = vec![false; n];
        required[777] = true;
        let kept = choose_keys(
            &curve,
            TargetPath::Weights,
            &times,
            &values,
            &required,
            tolerance,
        );
        assert!(kept.contains(&777));
    }
}
