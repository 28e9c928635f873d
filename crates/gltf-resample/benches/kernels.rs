//! Each method's sampling kernel beside a memcpy of the same output bytes, in the same run
//! (criterion). A 3-D track of N keys (uneven times) is fitted once per method; the kernel
//! bakes it at ΔU = 0.1 (or `KERNEL_DU`) into f32 times and values in buffers allocated
//! beforehand (as the output buffer is), and the baseline copies as many bytes between two
//! buffers allocated beforehand. After the measurements, the throughput ratio kernel /
//! memcpy of each method is printed (the target is >= 0.8) two ways: from criterion's
//! mean times, and from the best of rounds that time memcpy and every kernel in turn
//! (interleaved, so that a neighbour's load on a shared machine falls on all of them alike).
//! The two differ where the caches hold the buffers: criterion repeats one benchmark at a
//! time, so its memcpy copies buffers the caches already hold, while in a round every
//! buffer has just been pushed out by the others', as a fresh output buffer is.
//!
//! Two sizes by default, because the baseline itself changes with them: 100 000 keys (16 MB
//! written a method), which the caches hold, so memcpy runs at cache speed and the kernels
//! are limited by their arithmetic; and 400 000 keys (64 MB), beyond them, where memcpy and
//! the kernels alike are limited by memory, both at memory's speed.
//!
//!   cargo bench --bench kernels              # both sizes
//!   cargo bench --bench kernels -- --quick   # criterion's quick mode, same sizes
//!   KERNEL_KEYS=10000 cargo bench --bench kernels -- --quick   # one size (CI smoke run)
//!   KERNEL_KEYS=10000 KERNEL_DU=0.01 cargo bench --bench kernels   # 100 samples a segment

use std::path::PathBuf;
use std::time::{Duration, Instant};

use std::hint::black_box;

use criterion::{Criterion, Throughput};
use gltf_resample::internals::bake_values;
use gltf_resample::internals::Interpolation;
use gltf_resample::internals::Keys;
use gltf_resample::internals::SplitMix64;
use gltf_resample::internals::{sample_times_into, Rule};
use gltf_resample::internals::{Ends, Input, Method, SourceTangents, REGISTRY};

/// The criterion group of the kernels at `n` keys (and the folder of its estimates).
fn group_name(n: usize) -> String {
    format!("kernels-{n}-keys")
}

struct Data {
    times: Vec<f64>,
    values: Vec<f64>,
    quaternions: Vec<f64>,
    tangents: Vec<f64>,
}

fn data(n: usize) -> Data {
    let mut rng = SplitMix64::new(5);
    let mut t = 0.0;
    let times = (0..n)
        .map(|_| {
            t += 1.0 / 30.0 * (0.7 + 0.6 * rng.next_f64());
            t
        })
        .collect();
    let values = (0..3 * n)
        .map(|k| ((k as f64) * 0.01).sin() + 0.1 * rng.next_f64())
        .collect();
    // A rotation about a wandering axis, for the slerp kernel.
    let quaternions = (0..n)
        .flat_map(|k| {
            let a = 0.02 * k as f64;
            let (x, y, z): (f64, f64, f64) = (a.sin(), (0.7 * a).cos(), 1.0);
            let l: f64 = (x * x + y * y + z * z).sqrt();
            let (s, c) = (0.5 * a).sin_cos();
            [s * x / l, s * y / l, s * z / l, c]
        })
        .collect();
    Data {
        times,
        values,
        quaternions,
        tangents: vec![0.5; 3 * n],
    }
}

/// One case to time: a method's 3-D curve, or slerp on quaternions (`dim` 4).
struct Case<'a> {
    name: &'static str,
    curve: gltf_resample::internals::Curve<'a>,
    keys: &'a [f64],
    dim: usize,
}

/// Every method's 3-D curve, then slerp, fitted on `d`.
fn cases(d: &Data) -> Vec<Case<'_>> {
    let mut cases: Vec<Case<'_>> = REGISTRY
        .iter()
        .map(|method| {
            let input = Input {
                keys: Keys::new(&d.times, &d.values, 3),
                interpolation: Interpolation::CubicSpline,
                tangents: Some(SourceTangents {
                    incoming: &d.tangents,
                    outgoing: &d.tangents,
                }),
                ends: Ends::Paper,
            };
            Case {
                name: method.name(),
                curve: method.fit(&input).expect("fits"),
                keys: &d.values,
                dim: 3,
            }
        })
        .collect();
    // Rotation baked by slerp (LINEAR quaternions, `linear` and `source`).
    let input = Input {
        keys: Keys::rotations(&d.times, &d.quaternions),
        interpolation: Interpolation::Linear,
        tangents: None,
        ends: Ends::Paper,
    };
    let curve = gltf_resample::internals::SourceInterpolation
        .fit(&input)
        .expect("fits");
    cases.push(Case {
        name: "slerp",
        curve,
        keys: &d.quaternions,
        dim: 4,
    });
    cases
}

/// The output buffers of one size: sample times, and values of 3 and 4 components.
struct Buffers {
    times: Vec<f32>,
    values: [Vec<f32>; 2],
}

impl Buffers {
    /// A case's bake: its sample times, then its values (what a kernel writes).
    fn bake(&mut self, case: &Case<'_>, rule: Rule) {
        sample_times_into(case.curve.keys.times, rule, &mut self.times);
        let values = &mut self.values[case.dim - 3];
        bake_values(&case.curve, rule, case.keys, &self.times, values);
        black_box((&self.times, values));
    }
}

