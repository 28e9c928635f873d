//! The report of what a run did and what it cost.
//!
//! The JSON field names are a contract, documented in the README ("Report schema"); add
//! fields, never rename them.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use crate::asset::track::{Interpolation, Location, TargetPath};
use crate::curve::methods::Ends;
use crate::error::printable_lines;
use crate::measure::ErrorStats;
use crate::run::options::Steps;

/// The units errors of a path are measured in.
pub(crate) fn units(path: TargetPath) -> &'static str {
    match path {
        TargetPath::Translation => "scene units",
        TargetPath::Rotation => "degrees",
        TargetPath::Scale => "ratio",
        TargetPath::Weights => "weight",
        TargetPath::Pointer => "value",
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Tool {
    pub name: &'static str,
    pub version: &'static str,
}

impl Tool {
    pub fn this() -> Tool {
        Tool {
            name: env!("CARGO_PKG_NAME"),
            version: env!("CARGO_PKG_VERSION"),
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct FileSize {
    pub path: String,
    /// Bytes, external resources (`.bin`) included.
    pub bytes: u64,
}

#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    pub method: String,
    /// ΔU, or `null` when sampling by `fps`.
    pub du: Option<f64>,
    /// Frames per second, or `null` when sampling by `du`.
    pub fps: Option<f64>,
    /// Whether every key is a sample: always under `du`, with `--keep-keys` by `fps`.
    pub keep_keys: bool,
    pub paths: Vec<TargetPath>,
    pub ends: Ends,
    pub steps: Steps,
    /// The `--tolerance` asked per path, where one was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<crate::run::tolerance::Tolerance>,
    /// Whether rotations were written as normalized 16-bit integers (`--quantize`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub quantize: bool,
}

/// Which channel a row is about.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelId {
    /// Index of the animation.
    pub animation: usize,
    /// Its name, if it has one.
    pub animation_name: Option<std::sync::Arc<str>>,
    /// Index of the channel within the animation.
    pub channel: usize,
    /// Index of the target node (none for a [`TargetPath::Pointer`] channel).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Its name, if it has one.
    pub node_name: Option<std::sync::Arc<str>>,
    /// The animated property.
    pub path: TargetPath,
    /// The sampler's interpolation in the input.
    pub source_interpolation: Interpolation,
    /// The `KHR_animation_pointer` the channel names its target by, where it does.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pointer: Option<String>,
}

impl ChannelId {
    /// The id of the channel at `location`.
    pub fn new(location: &Location, interpolation: Interpolation) -> Self {
        ChannelId {
            animation: location.animation,
            animation_name: location.animation_name.clone(),
            channel: location.channel,
            node: (location.path != TargetPath::Pointer).then_some(location.node),
            node_name: location.node_name.clone(),
            path: location.path,
            source_interpolation: interpolation,
            pointer: location.pointer.clone(),
        }
    }

    /// What the channel animates, for a table: the node's index and name, or the pointer.
    pub fn target(&self) -> String {
        self.target_from(|text| text)
    }

    /// [`ChannelId::target`] as a table cell of `width` characters, made from no more of
    /// the name or pointer than the cell can show.
    fn target_cell(&self, width: usize) -> String {
        truncate(&self.target_from(|text| head(text, width)), width)
    }

    /// [`ChannelId::target`] made from `shown` of the node's name or the pointer.
    fn target_from<'a>(&'a self, shown: impl Fn(&'a str) -> &'a str) -> String {
        match (self.node, &self.pointer) {
            (Some(node), _) => name_of(node, self.node_name.as_deref().map(&shown)),
            (None, Some(pointer)) => shown(pointer).to_owned(),
            (None, None) => String::new(),
        }
    }
}

/// One resampled channel.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelReport {
    /// Which channel.
    #[serde(flatten)]
    pub id: ChannelId,
    /// The method's name.
    pub method: String,
    /// The end condition applied (`auto` resolved), or `null` for a method without one.
    pub ends: Option<Ends>,
    /// Keys in the input.
    pub keys_in: usize,
    /// Keys written.
    pub keys_out: usize,
    /// The first key's time, seconds.
    pub start: f64,
    /// The last key's time, seconds.
    pub end: f64,
    /// Units of the errors.
    pub units: &'static str,
    /// The written LINEAR samples against the method's curve, over time.
    pub baking_error: ErrorStats,
    /// The method's curve against the source's own playback, over time.
    pub deviation_from_source: ErrorStats,
    /// The `--tolerance` asked of the channel's path, where one was.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Bytes of the accessors the channel reads in the input (key times and values).
    pub bytes_in: u64,
    /// Bytes of those it reads in the output (a time accessor shared with other channels
    /// counted with each).
    pub bytes_out: u64,
}

/// A channel within `--paths` that was carried over unchanged, and why.
#[derive(Clone, Debug, Serialize)]
pub struct SkippedChannel {
    /// Which channel.
    #[serde(flatten)]
    pub id: ChannelId,
    /// Its keys.
    pub keys: usize,
    /// Why it was carried over.
    pub reason: String,
}

/// Errors of all channels of one path, combined: the largest max, and the rms over all of
/// them weighted by each channel's duration.
#[derive(Clone, Debug, Serialize)]
pub struct PathTotals {
    pub channels: usize,
    pub units: &'static str,
    pub baking_error: ErrorStats,
    pub deviation_from_source: ErrorStats,
}

/// The whole run in figures.
#[derive(Clone, Debug, Serialize)]
pub struct Totals {
    /// Channels resampled.
    pub channels_resampled: usize,
    /// Channels within `--paths` carried over unchanged (listed under `skipped`).
    pub channels_skipped: usize,
    /// Channels outside `--paths`, carried over unchanged.
    pub channels_untouched: usize,
    /// Keys in the resampled channels' input.
    pub keys_in: usize,
    /// Keys written for them.
    pub keys_out: usize,
    /// Errors by path.
    pub by_path: BTreeMap<TargetPath, PathTotals>,
    /// Bytes of every accessor the input's animations read, each once.
    pub animation_bytes_in: u64,
    /// The same in the output.
    pub animation_bytes_out: u64,
}

/// What a run did and what it cost: the JSON of `--report` (docs/report.md).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// This tool's name and version.
    pub tool: Tool,
    /// The input file and its size.
    pub input: FileSize,
    /// The output file and its size.
    pub output: FileSize,
    /// What was asked.
    pub options: Settings,
    /// One row per resampled channel.
    pub channels: Vec<ChannelReport>,
    /// Channels within `--paths` carried over unchanged, and why.
    pub skipped: Vec<SkippedChannel>,
    /// Totals over the channels.
    pub totals: Totals,
    /// Under `--tolerance world=D`: each node's world-space error.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub world: Option<crate::run::world::WorldReport>,
}

