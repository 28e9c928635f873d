//! The `gltf-resample` command line: argument parsing and error printing only; the work is
//! in the library.

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// mimalloc: a file of many small JSON objects takes half the time to plan and write. Built
/// without transparent huge pages (`no_thp`): a fresh 2 MB page costs the kernel far more to
/// hand out than the small pages a run touches, most of all on virtual machines that return
/// freed memory to their host.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod interrupts;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use gltf_resample::lab::series;
use gltf_resample::methods::{self, Ends, Method};
use gltf_resample::{
    Asset, Durability, Error, ErrorKind, OutputFile, Rule, Steps, TargetPath, Tolerance,
};

const EXAMPLES: &str = "\
Examples:
  gltf-resample resample testdata/Fox.glb -o fox-cm.glb --method cm --du 0.1 --report fox.json
  gltf-resample resample walk.gltf -o walk-baked.gltf --paths all --method source --fps 60
  gltf-resample resample cycle.glb -o cycle-smooth.glb --paths all --method cm --ends loop
  gltf-resample inspect testdata/BoxAnimated.gltf
  printf '0,0\\n1,2\\n2,1\\n3,3\\n' | gltf-resample curve --method bp --du 0.25";

#[derive(Parser)]
#[command(
    name = "gltf-resample",
    version,
    about = "Re-interpolate glTF 2.0 animation channels with a chosen method and bake them to \
             dense LINEAR samples, with a report of what it cost.",
    after_help = EXAMPLES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Resample the channels of a glTF file and write a new one.
    #[command(after_help = EXAMPLES)]
    Resample(ResampleArgs),
    /// Interpolate a point series (CSV rows of numbers) under the paper's uniform
    /// parameterisation.
    #[command(after_help = EXAMPLES)]
    Curve(CurveArgs),
    /// Compare methods on a file's own channels: rebuild each from every k-th key and
    /// measure against the original.
    Compare(CompareArgs),
    /// Reproduce the paper's experiments (Table 1, Figures 1-3) as docs/paper-notes.md reads
    /// them, printed beside the paper's own numbers.
    Paper(PaperArgs),
    /// Measure what another tool did to an animation: B's channels against A's, played as
    /// glTF plays them, over time (max and rms in each path's units).
    Diff(DiffArgs),
    /// Write one self-contained HTML page that plays A and B side by side in three.js, with
    /// B's error against A over time, the channels ranked by error and the run's figures.
    #[command(after_help = EXAMPLES)]
    View(ViewArgs),
    /// List the animations and channels of a glTF file.
    Inspect {
        /// A .gltf or .glb file.
        file: PathBuf,
    },
}

#[derive(Args)]
struct Common {
    /// Interpolation method.
    #[arg(long, short, default_value = "cm", value_parser = method_parser())]
    method: String,
}

const DU_HELP: &str = "Step ΔU of the local parameter u in (0, 1]: each segment between two \
     keys gets u = ΔU, 2ΔU, ... and u = 1 (0.1 gives 10 samples a segment) [default: 0.1]";
const ENDS_HELP: &str = "End condition of cm, cmp, bp, centripetal and monotone: paper \
     (eq. 10, the paper's own), natural (zero curvature), clamped (start and stop at rest), \
     loop (cyclic clip: the seam is as smooth as any key), auto (loop where the first and \
     last keys agree, else paper)";

