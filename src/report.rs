//! Stage 5c: the report of what a run did and what it cost.
//!
//! The JSON field names are a contract, documented in the README ("Report schema"); add
//! fields, never rename them.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::Serialize;

use crate::measure::ErrorStats;
use crate::methods::Ends;
use crate::pipeline::Steps;
use crate::track::{Interpolation, Location, Path};

/// The units errors of a path are measured in.
pub fn units(path: Path) -> &'static str {
    match path {
        Path::Translation => "scene units",
        Path::Rotation => "degrees",
        Path::Scale => "ratio",
        Path::Weights => "weight",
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
    pub paths: Vec<Path>,
    pub ends: Ends,
    pub steps: Steps,
}

/// Which channel a row is about.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelId {
    pub animation: usize,
    pub animation_name: Option<String>,
    pub channel: usize,
    pub node: usize,
    pub node_name: Option<String>,
    pub path: Path,
    pub source_interpolation: Interpolation,
}

impl ChannelId {
    pub fn new(location: &Location, interpolation: Interpolation) -> Self {
        ChannelId {
            animation: location.animation,
            animation_name: location.animation_name.clone(),
            channel: location.channel,
            node: location.node,
            node_name: location.node_name.clone(),
            path: location.path,
            source_interpolation: interpolation,
        }
    }
}

/// One resampled channel.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelReport {
    #[serde(flatten)]
    pub id: ChannelId,
    pub method: String,
    /// The end condition applied (`auto` resolved), or `null` for a method without one.
    pub ends: Option<Ends>,
    pub keys_in: usize,
    pub keys_out: usize,
    /// First and last key time, seconds.
    pub start: f64,
    pub end: f64,
    pub units: &'static str,
    pub baking_error: ErrorStats,
    pub deviation_from_source: ErrorStats,
}

/// A channel within `--paths` that was carried over unchanged, and why.
#[derive(Clone, Debug, Serialize)]
pub struct SkippedChannel {
    #[serde(flatten)]
    pub id: ChannelId,
    pub keys: usize,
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

#[derive(Clone, Debug, Serialize)]
pub struct Totals {
    pub channels_resampled: usize,
    pub channels_skipped: usize,
    /// Channels outside `--paths`, carried over unchanged.
    pub channels_untouched: usize,
    pub keys_in: usize,
    pub keys_out: usize,
    pub by_path: BTreeMap<Path, PathTotals>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub tool: Tool,
    pub input: FileSize,
    pub output: FileSize,
    pub options: Settings,
    pub channels: Vec<ChannelReport>,
    pub skipped: Vec<SkippedChannel>,
    pub totals: Totals,
}

fn combine(parts: impl Iterator<Item = (ErrorStats, f64)>) -> ErrorStats {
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
    pub fn new(channels: &[ChannelReport], skipped: usize, untouched: usize) -> Totals {
        let mut by_path = BTreeMap::new();
        for path in Path::ALL {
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

fn name_of(index: usize, name: &Option<String>) -> String {
    match name {
        Some(n) => format!("{index} {n}"),
        None => index.to_string(),
    }
}

impl Report {
    /// The short table printed on stderr: channels (the worst ones when there are many),
    /// skips, and totals per path.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let o = &self.options;
        let step = match (o.du, o.fps) {
            (Some(du), _) => format!("ΔU {du}"),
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
                truncate(&name_of(c.id.animation, &c.id.animation_name), 18),
                c.id.channel,
                truncate(&name_of(c.id.node, &c.id.node_name), 22),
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
            "size {} -> {}",
            human_bytes(self.input.bytes),
            human_bytes(self.output.bytes)
        );
        s
    }
}

fn truncate(s: &str, width: usize) -> String {
    if s.chars().count() <= width {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(width - 1).collect();
        t.push('…');
        t
    }
}
