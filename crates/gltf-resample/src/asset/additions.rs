//! The samplers and accessors a layout adds, held as a few numbers each and written into
//! the document's text where they belong.
//!
//! As JSON values, every baked channel's new sampler and accessor would hold hundreds of
//! bytes (two objects, a member and a number each), more than the animation it replaces
//! takes in the input; a million channels would hold gigabytes of them. Here a
//! new sampler is a `null` in its animation's `samplers` and a row in [`Additions`], and
//! the new accessors follow the document's own when the text is written, member for member
//! as the values would have been.

use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};

use crate::asset::json::Json;

/// A new LINEAR sampler: `null` at `sampler` in the `samplers` of animation `animation`,
/// written over accessors `input` and `output`.
pub(crate) struct NewSampler {
    pub animation: usize,
    pub sampler: usize,
    pub input: usize,
    pub output: usize,
}

/// A new accessor, in the one buffer view of the new data.
pub(crate) struct NewAccessor {
    pub byte_offset: usize,
    /// 5126 (float) or 5122 (normalized signed short).
    pub component_type: u32,
    pub count: usize,
    /// `SCALAR`, `VEC2`, `VEC3` or `VEC4`.
    pub element: &'static str,
    /// Key times' `min` and `max`, which the spec requires of a sampler's input.
    pub bounds: Option<(f32, f32)>,
}

impl NewAccessor {
    /// Its bytes as a player reads them: count × components × component size.
    pub(crate) fn bytes(&self) -> u64 {
        let element = Some(self.element);
        let component_type = Some(u64::from(self.component_type));
        self.count as u64 * crate::asset::sizes::element_bytes(element, component_type)
    }
}

/// What a layout adds to the document.
#[derive(Default)]
pub(crate) struct Additions {
    /// By animation, then by place in its `samplers`.
    pub samplers: Vec<NewSampler>,
    /// Accessors `first_accessor` on, after the document's own.
    pub accessors: Vec<NewAccessor>,
    pub first_accessor: usize,
    /// The buffer view every new accessor lies in.
    pub view: usize,
}

impl Additions {
    /// The new sampler at `sampler` of animation `animation`, if that place is one.
    fn sampler(&self, animation: usize, sampler: usize) -> Option<&NewSampler> {
        let key = |s: &NewSampler| (s.animation, s.sampler);
        self.samplers
            .binary_search_by_key(&(animation, sampler), key)
            .ok()
            .map(|i| &self.samplers[i])
    }
}

/// The document as it is written: `root` with its [`Additions`] in place.
pub(crate) struct Written<'a> {
    pub root: &'a Json,
    pub additions: &'a Additions,
}

impl crate::asset::sizes::Sizes for Written<'_> {
    fn json(&self) -> &Json {
        self.root
    }

    fn sampler_accessors(&self, animation: usize, sampler: usize) -> [Option<u64>; 2] {
        if let Some(new) = self.additions.sampler(animation, sampler) {
            return [Some(new.input as u64), Some(new.output as u64)];
        }
        crate::asset::sizes::sampler_accessors(self.root, animation, sampler)
    }

    fn accessor_bytes(&self, index: usize) -> u64 {
        let additions = self.additions;
        match index.checked_sub(additions.first_accessor) {
            Some(k) if k < additions.accessors.len() => additions.accessors[k].bytes(),
            _ => crate::asset::sizes::accessor_bytes(self.root, index),
        }
    }
}

impl Serialize for Written<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let Json::Object(members) = self.root else {
            return self.root.serialize(serializer);
        };
        let mut map = serializer.serialize_map(Some(members.len()))?;
        for (key, value) in members {
            match (key, value) {
                ("animations", Json::Array(list)) => {
                    map.serialize_entry(key, &Animations(list, &self.additions.samplers))?
                }
                ("accessors", Json::Array(list)) => {
                    map.serialize_entry(key, &Accessors(list, self.additions))?
                }
                _ => map.serialize_entry(key, value)?,
            }
        }
        map.end()
    }
}

/// The document's animations, with the new samplers (sorted as [`Additions`] keeps them).
struct Animations<'a>(&'a [Json], &'a [NewSampler]);

impl Serialize for Animations<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.0.len()))?;
        let mut rest = self.1;
        for (a, animation) in self.0.iter().enumerate() {
            let (own, after) = rest.split_at(rest.partition_point(|s| s.animation == a));
            rest = after;
            match animation {
                Json::Object(members) if !own.is_empty() => {
                    seq.serialize_element(&Animation(members, own))?
                }
                _ => seq.serialize_element(animation)?,
            }
        }
        seq.end()
    }
}

/// An animation's members, its new samplers in their places.
struct Animation<'a>(&'a crate::asset::json::Members, &'a [NewSampler]);

impl Serialize for Animation<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (key, value) in self.0 {
            match (key, value) {
                ("samplers", Json::Array(list)) => {
                    map.serialize_entry(key, &Samplers(list, self.1))?
                }
                _ => map.serialize_entry(key, value)?,
            }
        }
        map.end()
    }
}

/// An animation's samplers: each `null` is the next new one.
struct Samplers<'a>(&'a [Json], &'a [NewSampler]);