#[derive(Args)]
struct ResampleArgs {
    /// The input .gltf or .glb file (never modified). Several files, or folders (searched
    /// recursively), make a batch: OUTPUT is then a folder.
    #[arg(required = true, num_args = 1..)]
    input: Vec<PathBuf>,
    /// The output file (.glb, or .gltf with a sibling .bin), or in batch mode the output folder.
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    common: Common,
    #[arg(long, value_parser = parse_du, help = DU_HELP)]
    du: Option<f64>,
    /// Sample at F frames per second instead, at uniform times from each channel's first key
    /// to its last (always included).
    #[arg(long, value_parser = parse_fps, conflicts_with = "du")]
    fps: Option<f64>,
    /// With --fps: keep every original key besides the frame grid, so that no key is lost
    /// and the bake is faithful (under --du every key is kept anyway, and with
    /// --tolerance every original key stays among the keys written).
    #[arg(long)]
    keep_keys: bool,
    /// Write only the fewest LINEAR keys (of those --du or --fps would take; anywhere when
    /// neither is given) whose playback stays within these errors of the method's curve:
    /// translation=X,rotation=DEG,scale=R,weights=W,pointer=V in the report's units; paths
    /// not named take the defaults (1e-4, 0.1°, 1e-3, 1e-3, 1e-3). world=D instead bounds every node's
    /// world-space error (points at --shell from it, through the hierarchy) by D scene
    /// units, each channel's tolerance found to meet it.
    #[arg(long, value_name = "SPEC", num_args = 0..=1, default_missing_value = "")]
    tolerance: Option<String>,
    /// With --tolerance world=D: the shell distance of the world-space error, scene units
    /// (the error of a node is that of points this far from its origin along its axes)
    /// [default: 1 % of the skeleton's extent at rest].
    #[arg(long, value_parser = parse_positive)]
    shell: Option<f64>,
    /// Write rotations, and morph weights whose keys lie in [-1, 1], as normalized 16-bit
    /// integers, as core glTF allows: half their bytes, the rounding (under 0.004°, 1.5e-5)
    /// measured in the baking error and counted against --tolerance.
    #[arg(long)]
    quantize: bool,
    /// Animated properties to resample, comma-separated (translation, rotation, scale,
    /// weights, pointer: KHR_animation_pointer targets other than nodes) or `all`; other
    /// channels are carried over unchanged.
    #[arg(long, default_value = "translation", value_delimiter = ',', value_parser = parse_paths)]
    paths: Vec<Vec<TargetPath>>,
    #[arg(long, default_value = "auto", value_parser = parse_ends, help = ENDS_HELP)]
    ends: Ends,
    /// STEP channels: keep (carry them over unchanged) or bake (to LINEAR, jumps kept).
    #[arg(long, default_value = "keep", value_parser = parse_steps)]
    steps: Steps,
    /// Write the JSON report here, `-` for standard output (in batch mode: a folder, one
    /// NAME.report.json per file).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Carry channels with invalid animation data (non-finite values, key times that do not
    /// increase, counts that do not match) over unchanged, with a warning, instead of failing.
    #[arg(long)]
    skip_invalid: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    quiet: bool,
    /// Do not wait for the outputs to reach the disk (no fsync), as most tools do not:
    /// faster, most of all for many small files, and still atomic for any reader, but a
    /// crash or power loss soon after the run may leave an output empty or cut short.
    #[arg(long)]
    no_sync: bool,
}

