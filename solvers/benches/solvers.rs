//! Whole-mission solver timings.
//!
//! Targets (one core):
//! - a full PTCFA and a full OCFA mission with 20 UAVs and 20 locations, at sensor range 1500 m
//!   and 300 m: median ≤ 1 ms (the paper's Table 1 reports 19–30 ms);
//! - PSO on 20 × 20 with the default swarm (`pso_default_20x20`): ≤ 100 ms (the paper's
//!   Table 1: 50–90 s). Met: measured 90.2–91.6 ms (two runs) with the particle's entries
//!   rounded in one pass, without the library's `round`, and each step's preferred locations
//!   read off a bit set, against 106.3–108.8 ms (three runs) for the code before, each pair in
//!   one session (−15 to −17 %). Earlier: 107–120 ms with a formation cache of 5 000 entries
//!   and formations built with fewer buffers (129–132 ms before them), 104–109 ms with pooled
//!   decoders that allocate nothing per particle (147–154 ms before them), 140–160 ms on a
//!   slower day. What is left: the geometry of the formations the cache misses (about half)
//!   and argmin's swarm, whose random draws were a sixth of the instructions before it;
//! - the oracle on 4 × 4, proven optimal: ≤ 1 s;
//! - ALNS on 20 × 20 with its default budget (500 000 coalitions formed): no slower than
//!   PSO's default on the same instance, run in the same invocation, and ≤ 250 ms. Measured
//!   34.9–35.4 ms against PSO's 90.2–91.6 ms, and 49.7–54.1 ms for the code before the route
//!   moves' views and the flat member sets in the same sessions; earlier 64–67 ms against
//!   PSO's 149–152 ms with previews reusing the schedule's formations, on a day when the code
//!   before took 86–115 ms (62–66 ms against PSO's 104–109 ms on a faster day);
//! - ALNS plan evaluations at 20 × 20 (insertions scored incrementally): ≥ 600 000 per second,
//!   measured as one 10 000-evaluation search (≤ 16.7 ms). Met: measured 15.8–16.5 ms (three
//!   runs; 606 000–633 000 per second) with the route moves previewed on a view of the plan
//!   that copies nothing, the member sets found in one reused buffer, and the formation cache's
//!   keys in one buffer with a four-lane hash, against 22.9–25.0 ms for the code before in the
//!   same sessions (−30 to −34 %; the formation cache's lookups and the descent's previews are
//!   still the largest parts). Earlier: 28.0–29.3 ms (about
//!   346 000 per second) with previews that count an untouched coalition from the schedule's
//!   kept formation and member sets decided on bit masks, 38.2–41.5 ms (about 250 000 per
//!   second) for the code before on the same day (26.8–27.6 ms on a faster one; 24.0–24.7 ms,
//!   about 410 000 per second, with formations built with fewer buffers, against
//!   24.8–27.8 ms for the code before in the same session);
//! - the default lower bound (`dlp-route`) on 20 × 20 (`bound_20x20`) and on 5 × 20
//!   (`bound_5x20`, where each UAV serves several locations): ≤ 5 s per instance each.
//!   Measured 2.41–2.54 s and 3.12–3.84 s with the prize walks' rounds after the first grown
//!   only a little past the best so far, up to 16 rounds (at 5 × 20 the work budget binds: the
//!   rounds grow, the time does not); 2.29–2.51 s and 2.92–3.41 s in an earlier run of the same
//!   session with only the finite legs read; 2.45–2.64 s and 3.37–3.93 s for the code before
//!   both, in that session (a noisy one: `bound_transport_20x20`, which neither touches, read
//!   47 % slower than before); earlier
//!   2.40–2.74 s and 3.01–3.57 s with the prize walks (a work budget of their own;
//!   the first version, with 1.5 times the reach and 1.2·10⁹ extensions, took 3.94–4.32 s at
//!   5 × 20, 2.33–2.36 s at 20 × 20); 2.12–2.26 s and 1.91–2.06 s with the couplings' parts
//!   found once per release,
//!   target and landing (2.46–2.55 s and 1.96–2.09 s in an earlier run), against 2.59–2.88 s
//!   and 2.30–2.46 s for the code before the same day (−8 to −20 % and −15 to −17 %);
//!   2.64–3.31 s and 2.20–2.47 s when the leg floors were first coupled to their landings (the
//!   first search piece's branch and bound and the landed detour, most of the time), on a day
//!   when `uavc paper` ran about 1.3 × slower than on the one before; 1.04–1.23 s and
//!   0.70–0.73 s before them, with the exact states' sides computed once and the walks grown
//!   only up to PTCFA's mission (`dlp-sequencing` took about 0.02–0.1 s); the free-heading
//!   `transport` bound beside them (17–20 ms), no target;
//! - the default lower bound and the oracle's proof on the `gap` study's largest cell, 5 × 5 at
//!   sensor range 1500 m (`gap_5x5`, eight instances in turn; the mean is per instance), no
//!   target: the bound there is mostly the sequencing MILP's branch and bound, and it costs more
//!   than the oracle's proof. Measured 125.8 and 142.7 ms (two runs) with the MILP left
//!   unsolved where a point of it lies below the route parts, against 168.0 and 170.9 ms for
//!   the code before in the same sessions (−24 % and −22 %); the oracle beside it 38.0 and
//!   34.8 ms against 46.2 and 36.8 ms (no change it could tell from the noise);
//! - ALNS with its default budget on the same eight instances, all eight in each sample
//!   (`gap_5x5/alns_5x5_eight`; their runs differ by more than the machine's noise), no target:
//!   the cell where ALNS spends its whole budget of formations on a few plans. Measured
//!   797.8 ms [716.5, 871.6] with the insertion scans run again answered from the schedule's
//!   memo, against 886.4 ms [873.0, 899.3] for the code before in the same session (−10 %,
//!   criterion's interval −19 to −1 %); whole `uavc solve` processes on twelve other 5 × 5
//!   instances, paired with `farm-bench`, took 0.71 times as long (medians of two runs of 8
//!   pairs), on 3 × 3 0.54 times;
//! - the oracle on 6 × 6, proven optimal: ≤ 10 s per instance (`oracle_6x6`, four instances in
//!   turn; the mean is what the target is about);
//! - the oracle where UAVs serve locations in turn, on one instance each (seed 77), proven
//!   optimal: 5 × 8 and 3 × 10 ≤ 10 s each (`oracle_in_turn`). Measured 1.91–1.95 s and
//!   3.27–3.46 s with route tables on the coupled leg floors; 1.72–1.92 s and 3.59–4.40 s
//!   before, with the stops bound and the route tables in the completion bound, the
//!   lexicographic normal form of commuting coalitions and the warm start run again as a
//!   search grows; 9.3 s and 19.4 s (single runs of `uavc solve`) before that. On seeds 1–8
//!   (`uavc solve`, single runs, before the coupling) 5 × 8 took 0.6–6.8 s and 3 × 10 took
//!   2.2–12.8 s, above the target on two of the eight (seeds 4 and 6: 10.7 and 12.8 s, now 6.9
//!   and 8.4 s).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};
use uav_coalitions_solvers::{
    lower_bound, mission_time_lower_bound, Alns, AlnsOptions, BoundMethod, Ocfa, Oracle, Pso, Ptcfa,
};

