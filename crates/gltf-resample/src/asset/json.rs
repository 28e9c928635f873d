//! The document's JSON values held at their size ([`Json`]), and JSON text written into
//! buffers sized once.
//!
//! `serde_json`'s values keep each object in a hash map (a table of its own, a hash a
//! member, room to grow), about 200 bytes for an object of two members; a file of a
//! million small animations is then mostly maps. A [`Json`] object is the list of its
//! members, found by a scan (glTF's objects hold a few).

use std::borrow::Cow;

use serde::de::{
    Deserialize, DeserializeSeed, Deserializer, Error as _, MapAccess, SeqAccess, Visitor,
};
use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::Number;

/// A JSON value of a document, held at its size: an object is the list of its members in
/// order (no hash table; glTF's own member names are not copied into each), every object
/// and array allocated for exactly what it holds. It reads, edits and writes as
/// `serde_json`'s values do with `preserve_order`: the same members in the same order, a
/// repeated key in its first place with its last value, numbers as their digits were
/// written, the same text written back.
#[derive(Clone, Debug, Default)]
pub enum Json {
    /// `null`.
    #[default]
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number, its digits as written.
    Number(Number),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Json>),
    /// An object.
    Object(Members),
}

/// An object's members, in order, each key once.
#[derive(Clone, Debug, Default)]
pub struct Members(Vec<(Key, Json)>);

/// A member's name: one of glTF's own held by the program, any other by the member.
pub(crate) type Key = Cow<'static, str>;

/// The `null` an absent member or element reads as.
static NULL: Json = Json::Null;

impl Members {
    /// No members.
    pub fn new() -> Members {
        Members::default()
    }

    /// No members, with room for `capacity`.
    pub fn with_capacity(capacity: usize) -> Members {
        Members(Vec::with_capacity(capacity))
    }

    /// How many members.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn position(&self, key: &str) -> Option<usize> {
        self.0.iter().position(|(k, _)| k == key)
    }

    /// The value of `key`.
    pub fn get(&self, key: &str) -> Option<&Json> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// The value of `key`, to change.
    pub fn get_mut(&mut self, key: &str) -> Option<&mut Json> {
        self.0.iter_mut().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// Whether `key` is a member.
    pub fn contains_key(&self, key: &str) -> bool {
        self.position(key).is_some()
    }

    /// Sets `key` to `value`: in its place where it is a member (the old value returned),
    /// else last.
    pub fn insert(&mut self, key: &str, value: Json) -> Option<Json> {
        match self.position(key) {
            Some(i) => Some(std::mem::replace(&mut self.0[i].1, value)),
            None => {
                self.0.push((key_of(key), value));
                None
            }
        }
    }

    /// Takes `key` out, the last member moved into its place (as `serde_json`'s maps
    /// remove with `preserve_order`).
    pub fn remove(&mut self, key: &str) -> Option<Json> {
        let i = self.position(key)?;
        Some(self.0.swap_remove(i).1)
    }

    /// Takes `key` out, the members after it moved up.
    pub fn shift_remove(&mut self, key: &str) -> Option<Json> {
        let i = self.position(key)?;
        Some(self.0.remove(i).1)
    }

    /// The value of `key`, set to `make()` first where it is not a member.
    pub fn get_or_insert_with(&mut self, key: &str, make: impl FnOnce() -> Json) -> &mut Json {
        let i = self.position(key).unwrap_or_else(|| {
            self.0.push((key_of(key), make()));
            self.0.len() - 1
        });
        &mut self.0[i].1
    }

    /// The members, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Json)> {
        self.0.iter().map(member_ref)
    }

    /// The keys, in order.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(k, _)| &**k)
    }

    /// The values, in order.
    pub fn values(&self) -> impl Iterator<Item = &Json> {
        self.0.iter().map(|(_, v)| v)
    }

    /// The values, in order, to change.
    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut Json> {
        self.0.iter_mut().map(|(_, v)| v)
    }
}

impl<'a> IntoIterator for &'a Members {
    type Item = (&'a str, &'a Json);
    type IntoIter = std::iter::Map<std::slice::Iter<'a, (Key, Json)>, MemberRef>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter().map(member_ref)
    }
}