#[derive(Args)]
struct CurveArgs {
    /// CSV file of points, one per row (stdin when absent).
    file: Option<PathBuf>,
    #[command(flatten)]
    common: Common,
    #[arg(long, default_value_t = 0.1, value_parser = parse_du, help = DU_HELP)]
    du: f64,
    #[arg(long, default_value = "paper", value_parser = parse_ends, help = ENDS_HELP)]
    ends: Ends,
    /// Write the points here (standard output when absent or `-`).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

#[derive(Args)]
struct CompareArgs {
    /// A .gltf or .glb file.
    file: PathBuf,
    /// Animated properties to compare, comma-separated, or `all`.
    #[arg(long, default_value = "all", value_delimiter = ',', value_parser = parse_paths)]
    paths: Vec<Vec<TargetPath>>,
    /// Methods to compare, comma-separated [default: every method that applies].
    #[arg(long, value_delimiter = ',', value_parser = method_parser())]
    methods: Vec<String>,
    /// Decimations: keep every k-th key (and the last).
    #[arg(long, default_value = "2,4,8", value_delimiter = ',', value_parser = clap::value_parser!(u32).range(2..))]
    keep_every: Vec<u32>,
    #[arg(long, default_value = "auto", value_parser = parse_ends, help = ENDS_HELP)]
    ends: Ends,
    /// Timing repetitions per channel (the median is reported, after one warm-up).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    repetitions: u32,
    /// Write the rows as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write a self-contained HTML page (tables and plots) here.
    #[arg(long)]
    html: Option<PathBuf>,
}

#[derive(Args)]
struct DiffArgs {
    /// The original .gltf or .glb file.
    a: PathBuf,
    /// The file to measure against it.
    b: PathBuf,
    /// Animated properties to compare, comma-separated, or `all`.
    #[arg(long, default_value = "all", value_delimiter = ',', value_parser = parse_paths)]
    paths: Vec<Vec<TargetPath>>,
    /// Write every channel's row as JSON here (`-` for standard output).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the page of `view` for A and B here.
    #[arg(long)]
    html: Option<PathBuf>,
    /// Also measure each node's world-space error: points this far from each node along
    /// its axes, through the hierarchy, in scene units [default, with no value: 1 % of A's
    /// skeleton's extent].
    #[arg(long, value_name = "S", num_args = 0..=1, value_parser = parse_positive)]
    shell: Option<Option<f64>>,
}

#[derive(Args)]
struct ViewArgs {
    /// The original .gltf or .glb file.
    a: PathBuf,
    /// The file to play beside it and measure against it (a resampled output, another
    /// tool's result).
    b: Option<PathBuf>,
    /// The page to write.
    #[arg(long, short)]
    output: PathBuf,
    /// Animated properties whose error is shown, comma-separated, or `all`.
    #[arg(long, default_value = "all", value_delimiter = ',', value_parser = parse_paths)]
    paths: Vec<Vec<TargetPath>>,
    /// The JSON report of the run that made B (`resample --report`), for the header's
    /// method, step, tolerance, keys and bytes.
    #[arg(long)]
    report: Option<PathBuf>,
}

#[derive(Args)]
struct PaperArgs {
    /// Seed of the random data.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Random y: walk (a random walk, which shows the paper's trends) or uniform.
    #[arg(long, default_value = "walk", value_parser = ["walk", "uniform"])]
    data: String,
    /// Write the results as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the tables (Markdown, CSV) and the figures (SVG) into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Smaller timing sizes and fewer repetitions (for smoke tests).
    #[arg(long)]
    quick: bool,
}

fn method_parser() -> impl TypedValueParser<Value = String> {
    PossibleValuesParser::new(
        methods::REGISTRY
            .iter()
            .map(|m| PossibleValue::new(m.name()).help(m.summary())),
    )
}

fn parse_du(s: &str) -> Result<f64, String> {
    let du: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if du.is_finite() && du > 0.0 && du <= 1.0 {
        Ok(du)
    } else {
        Err(format!("ΔU must be in (0, 1], got {s}"))
    }
}

/// A finite number above 0; `what` (with its space) begins the message otherwise.
fn positive(s: &str, what: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{what}must be > 0, got {s}"))
    }
}

fn parse_positive(s: &str) -> Result<f64, String> {
    positive(s, "")
}

fn parse_fps(s: &str) -> Result<f64, String> {
    positive(s, "frames per second ")
}

fn parse_paths(s: &str) -> Result<Vec<TargetPath>, String> {
    if s == "all" {
        return Ok(TargetPath::ALL.to_vec());
    }
    TargetPath::from_name(s).map(|p| vec![p]).ok_or_else(|| {
        format!("unknown path {s:?}; one of translation, rotation, scale, weights, all")
    })
}

fn parse_ends(s: &str) -> Result<Ends, String> {
    Ends::from_name(s).ok_or_else(|| {
        format!("unknown end condition {s:?}; one of paper, natural, clamped, loop, auto")
    })
}

fn parse_steps(s: &str) -> Result<Steps, String> {
    match s {
        "keep" => Ok(Steps::Keep),
        "bake" => Ok(Steps::Bake),
        _ => Err(format!("{s:?}: one of keep, bake")),
    }
}

fn method(name: &str) -> &'static dyn Method {
    methods::by_name(name).expect("clap only lets registered names through")
}

/// Has the C allocator keep the memory it is given back, for the next allocation. A run
/// allocates and frees the same large blocks over and over (each channel's keys, values
/// and batches); glibc would map most of them afresh and unmap them when freed, so that
/// every page of every channel was faulted in anew, costing system time for no gain in
/// memory (the blocks are reused, not added to).
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets the allocator's parameters; called first thing in main,
    // before any other thread exists.
    unsafe {
        // Blocks up to 32 MiB (glibc's largest threshold) from the heap rather than mapped
        // on their own, and freed memory kept rather than handed back to the system.
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}

