//! Loading a glTF 2.0 asset (`.gltf` with external or data-URI resources, or `.glb`).
//!
//! The document is kept twice: as [`Json`] values, so that everything the run does not
//! change is written back exactly as it came (unknown extensions, extras, key order), and as
//! the `gltf` crate's typed, validated [`Root`], which the later stages read.

use std::path::{Path, PathBuf};

use base64::Engine as _;
use gltf::json::validation::{Error as RuleError, Validate};
use gltf::json::Root;

use crate::asset::glb;
use crate::asset::json::Json;
use crate::asset::mapped::Mapped;
use crate::asset::meshopt;
use crate::error::{Context as _, Error, ErrorKind, Result};

/// A loaded asset: its document and the bytes of every buffer.
pub struct Asset {
    /// The file it was read from.
    pub path: PathBuf,
    /// The folder that relative URIs resolve against.
    pub base_dir: PathBuf,
    /// The document as written, for lossless carry-over.
    pub json: Json,
    /// The same document, typed and validated (without names, which the asset holds once,
    /// shared).
    pub root: Root,
    /// The names of its animations and nodes.
    pub(crate) names: crate::asset::names::Names,
    /// The bytes of each buffer, exactly `byteLength` long.
    pub buffers: Buffers,
    /// Bytes read: the file and its external buffers.
    pub input_bytes: u64,
}

impl Asset {
    /// Loads and validates the asset at `path`.
    pub fn open(path: &Path) -> Result<Asset> {
        let bytes = FileBytes::of(path).map_err(|e| Error::io(path, e))?;
        Self::from_file_bytes(path, bytes).map_err(|e| e.in_file(path))
    }

    /// Reads a file beside an asset (a report, a point series) as the asset's own files are
    /// read: a regular file only (a device, FIFO or folder is refused before a byte is read),
    /// its bytes as they are.
    pub fn read_regular_file(path: &Path) -> Result<Vec<u8>> {
        let bytes = FileBytes::of_at_most(path, None).map_err(|e| Error::io(path, e))?;
        Ok(match bytes {
            FileBytes::Read(bytes) => bytes,
            FileBytes::Mapped(map) => map.to_vec(),
        })
    }

    /// Loads an asset from bytes already read; `path` names it and locates its resources.
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Asset> {
        Self::from_file_bytes(path, FileBytes::Read(bytes.to_vec()))
    }

    /// [`Asset::from_bytes`] taking the bytes over: a GLB's binary chunk is buffer 0 where
    /// it lies in them, not copied (a big file is held once).
    fn from_file_bytes(path: &Path, bytes: FileBytes) -> Result<Asset> {
        let base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        let input_bytes = bytes.len() as u64;
        let offset_in =
            |part: &[u8], whole: &[u8]| part.as_ptr() as usize - whole.as_ptr() as usize;
        let (json_range, bin_range) = if glb::is_glb(&bytes) {
            let chunks = glb::parse(&bytes)?;
            let json_at = offset_in(chunks.json, &bytes);
            let bin = chunks.bin.map(|b| {
                let at = offset_in(b, &bytes);
                at..at + b.len()
            });
            (json_at..json_at + chunks.json.len(), bin)
        } else {
            let json = strip_bom(&bytes);
            let at = offset_in(json, &bytes);
            (at..at + json.len(), None)
        };
        // The document twice, side by side: as JSON values (which the writer edits and
        // writes back, unknown fields and all) and as glTF's types (which everything else
        // reads). From the bytes both times: the types from a copy of the values take about
        // twice as long.
        let text = &bytes[json_range];
        let (json, root) = rayon::join(
            || crate::asset::json::from_slice(text),
            || serde_json::from_slice::<Root>(text),
        );
        let json = json.map_err(|e| Error::format(format!("not glTF JSON: {e}")))?;
        if !json.is_object() {
            return Err(Error::format(
                "not glTF JSON: the top level is not an object",
            ));
        }
        // Where the bytes fail as glTF's types, the values decide: they take the last of
        // repeated keys, which the types' own reading refuses.
        // Or a copy of them with what the typed reading refuses of a valid file filled in or
        // left out (`typed_view`).
        let root: Root = match root {
            Ok(root) => root,
            Err(_) => serde_json::from_value(typed_view(&json).to_value())
                .map_err(|e| Error::format(format!("not a glTF 2.0 document: {e}")))?,
        };
        check_index_widths(&json)?;
        validate(&root, &json)?;
        let mut asset = Asset {
            path: path.to_path_buf(),
            base_dir,
            json,
            root,
            names: Default::default(),
            buffers: Buffers::default(),
            input_bytes,
        };
        asset.buffers = asset.resolve_buffers(bytes, bin_range)?;
        // Read after the file is let go (where its bytes hold no buffer), so that a name of
        // any size is held by the document and here, not by the file's text as well.
        asset.names = crate::asset::names::Names::of(&asset.json);
        asset.decode_views()?;
        Ok(asset)
    }