type MemberRef = for<'m> fn(&'m (Key, Json)) -> (&'m str, &'m Json);

fn member_ref(member: &(Key, Json)) -> (&str, &Json) {
    (&member.0, &member.1)
}

/// The member names of glTF 2.0 and of the extensions this program reads, sorted: a key
/// among them is held as the program's own text, not copied into each object.
const GLTF_KEYS: [&str; 123] = [
    "COLOR_0",
    "EXT_meshopt_compression",
    "JOINTS_0",
    "KHR_animation_pointer",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_variants",
    "KHR_mesh_quantization",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "NORMAL",
    "POSITION",
    "TANGENT",
    "TEXCOORD_0",
    "TEXCOORD_1",
    "WEIGHTS_0",
    "accessor",
    "accessors",
    "alphaCutoff",
    "alphaMode",
    "animations",
    "aspectRatio",
    "asset",
    "attributes",
    "baseColorFactor",
    "baseColorTexture",
    "buffer",
    "bufferView",
    "bufferViews",
    "buffers",
    "byteLength",
    "byteOffset",
    "byteStride",
    "camera",
    "cameras",
    "channels",
    "children",
    "color",
    "componentType",
    "copyright",
    "count",
    "doubleSided",
    "emissiveFactor",
    "emissiveTexture",
    "extensions",
    "extensionsRequired",
    "extensionsUsed",
    "extras",
    "filter",
    "generator",
    "images",
    "index",
    "indices",
    "innerConeAngle",
    "input",
    "intensity",
    "interpolation",
    "inverseBindMatrices",
    "joints",
    "light",
    "lights",
    "magFilter",
    "material",
    "materials",
    "matrix",
    "max",
    "mesh",
    "meshes",
    "metallicFactor",
    "metallicRoughnessTexture",
    "mimeType",
    "min",
    "minFilter",
    "minVersion",
    "mode",
    "name",
    "node",
    "nodes",
    "normalTexture",
    "normalized",
    "occlusionTexture",
    "offset",
    "orthographic",
    "outerConeAngle",
    "output",
    "path",
    "pbrMetallicRoughness",
    "perspective",
    "pointer",
    "primitives",
    "range",
    "rotation",
    "roughnessFactor",
    "sampler",
    "samplers",
    "scale",
    "scene",
    "scenes",
    "skin",
    "skins",
    "source",
    "sparse",
    "spot",
    "strength",
    "target",
    "targets",
    "texCoord",
    "texture",
    "textures",
    "translation",
    "type",
    "uri",
    "values",
    "version",
    "weights",
    "wrapS",
    "wrapT",
    "xmag",
    "yfov",
    "ymag",
    "zfar",
    "znear",
];

/// glTF's own text for the name `key`, where it is one of [`GLTF_KEYS`].
fn known_key(key: &str) -> Option<&'static str> {
    GLTF_KEYS.binary_search(&key).ok().map(|i| GLTF_KEYS[i])
}

/// `key` as a [`Key`]: glTF's own name where it is one, else a copy.
fn key_of(key: &str) -> Key {
    known_key(key).map_or_else(|| Cow::Owned(key.to_owned()), Cow::Borrowed)
}

impl PartialEq for Members {
    /// The same keys with equal values, in any order (as `serde_json`'s maps compare).
    fn eq(&self, other: &Members) -> bool {
        self.len() == other.len() && self.iter().all(|(k, v)| other.get(k) == Some(v))
    }
}

impl Json {
    /// The member `key` of an object (an array's elements: [`Json::get_index`]).
    pub fn get(&self, key: &str) -> Option<&Json> {
        self.as_object()?.get(key)
    }

    /// The member `key` of an object, to change.
    pub fn get_mut(&mut self, key: &str) -> Option<&mut Json> {
        self.as_object_mut()?.get_mut(key)
    }

    /// Element `index` of an array.
    pub fn get_index(&self, index: usize) -> Option<&Json> {
        self.as_array()?.get(index)
    }

