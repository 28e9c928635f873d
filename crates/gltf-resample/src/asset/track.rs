//! Keyframe tracks, one per animation channel.
//!
//! A [`Track`] is keyframe *storage* only (times, values, source tangents, where it sits in
//! the document); how to interpolate between the keys is the business of
//! [`crate::curve::methods`]. Values are widened to `f64` once, here, so that every method computes
//! in double precision; they come back to `f32` only when written.

use std::borrow::Cow;
use std::fmt;
use std::sync::Arc;

use gltf::json::animation::{Interpolation as JsonInterpolation, Property};
use gltf::json::validation::Checked;
use serde::Serialize;

use crate::asset::accessor;
use crate::asset::load::Asset;
use crate::error::{Error, Result};

/// The animated property of a channel (`channel.target.path`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetPath {
    /// `translation`: a 3-D vector, scene units.
    Translation,
    /// `rotation`: a unit quaternion (x, y, z, w).
    Rotation,
    /// `scale`: a 3-D vector of ratios.
    Scale,
    /// `weights`: one weight per morph target.
    Weights,
    /// `pointer`: a property that a `KHR_animation_pointer` names outside the nodes (a
    /// material's factor or colour, a texture transform, a camera's or light's number):
    /// one to four numbers.
    Pointer,
}

impl TargetPath {
    /// Every path, in the report's order.
    pub const ALL: [TargetPath; 5] = [
        TargetPath::Translation,
        TargetPath::Rotation,
        TargetPath::Scale,
        TargetPath::Weights,
        TargetPath::Pointer,
    ];

    /// The name glTF gives it (`translation`, ...).
    pub fn name(self) -> &'static str {
        match self {
            TargetPath::Translation => "translation",
            TargetPath::Rotation => "rotation",
            TargetPath::Scale => "scale",
            TargetPath::Weights => "weights",
            TargetPath::Pointer => "pointer",
        }
    }

    /// The path of a glTF name, if it is one.
    pub fn from_name(name: &str) -> Option<TargetPath> {
        TargetPath::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Components per key: fixed for TRS, the morph-target count for weights, the
    /// accessor's for a pointer.
    fn fixed_components(self) -> Option<usize> {
        match self {
            TargetPath::Translation | TargetPath::Scale => Some(3),
            TargetPath::Rotation => Some(4),
            TargetPath::Weights | TargetPath::Pointer => None,
        }
    }
}

impl fmt::Display for TargetPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A sampler's interpolation as the glTF spec defines it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Interpolation {
    /// Straight lines between keys (slerp for rotations).
    Linear,
    /// Each key held until the next.
    Step,
    /// Cubic Hermite spline with in- and out-tangents per key.
    #[serde(rename = "CUBICSPLINE")]
    CubicSpline,
}

impl Interpolation {
    /// The name glTF gives it (`LINEAR`, `STEP`, `CUBICSPLINE`).
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "LINEAR",
            Interpolation::Step => "STEP",
            Interpolation::CubicSpline => "CUBICSPLINE",
        }
    }
}

/// Where a channel sits in the document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub animation: usize,
    /// Names are shared by every location (and report row) that names them, not copied.
    pub animation_name: Option<Arc<str>>,
    pub channel: usize,
    pub sampler: usize,
    pub node: usize,
    pub node_name: Option<Arc<str>>,
    pub path: TargetPath,
    /// The `KHR_animation_pointer` the channel targets its property by, if it does (a
    /// node's, or, for [`TargetPath::Pointer`], any other; `node` is then 0 and not read).
    pub pointer: Option<String>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "animation {}", self.animation)?;
        if let Some(name) = &self.animation_name {
            write!(f, " {name:?}")?;
        }
        if let (TargetPath::Pointer, Some(pointer)) = (self.path, &self.pointer) {
            return write!(f, ", channel {} (pointer {pointer:?})", self.channel);
        }
        write!(f, ", channel {} (node {}", self.channel, self.node)?;
        if let Some(name) = &self.node_name {
            write!(f, " {name:?}")?;
        }
        write!(f, " {})", self.path)
    }
}

/// The in- and out-tangents of a CUBICSPLINE sampler, per unit of *time* (the spec's a_k and
/// b_k), `n * dim` each.
#[derive(Clone, Debug)]
pub struct Tangents {
    pub incoming: Vec<f64>,
    pub outgoing: Vec<f64>,
}

