//! Each method's sampling kernel beside a memcpy of the same output bytes, in the same run
//! (criterion). A 3-D track of N keys (uneven times) is fitted once per method; the kernel
//! bakes it at ΔU = 0.1 (or `KERNEL_DU`) into f32 times and values in buffers allocated
//! beforehand (as the output buffer is), and the baseline copies as many bytes between two
//! buffers allocated beforehand. After the measurements, the throughput ratio kernel /
//! memcpy of each method is printed (issue 5 asks for >= 0.8).
//!
//! Two sizes by default, because the baseline itself changes with them: 100 000 keys (16 MB
//! written a method), which the caches hold, so memcpy runs at cache speed and the kernels
//! are limited by their arithmetic; and 400 000 keys (64 MB), beyond them, where memcpy and
//! the kernels alike are limited by memory, as in issue 5's figure of 7 GB/s for both.
//!
//!   cargo bench --bench kernels              # both sizes
//!   cargo bench --bench kernels -- --quick   # criterion's quick mode, same sizes
//!   KERNEL_KEYS=10000 cargo bench --bench kernels -- --quick   # one size (CI smoke run)
//!   KERNEL_KEYS=10000 KERNEL_DU=0.01 cargo bench --bench kernels   # 100 samples a segment

use std::path::PathBuf;
use std::time::Duration;

use std::hint::black_box;

use criterion::{Criterion, Throughput};
use gltf_resample::curve::{Keys, Space};
use gltf_resample::kernel::bake_values;
use gltf_resample::methods::{Ends, Input, Method, SourceTangents, REGISTRY};
use gltf_resample::rng::SplitMix64;
use gltf_resample::sampling::{sample_times_into, Rule};
use gltf_resample::track::Interpolation;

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

fn kernels(c: &mut Criterion, n: usize, du: f64) {
    let d = data(n);
    let rule = Rule::Du(du);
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
    group.throughput(Throughput::Bytes(bytes_for(3) as u64));
    group.bench_function("memcpy", |b| {
        b.iter(|| dst.copy_from_slice(black_box(&src)))
    });
    let mut values = vec![0.0f32; count * 3];
    for method in REGISTRY {
        let input = Input {
            keys: Keys::new(&d.times, &d.values, 3),
            interpolation: Interpolation::CubicSpline,
            tangents: Some(SourceTangents {
                incoming: &d.tangents,
                outgoing: &d.tangents,
            }),
            ends: Ends::Paper,
        };
        let curve = method.fit(&input).expect("fits");
        group.bench_function(method.name(), |b| {
            b.iter(|| {
                sample_times_into(&d.times, rule, &mut times);
                bake_values(&curve, rule, &d.values, &times, &mut values);
                black_box((&times, &values));
            })
        });
    }
    // Rotation baked by slerp (LINEAR quaternions, `linear` and `source`).
    let keys = Keys {
        times: &d.times,
        values: &d.quaternions,
        dim: 4,
        space: Space::Quaternion,
    };
    let input = Input {
        keys,
        interpolation: Interpolation::Linear,
        tangents: None,
        ends: Ends::Paper,
    };
    let curve = gltf_resample::methods::SourceInterpolation
        .fit(&input)
        .expect("fits");
    let mut values4 = vec![0.0f32; count * 4];
    group.throughput(Throughput::Bytes(bytes_for(4) as u64));
    group.bench_function("slerp", |b| {
        b.iter(|| {
            sample_times_into(&d.times, rule, &mut times);
            bake_values(&curve, rule, &d.quaternions, &times, &mut values4);
            black_box((&times, &values4));
        })
    });
    group.finish();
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
    for &n in &sizes {
        kernels(&mut c, n, du);
    }
    c.final_summary();
    for &n in &sizes {
        print_ratios(n, du);
    }
}

/// Prints each kernel's throughput over memcpy's at `n` keys, from criterion's estimates of
/// this run.
fn print_ratios(n: usize, du: f64) {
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
    let samples = 1 + (n - 1) * gltf_resample::sampling::steps_per_segment(du);
    let bytes = |dim: usize| (samples * (dim + 1) * 4) as f64;
    let copy_bytes = bytes(3);
    let copy_ns_per_byte = copy / copy_bytes;
    println!(
        "\n{n} keys, ΔU {du}, {:.0} MB a 3-D bake: memcpy {:.1} GB/s; kernel throughput / \
         memcpy throughput, same run:",
        copy_bytes / 1e6,
        copy_bytes / copy
    );
    let names = REGISTRY.iter().map(|m| (m.name(), 3)).chain([("slerp", 4)]);
    for (name, dim) in names {
        if let Some(t) = mean_ns(&dir, name) {
            println!("  {name:<12} {:>6.3}x", copy_ns_per_byte / (t / bytes(dim)));
        }
    }
}
