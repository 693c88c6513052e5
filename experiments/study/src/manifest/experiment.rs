//! What a checked [`Experiment`] answers: its cells and configurations, the units a
//! repetition holds, the parameters that name a cell or a summary row, and its results
//! columns; and what a [`Cell`] answers.

use super::{
    apply_generator, generator_column, generator_key_type, units_within_limit, Cell, ColumnType,
    Experiment, Kind, ParameterColumn, Value, Variant, REPETITIONS_OVERRIDE,
};
use uav_coalitions::Objective;

impl Experiment {
    /// Run `reps` repetitions instead of the manifest's; the stored manifest records it, so
    /// resumed and merged runs see the same units.
    /// Refused, with the reason, when the run would exceed [`super::MAX_UNITS`].
    pub fn override_repetitions(&mut self, reps: usize) -> Result<(), String> {
        if self.kind == Kind::Trace && reps != 1 {
            return Err(
                "a trace experiment draws one mission; its repetitions cannot change".into(),
            );
        }
        let per_repetition = self.units_per_repetition();
        units_within_limit(self.cells.len(), reps, per_repetition)?;
        self.source = format!("{}\n{REPETITIONS_OVERRIDE}{reps}\n", self.manifest_text());
        self.repetitions = reps;
        self.repetitions_override = Some(reps);
        Ok(())
    }

    /// The manifest as written, without the repetition override's line.
    pub fn manifest_text(&self) -> &str {
        match self.repetitions_override {
            Some(reps) => self
                .source
                .strip_suffix(&format!("\n{REPETITIONS_OVERRIDE}{reps}\n"))
                .unwrap_or(&self.source),
            None => &self.source,
        }
    }

    /// Units run per repetition of a cell: every configuration (the gap's oracle included)
    /// with every objective, and a gap's bound unit.
    pub(crate) fn units_per_repetition(&self) -> usize {
        let bound = usize::from(
            self.kind == Kind::Gap && self.objectives.contains(&Objective::MissionTime),
        );
        let runs: usize = self.run_variants().map(|v| self.seeds_of(v)).sum();
        runs.max(1) * self.objectives.len() + bound
    }

    /// How many solver seeds `variant` runs with on each instance: its own `seeds`, else
    /// [`Self::solver_seeds`], if it is seeded; else one.
    pub fn seeds_of(&self, variant: &Variant) -> usize {
        if variant.seeded {
            variant.seeds.unwrap_or(self.solver_seeds)
        } else {
            1
        }
    }

    /// Whether some configuration runs with more than one solver seed.
    pub fn runs_several_seeds(&self) -> bool {
        self.run_variants().any(|v| self.seeds_of(v) > 1)
    }

    /// Whether the sweep lists a solver parameter (it makes configurations, not cells).
    pub fn sweeps_solver_parameters(&self) -> bool {
        self.sweep
            .iter()
            .any(|(k, _)| generator_key_type(k).is_none())
    }

    /// Every configuration that runs: the declared ones, then a gap's added oracle.
    pub fn run_variants(&self) -> impl Iterator<Item = &Variant> {
        self.variants.iter().chain(&self.gap_oracle)
    }

    /// The configurations run on `cell`: every declared one, and a gap's added oracle where the
    /// cell is small enough for it.
    pub fn cell_variants(&self, cell: &Cell) -> impl Iterator<Item = &Variant> {
        let oracle = self
            .gap_oracle
            .as_ref()
            .filter(|_| cell.generator.uavs <= self.oracle_max_uavs);
        self.variants.iter().chain(oracle)
    }

    /// The configuration named `name`.
    pub fn variant(&self, name: &str) -> Option<&Variant> {
        self.run_variants().find(|v| v.name == name)
    }

    /// Every cell of the sweep, in sweep order (the first key varies slowest).
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The parameters that name a cell in tables: the generator's main settings, then every
    /// swept generator setting.
    pub fn cell_parameter_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["uavs", "locations", "resource_types", "sensor_range"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for (k, _) in &self.sweep {
            if generator_key_type(k).is_some() && !names.contains(k) {
                names.push(k.clone());
            }
        }
        names
    }