    /// Every buffer's bytes: the GLB binary chunk (`bin`, a range of `file`) where it lies
    /// in the file, the others read or decoded.
    fn resolve_buffers(
        &mut self,
        file: FileBytes,
        mut bin: Option<std::ops::Range<usize>>,
    ) -> Result<Buffers> {
        let mut parts = Vec::with_capacity(self.root.buffers.len());
        // A URI named by several buffers is read once, its bytes shared.
        let mut loaded: std::collections::HashMap<&str, (std::sync::Arc<FileBytes>, u64)> =
            std::collections::HashMap::new();
        let mut external_bytes = 0;
        let root = &self.root;
        for (i, buffer) in root.buffers.iter().enumerate() {
            let place = format!("buffer {i}");
            let declared = buffer.byte_length.0;
            let (part, present) = match &buffer.uri {
                None if i == 0 && bin.is_some() => {
                    let range = bin.take().unwrap_or_default();
                    let present = range.len();
                    (Part::InFile(range), present)
                }
                // No bytes: a place holder (a meshopt fallback buffer, whose views are read
                // from their compressed streams, `decode_views`; or a buffer whose data the
                // file does not carry, which only what reads it fails on).
                None => (Part::Placeholder, declared as usize),
                Some(uri) => {
                    let data = match loaded.get(uri.as_str()) {
                        Some((data, limit)) if *limit >= declared => data.clone(),
                        _ => match self.load_uri_limited(uri, Some(declared)) {
                            Ok((data, external)) => {
                                if external {
                                    external_bytes += data.len() as u64;
                                }
                                let data = std::sync::Arc::new(data);
                                loaded.insert(uri, (data.clone(), declared));
                                data
                            }
                            // A URI outside the asset (a scheme, an absolute path, `..`, a
                            // link out of its folder) is not read: the buffer is carried over
                            // as it is, and what needs its bytes fails with this.
                            Err(e) if matches!(e.kind, ErrorKind::Request(_)) => {
                                parts.push(Part::Unread(e.at(&place).to_string()));
                                continue;
                            }
                            Err(e) => return Err(e.at(&place)),
                        },
                    };
                    let present = data.len();
                    (Part::Own(data, 0..present), present)
                }
            };
            if (present as u64) < declared {
                return Err(Error::invalid(format!(
                    "byteLength is {declared} but only {present} bytes are present"
                ))
                .at(place));
            }
            // A GLB chunk may carry up to 3 bytes of padding beyond byteLength.
            parts.push(part.truncated(declared as usize));
        }
        self.input_bytes += external_bytes;
        // The file itself is kept only where a buffer lies in it (a GLB's binary chunk): a
        // `.gltf`'s text is all in the documents already.
        let file = if parts.iter().any(|p| matches!(p, Part::InFile(_))) {
            file
        } else {
            FileBytes::Read(Vec::new())
        };
        Ok(Buffers {
            file,
            parts,
            decoded: std::collections::HashMap::new(),
        })
    }

    /// Decodes the compressed buffer views (`EXT_meshopt_compression`) that animation
    /// samplers read, into [`Buffers`]'s decoded views. Views nothing here reads (meshes'
    /// attributes, say) stay compressed: the writer carries them over as they are.
    fn decode_views(&mut self) -> Result<()> {
        let root = &self.root;
        let accessors = root
            .animations
            .iter()
            .flat_map(|a| &a.samplers)
            .flat_map(|s| [s.input.value(), s.output.value()]);
        let mut views: Vec<usize> = accessors
            .filter_map(|a| root.accessors.get(a))
            .flat_map(|a| {
                let sparse = a.sparse.as_ref();
                [
                    a.buffer_view.map(|v| v.value()),
                    sparse.map(|s| s.indices.buffer_view.value()),
                    sparse.map(|s| s.values.buffer_view.value()),
                ]
            })
            .flatten()
            .collect();
        views.sort_unstable();
        views.dedup();
        for view in views {
            let Some(compressed) = meshopt::Compressed::of_view(&self.json, view)? else {
                continue;
            };
            let place = format!("buffer view {view}");
            let stream = self
                .buffers
                .get(compressed.buffer)
                .and_then(|b| {
                    let start = usize::try_from(compressed.byte_offset).ok()?;
                    let len = usize::try_from(compressed.byte_length).ok()?;
                    b.get(start..start.checked_add(len)?)
                })
                .ok_or_else(|| {
                    Error::invalid(format!(
                        "its compressed bytes {}..+{} are not inside buffer {}",
                        compressed.byte_offset, compressed.byte_length, compressed.buffer
                    ))
                    .at(&place)
                })?;
            let bytes = compressed.decode(stream).at(&place)?;
            self.buffers.decoded.insert(view, bytes);
        }
        Ok(())
    }

