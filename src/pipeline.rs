//! The whole `resample` job: load → tracks → curve → samples → write and report.
//!
//! [`run`] does all the work in memory and writes nothing; [`Resampled::commit`] then puts
//! every file in place atomically, so a failed run leaves no partial output.

use std::path::{Path as FsPath, PathBuf};

use rayon::prelude::*;

use crate::curve::{Curve, Shape};
use crate::error::{Error, ErrorKind, Result};
use crate::load::Asset;
use crate::measure;
use crate::measure::ErrorStats;
use crate::methods::{fitted_track, Ends, Input, Method, SourceInterpolation};
use crate::report::{
    self, ChannelId, ChannelReport, FileSize, Report, Settings, SkippedChannel, Totals,
};
use crate::sampling::{self, Rule, Samples};
use crate::track::{self, Interpolation, Location, Path, Track};
use crate::write::{self, BakedChannel, Container};

/// What to do with STEP channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Steps {
    /// Carry them over unchanged (re-interpolating an intended jump destroys it).
    Keep,
    /// Bake them to LINEAR with their jumps kept ([`sampling::bake_step`]).
    Bake,
}

/// What to do.
pub struct Options {
    pub method: &'static dyn Method,
    /// Where to sample: `--du` or `--fps`.
    pub rule: Rule,
    /// The animated properties to resample; other channels are carried over unchanged.
    pub paths: Vec<Path>,
    /// End condition of the tangent-deriving methods (`auto` decides per channel).
    pub ends: Ends,
    pub steps: Steps,
    /// Carry channels with invalid animation data over unchanged (listed under `skipped`,
    /// with the reason) instead of failing.
    pub skip_invalid: bool,
}

/// A file to write.
pub struct OutputFile {
    pub path: PathBuf,
    pub bytes: Vec<u8>,
}

impl OutputFile {
    /// `value` as pretty-printed JSON with a final newline.
    pub fn json(path: &FsPath, value: &impl serde::Serialize) -> OutputFile {
        let mut bytes = serde_json::to_vec_pretty(value).expect("reports serialize");
        bytes.push(b'\n');
        OutputFile {
            path: path.to_path_buf(),
            bytes,
        }
    }
}

/// The result of a run, not yet written.
pub struct Resampled {
    pub report: Report,
    pub files: Vec<OutputFile>,
}

impl Resampled {
    /// Writes the output files (and `extra` ones, such as the report) atomically.
    pub fn commit(self, extra: Vec<OutputFile>) -> Result<Report> {
        let files: Vec<OutputFile> = self.files.into_iter().chain(extra).collect();
        crate::atomic::write_all(&files)?;
        Ok(self.report)
    }
}

const STEP_REASON: &str = "STEP holds each key until the next; re-interpolating it would smear \
     its jumps, so it is carried over unchanged (--steps bake bakes it with its jumps kept)";
const SINGLE_KEY_REASON: &str = "a single key: nothing to interpolate, carried over unchanged";

/// The container an output path asks for, by its extension.
pub fn container_for(output: &FsPath) -> Result<Container> {
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("glb") => Ok(Container::Glb),
        Some("gltf") => {
            let stem = output
                .file_stem()
                .and_then(|s| s.to_str())
                .ok_or_else(|| Error::request("output file name is not valid UTF-8"))?;
            Ok(Container::Gltf {
                bin_uri: percent_encode(&format!("{stem}.bin")),
            })
        }
        _ => Err(Error::request("output must end in .glb or .gltf").in_file(output)),
    }
}

/// Percent-encodes a file name for a URI (RFC 3986 unreserved characters stay).
fn percent_encode(name: &str) -> String {
    name.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' => {
                (b as char).to_string()
            }
            _ => format!("%{b:02X}"),
        })
        .collect()
}

/// Resamples `input` as `options` say, into files for `output`, writing nothing yet.
pub fn run(input: &FsPath, output: &FsPath, options: &Options) -> Result<Resampled> {
    let (container, bin_path) = outputs_for(output)?;
    let asset = Asset::open(input)?;
    // Neither the input nor any file it reads may be written over.
    for protected in std::iter::once(input.to_path_buf()).chain(asset.external_files()) {
        for out in std::iter::once(output).chain(bin_path.as_deref()) {
            crate::atomic::refuse_overwriting_input(&protected, out)
                .map_err(|e| e.in_file(input))?;
        }
    }
    run_on(&asset, output, bin_path, &container, options).map_err(|e| e.in_file(input))
}

/// The container `output` asks for, and the sibling `.bin` it writes (for `.gltf`).
fn outputs_for(output: &FsPath) -> Result<(Container, Option<PathBuf>)> {
    let container = container_for(output)?;
    let bin_path = match &container {
        Container::Glb => None,
        Container::Gltf { .. } => Some(output.with_extension("bin")),
    };
    Ok((container, bin_path))
}

