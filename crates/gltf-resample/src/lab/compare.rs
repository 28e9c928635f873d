//! `gltf-resample compare`: the paper's accuracy protocol on real channels.
//!
//! For each channel in `--paths` and each method, keep every k-th key (and always the last,
//! so the time range stays covered), rebuild the curve from the kept keys, and measure it
//! against the original animation (the source's own interpolation of all keys): at the
//! dropped keys (mean, the paper's measure per key) and densely over time (rms and max, as
//! `measure` defines them), in the channel's units. Also the time the method takes
//! to fit the kept keys and sample them at ΔU = 0.1, per output sample: one warm-up, then the
//! median of the repetitions.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use crate::asset::load::Asset;
use crate::asset::track::{self, Interpolation, Tangents, TargetPath, Track};
use crate::bake::{self, Rule};
use crate::curve::methods::{fitted_track, Ends, Input, Method, SourceInterpolation};
use crate::curve::Curve;
use crate::error::Result;
use crate::lab::plot::{Chart, Series, Style};
use crate::measure::{self, Accumulator};

/// What to compare.
pub struct Options {
    /// The animated properties whose channels are compared.
    pub paths: Vec<TargetPath>,
    /// The methods, in the table's order.
    pub methods: Vec<&'static dyn Method>,
    /// Decimations: each keeps every k-th key (and the last).
    pub keep_every: Vec<usize>,
    /// End condition of the tangent-deriving methods.
    pub ends: Ends,
    /// Timing repetitions per channel (the median is reported).
    pub repetitions: usize,
}

/// One line of the ranking: a method at one decimation on all channels of one path.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The animated property.
    pub path: TargetPath,
    /// The method's name.
    pub method: String,
    /// The decimation: every k-th key kept.
    pub keep_every: usize,
    /// Mean difference at the dropped keys.
    pub error: f64,
    /// Root mean square over time, against the original curve.
    pub rms_error: f64,
    /// Largest difference over time.
    pub max_error: f64,
    /// Median time to fit and sample at ΔU = 0.1, nanoseconds per output sample.
    pub ns_per_sample: f64,
    /// Channels measured.
    pub channels: usize,
    /// Units of the errors.
    pub units: &'static str,
}

/// The settings a comparison ran with, as its JSON records them.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// The animated properties compared.
    pub paths: Vec<TargetPath>,
    /// The methods' names.
    pub methods: Vec<String>,
    /// The decimations.
    pub keep_every: Vec<usize>,
    /// The end condition.
    pub ends: Ends,
    /// Timing repetitions per channel.
    pub repetitions: usize,
    /// ΔU of the timed bakes.
    pub timing_du: f64,
}

/// The result of [`compare`]: the ranked rows, and the plots of the HTML page.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The compared file.
    pub file: String,
    /// One row per path, decimation and method.
    pub rows: Vec<Row>,
    /// What was asked.
    pub settings: Settings,
    /// Channels in `--paths` that were not compared, and why.
    pub skipped: Vec<String>,
    /// SVG plots for the HTML page.
    #[serde(skip)]
    pub plots: Vec<String>,
}

/// What one (method, decimation) measured on one channel.
#[derive(Default)]
struct Tally {
    dropped_sum: f64,
    dropped: usize,
    dense: Accumulator,
    nanos: f64,
    samples: usize,
    channels: usize,
}

/// The keys of `track` at `indices`.
fn subset(track: &Track, indices: &[usize]) -> Track {
    let dim = track.dim;
    let pick = |v: &[f64]| {
        indices
            .iter()
            .flat_map(|&k| v[k * dim..(k + 1) * dim].iter().copied())
            .collect()
    };
    Track {
        location: track.location.clone(),
        interpolation: track.interpolation,
        times: indices.iter().map(|&k| track.times[k]).collect(),
        values: pick(&track.values),
        dim,
        tangents: track.tangents.as_ref().map(|t| Tangents {
            incoming: pick(&t.incoming),
            outgoing: pick(&t.outgoing),
        }),
    }
}

/// Every k-th key index, and the last.
pub(crate) fn kept_indices(n: usize, k: usize) -> Vec<usize> {
    let mut kept: Vec<usize> = (0..n).step_by(k).collect();
    if kept.last() != Some(&(n - 1)) {
        kept.push(n - 1);
    }
    kept
}

