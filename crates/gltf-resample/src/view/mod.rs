//! `view A [B]`: one self-contained HTML page that plays A and B side by side (or B ghosted
//! over A) in three.js, with B's error against A over time under a shared timeline, the
//! channels ranked by error, and the run's figures in a header.
//!
//! The page needs nothing at view time: three.js (vendored in `three/`, MIT) is inlined as
//! `data:` modules of an import map, and both files, with every resource they read, are
//! embedded in base64. Its state is kept, as JSON, in the element `view-state` (see
//! `docs/view.md`), so that a test can read from the page what it shows.
//!
//! The error is [`diff`](crate::diff)'s: the same matched channels, the same measure. Its
//! points are those the measure looks at, with its refined maxima; drawn per clip and path
//! as the largest error in each of 800 stretches of the clip, so that the largest
//! point plotted is the maximum `diff` reports.

mod embed;
mod series;

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::Serialize;
use serde_json::Value;

use crate::asset::load::Asset;
use crate::asset::sizes::animation_bytes;
use crate::asset::track::TargetPath;
use crate::error::{Error, ErrorKind, Result};
use crate::run::diff::{matched_tracks, DiffRow, Matched};

/// A page, ready to write.
#[derive(Clone, Debug)]
pub struct Page {
    /// The whole HTML file.
    pub html: String,
    /// Points of the error plots, over all clips and paths.
    pub error_points: usize,
}

impl Page {
    /// A page above this many bytes is written with a warning: browsers take seconds to
    /// decode it, and hold it several times over in memory.
    pub const WARN_BYTES: usize = 64 << 20;
    /// A page above this many bytes is refused: a browser cannot hold one of its strings
    /// (V8's longest string is just under 2^29 characters).
    pub const MAX_BYTES: usize = 512 << 20;

    /// The page for `a` alone, or for `b` against `a`: the error of the channels of
    /// `paths`, and the header's method, step and tolerance from `report` (the JSON report
    /// of the `resample` run that made B) where one is given.
    pub fn new(
        a: &Asset,
        b: Option<&Asset>,
        paths: &[TargetPath],
        report: Option<&Value>,
    ) -> Result<Page> {
        page(a, b, paths, report)
    }

    /// The page with `section` (HTML, trusted: the tool's own) under its tables: `compare
    /// --html` puts its ranking of the methods there.
    pub fn with_section(mut self, section: &str) -> Page {
        const EMPTY: &str = "<section id=\"extra\"></section>";
        if let Some(at) = self.html.find(EMPTY) {
            let filled = format!("<section id=\"extra\">{section}</section>");
            self.html.replace_range(at..at + EMPTY.len(), &filled);
        }
        self
    }

    /// Whether the page is above [`Page::WARN_BYTES`].
    pub fn is_large(&self) -> bool {
        self.html.len() > Self::WARN_BYTES
    }
}

/// One file as the page's header shows it.
#[derive(Serialize)]
struct FileFacts {
    name: String,
    bytes: u64,
    animation_bytes: u64,
    animations: usize,
    generator: Option<String>,
}

/// One clip (animation of A): its channels' rows and the error over time per path.
#[derive(Serialize)]
struct Clip {
    index: usize,
    name: Option<String>,
    series: BTreeMap<TargetPath, series::Series>,
    channels: Vec<ChannelRow>,
}

/// A [`DiffRow`] and where in the clip its error is largest.
#[derive(Serialize)]
struct ChannelRow {
    #[serde(flatten)]
    row: DiffRow,
    worst_at: f64,
}

/// The run's figures for the header: from the report where one is given, else counted from
/// the files.
#[derive(Serialize)]
struct Header {
    from_report: bool,
    method: Option<Value>,
    du: Option<Value>,
    fps: Option<Value>,
    tolerance: Option<Value>,
    quantize: Option<Value>,
    keys_in: Option<Value>,
    keys_out: Option<Value>,
    animation_bytes_in: Option<Value>,
    animation_bytes_out: Option<Value>,
    /// Under `--tolerance world=D`: the report's world-space error (max) and shell.
    world_max: Option<Value>,
    world_shell: Option<Value>,
}

/// Everything the page's script reads, but the files.
#[derive(Serialize)]
struct ViewData {
    files: Vec<FileFacts>,
    header: Header,
    clips: Vec<Clip>,
    unmatched: Vec<String>,
}

