//! The whole `resample` job: load → tracks → curve → samples → write and report.
//!
//! [`run`] does all the work in memory and writes nothing; [`Resampled::commit`] then puts
//! every file in place atomically, so a failed run leaves no partial output.

use std::path::{Path as FsPath, PathBuf};

use crate::error::{Error, Result};
use crate::load::Asset;
use crate::measure;
use crate::methods::{Input, Method, SourceInterpolation};
use crate::report::{
    self, ChannelId, ChannelReport, FileSize, Report, Settings, SkippedChannel, Totals,
};
use crate::sampling::{self, Samples};
use crate::track::{self, Interpolation, Path};
use crate::write::{self, BakedChannel, Container};

/// What to do.
pub struct Options {
    pub method: &'static dyn Method,
    /// ΔU in (0, 1].
    pub du: f64,
    /// The animated properties to resample; other channels are carried over unchanged.
    pub paths: Vec<Path>,
}

/// A file to write.
pub struct OutputFile {
    pub path: PathBuf,
    pub bytes: Vec<u8>,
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
     its jumps, so it is carried over unchanged";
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
    let container = container_for(output)?;
    let bin_path = match &container {
        Container::Glb => None,
        Container::Gltf { .. } => Some(output.with_extension("bin")),
    };
    crate::atomic::refuse_overwriting_input(input, output)?;
    if let Some(bin) = &bin_path {
        crate::atomic::refuse_overwriting_input(input, bin)?;
    }
    let asset = Asset::open(input)?;
    run_on(&asset, output, bin_path, &container, options).map_err(|e| e.in_file(input))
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
    let mut baked: Vec<(usize, usize, Samples)> = Vec::new();
    for location in track::channels(asset) {
        if !options.paths.contains(&location.path) {
            untouched += 1;
            continue;
        }
        let track = track::read(asset, location)?;
        let reason = match (track.interpolation, track.len()) {
            (Interpolation::Step, n) => Some((STEP_REASON, n)),
            (_, 1) => Some((SINGLE_KEY_REASON, 1)),
            _ => None,
        };
        if let Some((reason, n)) = reason {
            skipped.push(SkippedChannel {
                id: ChannelId::new(&track.location, track.interpolation),
                keys: n,
                reason: reason.to_string(),
            });
            continue;
        }
        let input = Input::from_track(&track);
        let curve = options
            .method
            .fit(&input)
            .map_err(|e| e.at(&track.location))?;
        let source = SourceInterpolation.fit(&input)?;
        let samples = sampling::bake(&curve, options.du);
        let loc = &track.location;
        channels.push(ChannelReport {
            id: ChannelId::new(loc, track.interpolation),
            method: options.method.name().to_string(),
            keys_in: track.len(),
            keys_out: samples.len(),
            start: track.times[0],
            end: track.times[track.len() - 1],
            units: report::units(loc.path),
            baking_error: measure::baking_error(&curve, &samples),
            deviation_from_source: measure::deviation(&curve, &source),
        });
        baked.push((loc.animation, loc.channel, samples));
    }

    let replaced: Vec<BakedChannel<'_>> = baked
        .iter()
        .map(|(animation, channel, samples)| BakedChannel {
            animation: *animation,
            channel: *channel,
            samples,
        })
        .collect();
    let document = write::build(asset, &replaced, container)?;
    let (main, bin) = document.serialize(container);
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
            du: options.du,
            paths: options.paths.clone(),
        },
        channels,
        skipped,
        totals,
    };
    Ok(Resampled { report, files })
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
