//! How many bytes a document's animations hold: the accessors their samplers read.

use serde_json::Value;

/// The bytes of accessor `index` of `json`: its count times its element's size (its
/// components times the size of its component type), as a player reads it.
pub(crate) fn accessor_bytes(json: &Value, index: usize) -> u64 {
    let accessor = &json["accessors"][index];
    let components = match accessor["type"].as_str() {
        Some("SCALAR") => 1,
        Some("VEC2") => 2,
        Some("VEC3") => 3,
        Some("VEC4" | "MAT2") => 4,
        Some("MAT3") => 9,
        Some("MAT4") => 16,
        _ => 0,
    };
    let size = match accessor["componentType"].as_u64() {
        Some(5120 | 5121) => 1,
        Some(5122 | 5123) => 2,
        Some(5125 | 5126) => 4,
        _ => 0,
    };
    accessor["count"].as_u64().unwrap_or(0) * components * size
}

/// The bytes of the accessors channel `c` of animation `a` reads (its sampler's input and
/// output).
pub(crate) fn channel_bytes(json: &Value, a: usize, c: usize) -> u64 {
    let animation = &json["animations"][a];
    let sampler = animation["channels"][c]["sampler"]
        .as_u64()
        .unwrap_or(u64::MAX);
    let sampler = &animation["samplers"][sampler as usize];
    ["input", "output"]
        .iter()
        .filter_map(|k| sampler[k].as_u64())
        .map(|i| accessor_bytes(json, i as usize))
        .sum()
}

/// The bytes of every accessor any animation sampler reads, each counted once (a time
/// accessor shared by several samplers is stored once).
pub(crate) fn animation_bytes(json: &Value) -> u64 {
    let mut used: Vec<usize> = json["animations"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|a| a["samplers"].as_array().into_iter().flatten())
        .flat_map(|s| [s["input"].as_u64(), s["output"].as_u64()])
        .flatten()
        .map(|i| i as usize)
        .collect();
    used.sort_unstable();
    used.dedup();
    used.into_iter().map(|i| accessor_bytes(json, i)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_are_counts_times_element_sizes_each_accessor_once() {
        let json = serde_json::json!({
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
