use super::*;
use crate::manifest::parse;
use std::sync::Arc;
use uav_coalitions_solvers::Registry;

fn experiment() -> Experiment {
    let text = "name = \"t\"\nrepetitions = 4\nsolvers = [\"ptcfa\", \"ocfa\", \"pso\"]\n[sweep]\nuavs = [3, 4]\n";
    parse("t.toml", text, &Arc::new(Registry::builtin())).unwrap()
}

fn obs(cell: usize, rep: usize, variant: &str, value: Option<f64>) -> Observation {
    Observation {
        cell,
        rep,
        seed: (cell * 10 + rep) as u64,
        variant: variant.into(),
        solver_rep: 0,
        objective: "mission-time".into(),
        status: if value.is_some() {
            "heuristic"
        } else {
            "incomplete"
        }
        .parse()
        .unwrap(),
        value,
    }
}

#[test]
fn pairs_by_instance_counts_and_leaves_out_the_incomplete() {
    let mut o = Vec::new();
    for cell in 0..2 {
        for rep in 0..4 {
            let base = 100.0 + rep as f64;
            o.push(obs(cell, rep, "ptcfa", Some(base)));
            o.push(obs(cell, rep, "ocfa", Some(base)));
            let pso = if rep == 3 && cell == 1 {
                None
            } else {
                Some(base - 1.0 - rep as f64)
            };
            o.push(obs(cell, rep, "pso", pso));
        }
    }
    let c = compare(&experiment(), &o, &CompareSpec::default()).unwrap();
    assert_eq!(c.baseline, "ptcfa");
    assert_eq!(
        c.rows.len(),
        2 * 2 + 2,
        "two solvers × two cells, then all cells"
    );
    let ocfa = &c.rows[0];
    assert_eq!((ocfa.n, ocfa.ties, ocfa.method), (4, 4, Method::None));
    let pso = &c.rows[3];
    assert_eq!(
        (pso.cell, pso.n, pso.left_out, pso.wins),
        (Some(1), 3, 1, 3)
    );
    assert_eq!(pso.left_out_reasons, "pso incomplete ×1");
    assert_eq!(pso.effect_size, -1.0, "pso always lower");
    assert_eq!(pso.parameters[0], ("uavs".to_string(), 4.0));
    let all = &c.rows[5];
    assert_eq!((all.cell, all.n, all.wins), (None, 7, 7));
    // Differences repeat across the cells (ties): the exact permutation distribution, 2 · 2⁻⁷.
    assert_eq!(all.method, Method::Permutation);
    assert!((all.p_value - 2.0 / 128.0).abs() < 1e-12);
    assert!((all.median_ratio - 99.0 / 101.0).abs() < 0.02);
}

#[test]
fn solver_seeds_enter_as_their_mean_and_an_instance_counts_once() {
    let seeded = |rep: usize, solver_rep: usize, value: Option<f64>| Observation {
        solver_rep,
        ..obs(0, rep, "pso", value)
    };
    let o = vec![
        obs(0, 0, "ptcfa", Some(100.0)),
        seeded(0, 1, Some(90.0)),
        seeded(0, 0, Some(80.0)),
        seeded(0, 2, Some(70.0)),
        obs(0, 1, "ptcfa", Some(100.0)),
        seeded(1, 0, Some(80.0)),
        seeded(1, 1, None),
    ];
    let means = instance_means(&o);
    assert_eq!(means.len(), 4);
    assert_eq!(means[1].value, Some(80.0), "(80 + 90 + 70) / 3");
    assert_eq!(
        (means[3].value, means[3].status.as_str()),
        (None, "incomplete")
    );
    let c = compare(&experiment(), &o, &CompareSpec::default()).unwrap();
    let all = c.rows.iter().find(|r| r.cell.is_none()).unwrap();
    assert_eq!((all.n, all.left_out, all.wins), (1, 1, 1));
    assert_eq!(all.left_out_reasons, "pso incomplete ×1");
}

#[test]
fn bad_requests_are_typed_errors() {
    let o = vec![obs(0, 0, "ptcfa", Some(1.0)), obs(0, 0, "ocfa", Some(1.0))];
    let spec = |metric: &str, baseline: Option<&str>| CompareSpec {
        metric: metric.into(),
        baseline: baseline.map(String::from),
        objective: None,
    };
    let e = experiment();
    assert!(matches!(
        compare(&e, &o, &spec("happiness", None)),
        Err(CompareError::UnknownMetric(_))
    ));
    assert!(matches!(
        compare(&e, &o, &spec("mission_time", Some("pso"))),
        Err(CompareError::BaselineNotRun { .. })
    ));
    assert!(matches!(
        compare(&e, &o[..1], &spec("mission_time", None)),
        Err(CompareError::TooFewSolvers(_))
    ));
    assert!(matches!(
        compare(&e, &[], &spec("mission_time", None)),
        Err(CompareError::NoRows)
    ));
}
