//! Each method's sampling kernel beside a memcpy of the same output bytes, in the same run:
//! fit a 3-D track of N keys (uneven times) and bake it at ΔU = 0.1 into f32 samples; the
//! baseline copies as many bytes as the samples occupy. Prints medians and the throughput
//! ratio kernel / memcpy (issue 5 asks for >= 0.8).
//!
//!   cargo bench --bench kernels            # 100 000 keys, 1 000 001 samples a method
//!   cargo bench --bench kernels -- --quick # 10 000 keys

use std::time::Instant;

use gltf_resample::curve::Keys;
use gltf_resample::methods::{Input, REGISTRY};
use gltf_resample::rng::SplitMix64;
use gltf_resample::sampling::{bake, Rule};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let n = if quick { 10_000 } else { 100_000 };
    let reps = if quick { 3 } else { 9 };
    let mut rng = SplitMix64::new(5);
    let mut t = 0.0;
    let times: Vec<f64> = (0..n)
        .map(|_| {
            t += 1.0 / 30.0 * (0.7 + 0.6 * rng.next_f64());
            t
        })
        .collect();
    let values: Vec<f64> = (0..3 * n)
        .map(|k| ((k as f64) * 0.01).sin() + 0.1 * rng.next_f64())
        .collect();
    let tangents = vec![0.5; 3 * n];
    println!(
        "{:<12} {:>12} {:>12} {:>10}",
        "method", "ms (median)", "GB/s", "vs memcpy"
    );
    for method in REGISTRY {
        let input = Input {
            keys: Keys::new(&times, &values, 3),
            interpolation: gltf_resample::track::Interpolation::CubicSpline,
            tangents: Some(gltf_resample::methods::SourceTangents {
                incoming: &tangents,
                outgoing: &tangents,
            }),
            ends: gltf_resample::methods::Ends::Paper,
        };
        let curve = method.fit(&input).expect("fits");
        let mut bytes = 0;
        let kernel = median(
            (0..reps)
                .map(|_| {
                    let start = Instant::now();
                    let s = bake(&curve, Rule::Du(0.1), &values);
                    let e = start.elapsed().as_secs_f64();
                    bytes = (s.times.len() + s.values.len()) * 4;
                    std::hint::black_box(s);
                    e
                })
                .collect(),
        );
        let src = vec![7u8; bytes];
        let mut dst = vec![0u8; bytes];
        let copy = median(
            (0..reps)
                .map(|_| {
                    let start = Instant::now();
                    dst.copy_from_slice(std::hint::black_box(&src));
                    std::hint::black_box(&dst);
                    start.elapsed().as_secs_f64()
                })
                .collect(),
        );
        println!(
            "{:<12} {:>12.2} {:>12.2} {:>9.3}x",
            method.name(),
            kernel * 1e3,
            bytes as f64 / kernel / 1e9,
            copy / kernel
        );
    }
}
