//! End conditions: what the tangent-deriving methods do at the first and last key.

use super::TangentBuf;
use crate::curve::{Keys, Space};

/// How a method closes the first and last segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ends {
    /// The method's own ends as the paper defines them: eq. 10 and its mirror image for cm,
    /// cmp and centripetal, the end parabolas for bp, one-sided slopes for monotone.
    Paper,
    /// Zero second derivative at both ends: the end tangent is `(3Δ - m) / 2`, with Δ the end
    /// chord and m the segment's other tangent (per unit of u).
    Natural,
    /// Zero velocity at both ends: the motion starts and stops at rest.
    Clamped,
    /// The clip is cyclic: the key before the first is the second-to-last (and the key after
    /// the last is the second), at the same spacing in time, so the seam is as smooth as any
    /// interior key when the first and last keys agree.
    Loop,
    /// `loop` when the first and last keys agree within tolerance (`ends_agree`), else
    /// `paper`.
    Auto,
}

impl Ends {
    /// Every end condition, in `--help`'s order.
    pub const ALL: [Ends; 5] = [
        Ends::Paper,
        Ends::Natural,
        Ends::Clamped,
        Ends::Loop,
        Ends::Auto,
    ];

    /// The name on the command line (`paper`, `natural`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Ends::Paper => "paper",
            Ends::Natural => "natural",
            Ends::Clamped => "clamped",
            Ends::Loop => "loop",
            Ends::Auto => "auto",
        }
    }

    /// The end condition of a command-line name, if it is one.
    pub fn from_name(name: &str) -> Option<Ends> {
        Ends::ALL.into_iter().find(|e| e.name() == name)
    }

    /// `auto` decided for these keys; any other condition as it is.
    pub fn resolve(self, keys: &Keys<'_>) -> Ends {
        match self {
            Ends::Auto if keys.len() >= 3 && ends_agree(keys) => Ends::Loop,
            Ends::Auto => Ends::Paper,
            other => other,
        }
    }
}

/// Whether the first and last keys agree: for quaternions within 1e-4 in the aligned
/// difference (about 0.01°), for vectors within 1e-4 of the channel's extent (and at least
/// 1e-6, f32 noise on unit-sized values).
pub(crate) fn ends_agree(keys: &Keys<'_>) -> bool {
    let (first, last) = (keys.value(0), keys.value(keys.len() - 1));
    match keys.space {
        Space::Quaternion => {
            let d: f64 = first.iter().zip(last).map(|(a, b)| a * b).sum();
            let s = if d < 0.0 { -1.0 } else { 1.0 };
            let gap = first
                .iter()
                .zip(last)
                .map(|(a, b)| (a - s * b).powi(2))
                .sum::<f64>()
                .sqrt();
            gap <= 1e-4
        }
        Space::Vector => {
            // Each component's range, in one pass over the keys.
            let (mut lo, mut hi) = (first.to_vec(), first.to_vec());
            for key in keys.values.chunks_exact(keys.dim) {
                for ((lo, hi), &v) in lo.iter_mut().zip(&mut hi).zip(key) {
                    *lo = lo.min(v);
                    *hi = hi.max(v);
                }
            }
            let extent = lo.iter().zip(&hi).map(|(l, h)| h - l).fold(0.0, f64::max);
            let tolerance = (1e-4 * extent).max(1e-6);
            first
                .iter()
                .zip(last)
                .all(|(a, b)| (a - b).abs() <= tolerance)
        }
    }
}

/// Overrides the end tangents for `natural` and `clamped`; other conditions leave them.
pub(crate) fn apply(ends: Ends, keys: &Keys<'_>, buf: &mut TangentBuf) {
    let last = keys.len() - 2;
    for c in 0..keys.dim {
        match ends {
            Ends::Natural => {
                // P''(0) = 0 for the Hermite cubic: -6p0 + 6p1 - 4m0 - 2m1 = 0.
                let m1 = buf.incoming(0)[c];
                buf.outgoing(0)[c] = (3.0 * keys.chord(0, c) - m1) / 2.0;
                let m0 = buf.outgoing(last)[c];
                buf.incoming(last)[c] = (3.0 * keys.chord(last, c) - m0) / 2.0;
            }
            Ends::Clamped => {
                buf.outgoing(0)[c] = 0.0;
                buf.incoming(last)[c] = 0.0;
            }
            Ends::Paper | Ends::Loop | Ends::Auto => {}
        }
    }
}

