//! `monotone`: the monotone cubic of Fritsch and Carlson.

use super::{fit_with_tangents, Input, Method, TangentBuf};
use crate::curve::{Curve, Keys};
use crate::error::Result;

/// Monotone cubic interpolation (Fritsch and Carlson, 1980), per component.
///
/// With slopes δ_k = (P_{k+1} - P_k) / h_k, the velocity at an interior key starts as the
/// mean of its two slopes, `m_k = (δ_{k-1} + δ_k) / 2`, and is zero where the slopes differ in
/// sign (a local extremum, which the curve must not overshoot); at the ends it is the one
/// slope there, `m_0 = δ_0`, `m_{n-1} = δ_{n-2}` (`--ends` may replace that). Then on every
/// segment with α = m_k / δ_k and β = m_{k+1} / δ_k, a negative α or β becomes zero and
/// where α² + β² > 9 both are scaled by 3 / sqrt(α² + β²), the condition under which the
/// cubic is monotone; a flat segment (δ_k = 0) gets zero velocity at both ends.
///
/// Why pick it: between two keys every component stays between the two key values, so
/// nothing overshoots: a morph weight keyed at 0 never goes negative, a foot planted at
/// ground height never dips below it, a clamp-to-range value stays in range. The price is
/// that it is only C1 and flattens at every local extremum.
pub(crate) struct Monotone;

impl Method for Monotone {
    fn name(&self) -> &'static str {
        "monotone"
    }

    fn summary(&self) -> &'static str {
        "monotone cubic (Fritsch-Carlson): no overshoot between keys"
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(fit_with_tangents(input, initial_velocities, limit))
    }
}

fn slope(keys: &Keys<'_>, k: usize, c: usize) -> f64 {
    keys.chord(k, c) / keys.h(k)
}

fn initial_velocities(keys: &Keys<'_>, buf: &mut TangentBuf) {
    let n = keys.len();
    for c in 0..keys.dim {
        for k in 1..n - 1 {
            let (a, b) = (slope(keys, k - 1, c), slope(keys, k, c));
            let m = if a * b <= 0.0 { 0.0 } else { (a + b) / 2.0 };
            buf.incoming(k - 1)[c] = m * keys.h(k - 1);
            buf.outgoing(k)[c] = m * keys.h(k);
        }
        buf.outgoing(0)[c] = slope(keys, 0, c) * keys.h(0);
        buf.incoming(n - 2)[c] = slope(keys, n - 2, c) * keys.h(n - 2);
    }
}

/// The Fritsch-Carlson limiter, applied key by key so that the velocity at a key stays the
/// same on both segments that meet there.
fn limit(keys: &Keys<'_>, buf: &mut TangentBuf) {
    let n = keys.len();
    for c in 0..keys.dim {
        // Velocities per unit of time at the keys.
        let mut m: Vec<f64> = (0..n - 1).map(|k| buf.outgoing(k)[c] / keys.h(k)).collect();
        m.push(buf.incoming(n - 2)[c] / keys.h(n - 2));
        for k in 0..n - 1 {
            let delta = slope(keys, k, c);
            if delta == 0.0 {
                m[k] = 0.0;
                m[k + 1] = 0.0;
                continue;
            }
            let (alpha, beta) = ((m[k] / delta).max(0.0), (m[k + 1] / delta).max(0.0));
            let r = alpha.hypot(beta);
            let scale = if r > 3.0 { 3.0 / r } else { 1.0 };
            m[k] = scale * alpha * delta;
            m[k + 1] = scale * beta * delta;
        }
        for k in 0..n - 1 {
            buf.outgoing(k)[c] = m[k] * keys.h(k);
            buf.incoming(k)[c] = m[k + 1] * keys.h(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::{CatmullRom, Ends};

    const TIMES: [f64; 7] = [0.0, 0.1, 0.2, 0.9, 1.0, 1.6, 2.0];
    /// A step-like rise, a plateau, a drop: cm overshoots all of it.
    const VALUES: [f64; 7] = [0.0, 0.0, 1.0, 1.0, 0.2, 0.1, 0.1];

    fn stays_between_keys(curve: &Curve<'_>) -> bool {
        let mut v = [0.0];
        (0..curve.segments()).all(|seg| {
            let (a, b) = (VALUES[seg], VALUES[seg + 1]);
            (0..=100).all(|k| {
                curve.eval_segment(seg, k as f64 / 100.0, &mut v);
                v[0] >= a.min(b) - 1e-12 && v[0] <= a.max(b) + 1e-12
            })
        })
    }

    #[test]
    fn never_overshoots_where_cm_does() {
        for ends in [Ends::Paper, Ends::Natural, Ends::Clamped, Ends::Loop] {
            let input = Input::series(&TIMES, &VALUES, 1).with_ends(ends);
            let curve = Monotone.fit(&input).unwrap();
            assert!(stays_between_keys(&curve), "{ends:?}");
        }
        let cm = CatmullRom.fit(&Input::series(&TIMES, &VALUES, 1)).unwrap();
        assert!(!stays_between_keys(&cm), "cm should overshoot this data");
    }

    #[test]
    fn monotone_data_gives_a_monotone_curve() {
        let times = [0.0, 0.05, 0.5, 0.55, 1.5, 1.6];
        let values = [0.0, 0.9, 1.0, 5.0, 5.1, 9.0];
        let curve = Monotone.fit(&Input::series(&times, &values, 1)).unwrap();
        let mut prev = f64::NEG_INFINITY;
        let mut v = [0.0];
        for k in 0..=1600 {
            curve.eval(k as f64 / 1000.0, &mut v);
            assert!(v[0] >= prev - 1e-12, "falls at t = {}", k as f64 / 1000.0);
            prev = v[0];
        }
    }

    #[test]
    fn smooth_data_is_left_alone_where_no_limit_applies() {
        // On a gentle sine the limiter does not act: the interior velocities are the means of
        // the neighbouring slopes.
        let times: Vec<f64> = (0..6).map(|k| k as f64 * 0.1).collect();
        let values: Vec<f64> = times.iter().map(|t| (t * 2.0f64).sin()).collect();
        let curve = Monotone.fit(&Input::series(&times, &values, 1)).unwrap();
        let crate::curve::Shape::Hermite { outgoing, .. } = &curve.shape else {
            panic!()
        };
        for k in 1..5 {
            let mean = ((values[k] - values[k - 1]) + (values[k + 1] - values[k])) / 2.0;
            assert!((outgoing[k] - mean).abs() < 1e-12);
        }
    }
}