    /// The members of an object.
    pub fn as_object(&self) -> Option<&Members> {
        match self {
            Json::Object(members) => Some(members),
            _ => None,
        }
    }

    /// The members of an object, to change.
    pub fn as_object_mut(&mut self) -> Option<&mut Members> {
        match self {
            Json::Object(members) => Some(members),
            _ => None,
        }
    }

    /// The elements of an array.
    pub fn as_array(&self) -> Option<&Vec<Json>> {
        match self {
            Json::Array(items) => Some(items),
            _ => None,
        }
    }

    /// The elements of an array, to change.
    pub fn as_array_mut(&mut self) -> Option<&mut Vec<Json>> {
        match self {
            Json::Array(items) => Some(items),
            _ => None,
        }
    }

    /// A string's text.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Json::String(text) => Some(text),
            _ => None,
        }
    }

    /// A number that is an integer from 0 to 2⁶⁴ - 1, written as one.
    pub fn as_u64(&self) -> Option<u64> {
        self.as_number()?.as_u64()
    }

    /// A number that is an integer from -2⁶³ to 2⁶³ - 1, written as one.
    pub fn as_i64(&self) -> Option<i64> {
        self.as_number()?.as_i64()
    }

    /// A number, as the nearest `f64`.
    pub fn as_f64(&self) -> Option<f64> {
        self.as_number()?.as_f64()
    }

    /// A number.
    pub fn as_number(&self) -> Option<&Number> {
        match self {
            Json::Number(n) => Some(n),
            _ => None,
        }
    }

    /// A boolean.
    pub fn as_bool(&self) -> Option<bool> {
        match self {
            Json::Bool(b) => Some(*b),
            _ => None,
        }
    }

    /// Whether it is an object.
    pub fn is_object(&self) -> bool {
        matches!(self, Json::Object(_))
    }

    /// Whether it is an array.
    pub fn is_array(&self) -> bool {
        matches!(self, Json::Array(_))
    }

    /// Whether it is `null`.
    pub fn is_null(&self) -> bool {
        matches!(self, Json::Null)
    }

    /// The value, `null` left in its place.
    pub fn take(&mut self) -> Json {
        std::mem::take(self)
    }

    /// The same value as `serde_json`'s.
    pub fn to_value(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("JSON values convert")
    }
}

impl std::ops::Index<&str> for Json {
    type Output = Json;
    /// The member `key`, `null` where there is none (or this is not an object).
    fn index(&self, key: &str) -> &Json {
        self.get(key).unwrap_or(&NULL)
    }
}

impl std::ops::Index<&String> for Json {
    type Output = Json;
    /// The member `key` ([`Json`]'s `Index<&str>`).
    fn index(&self, key: &String) -> &Json {
        &self[key.as_str()]
    }
}

impl std::ops::Index<usize> for Json {
    type Output = Json;
    /// Element `index`, `null` where there is none (or this is not an array).
    fn index(&self, index: usize) -> &Json {
        self.get_index(index).unwrap_or(&NULL)
    }
}

impl std::ops::IndexMut<&str> for Json {
    /// The member `key`, added as `null` where there is none (a `null` becomes an empty
    /// object first). Panics on anything else but an object.
    fn index_mut(&mut self, key: &str) -> &mut Json {
        if self.is_null() {
            *self = Json::Object(Members::default());
        }
        match self {
            Json::Object(members) => members.get_or_insert_with(key, || Json::Null),
            _ => panic!("cannot access key {key:?} of a JSON value that is not an object"),
        }
    }
}

impl std::ops::IndexMut<usize> for Json {
    /// Element `index` of an array. Panics where there is none.
    fn index_mut(&mut self, index: usize) -> &mut Json {
        match self {
            Json::Array(items) => {
                let len = items.len();
                items.get_mut(index).unwrap_or_else(|| {
                    panic!("cannot access index {index} of a JSON array of length {len}")
                })
            }
            _ => panic!("cannot access index {index} of a JSON value that is not an array"),
        }
    }
}

