//! Decoding accessors to `f32` (glTF 2.0 spec, section 3.6 "Binary Data Storage").
//!
//! Handles every component type, normalized integers (section 3.11's decoding formulas),
//! `byteStride`, accessors without a buffer view (all zeros) and sparse substitution. Every
//! byte range is checked against the bytes present before anything is allocated.

use std::borrow::Cow;

use gltf::json::accessor::{ComponentType, Type};
use gltf::json::validation::Checked;
use gltf::json::Root;

use crate::asset::load::Buffers;
use crate::error::{Error, Result};

#[derive(Debug)]
/// An accessor's elements, decoded: `count * components` floats, element after element.
/// Borrowed from the buffer where its bytes already are those floats (tightly packed
/// little-endian f32 at an aligned address, no sparse substitution: nearly all animation
/// data, in a mapped file), so that reading a big input copies none of it.
pub struct Decoded<'a> {
    pub values: Cow<'a, [f32]>,
    pub components: usize,
}

fn component_size(ct: ComponentType) -> usize {
    match ct {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

/// One component at `bytes[0..size]`, decoded as the spec says: floats as they are,
/// normalized integers mapped to [0, 1] or [-1, 1], other integers as their value.
fn decode(ct: ComponentType, normalized: bool, b: &[u8]) -> f32 {
    match (ct, normalized) {
        (ComponentType::F32, _) => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        (ComponentType::I8, true) => (b[0] as i8 as f32 / 127.0).max(-1.0),
        (ComponentType::U8, true) => b[0] as f32 / 255.0,
        (ComponentType::I16, true) => (i16::from_le_bytes([b[0], b[1]]) as f32 / 32767.0).max(-1.0),
        (ComponentType::U16, true) => u16::from_le_bytes([b[0], b[1]]) as f32 / 65535.0,
        (ComponentType::U32, true) => {
            u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32 / u32::MAX as f32
        }
        (ComponentType::I8, false) => b[0] as i8 as f32,
        (ComponentType::U8, false) => b[0] as f32,
        (ComponentType::I16, false) => i16::from_le_bytes([b[0], b[1]]) as f32,
        (ComponentType::U16, false) => u16::from_le_bytes([b[0], b[1]]) as f32,
        (ComponentType::U32, false) => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
    }
}

/// Decodes elements of `components` components of type `ct`, `stride` bytes apart, from
/// `bytes` (which hold every element, checked) onto `values`.
fn decode_strided(
    values: &mut Vec<f32>,
    bytes: &[u8],
    ct: ComponentType,
    normalized: bool,
    stride: u64,
    components: usize,
) {
    let size = component_size(ct);
    let elem = size * components;
    for at in (0..bytes.len().saturating_sub(elem - 1)).step_by(stride as usize) {
        for c in 0..components {
            let b = at + c * size;
            values.push(decode(ct, normalized, &bytes[b..b + size]));
        }
    }
}

/// The bytes of buffer view `view` from `offset` on, checked to hold `need` bytes.
fn view_bytes<'a>(
    root: &Root,
    buffers: &'a Buffers,
    view: usize,
    offset: u64,
    need: u64,
) -> Result<&'a [u8]> {
    let v = &root.buffer_views[view];
    if let Some(why) = buffers.unread(v.buffer.value()) {
        return Err(Error::request(format!("buffer view {view}: {why}")));
    }
    // A compressed view's bytes are its decoded stream, wherever its own range points.
    let (buffer, view_start) = match buffers.decoded_view(view) {
        Some(decoded) => (decoded, 0),
        None => (&buffers[v.buffer.value()], v.byte_offset.map_or(0, |o| o.0)),
    };
    let view_len = v.byte_length.0;
    let view_end = view_start
        .checked_add(view_len)
        .filter(|&end| end <= buffer.len() as u64)
        .ok_or_else(|| {
            Error::invalid(format!(
                "buffer view {view}: bytes {view_start}..+{view_len} run past the end of buffer {} ({} bytes)",
                v.buffer.value(),
                buffer.len()
            ))
        })?;
    let start = view_start + offset;
    let end = start.checked_add(need).filter(|&end| end <= view_end).ok_or_else(|| {
        Error::invalid(format!(
            "needs {need} bytes from byte {offset} of buffer view {view}, which is {view_len} bytes long"
        ))
    })?;
    Ok(&buffer[start as usize..end as usize])
}