/// Resamples an asset already loaded, for an output at `output` (which names the files and
/// picks the container), writing nothing. The entry point for callers that hold the bytes
/// themselves (the fuzz target, a server).
pub fn run_asset(asset: &Asset, output: &FsPath, options: &Options) -> Result<Resampled> {
    let (container, bin_path) = outputs_for(output)?;
    run_on(asset, output, bin_path, &container, options)
}

fn run_on(
    asset: &Asset,
    output: &FsPath,
    bin_path: Option<PathBuf>,
    container: &Container,
    options: &Options,
) -> Result<Resampled> {
    let mut channels = Vec::new();
    let mut skipped = Vec::new();
    let mut untouched = 0;
    let mut baked: Vec<(Location, Samples)> = Vec::new();
    // Channels are independent: read them, then fit, sample and measure them, in parallel and
    // in document order. Between the two, the whole run's sample count is bounded before
    // anything is sampled.
    let locations: Vec<Location> = track::channels(asset).collect();
    let prepared: Vec<Outcome> = locations
        .into_par_iter()
        .map(|location| prepare(asset, location, options))
        .collect::<Result<_>>()?;
    let planned = prepared.iter().fold(0u64, |sum, p| {
        sum.saturating_add(p.planned_samples(options.rule))
    });
    if planned > sampling::MAX_TOTAL_SAMPLES {
        return Err(Error::request(format!(
            "the channels would be baked to {planned} samples in all, over the limit of {}; \
             use a larger --du, a lower --fps or fewer --paths",
            sampling::MAX_TOTAL_SAMPLES
        )));
    }
    let outcomes: Vec<Result<Outcome>> =
        prepared.into_par_iter().map(|p| p.bake(options)).collect();
    for outcome in outcomes {
        match outcome? {
            Outcome::Untouched => untouched += 1,
            Outcome::Skipped(skip) => skipped.push(skip),
            Outcome::Baked(baked_channel) => {
                let (row, location, samples) = *baked_channel;
                channels.push(row);
                baked.push((location, samples));
            }
            Outcome::Ready(_) => unreachable!("every ready channel was baked"),
        }
    }

    let replaced: Vec<BakedChannel<'_>> = baked
        .iter()
        .map(|(location, samples)| BakedChannel {
            animation: location.animation,
            channel: location.channel,
            path: location.path,
            samples,
        })
        .collect();
    let document = write::build(asset, &replaced, container)?;
    let (main, bin) = document.into_files(container);
    let mut files = vec![OutputFile {
        path: output.to_path_buf(),
        bytes: main,
    }];
    if let (Some(bytes), Some(path)) = (bin, bin_path) {
        files.push(OutputFile { path, bytes });
    }
    let output_bytes = files.iter().map(|f| f.bytes.len() as u64).sum();
    let totals = Totals::new(&channels, skipped.len(), untouched);
    let report = Report {
        tool: report::Tool::this(),
        input: FileSize {
            path: asset.path.display().to_string(),
            bytes: asset.input_bytes,
        },
        output: FileSize {
            path: output.display().to_string(),
            bytes: output_bytes,
        },
        options: Settings {
            method: options.method.name().to_string(),
            du: match options.rule {
                Rule::Du(du) => Some(du),
                Rule::Fps(_) => None,
            },
            fps: match options.rule {
                Rule::Fps(fps) => Some(fps),
                Rule::Du(_) => None,
            },
            paths: options.paths.clone(),
            ends: options.ends,
            steps: options.steps,
        },
        channels,
        skipped,
        totals,
    };
    Ok(Resampled { report, files })
}

/// What becomes of one channel.
enum Outcome {
    /// Outside `--paths`.
    Untouched,
    Skipped(SkippedChannel),
    /// Read and checked, to be baked.
    Ready(Box<Track>),
    Baked(Box<(ChannelReport, Location, Samples)>),
}

impl Outcome {
    /// How many samples baking this channel will write.
    fn planned_samples(&self, rule: Rule) -> u64 {
        match self {
            Outcome::Ready(track) if track.interpolation == Interpolation::Step => {
                2 * track.len() as u64
            }
            Outcome::Ready(track) => sampling::planned_samples(
                rule,
                track.len(),
                track.times[0],
                track.times[track.len() - 1],
            ),
            _ => 0,
        }
    }

    fn bake(self, options: &Options) -> Result<Outcome> {
        let Outcome::Ready(track) = self else {
            return Ok(self);
        };
        let (row, samples) = if track.interpolation == Interpolation::Step {
            bake_step_channel(&track)
        } else {
            resample_channel(&track, options)?
        };
        Ok(Outcome::Baked(Box::new((row, track.location, samples))))
    }
}