impl PartialEq for Json {
    fn eq(&self, other: &Json) -> bool {
        match (self, other) {
            (Json::Null, Json::Null) => true,
            (Json::Bool(a), Json::Bool(b)) => a == b,
            (Json::Number(a), Json::Number(b)) => a == b,
            (Json::String(a), Json::String(b)) => a == b,
            (Json::Array(a), Json::Array(b)) => a == b,
            (Json::Object(a), Json::Object(b)) => a == b,
            _ => false,
        }
    }
}

impl PartialEq<serde_json::Value> for Json {
    fn eq(&self, other: &serde_json::Value) -> bool {
        self.to_value() == *other
    }
}

impl PartialEq<str> for Json {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == Some(other)
    }
}

impl PartialEq<&str> for Json {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == Some(*other)
    }
}

impl PartialEq<bool> for Json {
    fn eq(&self, other: &bool) -> bool {
        self.as_bool() == Some(*other)
    }
}

macro_rules! eq_number {
    ($($t:ty => $as:ident),*) => {$(
        impl PartialEq<$t> for Json {
            fn eq(&self, other: &$t) -> bool {
                self.$as() == Some(*other as _)
            }
        }
    )*};
}
eq_number!(i32 => as_i64, i64 => as_i64, u32 => as_u64, u64 => as_u64, usize => as_u64, f64 => as_f64);

impl std::fmt::Display for Json {
    /// The value as compact JSON text.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = serde_json::to_string(self).map_err(|_| std::fmt::Error)?;
        f.write_str(&text)
    }
}

macro_rules! from_number {
    ($($t:ty),*) => {$(
        impl From<$t> for Json {
            fn from(n: $t) -> Json {
                Json::Number(n.into())
            }
        }
    )*};
}
from_number!(u8, u16, u32, u64, usize, i32, i64);

impl From<f32> for Json {
    /// The number `n`, its shortest digits as an `f32` (`null` where not finite), as
    /// `serde_json` writes it.
    fn from(n: f32) -> Json {
        serde_json::Value::from(n).into()
    }
}

impl From<f64> for Json {
    /// The number `n` (`null` where not finite).
    fn from(n: f64) -> Json {
        Number::from_f64(n).map_or(Json::Null, Json::Number)
    }
}

impl From<bool> for Json {
    fn from(b: bool) -> Json {
        Json::Bool(b)
    }
}

impl From<&str> for Json {
    fn from(text: &str) -> Json {
        Json::String(text.to_owned())
    }
}

impl From<String> for Json {
    fn from(text: String) -> Json {
        Json::String(text)
    }
}

impl From<Vec<Json>> for Json {
    fn from(items: Vec<Json>) -> Json {
        Json::Array(items)
    }
}

impl From<serde_json::Value> for Json {
    /// `serde_json`'s value as a [`Json`]: the same members in the same order.
    fn from(value: serde_json::Value) -> Json {
        use serde_json::Value;
        match value {
            Value::Null => Json::Null,
            Value::Bool(b) => Json::Bool(b),
            Value::Number(n) => Json::Number(n),
            Value::String(s) => Json::String(s),
            Value::Array(items) => Json::Array(items.into_iter().map(Json::from).collect()),
            Value::Object(map) => Json::Object(Members(
                map.into_iter()
                    .map(|(k, v)| (key_of(&k), Json::from(v)))
                    .collect(),
            )),
        }
    }
}

impl Serialize for Json {
    /// As `serde_json` writes its values.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Json::Null => serializer.serialize_unit(),
            Json::Bool(b) => serializer.serialize_bool(*b),
            Json::Number(n) => n.serialize(serializer),
            Json::String(s) => serializer.serialize_str(s),
            Json::Array(items) => serializer.collect_seq(items),
            Json::Object(members) => {
                let mut map = serializer.serialize_map(Some(members.len()))?;
                for (key, value) in members {
                    map.serialize_entry(key, value)?;
                }
                map.end()
            }
        }
    }
}

/// `serde_json::json!`'s value as a [`Json`], for tests.
#[cfg(test)]
macro_rules! json_doc {
    ($($t:tt)+) => {
        $crate::asset::json::Json::from(serde_json::json!($($t)+))
    };
}
#[cfg(test)]
pub(crate) use json_doc;