fn applies(method: &dyn Method, track: &Track) -> bool {
    method.name() != "hermite" || track.interpolation == Interpolation::CubicSpline
}

/// The channel's curve from `kept` keys with `method`, as `resample` would fit it.
/// One channel at one decimation: all its keys, their source curve, the keys kept and the
/// indices of those dropped.
struct Decimation<'a> {
    full: &'a Track,
    source: &'a Curve<'a>,
    kept: Track,
    dropped: Vec<usize>,
}

fn fit_and_measure(
    method: &dyn Method,
    decimation: &Decimation<'_>,
    ends: Ends,
    repetitions: usize,
    tally: &mut Tally,
) -> Result<()> {
    let Decimation {
        full,
        source,
        kept,
        dropped,
    } = decimation;
    let path = full.location.path;
    let fitted = fitted_track(method, kept);
    let input = Input::from_track(&fitted, ends);
    let curve = method.fit(&input)?;
    let dim = full.dim;
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    for &j in dropped.iter() {
        curve.eval(full.times[j], &mut a);
        tally.dropped_sum += measure::difference(path, &a, full.value(j));
    }
    tally.dropped += dropped.len();
    for seg in 0..full.len() - 1 {
        let (t0, h) = (full.times[seg], full.times[seg + 1] - full.times[seg]);
        tally.dense.add_interval(h, measure::SUBDIVISIONS, |u| {
            curve.eval(t0 + u * h, &mut a);
            source.eval_segment(seg, u, &mut b);
            measure::difference_squared(path, &a, &b)
        });
    }
    let run = || {
        let start = Instant::now();
        let curve = method.fit(&input).expect("fitted once already");
        let samples = bake::bake(&curve, Rule::Du(0.1), &kept.values);
        std::hint::black_box(&samples);
        (start.elapsed().as_nanos() as f64, samples.len())
    };
    run();
    let mut times: Vec<(f64, usize)> = (0..repetitions.max(1)).map(|_| run()).collect();
    times.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (nanos, samples) = times[times.len() / 2];
    tally.nanos += nanos;
    tally.samples += samples;
    tally.channels += 1;
    Ok(())
}

/// Runs the comparison on `asset`.
pub fn compare(asset: &Asset, options: &Options) -> Result<Comparison> {
    let mut tallies: BTreeMap<(TargetPath, usize, usize), Tally> = BTreeMap::new();
    let mut skipped = Vec::new();
    let mut plot_candidates: BTreeMap<TargetPath, Track> = BTreeMap::new();
    for location in track::channels(asset) {
        if !options.paths.contains(&location.path) {
            continue;
        }
        let full = track::read(asset, location)?;
        if full.interpolation == Interpolation::Step || full.len() < 3 {
            skipped.push(format!(
                "{}: {} with {} keys",
                full.location,
                full.interpolation.name(),
                full.len()
            ));
            continue;
        }
        // The original animation every rebuilt curve is measured against.
        let source = SourceInterpolation.fit(&Input::from_track(&full, Ends::Paper))?;
        for (ki, &k) in options.keep_every.iter().enumerate() {
            let kept_idx = kept_indices(full.len(), k);
            let mut is_kept = vec![false; full.len()];
            kept_idx.iter().for_each(|&i| is_kept[i] = true);
            let dropped: Vec<usize> = (0..full.len()).filter(|&i| !is_kept[i]).collect();
            if dropped.is_empty() {
                continue;
            }
            let decimation = Decimation {
                full: &full,
                source: &source,
                kept: subset(&full, &kept_idx),
                dropped,
            };
            for (mi, &method) in options.methods.iter().enumerate() {
                if !applies(method, &full) {
                    continue;
                }
                let tally = tallies.entry((full.location.path, ki, mi)).or_default();
                fit_and_measure(
                    method,
                    &decimation,
                    options.ends,
                    options.repetitions,
                    tally,
                )
                .map_err(|e| e.at(&full.location))?;
            }
        }
        let best = plot_candidates
            .get(&full.location.path)
            .map_or(0, |t| t.len());
        if full.len() > best {
            plot_candidates.insert(full.location.path, full);
        }
    }
    let mut rows: Vec<Row> = tallies
        .into_iter()
        .map(|((path, ki, mi), t)| {
            let dense = t.dense.finish();
            Row {
                path,
                method: options.methods[mi].name().to_string(),
                keep_every: options.keep_every[ki],
                error: t.dropped_sum / t.dropped.max(1) as f64,
                rms_error: dense.rms,
                max_error: dense.max,
                ns_per_sample: t.nanos / t.samples.max(1) as f64,
                channels: t.channels,
                units: crate::run::report::units(path),
            }
        })
        .collect();
    rows.sort_by(|a, b| {
        (a.path, a.keep_every)
            .cmp(&(b.path, b.keep_every))
            .then(a.error.total_cmp(&b.error))
    });
    let plots = plot_candidates
        .values()
        .map(|t| channel_plot(t, options))
        .collect::<Result<Vec<_>>>()?;
    Ok(Comparison {
        file: asset.path.display().to_string(),
        rows,
        settings: Settings {
            paths: options.paths.clone(),
            methods: options
                .methods
                .iter()
                .map(|m| m.name().to_string())
                .collect(),
            keep_every: options.keep_every.clone(),
            ends: options.ends,
            repetitions: options.repetitions,
            timing_du: 0.1,
        },
        skipped,
        plots,
    })
}

