//! `bp`: blended parabolas, eq. 14.

use super::{fit_with_tangents, no_finish, Input, Method};
use crate::curve::{Curve, Keys};
use crate::error::Result;

/// Blended parabolas, BP (eq. 14).
///
/// Paper form: R_j is the parabola with R_j(0) = P_j, R_j(0.5) = P_{j+1}, R_j(1) = P_{j+2}.
/// Interior segment i (1 <= i <= n-3) blends the two parabolas that overlap on it,
///
/// ```text
/// P(u) = (1 - u) R_{i-1}(0.5 + u/2) + u R_i(u/2)          (eq. 14)
/// ```
///
/// the first segment is R_0(u/2) and the last R_{n-3}(0.5 + u/2). With n = 2 it is linear.
///
/// Time-aware form: R_j is the Lagrange parabola through (t_j, P_j), (t_{j+1}, P_{j+1}),
/// (t_{j+2}, P_{j+2}) and the blend weight is s = (t - t_i) / h_i, linear in time. With
/// equally spaced keys this is the paper's curve exactly.
///
/// The blend of a quadratic and a linear weight is a cubic, so it is stored in Hermite form
/// like the other methods: differentiating eq. 14 at the segment's ends, the blend terms
/// vanish (both parabolas pass through P_i and P_{i+1}), leaving P'(t_i) = R'_{i-1}(t_i)
/// and P'(t_{i+1}) = R'_i(t_{i+1}). Those are the parabolas' slopes at their middle keys,
/// `(h_{j+1} s_j + h_j s_{j+1}) / (h_j + h_{j+1})` with s_j = Δ_j / h_j, which on equal
/// spacing is `(P_{j+2} - P_j) / 2h`: eq. 9's tangent. That is Barry and Goldman's result,
/// here on uniform keys: BP and CM1/2 are the same curve on every interior segment and differ
/// only on the first and last, where BP keeps its parabola and CM uses eq. 10.
pub(crate) struct BlendedParabolas;

impl Method for BlendedParabolas {
    fn name(&self) -> &'static str {
        "bp"
    }

    fn summary(&self) -> &'static str {
        "blended parabolas, overlapping parabolas blended linearly (eq. 14)"
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(fit_with_tangents(
            input,
            |keys, buf| {
                let n = keys.len();
                for j in 0..n - 2 {
                    for c in 0..keys.dim {
                        let slopes = ParabolaSlopes::new(keys, j, c);
                        // R_j's slope at its middle key serves both segments that meet there.
                        buf.incoming(j)[c] = slopes.middle * keys.h(j);
                        buf.outgoing(j + 1)[c] = slopes.middle * keys.h(j + 1);
                        if j == 0 {
                            buf.outgoing(0)[c] = slopes.start * keys.h(0);
                        }
                        if j == n - 3 {
                            buf.incoming(n - 2)[c] = slopes.end * keys.h(n - 2);
                        }
                    }
                }
            },
            no_finish,
        ))
    }
}

/// Slopes dP/dt of the parabola R_j through keys j, j+1, j+2 (component c) at those keys.
struct ParabolaSlopes {
    start: f64,
    middle: f64,
    end: f64,
}