/// Reads `text` as JSON, each object and array at its length.
pub(crate) fn from_slice(text: &[u8]) -> serde_json::Result<Json> {
    serde_json::from_slice(text)
}

/// An object of `members`, in order, allocated for just them (as many as the iterator
/// says it holds at least).
pub(crate) fn object<'a>(members: impl IntoIterator<Item = (&'a str, Json)>) -> Json {
    let members = members.into_iter();
    let mut object = Members::with_capacity(members.size_hint().0);
    for (key, value) in members {
        object.insert(key, value);
    }
    Json::Object(object)
}

/// Writes `value` as JSON text (pretty-printed where `pretty`) into `out`.
pub(crate) fn write_text(
    value: &impl serde::Serialize,
    pretty: bool,
    out: impl std::io::Write,
) -> std::io::Result<()> {
    match pretty {
        true => serde_json::to_writer_pretty(out, value),
        false => serde_json::to_writer(out, value),
    }
    .map_err(std::io::Error::from)
}

/// The length of `value`'s JSON text ([`write_text`]), counted: no text is made.
pub(crate) fn text_len(value: &impl serde::Serialize, pretty: bool) -> usize {
    let mut counted = Counted(0);
    write_text(value, pretty, &mut counted).expect("JSON values serialize");
    counted.0
}

/// `value` as JSON text (pretty-printed where `pretty`), in a vector allocated once for it
/// and `tail` bytes more: a text of any size is never grown, which would copy it and, for a
/// while, hold it twice over.
pub(crate) fn to_vec_exact(value: &impl serde::Serialize, pretty: bool, tail: usize) -> Vec<u8> {
    let mut text = Vec::with_capacity(text_len(value, pretty) + tail);
    write_text(value, pretty, &mut text).expect("JSON values serialize");
    text
}

/// A writer that counts what it is given.
struct Counted(usize);

impl std::io::Write for Counted {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0 += bytes.len();
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(JsonVisitor)
    }
}

/// The key under which `serde_json` (with `arbitrary_precision`) hands a number's digits to
/// a visitor, as a one-member map.
const NUMBER_TOKEN: &str = "$serde_json::private::Number";

