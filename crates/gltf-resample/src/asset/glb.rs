//! The GLB container (glTF 2.0 spec, section 4.4 "Binary glTF Layout").
//!
//! Our own reader rather than the `gltf` crate's so that every length the file claims is
//! checked against the bytes present before it is used.

use crate::error::{Error, Result};

const MAGIC: &[u8; 4] = b"glTF";
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

/// Does this look like a GLB file (the magic) rather than JSON text?
pub(crate) fn is_glb(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC)
}

#[derive(Debug)]
/// The chunks of a GLB file: the JSON text and the optional binary buffer.
pub(crate) struct Chunks<'a> {
    pub json: &'a [u8],
    pub bin: Option<&'a [u8]>,
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Splits a GLB file into its chunks. Chunks of unknown type after the JSON chunk are
/// skipped, as the spec requires.
pub(crate) fn parse(bytes: &[u8]) -> Result<Chunks<'_>> {
    if bytes.len() < 12 || !is_glb(bytes) {
        return Err(Error::format("GLB header: file is shorter than 12 bytes"));
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(Error::format(format!(
            "GLB header: version {version}, expected 2"
        )));
    }
    let length = u32_at(bytes, 8).unwrap_or(0) as usize;
    if length < 12 || length > bytes.len() {
        return Err(Error::format(format!(
            "GLB header: length {length} does not fit the file's {} bytes",
            bytes.len()
        )));
    }
    let bytes = &bytes[..length];
    let mut at = 12;
    let mut json = None;
    let mut bin = None;
    let mut index = 0;
    while at < bytes.len() {
        let (Some(chunk_len), Some(chunk_type)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(Error::format(format!(
                "GLB chunk {index}: header at byte {at} is cut off"
            )));
        };
        let start = at + 8;
        let end = start
            .checked_add(chunk_len as usize)
            .filter(|&end| end <= bytes.len())
            .ok_or_else(|| {
                Error::format(format!(
                    "GLB chunk {index}: length {chunk_len} runs past the end of the file"
                ))
            })?;
        let data = &bytes[start..end];
        match (index, chunk_type) {
            (0, CHUNK_JSON) => json = Some(data),
            (0, other) => {
                return Err(Error::format(format!(
                    "GLB chunk 0: type 0x{other:08X}, expected JSON"
                )))
            }
            (1, CHUNK_BIN) => bin = Some(data),
            (_, CHUNK_JSON) | (_, CHUNK_BIN) => {
                return Err(Error::format(format!(
                    "GLB chunk {index}: a second JSON or BIN chunk"
                )))
            }
            _ => {}
        }
        // Chunks start on 4-byte boundaries; a writer that did not pad is tolerated.
        at = end.next_multiple_of(4).min(bytes.len()).max(end);
        index += 1;
    }
    let json = json.ok_or_else(|| Error::format("GLB: no JSON chunk"))?;
    Ok(Chunks { json, bin })
}

/// [`frame`] around a copy of `json`: the GLB's bytes up to its binary chunk's.
#[cfg(test)]
pub(crate) fn header(json: &[u8], bin_len: Option<usize>) -> crate::Result<Vec<u8>> {
    let (head, tail) = frame(json.len(), bin_len)?;
    Ok([&head[..], json, &tail].concat())
}

/// The bytes before the JSON in a GLB: the file's header and the JSON chunk's.
pub(crate) const HEADER_ROOM: usize = 12 + 8;

/// The bytes around a GLB's JSON text of `json_len` bytes, with a binary chunk of `bin_len`
/// bytes (a multiple of 4) after it: before the text, the file's header and the JSON
/// chunk's; after it, the chunk's padding (spaces) and the binary chunk's header, which the
/// binary chunk's bytes follow. Fails when the file would pass the 4 GiB a GLB's 32-bit
/// length can say.
pub(crate) fn frame(
    json_len: usize,
    bin_len: Option<usize>,
) -> crate::Result<([u8; HEADER_ROOM], Vec<u8>)> {
    let padded = json_len.next_multiple_of(4);
    let total = HEADER_ROOM + padded + bin_len.map_or(0, |b| 8 + b.next_multiple_of(4));
    let Ok(total32) = u32::try_from(total) else {
        return Err(crate::Error::request(format!(
            "the output would be {total} bytes, more than a .glb can hold (4 GiB); \
             write .gltf instead, or use a larger --du or a lower --fps"
        )));
    };
    let mut head = [0u8; HEADER_ROOM];
    head[0..4].copy_from_slice(MAGIC);
    head[4..8].copy_from_slice(&2u32.to_le_bytes());
    head[8..12].copy_from_slice(&total32.to_le_bytes());
    head[12..16].copy_from_slice(&(padded as u32).to_le_bytes());
    head[16..20].copy_from_slice(&CHUNK_JSON.to_le_bytes());
    let mut tail = vec![b' '; padded - json_len];
    if let Some(bin_len) = bin_len {
        tail.extend_from_slice(&(bin_len.next_multiple_of(4) as u32).to_le_bytes());
        tail.extend_from_slice(&CHUNK_BIN.to_le_bytes());
    }
    Ok((head, tail))
}

/// A whole GLB in memory: [`header`] and the binary chunk, padded with zeros.
#[cfg(test)]
pub(crate) fn write(json: &[u8], bin: Option<&[u8]>) -> Vec<u8> {
    let mut out = header(json, bin.map(<[u8]>::len)).expect("small enough for a GLB");
    if let Some(bin) = bin {
        out.extend_from_slice(bin);
        out.resize(out.len().next_multiple_of(4), 0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_pads_and_parses() {
        let glb = write(br#"{"asset":{}}"#, Some(&[1, 2, 3, 4, 5]));
        assert_eq!(glb.len() % 4, 0);
        assert_eq!(u32_at(&glb, 8).unwrap() as usize, glb.len());
        let chunks = parse(&glb).unwrap();
        assert_eq!(chunks.json, br#"{"asset":{}}"#);
        // The BIN chunk comes back padded to 4 bytes, as written.
        assert_eq!(chunks.bin.unwrap(), &[1, 2, 3, 4, 5, 0, 0, 0]);
    }

    #[test]
    fn lengths_past_the_end_are_errors_not_panics() {
        let glb = write(b"{}  ", Some(&[0; 8]));
        for cut in 0..glb.len() {
            let _ = parse(&glb[..cut]);
        }
        let mut bad = glb.clone();
        bad[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(parse(&bad).unwrap_err().to_string().contains("chunk 0"));
        let mut bad = glb;
        bad[8..12].copy_from_slice(&5u32.to_le_bytes());
        assert!(parse(&bad).unwrap_err().to_string().contains("GLB header"));
    }
}
