//! Writing the new document.
//!
//! The output is the input's JSON with exactly these changes:
//!
//! - each resampled channel points to a new LINEAR sampler over two new float accessors
//!   (key times with `min`/`max`, as the spec requires of sampler inputs, and values);
//!   channels whose baked times are equal share one time accessor;
//! - samplers, accessors and buffer views that only the replaced samplers used are dropped,
//!   and every index that pointed past them is renumbered;
//! - all binary data goes into one buffer (the GLB binary chunk, or one sibling `.bin`),
//!   each kept buffer view copied whole; images stored as external files are embedded as
//!   buffer views, so the output loads from wherever it is written;
//! - a view in a buffer with no bytes here (a meshopt fallback, a buffer the file does not
//!   carry, one whose URI leads outside the asset) keeps its place there, and that buffer
//!   is carried over as it was, after the one buffer of bytes; a compressed view's stream
//!   (`EXT_meshopt_compression`) moves into that buffer like any view's bytes.
//!
//! Everything else (meshes, skins, materials, cameras, extensions, extras, key order) is
//! carried over as it was. Indices inside extensions this tool does not know cannot be
//! renumbered, so when the file uses such an extension nothing old is dropped and nothing
//! is renumbered (the replaced samplers' data then stays in the file, unused).

use std::io::Write;

use crate::asset::additions::{Additions, NewAccessor, NewSampler, Written};
use crate::asset::glb;
use crate::asset::json::{self, object, Json, Members};
use crate::asset::load::Asset;
use crate::asset::meshopt;
use crate::asset::track::TargetPath;
use crate::error::{Error, Result};

/// A channel to point at new baked samples (known by their count before they exist).
pub(crate) struct BakedChannel {
    pub animation: usize,
    pub channel: usize,
    pub path: TargetPath,
    /// Which of the run's distinct time series ([`build`]'s `times`) the samples are at.
    pub times: usize,
    /// Components per sample.
    pub dim: usize,
    /// Written as normalized 16-bit integers (`--quantize`), not floats.
    pub quantized: bool,
}

/// The container to write.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Container {
    /// One `.glb` file; the buffer is its binary chunk.
    Glb,
    /// A `.gltf` file whose buffer is the sibling file `bin_uri`.
    Gltf { bin_uri: String },
}

/// What goes at one place of the output buffer.
#[derive(Debug)]
pub(crate) enum Piece {
    /// Bytes `start..end` of the input's buffer `buffer` (a kept buffer view).
    Input {
        buffer: usize,
        start: usize,
        end: usize,
    },
    /// Bytes read while building (an embedded image).
    Owned(Vec<u8>),
    /// The run's time series `i`, as f32.
    Times(usize),
    /// The values of baked channel `i`, as f32: produced while writing.
    Values(usize),
}

/// The new document, and where each piece of its one buffer goes: everything but the baked
/// values, which [`Layout::write_bin`] asks for in order as it streams the buffer out.
pub(crate) struct Layout {
    /// The document, with a `null` in the place of each new sampler.
    pub json: Json,
    /// The length of its text ([`Layout::written`]).
    pub json_len: usize,
    /// The length of the main file before the buffer ([`Layout::write_prefix`]).
    pub prefix_len: usize,
    pub container: Container,
    /// The new samplers and accessors, written into the text in their places.
    pub additions: Additions,
    /// (offset, piece), by increasing offset.
    pub pieces: Vec<(usize, Piece)>,
    /// The buffer's length, padded to 4.
    pub bin_len: usize,
}

impl Default for Layout {
    /// No layout yet: an empty `.glb`.
    fn default() -> Self {
        Layout {
            json: Json::Null,
            json_len: 0,
            prefix_len: 0,
            container: Container::Glb,
            additions: Additions::default(),
            pieces: Vec::new(),
            bin_len: 0,
        }
    }
}