fn main() -> ExitCode {
    keep_freed_memory();
    interrupts::install();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if matches!(e.kind, ErrorKind::Method(_)) && e.file.is_none() => {
            // A method that cannot apply to a point series is a usage error.
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Resample(args) => resample(args),
        Command::Curve(args) => curve(args),
        Command::Paper(args) => paper(args),
        Command::Compare(args) => compare(args),
        Command::Diff(args) => diff(args),
        Command::View(args) => view(args),
        Command::Inspect { file } => {
            let asset = Asset::open(&file)?;
            print_out(&gltf_resample::inspect(&asset).map_err(|e| e.in_file(&file))?)
        }
    }
}

/// Writes `text` to standard output ([`write_out`]).
fn print_out(text: &str) -> Result<(), Error> {
    write_out(|out| out.write_all(text.as_bytes()))
}

/// Writes `value` to standard output as pretty JSON and a newline ([`write_out`]).
fn json_out(value: &impl serde::Serialize) -> Result<(), Error> {
    write_out(|out| {
        serde_json::to_writer_pretty(&mut *out, value)?;
        writeln!(out)
    })
}

/// Writes to standard output with `write`. A reader that has gone (a pipe closed by `head`)
/// ends the output quietly; another failure is an error naming `<stdout>`.
fn write_out(write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), Error> {
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    match write(&mut lock).and_then(|()| lock.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::io(std::path::Path::new("<stdout>"), e))
        }
        _ => Ok(()),
    }
}

/// A usage error (exit 2) in clap's format.
fn usage_error(msg: String) -> ! {
    use clap::CommandFactory;
    Cli::command()
        .error(clap::error::ErrorKind::InvalidValue, msg)
        .exit()
}

fn resample(args: ResampleArgs) -> Result<(), Error> {
    let batch = args.input.len() > 1
        || args.input[0].is_dir()
        || args.output.is_dir()
        || args
            .output
            .to_string_lossy()
            .ends_with(std::path::MAIN_SEPARATOR);
    if !batch && gltf_resample::container_for(&args.output).is_err() {
        usage_error(format!(
            "output {:?} must end in .glb or .gltf",
            args.output
        ));
    }
    let paths = flat_paths(args.paths);
    let tolerance = args.tolerance.as_deref().map(|spec| {
        let mut t =
            Tolerance::parse(spec).unwrap_or_else(|e| usage_error(format!("--tolerance {e}")));
        t.shell = args.shell;
        t
    });
    if args.shell.is_some() && tolerance.is_none_or(|t| t.world.is_none()) {
        usage_error("--shell is the shell of --tolerance world=D: give that too".into());
    }
    let rule = match args.fps {
        Some(fps) if args.keep_keys => Rule::FpsAndKeys(fps),
        Some(fps) => Rule::Fps(fps),
        // With a tolerance and no grid, keys may go anywhere: candidates every 1/16 of
        // each segment (none on a LINEAR curve, whose pieces end where the closed form
        // finds).
        None if tolerance.is_some() && args.du.is_none() => Rule::Du(1.0 / 16.0),
        None => Rule::Du(args.du.unwrap_or(0.1)),
    };
    let options = gltf_resample::Options {
        method: method(&args.common.method),
        rule,
        paths,
        ends: args.ends,
        steps: args.steps,
        skip_invalid: args.skip_invalid,
        // The errors are only measured to be seen: in the table (not with --quiet, and
        // batch mode shows totals only) or in the report.
        // With a tolerance, always: the measure proves it met.
        measure: args.report.is_some() || !(args.quiet || batch) || args.tolerance.is_some(),
        durability: if args.no_sync {
            Durability::Unsynced
        } else {
            Durability::Synced
        },
        keys_anywhere: tolerance.is_some() && args.du.is_none() && args.fps.is_none(),
        quantize: args.quantize,
        tolerance,
        keep_keys: args.keep_keys,
        channel_tolerances: Default::default(),
    };
    if batch {
        if args.report.as_deref() == Some(std::path::Path::new("-")) {
            usage_error(
                "--report - (standard output) takes one input; a batch writes a folder".into(),
            );
        }
        return resample_batch(
            &args.input,
            &args.output,
            args.report.as_deref(),
            args.quiet,
            &options,
        );
    }
    let to_stdout = args.report.as_deref() == Some(std::path::Path::new("-"));
    let report_file = args.report.as_deref().filter(|_| !to_stdout);
    let report =
        gltf_resample::plan(&args.input[0], &args.output, &options)?.commit(report_file)?;
    if to_stdout {
        json_out(&report)?;
    }
    warn(&report, None);
    if !args.quiet {
        eprint!("{}", report.table());
    }
    Ok(())
}

