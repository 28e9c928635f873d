//! The whole `resample` job: load → tracks → curve → samples → write and report.
//!
//! [`plan`] reads and checks every channel and lays out the whole output (its JSON and where
//! each byte of its buffer goes) without computing a sample value; [`Plan::commit`]
//! then fits, samples and measures the channels in parallel batches, streaming each batch's
//! values straight into the output file, and renames the files into place only when all is
//! written. So memory stays near the input's size plus one batch, and a failed run leaves
//! no partial output.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path as FsPath, PathBuf};

use rayon::prelude::*;

use crate::asset::json::Json;
use crate::asset::load::Asset;
use crate::asset::track::{self, CheckedChannel, Interpolation, Location, Track};
use crate::asset::write::{self, BakedChannel, Container, Layout};
use crate::bake::SampleView;
use crate::bake::{self, Rule};
use crate::curve::methods::{fitted_track, Ends, Input, Method, SourceInterpolation};
use crate::curve::{Curve, Shape};
use crate::error::{Error, ErrorKind, Result};
use crate::measure;
use crate::measure::ErrorStats;
use crate::run::farthest_end::linear_keys;
use crate::run::files::{check_outputs, OutputFile, Staged};
use crate::run::options::{Options, Steps};
use crate::run::quantize::{quantizable, quantize, quantizes, round_keys};
use crate::run::report::{
    self, ChannelId, ChannelReport, FileSize, Report, Settings, SkippedChannel, Totals,
};
use crate::run::tolerance::{
    choose_keys, margin, probes, probes_needed, saving, shared_times, Candidates, Chosen, Corners,
    Tolerance,
};
use crate::run::world::{world_tolerances, WorldReport};

/// A run laid out and checked, nothing sampled or written yet.
pub struct Plan {
    asset: Asset,
    /// The input file and every file it reads: none may be an output.
    inputs: Vec<PathBuf>,
    output: PathBuf,
    bin_path: Option<PathBuf>,
    options: Options,
    plan: Schedule,
}

impl Plan {
    /// Bakes every channel into the output files (and writes the report to `report_path`,
    /// if given), all atomically: on any error nothing is left behind.
    pub fn commit(self, report_path: Option<&FsPath>) -> Result<Report> {
        let (staged, report) = self.stage(report_path)?;
        staged.commit()?;
        Ok(report)
    }