impl Layout {
    /// The document as it is written.
    pub(crate) fn written(&self) -> Written<'_> {
        Written {
            root: &self.json,
            additions: &self.additions,
        }
    }

    /// Whether the JSON text is pretty-printed: in a `.gltf`, which people read.
    fn pretty(&self) -> bool {
        self.container != Container::Glb
    }

    /// The bytes before and after the JSON text in the main file: a `.glb`'s header and
    /// JSON chunk's, then the chunk's padding and the binary chunk's header (the buffer
    /// follows in the same file); a `.gltf`'s final newline (its buffer goes to the sibling
    /// file). Fails for a `.glb` too large for the format.
    fn frame(&self) -> Result<(Vec<u8>, Vec<u8>)> {
        match self.container {
            Container::Glb => {
                let bin = (self.bin_len > 0).then_some(self.bin_len);
                let (head, tail) = glb::frame(self.json_len, bin)?;
                Ok((head.to_vec(), tail))
            }
            Container::Gltf { .. } => Ok((Vec::new(), b"\n".to_vec())),
        }
    }

    /// Writes the main file before the buffer into `out` ([`Layout::frame`] around the JSON
    /// text), the text written as it is made, never held whole.
    pub(crate) fn write_prefix(&self, out: &mut dyn Write) -> std::io::Result<()> {
        // It was framed when laid out ([`build`]), for this length.
        let (head, tail) = self
            .frame()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        out.write_all(&head)?;
        json::write_text(&self.written(), self.pretty(), &mut *out)?;
        out.write_all(&tail)
    }

    /// Streams the buffer into `out`: `values(i, out)` writes baked channel i's values and
    /// returns how many bytes it wrote (it is called once per channel, in order).
    pub(crate) fn write_bin(
        &self,
        asset: &Asset,
        times: &[Vec<f32>],
        out: &mut dyn Write,
        values: &mut dyn FnMut(usize, &mut dyn Write) -> Result<usize>,
    ) -> Result<()> {
        let mut at = 0;
        let io = |e| Error::io(&asset.path, e);
        for (offset, piece) in &self.pieces {
            out.write_all(&ZEROS[..offset - at]).map_err(io)?;
            at = *offset;
            at += match piece {
                Piece::Input { buffer, start, end } => {
                    out.write_all(&asset.buffers[*buffer][*start..*end])
                        .map_err(io)?;
                    end - start
                }
                Piece::Owned(bytes) => {
                    out.write_all(bytes).map_err(io)?;
                    bytes.len()
                }
                Piece::Times(i) => write_f32s(out, &times[*i]).map_err(io)?,
                Piece::Values(i) => values(*i, out)?,
            };
        }
        out.write_all(&ZEROS[..self.bin_len - at]).map_err(io)?;
        Ok(())
    }
}

const ZEROS: [u8; 16] = [0; 16];

/// `v` as a normalized signed short: round(v · 32767), within [-32767, 32767].
pub(crate) fn to_i16(v: f32) -> i16 {
    (f64::from(v) * 32767.0).round().clamp(-32767.0, 32767.0) as i16
}

/// What a player reads back from [`to_i16`]: c / 32767, at least -1 (core glTF 3.11).
pub(crate) fn from_i16(c: i16) -> f32 {
    (f32::from(c) / 32767.0).max(-1.0)
}

/// Writes `values` as normalized signed shorts, little-endian, padded with zeros to a
/// multiple of 4 bytes; returns the bytes written.
pub(crate) fn write_i16s(out: &mut dyn Write, values: &[f32]) -> std::io::Result<usize> {
    let mut block = [0u8; 4096];
    for chunk in values.chunks(2048) {
        for (b, &v) in block.chunks_exact_mut(2).zip(chunk) {
            b.copy_from_slice(&to_i16(v).to_le_bytes());
        }
        out.write_all(&block[..2 * chunk.len()])?;
    }
    let padding = (2 * values.len()).next_multiple_of(4) - 2 * values.len();
    out.write_all(&ZEROS[..padding])?;
    Ok(2 * values.len() + padding)
}

/// Writes f32s little-endian; returns the bytes written.
pub(crate) fn write_f32s(out: &mut dyn Write, values: &[f32]) -> std::io::Result<usize> {
    #[cfg(target_endian = "little")]
    {
        // The floats' own bytes are already glTF's little-endian layout: written as they
        // lie, with no copy into a block first.
        // SAFETY: f32 has no padding and every byte of it is initialized; the byte slice
        // covers exactly the floats' memory and borrows `values` for as long as it lives.
        let bytes = unsafe {
            std::slice::from_raw_parts(values.as_ptr().cast::<u8>(), std::mem::size_of_val(values))
        };
        out.write_all(bytes)?;
        Ok(bytes.len())
    }
    #[cfg(not(target_endian = "little"))]
    {
        write_f32s_swapped(out, values)
    }
}

