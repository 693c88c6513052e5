//! Geometry throughput.
//!
//! Targets (one core), with the figures measured on the project's 2-core machine (criterion's
//! interval of the mean, the closed-form construction paired against the paper's construction
//! with Brent's stretching in one session, `--save-baseline` then `--baseline`):
//! - `dlp_1024`: ≤ 60 ns per DLP (≤ 61 µs per batch). Measured 78–82 µs per batch after,
//!   92–93 µs before: the target is not met; an arctangent and a sine–cosine pair are about
//!   half of it (the profile), and each path needs one of each;
//! - `stretch_1024`: ≤ 0.4 µs per stretch (≤ 410 µs per batch). Measured 381–390 µs per batch
//!   after (safeguarded Newton on the closed form), 1.55–1.56 ms before (Brent).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Point2;
use std::hint::black_box;
use uav_coalitions::geometry::{dubins_longest_path, stretch_to_length, Pose};

fn cases() -> Vec<(Pose, Point2<f64>)> {
    // A fixed spread of poses and targets across the area (no RNG needed).
    (0..1024)
        .map(|i| {
            let f = i as f64;
            let pose = Pose::new(
                100.0 + (f * 37.0) % 800.0,
                100.0 + (f * 91.0) % 800.0,
                (f * 0.618) % std::f64::consts::TAU,
            );
            let target = Point2::new(
                100.0 + (f * 53.0 + 311.0) % 800.0,
                100.0 + (f * 17.0 + 127.0) % 800.0,
            );
            (pose, target)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let cases = cases();
    let mut group = c.benchmark_group("geometry");
    group.throughput(Throughput::Elements(cases.len() as u64));
    // Target: ≤ 60 ns per DLP, i.e. ≤ 61 µs per batch of 1024.
    group.bench_function("dlp_1024", |b| {
        b.iter(|| {
            let mut total = 0.0;
            for (pose, target) in &cases {
                total += dubins_longest_path(black_box(pose), black_box(target), 50.0)
                    .unwrap()
                    .length;
            }
            total
        })
    });
    let lengths: Vec<f64> = cases
        .iter()
        .map(|(p, t)| dubins_longest_path(p, t, 50.0).unwrap().length + 150.0)
        .collect();
    // Target: ≤ 0.4 µs per stretch, i.e. ≤ 410 µs per batch of 1024.
    group.bench_function("stretch_1024", |b| {
        b.iter(|| {
            let mut total = 0.0;
            for ((pose, target), &length) in cases.iter().zip(&lengths) {
                total += stretch_to_length(black_box(pose), black_box(target), 50.0, length)
                    .unwrap()
                    .radius;
            }
            total
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