    /// [`Plan::commit`] up to the files' syncs and renames, which [`Staged::commit`]
    /// then does: every byte written to the temporary files.
    pub fn stage(mut self, report_path: Option<&FsPath>) -> Result<(Staged, Report)> {
        // Every output checked before any is written.
        let outputs: Vec<&FsPath> = std::iter::once(self.output.as_path())
            .chain(self.bin_path.as_deref())
            .chain(report_path)
            .collect();
        check_outputs(&paths(&self.inputs), &outputs).map_err(|e| e.in_file(&self.asset.path))?;
        let mut staged = Staged::new(self.options.durability);
        // Every byte's place is laid out already: the files' lengths are known. A `.gltf`'s
        // buffer goes to its own file, a `.glb`'s follows the prefix.
        let bin_len = self.plan.layout.bin_len as u64;
        let main_len = if self.bin_path.is_some() {
            self.plan.layout.prefix_len as u64
        } else {
            self.plan.output_bytes()
        };
        let mut main = staged.create_sized(&self.output, main_len)?;
        let mut bin = self
            .bin_path
            .as_deref()
            .map(|p| staged.create_sized(p, bin_len))
            .transpose()?;
        let bin_out = bin.as_mut().map(|w| w as &mut dyn Write);
        let rows = stream(
            &self.asset,
            &mut self.plan,
            &self.options,
            &mut main,
            bin_out,
        )
        .map_err(|e| e.in_file(&self.asset.path))?;
        if let (Some(path), Some(writer)) = (&self.bin_path, bin) {
            staged.finish(path, writer)?;
        }
        staged.finish(&self.output, main)?;
        let report = self
            .plan
            .report(&self.asset, &self.output, &self.options, rows);
        if let Some(path) = report_path {
            staged.write_json(path, &report)?;
        }
        Ok((staged, report))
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

/// Reads and checks `input` and lays out the output files for `output`, writing nothing
/// yet ([`Plan::commit`] does).
pub fn plan(input: &FsPath, output: &FsPath, options: &Options) -> Result<Plan> {
    let (container, bin_path) = outputs_for(output)?;
    let mut asset = Asset::open(input)?;
    // Neither the input nor any file it reads may be written over.
    let inputs: Vec<PathBuf> = std::iter::once(input.to_path_buf())
        .chain(asset.external_files())
        .collect();
    let outputs: Vec<&FsPath> = std::iter::once(output).chain(bin_path.as_deref()).collect();
    check_outputs(&paths(&inputs), &outputs).map_err(|e| e.in_file(input))?;
    let mut plan = Schedule::planned(&asset, options).map_err(|e| e.in_file(input))?;
    // The output's document is the input's, edited: taken over rather than copied (the
    // rest of the run reads the typed document and the buffers, not this one).
    let document = std::mem::take(&mut asset.json);
    plan.lay_out(&asset, document, &container)
        .map_err(|e| e.in_file(input))?;
    Ok(Plan {
        asset,
        inputs,
        output: output.to_path_buf(),
        bin_path,
        options: options.clone(),
        plan,
    })
}

/// Resamples `input` into `output` (a `.glb`, or a `.gltf` with a sibling `.bin`) as
/// `options` ask: [`plan`], then [`Plan::commit`] with no report file. On an error nothing is
/// written.
pub fn resample(input: &FsPath, output: &FsPath, options: &Options) -> Result<Report> {
    plan(input, output, options)?.commit(None)
}

/// `paths` borrowed.
fn paths(paths: &[PathBuf]) -> Vec<&FsPath> {
    paths.iter().map(PathBuf::as_path).collect()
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

/// Resamples an asset already loaded, in memory, for an output at `output` (which names the
/// files and picks the container): the report and the files' bytes, nothing written. The
/// entry point for callers that hold the bytes themselves (a server). The output is held
/// whole: [`resample_asset_into`] streams it instead.
pub fn resample_asset(
    asset: &Asset,
    output: &FsPath,
    options: &Options,
) -> Result<(Report, Vec<OutputFile>)> {
    let (_, bin_path) = outputs_for(output)?;
    let mut main = Vec::new();
    let mut bin = bin_path.as_ref().map(|_| Vec::new());
    let bin_out = bin.as_mut().map(|b| b as &mut dyn Write);
    let report = resample_asset_into(asset, output, options, &mut main, bin_out)?;
    let mut files = vec![OutputFile {
        path: output.to_path_buf(),
        bytes: main,
    }];
    if let (Some(path), Some(bytes)) = (bin_path, bin) {
        files.push(OutputFile { path, bytes });
    }
    Ok((report, files))
}

/// [`resample_asset`], the output's bytes streamed into `main` (the `.glb`, or the `.gltf`'s
/// JSON) and `bin` (the `.gltf`'s buffer, which it needs: `None` for a `.glb`) as they are
/// baked, so that memory holds a few batches of values whatever the output's size. Returns
/// the report. On an error, what was written is incomplete.
pub fn resample_asset_into(
    asset: &Asset,
    output: &FsPath,
    options: &Options,
    main: &mut dyn Write,
    bin: Option<&mut dyn Write>,
) -> Result<Report> {
    let (container, bin_path) = outputs_for(output)?;
    if bin_path.is_some() != bin.is_some() {
        return Err(Error::request(format!(
            "{}: a .gltf output needs a writer for its .bin, a .glb none",
            output.display()
        )));
    }
    let mut plan = Schedule::new(asset, &container, options)?;
    let rows = stream(asset, &mut plan, options, main, bin)?;
    Ok(plan.report(asset, output, options, rows))
}

/// A channel to bake, read and checked.
struct Planned {
    location: Location,
    keys: usize,
    dim: usize,
    /// Index into [`Schedule::times`].
    times: usize,
    /// Whether its values are written as normalized 16-bit integers ([`quantizes`]).
    quantized: bool,
}

/// Everything decided before a sample value is computed.
struct Schedule {
    baked: Vec<Planned>,
    /// Under `--tolerance`, each baked channel's error at its times where the key choice
    /// measured it there (else empty).
    measured: Vec<Option<ErrorStats>>,
    skipped: Vec<SkippedChannel>,
    untouched: usize,
    /// The distinct time series the baked channels are sampled at.
    times: Vec<Vec<f32>>,
    /// The output's layout; its document is let go once its text is written.
    layout: Layout,
    /// Under `--tolerance world=D`: the options the channels are baked by (each channel's
    /// own tolerance found), and the world-space error measured under them.
    world: Option<(Box<Options>, WorldReport)>,
    /// The input's animation bytes, read before the layout takes the document over.
    bytes_in: AnimationBytes,
    /// The output's, read when it is laid out.
    bytes_out: AnimationBytes,
}

/// The bytes of a document's animations: of each baked channel's accessors, by (animation,
/// channel), and of all the accessors its animations read.
#[derive(Default)]
struct AnimationBytes {
    /// Sorted by (animation, channel): a million channels are found by halving, with no
    /// table to grow.
    channels: Vec<((usize, usize), u64)>,
    animations: u64,
}

impl AnimationBytes {
    fn of(document: &impl crate::asset::sizes::Sizes, baked: &[Planned]) -> AnimationBytes {
        use crate::asset::sizes::{animation_bytes, channel_bytes};
        let mut channels: Vec<((usize, usize), u64)> = baked
            .iter()
            .map(|p| {
                let (a, c) = (p.location.animation, p.location.channel);
                ((a, c), channel_bytes(document, a, c))
            })
            .collect();
        // In document order already; sorted in case.
        channels.sort_unstable_by_key(|&(key, _)| key);
        AnimationBytes {
            channels,
            animations: animation_bytes(document),
        }
    }

    fn of_channel(&self, id: &ChannelId) -> u64 {
        let key = (id.animation, id.channel);
        self.channels
            .binary_search_by_key(&key, |&(k, _)| k)
            .map_or(0, |i| self.channels[i].1)
    }
}

impl Schedule {
    /// The run planned and its output laid out, over a copy of the asset's document.
    fn new(asset: &Asset, container: &Container, options: &Options) -> Result<Schedule> {
        let mut schedule = Schedule::planned(asset, options)?;
        schedule.lay_out(asset, asset.json.clone(), container)?;
        Ok(schedule)
    }

    /// Everything decided but the output's layout ([`Schedule::lay_out`]): what reads the
    /// asset's document is done here, so that the layout may take it over.
    fn planned(asset: &Asset, options: &Options) -> Result<Schedule> {
        if let Some(tolerance) = options.tolerance.filter(|t| t.world.is_some()) {
            // Each channel's tolerance found first; then the run is planned with them.
            let mut inner = options.clone();
            inner.tolerance = Some(Tolerance {
                world: None,
                ..tolerance
            });
            let distance = tolerance.world.unwrap_or_default();
            let (tolerances, world) = world_tolerances(asset, &inner, distance, tolerance.shell)?;
            inner.channel_tolerances = tolerances;
            let mut schedule = Schedule::planned(asset, &inner)?;
            schedule.world = Some((Box::new(inner), world));
            return Ok(schedule);
        }
        // Channels are independent: read and check them in parallel, in document order.
        let locations: Vec<Location> = track::channels(asset).collect();
        let mut prepared: Vec<Outcome> = in_order(
            locations
                .into_par_iter()
                .map(|location| prepare(asset, location, options))
                .collect(),
        )?;
        skip_where_hermite_cannot_apply(&mut prepared, options);
        // The whole run's sample count is bounded before any sample time is computed.
        let planned = prepared.iter().fold(0u64, |sum, p| {
            sum.saturating_add(p.planned_samples(options.rule))
        });
        if planned > bake::MAX_TOTAL_SAMPLES {
            return Err(Error::request(format!(
                "the channels would be baked to {planned} samples in all, over the limit of {}; \
                 use a larger --du, a lower --fps or fewer --paths",
                bake::MAX_TOTAL_SAMPLES
            )));
        }
        // Channels whose samples fall at the same times share one series, computed once: by
        // frame rate, those spanning the same first and last key; by ΔU, those reading the
        // same key-time accessor. (STEP's baked times depend on its values: its own.)
        let key_of = |i: usize, p: &Outcome| match p {
            Outcome::Ready(c) if c.interpolation == Interpolation::Step => TimesKey::Own(i),
            // Keys chosen by tolerance depend on the channel's values.
            Outcome::Ready(_) if options.tolerance.is_some() => TimesKey::Own(i),
            Outcome::Ready(c) => match options.rule {
                Rule::Fps(_) => TimesKey::Span(c.first.to_bits(), c.last.to_bits()),
                Rule::Du(_) | Rule::FpsAndKeys(_) => {
                    let l = &c.location;
                    TimesKey::Input(
                        asset.root.animations[l.animation].samplers[l.sampler]
                            .input
                            .value(),
                    )
                }
            },
            _ => TimesKey::Own(i),
        };
        let mut first_of: HashMap<TimesKey, usize> = HashMap::new();
        let source_of: Vec<usize> = prepared
            .iter()
            .enumerate()
            .map(|(i, p)| *first_of.entry(key_of(i, p)).or_insert(i))
            .collect();
        let chosen: Vec<Option<ChosenKeys>> = in_order(
            prepared
                .par_iter()
                .enumerate()
                .map(|(i, p)| {
                    (source_of[i] == i)
                        .then(|| p.sample_times(asset, options))
                        .transpose()
                })
                .collect(),
        )?;
        // Whether each channel is written in 16 bits (one that shares a series has no
        // tolerance: its path decides).
        let quantized: Vec<bool> = chosen
            .iter()
            .zip(&prepared)
            .map(|(c, p)| match (c, p) {
                (Some(c), _) => c.quantized,
                (None, Outcome::Ready(channel)) => quantizes(options, channel),
                (None, _) => false,
            })
            .collect();
        let mut measured: Vec<Option<ErrorStats>> = match options.tolerance {
            Some(_) => chosen.iter().map(|c| c.as_ref()?.measured).collect(),
            None => Vec::new(),
        };
        let mut computed: Vec<Option<Vec<f32>>> =
            chosen.into_iter().map(|c| c.map(|c| c.times)).collect();
        if options.tolerance.is_some() {
            // A channel that takes a series shared with others carries its error measured
            // there into the bake, which then measures it no more.
            let shared = share_chosen_times(
                asset,
                &prepared,
                &mut computed,
                &measured,
                &quantized,
                options,
            )?;
            for (i, at_shared) in shared {
                measured[i] = Some(at_shared);
            }
        }
        let (mut baked, mut skipped, mut untouched) = (Vec::new(), Vec::new(), 0);
        let mut baked_measured = Vec::new();
        let mut times: Vec<Vec<f32>> = Vec::new();
        let mut by_hash: HashMap<u64, Vec<usize>> = HashMap::new();
        let mut series_of: Vec<Option<usize>> = vec![None; prepared.len()];
        for ((i, outcome), t) in prepared.into_iter().enumerate().zip(computed) {
            match outcome {
                Outcome::Untouched => untouched += 1,
                Outcome::Skipped(skip) => skipped.push(skip),
                Outcome::Ready(channel) => {
                    let index = match (t, series_of[source_of[i]]) {
                        (Some(t), _) => intern(&mut times, &mut by_hash, t),
                        (None, Some(index)) => index,
                        (None, None) => unreachable!("a series is computed at its first channel"),
                    };
                    series_of[i] = Some(index);
                    baked.push(Planned {
                        keys: channel.keys,
                        dim: channel.dim,
                        quantized: quantized[i],
                        location: channel.location,
                        times: index,
                    });
                    if let Some(&m) = measured.get(i) {
                        baked_measured.push(m);
                    }
                }
            }
        }
        let bytes_in = AnimationBytes::of(&asset.json, &baked);
        Ok(Schedule {
            baked,
            measured: baked_measured,
            skipped,
            untouched,
            times,
            layout: Layout::default(),
            world: None,
            bytes_in,
            bytes_out: AnimationBytes::default(),
        })
    }

    /// Lays out the output in `document` (the asset's, taken over, or a copy of it).
    fn lay_out(&mut self, asset: &Asset, document: Json, container: &Container) -> Result<()> {
        let channels: Vec<BakedChannel> = self
            .baked
            .iter()
            .map(|p| BakedChannel {
                animation: p.location.animation,
                channel: p.location.channel,
                path: p.location.path,
                times: p.times,
                dim: p.dim,
                quantized: p.quantized,
            })
            .collect();
        let layout = write::build(asset, document, &channels, &self.times, container)?;
        self.bytes_out = AnimationBytes::of(&layout.written(), &self.baked);
        self.layout = layout;
        Ok(())
    }

    fn output_bytes(&self) -> u64 {
        (self.layout.prefix_len + self.layout.bin_len) as u64
    }

    fn report(
        &self,
        asset: &Asset,
        output: &FsPath,
        options: &Options,
        mut channels: Vec<ChannelReport>,
    ) -> Report {
        for c in &mut channels {
            c.bytes_in = self.bytes_in.of_channel(&c.id);
            c.bytes_out = self.bytes_out.of_channel(&c.id);
        }
        let mut totals = Totals::new(&channels, self.skipped.len(), self.untouched);
        totals.animation_bytes_in = self.bytes_in.animations;
        totals.animation_bytes_out = self.bytes_out.animations;
        Report {
            tool: report::Tool::this(),
            input: FileSize {
                path: asset.path.display().to_string(),
                bytes: asset.input_bytes,
            },
            output: FileSize {
                path: output.display().to_string(),
                bytes: self.output_bytes(),
            },
            options: Settings {
                method: options.method.name().to_string(),
                du: match options.rule {
                    Rule::Du(du) => Some(du),
                    Rule::Fps(_) | Rule::FpsAndKeys(_) => None,
                },
                fps: options.rule.frame_rate(),
                keep_keys: options.keeps_every_key(),
                paths: options.paths.clone(),
                ends: options.ends,
                steps: options.steps,
                tolerance: options.tolerance,
                quantize: options.quantize,
            },
            channels,
            skipped: self.skipped.clone(),
            totals,
            world: self.world.as_ref().map(|(_, w)| w.clone()),
        }
    }
}

/// What a channel's sample times are determined by.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum TimesKey {
    /// Sampling by frame rate: the first and last key times (their bits).
    Span(u64, u64),
    /// Sampling by ΔU: the key-time accessor.
    Input(usize),
    /// Its own (the channel's position).
    Own(usize),
}

/// The index of `t` among the distinct series `times`, added if new.
fn intern(times: &mut Vec<Vec<f32>>, by_hash: &mut HashMap<u64, Vec<usize>>, t: Vec<f32>) -> usize {
    // A multiplicative hash of the bits: only to find candidates, which are then compared.
    let hash = t.iter().fold(t.len() as u64, |h, x| {
        (h.rotate_left(5) ^ x.to_bits() as u64).wrapping_mul(0x517c_c1b7_2722_0a95)
    });
    let same = by_hash.entry(hash).or_default();
    let equal = |a: &[f32], b: &[f32]| {
        a.iter()
            .map(|x| x.to_bits())
            .eq(b.iter().map(|x| x.to_bits()))
    };
    if let Some(&i) = same.iter().find(|&&i| equal(&times[i], &t)) {
        return i;
    }
    times.push(t);
    same.push(times.len() - 1);
    times.len() - 1
}

/// Values in one batch: channels are baked a batch at a time, in parallel, and the next
/// batch is baked while this one is written, so memory holds about three batches of f32
/// values besides the input (and at most one more in buffers kept for reuse, [`Recycled`]).
const BATCH_VALUES: usize = 2 << 20;

/// The baked channels in batches of about [`BATCH_VALUES`] values, in order.
fn batches(plan: &Schedule) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let (mut start, mut size) = (0, 0);
    for (i, p) in plan.baked.iter().enumerate() {
        size += plan.times[p.times].len() * p.dim;
        if size >= BATCH_VALUES {
            out.push(start..i + 1);
            (start, size) = (i + 1, 0);
        }
    }
    if start < plan.baked.len() {
        out.push(start..plan.baked.len());
    }
    out
}

type Baked = Result<Vec<(ChannelReport, Vec<f32>)>>;

/// The value buffers of channels already written, for the next channels' bakes: a buffer
/// taken again needs no zeroing (the bake overwrites every value), where a new one is
/// zeroed when allocated, a pass over its memory that the bake then repeats. It holds up to
/// [`BATCH_VALUES`] values: about the batch being written, which would be freed otherwise.
#[derive(Default)]
struct Recycled(std::sync::Mutex<Held>);

/// The buffers [`Recycled`] holds, and their capacities summed.
#[derive(Default)]
struct Held {
    buffers: Vec<Vec<f32>>,
    values: usize,
}

/// Buffers [`Recycled`] holds at most, so that finding one is quick however many channels
/// the run has; a buffer smaller than [`RECYCLED_FROM`] values is not worth keeping.
const RECYCLED_MOST: usize = 64;
const RECYCLED_FROM: usize = 4096;

impl Recycled {
    /// A buffer of `len` values, their contents left from an earlier channel (or zero).
    fn take(&self, len: usize) -> Vec<f32> {
        let found = {
            let mut held = self.0.lock().unwrap_or_else(|e| e.into_inner());
            let fits = held.buffers.iter().position(|v| v.capacity() >= len);
            fits.map(|i| {
                let v = held.buffers.swap_remove(i);
                held.values -= v.capacity();
                v
            })
        };
        match found {
            Some(mut v) => {
                // Shortened, or lengthened within its capacity (the new tail zeroed).
                v.resize(len, 0.0);
                v
            }
            None => vec![0.0; len],
        }
    }