/// Reads one channel and decides what to do with it.
fn prepare(asset: &Asset, location: Location, options: &Options) -> Result<Outcome> {
    if !options.paths.contains(&location.path) {
        return Ok(Outcome::Untouched);
    }
    let track = match track::read(asset, location.clone()) {
        Ok(track) => track,
        Err(e) if options.skip_invalid && matches!(e.kind, ErrorKind::Invalid(_)) => {
            return Ok(Outcome::Skipped(SkippedChannel {
                id: ChannelId::new(&location, invalid_interpolation(asset, &location)),
                keys: 0,
                reason: format!("invalid animation data, carried over unchanged: {e}"),
            }));
        }
        Err(e) => return Err(e),
    };
    let stepped = track.interpolation == Interpolation::Step;
    if (stepped && options.steps == Steps::Keep) || track.len() == 1 {
        let reason = if track.len() == 1 {
            SINGLE_KEY_REASON
        } else {
            STEP_REASON
        };
        return Ok(Outcome::Skipped(SkippedChannel {
            id: ChannelId::new(&track.location, track.interpolation),
            keys: track.len(),
            reason: reason.to_string(),
        }));
    }
    Ok(Outcome::Ready(Box::new(track)))
}

/// The interpolation a channel's sampler names, for reporting a channel that could not be read.
fn invalid_interpolation(asset: &Asset, location: &Location) -> Interpolation {
    use gltf::json::animation::Interpolation as I;
    use gltf::json::validation::Checked;
    match asset.root.animations[location.animation].samplers[location.sampler].interpolation {
        Checked::Valid(I::Step) => Interpolation::Step,
        Checked::Valid(I::CubicSpline) => Interpolation::CubicSpline,
        _ => Interpolation::Linear,
    }
}

/// Fits the method to one channel, samples it and measures both errors.
fn resample_channel(track: &Track, options: &Options) -> Result<(ChannelReport, Samples)> {
    let method = options.method;
    let planned = sampling::planned_samples(
        options.rule,
        track.len(),
        track.times[0],
        track.times[track.len() - 1],
    );
    if planned > sampling::MAX_SAMPLES {
        return Err(Error::request(format!(
            "{planned} samples over {} s exceed the limit of {} per channel; use a larger --du or a lower --fps",
            track.duration(),
            sampling::MAX_SAMPLES
        ))
        .at(&track.location));
    }
    let fitted = fitted_track(method, track);
    let input = Input::from_track(&fitted, options.ends);
    let curve = method.fit(&input).map_err(|e| e.at(&track.location))?;
    let source = SourceInterpolation.fit(&Input::from_track(track, Ends::Paper))?;
    let samples = sampling::bake(&curve, options.rule, &track.values);
    let path = track.location.path;
    // `source` is the reference itself.
    let deviation = if method.name() == SourceInterpolation.name() {
        ErrorStats::default()
    } else {
        measure::deviation(&curve, &source, path)
    };
    let ends = method.uses_ends().then_some(input.ends);
    let row = report_row(track, method.name(), ends, &curve, &samples, deviation);
    Ok((row, samples))
}

/// The report's row for a channel baked from `curve` into `samples`.
fn report_row(
    track: &Track,
    method: &str,
    ends: Option<Ends>,
    curve: &Curve<'_>,
    samples: &Samples,
    deviation: ErrorStats,
) -> ChannelReport {
    let path = track.location.path;
    ChannelReport {
        id: ChannelId::new(&track.location, track.interpolation),
        method: method.to_string(),
        ends,
        keys_in: track.len(),
        keys_out: samples.len(),
        start: track.times[0],
        end: track.times[track.len() - 1],
        units: report::units(path),
        baking_error: measure::baking_error(curve, samples, path),
        deviation_from_source: deviation,
    }
}

/// Bakes a STEP channel with its jumps kept; whatever `--method` says, the curve is the
/// source's own, so the report names `source`.
fn bake_step_channel(track: &Track) -> (ChannelReport, Samples) {
    let input = Input::from_track(track, Ends::Paper);
    let samples = sampling::bake_step(&input.keys);
    let curve = Curve::new(input.keys, Shape::Step);
    let row = report_row(
        track,
        SourceInterpolation.name(),
        None,
        &curve,
        &samples,
        ErrorStats::default(),
    );
    (row, samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn containers_by_extension() {
        assert_eq!(
            container_for(FsPath::new("a/b.GLB")).unwrap(),
            Container::Glb
        );
        assert_eq!(
            container_for(FsPath::new("my walk.gltf")).unwrap(),
            Container::Gltf {
                bin_uri: "my%20walk.bin".into()
            }
        );
        assert!(container_for(FsPath::new("x.obj")).is_err());
    }
}
