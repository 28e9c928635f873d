//! gltf-resample: re-interpolate glTF 2.0 animation channels with a chosen method and bake
//! them to dense LINEAR samples, with a report of what the resampling cost.
//!
//! Data flows one way through the stages, one folder each: `asset` (GLB, load, accessors,
//! tracks, write) → `curve` (the methods fit a [`Curve`]) → `bake` (the sampling [`Rule`]
//! and the kernels) → `measure` (the errors) → `run` (plan, stream, report, batch).
//!
//! Resampling a file, as the `resample` command does:
//!
//! ```no_run
//! use gltf_resample::{methods, Options, Rule, TargetPath};
//!
//! let options = Options {
//!     method: methods::by_name("cm").unwrap(),
//!     rule: Rule::Fps(30.0),
//!     paths: TargetPath::ALL.to_vec(),
//!     ..Options::default()
//! };
//! let report = gltf_resample::resample("walk.glb".as_ref(), "walk-30.glb".as_ref(), &options)?;
//! println!("{}", report.table());
//! # Ok::<(), gltf_resample::Error>(())
//! ```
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

mod asset;
mod bake;
mod curve;
mod error;
#[cfg(feature = "lab")]
pub mod lab;
mod lanes;
mod measure;
mod rng;
mod run;
#[cfg(feature = "view")]
mod view;

/// The repository's `testdata/` folder, two levels above this crate, for the unit tests.
#[cfg(test)]
fn testdata() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata")
}

pub use asset::inspect::listing as inspect;
pub use asset::json::{Json, Members};
pub use asset::load::Asset;
pub use asset::mapped::truncated_file_message;
pub use asset::track::{Interpolation, TargetPath};
pub use bake::{bake, sample_times, Rule, Samples};
pub use curve::{Curve, Keys, Shape, Space};
pub use error::{printable, Error, ErrorKind, Result};
pub use measure::ErrorStats;
pub use run::diff::{diff, Diff, DiffRow, DiffTotals};
pub use run::files::{remove_temporary_files, write_all, Durability, OutputFile};
pub use run::options::{Options, Steps};
pub use run::plan::{container_for, plan, resample, resample_asset, resample_asset_into, Plan};
pub use run::report::{ChannelId, ChannelReport, Report, SkippedChannel, Totals};
pub use run::tolerance::Tolerance;
pub use run::world::{NodeWorldError, WorldReport};
#[cfg(feature = "view")]
pub use view::Page;

/// The interpolation methods: each fits a [`Curve`] through a channel's keys.
pub mod methods {
    pub use crate::curve::methods::{by_name, Ends, Input, Method, SourceTangents, REGISTRY};
}

/// Batch mode: many files planned at once, resampled in parallel, each committed on its own.
pub mod batch {
    pub use crate::run::batch::{plan, run_all, Job};
}

/// The internals that benchmarks, the fuzz target and the tests reach, under one roof: not
/// an API, and free to change with any release.
#[doc(hidden)]
pub mod internals {
    pub use crate::asset::accessor::read_f32;
    pub use crate::asset::load::Asset;
    pub use crate::asset::track::{channels, read, Interpolation, TargetPath, Track};
    pub use crate::bake::rule::interior_parameters;
    pub use crate::bake::{
        bake, bake_values, bake_values_exact, bakes_exact, sample_times_into, steps_per_segment,
        Rule, SampleView, Samples,
    };
    pub use crate::curve::methods::{
        by_name, Ends, Input, Method, SourceInterpolation, SourceTangents, REGISTRY,
    };
    pub use crate::curve::{slerp, Curve, Keys, Space};
    #[cfg(feature = "lab")]
    pub use crate::lab::paper::{random_points, time_one, Data, TIMING_METHODS};
    pub use crate::measure::{baking_error, deviation, difference};
    pub use crate::rng::SplitMix64;
    pub use crate::run::files::{write_all, Durability, Staged};
    pub use crate::run::options::{Options, Steps};
    pub use crate::run::plan::{container_for, plan, resample_asset_into};
}
