//! `cmp`: the modified Catmull-Rom spline CMP, eq. 12-13.

use super::catmull_rom::set_end_tangents;
use super::{fit_with_tangents, no_finish, Input, Method};
use crate::curve::Curve;
use crate::error::Result;

/// Modified Catmull-Rom, CMP (eq. 12-13).
///
/// At an interior key the tangent points along the chord `C_i = P_{i+1} - P_{i-1}`, with a
/// different length on each side, taken from the neighbouring segment:
///
/// ```text
/// P'_i(in)  = |P_i - P_{i-1}| / |C_i| · C_i     (eq. 12, ends segment i-1)
/// P'_i(out) = |P_{i+1} - P_i| / |C_i| · C_i     (eq. 13, starts segment i)
/// ```
///
/// `|·|` is the Euclidean length of the whole key (all components together); a zero chord
/// gives a zero tangent. The end keys use cm's end tangents (eq. 10, time-aware as in
/// [`super::CatmullRom`]). With n = 2 the curve is linear.
///
/// Real key times: these tangents are per unit of u and built from lengths in value space
/// alone, so they already adapt to uneven spacing and hold unchanged; with equal spacing they
/// are the paper's formulas exactly. (Their time-scaled variant, the central difference's
/// direction scaled to each side's chord length, is the same vector.)
pub(crate) struct ModifiedCatmullRom;

impl Method for ModifiedCatmullRom {
    fn name(&self) -> &'static str {
        "cmp"
    }

    fn summary(&self) -> &'static str {
        "modified Catmull-Rom CMP, tangent length from each side's chord (eq. 12-13)"
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(fit_with_tangents(
            input,
            |keys, buf| {
                let dim = keys.dim;
                let length = |i: usize| {
                    (0..dim)
                        .map(|c| keys.chord(i, c).powi(2))
                        .sum::<f64>()
                        .sqrt()
                };
                for i in 1..keys.len() - 1 {
                    let chord: Vec<f64> = (0..dim)
                        .map(|c| keys.values[(i + 1) * dim + c] - keys.values[(i - 1) * dim + c])
                        .collect();
                    let chord_len = chord.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if chord_len == 0.0 {
                        continue; // zero chord, zero tangent (already zero)
                    }
                    let (left, right) = (length(i - 1) / chord_len, length(i) / chord_len);
                    for (c, &chord_c) in chord.iter().enumerate() {
                        buf.incoming(i - 1)[c] = left * chord_c;
                        buf.outgoing(i)[c] = right * chord_c;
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
    use crate::curve::methods::paper_reference as paper;

    #[test]
    fn reduces_to_the_paper_on_uniform_keys() {
        let p = [
            0.0, 1.0, 2.0, 3.5, -1.0, 0.25, 4.0, 4.0, 1.5, -2.0, 0.0, 7.0, 0.0, 7.0,
        ];
        for n in 2..=7 {
            let values = &p[..2 * n];
            let times: Vec<f64> = (0..n).map(|k| k as f64 / 30.0).collect();
            let curve = ModifiedCatmullRom
                .fit(&Input::series(&times, values, 2))
                .unwrap();
            paper::assert_matches(&curve, values, |seg, u| paper::cmp(values, 2, seg, u));
        }
    }

    #[test]
    fn equal_chords_give_cm_on_interior_segments() {
        // Points equally spaced along a line: |Δ| = |C| / 2, so CMP's tangents are eq. 9's.
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let values = [0.0, 0.0, 1.0, 2.0, 2.0, 4.0, 3.0, 6.0, 4.0, 8.0];
        let cmp = ModifiedCatmullRom
            .fit(&Input::series(&times, &values, 2))
            .unwrap();
        let cm = super::super::CatmullRom
            .fit(&Input::series(&times, &values, 2))
            .unwrap();
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        for seg in 0..4 {
            for k in 0..=10 {
                cmp.eval_segment(seg, k as f64 / 10.0, &mut a);
                cm.eval_segment(seg, k as f64 / 10.0, &mut b);
                assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
            }
        }
    }
}
