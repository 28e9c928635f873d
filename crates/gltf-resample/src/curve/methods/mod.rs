//! Interpolation methods, one per file, behind one trait.
//!
//! A [`Method`] turns keys into a [`Curve`]. Adding a method is a new file with a type that
//! implements the trait, and one line in [`REGISTRY`].
//!
//! The paper's methods are written for keys equally spaced in the parameter u. glTF keys
//! have real times, so each method here has a *time-aware* form that reduces exactly to the
//! paper's formula when the keys are equally spaced (docs/paper-notes.md, "Keyframes with real times");
//! each method's documentation states both.
//!
//! **Rotations.** Every method fits quaternions component by component in
//! [`Space::Quaternion`]: `linear` and `source` on LINEAR keys are slerp along the shorter arc
//! (glTF 2.0 Appendix C); methods that derive tangents from the values get hemisphere-aligned
//! keys ([`Track::hemisphere_aligned`]) and every sample is normalized. We chose this over a
//! log/exp (tangent-space) or SQUAD form because it keeps each method exactly the paper's
//! formula on every path (so comparisons compare like with like), passes through every key,
//! is as smooth as the method (normalization keeps C1 away from the origin, which aligned
//! neighbours guarantee), and for the key spacing of real clips its angular speed differs from
//! the log/exp form's by far less than the errors the report measures, in degrees.

use crate::asset::track::{Interpolation, TargetPath, Track};
use crate::curve::{Curve, Keys, Shape, Space};
use crate::error::Result;

mod blended_parabolas;
mod catmull_rom;
mod centripetal;
mod ends;
mod hermite;
mod linear;
mod modified_catmull_rom;
mod monotone;
mod source;

#[cfg(test)]
mod paper_reference;

pub(crate) use blended_parabolas::BlendedParabolas;
pub(crate) use catmull_rom::CatmullRom;
pub(crate) use centripetal::Centripetal;
pub use ends::Ends;
pub(crate) use hermite::Hermite;
pub(crate) use linear::Linear;
pub(crate) use modified_catmull_rom::ModifiedCatmullRom;
pub(crate) use monotone::Monotone;
pub use source::SourceInterpolation;

/// The in- and out-tangents a CUBICSPLINE source carries, per unit of time, `n * dim` each.
#[derive(Clone, Copy, Debug)]
pub struct SourceTangents<'a> {
    /// In-tangents, `n * dim`.
    pub incoming: &'a [f64],
    /// Out-tangents, `n * dim`.
    pub outgoing: &'a [f64],
}

/// What a method fits: the keys, what the source says about them, and the end condition.
#[derive(Clone, Copy, Debug)]
pub struct Input<'a> {
    /// The keys to fit.
    pub keys: Keys<'a>,
    /// The source sampler's interpolation.
    pub interpolation: Interpolation,
    /// The source's CUBICSPLINE tangents, if it has them.
    pub tangents: Option<SourceTangents<'a>>,
    /// Resolved: never [`Ends::Auto`] by the time a method sees it (see [`Ends::resolve`]).
    pub ends: Ends,
}

impl<'a> Input<'a> {
    /// The keys of a glTF track; rotations are quaternions, everything else vectors.
    pub fn from_track(track: &'a Track, ends: Ends) -> Self {
        let space = if track.location.path == TargetPath::Rotation {
            Space::Quaternion
        } else {
            Space::Vector
        };
        let keys = Keys {
            times: &track.times,
            values: &track.values,
            dim: track.dim,
            space,
        };
        Input {
            keys,
            interpolation: track.interpolation,
            tangents: track.tangents.as_ref().map(|t| SourceTangents {
                incoming: &t.incoming,
                outgoing: &t.outgoing,
            }),
            ends: ends.resolve(&keys),
        }
    }

    /// A point series under the paper's uniform parameterisation: keys at 0, 1, 2, ...
    pub fn series(times: &'a [f64], values: &'a [f64], dim: usize) -> Self {
        Input {
            keys: Keys::new(times, values, dim),
            interpolation: Interpolation::Linear,
            tangents: None,
            ends: Ends::Paper,
        }
    }

    /// The same keys with another end condition (resolved here if `auto`).
    pub fn with_ends(self, ends: Ends) -> Self {
        Input {
            ends: ends.resolve(&self.keys),
            ..self
        }
    }
}

/// An interpolation method.
pub trait Method: Sync {
    /// The name on the command line and in reports (`cm`, `bp`, ...).
    fn name(&self) -> &'static str;
    /// A one-line description for `--help` and reports.
    fn summary(&self) -> &'static str;
    /// Whether the method follows the source's own representation (its interpolation or
    /// tangents). Such a method cannot run on a point series, and its quaternions are taken
    /// as stored; the others run on hemisphere-aligned quaternions.
    fn needs_source(&self) -> bool {
        false
    }
    /// Whether `--ends` changes this method's curve.
    fn uses_ends(&self) -> bool {
        true
    }
    /// Fits the curve through `input`'s keys. Every key is on the curve.
    fn fit<'a>(&self, input: &Input<'a>) -> Result<Curve<'a>>;
}

/// Every method, in the order `--help` lists them.
pub static REGISTRY: &[&dyn Method] = &[
    &Linear,
    &Hermite,
    &CatmullRom,
    &ModifiedCatmullRom,
    &BlendedParabolas,
    &Centripetal,
    &Monotone,
    &SourceInterpolation,
];

/// The track `method` fits: rotations hemisphere-aligned for methods that derive tangents
/// from the values, as stored for `source` and `hermite`, which follow the file's own
/// representation; every other path as it is.
pub(crate) fn fitted_track<'t>(
    method: &dyn Method,
    track: &'t Track,
) -> std::borrow::Cow<'t, Track> {
    if track.location.path == TargetPath::Rotation && !method.needs_source() {
        std::borrow::Cow::Owned(track.hemisphere_aligned())
    } else {
        std::borrow::Cow::Borrowed(track)
    }
}

