//! `centripetal`: centripetal Catmull-Rom (alpha = 0.5).

use super::catmull_rom::set_end_tangents;
use super::{fit_with_tangents, no_finish, Input, Method};
use crate::curve::Curve;
use crate::error::Result;

/// The knot exponent: 0 is uniform Catmull-Rom, 0.5 centripetal, 1 chordal.
const ALPHA: f64 = 0.5;

/// Centripetal Catmull-Rom (Yuksel, Schaefer and Keyser's alpha = 0.5).
///
/// Catmull-Rom built on knots spaced by the square root of the distance between keys,
/// d_i = |P_{i+1} - P_i|^0.5, instead of equally. Evaluated on those knots with the
/// Barry-Goldman pyramid, each segment is a cubic whose tangent at interior key i is, per
/// unit of knot,
///
/// ```text
/// m_i = (P_i - P_{i-1}) / d_{i-1} - (P_{i+1} - P_{i-1}) / (d_{i-1} + d_i) + (P_{i+1} - P_i) / d_i
/// ```
///
/// so per unit of u it is `m_i d_i` leaving key i and `m_i d_{i-1}` arriving. With equal
/// distances it is cm (eq. 9) exactly. The end keys use cm's end tangents (eq. 10, or
/// `--ends`). Each segment's knot interval is mapped linearly onto its time interval.
///
/// Why pick it: where keys bunch up in space (a fast move beside a slow one, a path that
/// turns sharply), uniform Catmull-Rom overshoots and can loop or cusp; the centripetal
/// spacing provably has no cusps or self-intersections within a segment and follows the keys
/// tightly. It is the choice for paths in space: translations, camera moves.
pub(crate) struct Centripetal;

impl Method for Centripetal {
    fn name(&self) -> &'static str {
        "centripetal"
    }

    fn summary(&self) -> &'static str {
        "centripetal Catmull-Rom (alpha 0.5): no cusps or loops where keys bunch up"
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(fit_with_tangents(
            input,
            |keys, buf| {
                let dim = keys.dim;
                let n = keys.len();
                let lengths: Vec<f64> = (0..n - 1)
                    .map(|i| {
                        (0..dim)
                            .map(|c| keys.chord(i, c).powi(2))
                            .sum::<f64>()
                            .sqrt()
                    })
                    .collect();
                // Coincident keys would give a zero knot interval; a tiny floor keeps the
                // formula finite, and the zero chord then contributes nothing.
                let floor = 1e-12 * lengths.iter().fold(1e-300f64, |m, &l| m.max(l)).powf(ALPHA);
                let d: Vec<f64> = lengths.iter().map(|l| l.powf(ALPHA).max(floor)).collect();
                for i in 1..n - 1 {
                    let (d0, d1) = (d[i - 1], d[i]);
                    for c in 0..dim {
                        let (a, b) = (keys.chord(i - 1, c), keys.chord(i, c));
                        let m = a / d0 - (a + b) / (d0 + d1) + b / d1;
                        buf.incoming(i - 1)[c] = m * d0;
                        buf.outgoing(i)[c] = m * d1;
                    }
                }
                set_end_tangents(keys, buf);
            },
            no_finish,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::CatmullRom;

    /// The Barry-Goldman pyramid on knots t0..t3, evaluated at t in [t1, t2]: the definition
    /// of a Catmull-Rom segment on arbitrary knots, independent of any tangent formula.
    fn pyramid(p: [[f64; 2]; 4], t: [f64; 4], at: f64) -> [f64; 2] {
        let lerp = |a: [f64; 2], b: [f64; 2], ta: f64, tb: f64| {
            let w = (at - ta) / (tb - ta);
            [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])]
        };
        let a1 = lerp(p[0], p[1], t[0], t[1]);
        let a2 = lerp(p[1], p[2], t[1], t[2]);
        let a3 = lerp(p[2], p[3], t[2], t[3]);
        let b1 = lerp(a1, a2, t[0], t[2]);
        let b2 = lerp(a2, a3, t[1], t[3]);
        lerp(b1, b2, t[1], t[2])
    }

    #[test]
    fn interior_segments_are_the_barry_goldman_pyramid_on_centripetal_knots() {
        let pts = [
            [0.0, 0.0],
            [1.0, 0.1],
            [1.2, 3.0],
            [4.0, 3.5],
            [4.1, 3.4],
            [7.0, 0.0],
        ];
        let values: Vec<f64> = pts.iter().flatten().copied().collect();
        let times = [0.0, 0.3, 0.5, 1.4, 1.5, 2.0];
        let curve = Centripetal.fit(&Input::series(&times, &values, 2)).unwrap();
        let dist =
            |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let mut got = [0.0; 2];
        for seg in 1..pts.len() - 2 {
            let p = [pts[seg - 1], pts[seg], pts[seg + 1], pts[seg + 2]];
            let mut t = [0.0; 4];
            for k in 1..4 {
                t[k] = t[k - 1] + dist(p[k - 1], p[k]).sqrt();
            }
            for k in 0..=10 {
                let u = k as f64 / 10.0;
                let want = pyramid(p, t, t[1] + u * (t[2] - t[1]));
                curve.eval_segment(seg, u, &mut got);
                for c in 0..2 {
                    assert!(
                        (got[c] - want[c]).abs() < 1e-12,
                        "seg {seg} u {u}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn equal_distances_give_cm() {
        // Keys a unit apart in space, turning: centripetal knots are uniform.
        let values = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 2.0, 1.0, 2.0, 2.0];
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let a = Centripetal.fit(&Input::series(&times, &values, 2)).unwrap();
        let b = CatmullRom.fit(&Input::series(&times, &values, 2)).unwrap();
        let (mut x, mut y) = ([0.0; 2], [0.0; 2]);
        for seg in 0..4 {
            a.eval_segment(seg, 0.3, &mut x);
            b.eval_segment(seg, 0.3, &mut y);
            assert!((x[0] - y[0]).abs() < 1e-12 && (x[1] - y[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn coincident_keys_stay_finite() {
        let values = [0.0, 0.0, 1.0, 1.0, 3.0];
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let curve = Centripetal.fit(&Input::series(&times, &values, 1)).unwrap();
        let mut v = [0.0];
        for seg in 0..4 {
            for k in 0..=10 {
                curve.eval_segment(seg, k as f64 / 10.0, &mut v);
                assert!(v[0].is_finite());
            }
        }
    }
}
