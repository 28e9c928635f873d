//! The lab (feature `lab`): the paper's experiments, methods compared on a file's own
//! channels, their tables and SVG figures, and point series read from CSV.

pub mod compare;
pub mod paper;
pub(crate) mod plot;
pub mod series;