/// [`write_f32s`] on a big-endian machine: each float's bytes turned around, a block at a
/// time.
#[cfg(not(target_endian = "little"))]
fn write_f32s_swapped(out: &mut dyn Write, values: &[f32]) -> std::io::Result<usize> {
    let mut block = [0u8; 4096];
    for chunk in values.chunks(1024) {
        for (b, v) in block.chunks_exact_mut(4).zip(chunk) {
            b.copy_from_slice(&v.to_le_bytes());
        }
        out.write_all(&block[..4 * chunk.len()])?;
    }
    Ok(4 * values.len())
}

/// The output buffer being laid out: where each piece will go, nothing copied yet.
#[derive(Default)]
struct BinLayout {
    len: usize,
    pieces: Vec<(usize, Piece)>,
    /// Input bytes placed so far: (buffer, start) -> (end, offset).
    placed: std::collections::BTreeMap<(usize, usize), (usize, usize)>,
}

/// The input's buffers with no bytes here (meshopt fallbacks, buffers whose data the file
/// does not carry, and those whose URI leads outside the asset, which are not read) that
/// kept views lie in, in the order the output lists them (after its one buffer of bytes),
/// and the kept views in each.
#[derive(Default)]
struct Placeholders {
    input: Vec<usize>,
    /// (output view, position in `input`).
    views: Vec<(usize, usize)>,
}

impl Placeholders {
    /// Output view `view` lies in input buffer `buffer`, a place holder.
    fn place(&mut self, buffer: usize, view: usize) {
        let at = match self.input.iter().position(|&b| b == buffer) {
            Some(at) => at,
            None => {
                self.input.push(buffer);
                self.input.len() - 1
            }
        };
        self.views.push((view, at));
    }
}

/// Takes the meshopt extensions out of `extensionsUsed` and `extensionsRequired` once no
/// buffer view is compressed any more (the run replaced every one animations read, and
/// nothing else was compressed).
fn drop_unused_meshopt(root: &mut Json) {
    let still_used = root["bufferViews"]
        .as_array()
        .is_some_and(|views| views.iter().any(|v| meshopt::extension_of(v).is_some()));
    if still_used {
        return;
    }
    let Some(object) = root.as_object_mut() else {
        return;
    };
    for key in ["extensionsUsed", "extensionsRequired"] {
        if let Some(Json::Array(names)) = object.get_mut(key) {
            names.retain(|n| !n.as_str().is_some_and(|n| meshopt::NAMES.contains(&n)));
            if names.is_empty() {
                object.remove(key);
            }
        }
    }
}

impl BinLayout {
    /// Places bytes `start..end` of the input's buffer `buffer` (checked to be there),
    /// keeping their alignment class; bytes that lie inside bytes placed before (the same
    /// view named twice, a view over part of another) are not placed again. Returns their
    /// offset.
    fn place_input(
        &mut self,
        asset: &Asset,
        buffer: usize,
        start: usize,
        end: usize,
    ) -> Result<usize> {
        if asset
            .buffers
            .get(buffer)
            .and_then(|b| b.get(start..end))
            .is_none()
        {
            return Err(Error::invalid(format!(
                "bytes {start}..{end} run past the end of buffer {buffer}"
            )));
        }
        let inside = self
            .placed
            .range(..=(buffer, start))
            .next_back()
            .filter(|((b, s), (e, _))| *b == buffer && *s <= start && end <= *e)
            .map(|((_, s), (_, at))| at + (start - s));
        if let Some(at) = inside {
            return Ok(at);
        }
        let at = self.place(end - start, start, Piece::Input { buffer, start, end });
        self.placed.insert((buffer, start), (end, at));
        Ok(at)
    }

