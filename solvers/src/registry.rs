//! Solvers by name.

use crate::{Ocfa, Ptcfa};
use uav_coalitions::Solver;

/// The names [`solver_by_name`] knows, in the order the CLI lists them.
pub const SOLVER_NAMES: [&str; 2] = ["ptcfa", "ocfa"];

/// Parameters of the solvers that have any; each solver reads its own.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolverOptions {}

/// An unknown solver name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown solver '{name}' (known: {known})")]
pub struct UnknownSolver {
    pub name: String,
    pub known: String,
}

/// The solver registered as `name`.
pub fn solver_by_name(
    name: &str,
    _options: &SolverOptions,
) -> Result<Box<dyn Solver>, UnknownSolver> {
    match name {
        "ptcfa" => Ok(Box::new(Ptcfa)),
        "ocfa" => Ok(Box::new(Ocfa)),
        _ => Err(UnknownSolver {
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
        assert!(err.to_string().contains("ptcfa"));
    }
}
