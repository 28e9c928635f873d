//! `gltf-resample paper`: the paper's numerical experiments, as docs/paper-notes.md reads
//! them.
//!
//! - **Table 1** (accuracy): 401 points (x = 0..400, random y); every 4th, 8th and 16th kept
//!   (101, 51, 26 points; the paper says 100, 50, 25); each subset interpolated as 2-D points
//!   (x, y) under the uniform parameterisation with bp, cm, cmp (and linear for reference) at
//!   ΔU = 0.1, 0.2, 0.01; the measure: for each of the 401 original points the output sample
//!   nearest in x, summing |y_original − y_sample|; averaged over 10 runs of fresh data.
//!   The other reading of the text (for each output sample the nearest original point) is
//!   computed too, since it is the one that grows with 1/ΔU.
//! - **Figures 1–3** (timing): fitting and sampling time against the number of points for
//!   cm, cmp and bp at ΔU = 0.1, 0.5, 0.01, each a median of repetitions. `bp-eq14` is blended
//!   parabolas evaluated literally by eq. 14 (two parabolas and a blend per sample, no
//!   tangents), the form whose speed the paper describes.

use std::time::Instant;

use serde::Serialize;

use crate::bake;
use crate::curve::methods::{by_name, Input, Method};
use crate::curve::Keys;
use crate::rng::SplitMix64;

/// The random y of the experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Data {
    /// A random walk: y_0 = 0, y_{k+1} = y_k + s_k with s_k uniform in [-1, 1).
    Walk,
    /// Independent y uniform in [0, 1).
    Uniform,
}

impl Data {
    /// The name on the command line (`walk`, `uniform`).
    pub fn name(self) -> &'static str {
        match self {
            Data::Walk => "walk",
            Data::Uniform => "uniform",
        }
    }
}

/// The experiments' parameters; [`Settings::paper`] gives the paper's own.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// Seed of the random data.
    pub seed: u64,
    /// How the random y values are drawn.
    pub data: Data,
    /// Points of the original series (101).
    pub original_points: usize,
    /// Decimations of Table 1: every k-th point kept.
    pub keep_every: Vec<usize>,
    /// ΔU of Table 1.
    pub accuracy_du: Vec<f64>,
    /// Random series averaged a cell.
    pub repetitions: usize,
    /// The measure's name, as docs/paper-notes.md reads it.
    pub measure: &'static str,
    /// Series sizes of Figures 1-3.
    pub timing_sizes: Vec<usize>,
    /// ΔU of Figures 1-3.
    pub timing_du: Vec<f64>,
    /// Timing repetitions a point (the median is kept).
    pub timing_repetitions: usize,
}

impl Settings {
    /// The paper's experiments as docs/paper-notes.md fixes them.
    pub fn paper(seed: u64, data: Data) -> Settings {
        Settings {
            seed,
            data,
            original_points: 401,
            keep_every: vec![4, 8, 16],
            accuracy_du: vec![0.1, 0.2, 0.01],
            repetitions: 10,
            measure:
                "sum over the 401 original points of |y - y of the output sample nearest in x|",
            timing_sizes: vec![100, 316, 1_000, 3_162, 10_000, 31_623, 100_000],
            timing_du: vec![0.1, 0.5, 0.01],
            timing_repetitions: 7,
        }
    }
}

impl Settings {
    /// Points kept when every `k`-th of the original points is kept (101, 51, 26).
    pub fn kept_points(&self, k: usize) -> usize {
        (self.original_points - 1) / k + 1
    }

    /// The paper's own Table 1 value for this cell, where it has one (bp, cm, cmp at its
    /// three ΔU; the paper labels the rows 100, 50, 25).
    pub fn paper_value(&self, k: usize, method: &str, du: f64) -> Option<f64> {
        let m = ACCURACY_METHODS[..3].iter().position(|&x| x == method)?;
        let d = self.accuracy_du.iter().take(3).position(|&x| x == du)?;
        let (_, row) = PAPER_TABLE_1
            .iter()
            .find(|(p, _)| *p == (self.original_points - 1) / k)?;
        Some(row[3 * m + d])
    }
}