/// The oracle on `instances` in turn, each proven optimal (the mean is per instance).
fn bench_oracle(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    instances: &[uav_coalitions::Scenario],
) {
    let mut i = 0;
    group.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % instances.len();
            let r = Oracle::default()
                .solve(
                    black_box(&instances[i]),
                    &SolveContext::new(Objective::MissionTime),
                )
                .unwrap();
            assert_eq!(r.status.as_str(), "optimal");
            r.mission_time
        })
    });
}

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
                        .solve(
                            black_box(&scenarios[i]),
                            &SolveContext::new(Objective::MissionTime),
                        )
                        .unwrap()
                        .mission_time
                })
            });
        }
    }
    group.finish();

    let mut group = c.benchmark_group("planners");
    group.sample_size(10);
    let big = generate(&GeneratorSettings::new(20, 20).unwrap(), 3).unwrap();
    group.bench_function("pso_default_20x20", |b| {
        b.iter(|| {
            Pso::default()
                .solve(black_box(&big), &SolveContext::new(Objective::MissionTime))
                .unwrap()
                .mission_time
        })
    });
    group.bench_function("bound_20x20", |b| {
        b.iter(|| {
            mission_time_lower_bound(black_box(&big))
                .unwrap()
                .mission_time
        })
    });
    let few = generate(&GeneratorSettings::new(5, 20).unwrap(), 3).unwrap();
    group.bench_function("bound_5x20", |b| {
        b.iter(|| {
            mission_time_lower_bound(black_box(&few))
                .unwrap()
                .mission_time
        })
    });
    group.bench_function("bound_transport_20x20", |b| {
        b.iter(|| {
            lower_bound(black_box(&big), BoundMethod::Transport)
                .unwrap()
                .mission_time
        })
    });
    group.bench_function("alns_default_20x20", |b| {
        b.iter(|| {
            Alns::default()
                .solve(black_box(&big), &SolveContext::new(Objective::MissionTime))
                .unwrap()
                .mission_time
        })
    });
    let ten_thousand = Alns::new(AlnsOptions {
        evaluations: Some(10_000),
        formations: u64::MAX,
        ..AlnsOptions::default()
    })
    .unwrap();
    group.bench_function("alns_10k_plan_evaluations_20x20", |b| {
        b.iter(|| {
            let run = ten_thousand
                .search(black_box(&big), Objective::MissionTime, 1, None)
                .unwrap();
            assert!(run.evaluations >= 10_000);
            run.value
        })
    });
    let small: Vec<_> = (0..4)
        .map(|seed| generate(&GeneratorSettings::new(4, 4).unwrap(), seed).unwrap())
        .collect();
    bench_oracle(&mut group, "oracle_4x4", &small);
    let six: Vec<_> = (0..4)
        .map(|seed| generate(&GeneratorSettings::new(6, 6).unwrap(), seed).unwrap())
        .collect();
    bench_oracle(&mut group, "oracle_6x6", &six);
    group.finish();
    // The `gap` study's largest cell: the bound and the oracle's proof on the same instances.
    let mut group = c.benchmark_group("gap_5x5");
    group.sample_size(10);
    let gap: Vec<_> = (0..8)
        .map(|seed| {
            let settings = GeneratorSettings {
                sensor_range: 1500.0,
                ..GeneratorSettings::new(5, 5).unwrap()
            };
            generate(&settings, seed).unwrap()
        })
        .collect();
    let mut i = 0;
    group.bench_function("bound_5x5", |b| {
        b.iter(|| {
            i = (i + 1) % gap.len();
            mission_time_lower_bound(black_box(&gap[i]))
                .unwrap()
                .mission_time
        })
    });
    bench_oracle(&mut group, "oracle_5x5", &gap);
    // All eight in each sample: their runs differ by more than the machine's noise.
    group.bench_function("alns_5x5_eight", |b| {
        b.iter(|| {
            gap.iter()
                .map(|s| {
                    Alns::default()
                        .solve(black_box(s), &SolveContext::new(Objective::MissionTime))
                        .unwrap()
                        .mission_time
                })
                .sum::<f64>()
        })
    });
    group.finish();
    // Each of these takes seconds: ten samples each.
    let mut group = c.benchmark_group("oracle_in_turn");
    group.sample_size(10);
    for (uavs, locations) in [(5, 8), (3, 10)] {
        let s = generate(&GeneratorSettings::new(uavs, locations).unwrap(), 77).unwrap();
        group.bench_function(format!("oracle_{uavs}x{locations}_seed77"), |b| {
            b.iter(|| {
                let r = Oracle::default()
                    .solve(black_box(&s), &SolveContext::new(Objective::MissionTime))
                    .unwrap();
                assert_eq!(r.status.as_str(), "optimal");
                r.mission_time
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
