//! The `gltf-resample` command line: argument parsing and error printing only; the work is
//! in the library.

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use gltf_resample::methods::{self, Method};
use gltf_resample::pipeline::{self, OutputFile};
use gltf_resample::track::Path;
use gltf_resample::{inspect, load::Asset, series, Error, ErrorKind};

const EXAMPLES: &str = "\
Examples:
  gltf-resample resample testdata/Fox.glb -o fox-cm.glb --method cm --du 0.1 --report fox.json
  gltf-resample resample walk.gltf -o walk-baked.gltf --method source --du 0.05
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
    /// Step ΔU of the local parameter u in (0, 1]: each segment between two keys gets
    /// u = ΔU, 2ΔU, ... and u = 1 (0.1 gives 10 samples a segment).
    #[arg(long, default_value_t = 0.1, value_parser = parse_du)]
    du: f64,
}

#[derive(Args)]
struct ResampleArgs {
    /// The input .gltf or .glb file (never modified).
    input: PathBuf,
    /// The output file: .glb, or .gltf with a sibling .bin.
    #[arg(short, long, value_parser = parse_output)]
    output: PathBuf,
    #[command(flatten)]
    common: Common,
    /// Animated properties to resample, comma-separated; other channels are carried over
    /// unchanged.
    #[arg(long, default_value = "translation", value_delimiter = ',', value_parser = parse_path)]
    paths: Vec<Path>,
    /// Write the JSON report here.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct CurveArgs {
    /// CSV file of points, one per row (stdin when absent).
    file: Option<PathBuf>,
    #[command(flatten)]
    common: Common,
    /// Write the points here (stdout when absent).
    #[arg(short, long)]
    output: Option<PathBuf>,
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

fn parse_output(s: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(s);
    pipeline::container_for(&path)
        .map(|_| path)
        .map_err(|_| format!("{s:?} must end in .glb or .gltf"))
}

fn parse_path(s: &str) -> Result<Path, String> {
    match Path::from_name(s) {
        Some(Path::Translation) => Ok(Path::Translation),
        Some(_) => Err(format!(
            "{s} channels are not resampled by this version yet; use translation"
        )),
        None => Err(format!(
            "unknown path {s:?}; one of translation, rotation, scale, weights"
        )),
    }
}

fn method(name: &str) -> &'static dyn Method {
    methods::by_name(name).expect("clap only lets registered names through")
}

fn main() -> ExitCode {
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
        Command::Inspect { file } => {
            let asset = Asset::open(&file)?;
            print!(
                "{}",
                inspect::listing(&asset).map_err(|e| e.in_file(&file))?
            );
            Ok(())
        }
    }
}

fn resample(args: ResampleArgs) -> Result<(), Error> {
    let mut paths = args.paths;
    paths.sort();
    paths.dedup();
    let options = pipeline::Options {
        method: method(&args.common.method),
        du: args.common.du,
        paths,
    };
    let resampled = pipeline::run(&args.input, &args.output, &options)?;
    let mut extra = Vec::new();
    if let Some(path) = &args.report {
        let mut bytes = serde_json::to_vec_pretty(&resampled.report).expect("reports serialize");
        bytes.push(b'\n');
        extra.push(OutputFile {
            path: path.clone(),
            bytes,
        });
    }
    let report = resampled.commit(extra)?;
    if !args.quiet {
        eprint!("{}", report.table());
    }
    Ok(())
}

fn curve(args: CurveArgs) -> Result<(), Error> {
    let text = match &args.file {
        Some(path) => std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?,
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
    match &args.output {
        Some(path) => {
            let mut bytes = Vec::new();
            series::interpolate(&parsed, method, args.common.du, &mut bytes)?;
            gltf_resample::atomic::write_all(&[OutputFile {
                path: path.clone(),
                bytes,
            }])
        }
        None => {
            let stdout = std::io::stdout();
            let mut lock = stdout.lock();
            series::interpolate(&parsed, method, args.common.du, &mut lock)?;
            lock.flush()
                .map_err(|e| Error::io(std::path::Path::new("<stdout>"), e))
        }
    }
}
