//! Solvers by name.

use crate::{Ocfa, Oracle, OracleOptions, Pso, PsoOptions, Ptcfa};
use uav_coalitions::{SolveError, Solver};

/// The names [`solver_by_name`] knows, in the order the CLI lists them.
pub const SOLVER_NAMES: [&str; 4] = ["ptcfa", "ocfa", "pso", "oracle"];

/// Parameters of the solvers that have any; each solver reads its own.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolverOptions {
    pub pso: PsoOptions,
    pub oracle: OracleOptions,
}

/// Why [`solver_by_name`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RegistryError {
    #[error("unknown solver '{name}' (known: {known})")]
    UnknownSolver { name: String, known: String },
    #[error(transparent)]
    InvalidOptions(#[from] SolveError),
}

/// The solver registered as `name`, with its options from `options`.
pub fn solver_by_name(
    name: &str,
    options: &SolverOptions,
) -> Result<Box<dyn Solver>, RegistryError> {
    match name {
        "ptcfa" => Ok(Box::new(Ptcfa)),
        "ocfa" => Ok(Box::new(Ocfa)),
        "pso" => Ok(Box::new(Pso::new(options.pso.clone())?)),
        "oracle" => Ok(Box::new(Oracle::new(options.oracle.clone())?)),
        _ => Err(RegistryError::UnknownSolver {
            name: name.to_string(),
            known: SOLVER_NAMES.join(", "),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_name_resolves_and_unknown_lists_them() {
        for name in SOLVER_NAMES {
            assert_eq!(
                solver_by_name(name, &SolverOptions::default())
                    .unwrap()
                    .name(),
                name
            );
        }
        let err = solver_by_name("simplex", &SolverOptions::default())
            .err()
            .unwrap();
        assert!(err.to_string().contains("ptcfa") && err.to_string().contains("oracle"));
    }
}