/// Errors of several channels combined: the largest max, the rms weighted by duration.
pub(crate) fn combine(parts: impl Iterator<Item = (ErrorStats, f64)>) -> ErrorStats {
    let (mut max, mut sum_sq, mut duration) = (0.0f64, 0.0, 0.0);
    for (e, d) in parts {
        max = max.max(e.max);
        sum_sq += e.rms * e.rms * d;
        duration += d;
    }
    let rms = if duration > 0.0 {
        (sum_sq / duration).sqrt()
    } else {
        0.0
    };
    ErrorStats { max, rms }
}

impl Totals {
    /// The totals of `channels`, with the counts of skipped and untouched channels.
    pub fn new(channels: &[ChannelReport], skipped: usize, untouched: usize) -> Totals {
        let mut by_path = BTreeMap::new();
        for path in TargetPath::ALL {
            let of_path: Vec<&ChannelReport> =
                channels.iter().filter(|c| c.id.path == path).collect();
            if of_path.is_empty() {
                continue;
            }
            let weighted = |f: fn(&ChannelReport) -> ErrorStats| {
                combine(of_path.iter().map(|c| (f(c), c.end - c.start)))
            };
            by_path.insert(
                path,
                PathTotals {
                    channels: of_path.len(),
                    units: units(path),
                    baking_error: weighted(|c| c.baking_error),
                    deviation_from_source: weighted(|c| c.deviation_from_source),
                },
            );
        }
        Totals {
            channels_resampled: channels.len(),
            channels_skipped: skipped,
            channels_untouched: untouched,
            keys_in: channels.iter().map(|c| c.keys_in).sum(),
            keys_out: channels.iter().map(|c| c.keys_out).sum(),
            by_path,
            animation_bytes_in: 0,
            animation_bytes_out: 0,
        }
    }
}

/// Rows of the stderr table before it shows only the worst channels.
const TABLE_ROWS: usize = 20;

fn human_bytes(n: u64) -> String {
    match n {
        0..=9_999 => format!("{n} B"),
        10_000..=9_999_999 => format!("{:.1} kB", n as f64 / 1e3),
        _ => format!("{:.1} MB", n as f64 / 1e6),
    }
}

fn name_of(index: usize, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("{index} {n}"),
        None => index.to_string(),
    }
}

/// [`name_of`] as a table cell of `width` characters ([`truncate`]), made from no more of
/// the name than the cell can show: a name of any length costs the table nothing more.
fn name_cell(index: usize, name: Option<&str>, width: usize) -> String {
    truncate(&name_of(index, name.map(|n| head(n, width))), width)
}

/// The first `width` characters of `text` and one more (enough for [`truncate`] to tell
/// that it goes on), or all of it.
fn head(text: &str, width: usize) -> &str {
    text.char_indices()
        .nth(width + 1)
        .map_or(text, |(at, _)| &text[..at])
}