    /// The files this asset reads besides itself: external buffers and images.
    pub fn external_files(&self) -> Vec<PathBuf> {
        let buffers = self.root.buffers.iter().filter_map(|b| b.uri.as_deref());
        let images = self.root.images.iter().filter_map(|i| i.uri.as_deref());
        buffers
            .chain(images)
            .filter(|uri| !uri.starts_with("data:"))
            .filter_map(|uri| resolve_relative(&self.base_dir, uri).ok())
            .collect()
    }

    /// Reads what a URI names: a data URI's payload, or a file inside the asset's folder.
    /// Returns the bytes and whether they came from an external file.
    pub fn read_uri(&self, uri: &str) -> Result<(Vec<u8>, bool)> {
        let (data, external) = self.load_uri(uri)?;
        let data = match data {
            FileBytes::Read(bytes) => bytes,
            FileBytes::Mapped(map) => map.to_vec(),
        };
        Ok((data, external))
    }

    /// [`Asset::read_uri`], a big file mapped rather than read ([`FileBytes::of`]), at
    /// most `limit` bytes of it read (a buffer's `byteLength`; images have none).
    fn load_uri_limited(&self, uri: &str, limit: Option<u64>) -> Result<(FileBytes, bool)> {
        if let Some(rest) = uri.strip_prefix("data:") {
            return decode_data_uri(rest).map(|d| (FileBytes::Read(d), false));
        }
        let path = resolve_relative(&self.base_dir, uri)?;
        let place = || format!("URI \"{uri}\" ({})", path.display());
        confine(&self.base_dir, &path).map_err(|e| e.at(place()))?;
        // The error names the asset (set by the caller) and the resource as a place.
        let data =
            FileBytes::of_at_most(&path, limit).map_err(|e| Error::new(e.into()).at(place()))?;
        Ok((data, true))
    }

    fn load_uri(&self, uri: &str) -> Result<(FileBytes, bool)> {
        self.load_uri_limited(uri, None)
    }
}

/// Refuses `path` (a resource of the asset in `base_dir`, already free of `..` and absolute
/// parts) if its real location, symlinks followed, is outside `base_dir`'s: a symlink in
/// the folder may not lead the run to read what the asset does not own.
fn confine(base_dir: &Path, path: &Path) -> Result<()> {
    let (Ok(base), Ok(real)) = (base_dir.canonicalize(), path.canonicalize()) else {
        // Missing: the read that follows names the error.
        return Ok(());
    };
    if real.starts_with(&base) {
        Ok(())
    } else {
        Err(Error::request(format!(
            "refused: it is a symlink (or lies behind one) to {}, outside the asset's folder",
            real.display()
        )))
    }
}

/// The bytes of an asset's buffers, `buffers[i]` being buffer i's. A GLB's binary chunk is
/// left where it lies in the file as read: neither copied nor moved (a big file is held
/// once, and costs no pass over its bytes before they are decoded).
#[derive(Default)]
pub struct Buffers {
    /// The asset's own file, when a buffer lies in it.
    file: FileBytes,
    parts: Vec<Part>,
    /// The decoded bytes of compressed buffer views, by view index.
    decoded: std::collections::HashMap<usize, Vec<u8>>,
}

enum Part {
    /// Bytes of [`Buffers::file`].
    InFile(std::ops::Range<usize>),
    /// None: a buffer with no `uri` that is not the GLB binary chunk.
    Placeholder,
    /// None read: a buffer whose URI leads outside the asset, and why it is not read.
    Unread(String),
    /// Bytes of their own (an external file's, a data URI's), which several buffers naming
    /// one URI share.
    Own(std::sync::Arc<FileBytes>, std::ops::Range<usize>),
}

impl Part {
    /// The first `len` bytes (at most as many as there are).
    fn truncated(self, len: usize) -> Part {
        let cut = |r: std::ops::Range<usize>| r.start..r.end.min(r.start + len);
        match self {
            Part::InFile(range) => Part::InFile(cut(range)),
            Part::Placeholder => Part::Placeholder,
            Part::Unread(why) => Part::Unread(why),
            Part::Own(data, range) => Part::Own(data, cut(range)),
        }
    }
}

/// A file's bytes: read into memory, or, for a big regular file, mapped into it.
pub(crate) enum FileBytes {
    Read(Vec<u8>),
    Mapped(Mapped),
}

/// Files from this size on are mapped rather than read: reading copies every byte from the
/// system's cache into fresh memory (a page fault every 4 KiB), mapping hands over the
/// cache's own pages. Below it a read is as quick, and simpler.
const MAP_FROM: u64 = 1 << 20;