/// One cell of Table 1.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyRow {
    /// Points kept (101, 51, 26).
    pub points: usize,
    /// Every k-th point kept.
    pub keep_every: usize,
    /// The method's name.
    pub method: String,
    /// The step ΔU.
    pub du: f64,
    /// The measure of docs/paper-notes.md, averaged over the repetitions.
    pub error: f64,
    /// The other reading: for each output sample the nearest original point.
    pub error_other_reading: f64,
}

/// One point of Figures 1–3.
#[derive(Clone, Debug, Serialize)]
pub struct TimingRow {
    /// Points of the series.
    pub points: usize,
    /// The method's name.
    pub method: String,
    /// The step ΔU.
    pub du: f64,
    /// Median wall time of fitting and sampling, seconds.
    pub seconds: f64,
    /// Samples produced.
    pub samples: usize,
}

/// Everything [`run`] measured.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Table 1's cells.
    pub accuracy: Vec<AccuracyRow>,
    /// The points of Figures 1-3.
    pub timing: Vec<TimingRow>,
    /// What was run.
    pub settings: Settings,
}

/// The paper's own Table 1: (points, [BP 0.1, 0.2, 0.01, CM 0.1, 0.2, 0.01, CMP 0.1, 0.2, 0.01]).
pub(crate) const PAPER_TABLE_1: [(usize, [f64; 9]); 3] = [
    (
        100,
        [
            287.48, 287.52, 287.14, 779.69, 833.48, 827.05, 806.18, 839.84, 843.14,
        ],
    ),
    (
        50,
        [
            420.00, 416.07, 414.48, 970.94, 943.12, 938.29, 981.15, 964.33, 950.99,
        ],
    ),
    (
        25,
        [
            606.23, 597.55, 593.32, 1103.73, 1063.40, 1007.26, 1079.75, 1042.22, 1017.31,
        ],
    ),
];

/// The methods of Table 1, in the paper's column order, and linear for reference.
pub(crate) const ACCURACY_METHODS: [&str; 4] = ["bp", "cm", "cmp", "linear"];
#[doc(hidden)]
/// The methods of Figures 1–3.
pub const TIMING_METHODS: [&str; 4] = ["cm", "cmp", "bp", "bp-eq14"];

#[doc(hidden)]
/// `n` points (x = k, y random) as interleaved (x, y).
pub fn random_points(rng: &mut SplitMix64, data: Data, n: usize) -> Vec<f64> {
    let mut y = 0.0;
    let mut out = Vec::with_capacity(2 * n);
    for k in 0..n {
        let v = match data {
            Data::Walk => {
                if k > 0 {
                    y += 2.0 * rng.next_f64() - 1.0;
                }
                y
            }
            Data::Uniform => rng.next_f64(),
        };
        out.extend([k as f64, v]);
    }
    out
}

/// Every `k`-th point of interleaved (x, y) points.
pub(crate) fn keep_every(points: &[f64], k: usize) -> Vec<f64> {
    points
        .chunks_exact(2)
        .step_by(k)
        .flatten()
        .copied()
        .collect()
}

/// Interpolates 2-D points with `method` at step ΔU; returns the samples as (x, y).
pub(crate) fn interpolate(points: &[f64], method: &dyn Method, du: f64) -> Vec<f64> {
    let n = points.len() / 2;
    let times: Vec<f64> = (0..n).map(|k| k as f64).collect();
    let curve = method
        .fit(&Input::series(&times, points, 2))
        .expect("point-series methods always fit");
    let mut out = Vec::with_capacity(2 * (1 + (n - 1) * bake::steps_per_segment(du)));
    bake::for_each_series_sample(&curve, du, |p| out.extend_from_slice(p));
    out
}

