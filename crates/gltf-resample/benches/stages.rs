//! Where the end-to-end command of `bench/compare.sh` (`resample IN -o OUT --paths all --method source --fps 120`)
//! spends its CPU, stage by stage, on tracks like `tools/make_big_anim.py`'s: C channels of K
//! keys about 1/30 s apart (jittered by ±30 %), LINEAR, for each of translation (3-D),
//! rotation (quaternions, slerp) and scale (3-D, near 1). Per path it times, summed over the
//! channels: the sample times at 120 fps, the bake, the bake that also hands over its f64
//! values, and the measure of the baking error from those values (what the summary and the
//! report need, and `-q` skips). Each stage keeps its best of R rounds, the stages of a
//! round run in turn (interleaved, so that a neighbour's load on a shared machine falls on
//! all of them alike). Buffers are allocated once, before the rounds, and reused from
//! channel to channel, as the pipeline reuses its own.
//!
//!   cargo bench --bench stages                                   # 100 channels x 3000 keys
//!   STAGES_CHANNELS=4 STAGES_KEYS=300 STAGES_ROUNDS=2 cargo bench --bench stages  # CI
//!
//! Not a test: it prints, and fails only if a stage panics.

use std::hint::black_box;
use std::time::Instant;

use gltf_resample::internals::baking_error;
use gltf_resample::internals::SplitMix64;
use gltf_resample::internals::{bake_values, bake_values_exact};
use gltf_resample::internals::{sample_times_into, Rule, SampleView};
use gltf_resample::internals::{Curve, Keys, Space};
use gltf_resample::internals::{Ends, Input, Method, SourceInterpolation};
use gltf_resample::internals::{Interpolation, TargetPath};

fn env_or(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One channel's keys: times and values of `dim` components (4: unit quaternions).
struct Channel {
    times: Vec<f64>,
    values: Vec<f64>,
    dim: usize,
}

/// A channel of `keys` keys for `path`, seeded by `seed`: smooth motion with noise, values
/// stored as f32 (as a file stores them).
fn channel(path: TargetPath, keys: usize, seed: u64) -> Channel {
    let mut rng = SplitMix64::new(seed);
    let times: Vec<f64> = (0..keys)
        .map(|k| ((k as f64 + 0.3 * (rng.next_f64() - 0.5)) / 30.0) as f32 as f64)
        .collect();
    let phase = rng.next_f64() * 6.0;
    let mut values = Vec::new();
    for &t in &times {
        let a = phase + 1.3 * t + 0.05 * rng.next_f64();
        let v: Vec<f64> = match path {
            TargetPath::Rotation => {
                let (s, c) = (0.5 * a).sin_cos();
                let axis = [0.6 * (0.3 * t).cos(), 0.6 * (0.3 * t).sin(), 0.8];
                vec![s * axis[0], s * axis[1], s * axis[2], c]
            }
            TargetPath::Scale => vec![1.0 + 0.2 * a.sin(), 1.0 + 0.1 * a.cos(), 1.0],
            _ => vec![a.sin(), 0.5 * a.cos(), 0.1 * a],
        };
        values.extend(v.iter().map(|&x| x as f32 as f64));
    }
    let dim = if path == TargetPath::Rotation { 4 } else { 3 };
    Channel { times, values, dim }
}

/// The stages' names, in the order they run and print.
const STAGES: [&str; 4] = ["times", "bake", "bake + f64", "measure"];

/// The best time of each stage, summed over `channels`, in seconds.
fn stages(path: TargetPath, channels: &[Channel], rounds: usize) -> ([f64; 4], usize) {
    let rule = Rule::Fps(120.0);
    let curves: Vec<Curve<'_>> = channels
        .iter()
        .map(|c| {
            let keys = Keys {
                times: &c.times,
                values: &c.values,
                dim: c.dim,
                space: if c.dim == 4 {
                    Space::Quaternion
                } else {
                    Space::Vector
                },
            };
            let input = Input {
                keys,
                interpolation: Interpolation::Linear,
                tangents: None,
                ends: Ends::Paper,
            };
            SourceInterpolation.fit(&input).expect("fits")
        })
        .collect();
    let (mut times, mut values, mut exact) = (Vec::new(), Vec::new(), Vec::new());
    let mut samples = 0;
    let mut best = [f64::INFINITY; 4];
    for round in 0..rounds {
        let mut spent = [0.0; 4];
        for (c, curve) in channels.iter().zip(&curves) {
            let start = Instant::now();
            sample_times_into(&c.times, rule, &mut times);
            spent[0] += start.elapsed().as_secs_f64();
            let len = times.len() * c.dim;
            values.resize(len, 0.0f32);
            exact.resize(len, 0.0f64);
            let start = Instant::now();
            bake_values(curve, rule, &c.values, &times, &mut values[..len]);
            spent[1] += start.elapsed().as_secs_f64();
            black_box(&values);
            let start = Instant::now();
            let given = bake_values_exact(
                curve,
                rule,
                &c.values,
                &times,
                &mut values[..len],
                &mut exact[..len],
            );
            spent[2] += start.elapsed().as_secs_f64();
            assert!(given, "a LINEAR bake by frame rate gives its values");
            let view = SampleView {
                times: &times,
                values: &values[..len],
                dim: c.dim,
            };
            let start = Instant::now();
            black_box(baking_error(curve, view, path, Some(&exact[..len])));
            spent[3] += start.elapsed().as_secs_f64();
            if round == 0 {
                samples += times.len();
            }
        }
        for (b, s) in best.iter_mut().zip(spent) {
            *b = b.min(s);
        }
    }
    (best, samples)
}

fn main() {
    // `cargo bench` passes `--bench`; no other argument is read.
    let count = env_or("STAGES_CHANNELS", 100);
    let keys = env_or("STAGES_KEYS", 3000).max(2);
    let rounds = env_or("STAGES_ROUNDS", 10).max(1);
    println!(
        "{count} channels x {keys} keys a path, LINEAR, at 120 fps; best of {rounds} rounds, \
         summed over the channels"
    );
    print!("{:<12}", "path");
    for stage in STAGES {
        print!("{stage:>13}");
    }
    println!("{:>16}", "measure / bake");
    for path in [
        TargetPath::Translation,
        TargetPath::Rotation,
        TargetPath::Scale,
    ] {
        let channels: Vec<Channel> = (0..count)
            .map(|i| channel(path, keys, 17 + i as u64))
            .collect();
        let (best, samples) = stages(path, &channels, rounds);
        print!("{:<12}", path.name());
        for t in best {
            print!("{:>10.2} ms", t * 1e3);
        }
        println!("{:>15.2}x", best[3] / best[1]);
        print!("{:<12}", "  per sample");
        for t in best {
            print!("{:>10.1} ns", t * 1e9 / samples as f64);
        }
        println!();
    }
}