/// The `warning:` lines of a run, shown even with --quiet (in a batch, each names its
/// `file`): channels carried over because their data is invalid, and channels that the
/// rule's grid kept from meeting their tolerance.
fn warn(report: &gltf_resample::Report, file: Option<&std::path::Path>) {
    let file = file
        .map(|f| format!("{}: ", gltf_resample::printable(&f.display().to_string())))
        .unwrap_or_default();
    for skip in report
        .skipped
        .iter()
        .filter(|s| s.reason.starts_with("invalid"))
    {
        // Data was not resampled.
        eprintln!(
            "warning: {file}animation {} channel {}: {}",
            skip.id.animation, skip.id.channel, skip.reason
        );
    }
    warn_over_tolerance(report, &file);
}

/// One `warning:` line where a channel missed its tolerance: the rule's grid kept its keys
/// from lying where they must, or the tolerance is finer than its f32 values resolve.
fn warn_over_tolerance(report: &gltf_resample::Report, file: &str) {
    let over: Vec<&gltf_resample::ChannelReport> = report
        .channels
        .iter()
        .filter(|c| c.tolerance.is_some_and(|t| c.baking_error.max > t))
        .collect();
    if let Some(worst) = over
        .iter()
        .max_by(|a, b| a.baking_error.max.total_cmp(&b.baking_error.max))
    {
        eprintln!(
            "warning: {file}{} channels exceed --tolerance (the largest error {:.3e} {} against \
             {:.3e}): on a grid too coarse for it, --keep-keys, or no --du or --fps, lets \
             keys fall where they must; no keys hold a tolerance finer than f32 rounds the \
             values",
            over.len(),
            worst.baking_error.max,
            worst.units,
            worst.tolerance.unwrap_or(0.0)
        );
    }
}

/// Batch mode: every file in parallel, a progress bar on a terminal, failures listed at the
/// end; exit 1 if any file failed.
fn resample_batch(
    inputs: &[PathBuf],
    out_dir: &std::path::Path,
    report_dir: Option<&std::path::Path>,
    quiet: bool,
    options: &gltf_resample::Options,
) -> Result<(), Error> {
    use gltf_resample::batch;
    use std::io::IsTerminal;
    let jobs = batch::plan(inputs, out_dir, report_dir)?;
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(jobs.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} files {elapsed} {msg}")
                .expect("a valid template"),
        );
        bar
    });
    let results = batch::run_all(&jobs, options, &|job, _| {
        if let Some(bar) = &bar {
            bar.set_message(
                job.input
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            );
            bar.inc(1);
        }
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let failed: Vec<&Error> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    for (job, report) in jobs.iter().zip(&results) {
        if let Ok(report) = report {
            warn(report, Some(&job.input));
        }
    }
    if !quiet {
        let keys: usize = results.iter().flatten().map(|r| r.totals.keys_out).sum();
        eprintln!(
            "{} files: {} resampled ({keys} keys written), {} failed",
            jobs.len(),
            jobs.len() - failed.len(),
            failed.len()
        );
    }
    for e in &failed {
        eprintln!("error: {e}");
    }
    if failed.is_empty() {
        Ok(())
    } else {
        std::process::exit(1)
    }
}

fn curve(args: CurveArgs) -> Result<(), Error> {
    let text = match &args.file {
        Some(path) => String::from_utf8(Asset::read_regular_file(path)?).map_err(|e| {
            Error::io(
                path,
                std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()),
            )
        })?,
        None => {
            let mut s = String::new();
            std::io::stdin()
                .read_to_string(&mut s)
                .map_err(|e| Error::io(std::path::Path::new("<stdin>"), e))?;
            s
        }
    };
    let name = args
        .file
        .clone()
        .unwrap_or_else(|| PathBuf::from("<stdin>"));
    let parsed = series::parse(&text).map_err(|e| e.in_file(&name))?;
    let method = method(&args.common.method);
    match args.output.as_ref().filter(|p| p.as_os_str() != "-") {
        Some(path) => {
            let mut bytes = Vec::new();
            series::interpolate(&parsed, method, args.du, args.ends, &mut bytes)?;
            let inputs: Vec<&std::path::Path> = args.file.as_deref().into_iter().collect();
            gltf_resample::write_all(
                &[OutputFile {
                    path: path.clone(),
                    bytes,
                }],
                &inputs,
            )
        }
        None => {
            let mut bytes = Vec::new();
            series::interpolate(&parsed, method, args.du, args.ends, &mut bytes)?;
            write_out(|out| out.write_all(&bytes))
        }
    }
}

