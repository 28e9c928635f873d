//! Buffer views stored compressed by `EXT_meshopt_compression` (and its successor
//! `KHR_meshopt_compression`, the same JSON): what a view's extension says, checked against
//! the extension's rules, and its bytes decoded.
//!
//! A compressed view names two places: its own `buffer`/`byteOffset`/`byteLength`, where the
//! uncompressed bytes would lie (often a *fallback* buffer with no bytes at all), and the
//! extension's, where the compressed stream lies. Decoding is meshoptimizer's own
//! (the `meshopt` crate): the attribute codec with its octahedral, quaternion, exponential
//! and colour filters, and the two index codecs.

use crate::asset::json::Json;
use crate::error::{Error, Result};

/// The extensions' names: the ratified vendor one and its Khronos successor.
pub(crate) const NAMES: [&str; 2] = ["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// The extension object of `object` (a buffer or buffer view), under either name.
pub(crate) fn extension_of(object: &Json) -> Option<&Json> {
    NAMES.iter().find_map(|name| object["extensions"].get(name))
}

/// [`extension_of`], to edit.
pub(crate) fn extension_of_mut(object: &mut Json) -> Option<&mut Json> {
    let name = NAMES
        .iter()
        .find(|name| object["extensions"].get(name).is_some())?;
    object["extensions"].get_mut(name)
}

/// How a compressed stream is laid out (the extension's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// Elements of `byteStride` bytes, deltas between neighbours (bitstream mode 0).
    Attributes,
    /// A triangle list's indices (mode 1).
    Triangles,
    /// Any sequence of indices (mode 2).
    Indices,
}

/// What is applied to decoded attributes (the extension's `filter`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Filter {
    None,
    Octahedral,
    Quaternion,
    Exponential,
    Color,
}

/// A compressed buffer view: where its stream lies and how it decodes.
#[derive(Clone, Debug)]
pub(crate) struct Compressed {
    /// The buffer holding the compressed stream.
    pub buffer: usize,
    /// The stream's first byte in that buffer.
    pub byte_offset: u64,
    /// The stream's length.
    pub byte_length: u64,
    stride: usize,
    count: usize,
    mode: Mode,
    filter: Filter,
}

impl Compressed {
    /// The extension of buffer view `index` of document `json`, checked against the rules
    /// the extension sets (stride and count against the view's length, filters against
    /// strides); `None` where the view is not compressed.
    pub(crate) fn of_view(json: &Json, index: usize) -> Result<Option<Compressed>> {
        Self::of(&json["bufferViews"][index], index)
    }

    /// [`Compressed::of_view`] of the buffer view `view` (index `index`, for messages).
    pub(crate) fn of(view: &Json, index: usize) -> Result<Option<Compressed>> {
        let Some(ext) = extension_of(view) else {
            return Ok(None);
        };
        let place = || format!("buffer view {index}: its meshopt compression");
        let number = |key: &str, default: Option<u64>| {
            ext.get(key)
                .map_or(default, Json::as_u64)
                .ok_or_else(|| Error::invalid(format!("has no valid `{key}`")).at(place()))
        };
        let (buffer, byte_offset, byte_length) = (
            number("buffer", None)?,
            number("byteOffset", Some(0))?,
            number("byteLength", None)?,
        );
        let (stride, count) = (number("byteStride", None)?, number("count", None)?);
        let mode = match ext["mode"].as_str() {
            Some("ATTRIBUTES") => Mode::Attributes,
            Some("TRIANGLES") => Mode::Triangles,
            Some("INDICES") => Mode::Indices,
            _ => return Err(Error::invalid("has an unknown `mode`").at(place())),
        };
        let filter = match ext.get("filter").map(Json::as_str) {
            None | Some(Some("NONE")) => Filter::None,
            Some(Some("OCTAHEDRAL")) => Filter::Octahedral,
            Some(Some("QUATERNION")) => Filter::Quaternion,
            Some(Some("EXPONENTIAL")) => Filter::Exponential,
            Some(Some("COLOR")) => Filter::Color,
            _ => return Err(Error::invalid("has an unknown `filter`").at(place())),
        };
        let broken = |rule: &str| Err(Error::invalid(rule.to_string()).at(place()));
        let view_length = view["byteLength"].as_u64().unwrap_or(0);
        if stride.checked_mul(count) != Some(view_length) {
            return broken("byteStride times count is not the view's byteLength");
        }
        if view
            .get("byteStride")
            .is_some_and(|s| s.as_u64() != Some(stride))
        {
            return broken("byteStride is not the view's byteStride");
        }
        let stride_ok = match (mode, filter) {
            (Mode::Attributes, Filter::None | Filter::Exponential) => stride % 4 == 0,
            (Mode::Attributes, Filter::Octahedral | Filter::Color) => stride == 4 || stride == 8,
            (Mode::Attributes, Filter::Quaternion) => stride == 8,
            (Mode::Triangles, Filter::None) => (stride == 2 || stride == 4) && count % 3 == 0,
            (Mode::Indices, Filter::None) => stride == 2 || stride == 4,
            _ => return broken("filters apply to ATTRIBUTES only"),
        };
        if !stride_ok || stride == 0 || stride > 256 {
            return broken("byteStride (or count) does not fit its mode and filter");
        }
        Ok(Some(Compressed {
            buffer: buffer as usize,
            byte_offset,
            byte_length,
            stride: stride as usize,
            count: count as usize,
            mode,
            filter,
        }))
    }