impl FileBytes {
    /// The bytes of the regular file at `path`: mapped if it has at least `MAP_FROM`
    /// (1 MiB) bytes (read if the system will not map it), read otherwise. Anything else (a
    /// folder, a device such as `/dev/zero`, a FIFO, a socket) is refused before a byte is
    /// read, and opening it never waits (a FIFO with no writer).
    pub(crate) fn of(path: &Path) -> std::io::Result<FileBytes> {
        Self::mapped_from(path, MAP_FROM, None)
    }

    /// [`FileBytes::of`], at most `limit` bytes of it read where it is read (mapped, the
    /// whole file is in view, but only what is used is ever read).
    pub(crate) fn of_at_most(path: &Path, limit: Option<u64>) -> std::io::Result<FileBytes> {
        Self::mapped_from(path, MAP_FROM, limit)
    }

    /// [`FileBytes::of_at_most`], mapping from `map_from` bytes on.
    fn mapped_from(path: &Path, map_from: u64, limit: Option<u64>) -> std::io::Result<FileBytes> {
        use std::io::Read;
        let mut options = std::fs::OpenOptions::new();
        options.read(true);
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            // Non-blocking, so that opening a FIFO returns at once; a regular file reads
            // the same either way.
            options.custom_flags(libc::O_NONBLOCK);
        }
        let file = options.open(path)?;
        let meta = file.metadata()?;
        if !meta.is_file() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a regular file (a folder, device, FIFO or socket): refused",
            ));
        }
        if meta.len() >= map_from {
            // SAFETY: the mapping is read-only and private, and lives as long as the asset.
            // Its bytes are those of the file as it is on disk while the run lasts: another
            // program writing the file meanwhile would change what is read (every length
            // and offset read from it is still checked before use), and one truncating it
            // raises SIGBUS on the lost pages, which the command line turns into one
            // `error:` line naming the file ([`Mapped`] registers it for that).
            let mapped = unsafe { memmap2::MmapOptions::new().populate().map(&file) };
            if let Ok(map) = mapped {
                return Ok(FileBytes::Mapped(Mapped::new(map, path)));
            }
        }
        let len = limit.map_or(meta.len(), |l| l.min(meta.len()));
        // One byte more than the size, so that `read_to_end` sees the end without growing;
        // never more than the size, however the file grows meanwhile.
        let mut bytes = Vec::with_capacity((len as usize).saturating_add(1));
        file.take(len).read_to_end(&mut bytes)?;
        Ok(FileBytes::Read(bytes))
    }
}

impl Default for FileBytes {
    fn default() -> Self {
        FileBytes::Read(Vec::new())
    }
}

impl std::ops::Deref for FileBytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        match self {
            FileBytes::Read(bytes) => bytes,
            FileBytes::Mapped(map) => map,
        }
    }
}

impl Buffers {
    /// How many buffers there are.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The decoded bytes of buffer view `view`, where it is compressed and was decoded.
    pub(crate) fn decoded_view(&self, view: usize) -> Option<&[u8]> {
        self.decoded.get(&view).map(Vec::as_slice)
    }

    /// Whether buffer `i` holds no bytes: no `uri`, and not the GLB binary chunk.
    pub(crate) fn is_placeholder(&self, i: usize) -> bool {
        matches!(self.parts.get(i), Some(Part::Placeholder))
    }

    /// Whether buffer `i` has no bytes here: a place holder, or a buffer not read.
    pub(crate) fn has_no_bytes(&self, i: usize) -> bool {
        matches!(self.parts.get(i), Some(Part::Placeholder | Part::Unread(_)))
    }

    /// Why buffer `i` was not read (its URI leads outside the asset), if it was not.
    pub(crate) fn unread(&self, i: usize) -> Option<&str> {
        match self.parts.get(i) {
            Some(Part::Unread(why)) => Some(why),
            _ => None,
        }
    }

    /// Buffer `i`'s bytes, if there is such a buffer.
    pub(crate) fn get(&self, i: usize) -> Option<&[u8]> {
        (i < self.parts.len()).then(|| &self[i])
    }
}

impl std::ops::Index<usize> for Buffers {
    type Output = [u8];

    fn index(&self, i: usize) -> &[u8] {
        match &self.parts[i] {
            Part::InFile(range) => &self.file[range.clone()],
            Part::Placeholder | Part::Unread(_) => &[],
            Part::Own(data, range) => &data[range.clone()],
        }
    }
}

/// Buffers of their own bytes each (tests, and callers that build an asset's buffers).
impl From<Vec<Vec<u8>>> for Buffers {
    fn from(buffers: Vec<Vec<u8>>) -> Self {
        Buffers {
            file: FileBytes::default(),
            parts: buffers
                .into_iter()
                .map(|b| {
                    let all = 0..b.len();
                    Part::Own(std::sync::Arc::new(FileBytes::Read(b)), all)
                })
                .collect(),
            decoded: std::collections::HashMap::new(),
        }
    }
}

fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// Runs the `gltf` crate's validation. Unknown entries of `extensionsRequired` are not an
/// error here: this tool carries extensions over untouched, so it need not understand them.
fn validate(root: &Root, json: &Json) -> Result<()> {
    // The gltf crate's primitive check indexes the POSITION accessor before the index itself
    // is checked (gltf-json 1.4, mesh.rs), so check that one first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position =
                gltf::json::validation::Checked::Valid(gltf::json::mesh::Semantic::Positions);
            if let Some(index) = primitive.attributes.get(&position) {
                if index.value() >= root.accessors.len() {
                    return Err(Error::invalid(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist",
                        index.value()
                    )));
                }
            }
        }
    }
    // Nor does it check a channel's target node (gltf-json 1.4, animation.rs).
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            if is_pointer_channel(json, a, c) {
                continue;
            }
            if channel.target.node.value() >= root.nodes.len() {
                return Err(Error::invalid(format!(
                    "invalid glTF: animations[{a}].channels[{c}].target.node: node {} does not exist",
                    channel.target.node.value()
                )));
            }
        }
    }
    let mut problems = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| {
        let path = path().to_string();
        let ignorable = (matches!(error, RuleError::Unsupported)
            && (path.starts_with("extensionsRequired") || path.contains("extensions")))
            || allowed_by_the_spec(json, &path);
        if !ignorable {
            problems.push(format!("{path}: {error}"));
        }
    });
    match problems.len() {
        0 => Ok(()),
        1 => Err(Error::invalid(format!("invalid glTF: {}", problems[0]))),
        n => Err(Error::invalid(format!(
            "invalid glTF: {} (and {} more problems)",
            problems[0],
            n - 1
        ))),
    }
}

/// Whether channel `c` of animation `a` targets a `KHR_animation_pointer` (it has no node).
pub(crate) fn is_pointer_channel(json: &Json, a: usize, c: usize) -> bool {
    let target = &json["animations"][a]["channels"][c]["target"];
    target.get("node").is_none() || target["path"] == "pointer"
}

/// The node, property and pointer of a `KHR_animation_pointer` channel that targets a
/// node's `translation`, `rotation`, `scale` or `weights` (`/nodes/3/rotation`): such a
/// channel is resampled as a node channel. `None` for any other pointer.
pub(crate) fn node_pointer(
    json: &Json,
    a: usize,
    c: usize,
) -> Option<(usize, &'static str, String)> {
    let pointer = json["animations"][a]["channels"][c]["target"]["extensions"]
        ["KHR_animation_pointer"]["pointer"]
        .as_str()?;
    let rest = pointer.strip_prefix("/nodes/")?;
    let (index, property) = rest.split_once('/')?;
    // A JSON pointer's index: digits, no leading zero.
    if index.is_empty() || (index.len() > 1 && index.starts_with('0')) {
        return None;
    }
    let node: usize = index.parse().ok()?;
    if node >= json["nodes"].as_array().map_or(0, Vec::len) {
        return None;
    }
    let property = ["translation", "rotation", "scale", "weights"]
        .into_iter()
        .find(|p| *p == property)?;
    Some((node, property, pointer.to_string()))
}

/// Whether the typed validation's complaint at `path` is about something the specification
/// allows and the typed reading does not know: a pointer channel's target (no node, path
/// `pointer`), or an application-specific attribute (a name starting with `_`).
fn allowed_by_the_spec(json: &Json, path: &str) -> bool {
    let index = |after: &str| -> Option<usize> {
        let rest = path.split_once(after)?.1;
        rest.split(']').next()?.parse().ok()
    };
    // A texture without a source (an extension gives it, 5.29); a primitive without
    // POSITION (clients skip drawing it, 3.7.2.1); an accessor of a type this tool does
    // not know (an error only where an animation reads it).
    let at_member = |array: &str, member: &str| {
        path.starts_with(&format!("{array}["))
            && (path.ends_with(&format!("].{member}"))
                || path.ends_with(&format!("[\"{member}\"]")))
    };
    if at_member("textures", "source")
        && index("textures[").is_some_and(|t| json["textures"][t].get("source").is_none())
    {
        return true;
    }
    if path.starts_with("meshes[") && path.ends_with(".attributes[\"POSITION\"]") {
        if let (Some(m), Some(p)) = (index("meshes["), index("primitives[")) {
            return json["meshes"][m]["primitives"][p]["attributes"]
                .get("POSITION")
                .is_none();
        }
    }
    if at_member("accessors", "type") {
        return true;
    }
    // An accessor without a buffer view holds zeros, which sparse data or an extension
    // (`KHR_draco_mesh_compression`'s decoded attributes) may replace (3.6.2.3).
    if at_member("accessors", "bufferView") {
        return index("accessors[")
            .is_some_and(|a| json["accessors"][a].get("bufferView").is_none());
    }
    if path.starts_with("animations[") && path.contains("].target") {
        return match (index("animations["), index("channels[")) {
            (Some(a), Some(c)) => is_pointer_channel(json, a, c),
            _ => false,
        };
    }
    if path.contains("attributes[\"<invalid semantic name>\"]") {
        if let (Some(m), Some(p)) = (index("meshes["), index("primitives[")) {
            let primitive = &json["meshes"][m]["primitives"][p];
            let named = std::iter::once(&primitive["attributes"])
                .chain(primitive["targets"].as_array().into_iter().flatten());
            // Every attribute the typed reading does not know is an application's own.
            return named
                .filter_map(Json::as_object)
                .flat_map(|a| a.keys())
                .all(|name| name.starts_with('_') || is_core_semantic(name));
        }
    }
    false
}

