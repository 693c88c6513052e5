//! Whole-mission solver timings.
//!
//! Target: a full PTCFA and a full OCFA mission with 20 UAVs and 20 locations, at sensor range
//! 1500 m and 300 m, median ≤ 1 ms on one core (the paper's Table 1 reports 19–30 ms).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use uav_coalitions::{generate, GeneratorSettings, Objective, Solver};
use uav_coalitions_solvers::{Ocfa, Ptcfa};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("mission_20x20");
    for range in [1500.0, 300.0] {
        let settings = GeneratorSettings {
            sensor_range: range,
            ..GeneratorSettings::new(20, 20).unwrap()
        };
        let scenarios: Vec<_> = (0..8)
            .map(|seed| generate(&settings, seed).unwrap())
            .collect();
        let solvers: [(&str, &dyn Solver); 2] = [("ptcfa", &Ptcfa), ("ocfa", &Ocfa)];
        for (name, solver) in solvers {
            let mut i = 0;
            group.bench_function(format!("{name}_range{range}"), |b| {
                b.iter(|| {
                    i = (i + 1) % scenarios.len();
                    solver
                        .solve(black_box(&scenarios[i]), Objective::MissionTime)
                        .unwrap()
                        .mission_time
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