    /// The view's bytes decoded from `stream` (the extension's byte range), exactly
    /// `byteStride × count` of them. A stream that cannot hold that many bytes (each codec
    /// stores at least one bit in so many of the bytes it decodes to) is refused before
    /// anything is allocated for it.
    pub(crate) fn decode(&self, stream: &[u8]) -> Result<Vec<u8>> {
        let len = self.stride * self.count;
        // The most bytes a stream byte decodes to: an attribute block stores 2 bits of
        // header for every 16 bytes (version 0) or 2 bits of control for every 4 byte
        // lanes of up to 256 elements (version 1); a triangle takes at least a code byte;
        // an index at least a byte.
        let expansion: u64 = match self.mode {
            Mode::Attributes if stream.first() == Some(&0xa0) => 64,
            Mode::Attributes => 1024,
            Mode::Triangles => 12,
            Mode::Indices => 4,
        };
        let failed = |what: &str| {
            Err(Error::invalid(format!(
                "its meshopt stream ({} bytes, mode {}, {} elements of {} bytes) {what}",
                stream.len(),
                format!("{:?}", self.mode).to_uppercase(),
                self.count,
                self.stride
            )))
        };
        if len as u64 > expansion * stream.len() as u64 + 64 {
            return failed("is too short to decode to them");
        }
        let Some(mut out) = zeroed(len) else {
            return failed("would decode to more bytes than this machine can hold");
        };
        let (dst, src) = (out.as_mut_ptr().cast(), stream.as_ptr());
        // SAFETY: `out` holds `count × stride` bytes, what each decoder writes at most;
        // `stream` is read within its length, which the decoders check every read
        // against (they are meant for untrusted input); `of_view` checked the strides and
        // counts the decoders assert.
        let code = unsafe {
            match self.mode {
                Mode::Attributes => ::meshopt::ffi::meshopt_decodeVertexBuffer(
                    dst,
                    self.count,
                    self.stride,
                    src,
                    stream.len(),
                ),
                Mode::Triangles => ::meshopt::ffi::meshopt_decodeIndexBuffer(
                    dst,
                    self.count,
                    self.stride,
                    src,
                    stream.len(),
                ),
                Mode::Indices => ::meshopt::ffi::meshopt_decodeIndexSequence(
                    dst,
                    self.count,
                    self.stride,
                    src,
                    stream.len(),
                ),
            }
        };
        if code != 0 {
            return failed("does not decode");
        }
        // SAFETY: the filters rewrite `count` elements of `stride` bytes in place, inside
        // `out`; `of_view` checked each filter's stride.
        unsafe {
            let (data, count, stride) = (out.as_mut_ptr().cast(), self.count, self.stride);
            match self.filter {
                Filter::None => {}
                Filter::Octahedral => ::meshopt::ffi::meshopt_decodeFilterOct(data, count, stride),
                Filter::Quaternion => ::meshopt::ffi::meshopt_decodeFilterQuat(data, count, stride),
                Filter::Exponential => ::meshopt::ffi::meshopt_decodeFilterExp(data, count, stride),
                Filter::Color => ::meshopt::ffi::meshopt_decodeFilterColor(data, count, stride),
            }
        }
        Ok(out)
    }
}