fn page(
    a: &Asset,
    b: Option<&Asset>,
    paths: &[TargetPath],
    report: Option<&Value>,
) -> Result<Page> {
    let assets: Vec<&Asset> = std::iter::once(a).chain(b).collect();
    let estimate: u64 = assets.iter().map(|x| x.input_bytes).sum::<u64>() * 4 / 3
        + embed::THREE_BYTES as u64 * 4 / 3;
    if estimate > Page::MAX_BYTES as u64 {
        return Err(too_large(a, estimate));
    }
    let mut clips: Vec<Clip> = (0..a.root.animations.len())
        .map(|index| Clip {
            index,
            name: a.names.animation(index).map(|n| n.to_string()),
            series: BTreeMap::new(),
            channels: Vec::new(),
        })
        .collect();
    let mut unmatched = Vec::new();
    if let Some(b) = b {
        let Matched {
            pairs,
            unmatched: left,
        } = matched_tracks(a, b, paths)?;
        unmatched = left;
        let rows = crate::run::diff::rows(&pairs)?;
        // Each clip's plot of a path spans the time its channels of that path were compared.
        let mut builders: BTreeMap<(usize, TargetPath), series::SeriesBuilder> = BTreeMap::new();
        for row in &rows {
            let key = (row.id.animation, row.id.path);
            let (start, end) = builders
                .get(&key)
                .map_or((row.start, row.end), |b| b.span());
            builders.insert(
                key,
                series::SeriesBuilder::new(start.min(row.start), end.max(row.end)),
            );
        }
        // Each channel's points, gathered apart in parallel: a few hundred numbers a
        // channel are kept, not the measure's millions of points.
        let gathered = pairs
            .par_iter()
            .zip(&rows)
            .map(|((ta, tb), row)| {
                let points = crate::run::diff::error_over_time(ta, tb)?;
                let worst_at = points
                    .iter()
                    .copied()
                    .fold(
                        (row.start, -1.0),
                        |best, p| if p.1 > best.1 { p } else { best },
                    )
                    .0;
                let mut mine = builders[&(row.id.animation, row.id.path)].empty_like();
                mine.add(points);
                Ok((worst_at, mine))
            })
            .collect::<Result<Vec<_>>>()?;
        for (row, (worst_at, mine)) in rows.into_iter().zip(gathered) {
            if let Some(builder) = builders.get_mut(&(row.id.animation, row.id.path)) {
                builder.absorb(mine);
            }
            clips[row.id.animation]
                .channels
                .push(ChannelRow { row, worst_at });
        }
        for ((animation, path), builder) in builders {
            clips[animation].series.insert(path, builder.finish(path));
        }
    }
    let error_points = clips
        .iter()
        .flat_map(|c| c.series.values())
        .map(|s| s.t.len())
        .sum();
    let data = ViewData {
        files: assets.iter().map(|x| facts(x)).collect(),
        header: header(a, b, &clips, report),
        clips,
        unmatched,
    };
    let files = assets
        .iter()
        .map(|x| embed::files_of(x))
        .collect::<Result<Vec<_>>>()?;
    let html = embed::html(&data, &files);
    if html.len() > Page::MAX_BYTES {
        return Err(too_large(a, html.len() as u64));
    }
    Ok(Page { html, error_points })
}

fn too_large(a: &Asset, bytes: u64) -> Error {
    Error::new(ErrorKind::Invalid(format!(
        "the page would be {} MiB, above the {} MiB a browser can hold",
        bytes >> 20,
        Page::MAX_BYTES >> 20
    )))
    .in_file(&a.path)
}

fn facts(asset: &Asset) -> FileFacts {
    FileFacts {
        name: asset
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        bytes: asset.input_bytes,
        animation_bytes: animation_bytes(&asset.json),
        animations: asset.root.animations.len(),
        generator: asset.root.asset.generator.clone(),
    }
}

fn header(a: &Asset, b: Option<&Asset>, clips: &[Clip], report: Option<&Value>) -> Header {
    let field = |group: &str, name: &str| report.and_then(|r| r.get(group)?.get(name)).cloned();
    match report {
        Some(_) => Header {
            from_report: true,
            method: field("options", "method"),
            du: field("options", "du"),
            fps: field("options", "fps"),
            tolerance: field("options", "tolerance"),
            quantize: field("options", "quantize"),
            keys_in: field("totals", "keys_in"),
            keys_out: field("totals", "keys_out"),
            animation_bytes_in: field("totals", "animation_bytes_in"),
            animation_bytes_out: field("totals", "animation_bytes_out"),
            world_max: report
                .and_then(|r| r.get("world")?.get("error")?.get("max"))
                .cloned(),
            world_shell: field("world", "shell"),
        },
        None => {
            let rows = clips.iter().flat_map(|c| &c.channels);
            let (keys_in, keys_out) =
                rows.fold((0, 0), |(i, o), r| (i + r.row.keys_a, o + r.row.keys_b));
            let some = |n: u64| Some(Value::from(n));
            Header {
                from_report: false,
                method: None,
                du: None,
                fps: None,
                tolerance: None,
                quantize: None,
                keys_in: b.and(some(keys_in as u64)),
                keys_out: b.and(some(keys_out as u64)),
                animation_bytes_in: some(animation_bytes(&a.json)),
                animation_bytes_out: b.and_then(|b| some(animation_bytes(&b.json))),
                world_max: None,
                world_shell: None,
            }
        }
    }
}
