//! The solver registry: one [`SolverDescriptor`] per solver, the one list everything else
//! derives from — names, the CLI's accepted values, `[solver.NAME]` tables, sweep keys
//! `NAME.PARAM`, result columns `NAME_PARAM` and `uavc solvers`.
//!
//! ```
//! use uav_coalitions_solvers::registry::{ParameterValues, Registry};
//! use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext};
//!
//! let registry = Registry::builtin();
//! let pso = registry.get("pso").unwrap();
//! let mut overrides = ParameterValues::new();
//! overrides.insert("iterations".into(), 20.into());
//! let values = pso.resolve(&overrides).unwrap();
//! assert_eq!(values["swarm_size"], 40);
//! let solver = pso.build(&values).unwrap();
//! let scenario = generate(&GeneratorSettings::new(3, 3).unwrap(), 1).unwrap();
//! let report = solver.solve(&scenario, &SolveContext::new(Objective::MissionTime).with_seed(5));
//! assert!(report.unwrap().unserved.is_empty());
//! ```

pub use crate::descriptor::{
    ParameterValues, RegistryError, SolverDescriptor, SolverInfo, SolverKind,
};
use uav_coalitions::Solver;

/// The registered solvers, in registration order.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    solvers: Vec<SolverDescriptor>,
}

impl Registry {
    /// A registry with no solver.
    pub fn empty() -> Self {
        Registry::default()
    }

    /// The built-in solvers (declared once, by `builtin_solvers!` in the crate root).
    pub fn builtin() -> Self {
        let mut registry = Registry::empty();
        for descriptor in crate::builtin_descriptors() {
            // The built-in names are distinct and well formed (a test checks it).
            let _ = registry.register(descriptor);
        }
        registry
    }

    /// Add a solver; its name must be well formed and new.
    pub fn register(&mut self, descriptor: SolverDescriptor) -> Result<(), RegistryError> {
        let name = descriptor.name();
        let well_formed = !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_');
        if !well_formed {
            return Err(RegistryError::BadName(name.to_string()));
        }
        if self.solvers.iter().any(|d| d.name() == name) {
            return Err(RegistryError::Duplicate(name.to_string()));
        }
        self.solvers.push(descriptor);
        Ok(())
    }

    /// The solver registered as `name`.
    pub fn get(&self, name: &str) -> Result<&SolverDescriptor, RegistryError> {
        self.solvers
            .iter()
            .find(|d| d.name() == name)
            .ok_or_else(|| RegistryError::UnknownSolver {
                name: name.to_string(),
                known: self.names().join(", "),
                suggestion: self
                    .closest(name)
                    .map_or(String::new(), |c| format!(", did you mean '{c}'?")),
            })
    }

    /// The registered name closest to `name`: the same letters in another case, or at most two
    /// edits away (names are lowercase, so a case-insensitive match is unambiguous).
    pub fn closest(&self, name: &str) -> Option<&'static str> {
        let lower = name.to_lowercase();
        self.names()
            .into_iter()
            .map(|known| (strsim::levenshtein(&lower, known), known))
            .filter(|&(distance, _)| distance <= 2)
            .min()
            .map(|(_, known)| known)
    }

    /// The registered names, in registration order.
    pub fn names(&self) -> Vec<&'static str> {
        self.solvers.iter().map(|d| d.name()).collect()
    }

    pub fn iter(&self) -> impl Iterator<Item = &SolverDescriptor> {
        self.solvers.iter()
    }

    /// The solver `name` with `overrides` on its defaults.
    pub fn solver(
        &self,
        name: &str,
        overrides: &ParameterValues,
    ) -> Result<Box<dyn Solver>, RegistryError> {
        let descriptor = self.get(name)?;
        descriptor.build(&descriptor.resolve(overrides)?)
    }
}

/// A built-in solver with its default parameters.
pub fn solver_by_name(name: &str) -> Result<Box<dyn Solver>, RegistryError> {
    Registry::builtin().solver(name, &ParameterValues::new())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::NoOptions;
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext};

    #[test]
    fn every_builtin_registers_builds_and_solves() {
        let registry = Registry::builtin();
        assert_eq!(registry.names(), ["ptcfa", "ocfa", "pso", "oracle", "alns"]);
        let s = generate(&GeneratorSettings::new(3, 3).unwrap(), 2).unwrap();
        for d in registry.iter() {
            let report = registry
                .solver(d.name(), &ParameterValues::new())
                .unwrap()
                .solve(&s, &SolveContext::new(Objective::MissionTime))
                .unwrap();
            assert_eq!(report.solver, d.name(), "a report names its solver");
            // Every declared parameter has a default and a doc, and nothing else is stored.
            let mut declared: Vec<&str> = d.parameters.iter().map(|p| p.name).collect();
            declared.sort_unstable();
            let stored: Vec<&str> = d.defaults().keys().map(String::as_str).collect();
            assert_eq!(declared, stored, "{}", d.name());
            assert!(d.parameters.iter().all(|p| !p.summary().is_empty()));
        }
    }

    #[test]
    fn unknown_names_keys_and_bad_values_are_errors() {
        let registry = Registry::builtin();
        let e = registry.get("simplex").unwrap_err().to_string();
        assert!(e.contains("ptcfa") && e.contains("oracle"), "{e}");
        let pso = registry.get("pso").unwrap();
        let mut bad = ParameterValues::new();
        bad.insert("swarm".into(), 3.into());
        let e = pso.resolve(&bad).unwrap_err();
        assert!(
            matches!(&e, RegistryError::UnknownParameter { parameter, .. } if parameter == "swarm")
        );
        assert!(
            e.to_string().contains("swarm_size"),
            "the known keys are listed: {e}"
        );
        let mut zero = ParameterValues::new();
        zero.insert("swarm_size".into(), 0.into());
        let e = pso.resolve(&zero).unwrap_err();
        assert!(
            matches!(&e, RegistryError::InvalidParameter { error, .. } if error.parameter == "swarm_size")
        );
        let mut typed = ParameterValues::new();
        typed.insert("iterations".into(), 2.5.into());
        let e = pso.resolve(&typed).unwrap_err();
        assert!(
            matches!(&e, RegistryError::InvalidParameter { error, .. } if error.parameter == "iterations"),
            "{e}"
        );
    }

    #[test]
    fn registration_checks_names() {
        let mut registry = Registry::builtin();
        let info = SolverInfo {
            name: "ptcfa",
            description: "a second ptcfa",
            kind: SolverKind::OnlineRule,
            needs_full_knowledge: false,
            seeded: false,
        };
        let copy = || SolverDescriptor::new(info, |_: NoOptions| Box::new(crate::Ptcfa));
        assert_eq!(
            registry.register(copy()),
            Err(RegistryError::Duplicate("ptcfa".into()))
        );
        let bad = SolverDescriptor::new(
            SolverInfo {
                name: "My Solver",
                ..info
            },
            |_: NoOptions| Box::new(crate::Ptcfa),
        );
        assert!(matches!(
            registry.register(bad),
            Err(RegistryError::BadName(_))
        ));
    }
}