    /// Keeps `v` for a later [`Recycled::take`], if the buffers held stay within
    /// [`BATCH_VALUES`] values and [`RECYCLED_MOST`] buffers.
    fn give(&self, v: Vec<f32>) {
        if v.capacity() < RECYCLED_FROM {
            return;
        }
        let mut held = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if held.values + v.capacity() <= BATCH_VALUES && held.buffers.len() < RECYCLED_MOST {
            held.values += v.capacity();
            held.buffers.push(v);
        }
    }
}

/// The results of channels worked on in parallel, or the error of the first channel (in
/// document order) that failed: the same error on every run, whichever thread met its
/// error first. (Rayon's own `collect` into a `Result` keeps whichever came first in time.)
fn in_order<T>(results: Vec<Result<T>>) -> Result<Vec<T>> {
    results.into_iter().collect()
}

/// Writes the main file's start into `main` and streams the buffer after it (or into `bin`,
/// for `.gltf`), the channels' values baked batch by batch one batch ahead of the writing;
/// returns the report's rows, in document order.
fn stream(
    asset: &Asset,
    plan: &mut Schedule,
    options: &Options,
    main: &mut dyn Write,
    bin: Option<&mut dyn Write>,
) -> Result<Vec<ChannelReport>> {
    plan.layout
        .write_prefix(main)
        .map_err(|e| Error::io(&asset.path, e))?;
    // Its text is written: the document goes.
    drop(std::mem::take(&mut plan.layout.json));
    drop(std::mem::take(&mut plan.layout.additions));
    let plan: &Schedule = plan;
    // Under `world=D` the channels are baked by the options their tolerances were found by.
    let options = plan.world.as_ref().map_or(options, |(inner, _)| inner);
    let out: &mut dyn Write = match bin {
        Some(bin) => bin,
        None => main,
    };
    let recycled = Recycled::default();
    let bake = |range: std::ops::Range<usize>| -> Baked {
        in_order(
            range
                .into_par_iter()
                .map(|i| {
                    let p = &plan.baked[i];
                    let measured = plan.measured.get(i).copied().flatten();
                    bake_channel(asset, p, &plan.times[p.times], measured, options, &recycled)
                })
                .collect(),
        )
    };
    let mut ranges = batches(plan).into_iter();
    // On a thread of rayon's pool (batch mode runs files in parallel) waiting for a batch
    // would hold a worker that the batch needs: bake in turn there instead of ahead.
    let ahead = rayon::current_thread_index().is_none();
    std::thread::scope(|scope| {
        let baked = ahead.then(|| {
            let (ready, baked) = std::sync::mpsc::sync_channel::<Baked>(1);
            let ranges = std::mem::replace(&mut ranges, Vec::new().into_iter());
            scope.spawn(move || {
                for range in ranges {
                    let batch = bake(range);
                    let failed = batch.is_err();
                    // A closed channel: the writer stopped (and says why).
                    if ready.send(batch).is_err() || failed {
                        break;
                    }
                }
            });
            baked
        });
        let mut next_batch = || -> Baked {
            match &baked {
                Some(baked) => baked
                    .recv()
                    .expect("batches come until every channel is baked or one failed"),
                None => bake(ranges.next().expect("a batch for every channel")),
            }
        };
        let mut rows = Vec::with_capacity(plan.baked.len());
        let mut pending = std::collections::VecDeque::new();
        let mut values = |i: usize, out: &mut dyn Write| -> Result<usize> {
            if pending.is_empty() {
                let batch = next_batch()?;
                for (row, v) in batch {
                    rows.push(row);
                    pending.push_back(v);
                }
            }
            let v = pending.pop_front().expect("a batch holds a channel");
            let written = if plan.baked[i].quantized {
                write::write_i16s(out, &v)
            } else {
                write::write_f32s(out, &v)
            };
            let written = written.map_err(|e| Error::io(&asset.path, e));
            recycled.give(v);
            written
        };
        plan.layout
            .write_bin(asset, &plan.times, out, &mut values)?;
        Ok(rows)
    })
}

/// What becomes of one channel.
enum Outcome {
    /// Outside `--paths`.
    Untouched,
    Skipped(SkippedChannel),
    /// Read and checked, to be baked. (Only a STEP track keeps its values here, its baked
    /// times depend on them, and only under ΔU do the others keep their key times. They are
    /// read again when baked, so that the keys of all channels are never in memory at once.)
    Ready(Box<CheckedChannel>),
}

impl Outcome {
    /// How many samples baking this channel will write, at most.
    fn planned_samples(&self, rule: Rule) -> u64 {
        match self {
            Outcome::Ready(channel) => planned_samples(channel, rule),
            _ => 0,
        }
    }

