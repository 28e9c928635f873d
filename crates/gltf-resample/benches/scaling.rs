//! Time per point across sizes (the paper's linear-time claim), for every method of the
//! timing experiment and each ΔU. Prints ns per point at each size and the exponent b of the
//! least-squares fit time ∝ points^b, and fails if some |b - 1| > 0.15: time is then not
//! linear in the number of points. (A ratio bound would be wrong: once the output outgrows
//! the caches, time per point steps up by a constant factor, which is still linear.)
//!
//!   cargo bench --bench scaling            # sizes 1e3 .. 1e6
//!   cargo bench --bench scaling -- --quick # sizes 1e2 .. 1e4 (CI smoke run: reports, never fails)

use gltf_resample::internals::SplitMix64;
use gltf_resample::internals::{random_points, time_one, Data, TIMING_METHODS};

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let sizes: &[usize] = if quick {
        &[100, 1_000, 10_000]
    } else {
        &[1_000, 10_000, 100_000, 1_000_000]
    };
    let reps = if quick { 3 } else { 5 };
    let mut rng = SplitMix64::new(42);
    let data: Vec<Vec<f64>> = sizes
        .iter()
        .map(|&n| random_points(&mut rng, Data::Walk, n))
        .collect();
    let mut failed = false;
    println!(
        "{:<8} {:>5} {}",
        "method",
        "ΔU",
        sizes.iter().map(|s| format!("{s:>10}")).collect::<String>()
    );
    for du in [0.1, 0.5, 0.01] {
        for method in TIMING_METHODS {
            let per_point: Vec<f64> = sizes
                .iter()
                .zip(&data)
                .map(|(&n, points)| time_one(points, method, du, reps).0 * 1e9 / n as f64)
                .collect();
            // log t = log(points) + log(per point): fit the slope of log t against log n.
            let xs: Vec<f64> = sizes.iter().map(|&n| (n as f64).ln()).collect();
            let ys: Vec<f64> = sizes
                .iter()
                .zip(&per_point)
                .map(|(&n, p)| (p * n as f64).ln())
                .collect();
            let (mx, my) = (
                xs.iter().sum::<f64>() / xs.len() as f64,
                ys.iter().sum::<f64>() / ys.len() as f64,
            );
            let slope = xs
                .iter()
                .zip(&ys)
                .map(|(x, y)| (x - mx) * (y - my))
                .sum::<f64>()
                / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
            let ok = (slope - 1.0).abs() <= 0.15;
            failed |= !ok;
            println!(
                "{method:<8} {du:>5} {} ns/point; time ∝ points^{slope:.3}{}",
                per_point
                    .iter()
                    .map(|p| format!("{p:>10.1}"))
                    .collect::<String>(),
                if ok { "" } else { "  NOT LINEAR" }
            );
        }
    }
    // The quick mode (tiny sizes, CI) only shows the bench still builds and runs: times of
    // microseconds on a shared machine are too noisy to judge linearity by.
    if failed && !quick {
        std::process::exit(1);
    }
}
