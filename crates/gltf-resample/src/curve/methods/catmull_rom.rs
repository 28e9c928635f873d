//! `cm`: the Catmull-Rom spline CM1/2, eq. 9-11.

use super::{fit_with_tangents, no_finish, Input, Method, TangentBuf};
#[cfg(test)]
use crate::curve::Shape;
use crate::curve::{Curve, Keys};
use crate::error::Result;

/// Catmull-Rom, CM1/2 (eq. 9-11).
///
/// Paper form, keys equally spaced in u: Hermite (eq. 6-8) with the interior tangent
/// `P'_i = (P_{i+1} - P_{i-1}) / 2` (eq. 9) as both in- and out-tangent, and the end tangents
/// taken literally from eq. 10 and its mirror image (docs/paper-notes.md):
///
/// ```text
/// P'_0     = (P_1 - (P_2 - P_1) - P_0) / 2
/// P'_{n-1} = ((P_{n-1} - P_{n-2}) + (P_{n-3} - P_{n-2})) / 2
/// ```
///
/// Eq. 11 is the same curve written as a matrix on (P_{i-1}, P_i, P_{i+1}, P_{i+2}).
///
/// Time-aware form, key times t_i, h_i = t_{i+1} - t_i, chords Δ_i = P_{i+1} - P_i: the
/// interior velocity is the central difference `m_i = (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})`,
/// which per unit of u is `m_i h_i` leaving knot i and `m_i h_{i-1}` arriving at it (so the
/// motion is C1 in time); the ends are `P'_0 = (Δ_0 - Δ_1 h_0 / h_1) / 2` and
/// `P'_{n-1} = (Δ_{n-2} - Δ_{n-3} h_{n-2} / h_{n-3}) / 2`. With equal h all of these are the
/// paper's formulas exactly. With n = 2 the curve is linear; with n = 3 it uses the two end
/// tangents and the one interior tangent.
///
/// Note that eq. 10 is not a derivative estimate: on keys along a straight line it gives a
/// zero end tangent, so the first and last segments ease in and out.
pub(crate) struct CatmullRom;

impl Method for CatmullRom {
    fn name(&self) -> &'static str {
        "cm"
    }

    fn summary(&self) -> &'static str {
        "Catmull-Rom CM1/2, tangent (P[i+1] - P[i-1]) / 2 (eq. 9-11)"
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(fit_with_tangents(
            input,
            |keys, buf| {
                for i in 1..keys.len() - 1 {
                    let span = keys.times[i + 1] - keys.times[i - 1];
                    for c in 0..keys.dim {
                        let m = (keys.values[(i + 1) * keys.dim + c]
                            - keys.values[(i - 1) * keys.dim + c])
                            / span;
                        buf.incoming(i - 1)[c] = m * keys.h(i - 1);
                        buf.outgoing(i)[c] = m * keys.h(i);
                    }
                }
                set_end_tangents(keys, buf);
            },
            no_finish,
        ))
    }
}

/// Eq. 10 and its mirror image in time-aware form; cm and cmp share them (docs/paper-notes.md).
pub(crate) fn set_end_tangents(keys: &Keys<'_>, buf: &mut TangentBuf) {
    let n = keys.len();
    let (first, last) = (0, n - 2);
    let r_first = keys.h(0) / keys.h(1);
    let r_last = keys.h(n - 2) / keys.h(n - 3);
    for c in 0..keys.dim {
        buf.outgoing(first)[c] = (keys.chord(0, c) - keys.chord(1, c) * r_first) / 2.0;
        buf.incoming(last)[c] = (keys.chord(n - 2, c) - keys.chord(n - 3, c) * r_last) / 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::paper_reference as paper;

    const P: [f64; 14] = [
        0.0, 1.0, 2.0, 3.5, -1.0, 0.25, 4.0, 4.0, 1.5, -2.0, 0.0, 7.0, 3.0, 3.0,
    ];

    #[test]
    fn reduces_to_the_paper_on_uniform_keys() {
        for n in 2..=7 {
            let values = &P[..2 * n];
            // Keys at 0, 1, 2, ... and at a real frame rate: the same curve in u.
            for (t0, h) in [(0.0, 1.0), (0.5, 1.0 / 24.0)] {
                let times: Vec<f64> = (0..n).map(|k| t0 + h * k as f64).collect();
                let curve = CatmullRom.fit(&Input::series(&times, values, 2)).unwrap();
                paper::assert_matches(&curve, values, |seg, u| paper::cm(values, 2, seg, u));
            }
        }
    }

    #[test]
    fn non_uniform_keys_move_with_continuous_velocity() {
        let times = [0.0, 0.1, 0.5, 0.6, 1.4];
        let values = [0.0, 2.0, 1.0, 3.0, -1.0];
        let curve = CatmullRom.fit(&Input::series(&times, &values, 1)).unwrap();
        let Shape::Hermite { outgoing, incoming } = &curve.shape else {
            panic!()
        };
        for i in 1..4 {
            let arriving = incoming[i - 1] / (times[i] - times[i - 1]);
            let leaving = outgoing[i] / (times[i + 1] - times[i]);
            let central = (values[i + 1] - values[i - 1]) / (times[i + 1] - times[i - 1]);
            assert!((arriving - central).abs() < 1e-12 && (leaving - central).abs() < 1e-12);
        }
    }

    #[test]
    fn interior_segments_reproduce_straight_lines_but_ends_ease() {
        let times = [0.0, 0.3, 0.4, 1.0, 1.2];
        let values: Vec<f64> = times.iter().map(|t| 2.0 * t + 1.0).collect();
        let curve = CatmullRom.fit(&Input::series(&times, &values, 1)).unwrap();
        let mut v = [0.0];
        for seg in 1..3 {
            curve.eval_segment(seg, 0.3, &mut v);
            let t = times[seg] + 0.3 * (times[seg + 1] - times[seg]);
            assert!((v[0] - (2.0 * t + 1.0)).abs() < 1e-12);
        }
        // Eq. 10 on a line: zero end tangent.
        let Shape::Hermite { outgoing, .. } = &curve.shape else {
            panic!()
        };
        assert!(outgoing[0].abs() < 1e-12);
    }
}