/// The attribute semantics of core glTF 2.0 (3.7.2.1).
fn is_core_semantic(name: &str) -> bool {
    let numbered = |prefix: &str| {
        name.strip_prefix(prefix)
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    };
    matches!(name, "POSITION" | "NORMAL" | "TANGENT")
        || ["TEXCOORD_", "COLOR_", "JOINTS_", "WEIGHTS_"]
            .iter()
            .any(|p| numbered(p))
}

/// The document as glTF's typed reading will take it, where it refuses what the
/// specification allows: integers written as floats become integers, a scene without
/// `nodes` gets an empty list, `extras` (which may be
/// any JSON value) are left out, and a `KHR_animation_pointer` channel gets node 0 (a node
/// is added if there is none), so that the channels keep their indices; such channels are
/// never read as node channels ([`is_pointer_channel`]). Only this copy changes: the
/// document written out is `json`, as it was.
fn typed_view(json: &Json) -> Json {
    fn drop_extras(value: &mut Json) {
        match value {
            Json::Object(members) => {
                members.shift_remove("extras");
                members.values_mut().for_each(drop_extras);
            }
            Json::Array(items) => items.iter_mut().for_each(drop_extras),
            _ => {}
        }
    }
    // Integers written as floats (`"count": 1.0`, which the validator accepts with a
    // warning) as the integers they are.
    fn integers_as_integers(value: &mut Json) {
        match value {
            Json::Number(n) if n.as_u64().is_none() && n.as_i64().is_none() => {
                if let Some(f) = whole_number(n) {
                    *value = if f < 0.0 {
                        Json::from(f as i64)
                    } else {
                        Json::from(f as u64)
                    };
                }
            }
            Json::Object(members) => members.values_mut().for_each(integers_as_integers),
            Json::Array(items) => items.iter_mut().for_each(integers_as_integers),
            _ => {}
        }
    }
    let mut view = json.clone();
    drop_extras(&mut view);
    integers_as_integers(&mut view);
    // (`get_mut`, not indexing, which would add the member as `null` where it is absent.)
    let scenes = view.get_mut("scenes").and_then(Json::as_array_mut);
    for scene in scenes.into_iter().flatten().filter_map(Json::as_object_mut) {
        scene.get_or_insert_with("nodes", || Json::Array(Vec::new()));
    }
    let mut pointers = false;
    let animations = view.get_mut("animations").and_then(Json::as_array_mut);
    for (a, animation) in animations.into_iter().flatten().enumerate() {
        let channels = animation.get_mut("channels").and_then(Json::as_array_mut);
        for (c, channel) in channels.into_iter().flatten().enumerate() {
            let target = channel.get_mut("target").and_then(Json::as_object_mut);
            let Some(target) = target.filter(|t| !t.contains_key("node")) else {
                continue;
            };
            // A node's property by pointer: that node and property; any other, node 0.
            match node_pointer(json, a, c) {
                Some((node, path, _)) => {
                    target.insert("node", Json::from(node));
                    target.insert("path", Json::from(path));
                }
                None => {
                    target.insert("node", Json::from(0));
                }
            }
            pointers = true;
        }
    }
    if pointers {
        if let Some(doc) = view.as_object_mut() {
            let nodes = doc.get_or_insert_with("nodes", || Json::Array(Vec::new()));
            if let Some(nodes) = nodes.as_array_mut() {
                if nodes.is_empty() {
                    nodes.push(Json::Object(Default::default()));
                }
            }
        }
    }
    view
}

/// Decodes the part of a data URI after `data:`: `[<mediatype>][;base64],<payload>`.
fn decode_data_uri(rest: &str) -> Result<Vec<u8>> {
    let (meta, payload) = rest
        .split_once(',')
        .ok_or_else(|| Error::invalid("data URI has no ',' before its payload"))?;
    if !meta.ends_with(";base64") {
        // RFC 2397: without `;base64` the payload is the bytes themselves, percent-encoded.
        return percent_decode_bytes(payload).ok_or_else(|| {
            Error::invalid(format!(
                "data URI \"data:{meta},...\": bad percent-encoding"
            ))
        });
    }
    base64::engine::general_purpose::GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent)
            .with_decode_allow_trailing_bits(true),
    )
    .decode(payload.trim_end())
    .map_err(|e| Error::invalid(format!("data URI \"data:{meta},...\": bad base64: {e}")))
}