    /// The times baking this channel will write, and whether in 16 bits.
    fn sample_times(&self, asset: &Asset, options: &Options) -> Result<ChosenKeys> {
        let rule = options.rule;
        let Outcome::Ready(channel) = self else {
            return Ok(ChosenKeys {
                times: Vec::new(),
                quantized: false,
                measured: None,
            });
        };
        if let Some(tolerance) = options.tolerance_of(&channel.location) {
            if channel.interpolation != Interpolation::Step {
                return chosen_times(asset, channel, options, tolerance);
            }
        }
        let times = match (&channel.track, rule) {
            (Some(track), _) if track.interpolation == Interpolation::Step => {
                bake::bake_step(&Input::from_track(track, Ends::Paper).keys).times
            }
            (_, Rule::Fps(fps)) => bake::frame_times(channel.first, channel.last, fps),
            (track, Rule::Du(_) | Rule::FpsAndKeys(_)) => {
                let track = track
                    .as_ref()
                    .expect("planning keeps the key times under ΔU");
                bake::sample_times(&track.times, rule)
            }
        };
        Ok(ChosenKeys {
            times,
            quantized: quantizes(options, channel),
            measured: None,
        })
    }
}

/// The times a channel is baked at, whether its values are written in 16 bits, and, where
/// the times were chosen by tolerance, its baking error there.
struct ChosenKeys {
    times: Vec<f32>,
    quantized: bool,
    measured: Option<ErrorStats>,
}

/// The times of the keys `--tolerance` keeps of `channel`: of the samples the rule takes,
/// those [`choose_keys`] chooses against the method's curve (every original key among them
/// with `--keep-keys`); in 16 bits where [`quantizable`] and that meets the tolerance in
/// the fewest bytes.
fn chosen_times(
    asset: &Asset,
    channel: &CheckedChannel,
    options: &Options,
    tolerance: f64,
) -> Result<ChosenKeys> {
    let track = track::read_checked(asset, channel.location.clone())?;
    let path = track.location.path;
    with_curve(&track, options, |curve, _| {
        // The samples the rule takes, and the curve's values there as written in floats:
        // by the frame-rate walk over the times as given, as the keys will be baked (the
        // same values to the bit, where a ΔU kernel's f32 lanes would round otherwise).
        let given = Rule::FpsAndKeys(1.0);
        let dense = || {
            let first = bake::sample_times(&track.times, options.rule);
            let plain = written_values(curve, &track, &first, given);
            (first, plain)
        };
        let tries = match options.keys_anywhere {
            true => 2 * GUARD_TRIES,
            false => GUARD_TRIES,
        };
        // The keys chosen from `candidates` (whose float values are `plain`) with values
        // `quantized` or not, and their measured error.
        let choose = |quantized: bool, mut candidates: Vec<f32>, plain: Vec<f32>| {
            let with_rounding = |plain: Vec<f32>| {
                let rounded = quantized.then(|| {
                    let mut rounded = plain.clone();
                    quantize(&mut rounded, track.dim, path);
                    rounded
                });
                CandidateValues { plain, rounded }
            };
            let values_at =
                |times: &[f32]| with_rounding(written_values(curve, &track, times, given));
            let mut values = with_rounding(plain);
            let every_key = matches!(options.rule, Rule::Du(_) | Rule::FpsAndKeys(_));
            let needs_probes = probes_needed(curve, path, every_key);
            let probed_at = |times: &[f32]| match needs_probes {
                true => probes(curve, times),
                false => (Vec::new(), Vec::new()),
            };
            let mut probed = probed_at(&candidates);
            // Keys anywhere: every gap too long for `share` of the tolerance halved, at most 12
            // times (4096 pieces). Not one whose ends' written values are themselves off the
            // curve (by f32 or 16-bit rounding) by half the tolerance or more: halving it
            // cannot take the playback any nearer than they are, so it is held to the
            // tolerance plus their rounding.
            let rounding = |times: &[f32], values: &CandidateValues, k: usize| {
                let mut exact = vec![0.0; track.dim];
                curve.eval(f64::from(times[k]), &mut exact);
                let written: Vec<f64> = values.written()[k * track.dim..(k + 1) * track.dim]
                    .iter()
                    .map(|&v| f64::from(v))
                    .collect();
                measure::difference(path, &written, &exact)
            };
            let refine = |candidates: &mut Vec<f32>,
                          values: &mut CandidateValues,
                          probed: &mut (Vec<f64>, Vec<f64>),
                          share: f64| {
                for _ in 0..12 {
                    let checked = values.check(path, track.dim, candidates, probed, share);
                    let fits = |k: usize| {
                        checked.piece_fits(k, k + 1, tolerance) || {
                            let off = rounding(candidates, values, k).max(rounding(
                                candidates,
                                values,
                                k + 1,
                            ));
                            off >= 0.5 * share * tolerance
                                && checked.piece_fits(k, k + 1, tolerance + off / share)
                        }
                    };
                    let mut finer = Vec::with_capacity(candidates.len());
                    for k in 0..candidates.len() - 1 {
                        finer.push(candidates[k]);
                        if !fits(k) {
                            let mid =
                                (f64::from(candidates[k]) + f64::from(candidates[k + 1])) / 2.0;
                            let mid = mid as f32;
                            if mid > candidates[k] && mid < candidates[k + 1] {
                                finer.push(mid);
                            }
                        }
                    }
                    finer.push(candidates[candidates.len() - 1]);
                    if finer.len() == candidates.len() {
                        return;
                    }
                    *candidates = finer;
                    *values = values_at(candidates);
                    *probed = probed_at(candidates);
                }
            };
            guarded(
                curve,
                &track,
                quantized,
                tolerance,
                tries,
                |share, refines| {
                    // (Without probes no point lies inside a gap: every gap fits, none is halved.)
                    if options.keys_anywhere && refines && needs_probes {
                        refine(&mut candidates, &mut values, &mut probed, share);
                    }
                    // The original keys among the candidates: kept with `--keep-keys`, and, where no
                    // probes are needed, the points that bound every piece's error
                    // (`Candidates::with_corners`).
                    let keys = keys_among(&candidates, &track.times);
                    let required = match options.keeps_every_key() {
                        true => keys.clone(),
                        false => Vec::new(),
                    };
                    let corners = (!needs_probes).then(|| Corners::new(keys));
                    let mut checked = values.check(path, track.dim, &candidates, &probed, share);
                    if let Some(corners) = &corners {
                        checked = checked.with_corners(corners);
                    }
                    let kept = choose_keys(&checked, &required, tolerance);
                    kept.into_iter().map(|k| candidates[k]).collect()
                },
            )
        };
        // Keys anywhere on a LINEAR curve whose error is largest at its keys, in floats:
        // each piece's end in closed form, with no candidates (`linear_keys`).
        let on_line = options.keys_anywhere && track.dim <= 4 && !probes_needed(curve, path, true);
        let float_keys = |dense_values: Option<(Vec<f32>, Vec<f32>)>| match on_line {
            true => guarded(curve, &track, false, tolerance, tries, |share, _| {
                linear_keys(curve, path, share * tolerance, options.keeps_every_key())
                    .expect("up to four components")
            }),
            false => {
                let (first, plain) = dense_values.unwrap_or_else(dense);
                choose(false, first, plain)
            }
        };
        // Floats alone where 16 bits may not be written, or where the rounding of a
        // candidate alone is beyond the tolerance.
        let floats_alone = |(times, measured): (Vec<f32>, ErrorStats)| {
            Ok(ChosenKeys {
                times,
                quantized: false,
                measured: Some(measured),
            })
        };
        if !quantizable(options, channel) {
            return floats_alone(float_keys(None));
        }
        let (first, first_plain) = dense();
        let mut rounded = first_plain.clone();
        quantize(&mut rounded, track.dim, path);
        let widened = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
        let rounds_within = first_plain
            .chunks_exact(track.dim)
            .zip(rounded.chunks_exact(track.dim))
            .all(|(p, r)| measure::difference(path, &widened(r), &widened(p)) < tolerance);
        if !rounds_within {
            return floats_alone(float_keys(Some((first, first_plain))));
        }
        // Three ways: keys chosen in floats and written in 16 bits by `round_keys`, where
        // its codes bring them within the tolerance (as few keys as floats need, in half
        // their value bytes); else keys chosen in 16 bits, or in floats and written so,
        // the lighter that meets the tolerance (the first, at equal bytes), or else the
        // nearest.
        // (The candidates copied only where the float choice takes them: keys on a line
        // have none.)
        let candidates = (!on_line).then(|| (first.clone(), first_plain.clone()));
        let (float_times, float_error) = float_keys(candidates);
        let rounded_error = measured_error(curve, &track, &float_times, true, tolerance);
        if rounded_error.max <= tolerance {
            return Ok(ChosenKeys {
                times: float_times,
                quantized: true,
                measured: Some(rounded_error),
            });
        }
        let (times, error) = choose(true, first, first_plain);
        let bytes = |keys: &[f32], per: usize| keys.len() * (4 + track.dim * per);
        let ways = [
            (bytes(&times, 2), error, &times, true),
            (bytes(&float_times, 4), float_error, &float_times, false),
            (bytes(&float_times, 2), rounded_error, &float_times, true),
        ];
        let meeting = ways
            .iter()
            .filter(|w| w.1.max <= tolerance)
            .min_by_key(|w| w.0);
        let (_, measured, times, quantized) = meeting.unwrap_or_else(|| {
            ways.iter()
                .min_by(|a, b| a.1.max.total_cmp(&b.1.max))
                .expect("three ways")
        });
        Ok(ChosenKeys {
            times: times.to_vec(),
            quantized: *quantized,
            measured: Some(*measured),
        })
    })
}

/// The curve's values at a channel's candidates, as [`chosen_times`] checks them: `plain`
/// as f32 values are written, and, where the channel is quantized, `rounded` to 16 bits.
struct CandidateValues {
    plain: Vec<f32>,
    rounded: Option<Vec<f32>>,
}

impl CandidateValues {
    /// The values as written: the ends of every piece.
    fn written(&self) -> &[f32] {
        self.rounded.as_deref().unwrap_or(&self.plain)
    }