/// The keyframes of one channel.
#[derive(Clone, Debug)]
pub struct Track {
    /// Where the channel is in the file and what it animates.
    pub location: Location,
    /// The sampler's interpolation.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing.
    pub times: Vec<f64>,
    /// Key values, `times.len() * dim`, key after key (none in the track a
    /// `check` keeps, unless STEP).
    pub values: Vec<f64>,
    /// Components per key.
    pub dim: usize,
    /// Present exactly when the source is CUBICSPLINE and the values were kept.
    pub tangents: Option<Tangents>,
}

impl Track {
    /// The number of keys.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no keys.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The value of key `k`, `dim` components.
    pub fn value(&self, k: usize) -> &[f64] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }

    /// The same track with each quaternion negated where needed to lie in the hemisphere of
    /// the one before (q and -q are the same rotation), so that methods working component by
    /// component take the short way round. CUBICSPLINE tangents are negated with their key.
    pub fn hemisphere_aligned(&self) -> Track {
        let mut aligned = self.clone();
        let dim = self.dim;
        for k in 1..self.len() {
            let (prev, this) = aligned.values.split_at_mut(k * dim);
            let prev = &prev[(k - 1) * dim..];
            let this = &mut this[..dim];
            if prev
                .iter()
                .zip(this.iter())
                .map(|(a, b)| a * b)
                .sum::<f64>()
                < 0.0
            {
                this.iter_mut().for_each(|v| *v = -*v);
                if let Some(t) = &mut aligned.tangents {
                    for c in k * dim..(k + 1) * dim {
                        t.incoming[c] = -t.incoming[c];
                        t.outgoing[c] = -t.outgoing[c];
                    }
                }
            }
        }
        aligned
    }

    /// The time from the first key to the last, seconds.
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}

/// Where a channel sits, read from the (validated) document.
fn locate(asset: &Asset, animation: usize, channel: usize) -> Option<Location> {
    let names = &asset.names;
    // A channel with no node (`KHR_animation_pointer`, or another extension's target) is
    // not a node channel, whatever the typed view holds for it, unless its pointer names a
    // node's translation, rotation, scale or weights (the typed view then holds those).
    let anim = &asset.root.animations[animation];
    let ch = &anim.channels[channel];
    let pointer = if crate::asset::load::is_pointer_channel(&asset.json, animation, channel) {
        match crate::asset::load::node_pointer(&asset.json, animation, channel) {
            Some((_, _, pointer)) => Some(pointer),
            // Any other property: a `pointer` channel of its own.
            None => {
                let pointer = asset.json["animations"][animation]["channels"][channel]["target"]
                    ["extensions"]["KHR_animation_pointer"]["pointer"]
                    .as_str()?;
                return Some(Location {
                    animation,
                    animation_name: names.animation(animation).cloned(),
                    channel,
                    sampler: ch.sampler.value(),
                    node: 0,
                    node_name: None,
                    path: TargetPath::Pointer,
                    pointer: Some(pointer.to_string()),
                });
            }
        }
    } else {
        None
    };
    let Checked::Valid(property) = &ch.target.path else {
        return None;
    };
    let path = match property {
        Property::Translation => TargetPath::Translation,
        Property::Rotation => TargetPath::Rotation,
        Property::Scale => TargetPath::Scale,
        Property::MorphTargetWeights => TargetPath::Weights,
    };
    let node = ch.target.node.value();
    Some(Location {
        animation,
        animation_name: names.animation(animation).cloned(),
        channel,
        sampler: ch.sampler.value(),
        node,
        node_name: names.node(node).cloned(),
        path,
        pointer,
    })
}

/// Every channel of the asset, in document order, with its location.
pub fn channels(asset: &Asset) -> impl Iterator<Item = Location> + '_ {
    asset
        .root
        .animations
        .iter()
        .enumerate()
        .flat_map(move |(a, anim)| {
            (0..anim.channels.len()).filter_map(move |c| locate(asset, a, c))
        })
}

/// Reads the keyframes of the channel at `location`, checking them as the spec requires:
/// float key times that are finite and strictly increasing, finite values, and an output
/// count that matches the input count.
pub fn read(asset: &Asset, location: Location) -> Result<Track> {
    read_whole(asset, &location, true).map_err(|e| e.at(&location))
}

/// [`read`] of a channel that [`check`] has passed, in the same asset: the same track, its
/// key times and values not looked over for a non-finite float or a time out of order a
/// second time (on a big asset, a pass over every input float).
pub(crate) fn read_checked(asset: &Asset, location: Location) -> Result<Track> {
    read_whole(asset, &location, false).map_err(|e| e.at(&location))
}