/// Appends the little-endian f32s of `bytes` (a multiple of 4 long) to `values`: written
/// into spare capacity and the length set once (`extend` keeps the length up to date at
/// every element, which costs about twice the instructions here).
fn decode_packed_f32(values: &mut Vec<f32>, bytes: &[u8]) {
    let n = bytes.len() / 4;
    values.reserve(n);
    let start = values.len();
    let spare = &mut values.spare_capacity_mut()[..n];
    for (slot, b) in spare.iter_mut().zip(bytes.chunks_exact(4)) {
        slot.write(f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    }
    // SAFETY: the loop wrote all `n` elements of `spare`, the `n` past the old length.
    unsafe { values.set_len(start + n) };
}

/// The little-endian f32s of `bytes` as they lie in memory, if the machine is little-endian
/// and `bytes` start at an address a multiple of 4 and are a multiple of 4 long.
fn as_f32s(bytes: &[u8]) -> Option<&[f32]> {
    if cfg!(target_endian = "big") {
        return None;
    }
    // SAFETY: every bit pattern is a valid f32, and `align_to` hands back only the part of
    // `bytes` that is aligned for it.
    let (head, floats, tail) = unsafe { bytes.align_to::<f32>() };
    (head.is_empty() && tail.is_empty()).then_some(floats)
}

/// Decodes accessor `index` of `root` to floats.
pub fn read_f32<'a>(root: &Root, buffers: &'a Buffers, index: usize) -> Result<Decoded<'a>> {
    read_inner(root, buffers, index).map_err(|e| e.at(format!("accessor {index}")))
}