    /// Places `len` bytes of `piece` at an offset congruent to `align_like` modulo 16, so
    /// data keeps whatever alignment it had; returns the offset.
    fn place(&mut self, len: usize, align_like: usize, piece: Piece) -> usize {
        self.len += (align_like % 16 + 16 - self.len % 16) % 16;
        let at = self.len;
        self.pieces.push((at, piece));
        self.len += len;
        at
    }
}

/// Extensions known to hold no accessor or buffer-view index other than those
/// [`ACCESSOR_REFS`] and [`VIEW_REFS`] renumber.
const KNOWN_EXTENSIONS: &[&str] = &[
    "KHR_draco_mesh_compression",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "KHR_xmp_json_ld",
    "EXT_mesh_gpu_instancing",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "EXT_lights_image_based",
    "MSFT_texture_dds",
];

fn is_known_extension(name: &str) -> bool {
    name.starts_with("KHR_materials_") || KNOWN_EXTENSIONS.contains(&name)
}

/// A step of a path to index slots in the JSON: a named member, or every element of an
/// array / every member of an object.
#[derive(Clone, Copy)]
enum Step {
    Key(&'static str),
    Each,
}
use Step::{Each, Key};

/// Every place in a glTF document that holds an accessor index.
const ACCESSOR_REFS: &[&[Step]] = &[
    &[
        Key("meshes"),
        Each,
        Key("primitives"),
        Each,
        Key("attributes"),
        Each,
    ],
    &[Key("meshes"), Each, Key("primitives"), Each, Key("indices")],
    &[
        Key("meshes"),
        Each,
        Key("primitives"),
        Each,
        Key("targets"),
        Each,
        Each,
    ],
    &[Key("skins"), Each, Key("inverseBindMatrices")],
    &[Key("animations"), Each, Key("samplers"), Each, Key("input")],
    &[
        Key("animations"),
        Each,
        Key("samplers"),
        Each,
        Key("output"),
    ],
    &[
        Key("nodes"),
        Each,
        Key("extensions"),
        Key("EXT_mesh_gpu_instancing"),
        Key("attributes"),
        Each,
    ],
];

/// Every place that holds a buffer-view index.
const VIEW_REFS: &[&[Step]] = &[
    &[Key("accessors"), Each, Key("bufferView")],
    &[
        Key("accessors"),
        Each,
        Key("sparse"),
        Key("indices"),
        Key("bufferView"),
    ],
    &[
        Key("accessors"),
        Each,
        Key("sparse"),
        Key("values"),
        Key("bufferView"),
    ],
    &[Key("images"), Each, Key("bufferView")],
    &[
        Key("meshes"),
        Each,
        Key("primitives"),
        Each,
        Key("extensions"),
        Key("KHR_draco_mesh_compression"),
        Key("bufferView"),
    ],
];

fn visit(value: &mut Json, path: &[Step], f: &mut dyn FnMut(&mut Json)) {
    match path.split_first() {
        None => f(value),
        Some((Key(k), rest)) => {
            if let Some(v) = value.get_mut(k) {
                visit(v, rest, f);
            }
        }
        Some((Each, rest)) => match value {
            Json::Array(items) => items.iter_mut().for_each(|v| visit(v, rest, f)),
            Json::Object(members) => members.values_mut().for_each(|v| visit(v, rest, f)),
            _ => {}
        },
    }
}

fn for_each_index(root: &mut Json, refs: &[&[Step]], f: &mut dyn FnMut(&mut Json)) {
    for path in refs {
        visit(root, path, f);
    }
}

/// How often each of `len` objects is referenced from `refs`.
fn count_refs(root: &mut Json, refs: &[&[Step]], len: usize) -> Vec<usize> {
    let mut counts = vec![0; len];
    for_each_index(root, refs, &mut |v| {
        if let Some(i) = index_value(v) {
            if let Some(c) = counts.get_mut(i as usize) {
                *c += 1;
            }
        }
    });
    counts
}

/// The index a JSON number holds: an integer, or one written as a float (`1.0`), which the
/// validator accepts (with a warning).
fn index_value(v: &Json) -> Option<u64> {
    let Json::Number(n) = v else {
        return None;
    };
    n.as_u64().or_else(|| {
        crate::asset::load::whole_number(n)
            .filter(|f| *f >= 0.0)
            .map(|f| f as u64)
    })
}

/// Keeps the elements of the array `root[key]` whose `keep` is true and renumbers the
/// references in `refs`. Returns the new index of each old one.
fn compact(root: &mut Json, key: &str, refs: &[&[Step]], keep: &[bool]) -> Vec<Option<usize>> {
    let mut next = 0;
    let remap: Vec<Option<usize>> = keep
        .iter()
        .map(|&k| {
            k.then(|| {
                next += 1;
                next - 1
            })
        })
        .collect();
    if let Some(Json::Array(items)) = root.get_mut(key) {
        let mut i = 0;
        items.retain(|_| {
            i += 1;
            keep[i - 1]
        });
    }
    for_each_index(root, refs, &mut |v| {
        if let Some(Some(new)) = index_value(v).and_then(|i| remap.get(i as usize)) {
            *v = Json::from(*new);
        }
    });
    remap
}

fn array_len(root: &Json, key: &str) -> usize {
    root.get(key).and_then(Json::as_array).map_or(0, Vec::len)
}

/// The top-level array `key`, created if absent.
fn top_level_array<'a>(root: &'a mut Json, key: &str) -> &'a mut Vec<Json> {
    root.as_object_mut()
        .expect("validated: the document is an object")
        .get_or_insert_with(key, || Json::Array(Vec::new()))
        .as_array_mut()
        .expect("validated: top-level members are arrays")
}