/// The Table 1 measure: for each original point, |y − y of the sample nearest in x|, summed.
/// Sample x values increase (the methods keep x monotone on equally spaced x).
pub(crate) fn nearest_sample_error(original: &[f64], samples: &[f64]) -> f64 {
    let xs: Vec<f64> = samples.chunks_exact(2).map(|p| p[0]).collect();
    original
        .chunks_exact(2)
        .map(|p| {
            let i = nearest(&xs, p[0]);
            (p[1] - samples[2 * i + 1]).abs()
        })
        .sum()
}

/// The other reading: for each sample, |y − y of the original point nearest in x|, summed.
pub(crate) fn nearest_original_error(original: &[f64], samples: &[f64]) -> f64 {
    let xs: Vec<f64> = original.chunks_exact(2).map(|p| p[0]).collect();
    samples
        .chunks_exact(2)
        .map(|p| (p[1] - original[2 * nearest(&xs, p[0]) + 1]).abs())
        .sum()
}

/// Index of the value in sorted `xs` nearest to `x`.
fn nearest(xs: &[f64], x: f64) -> usize {
    let i = xs.partition_point(|&v| v < x);
    if i == 0 {
        0
    } else if i == xs.len() || (x - xs[i - 1]) <= (xs[i] - x) {
        i - 1
    } else {
        i
    }
}

/// Table 1.
pub(crate) fn accuracy(settings: &Settings) -> Vec<AccuracyRow> {
    let mut rng = SplitMix64::new(settings.seed);
    let cells = settings.keep_every.len() * ACCURACY_METHODS.len() * settings.accuracy_du.len();
    let mut sums = vec![(0.0, 0.0); cells];
    for _ in 0..settings.repetitions {
        let original = random_points(&mut rng, settings.data, settings.original_points);
        let mut cell = 0;
        for &k in &settings.keep_every {
            let kept = keep_every(&original, k);
            for name in ACCURACY_METHODS {
                let method = by_name(name).expect("registered");
                for &du in &settings.accuracy_du {
                    let samples = interpolate(&kept, method, du);
                    sums[cell].0 += nearest_sample_error(&original, &samples);
                    sums[cell].1 += nearest_original_error(&original, &samples);
                    cell += 1;
                }
            }
        }
    }
    let reps = settings.repetitions as f64;
    let mut rows = Vec::with_capacity(cells);
    let mut cell = 0;
    for &k in &settings.keep_every {
        for name in ACCURACY_METHODS {
            for &du in &settings.accuracy_du {
                rows.push(AccuracyRow {
                    points: settings.kept_points(k),
                    keep_every: k,
                    method: name.to_string(),
                    du,
                    error: sums[cell].0 / reps,
                    error_other_reading: sums[cell].1 / reps,
                });
                cell += 1;
            }
        }
    }
    rows
}

/// Blended parabolas evaluated literally by eq. 14 on 2-D points at step ΔU, into `out`:
/// per sample two parabolas and their blend, no tangents.
pub(crate) fn bp_eq14(points: &[f64], du: f64, out: &mut Vec<f64>) {
    let n = points.len() / 2;
    let p = |k: usize, c: usize| points[2 * k + c];
    // R_j(w) with R_j(0) = P_j, R_j(0.5) = P_{j+1}, R_j(1) = P_{j+2} (Lagrange on 0, ½, 1).
    let r = |j: usize, w: f64, c: usize| {
        let l0 = 2.0 * (w - 0.5) * (w - 1.0);
        let l1 = -4.0 * w * (w - 1.0);
        let l2 = 2.0 * w * (w - 0.5);
        l0 * p(j, c) + l1 * p(j + 1, c) + l2 * p(j + 2, c)
    };
    let us = bake::rule::interior_parameters(du);
    out.clear();
    out.extend([p(0, 0), p(0, 1)]);
    for seg in 0..n - 1 {
        for &u in &us {
            for c in 0..2 {
                let v = if n == 2 {
                    (1.0 - u) * p(seg, c) + u * p(seg + 1, c)
                } else if seg == 0 {
                    r(0, u / 2.0, c)
                } else if seg == n - 2 {
                    r(n - 3, 0.5 + u / 2.0, c)
                } else {
                    (1.0 - u) * r(seg - 1, 0.5 + u / 2.0, c) + u * r(seg, u / 2.0, c)
                };
                out.push(v);
            }
        }
        out.extend([p(seg + 1, 0), p(seg + 1, 1)]);
    }
}

