//! Whether two manifests make the same rows: `--resume` and `uavc merge` compare the parsed
//! experiments, not their text, so a comment or a reordered table does not block them, and a
//! real difference is named by its field.

use super::Experiment;

impl Experiment {
    /// The first setting in which `self` and `stored` (the manifest a results folder keeps)
    /// would make different rows, as "FIELD is X here, Y in the stored manifest"; `None` when
    /// every row would be the same. Charts, notes, descriptions and the comparison spec change
    /// only what is drawn and written from the rows, so they may differ.
    pub fn first_difference(&self, stored: &Experiment) -> Option<String> {
        let differs = |field: &str, ours: String, theirs: String| {
            (ours != theirs)
                .then(|| format!("{field} is {ours} here, {theirs} in the stored manifest"))
        };
        let debug = |v: &dyn std::fmt::Debug| format!("{v:?}");
        differs("name", debug(&self.name), debug(&stored.name))
            .or_else(|| differs("kind", debug(&self.kind), debug(&stored.kind)))
            .or_else(|| differs("seed", self.seed.to_string(), stored.seed.to_string()))
            .or_else(|| {
                differs(
                    "repetitions",
                    self.repetitions.to_string(),
                    stored.repetitions.to_string(),
                )
            })
            .or_else(|| {
                let names = |e: &Experiment| {
                    let names: Vec<&str> = e.run_variants().map(|v| v.name.as_str()).collect();
                    names.join(", ")
                };
                differs("the list of configurations", names(self), names(stored))
            })
            .or_else(|| {
                self.run_variants()
                    .zip(stored.run_variants())
                    .find_map(|(ours, theirs)| {
                        differs(
                            &format!("the solver of configuration {}", ours.name),
                            ours.solver.to_string(),
                            theirs.solver.to_string(),
                        )
                        .or_else(|| {
                            differs(
                                &format!("the solver seeds of configuration {}", ours.name),
                                self.seeds_of(ours).to_string(),
                                stored.seeds_of(theirs).to_string(),
                            )
                        })
                        .or_else(|| {
                            // Both are resolved: every parameter of the solver is in each.
                            ours.parameters.iter().find_map(|(name, value)| {
                                let theirs = theirs.parameters.get(name);
                                differs(
                                    &format!("{name} of configuration {}", ours.name),
                                    value.to_string(),
                                    theirs.map_or("unset".into(), |v| v.to_string()),
                                )
                            })
                        })
                    })
            })
            .or_else(|| {
                differs(
                    "objectives",
                    debug(&self.objectives),
                    debug(&stored.objectives),
                )
            })
            .or_else(|| differs("traces", self.traces.to_string(), stored.traces.to_string()))
            .or_else(|| {
                differs(
                    "pair_over",
                    debug(&self.pair_over),
                    debug(&stored.pair_over),
                )
            })
            .or_else(|| {
                differs(
                    "oracle_max_uavs",
                    self.oracle_max_uavs.to_string(),
                    stored.oracle_max_uavs.to_string(),
                )
            })
            .or_else(|| {
                differs(
                    "the number of sweep cells",
                    self.cells.len().to_string(),
                    stored.cells.len().to_string(),
                )
            })
            .or_else(|| {
                self.cells
                    .iter()
                    .zip(&stored.cells)
                    .find_map(|(ours, theirs)| {
                        let settings = |c: &super::Cell| {
                            serde_json::to_string(&c.generator).unwrap_or_default()
                        };
                        let cell = format!("cell {} ({})", ours.index, ours.describe());
                        differs(
                            &format!("the generator settings of {cell}"),
                            settings(ours),
                            settings(theirs),
                        )
                    })
            })
    }
}

#[cfg(test)]
mod tests {
    use crate::manifest::parse_stored;
    use std::sync::Arc;
    use uav_coalitions_solvers::Registry;

    const TEXT: &str = "name = \"m\"\nrepetitions = 3\nseed = 4\nsolvers = [\"ptcfa\", \"pso\"]\n\
                        [solver.pso]\niterations = 20\n[sweep]\nuavs = [3, 4]\n";

    #[test]
    fn a_comment_or_an_order_changes_nothing_and_a_setting_is_named() {
        let registry = Arc::new(Registry::builtin());
        let parse = |t: &str| parse_stored("m.toml", t, &registry).unwrap();
        let stored = parse(TEXT);
        let commented = format!("# a note on the run\n{TEXT}");
        assert_eq!(parse(&commented).first_difference(&stored), None);
        let reordered = TEXT.replace(
            "name = \"m\"\nrepetitions = 3\nseed = 4\n",
            "seed = 4\nname = \"m\"\nrepetitions = 3\n",
        );
        assert_eq!(parse(&reordered).first_difference(&stored), None);
        let reseeded = TEXT.replace("seed = 4", "seed = 5");
        assert_eq!(
            parse(&reseeded).first_difference(&stored).unwrap(),
            "seed is 5 here, 4 in the stored manifest"
        );
        let iterations = TEXT.replace("iterations = 20", "iterations = 30");
        let d = parse(&iterations).first_difference(&stored).unwrap();
        assert_eq!(
            d,
            "iterations of configuration pso is 30 here, 20 in the stored manifest"
        );
        let cells = TEXT.replace("uavs = [3, 4]", "uavs = [3, 5]");
        let d = parse(&cells).first_difference(&stored).unwrap();
        assert!(d.starts_with("the generator settings of cell 1"), "{d}");
    }
}