fn read_inner<'a>(root: &Root, buffers: &'a Buffers, index: usize) -> Result<Decoded<'a>> {
    let acc = &root.accessors[index];
    let (Checked::Valid(ct), Checked::Valid(ty)) = (&acc.component_type, &acc.type_) else {
        return Err(Error::invalid("unknown componentType or type"));
    };
    let ct = ct.0;
    let components = match ty {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 => 4,
        Type::Mat2 | Type::Mat3 | Type::Mat4 => {
            return Err(Error::unsupported(
                "matrix accessors are not animation data",
            ))
        }
    };
    let count = acc.count.0;
    let size = component_size(ct) as u64;
    let elem = size * components as u64;
    // Output is 4 bytes a component whatever the input is; bound it before allocating.
    let floats = count
        .checked_mul(components as u64)
        .filter(|&f| f <= (isize::MAX as u64) / 8)
        .ok_or_else(|| Error::invalid(format!("count {count} is impossibly large")))?;

    let mut values = match acc.buffer_view {
        Some(view) => {
            let stride = root.buffer_views[view.value()]
                .byte_stride
                .map_or(elem, |s| s.0 as u64);
            if stride < elem {
                return Err(Error::invalid(format!(
                    "byteStride {stride} of buffer view {} is less than the element size {elem}",
                    view.value()
                )));
            }
            // (A count past what any buffer holds saturates, and is refused as too long.)
            let need = if count == 0 {
                0
            } else {
                stride.saturating_mul(count - 1).saturating_add(elem)
            };
            let offset = acc.byte_offset.map_or(0, |o| o.0);
            let bytes = view_bytes(root, buffers, view.value(), offset, need)?;
            let packed_f32 = ct == ComponentType::F32 && stride == elem;
            if packed_f32 && acc.sparse.is_none() {
                if let Some(floats) = as_f32s(bytes) {
                    return Ok(Decoded {
                        values: Cow::Borrowed(floats),
                        components,
                    });
                }
            }
            let mut values = Vec::with_capacity(floats as usize);
            if packed_f32 {
                // Tightly packed floats (nearly all animation data): one pass over the
                // bytes, with no per-component dispatch.
                decode_packed_f32(&mut values, bytes);
            } else {
                decode_strided(&mut values, bytes, ct, acc.normalized, stride, components);
            }
            values
        }
        None => {
            // Without a buffer view the elements are zeros (3.6.2.3), which the file does
            // not hold: the allocation is bounded.
            if floats > (1 << 24) {
                return Err(Error::invalid(format!(
                    "has no bufferView, and its {count} elements of zeros are more than are read"
                )));
            }
            vec![0.0; floats as usize]
        }
    };

    if let Some(sparse) = &acc.sparse {
        let n = sparse.count.0;
        if n > count {
            return Err(Error::invalid(format!(
                "sparse count {n} exceeds the accessor's count {count}"
            )));
        }
        let Checked::Valid(ict) = &sparse.indices.component_type else {
            return Err(Error::invalid("sparse indices: unknown componentType"));
        };
        let isize_ = component_size(ict.0) as u64;
        let idx = view_bytes(
            root,
            buffers,
            sparse.indices.buffer_view.value(),
            sparse.indices.byte_offset.0,
            n * isize_,
        )
        .map_err(|e| e.at("sparse indices"))?;
        let vals = view_bytes(
            root,
            buffers,
            sparse.values.buffer_view.value(),
            sparse.values.byte_offset.0,
            n * elem,
        )
        .map_err(|e| e.at("sparse values"))?;
        for k in 0..n as usize {
            let ib = &idx[k * isize_ as usize..(k + 1) * isize_ as usize];
            let target = match ib.len() {
                1 => ib[0] as u64,
                2 => u16::from_le_bytes([ib[0], ib[1]]) as u64,
                _ => u32::from_le_bytes([ib[0], ib[1], ib[2], ib[3]]) as u64,
            };
            if target >= count {
                return Err(Error::invalid(format!(
                    "sparse index {target} is out of range (count {count})"
                )));
            }
            for c in 0..components {
                let b = k * elem as usize + c * size as usize;
                values[target as usize * components + c] =
                    decode(ct, acc.normalized, &vals[b..b + size as usize]);
            }
        }
    }
    Ok(Decoded {
        values: Cow::Owned(values),
        components,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root_with(accessor: serde_json::Value, views: serde_json::Value, len: usize) -> Root {
        serde_json::from_value(serde_json::json!({
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": len}],
            "bufferViews": views,
            "accessors": [accessor],
        }))
        .unwrap()
    }

    #[test]
    fn normalized_integers_follow_the_spec() {
        // Spec 3.11: i8 -> max(c / 127, -1), u16 -> c / 65535.
        let bytes = vec![0x80u8, 0x7F, 0x00, 0x01];
        let root = root_with(
            serde_json::json!({"bufferView": 0, "componentType": 5120, "normalized": true, "count": 1, "type": "VEC4"}),
            serde_json::json!([{"buffer": 0, "byteLength": 4}]),
            4,
        );
        let buffers = vec![bytes].into();
        let d = read_f32(&root, &buffers, 0).unwrap();
        assert_eq!(d.values, vec![-1.0, 1.0, 0.0, 1.0 / 127.0]);

        let bytes = 65535u16.to_le_bytes().to_vec();
        let root = root_with(
            serde_json::json!({"bufferView": 0, "componentType": 5123, "normalized": true, "count": 1, "type": "SCALAR"}),
            serde_json::json!([{"buffer": 0, "byteLength": 2}]),
            2,
        );
        assert_eq!(
            read_f32(&root, &vec![bytes].into(), 0).unwrap().values,
            vec![1.0]
        );
    }

    #[test]
    fn stride_and_sparse_substitution() {
        // Two VEC2 floats with a stride of 12 (4 padding bytes), then sparse: index 1 <- (7, 8).
        let mut bytes = Vec::new();
        for v in [1.0f32, 2.0, 99.0, 3.0, 4.0, 99.0] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&[1u8, 0, 0, 0]);
        for v in [7.0f32, 8.0] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let root = root_with(
            serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC2",
                "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5121},
                           "values": {"bufferView": 2}}}),
            serde_json::json!([
                {"buffer": 0, "byteLength": 24, "byteStride": 12},
                {"buffer": 0, "byteOffset": 24, "byteLength": 1},
                {"buffer": 0, "byteOffset": 28, "byteLength": 8}
            ]),
            36,
        );
        let buffers = vec![bytes].into();
        let d = read_f32(&root, &buffers, 0).unwrap();
        assert_eq!(d.values, vec![1.0, 2.0, 7.0, 8.0]);
    }

    #[test]
    fn packed_floats_are_borrowed_from_the_buffer_and_others_decoded() {
        // Three VEC2 floats packed from byte 4, then the same three from byte 29: an offset
        // no f32 can be read at in place (the spec requires alignment; a copy decodes it).
        let floats = [1.5f32, -2.0, 3.25, 1e-3, f32::MAX, -0.0];
        let mut bytes = vec![0u8; 4];
        for v in floats {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.resize(29, 0);
        for v in floats {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let buffers: Buffers = vec![bytes].into();
        let base = buffers[0].as_ptr();
        assert_eq!(
            base as usize % 4,
            0,
            "the allocator aligns a buffer's start"
        );
        let accessor = |view: usize| {
            root_with(
                serde_json::json!({"bufferView": view, "componentType": 5126, "count": 3, "type": "VEC2"}),
                serde_json::json!([
                    {"buffer": 0, "byteOffset": 4, "byteLength": 24},
                    {"buffer": 0, "byteOffset": 29, "byteLength": 24}
                ]),
                53,
            )
        };
        let aligned = read_f32(&accessor(0), &buffers, 0).unwrap();
        let Cow::Borrowed(borrowed) = &aligned.values else {
            panic!("packed floats at an aligned offset are not copied");
        };
        assert_eq!(borrowed.as_ptr() as usize, base as usize + 4);
        let bits = |d: &Decoded<'_>| d.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&aligned), floats.map(f32::to_bits).to_vec());
        let unaligned = read_f32(&accessor(1), &buffers, 0).unwrap();
        assert!(matches!(unaligned.values, Cow::Owned(_)));
        assert_eq!(bits(&unaligned), floats.map(f32::to_bits).to_vec());
    }

    #[test]
    fn ranges_past_the_buffer_are_errors() {
        let root = root_with(
            serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 1000000000, "type": "VEC3"}),
            serde_json::json!([{"buffer": 0, "byteLength": 12}]),
            12,
        );
        let err = read_f32(&root, &vec![vec![0; 12]].into(), 0)
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("accessor 0: needs"), "{err}");
    }
}