impl Serialize for Samplers<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(self.0.len()))?;
        let mut new = self.1.iter();
        for (s, sampler) in self.0.iter().enumerate() {
            match (sampler, new.as_slice().first()) {
                (Json::Null, Some(next)) if next.sampler == s => {
                    new.next();
                    seq.serialize_element(&SamplerText(next))?
                }
                _ => seq.serialize_element(sampler)?,
            }
        }
        seq.end()
    }
}

struct SamplerText<'a>(&'a NewSampler);

impl Serialize for SamplerText<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(3))?;
        map.serialize_entry("input", &self.0.input)?;
        map.serialize_entry("output", &self.0.output)?;
        map.serialize_entry("interpolation", "LINEAR")?;
        map.end()
    }
}

/// The document's accessors, then the new ones.
struct Accessors<'a>(&'a [Json], &'a Additions);

impl Serialize for Accessors<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let additions = self.1;
        let mut seq = serializer.serialize_seq(Some(self.0.len() + additions.accessors.len()))?;
        for accessor in self.0 {
            seq.serialize_element(accessor)?;
        }
        for accessor in &additions.accessors {
            seq.serialize_element(&AccessorText(accessor, additions.view))?;
        }
        seq.end()
    }
}

struct AccessorText<'a>(&'a NewAccessor, usize);

impl Serialize for AccessorText<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let a = self.0;
        let normalized = a.component_type == 5122;
        let members = 5 + 2 * usize::from(a.bounds.is_some()) + usize::from(normalized);
        let mut map = serializer.serialize_map(Some(members))?;
        map.serialize_entry("bufferView", &self.1)?;
        map.serialize_entry("byteOffset", &a.byte_offset)?;
        map.serialize_entry("componentType", &a.component_type)?;
        map.serialize_entry("count", &a.count)?;
        map.serialize_entry("type", a.element)?;
        if let Some((min, max)) = a.bounds {
            map.serialize_entry("min", &[min][..])?;
            map.serialize_entry("max", &[max][..])?;
        }
        if normalized {
            map.serialize_entry("normalized", &true)?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::sizes::Sizes;
    use serde_json::json;

    #[test]
    fn the_text_is_that_of_the_values_it_stands_for() {
        let root = crate::asset::json::json_doc!({
            "accessors": [{"count": 1}],
            "animations": [
                {"samplers": [{"input": 0}], "channels": []},
                {"name": "a", "samplers": [null, {"input": 0}, null]},
            ],
            "asset": {"version": "2.0"},
        });
        let additions = Additions {
            samplers: vec![
                NewSampler {
                    animation: 1,
                    sampler: 0,
                    input: 1,
                    output: 2,
                },
                NewSampler {
                    animation: 1,
                    sampler: 2,
                    input: 1,
                    output: 3,
                },
            ],
            accessors: vec![
                NewAccessor {
                    byte_offset: 0,
                    component_type: 5126,
                    count: 2,
                    element: "SCALAR",
                    bounds: Some((0.1, 1.5)),
                },
                NewAccessor {
                    byte_offset: 8,
                    component_type: 5126,
                    count: 2,
                    element: "VEC3",
                    bounds: None,
                },
                NewAccessor {
                    byte_offset: 32,
                    component_type: 5122,
                    count: 2,
                    element: "VEC4",
                    bounds: None,
                },
            ],
            first_accessor: 1,
            view: 7,
        };
        // The same document with the values written out, as `serde_json` builds them.
        let sampler =
            |i: usize, o: usize| json!({"input": i, "output": o, "interpolation": "LINEAR"});
        let expected = json!({
            "accessors": [
                {"count": 1},
                {"bufferView": 7, "byteOffset": 0, "componentType": 5126, "count": 2,
                 "type": "SCALAR", "min": [0.1f32], "max": [1.5f32]},
                {"bufferView": 7, "byteOffset": 8, "componentType": 5126, "count": 2,
                 "type": "VEC3"},
                {"bufferView": 7, "byteOffset": 32, "componentType": 5122, "count": 2,
                 "type": "VEC4", "normalized": true},
            ],
            "animations": [
                {"samplers": [{"input": 0}], "channels": []},
                {"name": "a", "samplers": [sampler(1, 2), {"input": 0}, sampler(1, 3)]},
            ],
            "asset": {"version": "2.0"},
        });
        let written = Written {
            root: &root,
            additions: &additions,
        };
        for pretty in [false, true] {
            let ours = crate::asset::json::to_vec_exact(&written, pretty, 0);
            let theirs = crate::asset::json::to_vec_exact(&expected, pretty, 0);
            assert_eq!(
                String::from_utf8(ours).unwrap(),
                String::from_utf8(theirs).unwrap()
            );
        }
        // Sizes read the new samplers and accessors where they stand.
        assert_eq!(written.sampler_accessors(1, 2), [Some(1), Some(3)]);
        assert_eq!(written.sampler_accessors(1, 1), [Some(0), None]);
        assert_eq!(
            [0, 1, 2, 3].map(|i| written.accessor_bytes(i)),
            [0, 8, 24, 16]
        );
    }
}
