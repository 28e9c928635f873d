//! The document's JSON values held at their size: every object and array allocated for
//! exactly the members it has.
//!
//! `serde_json` grows an object's members and an array's elements as it reads them, so a
//! small object keeps room for twice what it holds; a file of a million small animations is
//! then mostly that room. Reading into a list first and then into a value of that length
//! holds the same values, in the same order, at about two thirds of the memory.

use serde::de::{Deserialize, Deserializer, Error as _, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

/// Reads `text` as JSON, each object and array at its length.
pub(crate) fn from_slice(text: &[u8]) -> serde_json::Result<Value> {
    serde_json::from_slice::<Compact>(text).map(|c| c.0)
}

/// An object of `members`, in order, allocated for just them (as many as the iterator
/// says it holds at least).
pub(crate) fn object<'a>(members: impl IntoIterator<Item = (&'a str, Value)>) -> Value {
    let members = members.into_iter();
    let mut map = Map::with_capacity(members.size_hint().0);
    for (key, value) in members {
        map.insert(key.to_owned(), value);
    }
    Value::Object(map)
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

/// A JSON value read at its size.
struct Compact(Value);

impl<'de> Deserialize<'de> for Compact {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(CompactVisitor).map(Compact)
    }
}

/// The key under which `serde_json` (with `arbitrary_precision`) hands a number's digits to
/// a visitor, as a one-member map.
const NUMBER_TOKEN: &str = "$serde_json::private::Number";

struct CompactVisitor;

impl<'de> Visitor<'de> for CompactVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(v.into())
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(v.into())
    }

    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(Compact(item)) = seq.next_element()? {
            items.push(item);
        }
        items.shrink_to_fit();
        Ok(Value::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let Some(first) = map.next_key::<String>()? else {
            return Ok(Value::Object(Map::new()));
        };
        if first == NUMBER_TOKEN {
            // A number, its digits kept as written.
            let digits: String = map.next_value()?;
            return digits.parse().map(Value::Number).map_err(A::Error::custom);
        }
        let mut members = vec![(first, map.next_value::<Compact>()?.0)];
        while let Some(key) = map.next_key::<String>()? {
            let Compact(value) = map.next_value()?;
            members.push((key, value));
        }
        let mut object = Map::with_capacity(members.len());
        // A repeated key keeps its first place and its last value, as `serde_json` reads it.
        object.extend(members);
        Ok(Value::Object(object))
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
        let theirs: Value = serde_json::from_slice(text).unwrap();
        assert_eq!(ours, theirs);
        assert_eq!(
            serde_json::to_string(&ours).unwrap(),
            serde_json::to_string(&theirs).unwrap()
        );
        // Digits as written, the first place of a repeated key.
        assert_eq!(ours["b"][1].to_string(), "2.50");
        let keys: Vec<&String> = ours["a"].as_object().unwrap().keys().collect();
        assert_eq!(keys, ["x", "y"]);
        assert_eq!(ours["a"]["x"], "last");
        assert!(from_slice(b"[1, 2").is_err());
    }

    #[test]
    fn objects_hold_no_room_beyond_their_members() {
        let value = from_slice(br#"{"a": [1, 2, 3], "b": {"c": 1, "d": 2, "e": 3}}"#).unwrap();
        assert_eq!(value["a"].as_array().unwrap().capacity(), 3);
        assert_eq!(value.as_object().unwrap().len(), 2);
        let built = object([("x", Value::Null), ("y", 1.into())]);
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