/// A channel as planning a run sees it ([`check`]): every check [`read`] makes, made, and
/// its floats widened to f64 only where planning needs them.
pub(crate) struct CheckedChannel {
    pub location: Location,
    pub interpolation: Interpolation,
    /// Components per key, and keys.
    pub dim: usize,
    pub keys: usize,
    /// The first and last key times, in seconds.
    pub first: f64,
    pub last: f64,
    /// Whether every number of the sampler's output lies in [-1, 1], as a normalized
    /// signed integer can hold it.
    pub within_unit: bool,
    /// The track, where planning needs more of it than the above: its key times if
    /// [`check`] was asked to keep them, and a STEP channel's times and values (its baked
    /// times depend on both).
    pub track: Option<Track>,
}

impl CheckedChannel {
    pub(crate) fn duration(&self) -> f64 {
        self.last - self.first
    }
}

/// [`read`]'s checks, for planning: the times and values looked over where the file holds
/// them (as f32, which widen to f64 exactly and in order, so the checks are the same), and
/// widened only for a STEP channel, or the times if `keep_times` (the ΔU rule, whose samples
/// depend on every key time; by frame rate only the first and last matter). A big asset's
/// key times would otherwise all be in memory at once while the run is planned.
pub(crate) fn check(asset: &Asset, location: Location, keep_times: bool) -> Result<CheckedChannel> {
    let raw = read_raw(asset, &location, true).map_err(|e| e.at(&location))?;
    let (interpolation, dim, keys) = (raw.interpolation, raw.dim, raw.times.len());
    let (first, last) = (raw.times[0] as f64, raw.times[keys - 1] as f64);
    let keep = keep_times || interpolation == Interpolation::Step;
    let within_unit = raw.output.iter().all(|v| (-1.0..=1.0).contains(v));
    let track = keep.then(|| raw.into_track(&location, false));
    Ok(CheckedChannel {
        location,
        interpolation,
        dim,
        keys,
        first,
        last,
        within_unit,
        track,
    })
}

/// Reads a whole track, its floats checked (finite, times increasing) only if `verify`.
fn read_whole(asset: &Asset, location: &Location, verify: bool) -> Result<Track> {
    Ok(read_raw(asset, location, verify)?.into_track(location, true))
}

/// A channel's key times and values as the file stores them (borrowed from its buffer where
/// they are plain f32), their counts checked.
struct Raw<'a> {
    interpolation: Interpolation,
    /// At least one.
    times: Cow<'a, [f32]>,
    output: Cow<'a, [f32]>,
    dim: usize,
    /// Output elements per key: 3 for CUBICSPLINE (in-tangent, value, out-tangent), else 1.
    per_key: usize,
}

impl Raw<'_> {
    /// The track, its times widened to f64, and its values if `keep_values` (or STEP).
    fn into_track(self, location: &Location, keep_values: bool) -> Track {
        let times = self.times.iter().map(|&t| t as f64).collect();
        let (values, tangents) = if keep_values || self.interpolation == Interpolation::Step {
            widen(&self.output, self.dim, self.per_key)
        } else {
            (Vec::new(), None)
        };
        Track {
            location: location.clone(),
            interpolation: self.interpolation,
            times,
            values,
            dim: self.dim,
            tangents,
        }
    }
}

