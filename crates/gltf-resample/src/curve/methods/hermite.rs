//! `hermite`: eq. 6-8 with the tangents a CUBICSPLINE source carries.

use super::{Input, Method, TangentBuf};
use crate::curve::Curve;
use crate::error::{Error, Result};

/// Hermite interpolation (eq. 6-8) with the source's own tangents.
///
/// A glTF CUBICSPLINE sampler stores, per key k, an in-tangent a_k and an out-tangent b_k in
/// units per second. The spec evaluates segment k as
/// `p(u) = h00 v_k + h10 Δt b_k + h01 v_{k+1} + h11 Δt a_{k+1}`, so the tangents per unit of
/// u that eq. 8 takes are `P'_i = Δt · b_i` and `P'_{i+1} = Δt · a_{i+1}`. On a CUBICSPLINE
/// channel this is the source's own curve; on any other it is an error, since the paper's
/// Hermite form has no way to invent tangents (cm, cmp and bp do that).
pub(crate) struct Hermite;

impl Method for Hermite {
    fn name(&self) -> &'static str {
        "hermite"
    }

    fn summary(&self) -> &'static str {
        "cubic Hermite with a CUBICSPLINE source's own tangents (eq. 6-8)"
    }

    fn uses_ends(&self) -> bool {
        false
    }

    fn needs_source(&self) -> bool {
        true
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        let Some(tangents) = input.tangents else {
            return Err(Error::method(format!(
                "method hermite needs the tangents of a CUBICSPLINE source, but this channel is {} \
                 (cm, cmp and bp derive tangents from the keys)",
                input.interpolation.name()
            )));
        };
        Ok(Curve::new(input.keys, spec_hermite_shape(input, tangents)))
    }
}

/// The glTF spec's CUBICSPLINE segments as Hermite data per unit of u.
pub(crate) fn spec_hermite_shape(
    input: &Input<'_>,
    tangents: super::SourceTangents<'_>,
) -> crate::curve::Shape {
    let keys = input.keys;
    let dim = keys.dim;
    let mut buf = TangentBuf::new(&keys);
    for seg in 0..keys.len().saturating_sub(1) {
        let h = keys.h(seg);
        for c in 0..dim {
            buf.outgoing(seg)[c] = h * tangents.outgoing[seg * dim + c];
            buf.incoming(seg)[c] = h * tangents.incoming[(seg + 1) * dim + c];
        }
    }
    buf.into_shape()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::track::Interpolation;
    use crate::curve::methods::SourceTangents;
    use crate::curve::Keys;

    #[test]
    fn follows_the_gltf_spec_formula() {
        // Spec (Appendix C): p(t) = (2t³-3t²+1)v_k + t_d(t³-2t²+t)b_k + (-2t³+3t²)v_{k+1}
        //                          + t_d(t³-t²)a_{k+1}, with t the normalised time.
        let times = [0.0, 0.5, 2.0];
        let values = [1.0, 3.0, 2.0];
        let a = [9.0, -1.0, 0.5];
        let b = [2.0, 4.0, 7.0];
        let input = Input {
            keys: Keys::new(&times, &values, 1),
            ends: crate::curve::methods::Ends::Paper,
            interpolation: Interpolation::CubicSpline,
            tangents: Some(SourceTangents {
                incoming: &a,
                outgoing: &b,
            }),
        };
        let curve = Hermite.fit(&input).unwrap();
        for seg in 0..2 {
            let td = times[seg + 1] - times[seg];
            for k in 0..=8 {
                let t = k as f64 / 8.0;
                let want = (2.0 * t.powi(3) - 3.0 * t * t + 1.0) * values[seg]
                    + td * (t.powi(3) - 2.0 * t * t + t) * b[seg]
                    + (-2.0 * t.powi(3) + 3.0 * t * t) * values[seg + 1]
                    + td * (t.powi(3) - t * t) * a[seg + 1];
                let mut got = [0.0];
                curve.eval_segment(seg, t, &mut got);
                assert!((got[0] - want).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn refuses_a_source_without_tangents() {
        let err = Hermite
            .fit(&Input::series(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], 1))
            .unwrap_err();
        assert!(err
            .to_string()
            .contains("needs the tangents of a CUBICSPLINE source"));
    }
}