/// An SVG plot of one channel: its keys, the kept keys at the first decimation, and each
/// method's curve rebuilt from them, for the component that moves most, over at most the
/// first 40 keys.
fn channel_plot(full: &Track, options: &Options) -> Result<String> {
    let k = options.keep_every[0];
    let dim = full.dim;
    let component = (0..dim)
        .max_by(|&a, &b| {
            let range = |c: usize| {
                let col = full.values.iter().skip(c).step_by(dim);
                col.clone().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
                    - col.fold(f64::INFINITY, |m, &v| m.min(v))
            };
            range(a).total_cmp(&range(b))
        })
        .unwrap_or(0);
    let shown = full.len().min(40);
    let end = full.times[shown - 1];
    let kept_idx = kept_indices(full.len(), k);
    let kept = subset(full, &kept_idx);
    let mut series = vec![
        Series {
            label: "original keys".into(),
            points: (0..shown)
                .map(|j| (full.times[j], full.value(j)[component]))
                .collect(),
            style: Style::Dots,
        },
        Series {
            label: format!("kept (every {k})"),
            points: kept_idx
                .iter()
                .filter(|&&j| j < shown)
                .map(|&j| (full.times[j], full.value(j)[component]))
                .collect(),
            style: Style::Markers,
        },
    ];
    let mut v = vec![0.0; dim];
    for &method in &options.methods {
        if !applies(method, full) {
            continue;
        }
        let fitted = fitted_track(method, &kept);
        let curve = method.fit(&Input::from_track(&fitted, options.ends))?;
        let steps = 400;
        let t0 = full.times[0];
        let points = (0..=steps)
            .map(|i| {
                let t = t0 + (end - t0) * i as f64 / steps as f64;
                curve.eval(t, &mut v);
                (t, v[component])
            })
            .collect();
        series.push(Series {
            label: method.name().to_string(),
            points,
            style: Style::Line,
        });
    }
    let title = format!("{}, component {component}", full.location);
    let chart = Chart {
        title: &title,
        x_label: "time (s)",
        y_label: full.location.path.name(),
        log_x: false,
        log_y: false,
        series,
    };
    chart
        .svg(900, 420)
        .map_err(|e| crate::Error::new(crate::ErrorKind::Io(std::io::Error::other(e))))
}