#[doc(hidden)]
/// Seconds to fit and sample `points` with `method` (median of `reps` after one warm-up),
/// and the number of samples.
pub fn time_one(points: &[f64], method: &str, du: f64, reps: usize) -> (f64, usize) {
    let n = points.len() / 2;
    let times: Vec<f64> = (0..n).map(|k| k as f64).collect();
    let mut out = Vec::with_capacity(2 * (1 + (n - 1) * bake::steps_per_segment(du)));
    let mut run = || {
        out.clear();
        let start = Instant::now();
        if method == "bp-eq14" {
            bp_eq14(points, du, &mut out);
        } else {
            let m = by_name(method).expect("registered");
            let keys = Keys::new(&times, points, 2);
            let curve = m
                .fit(&Input::series(keys.times, keys.values, 2))
                .expect("fits");
            bake::for_each_series_sample(&curve, du, |p| out.extend_from_slice(p));
        }
        std::hint::black_box(&out);
        start.elapsed().as_secs_f64()
    };
    run();
    let mut t: Vec<f64> = (0..reps.max(1)).map(|_| run()).collect();
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], out.len() / 2)
}

/// Figures 1–3.
pub(crate) fn timing(settings: &Settings) -> Vec<TimingRow> {
    let mut rng = SplitMix64::new(settings.seed ^ 0x5EED);
    let mut rows = Vec::new();
    for &size in &settings.timing_sizes {
        let points = random_points(&mut rng, settings.data, size);
        for &du in &settings.timing_du {
            for method in TIMING_METHODS {
                let (seconds, samples) = time_one(&points, method, du, settings.timing_repetitions);
                rows.push(TimingRow {
                    points: size,
                    method: method.to_string(),
                    du,
                    seconds,
                    samples,
                });
            }
        }
    }
    rows
}

/// Runs both experiments.
pub fn run(settings: Settings) -> Results {
    Results {
        accuracy: accuracy(&settings),
        timing: timing(&settings),
        settings,
    }
}

/// A Markdown table's header and rule: the `fixed` columns, then one per `columns` item.
fn markdown_header(fixed: &[&str], columns: impl Iterator<Item = String>) -> String {
    let names: Vec<String> = fixed.iter().map(|c| c.to_string()).chain(columns).collect();
    format!(
        "| {} |\n{}|\n",
        names.join(" | "),
        "|---".repeat(names.len())
    )
}

/// Table 1 as Markdown: ours beside the paper's.
pub fn table1_markdown(results: &Results) -> String {
    let s = &results.settings;
    let mut md = format!(
        "Average over {} runs of the sum, over the {} original points, of |y − y of the output \
         sample nearest in x|; random data: {} (seed {}). In brackets: the paper's value.\n\n",
        s.repetitions,
        s.original_points,
        s.data.name(),
        s.seed
    );
    md.push_str(&markdown_header(
        &["points", "method"],
        s.accuracy_du.iter().map(|du| format!("ΔU={du}")),
    ));
    for &k in &s.keep_every {
        for name in ACCURACY_METHODS {
            md.push_str(&format!("| {} | {name} |", s.kept_points(k)));
            for &du in &s.accuracy_du {
                let row = results
                    .accuracy
                    .iter()
                    .find(|r| r.keep_every == k && r.method == name && r.du == du)
                    .expect("every cell computed");
                let paper = s
                    .paper_value(k, name, du)
                    .map(|v| format!(" ({v:.2})"))
                    .unwrap_or_default();
                md.push_str(&format!(" {:.2}{paper} |", row.error));
            }
            md.push('\n');
        }
    }
    md
}

