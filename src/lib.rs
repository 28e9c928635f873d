//! gltf-resample: re-interpolate glTF 2.0 animation channels with a chosen method and bake
//! them to dense LINEAR samples, with a report of what the resampling cost.
//!
//! Data flows one way, one module per stage:
//! [`load`] → [`track`] → [`methods`] (a [`curve::Curve`]) → [`sampling`] → [`write`] and
//! [`report`], tied together by [`pipeline`]. [`series`] applies the same methods to plain
//! point series (the paper's own setting) and [`inspect`] lists what a file animates.

pub mod accessor;
pub mod atomic;
pub mod curve;
pub mod error;
pub mod glb;
pub mod inspect;
pub mod load;
pub mod measure;
pub mod methods;
pub mod pipeline;
pub mod report;
pub mod sampling;
pub mod series;
pub mod track;
pub mod write;

pub use error::{Error, ErrorKind, Result};