/// `x` for people: three significant digits, as a plain decimal from 0.001 to 99 999
/// (`0.0870`, `1.72`, `123`), in scientific notation beyond (`1.23e-5`).
fn for_people(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if (-3.0..5.0).contains(&magnitude) {
        let decimals = (2.0 - magnitude).max(0.0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}

/// `k` as an English ordinal: 1st, 2nd, 3rd, 4th, 11th, 12th, 13th, 21st, ...
fn ordinal(k: usize) -> String {
    let suffix = match (k % 10, k % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{k}{suffix}")
}

impl Comparison {
    /// The ranked tables, one per path and decimation.
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: each method rebuilt from every k-th key, measured against the original",
            self.file
        );
        let mut last = None;
        for r in &self.rows {
            if last != Some((r.path, r.keep_every)) {
                if last.map(|(p, _)| p) != Some(r.path) {
                    let _ = writeln!(s, "\n{} ({} channels, {})", r.path, r.channels, r.units);
                }
                let _ = writeln!(
                    s,
                    "  keep every {}:\n    {:>4} {:<12} {:>12} {:>12} {:>12} {:>10}",
                    r.keep_every, "rank", "method", "mean@dropped", "rms", "max", "ns/sample"
                );
                last = Some((r.path, r.keep_every));
            }
            let rank = self
                .rows
                .iter()
                .filter(|o| o.path == r.path && o.keep_every == r.keep_every && o.error < r.error)
                .count()
                + 1;
            let _ = writeln!(
                s,
                "    {:>4} {:<12} {:>12} {:>12} {:>12} {:>10.1}",
                rank,
                r.method,
                for_people(r.error),
                for_people(r.rms_error),
                for_people(r.max_error),
                r.ns_per_sample
            );
        }
        if !self.skipped.is_empty() {
            let _ = writeln!(s, "\nnot compared: {}", self.skipped.join("; "));
        }
        s
    }

    /// A self-contained HTML page: the tables and the plots.
    pub fn html(&self) -> String {
        let mut h = String::from(
            "<!doctype html><html><head><meta charset=\"utf-8\"><title>gltf-resample compare</title>\
             <style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}\
             table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}\
             th{background:#f4f4f4}td:nth-child(2){text-align:left}figure{margin:1em 0}</style></head><body>",
        );
        h.push_str(&self.html_section());
        h.push_str("</body></html>\n");
        h
    }

    /// The tables and the plots, as a part of a page (the `view` page holds them under the
    /// file playing).
    pub fn html_section(&self) -> String {
        let esc = |t: &str| {
            t.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
        };
        let mut h = format!("<h1>Methods compared on {}</h1>", esc(&self.file));
        h.push_str(&format!(
            "<p>Each method rebuilt each channel from every k-th key (and the last); errors against \
             the original animation: the mean at the dropped keys, and the rms and max over time, in \
             the channel's units. Time: fitting and sampling at ΔU = {}, median of {} runs, per output \
             sample. End condition: {}.</p>",
            self.settings.timing_du,
            self.settings.repetitions,
            self.settings.ends.name()
        ));
        let mut groups: Vec<(TargetPath, usize)> =
            self.rows.iter().map(|r| (r.path, r.keep_every)).collect();
        groups.dedup();
        for (path, k) in groups {
            let rows: Vec<&Row> = self
                .rows
                .iter()
                .filter(|r| r.path == path && r.keep_every == k)
                .collect();
            h.push_str(&format!(
                "<h2>{path}, every {} key kept ({} channels, {})</h2><table><tr><th>rank</th><th>method</th>\
                 <th>mean at dropped keys</th><th>rms</th><th>max</th><th>ns / sample</th></tr>",
                ordinal(k),
                rows[0].channels,
                rows[0].units
            ));
            for (i, r) in rows.iter().enumerate() {
                h.push_str(&format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td></tr>",
                    i + 1,
                    r.method,
                    for_people(r.error),
                    for_people(r.rms_error),
                    for_people(r.max_error),
                    r.ns_per_sample
                ));
            }
            h.push_str("</table>");
        }
        h.push_str("<h2>Representative channels</h2>");
        for svg in &self.plots {
            h.push_str("<figure>");
            h.push_str(svg);
            h.push_str("</figure>");
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_ordinals_read_as_people_write_them() {
        assert_eq!(for_people(8.6955e-2), "0.0870");
        assert_eq!(for_people(1.7166), "1.72");
        assert_eq!(for_people(123.4), "123");
        assert_eq!(for_people(0.0012345), "0.00123");
        assert_eq!(for_people(1.2345e-5), "1.23e-5");
        assert_eq!(for_people(0.0), "0");
        let names: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 23, 101, 111]
            .map(ordinal)
            .to_vec();
        assert_eq!(
            names,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "23rd",
                "101st", "111th"
            ]
        );
    }

    #[test]
    fn kept_indices_cover_the_ends() {
        assert_eq!(kept_indices(9, 4), vec![0, 4, 8]);
        assert_eq!(kept_indices(10, 4), vec![0, 4, 8, 9]);
        assert_eq!(kept_indices(3, 8), vec![0, 2]);
    }
}
