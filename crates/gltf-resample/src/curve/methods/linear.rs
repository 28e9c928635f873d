//! `linear`: eq. 1 of the paper.

use super::{Input, Method};
use crate::curve::{Curve, Shape};
use crate::error::Result;

/// Linear interpolation (eq. 1): `P(u) = (1 - u) P_i + u P_{i+1}`.
///
/// With real key times, u = (t - t_i) / (t_{i+1} - t_i); the formula needs no other change.
/// It is also what glTF's own LINEAR interpolation means for translation, scale and weights.
pub(crate) struct Linear;

impl Method for Linear {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn summary(&self) -> &'static str {
        "straight lines between keys (eq. 1)"
    }

    fn uses_ends(&self) -> bool {
        false
    }

    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>> {
        Ok(Curve::new(input.keys, Shape::Linear))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::methods::paper_reference as paper;

    #[test]
    fn equals_eq_1_on_uniform_keys() {
        let values = [1.0, -2.0, 4.0, 0.5];
        let times = [0.0, 1.0, 2.0, 3.0];
        let curve = Linear.fit(&Input::series(&times, &values, 1)).unwrap();
        paper::assert_matches(&curve, &values, |seg, u| paper::linear(&values, seg, u));
    }
}
