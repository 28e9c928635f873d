//! gltf-resample: re-interpolate glTF 2.0 animation channels with a chosen method and bake
//! them to dense LINEAR samples, with a report of what the resampling cost.
//!
//! Data flows one way, one module per stage:
//! [`load`] → [`track`] → [`methods`] (a [`curve::Curve`]) → [`sampling`] → [`write`] and
//! [`report`], tied together by [`pipeline`]. [`series`] applies the same methods to plain
//! point series (the paper's own setting) and [`inspect`] lists what a file animates.

pub mod accessor;
pub mod curve;
pub mod error;
pub mod glb;
pub mod load;
pub mod methods;
pub mod track;

pub use error::{Error, ErrorKind, Result};