/// Table 1 as CSV.
pub fn table1_csv(results: &Results) -> String {
    let mut csv = String::from("points,keep_every,method,du,error,error_other_reading,paper\n");
    for r in &results.accuracy {
        let paper = results
            .settings
            .paper_value(r.keep_every, &r.method, r.du)
            .map(|v| v.to_string())
            .unwrap_or_default();
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            r.points, r.keep_every, r.method, r.du, r.error, r.error_other_reading, paper
        ));
    }
    csv
}

/// Timing as Markdown: nanoseconds per point for each size.
pub fn timing_markdown(results: &Results) -> String {
    let s = &results.settings;
    let mut md = String::from(
        "Median time to fit and sample, in nanoseconds per input point (per output sample in brackets).\n\n",
    );
    md.push_str(&markdown_header(
        &["ΔU", "method"],
        s.timing_sizes.iter().map(|n| n.to_string()),
    ));
    for &du in &s.timing_du {
        for method in TIMING_METHODS {
            md.push_str(&format!("| {du} | {method} |"));
            for &size in &s.timing_sizes {
                let r = results
                    .timing
                    .iter()
                    .find(|r| r.points == size && r.du == du && r.method == method)
                    .expect("every cell computed");
                md.push_str(&format!(
                    " {:.1} ({:.2}) |",
                    r.seconds * 1e9 / size as f64,
                    r.seconds * 1e9 / r.samples as f64
                ));
            }
            md.push('\n');
        }
    }
    md
}

/// Figures 1-3's points as CSV.
pub fn timing_csv(results: &Results) -> String {
    let mut csv = String::from("points,method,du,seconds,samples\n");
    for r in &results.timing {
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            r.points, r.method, r.du, r.seconds, r.samples
        ));
    }
    csv
}

/// The figures: timing against points (log-log), one per ΔU, and the paper's Fig. 4–6, the
/// first 20 original points of one run with each method's curve, one per kept-point count.
/// Returns (file name, SVG).
pub fn figures(results: &Results) -> Result<Vec<(String, String)>, String> {
    use crate::lab::plot::{Chart, Series, Style};
    let s = &results.settings;
    let mut out = Vec::new();
    for &du in &s.timing_du {
        let series = TIMING_METHODS
            .iter()
            .map(|m| Series {
                label: m.to_string(),
                points: results
                    .timing
                    .iter()
                    .filter(|r| r.du == du && r.method == *m)
                    .map(|r| (r.points as f64, r.seconds))
                    .collect(),
                style: Style::Line,
            })
            .collect();
        let title = format!(
            "Computation time against points, ΔU = {du} (median of {})",
            s.timing_repetitions
        );
        let chart = Chart {
            title: &title,
            x_label: "points",
            y_label: "seconds",
            log_x: true,
            log_y: true,
            series,
        };
        out.push((format!("timing-du{du}.svg"), chart.svg(720, 460)?));
    }
    let mut rng = SplitMix64::new(s.seed);
    let original = random_points(&mut rng, s.data, s.original_points);
    for &k in &s.keep_every {
        let kept = keep_every(&original, k);
        let shown = 20 * k; // the paper shows the first 20 points of each subset
        let in_view = |p: &&[f64]| p[0] <= shown as f64;
        let mut series = vec![
            Series {
                label: "original".into(),
                points: original
                    .chunks_exact(2)
                    .filter(in_view)
                    .map(|p| (p[0], p[1]))
                    .collect(),
                style: Style::Dots,
            },
            Series {
                label: format!("kept (every {k}th)"),
                points: kept
                    .chunks_exact(2)
                    .filter(in_view)
                    .map(|p| (p[0], p[1]))
                    .collect(),
                style: Style::Markers,
            },
        ];
        for name in ["bp", "cm", "cmp"] {
            let samples = interpolate(&kept, by_name(name).expect("registered"), 0.1);
            series.push(Series {
                label: name.to_string(),
                points: samples
                    .chunks_exact(2)
                    .filter(in_view)
                    .map(|p| (p[0], p[1]))
                    .collect(),
                style: Style::Line,
            });
        }
        let points = s.kept_points(k);
        let title = format!(
            "Accuracy, {points} points (every {k}th of {}), first 20, ΔU = 0.1",
            s.original_points
        );
        let chart = Chart {
            title: &title,
            x_label: "x",
            y_label: "y",
            log_x: false,
            log_y: false,
            series,
        };
        out.push((format!("accuracy-{points}.svg"), chart.svg(720, 460)?));
    }
    Ok(out)
}