/// Decodes a channel's accessors and checks their counts, and if `verify` their floats
/// (finite, times increasing).
fn read_raw<'a>(asset: &'a Asset, location: &Location, verify: bool) -> Result<Raw<'a>> {
    let sampler = &asset.root.animations[location.animation].samplers[location.sampler];
    let interpolation = match sampler.interpolation {
        Checked::Valid(JsonInterpolation::Linear) => Interpolation::Linear,
        Checked::Valid(JsonInterpolation::Step) => Interpolation::Step,
        Checked::Valid(JsonInterpolation::CubicSpline) => Interpolation::CubicSpline,
        Checked::Invalid => return Err(Error::invalid("unknown sampler interpolation")),
    };
    let input_index = sampler.input.value();
    let output_index = sampler.output.value();

    let input = accessor::read_f32(&asset.root, &asset.buffers, input_index)?;
    if input.components != 1 {
        return Err(Error::invalid("key times must be a SCALAR accessor")
            .at(format!("accessor {input_index}")));
    }
    let times = input.values;
    if times.is_empty() {
        return Err(Error::invalid("has no keys").at(format!("accessor {input_index}")));
    }
    if let Some(k) = verify
        .then(|| first_failing(times.iter(), |t| t.is_finite()))
        .flatten()
    {
        return Err(Error::invalid(format!("key time {k} is not finite"))
            .at(format!("accessor {input_index}")));
    }
    if let Some(k) = verify
        .then(|| first_failing(times.windows(2), |w| w[1] > w[0]))
        .flatten()
    {
        return Err(Error::invalid(format!(
            "key times must increase: key {} is at {} s, key {} at {} s",
            k,
            seconds(times[k]),
            k + 1,
            seconds(times[k + 1])
        ))
        .at(format!("accessor {input_index}")));
    }

    let output = accessor::read_f32(&asset.root, &asset.buffers, output_index)?;
    let n = times.len();
    let per_key = if interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    let elements = output.values.len() / output.components.max(1);
    let out_place = format!("accessor {output_index}");
    let dim = match location.path.fixed_components() {
        Some(dim) => {
            if output.components != dim || elements != n * per_key {
                return Err(Error::invalid(format!(
                    "{} output must hold {} elements of {dim} components ({} keys{}), found {} of {}",
                    location.path,
                    n * per_key,
                    n,
                    if per_key == 3 { " x in-tangent, value, out-tangent" } else { "" },
                    elements,
                    output.components
                ))
                .at(out_place));
            }
            dim
        }
        None if location.path == TargetPath::Pointer => {
            if !(1..=4).contains(&output.components) || elements != n * per_key {
                return Err(Error::invalid(format!(
                    "pointer output must hold {} elements of 1 to 4 components, found {} of {}",
                    n * per_key,
                    elements,
                    output.components
                ))
                .at(out_place));
            }
            output.components
        }
        None => {
            let floats = output.values.len();
            if output.components != 1 || floats % (n * per_key) != 0 || floats == 0 {
                return Err(Error::invalid(format!(
                    "weights output must be a SCALAR accessor with a multiple of {} elements, found {} of {}",
                    n * per_key,
                    elements,
                    output.components
                ))
                .at(out_place));
            }
            floats / (n * per_key)
        }
    };
    if let Some(k) = verify
        .then(|| first_failing(output.values.iter(), |v| v.is_finite()))
        .flatten()
    {
        return Err(Error::invalid(format!(
            "value {} of key {} is not finite",
            k % dim,
            k / dim / per_key
        ))
        .at(out_place));
    }
    Ok(Raw {
        interpolation,
        times,
        output: output.values,
        dim,
        per_key,
    })
}

/// The position of the first item that fails `ok`, if any. Every item is checked first in
/// a pass that does not stop early (a loop the compiler vectorizes, where a search stopping
/// at the first failure is not); only if one fails is it looked for, to be named.
/// A key time (an f32 of the file) as an error message gives it: the shortest decimal that
/// reads back as the same f32, in scientific notation when it is tiny or huge (a time of
/// 2.5783e-43 s would otherwise be 43 zeros long).
fn seconds(t: f32) -> String {
    if t != 0.0 && !(1e-4..1e9).contains(&t.abs()) {
        format!("{t:e}")
    } else {
        format!("{t}")
    }
}

fn first_failing<I: Iterator + Clone>(items: I, ok: impl Fn(I::Item) -> bool) -> Option<usize> {
    if items.clone().fold(true, |all, item| all & ok(item)) {
        None
    } else {
        items.map(ok).position(|passed| !passed)
    }
}

/// A channel's output floats as f64 key values, and for CUBICSPLINE (`per_key` 3) its
/// tangents.
fn widen(output: &[f32], dim: usize, per_key: usize) -> (Vec<f64>, Option<Tangents>) {
    let wide: Vec<f64> = output.iter().map(|&v| v as f64).collect();
    if per_key == 3 {
        // CUBICSPLINE stores, per key, the in-tangent, the value, then the out-tangent.
        let part = |which: usize| -> Vec<f64> {
            wide.chunks_exact(3 * dim)
                .flat_map(|key| key[which * dim..(which + 1) * dim].iter().copied())
                .collect()
        };
        (
            part(1),
            Some(Tangents {
                incoming: part(0),
                outgoing: part(2),
            }),
        )
    } else {
        (wide, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_times_read_short_in_messages() {
        assert_eq!(seconds(0.0), "0");
        assert_eq!(seconds(0.3), "0.3");
        assert_eq!(seconds(-1.25), "-1.25");
        assert_eq!(seconds(1e-3), "0.001");
        // Tiny, denormal and huge times: scientific, and the same f32 read back.
        for t in [2.58e-43f32, -2.419_973e-17, 2.401_952e16, f32::MAX, 3e-5] {
            let text = seconds(t);
            assert!(text.contains('e') && text.len() <= 14, "{text}");
            assert_eq!(
                text.parse::<f32>().unwrap().to_bits(),
                t.to_bits(),
                "{text}"
            );
        }
    }
}