/// Resolves a relative URI to a file inside `base_dir`. Absolute paths, `..` segments and
/// URI schemes (`file:`, `http:`, ...) are refused: an asset may only read its own folder.
pub(crate) fn resolve_relative(base_dir: &Path, uri: &str) -> Result<PathBuf> {
    let refuse = |why: &str| Err(Error::request(format!("URI \"{uri}\" refused: {why}")));
    let has_scheme = uri.split_once(':').is_some_and(|(scheme, _)| {
        !scheme.is_empty()
            && scheme
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic())
            && scheme
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
    });
    if has_scheme {
        return refuse("only relative file references and data URIs are allowed");
    }
    let decoded = percent_decode(uri)
        .ok_or_else(|| Error::invalid(format!("URI \"{uri}\" has a bad percent-encoding")))?;
    if decoded.starts_with('/') || decoded.starts_with('\\') {
        return refuse("absolute paths are not allowed");
    }
    if decoded.split(['/', '\\']).any(|seg| seg == "..") {
        return refuse("it leaves the asset's folder");
    }
    Ok(base_dir.join(decoded))
}

/// Whether `name` is a member of glTF objects (core and the extensions this tool reads) that
/// holds indices into the document's arrays: alone, in arrays (`nodes`, `children`,
/// `joints`) or as the values of objects (`attributes`, each morph target).
fn holds_indices(name: &str) -> bool {
    matches!(
        name,
        "scene"
            | "nodes"
            | "children"
            | "mesh"
            | "skin"
            | "camera"
            | "joints"
            | "skeleton"
            | "inverseBindMatrices"
            | "attributes"
            | "indices"
            | "material"
            | "targets"
            | "bufferView"
            | "buffer"
            | "sampler"
            | "source"
            | "index"
            | "node"
            | "input"
            | "output"
    )
}

/// Whether `v` is an index of 2^32 or more.
fn too_wide(v: &Json) -> bool {
    v.as_u64().is_some_and(|n| n > u64::from(u32::MAX))
}

/// Where in `member` (the value of an index-holding member) an index is too wide: "" for
/// the member itself, `[i]` or `.key` for an element.
fn wide_in(member: &Json) -> Option<String> {
    match member {
        Json::Array(items) => items.iter().position(too_wide).map(|i| format!("[{i}]")),
        Json::Object(entries) => entries
            .iter()
            .find(|(_, v)| too_wide(v))
            .map(|(k, _)| format!(".{k}")),
        v => too_wide(v).then(String::new),
    }
}

/// Refuses any index of 2^32 or more. glTF's typed reading keeps indices in 32 bits and
/// would cut such a number to its low bits, turning an index past every array into a valid
/// one (4294967296 into 0); every index below that is checked against its array later.
/// `extras` are any JSON and are not looked into.
fn check_index_widths(root: &Json) -> Result<()> {
    match find_wide_index(root, &mut Vec::new()) {
        None => Ok(()),
        Some(place) => Err(Error::invalid(format!(
            "{place} is an index of 2^32 or more, past every array"
        ))),
    }
}

/// The place of the first index of 2^32 or more in `value`, below the members and elements
/// `at` leads to (named only once one is found).
fn find_wide_index<'a>(value: &'a Json, at: &mut Vec<PathStep<'a>>) -> Option<String> {
    // Into `child` by `step`, where it may hold indices deeper down.
    let descend = |step: PathStep<'a>, child: &'a Json, at: &mut Vec<PathStep<'a>>| {
        if !(child.is_object() || child.is_array()) {
            return None;
        }
        at.push(step);
        let found = find_wide_index(child, at);
        at.pop();
        found
    };
    match value {
        Json::Object(members) => members
            .iter()
            .filter(|(name, _)| *name != "extras")
            .find_map(|(name, member)| {
                if holds_indices(name) {
                    if let Some(tail) = wide_in(member) {
                        at.push(PathStep::Member(name));
                        return Some(format!("{}{tail}", place_of(at)));
                    }
                }
                descend(PathStep::Member(name), member, at)
            }),
        Json::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, item)| descend(PathStep::Element(i), item, at)),
        _ => None,
    }
}

/// One step of a place in the document.
enum PathStep<'a> {
    Member(&'a str),
    Element(usize),
}