fn paper(args: PaperArgs) -> Result<(), Error> {
    use gltf_resample::lab::paper;
    let data = if args.data == "uniform" {
        paper::Data::Uniform
    } else {
        paper::Data::Walk
    };
    let mut settings = paper::Settings::paper(args.seed, data);
    if args.quick {
        settings.timing_sizes = vec![100, 1_000, 10_000];
        settings.timing_repetitions = 3;
        settings.repetitions = 3;
    }
    let started = std::time::Instant::now();
    let results = paper::run(settings);
    let mut text = format!(
        "Table 1 (accuracy)\n\n{}\nFigures 1-3 (timing)\n\n{}\n",
        paper::table1_markdown(&results),
        paper::timing_markdown(&results)
    );
    text.push_str("Time per point, largest size over smallest (1 = linear time):\n");
    for (m, du, ratio) in paper::scaling(&results) {
        text.push_str(&format!("  {m:<8} ΔU {du:<5} {ratio:.2}\n"));
    }
    text.push_str(&format!("\n({:.1} s)\n", started.elapsed().as_secs_f64()));
    print_out(&text)?;
    let mut files = Vec::new();
    if let Some(path) = &args.json {
        files.push(OutputFile::json(path, &results));
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let mut put = |name: &str, text: String| {
            files.push(OutputFile {
                path: dir.join(name),
                bytes: text.into_bytes(),
            });
        };
        put("table1.md", paper::table1_markdown(&results));
        put("table1.csv", paper::table1_csv(&results));
        put("timing.md", paper::timing_markdown(&results));
        put("timing.csv", paper::timing_csv(&results));
        let figures = paper::figures(&results)
            .map_err(|e| Error::new(ErrorKind::Io(std::io::Error::other(e))).in_file(dir))?;
        for (name, svg) in figures {
            put(&name, svg);
        }
    }
    gltf_resample::write_all(&files, &[])
}

fn compare(args: CompareArgs) -> Result<(), Error> {
    use gltf_resample::lab::compare;
    let paths = flat_paths(args.paths);
    let methods: Vec<&'static dyn Method> = if args.methods.is_empty() {
        methods::REGISTRY.to_vec()
    } else {
        args.methods.iter().map(|m| method(m)).collect()
    };
    let options = compare::Options {
        paths,
        methods,
        keep_every: args.keep_every.iter().map(|&k| k as usize).collect(),
        ends: args.ends,
        repetitions: args.repetitions as usize,
    };
    let asset = Asset::open(&args.file)?;
    let result = compare::compare(&asset, &options).map_err(|e| e.in_file(&args.file))?;
    print_out(&result.table())?;
    let mut files = Vec::new();
    if let Some(path) = &args.json {
        files.push(OutputFile::json(path, &result));
    }
    if let Some(path) = &args.html {
        // The page of `view` with the file playing, the ranking under it.
        let page = view_page(&asset, None, &options.paths, None, path)?
            .with_section(&result.html_section());
        files.push(page_file(path, page));
    }
    write_beside(&files, &[&asset], &[])
}