/// A buffer view of `len` bytes from `at` in buffer 0.
fn view_object(at: usize, len: usize) -> Json {
    object([
        ("buffer", Json::from(0)),
        ("byteOffset", Json::from(at)),
        ("byteLength", Json::from(len)),
    ])
}

/// Places a piece of `len` bytes in the output buffer as a new buffer view; returns its
/// index.
fn push_view(root: &mut Json, bin: &mut BinLayout, len: usize, piece: Piece) -> usize {
    let at = bin.place(len, 0, piece);
    let views = top_level_array(root, "bufferViews");
    views.push(view_object(at, len));
    views.len() - 1
}

fn sniff_image_mime(bytes: &[u8], uri: &str) -> Option<&'static str> {
    let lower = uri.to_ascii_lowercase();
    if bytes.starts_with(b"\x89PNG") || lower.ends_with(".png") {
        Some("image/png")
    } else if bytes.starts_with(&[0xFF, 0xD8])
        || lower.ends_with(".jpg")
        || lower.ends_with(".jpeg")
    {
        Some("image/jpeg")
    } else if bytes.get(8..12) == Some(b"WEBP") || lower.ends_with(".webp") {
        Some("image/webp")
    } else if bytes.starts_with(b"\xABKTX 20") || lower.ends_with(".ktx2") {
        Some("image/ktx2")
    } else {
        None
    }
}