impl ParabolaSlopes {
    fn new(keys: &Keys<'_>, j: usize, c: usize) -> Self {
        let (ha, hb) = (keys.h(j), keys.h(j + 1));
        let (sa, sb) = (keys.chord(j, c) / ha, keys.chord(j + 1, c) / hb);
        // R(t) = P_j + sa (t - t_j) + d (t - t_j)(t - t_{j+1}), d the second divided difference.
        let d = (sb - sa) / (ha + hb);
        ParabolaSlopes {
            start: sa - d * ha,
            middle: sa + d * ha,
            end: sb + d * hb,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::paper_reference as paper;
    use crate::curve::methods::CatmullRom;

    const P: [f64; 16] = [
        0.0, 1.0, 2.0, 3.5, -1.0, 0.25, 4.0, 4.0, 1.5, -2.0, 0.0, 7.0, 3.0, 3.0, -4.0, 1.0,
    ];

    #[test]
    fn reduces_to_the_paper_on_uniform_keys() {
        for n in 2..=8 {
            let values = &P[..2 * n];
            for (t0, h) in [(0.0, 1.0), (2.0, 1.0 / 30.0)] {
                let times: Vec<f64> = (0..n).map(|k| t0 + h * k as f64).collect();
                let curve = BlendedParabolas
                    .fit(&Input::series(&times, values, 2))
                    .unwrap();
                paper::assert_matches(&curve, values, |seg, u| paper::bp(values, 2, seg, u));
            }
        }
    }

    #[test]
    fn equals_cm_on_interior_segments_and_differs_at_the_ends() {
        // Barry-Goldman, checked against the paper's own formulas for both methods.
        let n = 8;
        let values = &P[..2 * n];
        let mut end_gap: f64 = 0.0;
        for seg in 0..n - 1 {
            for k in 0..=10 {
                let u = k as f64 / 10.0;
                let (b, c) = (paper::bp(values, 2, seg, u), paper::cm(values, 2, seg, u));
                let gap = (b[0] - c[0]).abs().max((b[1] - c[1]).abs());
                if seg == 0 || seg == n - 2 {
                    end_gap = end_gap.max(gap);
                } else {
                    assert!(gap < 1e-12, "segment {seg}, u = {u}: bp {b:?} vs cm {c:?}");
                }
            }
        }
        assert!(end_gap > 0.1, "bp and cm should differ on the end segments");
        // And the production code agrees.
        let times: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let bp = BlendedParabolas
            .fit(&Input::series(&times, values, 2))
            .unwrap();
        let cm = CatmullRom.fit(&Input::series(&times, values, 2)).unwrap();
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        for seg in 1..n - 2 {
            bp.eval_segment(seg, 0.37, &mut a);
            cm.eval_segment(seg, 0.37, &mut b);
            assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
        }
    }

    /// Lagrange parabola through three (t, y) points, evaluated at t.
    fn lagrange(ts: [f64; 3], ys: [f64; 3], t: f64) -> f64 {
        let mut s = 0.0;
        for a in 0..3 {
            let mut l = 1.0;
            for b in 0..3 {
                if a != b {
                    l *= (t - ts[b]) / (ts[a] - ts[b]);
                }
            }
            s += l * ys[a];
        }
        s
    }

    #[test]
    fn non_uniform_form_is_the_time_blend_of_lagrange_parabolas() {
        let times = [0.0, 0.05, 0.3, 0.35, 0.9, 1.0];
        let values = [1.0, 0.0, 2.0, -1.0, 0.5, 0.7];
        let n = times.len();
        let curve = BlendedParabolas
            .fit(&Input::series(&times, &values, 1))
            .unwrap();
        let r = |j: usize, t: f64| {
            lagrange(
                [times[j], times[j + 1], times[j + 2]],
                [values[j], values[j + 1], values[j + 2]],
                t,
            )
        };
        let mut got = [0.0];
        for seg in 0..n - 1 {
            for k in 0..=10 {
                let u = k as f64 / 10.0;
                let t = times[seg] + u * (times[seg + 1] - times[seg]);
                let want = if seg == 0 {
                    r(0, t)
                } else if seg == n - 2 {
                    r(n - 3, t)
                } else {
                    (1.0 - u) * r(seg - 1, t) + u * r(seg, t)
                };
                curve.eval_segment(seg, u, &mut got);
                assert!(
                    (got[0] - want).abs() < 1e-12,
                    "seg {seg} u {u}: {} vs {want}",
                    got[0]
                );
            }
        }
    }

    #[test]
    fn reproduces_a_quadratic_on_uneven_keys() {
        let f = |t: f64| 3.0 * t * t - 2.0 * t + 0.5;
        let times = [0.0, 0.02, 0.5, 0.51, 1.3, 2.0];
        let values: Vec<f64> = times.iter().map(|&t| f(t)).collect();
        let curve = BlendedParabolas
            .fit(&Input::series(&times, &values, 1))
            .unwrap();
        let mut v = [0.0];
        for k in 0..=200 {
            let t = 2.0 * k as f64 / 200.0;
            curve.eval(t, &mut v);
            assert!((v[0] - f(t)).abs() < 1e-9, "t = {t}");
        }
    }
}
