//! `source`: the channel's own interpolation, exactly as the glTF spec defines it.

use super::hermite::spec_hermite_shape;
use super::{Input, Method};
use crate::asset::track::Interpolation;
use crate::curve::{Curve, Shape};
use crate::error::Result;

/// The source's own interpolation (glTF 2.0 spec, Appendix C): LINEAR is eq. 1, STEP holds
/// each key until the next, CUBICSPLINE is the spec's Hermite form (see the `hermite` method).
///
/// Resampling with `source` is faithful baking: the written LINEAR samples follow the curve
/// the original already played, and the report's `baking_error` says how closely.
pub struct SourceInterpolation;

impl Method for SourceInterpolation {
    fn name(&self) -> &'static str {
        "source"
    }

    fn summary(&self) -> &'static str {
        "the channel's own glTF interpolation (faithful baking)"
    }

    fn uses_ends(&self) -> bool {
        false
    }

    fn needs_source(&self) -> bool {
        true
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        let shape = match (input.interpolation, input.tangents) {
            (Interpolation::Step, _) => Shape::Step,
            (Interpolation::CubicSpline, Some(tangents)) => spec_hermite_shape(input, tangents),
            _ => Shape::Linear,
        };
        Ok(Curve::new(input.keys, shape))
    }
}
