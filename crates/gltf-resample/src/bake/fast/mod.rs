//! The tuned variants of the bake, chosen in [`super`]: each computes what the plain rule and
//! the curve's evaluator give, faster (blocks, lanes, prefetch), and is tested equal to them.

pub(crate) mod kernel;
pub(crate) mod times;