impl Report {
    /// The short table printed on stderr: channels (the worst ones when there are many),
    /// skips, and totals per path.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let o = &self.options;
        let step = match (o.du, o.fps) {
            (Some(du), _) => format!("ΔU {du}"),
            (None, Some(fps)) if o.keep_keys => format!("{fps} fps and every key"),
            (None, Some(fps)) => format!("{fps} fps"),
            (None, None) => String::new(),
        };
        let _ = writeln!(
            s,
            "{} -> {}: method {}, {step}, ends {}",
            self.input.path,
            self.output.path,
            o.method,
            o.ends.name()
        );
        let mut rows: Vec<&ChannelReport> = self.channels.iter().collect();
        let hidden = rows.len().saturating_sub(TABLE_ROWS);
        if hidden > 0 {
            // By how far the method strays from the source, then by what baking cost; when
            // nothing strays (`--method source`), by what baking cost alone.
            let strays = rows.iter().any(|c| c.deviation_from_source.max > 0.0);
            let key = |c: &ChannelReport| (c.deviation_from_source.max, c.baking_error.max);
            rows.sort_by(|a, b| {
                let (a, b) = (key(a), key(b));
                b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1))
            });
            rows.truncate(TABLE_ROWS);
            let _ = if strays {
                writeln!(
                    s,
                    "the {TABLE_ROWS} channels that deviate most from their source:"
                )
            } else {
                writeln!(
                    s,
                    "the {TABLE_ROWS} channels that baking changed most (none deviates from its source):"
                )
            };
        }
        if !rows.is_empty() {
            let _ = writeln!(
                s,
                "  {:<18} {:>3} {:<22} {:<11} {:<11} {:>13} {:>10} {:>10}",
                "animation", "ch", "node", "path", "source", "keys in>out", "bake max", "dev max"
            );
        }
        for c in rows {
            let _ = writeln!(
                s,
                "  {:<18} {:>3} {:<22} {:<11} {:<11} {:>13} {:>10.3e} {:>10.3e}",
                name_cell(c.id.animation, c.id.animation_name.as_deref(), 18),
                c.id.channel,
                c.id.target_cell(22),
                c.id.path.name(),
                c.id.source_interpolation.name(),
                format!("{}>{}", c.keys_in, c.keys_out),
                c.baking_error.max,
                c.deviation_from_source.max
            );
        }
        if hidden > 0 {
            let _ = writeln!(s, "  ... and {hidden} more channels (see --report)");
        }
        for k in &self.skipped {
            let _ = writeln!(
                s,
                "  skipped animation {} channel {} ({}, {}): {}",
                k.id.animation,
                k.id.channel,
                k.id.path.name(),
                k.id.source_interpolation.name(),
                k.reason
            );
        }
        let t = &self.totals;
        let _ = writeln!(
            s,
            "{} channels resampled ({} -> {} keys), {} skipped, {} outside --paths untouched",
            t.channels_resampled, t.keys_in, t.keys_out, t.channels_skipped, t.channels_untouched
        );
        for (path, p) in &t.by_path {
            let _ = writeln!(
                s,
                "  {:<11} baking error max {:.3e} rms {:.3e}; deviation from source max {:.3e} rms {:.3e} ({})",
                path.name(),
                p.baking_error.max,
                p.baking_error.rms,
                p.deviation_from_source.max,
                p.deviation_from_source.rms,
                p.units
            );
        }
        let _ = writeln!(
            s,
            "size {} -> {}, animation data {} -> {}",
            human_bytes(self.input.bytes),
            human_bytes(self.output.bytes),
            human_bytes(self.totals.animation_bytes_in),
            human_bytes(self.totals.animation_bytes_out)
        );
        printable_lines(&s)
    }
}

/// `s` escaped ([`crate::error::printable`]) and cut to `width` characters.
fn truncate(s: &str, width: usize) -> String {
    let s = &*crate::error::printable(s);
    if s.chars().count() <= width {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(width - 1).collect();
        t.push('…');
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_shows_what_cutting_the_whole_name_shows() {
        // Names around the cell's width, with wide and control characters, and one longer
        // than a message quotes in full.
        let names = [
            String::new(),
            "hip".into(),
            "é".repeat(15),
            "é".repeat(16),
            "é".repeat(17),
            "ab\u{1b}[31mcd\n".repeat(3),
            "x".repeat(5000),
        ];
        for name in &names {
            for width in [1, 5, 18, 22] {
                assert_eq!(
                    name_cell(7, Some(name), width),
                    truncate(&name_of(7, Some(name)), width),
                    "{name:?} in {width}"
                );
                // A node's name and a pointer as the target cell.
                let by_node = ChannelId {
                    animation: 0,
                    animation_name: None,
                    channel: 0,
                    node: Some(3),
                    node_name: Some(name.as_str().into()),
                    path: TargetPath::Rotation,
                    source_interpolation: Interpolation::Linear,
                    pointer: None,
                };
                let by_pointer = ChannelId {
                    node: None,
                    node_name: None,
                    path: TargetPath::Pointer,
                    pointer: Some(format!("/materials/0/{name}")),
                    ..by_node.clone()
                };
                for id in [by_node, by_pointer] {
                    assert_eq!(id.target_cell(width), truncate(&id.target(), width));
                }
            }
        }
        assert_eq!(name_cell(12, None, 18), "12");
    }
}
