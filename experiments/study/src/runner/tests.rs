use super::*;
use crate::manifest::parse;

fn experiment(text: &str) -> Experiment {
    parse(
        "u.toml",
        text,
        &std::sync::Arc::new(crate::Registry::builtin()),
    )
    .unwrap()
}

#[test]
fn units_follow_cells_repetitions_configurations_seeds_and_objectives() {
    let e = experiment(
        "name = \"u\"\nrepetitions = 2\nsolver_seeds = 3\nsolvers = [\"ptcfa\", \"pso\"]\n\
             [[variant]]\nname = \"pso-400\"\nsolver = \"pso\"\niterations = 400\n\
             [sweep]\nuavs = [3, 4]\n",
    );
    let all = units(&e, e.cells());
    assert_eq!(all.len(), 2 * 2 * e.units_per_repetition());
    let first: Vec<(&str, usize)> = all[..7]
        .iter()
        .map(|u| (u.variant.as_str(), u.solver_rep))
        .collect();
    assert_eq!(
        first,
        [
            ("ptcfa", 0),
            ("pso", 0),
            ("pso", 1),
            ("pso", 2),
            ("pso-400", 0),
            ("pso-400", 1),
            ("pso-400", 2)
        ]
    );
    assert!(all.iter().enumerate().all(|(i, u)| u.index == i));
    // A gap: the configurations, its reference oracle, then its bound.
    let gap = experiment(
        "name = \"g\"\nkind = \"gap\"\nrepetitions = 1\nsolvers = [\"ptcfa\"]\n\
             [[variant]]\nname = \"oracle-plain\"\nsolver = \"oracle\"\nprune = false\n\
             [sweep]\nuavs = [3]\nlocations = [3]\n",
    );
    let names: Vec<String> = units(&gap, gap.cells())
        .into_iter()
        .map(|u| u.variant)
        .collect();
    assert_eq!(names, ["ptcfa", "oracle-plain", "oracle", "bound"]);
    assert_eq!(names.len(), gap.units_per_repetition());
}
