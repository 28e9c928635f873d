//! The glTF file: GLB framing, loading with every bound checked, accessors decoded to `f32`,
//! each channel's keyframes as a [`track::Track`], and the new document written out.
//!
//! Nothing here knows about interpolation methods: this stage reads and writes the format.

pub(crate) mod accessor;
pub(crate) mod additions;
pub(crate) mod glb;
pub(crate) mod inspect;
pub(crate) mod json;
pub(crate) mod load;
pub(crate) mod mapped;
pub(crate) mod meshopt;
pub(crate) mod names;
pub(crate) mod sizes;
pub(crate) mod track;
pub(crate) mod write;