fn kernels(c: &mut Criterion, n: usize, du: f64) -> Vec<(&'static str, usize, f64)> {
    let d = data(n);
    let rule = Rule::Du(du);
    let cases = cases(&d);
    let mut group = c.benchmark_group(group_name(n));
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(2));
    let mut times = Vec::new();
    sample_times_into(&d.times, rule, &mut times);
    let count = times.len();
    let bytes_for = |dim: usize| count * (1 + dim) * 4;
    let src = vec![7u8; bytes_for(3)];
    let mut dst = vec![0u8; bytes_for(3)];
    let mut buffers = Buffers {
        times,
        values: [vec![0.0f32; count * 3], vec![0.0f32; count * 4]],
    };
    group.throughput(Throughput::Bytes(bytes_for(3) as u64));
    group.bench_function("memcpy", |b| {
        b.iter(|| dst.copy_from_slice(black_box(&src)))
    });
    for case in &cases {
        group.throughput(Throughput::Bytes(bytes_for(case.dim) as u64));
        group.bench_function(case.name, |b| b.iter(|| buffers.bake(case, rule)));
    }
    group.finish();
    // The same cases again, interleaved: a round times memcpy and then every case once,
    // and each keeps its best round. A neighbour's load on a shared machine slows whatever
    // runs at that moment; interleaving spreads it over all alike, and the best of many
    // rounds is what the code does when nothing interferes.
    let rounds = interleaved_rounds();
    let mut best = vec![f64::INFINITY; cases.len() + 1];
    for _ in 0..rounds {
        let start = Instant::now();
        dst.copy_from_slice(black_box(&src));
        black_box(&dst);
        best[0] = best[0].min(start.elapsed().as_secs_f64());
        for (i, case) in cases.iter().enumerate() {
            let start = Instant::now();
            buffers.bake(case, rule);
            best[i + 1] = best[i + 1].min(start.elapsed().as_secs_f64());
        }
    }
    let mut out = vec![("memcpy", 3, best[0])];
    out.extend(
        cases
            .iter()
            .zip(&best[1..])
            .map(|(c, &t)| (c.name, c.dim, t)),
    );
    out
}

/// Rounds of the interleaved measurement: 25, or 5 in criterion's quick mode, none when
/// nothing is measured (`--test`, `--list`, as `cargo test --benches` runs it).
fn interleaved_rounds() -> usize {
    let args: Vec<String> = std::env::args().collect();
    let has = |a: &str| args.iter().any(|x| x == a);
    if !has("--bench") || has("--list") || has("--test") {
        0
    } else if has("--quick") {
        5
    } else {
        25
    }
}

/// Criterion's point estimate of the mean time of `name`, in ns, from its saved estimates.
fn mean_ns(dir: &std::path::Path, name: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(name).join("new/estimates.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v["mean"]["point_estimate"].as_f64()
}

fn main() {
    let sizes: Vec<usize> = match std::env::var("KERNEL_KEYS").ok() {
        Some(s) => vec![s.parse().expect("KERNEL_KEYS: a number of keys")],
        None => vec![100_000, 400_000],
    };
    let du = std::env::var("KERNEL_DU")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
    let mut c = Criterion::default().configure_from_args();
    let interleaved: Vec<_> = sizes.iter().map(|&n| kernels(&mut c, n, du)).collect();
    c.final_summary();
    for (&n, best) in sizes.iter().zip(&interleaved) {
        print_ratios(n, du, best);
    }
}

/// Prints each kernel's throughput over memcpy's at `n` keys, two ways from this run:
/// criterion's mean times, and the best of the interleaved rounds (`best`: name, components,
/// seconds).
fn print_ratios(n: usize, du: f64, best: &[(&str, usize, f64)]) {
    // target/<profile>/deps/kernels-<hash> -> target/criterion/<group>
    let dir: PathBuf = std::env::current_exe()
        .ok()
        .and_then(|exe| {
            Some(
                exe.parent()?
                    .parent()?
                    .parent()?
                    .join("criterion")
                    .join(group_name(n)),
            )
        })
        .unwrap_or_default();
    let Some(copy) = mean_ns(&dir, "memcpy") else {
        return; // --test or --list: nothing was measured
    };
    // As many samples as the track gives (no f32 times collide on it); each a time and
    // `dim` values, in f32.
    let samples = 1 + (n - 1) * gltf_resample::internals::steps_per_segment(du);
    let bytes = |dim: usize| (samples * (dim + 1) * 4) as f64;
    let copy_bytes = bytes(3);
    // Throughput over memcpy's: (bytes / t) / (copy bytes / copy t).
    let ratio = |dim: usize, t: f64, copy_t: f64| bytes(dim) / t * copy_t / copy_bytes;
    let best_copy = best.first().map_or(f64::NAN, |b| b.2);
    println!(
        "\n{n} keys, ΔU {du}, {:.0} MB a 3-D bake: memcpy {:.1} GB/s (criterion's mean), \
         {:.1} GB/s (best of {} interleaved rounds)",
        copy_bytes / 1e6,
        copy_bytes / copy,
        copy_bytes / best_copy / 1e9,
        interleaved_rounds(),
    );
    println!("  kernel throughput / memcpy throughput:  criterion means   best interleaved");
    for &(name, dim, t) in &best[1..] {
        let mean = mean_ns(&dir, name).map_or(f64::NAN, |m| ratio(dim, m, copy));
        println!(
            "  {name:<12} {mean:>27.3}x {:>17.3}x",
            ratio(dim, t, best_copy)
        );
    }
}
