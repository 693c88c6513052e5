//! Solver descriptors: what a solver is ([`SolverInfo`]), its parameters, and how to build it
//! from checked parameter values. Every solver module declares one; the [`crate::registry`]
//! lists them.
//!
//! Parameters cross a descriptor as JSON objects ([`ParameterValues`]): it checks overrides
//! against the solver's typed options (unknown keys and wrong types are errors naming the
//! parameter), validates them and builds the solver.

use crate::options::{Parameter, ParameterError, SolverOptions};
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
    #[error("unknown solver '{name}'{suggestion} (known: {known})")]
    UnknownSolver {
        name: String,
        known: String,
        /// `, did you mean 'alns'?` when a known name is close, else empty.
        suggestion: String,
    },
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
