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
    /// `loop` when the first and last keys agree within tolerance ([`ends_agree`]), else
    /// `paper`.
    Auto,
}

impl Ends {
    pub const ALL: [Ends; 5] = [
        Ends::Paper,
        Ends::Natural,
        Ends::Clamped,
        Ends::Loop,
        Ends::Auto,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Ends::Paper => "paper",
            Ends::Natural => "natural",
            Ends::Clamped => "clamped",
            Ends::Loop => "loop",
            Ends::Auto => "auto",
        }
    }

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
pub fn ends_agree(keys: &Keys<'_>) -> bool {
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
            let extent = (0..keys.dim)
                .map(|c| {
                    let col = keys.values.iter().skip(c).step_by(keys.dim);
                    let (lo, hi) = col.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                        (lo.min(v), hi.max(v))
                    });
                    hi - lo
                })
                .fold(0.0, f64::max);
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