    /// The candidates at `times` with these values and `probed`, each piece held to
    /// `share` of the tolerance: its ends as written, the points it passes over as the
    /// curve's.
    fn check<'a>(
        &'a self,
        path: track::TargetPath,
        dim: usize,
        times: &'a [f32],
        probed: &'a (Vec<f64>, Vec<f64>),
        share: f64,
    ) -> Candidates<'a> {
        let checked = Candidates::new(path, dim, times, self.written(), probed, share);
        match self.rounded {
            Some(_) => checked.with_reference(&self.plain),
            None => checked,
        }
    }
}

/// Keys chosen by `choose` (given the share of the tolerance a piece may use, and whether
/// to refine its candidates for it) and measured as the report measures them (in 16 bits
/// where `quantized`); where the checks (at points) passed a piece that the measure
/// (everywhere) finds beyond the tolerance, chosen again with less of it to use, at most
/// half as much a time, up to `tries` times in all. Candidates are refined for the smaller
/// share where the error was more than twice the tolerance (the points checked missed
/// more than a share can make up) and from the [`GUARD_TRIES`]th try on.
fn guarded(
    curve: &Curve<'_>,
    track: &Track,
    quantized: bool,
    tolerance: f64,
    tries: usize,
    mut choose: impl FnMut(f64, bool) -> Vec<f32>,
) -> (Vec<f32>, ErrorStats) {
    let mut share = margin(curve);
    let mut refines = true;
    for attempt in 1.. {
        let chosen = choose(share, refines);
        let measured = measured_error(curve, track, &chosen, quantized, tolerance);
        let error = measured.max;
        if attempt == tries || error <= tolerance {
            return (chosen, measured);
        }
        // As much less as the error was over, and a little more; half at the least.
        share *= (GUARD_SHRINK * tolerance / error).max(0.5);
        refines = error > 2.0 * tolerance || attempt >= GUARD_TRIES;
    }
    unreachable!("the last try returns")
}

/// How many times [`chosen_times`] chooses a channel's keys at most, until the measure
/// finds them within the tolerance, each time with the share of the tolerance before
/// shrunk by the error's overshoot and by [`GUARD_SHRINK`], to half at the least (twice as
/// many where keys lie anywhere; the last choice stands either way: a grid too coarse for
/// the tolerance is warned of).
const GUARD_TRIES: usize = 4;
const GUARD_SHRINK: f64 = 0.99;

/// The error of `track`'s curve played from keys at `times` (in 16 bits where `quantized`,
/// rounded by [`round_keys`] for `tolerance`), measured as [`bake_channel`] measures the
/// keys it writes, to the bit.
fn measured_error(
    curve: &Curve<'_>,
    track: &Track,
    times: &[f32],
    quantized: bool,
    tolerance: f64,
) -> ErrorStats {
    if !quantized {
        let mut values = vec![0.0; times.len() * track.dim];
        return bake_and_measure(curve, CHOSEN_KEYS, track, times, &mut values);
    }
    let mut values = written_values(curve, track, times, CHOSEN_KEYS);
    round_keys(
        curve,
        track.location.path,
        track.dim,
        times,
        &mut values,
        tolerance,
    );
    let samples = SampleView {
        times,
        values: &values,
        dim: track.dim,
    };
    measure::baking_error(curve, samples, track.location.path, None)
}