    /// The parameters that name a summary row: the cell's ([`Self::cell_parameter_names`]),
    /// then every swept solver parameter (its configuration's value, none for another solver's).
    pub fn summary_parameter_names(&self) -> Vec<String> {
        let mut names = self.cell_parameter_names();
        for (k, _) in &self.sweep {
            if !names.contains(k) {
                names.push(k.clone());
            }
        }
        names
    }

    /// The solvers whose parameters the run records, in registry order: the solvers of every
    /// configuration that runs.
    pub fn run_solvers(&self) -> Vec<&'static str> {
        let listed = |name: &str| self.run_variants().any(|v| v.solver == name);
        self.registry
            .names()
            .into_iter()
            .filter(|n| listed(n))
            .collect()
    }

    /// How the tables store the parameter column `name` (a generator setting or a solver
    /// parameter's `NAME_PARAM`); numbers for anything else.
    pub fn column_type(&self, name: &str) -> ColumnType {
        use uav_coalitions_solvers::options::ParameterType;
        if let Some(t) = generator_key_type(name) {
            return t;
        }
        match self.parameter_columns().iter().find(|c| c.column == name) {
            Some(c) => match c.parameter.ty {
                ParameterType::Count | ParameterType::OptionalCount => ColumnType::Integer,
                ParameterType::Number | ParameterType::OptionalNumber => ColumnType::Number,
                ParameterType::Flag => ColumnType::Flag,
            },
            None => ColumnType::Number,
        }
    }

    /// The results columns of the solver parameters: every parameter of every solver in the
    /// run, `NAME_PARAM`, in registry and declaration order.
    pub fn parameter_columns(&self) -> Vec<ParameterColumn> {
        let mut columns = Vec::new();
        for name in self.run_solvers() {
            let Ok(descriptor) = self.registry.get(name) else {
                continue;
            };
            for parameter in descriptor.parameters {
                columns.push(ParameterColumn {
                    solver: descriptor.name(),
                    parameter,
                    column: format!("{}_{}", descriptor.name(), parameter.name),
                });
            }
        }
        columns
    }

    /// The cells of the sweep (its generator settings) with their resolved settings, or the
    /// first (key, message) that fails.
    pub(super) fn build_cells(&self) -> Result<Vec<Cell>, (String, String)> {
        let mut assignments: Vec<Vec<(String, Value)>> = vec![Vec::new()];
        for (key, values) in &self.sweep {
            if generator_key_type(key).is_none() {
                continue; // a solver parameter: it makes configurations, not cells
            }
            let mut next = Vec::new();
            for a in &assignments {
                for v in values {
                    let mut b = a.clone();
                    b.push((key.clone(), *v));
                    next.push(b);
                }
            }
            assignments = next;
        }
        let mut cells = Vec::with_capacity(assignments.len());
        for (index, values) in assignments.into_iter().enumerate() {
            let mut generator = self.generator.clone();
            for (k, v) in &values {
                apply_generator(k, *v, &mut generator).map_err(|e| (k.clone(), e))?;
            }
            let seed_settings =
                crate::seeds::paired_settings(&generator, &self.generator, &self.pair_over);
            let cell = Cell {
                index,
                values,
                generator,
                seed_settings,
            };
            cell.generator.validate().map_err(|e| {
                (
                    "generator".to_string(),
                    format!("cell {}: {e}", cell.describe()),
                )
            })?;
            cells.push(cell);
        }
        Ok(cells)
    }
}

impl Cell {
    /// A parameter's value in this cell: a swept key, or one of the generator's settings.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        if let Some((_, v)) = self.values.iter().find(|(k, _)| k == name) {
            return Some(v.as_f64());
        }
        generator_column(name).map(|c| (c.value)(&self.generator))
    }

    pub fn describe(&self) -> String {
        if self.values.is_empty() {
            return "(base)".into();
        }
        self.values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The instance seed of repetition `rep`: from the master seed, the cell's generator
    /// settings (never the solver's) and the repetition, so every solver faces the same
    /// instances, and equal settings in different manifests give equal instances.
    /// Derived under the versioned contract of [`crate::seeds`].
    pub fn instance_seed(&self, master: u64, rep: usize) -> u64 {
        crate::seeds::instance_seed(master, &self.seed_settings, rep)
    }
}
