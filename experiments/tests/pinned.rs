//! Pinned results: instance seeds of the embedded manifests, two PSO missions and the Table 2
//! trace, as `uavc paper` wrote them into `reports/`. A change to the generator, the seeding, the
//! engine or a solver that moves any of them fails here first; if the move is intended, say why
//! in `reports/README.md` and update the pins with the regenerated reports.

use std::sync::Arc;
use uav_coalitions::{generate, SolveContext};
use uav_coalitions_lab::paper::paper_experiments;
use uav_coalitions_lab::{Experiment, Registry};

fn experiments() -> Vec<Experiment> {
    paper_experiments(&Arc::new(Registry::builtin()), None).unwrap()
}

fn named<'e>(all: &'e [Experiment], name: &str) -> &'e Experiment {
    all.iter().find(|e| e.name == name).unwrap()
}

#[test]
fn instance_seeds_are_pinned() {
    let all = experiments();
    for (name, cell, rep, seed) in [
        ("gap", 0, 0, 7_851_432_493_995_114_915u64),
        ("gap", 4, 50, 5_347_402_155_715_627_984),
        ("gap", 8, 99, 6_035_066_215_829_166_194),
        ("fig13_mission_time", 0, 0, 15_769_713_210_398_517_220),
        ("fig13_mission_time", 15, 99, 14_637_077_996_183_318_137),
        ("fig11_sensor_range", 23, 99, 2_276_770_899_958_543_196),
        // pso.iterations is a solver parameter: it makes configurations, not cells, and the
        // instances are those the cells (uavs 5, 10, 20) had before configurations existed.
        ("pso_budget", 0, 0, 11_922_352_991_635_194_601),
        ("pso_budget", 2, 19, 5_504_594_188_718_722_506),
    ] {
        let e = named(&all, name);
        if name == "pso_budget" {
            assert_eq!((e.cells().len(), e.variants.len()), (3, 7));
        }
        assert_eq!(
            e.cells()[cell].instance_seed(e.seed, rep),
            seed,
            "{name} cell {cell} rep {rep}"
        );
    }
}

#[test]
fn pso_missions_are_pinned() {
    let all = experiments();
    for (name, mission_time) in [
        ("gap", 173.938_988_062_274_3),
        ("fig13_mission_time", 171.788_399_439_412_4),
    ] {
        let e = named(&all, name);
        let cell = &e.cells()[0];
        let seed = cell.instance_seed(e.seed, 0);
        let scenario = generate(&cell.generator, seed).unwrap();
        let pso = e
            .registry
            .get("pso")
            .unwrap()
            .build(&e.variant("pso").unwrap().parameters)
            .unwrap();
        let report = pso
            .solve(
                &scenario,
                &SolveContext::new(e.objectives[0]).with_seed(seed),
            )
            .unwrap();
        assert!(
            (report.mission_time - mission_time).abs() < 1e-9,
            "{name}: {}",
            report.mission_time
        );
    }
}

/// (location, members, leader, detected at, formed at, path length, arrival) of Table 2's mission.
type Row = (usize, &'static [usize], usize, f64, f64, f64, f64);

#[test]
fn the_table2_trace_is_pinned() {
    let all = experiments();
    let e = named(&all, "table2");
    let cell = &e.cells()[0];
    let seed = cell.instance_seed(e.seed, 0);
    let scenario = generate(&cell.generator, seed).unwrap();
    let expected: [(&str, [Row; 5]); 2] = [("ptcfa", PTCFA), ("ocfa", OCFA)];
    for (name, rows) in expected {
        let solver = e
            .registry
            .get(name)
            .unwrap()
            .build(&e.variant(name).unwrap().parameters)
            .unwrap();
        let report = solver
            .solve(&scenario, &SolveContext::new(e.objectives[0]))
            .unwrap();
        assert_eq!(report.coalitions.len(), rows.len(), "{name}");
        for (c, &(location, members, leader, detected, formed, length, arrival)) in
            report.coalitions.iter().zip(&rows)
        {
            assert_eq!(
                (c.location, c.members.as_slice(), c.leader),
                (location, members, leader),
                "{name}"
            );
            for (got, want) in [
                (c.detected_at, detected),
                (c.formed_at, formed),
                (c.path_length, length),
                (c.arrival, arrival),
            ] {
                assert!(
                    (got - want).abs() < 1e-6,
                    "{name} location {location}: {got} vs {want}"
                );
            }
        }
    }
}

// Written by `uavc solve reports/table2/scenario.json --solver ptcfa|ocfa --json`; they round to
// reports/table2/table2.csv.
const PTCFA: [Row; 5] = [
    (0, &[1], 2, 0.0, 0.0, 346.70386992658274, 34.67038699265827),
    (
        1,
        &[4],
        4,
        9.634782505494547,
        9.634782505494547,
        605.1427490396828,
        70.14905740946283,
    ),
    (
        2,
        &[0, 3],
        2,
        32.13935834796055,
        32.13935834796055,
        1084.9090699911987,
        140.6302653470804,
    ),
    (
        3,
        &[1, 2],
        4,
        51.30093249876616,
        51.30093249876616,
        1006.1340792657852,
        151.91434042534468,
    ),
    (
        4,
        &[2, 4],
        4,
        58.87454800823317,
        151.91434042534468,
        670.849888726359,
        218.99932929798058,
    ),
];
const OCFA: [Row; 5] = [
    (0, &[1], 2, 0.0, 0.0, 346.70386992658274, 34.67038699265827),
    (
        1,
        &[4],
        4,
        9.634782505494547,
        9.634782505494547,
        605.1427490396828,
        70.14905740946283,
    ),
    (
        2,
        &[2, 3],
        2,
        32.13935834796055,
        32.13935834796055,
        1084.9090699911987,
        140.6302653470804,
    ),
    (
        3,
        &[0, 1],
        4,
        51.30093249876616,
        51.30093249876616,
        973.2538325228886,
        148.62631575105502,
    ),
    (
        4,
        &[3, 4],
        4,
        58.87454800823317,
        140.6302653470804,
        956.5312412107412,
        236.28338946815452,
    ),
];
