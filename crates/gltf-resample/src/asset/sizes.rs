//! How many bytes a document's animations hold: the accessors their samplers read.

use crate::asset::json::Json;

/// A document as its byte counts read it: a sampler's accessors and an accessor's bytes.
/// The JSON document is one; the output as written, with its additions, another.
pub(crate) trait Sizes {
    /// The document's JSON.
    fn json(&self) -> &Json;

    /// The accessors (input, output) that sampler `s` of animation `a` reads.
    fn sampler_accessors(&self, a: usize, s: usize) -> [Option<u64>; 2] {
        sampler_accessors(self.json(), a, s)
    }

    /// The bytes of accessor `index`.
    fn accessor_bytes(&self, index: usize) -> u64 {
        accessor_bytes(self.json(), index)
    }
}

impl Sizes for Json {
    fn json(&self) -> &Json {
        self
    }
}

/// The accessors (input, output) that sampler `s` of animation `a` of `json` reads.
pub(crate) fn sampler_accessors(json: &Json, a: usize, s: usize) -> [Option<u64>; 2] {
    let sampler = &json["animations"][a]["samplers"][s];
    [sampler["input"].as_u64(), sampler["output"].as_u64()]
}

/// The bytes of accessor `index` of `json`: its count times its element's size, as a
/// player reads it.
pub(crate) fn accessor_bytes(json: &Json, index: usize) -> u64 {
    let accessor = &json["accessors"][index];
    let element = element_bytes(
        accessor["type"].as_str(),
        accessor["componentType"].as_u64(),
    );
    accessor["count"].as_u64().unwrap_or(0) * element
}

/// The bytes of one element of an accessor of `element` type (`SCALAR`, `VEC3`, ...) and
/// `component_type`: its components times the size of one (0 for what is neither).
pub(crate) fn element_bytes(element: Option<&str>, component_type: Option<u64>) -> u64 {
    let components = match element {
        Some("SCALAR") => 1,
        Some("VEC2") => 2,
        Some("VEC3") => 3,
        Some("VEC4" | "MAT2") => 4,
        Some("MAT3") => 9,
        Some("MAT4") => 16,
        _ => 0,
    };
    let size = match component_type {
        Some(5120 | 5121) => 1,
        Some(5122 | 5123) => 2,
        Some(5125 | 5126) => 4,
        _ => 0,
    };
    components * size
}

/// The bytes of the accessors channel `c` of animation `a` reads (its sampler's input and
/// output).
pub(crate) fn channel_bytes(document: &impl Sizes, a: usize, c: usize) -> u64 {
    let sampler = document.json()["animations"][a]["channels"][c]["sampler"]
        .as_u64()
        .unwrap_or(u64::MAX);
    let sampler = usize::try_from(sampler).unwrap_or(usize::MAX);
    document
        .sampler_accessors(a, sampler)
        .into_iter()
        .flatten()
        .map(|i| document.accessor_bytes(i as usize))
        .sum()
}

/// The bytes of every accessor any animation sampler reads, each counted once (a time
/// accessor shared by several samplers is stored once).
pub(crate) fn animation_bytes(document: &impl Sizes) -> u64 {
    let animations = document.json()["animations"].as_array();
    let mut used: Vec<usize> = animations
        .into_iter()
        .flatten()
        .enumerate()
        .flat_map(|(a, animation)| {
            let samplers = animation["samplers"].as_array().map_or(0, Vec::len);
            (0..samplers).flat_map(move |s| document.sampler_accessors(a, s))
        })
        .flatten()
        .map(|i| i as usize)
        .collect();
    used.sort_unstable();
    used.dedup();
    used.into_iter().map(|i| document.accessor_bytes(i)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_are_counts_times_element_sizes_each_accessor_once() {
        let json = crate::asset::json::json_doc!({
            "accessors": [
                {"count": 10, "type": "SCALAR", "componentType": 5126},
                {"count": 10, "type": "VEC4", "componentType": 5122},
                {"count": 10, "type": "VEC3", "componentType": 5126},
            ],
            "animations": [{
                "samplers": [{"input": 0, "output": 1}, {"input": 0, "output": 2}],
                "channels": [{"sampler": 0}, {"sampler": 1}],
            }],
        });
        assert_eq!(channel_bytes(&json, 0, 0), 40 + 80);
        assert_eq!(channel_bytes(&json, 0, 1), 40 + 120);
        assert_eq!(animation_bytes(&json), 40 + 80 + 120);
    }
}