/// How keys chosen by tolerance are baked at their times: each at its own time, as a
/// frame-rate walk over the times given takes them (its rate then plays no part).
const CHOSEN_KEYS: Rule = Rule::FpsAndKeys(1.0);

/// The indices of `candidates` (increasing times) that are key times of `keys` (increasing),
/// as f32.
fn keys_among(candidates: &[f32], keys: &[f64]) -> Vec<usize> {
    let mut next = 0;
    let mut at = Vec::with_capacity(keys.len());
    for (k, &t) in candidates.iter().enumerate() {
        while next < keys.len() && (keys[next] as f32) < t {
            next += 1;
        }
        if next < keys.len() && keys[next] as f32 == t {
            at.push(k);
        }
    }
    at
}

/// The values of `curve` at `times` as they will be written in floats: baked by `rule`.
fn written_values(curve: &Curve<'_>, track: &Track, times: &[f32], rule: Rule) -> Vec<f32> {
    let mut values = vec![0.0; times.len() * track.dim];
    bake::bake_values(curve, rule, &track.values, times, &mut values);
    values
}

/// Under `--tolerance`: where channels reading one key-time accessor weigh less keyed at
/// the union of their chosen times, sharing one time accessor ([`shared_times`]), and each
/// still stays within its tolerance there (measured as the keys were chosen, or taken from
/// `measured` where the series is the channel's own), they take it. Returns the channels
/// that took such times, each with its error there as the bake would measure it.
fn share_chosen_times(
    asset: &Asset,
    prepared: &[Outcome],
    computed: &mut [Option<Vec<f32>>],
    measured: &[Option<ErrorStats>],
    quantized: &[bool],
    options: &Options,
) -> Result<Vec<(usize, ErrorStats)>> {
    let mut groups: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (i, p) in prepared.iter().enumerate() {
        if let (Outcome::Ready(c), Some(_)) = (p, &computed[i]) {
            if c.interpolation != Interpolation::Step {
                let l = &c.location;
                let input = asset.root.animations[l.animation].samplers[l.sampler]
                    .input
                    .value();
                groups.entry((l.animation, input)).or_default().push(i);
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = groups.into_values().filter(|g| g.len() > 1).collect();
    groups.sort_unstable();
    let channel = |i: usize| match &prepared[i] {
        Outcome::Ready(c) => c,
        _ => unreachable!("groups hold ready channels"),
    };
    // The channels that take a series, each with its error there.
    type Takers = Vec<(usize, ErrorStats)>;
    let decided: Vec<Option<(Vec<f32>, Takers)>> = in_order(
        groups
            .par_iter()
            .map(|group| {
                let chosen: Vec<Chosen<'_>> = group
                    .iter()
                    .map(|&i| Chosen {
                        times: computed[i].as_deref().unwrap_or_default(),
                        value_bytes: channel(i).dim * if quantized[i] { 2 } else { 4 },
                    })
                    .collect();
                // The accessor's own times, where the rule lets keys lie there.
                let keys = match options.rule {
                    Rule::Fps(_) => None,
                    Rule::Du(_) | Rule::FpsAndKeys(_) => {
                        let track = track::read_checked(asset, channel(group[0]).location.clone())?;
                        Some(track.times.iter().map(|&t| t as f32).collect::<Vec<f32>>())
                    }
                };
                let Some((union, takers)) = shared_times(&chosen, keys.as_deref()) else {
                    return Ok(None);
                };
                let (mut fitting, mut errors) = (Vec::new(), Vec::new());
                for k in takers {
                    let i = group[k];
                    let c = channel(i);
                    // Every channel has a tolerance under `--tolerance`, the only time this
                    // runs; the bake rounds its keys for the same one.
                    let Some(tolerance) = options.tolerance_of(&c.location) else {
                        continue;
                    };
                    // A series that is the channel's own was measured when chosen.
                    let error = match (&measured[i], computed[i].as_deref() == Some(&union[..])) {
                        (Some(error), true) => *error,
                        _ => measured_at(asset, c, options, tolerance, quantized[i], &union)?,
                    };
                    if error.max <= tolerance {
                        fitting.push(k);
                        errors.push((i, error));
                    }
                }
                // Checked again with the takers that fit: still lighter?
                let lighter = saving(&chosen, &union, &fitting).is_some();
                Ok(lighter.then_some((union, errors)))
            })
            .collect(),
    )?;
    let mut taken = Vec::new();
    for (union, members) in decided.into_iter().flatten() {
        for (i, error) in members {
            computed[i] = Some(union.clone());
            taken.push((i, error));
        }
    }
    Ok(taken)
}

/// The error of `channel`'s playback keyed at `times` (in 16 bits where `quantized`,
/// rounded for `tolerance`) against its curve, as the report measures it.
fn measured_at(
    asset: &Asset,
    channel: &CheckedChannel,
    options: &Options,
    tolerance: f64,
    quantized: bool,
    times: &[f32],
) -> Result<ErrorStats> {
    let track = track::read_checked(asset, channel.location.clone())?;
    with_curve(&track, options, |curve, _| {
        Ok(measured_error(curve, &track, times, quantized, tolerance))
    })
}

/// Fits `options`' method to `track` and hands `body` the curve and the end condition it
/// was fitted with (`auto` resolved).
fn with_curve<R>(
    track: &Track,
    options: &Options,
    body: impl FnOnce(&Curve<'_>, Ends) -> Result<R>,
) -> Result<R> {
    let method = options.method;
    let fitted = fitted_track(method, track);
    // `auto` is decided by looking at every key: not for methods that have no ends to set.
    let ends = if method.uses_ends() {
        options.ends
    } else {
        Ends::Paper
    };
    let input = Input::from_track(&fitted, ends);
    let curve = method.fit(&input).map_err(|e| e.at(&track.location))?;
    body(&curve, input.ends)
}

/// How many samples baking `channel` by `rule` will write, at most.
fn planned_samples(channel: &CheckedChannel, rule: Rule) -> u64 {
    if channel.interpolation == Interpolation::Step {
        return 2 * channel.keys as u64;
    }
    bake::planned_samples(rule, channel.keys, channel.first, channel.last)
}

/// Reads one channel and decides what to do with it.
fn prepare(asset: &Asset, location: Location, options: &Options) -> Result<Outcome> {
    if !options.paths.contains(&location.path) {
        return Ok(Outcome::Untouched);
    }
    if location.path == track::TargetPath::Pointer && !floats_out(asset, &location) {
        // A boolean or an integer (a node's visibility, a texture's coordinate set): no
        // curve passes between its values.
        return Ok(Outcome::Skipped(SkippedChannel {
            id: ChannelId::new(&location, sampler_interpolation(asset, &location)),
            keys: 0,
            reason: "a pointer to a property that is not a float: carried over unchanged"
                .to_string(),
        }));
    }
    if let Some(accessor) = keys_not_stored(asset, &location) {
        // A valid file may leave an accessor's bytes out (zeros, or a buffer it does not
        // carry): there are no keys to resample.
        return Ok(Outcome::Skipped(SkippedChannel {
            id: ChannelId::new(&location, sampler_interpolation(asset, &location)),
            keys: 0,
            reason: format!(
                "accessor {accessor} stores no data in the file (no buffer view, or a buffer \
                 of no bytes): carried over unchanged"
            ),
        }));
    }
    let keep_times = options.rule.keeps_keys();
    let channel = match track::check(asset, location.clone(), keep_times) {
        Ok(channel) => channel,
        Err(e) if options.skip_invalid && matches!(e.kind, ErrorKind::Invalid(_)) => {
            return Ok(Outcome::Skipped(SkippedChannel {
                id: ChannelId::new(&location, sampler_interpolation(asset, &location)),
                keys: 0,
                reason: format!("invalid animation data, carried over unchanged: {e}"),
            }));
        }
        Err(e) => return Err(e),
    };
    let stepped = channel.interpolation == Interpolation::Step;
    if (stepped && options.steps == Steps::Keep) || channel.keys == 1 {
        let reason = if channel.keys == 1 {
            SINGLE_KEY_REASON
        } else {
            STEP_REASON
        };
        return Ok(Outcome::Skipped(SkippedChannel {
            id: ChannelId::new(&channel.location, channel.interpolation),
            keys: channel.keys,
            reason: reason.to_string(),
        }));
    }
    if !stepped {
        let planned = planned_samples(&channel, options.rule);
        if planned > bake::MAX_SAMPLES {
            return Err(Error::request(format!(
                "{planned} samples over {} s exceed the limit of {} per channel; use a larger --du or a lower --fps",
                channel.duration(),
                bake::MAX_SAMPLES
            ))
            .at(&channel.location));
        }
    }
    Ok(Outcome::Ready(Box::new(channel)))
}

/// The first accessor of the channel at `location`'s sampler (input, then output) whose
/// elements the file does not store: no buffer view and no sparse data (all zeros), or a
/// view in a buffer of no bytes that is not a decoded compressed view.
fn keys_not_stored(asset: &Asset, location: &Location) -> Option<usize> {
    let sampler = &asset.root.animations[location.animation].samplers[location.sampler];
    [sampler.input.value(), sampler.output.value()]
        .into_iter()
        .find(|&a| {
            let accessor = &asset.root.accessors[a];
            match accessor.buffer_view {
                None => accessor.sparse.is_none(),
                Some(view) => {
                    let buffer = asset.root.buffer_views[view.value()].buffer.value();
                    asset.buffers.is_placeholder(buffer)
                        && asset.buffers.decoded_view(view.value()).is_none()
                }
            }
        })
}

/// Whether the channel at `location` keys floats (its output accessor's components are
/// FLOAT, not normalized integers).
fn floats_out(asset: &Asset, location: &Location) -> bool {
    let sampler = &asset.root.animations[location.animation].samplers[location.sampler];
    let output = &asset.json["accessors"][sampler.output.value()];
    output["componentType"].as_u64() == Some(5126) && output["normalized"] != true
}

/// `hermite` follows a CUBICSPLINE source's own tangents, which LINEAR channels do not have:
/// where the run has CUBICSPLINE channels, the others (STEP aside, which has its own rule)
/// are carried over and listed under `skipped`. A run with none keeps them, so that
/// fitting fails with the method's own error: nothing in it could be resampled so.
fn skip_where_hermite_cannot_apply(prepared: &mut [Outcome], options: &Options) {
    if options.method.name() != crate::curve::methods::Hermite.name() {
        return;
    }
    let applies = |c: &CheckedChannel| c.interpolation == Interpolation::CubicSpline;
    let any = prepared
        .iter()
        .any(|p| matches!(p, Outcome::Ready(c) if applies(c)));
    if !any {
        return;
    }
    for outcome in prepared.iter_mut() {
        if let Outcome::Ready(c) = outcome {
            if !applies(c) && c.interpolation != Interpolation::Step {
                *outcome = Outcome::Skipped(SkippedChannel {
                    id: ChannelId::new(&c.location, c.interpolation),
                    keys: c.keys,
                    reason: format!(
                        "method hermite follows CUBICSPLINE tangents, which a {} channel does not \
                         have: carried over unchanged",
                        c.interpolation.name()
                    ),
                });
            }
        }
    }
}

/// The interpolation a channel's sampler names (LINEAR where it names none known), for
/// reporting a channel whose data is not read.
fn sampler_interpolation(asset: &Asset, location: &Location) -> Interpolation {
    use gltf::json::animation::Interpolation as I;
    use gltf::json::validation::Checked;
    match asset.root.animations[location.animation].samplers[location.sampler].interpolation {
        Checked::Valid(I::Step) => Interpolation::Step,
        Checked::Valid(I::CubicSpline) => Interpolation::CubicSpline,
        _ => Interpolation::Linear,
    }
}

/// Bakes one planned channel at `times`: reads it again, fits the method, fills its values
/// (in a buffer from `recycled`) and measures both errors (its baking error is `measured`
/// where the key choice measured it at these times). Returns the report's row and the
/// values.
fn bake_channel(
    asset: &Asset,
    planned: &Planned,
    times: &[f32],
    measured: Option<ErrorStats>,
    options: &Options,
    recycled: &Recycled,
) -> Result<(ChannelReport, Vec<f32>)> {
    let track = track::read_checked(asset, planned.location.clone())?;
    debug_assert_eq!((track.len(), track.dim), (planned.keys, planned.dim));
    if track.interpolation == Interpolation::Step {
        // Whatever `--method` says, the curve is the source's own, so the report names
        // `source`.
        let input = Input::from_track(&track, Ends::Paper);
        let mut samples = bake::bake_step(&input.keys);
        debug_assert_eq!(samples.times, times);
        if planned.quantized {
            // Measured against the values as a player reads them back.
            quantize(&mut samples.values, track.dim, track.location.path);
        }
        let curve = Curve::new(input.keys, Shape::Step);
        let name = SourceInterpolation.name();
        let baking_error = if options.measure {
            measure::baking_error(&curve, samples.view(), track.location.path, None)
        } else {
            ErrorStats::default()
        };
        let row = report_row(
            options,
            &track,
            name,
            None,
            samples.len(),
            baking_error,
            ErrorStats::default(),
        );
        return Ok((row, samples.values));
    }
    let method = options.method;
    // With a tolerance, the samples are the chosen keys, at times of their own.
    let rule = match options.tolerance {
        Some(_) => CHOSEN_KEYS,
        None => options.rule,
    };
    with_curve(&track, options, |curve, ends| {
        let mut values = recycled.take(times.len() * track.dim);
        let path = track.location.path;
        // Where the key choice measured these keys (at these times, with these values), its
        // figure stands.
        let baking_error = if planned.quantized {
            // Measured against the values as a player reads them back.
            crate::bake::bake_values(curve, rule, &track.values, times, &mut values);
            match options.tolerance_of(&track.location) {
                // The keys were chosen with their codes so rounded.
                Some(tolerance) => {
                    round_keys(curve, path, track.dim, times, &mut values, tolerance)
                }
                None => quantize(&mut values, track.dim, path),
            }
            let samples = SampleView {
                times,
                values: &values,
                dim: track.dim,
            };
            match (options.measure, measured) {
                (false, _) => ErrorStats::default(),
                (true, Some(measured)) => measured,
                (true, None) => measure::baking_error(curve, samples, track.location.path, None),
            }
        } else if options.measure && measured.is_none() {
            bake_and_measure(curve, rule, &track, times, &mut values)
        } else {
            crate::bake::bake_values(curve, rule, &track.values, times, &mut values);
            measured.filter(|_| options.measure).unwrap_or_default()
        };
        // A cubic may overshoot its keys past the largest f32 (keys near ±3.4e38); lines and
        // slerp stay within their keys, so only Hermite curves are checked.
        if matches!(curve.shape, Shape::Hermite { .. }) {
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                let sample = k / track.dim;
                return Err(Error::invalid(format!(
                    "method {}'s curve leaves the range of f32 at t = {} s (sample {sample}): \
                     its values are too large to write",
                    method.name(),
                    times[sample]
                ))
                .at(&track.location));
            }
        }
        let samples = SampleView {
            times,
            values: &values,
            dim: track.dim,
        };
        // `source` is the reference itself.
        let deviation = if method.name() == SourceInterpolation.name() || !options.measure {
            ErrorStats::default()
        } else {
            let source = SourceInterpolation.fit(&Input::from_track(&track, Ends::Paper))?;
            measure::deviation(curve, &source, path)
        };
        let ends = method.uses_ends().then_some(ends);
        let row = report_row(
            options,
            &track,
            method.name(),
            ends,
            samples.len(),
            baking_error,
            deviation,
        );
        Ok((row, values))
    })
}

/// Bakes `curve` into `values` at `times` and measures its baking error, reading the
/// curve's values at the samples from the bake itself where it can give them
/// ([`crate::bake::bake_values_exact`]), in a buffer each thread keeps from channel to
/// channel (so that only its first fill zeroes it), up to [`EXACT_KEPT`] values: a thread
/// of a long-lived caller does not hold its largest channel ever.
fn bake_and_measure(
    curve: &Curve<'_>,
    rule: Rule,
    track: &Track,
    times: &[f32],
    values: &mut [f32],
) -> ErrorStats {
    thread_local! {
        static EXACT: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    EXACT.with_borrow_mut(|buffer| {
        // Only where the bake gives exact values (by frame rate) is the buffer filled.
        let mut exact = crate::bake::bakes_exact(curve, rule).then(|| {
            if buffer.len() < values.len() {
                buffer.resize(values.len(), 0.0);
            }
            &mut buffer[..values.len()]
        });
        match exact {
            Some(ref mut exact) => {
                let kept = crate::bake::bake_values_exact(
                    curve,
                    rule,
                    &track.values,
                    times,
                    values,
                    exact,
                );
                debug_assert!(kept, "bakes_exact said so");
            }
            None => crate::bake::bake_values(curve, rule, &track.values, times, values),
        }
        let samples = SampleView {
            times,
            values,
            dim: track.dim,
        };
        let stats = measure::baking_error(curve, samples, track.location.path, exact.as_deref());
        if buffer.len() > EXACT_KEPT {
            *buffer = Vec::new();
        }
        stats
    })
}

/// The most f64 values (8 MiB) a thread keeps for [`bake_and_measure`] between channels.
const EXACT_KEPT: usize = 1 << 20;

/// The report's row for a channel baked into `keys_out` samples, with its two errors.
fn report_row(
    options: &Options,
    track: &Track,
    method: &str,
    ends: Option<Ends>,
    keys_out: usize,
    baking_error: ErrorStats,
    deviation: ErrorStats,
) -> ChannelReport {
    let path = track.location.path;
    let tolerance = options.tolerance_of(&track.location);
    ChannelReport {
        id: ChannelId::new(&track.location, track.interpolation),
        method: method.to_string(),
        ends,
        keys_in: track.len(),
        keys_out,
        start: track.times[0],
        end: track.times[track.len() - 1],
        units: report::units(path),
        baking_error,
        deviation_from_source: deviation,
        tolerance,
        // Filled in by the report, which has the output's layout.
        bytes_in: 0,
        bytes_out: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::asset::track::TargetPath;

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

    #[test]
    fn recycled_buffers_are_reused_within_their_capacity_and_bounded() {
        let recycled = Recycled::default();
        let first = recycled.take(10_000);
        assert_eq!(first, vec![0.0; 10_000]);
        let mut given = first;
        given.fill(7.0);
        let at = given.as_ptr();
        recycled.give(given);
        // Shorter: the same memory, its old values left for the bake to overwrite.
        let again = recycled.take(6_000);
        assert_eq!((again.len(), again.as_ptr()), (6_000, at));
        assert!(again.iter().all(|&v| v == 7.0));
        recycled.give(again);
        // Longer than any held: a new, zeroed buffer, the held one kept.
        let big = recycled.take(50_000);
        assert!(big.iter().all(|&v| v == 0.0) && big.as_ptr() != at);
        // Within the capacity: the tail past the old length zeroed.
        let grown = recycled.take(9_000);
        assert_eq!(grown.as_ptr(), at);
        assert!(
            grown[..6_000].iter().all(|&v| v == 7.0) && grown[6_000..].iter().all(|&v| v == 0.0)
        );
        // No more than a batch of values is held, in at most RECYCLED_MOST buffers, and
        // small ones are not held at all.
        recycled.give(vec![0.0; BATCH_VALUES]);
        recycled.give(grown);
        recycled.give(vec![0.0; RECYCLED_FROM - 1]);
        for _ in 0..2 * RECYCLED_MOST {
            recycled.give(vec![0.0; RECYCLED_FROM]);
        }
        let held = recycled.0.lock().unwrap();
        let sum: usize = held.buffers.iter().map(Vec::capacity).sum();
        assert_eq!(sum, held.values);
        assert!(held.values <= BATCH_VALUES, "{}", held.values);
        assert!(held.buffers.len() <= RECYCLED_MOST);
        assert!(held.buffers.iter().all(|v| v.capacity() >= RECYCLED_FROM));
        drop(big);
    }

    /// Options to resample every path by `method` and `rule`, STEP baked, measured.
    fn every_path(method: &str, rule: Rule) -> Options {
        Options {
            method: crate::curve::methods::by_name(method).unwrap(),
            rule,
            paths: TargetPath::ALL.to_vec(),
            steps: Steps::Bake,
            ..Options::default()
        }
    }

    #[test]
    fn planning_keeps_key_times_only_where_the_samples_need_them() {
        // By frame rate a channel's samples depend on its first and last key times alone:
        // planning keeps none of its keys, STEP's aside (its baked times depend on its
        // values). Under ΔU it keeps the times. Either way the samples are those of the
        // whole track, read again.
        let dir = crate::testdata();
        let mut seen = [0; 3];
        for (file, rule) in [
            ("step.glb", Rule::Fps(30.0)),
            ("BoxAnimated.gltf", Rule::Fps(24.0)),
            ("BoxAnimated.gltf", Rule::Du(0.1)),
            ("Fox.glb", Rule::Fps(120.0)),
        ] {
            let asset = Asset::open(&dir.join(file)).unwrap();
            let options = every_path("source", rule);
            for location in track::channels(&asset) {
                let outcome = prepare(&asset, location.clone(), &options).unwrap();
                let Outcome::Ready(channel) = &outcome else {
                    continue;
                };
                let whole = track::read(&asset, location).unwrap();
                let step = whole.interpolation == Interpolation::Step;
                let kept = channel.track.as_ref();
                assert_eq!(
                    kept.is_some(),
                    step || matches!(rule, Rule::Du(_)),
                    "{file}"
                );
                if let Some(kept) = kept {
                    assert_eq!(kept.times, whole.times, "{file}");
                    assert_eq!(kept.values.is_empty(), !step, "{file}");
                }
                assert_eq!(channel.keys, whole.len());
                assert_eq!(
                    (channel.first, channel.last),
                    (whole.times[0], whole.times[whole.len() - 1])
                );
                let expected = if step {
                    bake::bake_step(&Input::from_track(&whole, Ends::Paper).keys).times
                } else {
                    bake::sample_times(&whole.times, rule)
                };
                assert_eq!(
                    outcome.sample_times(&asset, &options).unwrap().times,
                    expected,
                    "{file}"
                );
                seen[if step {
                    0
                } else if kept.is_some() {
                    1
                } else {
                    2
                }] += 1;
            }
        }
        assert!(seen.iter().all(|&n| n > 0), "{seen:?}");
    }

    #[test]
    fn run_asset_into_streams_what_run_asset_holds() {
        let path = crate::testdata().join("BoxAnimated.gltf");
        let asset = Asset::open(&path).unwrap();
        let options = every_path("cm", Rule::Fps(60.0));
        for out in ["out.glb", "out.gltf"] {
            let (report, files) = resample_asset(&asset, FsPath::new(out), &options).unwrap();
            let (mut main, mut bin) = (Vec::new(), Vec::new());
            let bin_out = out.ends_with(".gltf").then_some(&mut bin as &mut dyn Write);
            let streamed =
                resample_asset_into(&asset, FsPath::new(out), &options, &mut main, bin_out)
                    .unwrap();
            assert_eq!(files[0].bytes, main, "{out}");
            if out.ends_with(".gltf") {
                assert_eq!(files[1].bytes, bin);
            }
            assert_eq!(
                serde_json::to_string(&report).unwrap(),
                serde_json::to_string(&streamed).unwrap()
            );
        }
        // A .gltf needs somewhere for its .bin; a .glb has none.
        let mut main = Vec::new();
        let gltf = resample_asset_into(&asset, FsPath::new("o.gltf"), &options, &mut main, None);
        assert!(gltf.is_err());
        let mut bin = Vec::new();
        let glb = resample_asset_into(
            &asset,
            FsPath::new("o.glb"),
            &options,
            &mut main,
            Some(&mut bin),
        );
        assert!(glb.is_err());
    }
}