/// Objects of more members than this find repeated keys by a hash set, not by a scan.
const SCAN_UP_TO: usize = 16;

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Json, E> {
        Ok(Json::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Json, E> {
        Ok(v.into())
    }

    fn visit_u64<E>(self, v: u64) -> Result<Json, E> {
        Ok(v.into())
    }

    fn visit_f64<E>(self, v: f64) -> Result<Json, E> {
        Ok(v.into())
    }

    fn visit_str<E>(self, v: &str) -> Result<Json, E> {
        Ok(Json::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Json, E> {
        Ok(Json::String(v))
    }

    fn visit_unit<E>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }

    fn visit_none<E>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        items.shrink_to_fit();
        Ok(Json::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        let Some(first) = map.next_key_seed(KeySeed)? else {
            return Ok(Json::Object(Members::default()));
        };
        if first == NUMBER_TOKEN {
            // A number, its digits kept as written.
            let digits: String = map.next_value()?;
            return digits.parse().map(Json::Number).map_err(A::Error::custom);
        }
        let mut members = vec![(first, map.next_value::<Json>()?)];
        // A repeated key keeps its first place and its last value, as `serde_json` reads
        // it; a long object finds its keys by hash.
        let mut places: Option<std::collections::HashMap<Key, usize>> = None;
        while let Some(key) = map.next_key_seed(KeySeed)? {
            let value: Json = map.next_value()?;
            if members.len() == SCAN_UP_TO {
                let seen = members.iter().enumerate().map(|(i, (k, _))| (k.clone(), i));
                places = Some(seen.collect());
            }
            let place = match &mut places {
                Some(places) => {
                    let next = members.len();
                    let at = *places.entry(key.clone()).or_insert(next);
                    (at < next).then_some(at)
                }
                None => members.iter().position(|(k, _)| *k == key),
            };
            match place {
                Some(at) => members[at].1 = value,
                None => members.push((key, value)),
            }
        }
        members.shrink_to_fit();
        Ok(Json::Object(Members(members)))
    }
}

/// Reads a member's name as a [`Key`], looked up before anything is copied.
struct KeySeed;

impl<'de> DeserializeSeed<'de> for KeySeed {
    type Value = Key;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Key, D::Error> {
        deserializer.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for KeySeed {
    type Value = Key;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a member's name")
    }

    fn visit_str<E>(self, v: &str) -> Result<Key, E> {
        Ok(key_of(v))
    }

    fn visit_string<E>(self, v: String) -> Result<Key, E> {
        Ok(known_key(&v).map_or(Cow::Owned(v), Cow::Borrowed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_those_serde_json_reads() {
        let text = br#"{"b": [1, 2.50, -0, 1e400, 123456789012345678901234567890],
            "a": {"x": null, "y": true, "x": "last"}, "s": "\u00e9\n", "e": {}, "f": []}"#;
        let ours = from_slice(text).unwrap();
        let theirs: serde_json::Value = serde_json::from_slice(text).unwrap();
        assert_eq!(ours, theirs);
        assert_eq!(
            serde_json::to_string(&ours).unwrap(),
            serde_json::to_string(&theirs).unwrap()
        );
        // Digits as written, the first place of a repeated key.
        assert_eq!(ours["b"][1].to_string(), "2.50");
        let keys: Vec<&str> = ours["a"].as_object().unwrap().keys().collect();
        assert_eq!(keys, ["x", "y"]);
        assert_eq!(ours["a"]["x"], "last");
        assert!(from_slice(b"[1, 2").is_err());
    }

    #[test]
    fn a_long_object_keeps_repeated_keys_as_serde_json_does() {
        // Past SCAN_UP_TO members, repeats are found by hash: the same members in the
        // same order, each first place with its last value.
        let members: Vec<String> = (0..40)
            .map(|i| format!("\"k{}\": {i}", (i * 7) % 23))
            .collect();
        let text = format!("{{{}}}", members.join(", "));
        let ours = from_slice(text.as_bytes()).unwrap();
        let theirs: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(ours.as_object().unwrap().len(), 23);
        assert_eq!(
            serde_json::to_string(&ours).unwrap(),
            serde_json::to_string(&theirs).unwrap()
        );
    }

    #[test]
    fn gltf_keys_are_sorted_and_found() {
        assert!(GLTF_KEYS.windows(2).all(|w| w[0] < w[1]));
        assert!(GLTF_KEYS
            .iter()
            .all(|k| matches!(key_of(k), Cow::Borrowed(_))));
        assert!(matches!(key_of("_MY_ATTRIBUTE"), Cow::Owned(k) if k == "_MY_ATTRIBUTE"));
        let members = from_slice(br#"{"samplers": 1, "\u0073amplers": 2, "x\ny": 3}"#).unwrap();
        let keys: Vec<&str> = members.as_object().unwrap().keys().collect();
        assert_eq!(keys, ["samplers", "x\ny"]);
        assert_eq!(members["samplers"], 2);
    }

    #[test]
    fn objects_hold_no_room_beyond_their_members() {
        let value = from_slice(br#"{"a": [1, 2, 3], "b": {"c": 1, "d": 2, "e": 3}}"#).unwrap();
        assert_eq!(value["a"].as_array().unwrap().capacity(), 3);
        assert_eq!(value.as_object().unwrap().len(), 2);
        let built = object([("x", Json::Null), ("y", 1.into())]);
        assert_eq!(
            serde_json::to_string(&built).unwrap(),
            r#"{"x":null,"y":1}"#
        );
        for pretty in [false, true] {
            let text = to_vec_exact(&value, pretty, 5);
            let plain = match pretty {
                false => serde_json::to_vec(&value).unwrap(),
                true => serde_json::to_vec_pretty(&value).unwrap(),
            };
            assert_eq!(text, plain);
            assert_eq!(text.capacity(), plain.len() + 5);
        }
    }
}
