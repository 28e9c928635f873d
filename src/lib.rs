//! gltf-resample: re-interpolate glTF 2.0 animation channels with a chosen method and bake
//! them to dense LINEAR samples, with a report of what the resampling cost.
//!
//! Data flows one way, one module per stage:
//! [`load`] → [`track`] → [`methods`] (a [`curve::Curve`]) → [`sampling`] → [`write`](mod@write) and
//! [`report`], tied together by [`pipeline`]. [`series`] applies the same methods to plain
//! point series (the paper's own setting) and [`inspect`] lists what a file animates.
//!
//! Fitting a method and evaluating its curve:
//!
//! ```
//! use gltf_resample::methods::{by_name, Input};
//!
//! // Four points under the paper's uniform parameterisation (keys at u = 0, 1, 2, 3).
//! let times = [0.0, 1.0, 2.0, 3.0];
//! let values = [0.0, 2.0, 1.0, 3.0];
//! let curve = by_name("bp").unwrap().fit(&Input::series(&times, &values, 1)).unwrap();
//! let mut p = [0.0];
//! curve.eval_segment(1, 0.5, &mut p);
//! // Eq. 14: 0.5·R_0(0.75) + 0.5·R_1(0.25), with R_0(w) = 7w - 6w², R_1(w) = 2 - 5w + 6w².
//! assert_eq!(p[0], 1.5);
//! ```

pub mod accessor;
pub mod atomic;
pub mod batch;
pub mod compare;
pub mod curve;
pub mod error;
pub mod glb;
pub mod inspect;
pub mod kernel;
mod lanes;
pub mod load;
pub mod measure;
pub mod methods;
pub mod paper;
pub mod pipeline;
pub mod plot;
pub mod report;
pub mod rng;
pub mod sampling;
pub mod series;
pub mod track;
pub mod write;

pub use error::{Error, ErrorKind, Result};