fn diff(args: DiffArgs) -> Result<(), Error> {
    let paths = flat_paths(args.paths);
    let (a, b) = (Asset::open(&args.a)?, Asset::open(&args.b)?);
    let mut result = gltf_resample::diff(&a, &b, &paths)?;
    if let Some(shell) = args.shell {
        result.measure_world(&a, &b, shell)?;
    }
    let to_stdout = args.json.as_deref().is_some_and(|p| p.as_os_str() == "-");
    if to_stdout {
        json_out(&result)?;
    } else {
        print_out(&result.table())?;
    }
    let mut files = Vec::new();
    if let Some(p) = args.json.as_deref().filter(|_| !to_stdout) {
        files.push(OutputFile::json(p, &result));
    }
    if let Some(p) = &args.html {
        files.push(page_file(p, view_page(&a, Some(&b), &paths, None, p)?));
    }
    write_beside(&files, &[&a, &b], &[])
}

fn view(args: ViewArgs) -> Result<(), Error> {
    let a = Asset::open(&args.a)?;
    let b = args.b.as_deref().map(Asset::open).transpose()?;
    let report = match &args.report {
        Some(path) => {
            let text = Asset::read_regular_file(path)?;
            let value: serde_json::Value = serde_json::from_slice(&text).map_err(|e| {
                Error::new(ErrorKind::Invalid(format!("not a JSON report: {e}"))).in_file(path)
            })?;
            Some(value)
        }
        None => None,
    };
    let paths = flat_paths(args.paths);
    let page = page_file(
        &args.output,
        view_page(&a, b.as_ref(), &paths, report.as_ref(), &args.output)?,
    );
    let assets: Vec<&Asset> = std::iter::once(&a).chain(b.as_ref()).collect();
    let report: Vec<&std::path::Path> = args.report.iter().map(PathBuf::as_path).collect();
    let files = [page];
    write_beside(&files, &assets, &report)?;
    eprintln!(
        "{}: {} ({:.1} MB)",
        gltf_resample::printable(&args.output.display().to_string()),
        if b.is_some() {
            "A and B side by side"
        } else {
            "A"
        },
        files[0].bytes.len() as f64 / 1e6
    );
    Ok(())
}

/// The `view` page for `a` (and `b`), to be written to `path`, with a warning on standard
/// error where it is large enough to be slow in a browser.
fn view_page(
    a: &Asset,
    b: Option<&Asset>,
    paths: &[TargetPath],
    report: Option<&serde_json::Value>,
    path: &std::path::Path,
) -> Result<gltf_resample::Page, Error> {
    let page = gltf_resample::Page::new(a, b, paths, report)?;
    if page.is_large() {
        eprintln!(
            "warning: {}: the page is {} MiB; browsers take a while to open a page above {} MiB",
            gltf_resample::printable(&path.display().to_string()),
            page.html.len() >> 20,
            gltf_resample::Page::WARN_BYTES >> 20
        );
    }
    Ok(page)
}

/// `page` as the file to write at `path`.
fn page_file(path: &std::path::Path, page: gltf_resample::Page) -> OutputFile {
    OutputFile {
        path: path.to_path_buf(),
        bytes: page.html.into_bytes(),
    }
}

/// `--paths` as given (a list of lists), sorted and each once.
fn flat_paths(paths: Vec<Vec<TargetPath>>) -> Vec<TargetPath> {
    let mut paths: Vec<TargetPath> = paths.into_iter().flatten().collect();
    paths.sort();
    paths.dedup();
    paths
}

/// Writes `files`, none of which may be one of the files `assets` were read from, nor one
/// of `also_read`.
fn write_beside(
    files: &[OutputFile],
    assets: &[&Asset],
    also_read: &[&std::path::Path],
) -> Result<(), Error> {
    let read: Vec<PathBuf> = assets.iter().flat_map(|x| x.external_files()).collect();
    let inputs: Vec<&std::path::Path> = assets
        .iter()
        .map(|x| x.path.as_path())
        .chain(read.iter().map(PathBuf::as_path))
        .chain(also_read.iter().copied())
        .collect();
    gltf_resample::write_all(files, &inputs)
}