/// `animations[0].channels[0].target`.
fn place_of(steps: &[PathStep<'_>]) -> String {
    let mut out = String::new();
    for step in steps {
        match step {
            PathStep::Member(name) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(name);
            }
            PathStep::Element(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// The integer a number written as a float holds (`1.0`), exactly: whole, and within
/// f64's integers.
pub(crate) fn whole_number(n: &serde_json::Number) -> Option<f64> {
    n.as_f64()
        .filter(|f| f.fract() == 0.0 && f.abs() < 2f64.powi(53))
}

/// Decodes `%XX` escapes; `None` on a malformed escape or non-UTF-8 result.
fn percent_decode(s: &str) -> Option<String> {
    String::from_utf8(percent_decode_bytes(s)?).ok()
}

/// The bytes `s` percent-encodes (`%41` is `A`; other characters stand for themselves).
fn percent_decode_bytes(s: &str) -> Option<Vec<u8>> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeated_key_counts_once_its_last_value() {
        // JSON allows repeated keys; the values keep the last, and so must the types
        // (whose own reading of the bytes refuses them).
        let text =
            br#"{"asset": {"version": "2.0"}, "asset": {"version": "2.0", "generator": "second"}}"#;
        let asset = Asset::from_bytes(Path::new("repeated.gltf"), text).unwrap();
        assert_eq!(asset.root.asset.generator.as_deref(), Some("second"));
        assert_eq!(asset.json["asset"]["generator"], "second");
        // A document that is not glTF still says so.
        let Err(err) = Asset::from_bytes(Path::new("bad.gltf"), br#"{"asset": 3}"#) else {
            panic!("a number for an asset loaded");
        };
        assert!(err.to_string().contains("not a glTF 2.0 document"), "{err}");
    }

    #[test]
    fn data_uris_decode_with_or_without_padding_or_base64() {
        assert_eq!(
            decode_data_uri("application/octet-stream;base64,AAECAw==").unwrap(),
            vec![0, 1, 2, 3]
        );
        assert_eq!(
            decode_data_uri("application/gltf-buffer;base64,AAECAw").unwrap(),
            vec![0, 1, 2, 3]
        );
        assert!(decode_data_uri("application/octet-stream;base64,@@@").is_err());
        // Without `;base64`, the payload percent-encoded (RFC 2397).
        assert_eq!(
            decode_data_uri("text/plain,hi%00%FF").unwrap(),
            b"hi\x00\xFF"
        );
        assert!(decode_data_uri("text/plain,bad%G0").is_err());
    }

    #[test]
    fn a_mapped_file_loads_as_the_same_asset_as_a_read_one() {
        let testdata = crate::testdata();
        // A GLB (buffer 0 inside the mapping) and a .gltf with an external .bin (mapped too).
        for name in ["Fox.glb", "animations_external.gltf"] {
            let path = testdata.join(name);
            let mapped = FileBytes::mapped_from(&path, 0, None).unwrap();
            assert!(matches!(mapped, FileBytes::Mapped(_)), "{name}");
            let read = FileBytes::mapped_from(&path, u64::MAX, None).unwrap();
            assert!(matches!(read, FileBytes::Read(_)), "{name}");
            assert!(*mapped == *read, "{name}");
            let a = Asset::from_file_bytes(&path, mapped).unwrap();
            let b = Asset::from_file_bytes(&path, read).unwrap();
            assert_eq!(a.json, b.json, "{name}");
            assert_eq!(a.buffers.len(), b.buffers.len(), "{name}");
            for i in 0..a.buffers.len() {
                assert!(a.buffers[i] == b.buffers[i], "{name}, buffer {i}");
            }
        }
        // Files from MAP_FROM on are mapped; smaller ones, and what is not a regular file,
        // read.
        let dir = std::env::temp_dir().join(format!("gltf-resample-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.bin");
        let bytes: Vec<u8> = (0..MAP_FROM as usize + 5)
            .map(|i| (i % 251) as u8)
            .collect();
        std::fs::write(&big, &bytes).unwrap();
        {
            let of = FileBytes::of(&big).unwrap();
            assert!(matches!(of, FileBytes::Mapped(_)));
            assert!(*of == *bytes);
        } // unmapped before the file is cut short below
        std::fs::write(&big, &bytes[..1000]).unwrap();
        assert!(matches!(FileBytes::of(&big).unwrap(), FileBytes::Read(_)));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn uris_stay_inside_the_folder() {
        let base = Path::new("assets");
        assert_eq!(
            resolve_relative(base, "a%20b.bin").unwrap(),
            Path::new("assets/a b.bin")
        );
        assert_eq!(
            resolve_relative(base, "sub/x.bin").unwrap(),
            Path::new("assets/sub/x.bin")
        );
        for bad in [
            "../x.bin",
            "sub/../../x.bin",
            "/etc/passwd",
            "file:///etc/passwd",
            "http://example.com/x.bin",
            "%2e%2e/x.bin",
        ] {
            assert!(resolve_relative(base, bad).is_err(), "{bad} accepted");
        }
    }
}