/// How time per point changes from the smallest to the largest size, per method and ΔU:
/// (method, ΔU, time per point at the largest size / at the smallest). 1 is linear time.
pub fn scaling(results: &Results) -> Vec<(String, f64, f64)> {
    let s = &results.settings;
    let (small, large) = (s.timing_sizes[0], s.timing_sizes[s.timing_sizes.len() - 1]);
    let mut out = Vec::new();
    for &du in &s.timing_du {
        for m in TIMING_METHODS {
            let per_point = |size: usize| {
                results
                    .timing
                    .iter()
                    .find(|r| r.points == size && r.du == du && r.method == m)
                    .map_or(f64::NAN, |r| r.seconds / size as f64)
            };
            out.push((m.to_string(), du, per_point(large) / per_point(small)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quick() -> Settings {
        Settings {
            repetitions: 4,
            timing_sizes: vec![50, 500],
            timing_repetitions: 1,
            ..Settings::paper(1, Data::Walk)
        }
    }

    #[test]
    fn nearest_picks_the_closer_neighbour() {
        let xs = [0.0, 1.0, 2.0, 4.0];
        assert_eq!(nearest(&xs, -1.0), 0);
        assert_eq!(nearest(&xs, 1.4), 1);
        assert_eq!(nearest(&xs, 1.6), 2);
        assert_eq!(nearest(&xs, 3.5), 3);
        assert_eq!(nearest(&xs, 9.0), 3);
    }

    #[test]
    fn eq14_evaluated_literally_equals_the_bp_method() {
        let mut rng = SplitMix64::new(3);
        let points = random_points(&mut rng, Data::Walk, 30);
        let mut literal = Vec::new();
        bp_eq14(&points, 0.1, &mut literal);
        let method = interpolate(&points, by_name("bp").unwrap(), 0.1);
        assert_eq!(literal.len(), method.len());
        for (a, b) in literal.iter().zip(&method) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn table_1_properties_hold() {
        let rows = accuracy(&quick());
        let get = |k: usize, m: &str, du: f64| {
            rows.iter()
                .find(|r| r.keep_every == k && r.method == m && r.du == du)
                .unwrap()
                .error
        };
        for m in ACCURACY_METHODS {
            // Fewer kept points, larger errors.
            for du in [0.1, 0.2, 0.01] {
                assert!(
                    get(4, m, du) < get(8, m, du) && get(8, m, du) < get(16, m, du),
                    "{m} {du}"
                );
            }
            // ΔU changes the measure little (the paper's first conclusion): within 15 %.
            for k in [4, 8, 16] {
                let (a, b) = (get(k, m, 0.1), get(k, m, 0.01));
                assert!((a - b).abs() < 0.15 * a, "{m} every {k}: {a} vs {b}");
            }
        }
        // The other reading grows with the number of samples, i.e. with 1/ΔU.
        let other = |du: f64| {
            rows.iter()
                .find(|r| r.keep_every == 4 && r.method == "cm" && r.du == du)
                .unwrap()
                .error_other_reading
        };
        assert!(other(0.01) > 5.0 * other(0.1));
    }

    #[test]
    fn timing_rows_cover_every_size_method_and_step() {
        let s = quick();
        let rows = timing(&s);
        assert_eq!(rows.len(), 2 * 3 * TIMING_METHODS.len());
        assert!(rows.iter().all(|r| r.seconds > 0.0 && r.samples > r.points));
    }
}