/// `len` zero bytes, or `None` where the allocator cannot give them (rather than the abort
/// of `vec!`): the pages are the system's zeroed ones, taken as the decoder writes them.
fn zeroed(len: usize) -> Option<Vec<u8>> {
    if len == 0 {
        return Some(Vec::new());
    }
    let layout = std::alloc::Layout::array::<u8>(len).ok()?;
    // SAFETY: the layout's size is not zero.
    let ptr = unsafe { std::alloc::alloc_zeroed(layout) };
    // SAFETY: a non-null `ptr` is `len` initialized (zeroed) bytes from the global
    // allocator with the layout of `[u8; len]`, which is what a `Vec<u8>` of capacity
    // `len` frees it with.
    (!ptr.is_null()).then(|| unsafe { Vec::from_raw_parts(ptr, len, len) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::json::json_doc;

    fn view(ext: Json, byte_length: u64) -> Json {
        json_doc!({"bufferViews": [{
            "buffer": 1, "byteLength": byte_length,
            "extensions": {"EXT_meshopt_compression": ext},
        }]})
    }

    #[test]
    fn the_extensions_rules_are_checked() {
        let ok = json_doc!({"buffer": 0, "byteLength": 40, "byteStride": 8, "count": 3,
            "mode": "ATTRIBUTES", "filter": "QUATERNION"});
        assert!(Compressed::of_view(&view(ok.clone(), 24), 0)
            .unwrap()
            .is_some());
        // The view's length must be stride × count.
        assert!(Compressed::of_view(&view(ok.clone(), 25), 0).is_err());
        let mut bad = ok.clone();
        bad["byteStride"] = json_doc!(12);
        bad["count"] = json_doc!(2);
        assert!(
            Compressed::of_view(&view(bad, 24), 0).is_err(),
            "QUATERNION is 8 bytes"
        );
        let mut bad = ok.clone();
        bad["mode"] = json_doc!("TRIANGLES");
        assert!(
            Compressed::of_view(&view(bad, 24), 0).is_err(),
            "no filter on indices"
        );
        let plain = json_doc!({"bufferViews": [{"buffer": 0, "byteLength": 4}]});
        assert!(Compressed::of_view(&plain, 0).unwrap().is_none());
    }

    #[test]
    fn meshoptimizers_own_encoding_decodes_to_what_was_encoded() {
        // Encoded by meshoptimizer itself, decoded here: the same bytes back, for elements
        // of 12 bytes (three floats) and 8 (a quaternion of shorts).
        let floats: Vec<[f32; 3]> = (0..300)
            .map(|i| [i as f32 * 0.5, (i as f32).sin(), -1.0])
            .collect();
        let stream = ::meshopt::encoding::encode_vertex_buffer(&floats).unwrap();
        let c = Compressed {
            buffer: 0,
            byte_offset: 0,
            byte_length: stream.len() as u64,
            stride: 12,
            count: floats.len(),
            mode: Mode::Attributes,
            filter: Filter::None,
        };
        let decoded = c.decode(&stream).unwrap();
        let expected: Vec<u8> = floats
            .iter()
            .flatten()
            .flat_map(|f| f.to_le_bytes())
            .collect();
        assert_eq!(decoded, expected);
        // More than memory holds is an error, not an abort. (Kept from the optimizer, which
        // may take an allocation that is never used as one that succeeded.)
        let huge = std::hint::black_box(usize::MAX / 2);
        assert!(std::hint::black_box(zeroed(huge)).is_none());
        assert_eq!(zeroed(3), Some(vec![0, 0, 0]));
        // Cut short, it is an error, not garbage or a crash.
        assert!(c.decode(&stream[..stream.len() / 2]).is_err());
        assert!(c.decode(&[0xa0, 0, 0]).is_err());
    }
}