/// Lays out the new document from `asset` with `baked` channels replaced, editing `root`
/// (the asset's document, which the asset itself may no longer hold: only its typed
/// document and buffers are read); `times` are the run's distinct time series, which the
/// channels point into.
pub(crate) fn build(
    asset: &Asset,
    mut root: Json,
    baked: &[BakedChannel],
    times: &[Vec<f32>],
    container: &Container,
) -> Result<Layout> {
    let extensions_used: Vec<String> = root
        .get("extensionsUsed")
        .and_then(Json::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let may_renumber = extensions_used.iter().all(|e| is_known_extension(e));

    let (accessor_count, view_count) = (
        array_len(&root, "accessors"),
        array_len(&root, "bufferViews"),
    );
    let accessors_before = count_refs(&mut root, ACCESSOR_REFS, accessor_count);
    let views_before = count_refs(&mut root, VIEW_REFS, view_count);

    // 1. Point each baked channel at a new sampler; its accessors are filled in at step 4.
    let mut new_samplers = Vec::with_capacity(baked.len());
    for b in baked {
        let anim = &mut root["animations"][b.animation];
        let samplers = anim["samplers"]
            .as_array_mut()
            .expect("validated: samplers array");
        // Its place held: the sampler is written from the layout's additions.
        samplers.push(Json::Null);
        let index = samplers.len() - 1;
        anim["channels"][b.channel]["sampler"] = Json::from(index);
        new_samplers.push(index);
    }

    // 2. Drop the samplers no channel uses any more (only in animations we changed).
    // The baked channels of each animation, in order: (animation, index into `baked`).
    let mut by_animation: Vec<(usize, usize)> = baked
        .iter()
        .enumerate()
        .map(|(i, b)| (b.animation, i))
        .collect();
    by_animation.sort_unstable();
    for group in by_animation.chunk_by(|x, y| x.0 == y.0) {
        let a = group[0].0;
        let anim = &mut root["animations"][a];
        let count = anim["samplers"].as_array().map_or(0, Vec::len);
        let mut used = vec![false; count];
        for ch in anim["channels"].as_array().into_iter().flatten() {
            if let Some(s) = ch["sampler"].as_u64() {
                used[s as usize] = true;
            }
        }
        let channel_refs: &[&[Step]] = &[&[Key("channels"), Each, Key("sampler")]];
        let remap = compact(anim, "samplers", channel_refs, &used);
        for &(_, i) in group {
            new_samplers[i] = remap[new_samplers[i]].expect("a new sampler is used by its channel");
        }
    }

    // 3. Drop the accessors only the dropped samplers used.
    let accessors_after = count_refs(&mut root, ACCESSOR_REFS, accessors_before.len());
    let keep_accessor: Vec<bool> = accessors_before
        .iter()
        .zip(&accessors_after)
        .map(|(&before, &after)| !may_renumber || before == 0 || after > 0)
        .collect();
    compact(&mut root, "accessors", ACCESSOR_REFS, &keep_accessor);

    // 4. Append the new accessors (each time series once, before its first channel's
    // values). Their data follows in one new buffer view, laid out in this order.
    // Room for every channel's values and each time series, made once (a million channels
    // would otherwise grow these lists, and the document's, a copy at a time).
    let new_count = baked.len() + times.len();
    let mut new_data = Vec::with_capacity(new_count);
    let mut new_len = 0;
    let mut additions = Additions {
        samplers: Vec::with_capacity(baked.len()),
        accessors: Vec::with_capacity(new_count),
        first_accessor: array_len(&root, "accessors"),
        view: 0,
    };
    let first_new = additions.first_accessor;
    let mut times_accessor: Vec<Option<usize>> = vec![None; times.len()];
    for (i, (b, &sampler)) in baked.iter().zip(&new_samplers).enumerate() {
        let t = &times[b.times];
        let input = match times_accessor[b.times] {
            Some(index) => index,
            None => {
                additions.accessors.push(NewAccessor {
                    byte_offset: new_len,
                    component_type: 5126,
                    count: t.len(),
                    element: "SCALAR",
                    bounds: Some((t[0], t[t.len() - 1])),
                });
                new_data.push((4 * t.len(), Piece::Times(b.times)));
                new_len += 4 * t.len();
                let index = first_new + additions.accessors.len() - 1;
                times_accessor[b.times] = Some(index);
                index
            }
        };
        // Weights are SCALAR, one element per morph target per key (spec 3.11).
        let (element, count) = match b.path {
            TargetPath::Translation | TargetPath::Scale => ("VEC3", t.len()),
            TargetPath::Rotation => ("VEC4", t.len()),
            TargetPath::Weights => ("SCALAR", t.len() * b.dim),
            // As many components as the property the pointer names.
            TargetPath::Pointer => (
                ["SCALAR", "VEC2", "VEC3", "VEC4"][b.dim.clamp(1, 4) - 1],
                t.len(),
            ),
        };
        // A normalized signed short is what core glTF allows for rotations besides floats.
        let (component, size) = if b.quantized { (5122, 2) } else { (5126, 4) };
        additions.accessors.push(NewAccessor {
            byte_offset: new_len,
            component_type: component,
            count,
            element,
            bounds: None,
        });
        // Kept a multiple of 4, so that the float accessors after it stay aligned: 16-bit
        // values are written with their padding.
        let bytes = (size * t.len() * b.dim).next_multiple_of(4);
        new_data.push((bytes, Piece::Values(i)));
        new_len += bytes;
        additions.samplers.push(NewSampler {
            animation: b.animation,
            sampler,
            input,
            output: first_new + additions.accessors.len() - 1,
        });
    }
    additions
        .samplers
        .sort_unstable_by_key(|s| (s.animation, s.sampler));

    // 5. Drop the buffer views only dropped accessors used.
    let views_after = count_refs(&mut root, VIEW_REFS, views_before.len());
    let keep_view: Vec<bool> = views_before
        .iter()
        .zip(&views_after)
        .map(|(&before, &after)| !may_renumber || before == 0 || after > 0)
        .collect();
    compact(&mut root, "bufferViews", VIEW_REFS, &keep_view);

    // 6. Lay out the one output buffer: kept views, embedded images, then the new data.
    // A view in a buffer with no bytes here keeps its place there (that buffer is carried
    // over after this one); a compressed view's stream is placed like any view's bytes.
    let mut bin = BinLayout::default();
    let kept_views: Vec<usize> = (0..keep_view.len()).filter(|&i| keep_view[i]).collect();
    let mut placeholders = Placeholders::default();
    // The input's buffers, read here (the output's replace them below).
    let buffers_in = root.get_mut("buffers").map(Json::take).unwrap_or_default();
    if let Some(Json::Array(views)) = root.get_mut("bufferViews") {
        for (view_index, (view, &old)) in views.iter_mut().zip(&kept_views).enumerate() {
            let source = &asset.root.buffer_views[old];
            let buffer = source.buffer.value();
            // Ranges past any buffer (however large their numbers) fail to be placed.
            let wide = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
            let start = wide(source.byte_offset.map_or(0, |o| o.0));
            let end = start.saturating_add(wide(source.byte_length.0));
            if let Some(c) = meshopt::Compressed::of(view, old)? {
                let stream_start = wide(c.byte_offset);
                let stream_end = wide(c.byte_offset.saturating_add(c.byte_length));
                let at = bin
                    .place_input(asset, c.buffer, stream_start, stream_end)
                    .map_err(|e| e.at(format!("buffer view {old}: its compressed stream")))?;
                let ext = meshopt::extension_of_mut(view).expect("a compressed view");
                ext["buffer"] = Json::from(0);
                ext["byteOffset"] = Json::from(at);
            }
            if asset.buffers.has_no_bytes(buffer) {
                // Its place in a buffer of no bytes, kept: the buffer is carried over.
                placeholders.place(buffer, view_index);
                continue;
            }
            let at = bin
                .place_input(asset, buffer, start, end)
                .map_err(|e| e.at(format!("buffer view {old}")))?;
            view["buffer"] = Json::from(0);
            view["byteOffset"] = Json::from(at);
        }
    }
    embed_external_images(asset, &mut root, &mut bin)?;
    if !additions.accessors.is_empty() {
        // One view over all the new data, its pieces back to back (f32s: 4-aligned).
        let view = top_level_array(&mut root, "bufferViews").len();
        bin.len = bin.len.next_multiple_of(16);
        let start = bin.len;
        bin.pieces.reserve(new_data.len());
        for (len, piece) in new_data {
            bin.pieces.push((bin.len, piece));
            bin.len += len;
        }
        top_level_array(&mut root, "bufferViews").push(view_object(start, new_len));
        // Where the document has no accessors yet, they are written where the values
        // would have been put: a new last member.
        top_level_array(&mut root, "accessors");
        additions.view = view;
    }
    let mut bin_len = bin.len.next_multiple_of(4);
    if bin_len == 0 && !placeholders.input.is_empty() && *container == Container::Glb {
        // In a GLB, buffer 0 without a URI is the binary chunk: a place holder cannot be
        // it, so a chunk of 4 zero bytes stands first.
        bin_len = 4;
    }

    drop_unused_meshopt(&mut root);
    // The place holders follow the buffer of bytes, where there is one.
    let first = usize::from(bin_len > 0);
    for &(view, at) in &placeholders.views {
        root["bufferViews"][view]["buffer"] = Json::from(first + at);
    }
    let object = root.as_object_mut().expect("validated: object");
    if bin_len == 0 && placeholders.input.is_empty() {
        object.remove("buffers");
        object.remove("bufferViews");
    } else {
        let mut buffer = Members::new();
        buffer.insert("byteLength", Json::from(bin_len));
        if let Container::Gltf { bin_uri } = container {
            buffer.insert("uri", Json::from(bin_uri.as_str()));
        }
        let mut buffers = Vec::new();
        if bin_len > 0 {
            buffers.push(Json::Object(buffer));
        }
        // Each place holder a kept view still lies in, as it was.
        buffers.extend(placeholders.input.iter().map(|&b| buffers_in[b].clone()));
        object.insert("buffers", Json::Array(buffers));
    }
    let mut layout = Layout {
        json: root,
        container: container.clone(),
        additions,
        pieces: bin.pieces,
        bin_len,
        ..Layout::default()
    };
    layout.json_len = json::text_len(&layout.written(), layout.pretty());
    // A file too large for a GLB fails here, before anything is written.
    let (head, tail) = layout.frame()?;
    layout.prefix_len = head.len() + layout.json_len + tail.len();
    Ok(layout)
}

/// Moves images stored in external files into the buffer, as buffer views with a MIME type.
/// An image file named by several images is read and embedded once, its view shared.
fn embed_external_images(asset: &Asset, root: &mut Json, bin: &mut BinLayout) -> Result<()> {
    let count = array_len(root, "images");
    let mut embedded: std::collections::HashMap<String, (usize, String)> =
        std::collections::HashMap::new();
    for i in 0..count {
        let Some(uri) = root["images"][i]["uri"].as_str().map(String::from) else {
            continue;
        };
        if uri.starts_with("data:") {
            continue;
        }
        if let Some((view, mime)) = embedded.get(&uri) {
            let image = root["images"][i]
                .as_object_mut()
                .expect("validated: image object");
            image.remove("uri");
            image.insert("bufferView", Json::from(*view));
            if !image.contains_key("mimeType") {
                image.insert("mimeType", Json::from(mime.as_str()));
            }
            continue;
        }
        let (bytes, _) = asset
            .read_uri(&uri)
            .map_err(|e| e.at(format!("image {i}")))?;
        let mime = root["images"][i]["mimeType"]
            .as_str()
            .map(String::from)
            .or_else(|| sniff_image_mime(&bytes, &uri).map(String::from));
        let Some(mime) = mime else {
            return Err(Error::unsupported(format!(
                "cannot tell the MIME type of \"{uri}\" to embed it"
            ))
            .at(format!("image {i}")));
        };
        let view = push_view(root, bin, bytes.len(), Piece::Owned(bytes));
        let image = root["images"][i]
            .as_object_mut()
            .expect("validated: image object");
        image.remove("uri");
        image.insert("bufferView", Json::from(view));
        image.insert("mimeType", Json::from(mime.as_str()));
        embedded.insert(uri, (view, mime));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::json::json_doc;

    #[test]
    fn compaction_renumbers_every_reference() {
        let mut root = json_doc!({
            "accessors": [{"n": 0}, {"n": 1}, {"n": 2}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 2}, "indices": 0,
                                       "targets": [{"POSITION": 2}]}]}],
            "skins": [{"inverseBindMatrices": 0}],
        });
        let remap = compact(&mut root, "accessors", ACCESSOR_REFS, &[true, false, true]);
        assert_eq!(remap, vec![Some(0), None, Some(1)]);
        assert_eq!(root["accessors"], json_doc!([{"n": 0}, {"n": 2}]));
        assert_eq!(
            root["meshes"][0]["primitives"][0]["attributes"]["POSITION"],
            1
        );
        assert_eq!(
            root["meshes"][0]["primitives"][0]["targets"][0]["POSITION"],
            1
        );
        assert_eq!(root["meshes"][0]["primitives"][0]["indices"], 0);
        assert_eq!(root["skins"][0]["inverseBindMatrices"], 0);
    }

    #[test]
    fn placing_keeps_alignment_class() {
        let mut bin = BinLayout {
            len: 3,
            ..BinLayout::default()
        };
        assert_eq!(bin.place(1, 20, Piece::Owned(vec![9])), 4);
        assert_eq!(bin.place(1, 0, Piece::Owned(vec![9])), 16);
        assert_eq!(bin.len, 17);
    }
}