/// The method called `name`.
pub fn by_name(name: &str) -> Option<&'static dyn Method> {
    REGISTRY.iter().copied().find(|m| m.name() == name)
}

/// The names of all methods, for usage messages.
#[cfg(test)]
pub(crate) fn names() -> Vec<&'static str> {
    REGISTRY.iter().map(|m| m.name()).collect()
}

/// Fits a method that derives tangents from three or more keys: with fewer, every such
/// method is linear (docs/paper-notes.md). `fill` sets the tangents of every segment with
/// the method's own ends; then the end condition is applied (`natural` and `clamped`
/// override the end tangents, `loop` runs `fill` on the keys with a ghost key wrapped around
/// at each end, so the real ends become interior keys), and last `finish`, for a method that
/// must adjust all tangents afterwards (monotone's limiter).
pub(crate) fn fit_with_tangents<'a>(
    input: &Input<'a>,
    fill: impl Fn(&Keys<'_>, &mut TangentBuf),
    finish: impl Fn(&Keys<'_>, &mut TangentBuf),
) -> Curve<'a> {
    let keys = input.keys;
    if keys.len() < 3 {
        return Curve::new(keys, Shape::Linear);
    }
    if input.ends == Ends::Loop {
        let (times, values) = ends::with_loop_ghosts(&keys);
        let extended = Keys {
            times: &times,
            values: &values,
            ..keys
        };
        let mut ghost_buf = TangentBuf::new(&extended);
        fill(&extended, &mut ghost_buf);
        finish(&extended, &mut ghost_buf);
        // Extended segment s + 1 is real segment s.
        let dim = keys.dim;
        let real = (keys.len() - 1) * dim;
        let buf = TangentBuf {
            dim,
            outgoing: ghost_buf.outgoing[dim..dim + real].to_vec(),
            incoming: ghost_buf.incoming[dim..dim + real].to_vec(),
        };
        return Curve::new(keys, buf.into_shape());
    }
    let mut buf = TangentBuf::new(&keys);
    fill(&keys, &mut buf);
    ends::apply(input.ends, &keys, &mut buf);
    finish(&keys, &mut buf);
    Curve::new(keys, buf.into_shape())
}

/// A `finish` step that does nothing.
pub(crate) fn no_finish(_: &Keys<'_>, _: &mut TangentBuf) {}

/// Per-segment tangent storage while a method fills it in.
pub(crate) struct TangentBuf {
    dim: usize,
    outgoing: Vec<f64>,
    incoming: Vec<f64>,
}

impl TangentBuf {
    pub(crate) fn new(keys: &Keys<'_>) -> Self {
        let len = keys.len().saturating_sub(1) * keys.dim;
        TangentBuf {
            dim: keys.dim,
            outgoing: vec![0.0; len],
            incoming: vec![0.0; len],
        }
    }

    /// dP/du at the start of segment `seg`.
    pub(crate) fn outgoing(&mut self, seg: usize) -> &mut [f64] {
        &mut self.outgoing[seg * self.dim..(seg + 1) * self.dim]
    }

    /// dP/du at the end of segment `seg`.
    pub(crate) fn incoming(&mut self, seg: usize) -> &mut [f64] {
        &mut self.incoming[seg * self.dim..(seg + 1) * self.dim]
    }

    pub(crate) fn into_shape(self) -> Shape {
        Shape::Hermite {
            outgoing: self.outgoing,
            incoming: self.incoming,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_names_are_unique_and_found() {
        let names = names();
        for (i, n) in names.iter().enumerate() {
            assert!(!names[..i].contains(n), "{n} twice");
            assert_eq!(by_name(n).unwrap().name(), *n);
        }
        assert!(by_name("nope").is_none());
    }

    /// Every method, on non-uniform keys, passes through every key (u = 0 and u = 1 of each
    /// segment), for n = 2, 3, 4 and more.
    #[test]
    fn every_curve_passes_through_its_keys() {
        let times = [0.0, 0.1, 0.35, 0.4, 1.0, 1.7, 1.75];
        let values = [
            0.0, 1.0, 2.0, 1.5, -0.5, 3.0, 0.2, 0.3, 0.1, -1.0, 2.0, 4.0, 0.0, 0.0, 0.0, 5.0, -2.0,
            1.0, 5.5, -2.5, 1.5,
        ];
        let tangents = [0.7; 21];
        for n in 2..=7 {
            let input = Input {
                keys: Keys::new(&times[..n], &values[..3 * n], 3),
                ends: Ends::Paper,
                interpolation: Interpolation::CubicSpline,
                tangents: Some(SourceTangents {
                    incoming: &tangents[..3 * n],
                    outgoing: &tangents[..3 * n],
                }),
            };
            for (method, ends) in REGISTRY.iter().flat_map(|m| {
                [Ends::Paper, Ends::Natural, Ends::Clamped, Ends::Loop].map(|e| (m, e))
            }) {
                let curve = method.fit(&input.with_ends(ends)).unwrap();
                let mut v = [0.0; 3];
                for seg in 0..n - 1 {
                    for (u, key) in [(0.0, seg), (1.0, seg + 1)] {
                        curve.eval_segment(seg, u, &mut v);
                        for c in 0..3 {
                            let want = values[key * 3 + c];
                            assert!(
                                (v[c] - want).abs() < 1e-12,
                                "{} {ends:?} n={n} seg={seg} u={u}: {} vs {want}",
                                method.name(),
                                v[c]
                            );
                        }
                    }
                }
            }
        }
    }
}