/// The keys with one ghost key wrapped around at each end (for [`Ends::Loop`]): before the
/// first, the second-to-last at t_0 - (t_{n-1} - t_{n-2}); after the last, the second at
/// t_{n-1} + (t_1 - t_0). Quaternion ghosts are put in their neighbour's hemisphere.
pub(crate) fn with_loop_ghosts(keys: &Keys<'_>) -> (Vec<f64>, Vec<f64>) {
    let (n, dim) = (keys.len(), keys.dim);
    let mut times = Vec::with_capacity(n + 2);
    times.push(keys.times[0] - keys.h(n - 2));
    times.extend_from_slice(keys.times);
    times.push(keys.times[n - 1] + keys.h(0));
    let ghost = |value: &[f64], neighbour: &[f64]| -> Vec<f64> {
        let d: f64 = value.iter().zip(neighbour).map(|(a, b)| a * b).sum();
        let s = if keys.space == Space::Quaternion && d < 0.0 {
            -1.0
        } else {
            1.0
        };
        value.iter().map(|v| s * v).collect()
    };
    let mut values = Vec::with_capacity((n + 2) * dim);
    values.extend(ghost(keys.value(n - 2), keys.value(0)));
    values.extend_from_slice(keys.values);
    values.extend(ghost(keys.value(1), keys.value(n - 1)));
    (times, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::{by_name, Input};
    use crate::curve::Shape;

    /// A closed loop sampled unevenly: P(t) = (cos 2πt, sin 2πt) at these times, last = first.
    fn circle() -> (Vec<f64>, Vec<f64>) {
        let times = vec![0.0, 0.1, 0.3, 0.45, 0.7, 0.8, 1.0];
        let values = times
            .iter()
            .flat_map(|t: &f64| {
                let a = 2.0 * std::f64::consts::PI * t;
                [a.cos(), a.sin()]
            })
            .collect();
        (times, values)
    }

    fn velocity_at_seam(curve: &crate::curve::Curve<'_>) -> ([f64; 2], [f64; 2]) {
        let Shape::Hermite { outgoing, incoming } = &curve.shape else {
            panic!()
        };
        let (n, t) = (curve.keys.len(), curve.keys.times);
        let (h0, hl) = (t[1] - t[0], t[n - 1] - t[n - 2]);
        let start = [outgoing[0] / h0, outgoing[1] / h0];
        let end = [incoming[2 * (n - 2)] / hl, incoming[2 * (n - 2) + 1] / hl];
        (start, end)
    }

    #[test]
    fn loop_makes_the_seam_as_smooth_as_an_interior_key() {
        let (times, values) = circle();
        for name in ["cm", "cmp", "bp", "centripetal", "monotone"] {
            let method = by_name(name).unwrap();
            let input = Input::series(&times, &values, 2);
            let looped = method.fit(&input.with_ends(Ends::Auto)).unwrap();
            assert_eq!(
                input.with_ends(Ends::Auto).ends,
                Ends::Loop,
                "auto sees the cycle"
            );
            let (a, b) = velocity_at_seam(&looped);
            // Same direction at the seam (cmp and centripetal size each side's tangent by its
            // own segment, at every key); cm, bp and monotone are C1, so the same velocity.
            let cross = a[0] * b[1] - a[1] * b[0];
            assert!(
                cross.abs() < 1e-9 * (a[0].hypot(a[1]) * b[0].hypot(b[1])),
                "{name}: {a:?} vs {b:?}"
            );
            assert!(
                a[0] * b[0] + a[1] * b[1] > 0.0,
                "{name}: opposite directions"
            );
            if !matches!(name, "cmp" | "centripetal") {
                assert!(
                    (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
                    "{name}: {a:?} vs {b:?}"
                );
            }
            if name == "cm" {
                // The paper's eq. 10 does not join up: a visible kink at the seam.
                let paper = method.fit(&input).unwrap();
                let (a, b) = velocity_at_seam(&paper);
                assert!(
                    (a[0] - b[0]).abs() + (a[1] - b[1]).abs() > 0.5,
                    "{a:?} vs {b:?}"
                );
            }
        }
    }

    #[test]
    fn natural_has_zero_curvature_and_clamped_zero_velocity_at_the_ends() {
        let times = [0.0, 0.2, 0.5, 0.6, 1.0];
        let values = [0.0, 1.0, 0.5, 2.0, 1.0];
        let input = Input::series(&times, &values, 1);
        let curve = by_name("cm")
            .unwrap()
            .fit(&input.with_ends(Ends::Natural))
            .unwrap();
        let second = |seg: usize, u: f64| {
            let e = 1e-4;
            let (mut a, mut b, mut c) = ([0.0], [0.0], [0.0]);
            curve.eval_segment(seg, u, &mut b);
            curve.eval_segment(seg, (u + e).min(1.0), &mut c);
            curve.eval_segment(seg, (u - e).max(0.0), &mut a);
            (c[0] - 2.0 * b[0] + a[0]) / (e * e)
        };
        // P''(0) of the first segment and P''(1) of the last, by one-sided differences.
        let mut p = [[0.0]; 3];
        for (k, u) in [0.0, 1e-3, 2e-3].iter().enumerate() {
            curve.eval_segment(0, *u, &mut p[k]);
        }
        assert!(((p[2][0] - 2.0 * p[1][0] + p[0][0]) / 1e-6).abs() < 1e-2);
        assert!(second(3, 0.5).abs() > 1.0, "interior curvature is not zero");
        let clamped = by_name("cm")
            .unwrap()
            .fit(&input.with_ends(Ends::Clamped))
            .unwrap();
        let Shape::Hermite { outgoing, incoming } = &clamped.shape else {
            panic!()
        };
        assert_eq!((outgoing[0], incoming[3]), (0.0, 0.0));
    }

    #[test]
    fn auto_is_paper_when_the_ends_differ() {
        let input = Input::series(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5], 1);
        assert_eq!(input.with_ends(Ends::Auto).ends, Ends::Paper);
    }
}
