//! One run end to end: the options, the plan (read, check, lay out), the streamed bake into
//! files committed atomically, the report, and batch mode over many files.

pub(crate) mod batch;
pub(crate) mod diff;
pub(crate) mod farthest_end;
pub(crate) mod files;
pub(crate) mod options;
pub(crate) mod plan;
pub(crate) mod quantize;
pub(crate) mod report;
pub(crate) mod tolerance;
pub(crate) mod world;
