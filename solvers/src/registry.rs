//! The solver registry: one [`SolverDescriptor`] per solver, the one list everything else
//! derives from — names, the CLI's accepted values, `[solver.NAME]` tables, sweep keys
//! `NAME.PARAM`, result columns `NAME_PARAM` and `uavc solvers`.
//!
//! Parameters cross the registry as JSON objects ([`ParameterValues`]): a descriptor checks
//! overrides against its typed options (unknown keys and wrong types are errors), validates
//! them and builds the solver.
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

use crate::options::{Parameter, ParameterError, SolverOptions};
use crate::{ocfa, oracle, pso, ptcfa};
use serde::Serialize;
use std::sync::Arc;
use uav_coalitions::Solver;

/// Parameter values of one solver, by parameter name.
pub type ParameterValues = serde_json::Map<String, serde_json::Value>;

/// What kind of solver a descriptor describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverKind {
    /// Decides at every event from what is known then (PTCFA, OCFA).
    OnlineRule,
    /// Plans the whole mission with full knowledge, without a proof (PSO).
    Planner,
    /// Proves its missions optimal over its search space, within its budget (the oracle).
    Exact,
}

impl SolverKind {
    pub fn as_str(self) -> &'static str {
        match self {
            SolverKind::OnlineRule => "online-rule",
            SolverKind::Planner => "planner",
            SolverKind::Exact => "exact",
        }
    }
}

/// What a solver is, besides its options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolverInfo {
    /// The registry name: lowercase ASCII letters, digits, `-` and `_`.
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    pub kind: SolverKind,
    /// Refuses scenarios where some location is out of every UAV's sensor range at t = 0.
    pub needs_full_knowledge: bool,
    /// Draws random numbers from the seed of the solve call.
    pub seeded: bool,
}

/// Why the registry refused a request.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    #[error("unknown solver '{name}' (known: {known})")]
    UnknownSolver { name: String, known: String },
    #[error("a solver named '{0}' is already registered")]
    Duplicate(String),
    #[error("solver name '{0}' must be non-empty lowercase ASCII letters, digits, '-' or '_'")]
    BadName(String),
    #[error("{solver} has no parameter '{parameter}' (known: {known})")]
    UnknownParameter {
        solver: String,
        parameter: String,
        known: String,
    },
    #[error("{solver}: {message}")]
    Malformed { solver: String, message: String },
    #[error("{solver}.{}: {}", .error.parameter, .error.reason)]
    InvalidParameter {
        solver: String,
        error: ParameterError,
    },
}

type Resolve = dyn Fn(&ParameterValues) -> Result<ParameterValues, RegistryError> + Send + Sync;
type Build = dyn Fn(&ParameterValues) -> Result<Box<dyn Solver>, RegistryError> + Send + Sync;

/// One registered solver: its [`SolverInfo`], its parameters and how to build it.
#[derive(Clone)]
pub struct SolverDescriptor {
    pub info: SolverInfo,
    pub parameters: &'static [Parameter],
    defaults: ParameterValues,
    resolve: Arc<Resolve>,
    build: Arc<Build>,
}

impl std::fmt::Debug for SolverDescriptor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverDescriptor")
            .field("info", &self.info)
            .field("defaults", &self.defaults)
            .finish_non_exhaustive()
    }
}

fn to_values<O: Serialize>(options: &O) -> ParameterValues {
    match serde_json::to_value(options) {
        Ok(serde_json::Value::Object(map)) => map,
        _ => ParameterValues::new(), // options structs always serialise to objects
    }
}

impl SolverDescriptor {
    /// A descriptor for a solver with options `O`, built by `build` from checked options.
    pub fn new<O, F>(info: SolverInfo, build: F) -> Self
    where
        O: SolverOptions,
        F: Fn(O) -> Box<dyn Solver> + Send + Sync + 'static,
    {
        let name = info.name;
        let parse = move |values: &ParameterValues| -> Result<O, RegistryError> {
            let options: O = serde_json::from_value(serde_json::Value::Object(values.clone()))
                .map_err(|e| RegistryError::Malformed {
                    solver: name.to_string(),
                    message: e.to_string(),
                })?;
            options
                .validate()
                .map_err(|error| RegistryError::InvalidParameter {
                    solver: name.to_string(),
                    error,
                })?;
            Ok(options)
        };
        let parse = Arc::new(parse);
        let parse_for_build = Arc::clone(&parse);
        SolverDescriptor {
            info,
            parameters: O::PARAMETERS,
            defaults: to_values(&O::default()),
            resolve: Arc::new(move |values| Ok(to_values(&parse(values)?))),
            build: Arc::new(move |values| Ok(build(parse_for_build(values)?))),
        }
    }

    pub fn name(&self) -> &'static str {
        self.info.name
    }

    /// Every parameter at its default.
    pub fn defaults(&self) -> &ParameterValues {
        &self.defaults
    }

    /// Defaults with `overrides` applied, checked: an unknown key, a wrong type or a value the
    /// solver refuses is an error naming it. Returns every parameter's value.
    pub fn resolve(&self, overrides: &ParameterValues) -> Result<ParameterValues, RegistryError> {
        let mut values = self.defaults.clone();
        for (k, v) in overrides {
            if self.parameter(k).is_none() {
                return Err(RegistryError::UnknownParameter {
                    solver: self.name().to_string(),
                    parameter: k.clone(),
                    known: self.parameter_list(),
                });
            }
            // Each value alone on the defaults first, so that a wrong type names its parameter.
            let mut single = self.defaults.clone();
            single.insert(k.clone(), v.clone());
            (self.resolve)(&single).map_err(|e| match e {
                RegistryError::Malformed { solver, message } => RegistryError::InvalidParameter {
                    solver,
                    error: ParameterError::new(k, message),
                },
                other => other,
            })?;
            values.insert(k.clone(), v.clone());
        }
        (self.resolve)(&values)
    }

    /// The solver with these parameter values (defaults fill what is missing).
    pub fn build(&self, values: &ParameterValues) -> Result<Box<dyn Solver>, RegistryError> {
        let mut all = self.defaults.clone();
        for (k, v) in values {
            all.insert(k.clone(), v.clone());
        }
        (self.build)(&all)
    }

    /// The parameter named `name`, if the solver has it.
    pub fn parameter(&self, name: &str) -> Option<&'static Parameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The known parameter names, comma-separated (for error messages).
    pub fn parameter_list(&self) -> String {
        if self.parameters.is_empty() {
            return "none".into();
        }
        self.parameters
            .iter()
            .map(|p| p.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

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

    /// The built-in solvers; a new built-in solver is one line here.
    pub fn builtin() -> Self {
        let mut registry = Registry::empty();
        for descriptor in [
            ptcfa::descriptor(),
            ocfa::descriptor(),
            pso::descriptor(),
            oracle::descriptor(),
        ] {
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
            })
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
        assert_eq!(registry.names(), ["ptcfa", "ocfa", "pso", "oracle"]);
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
