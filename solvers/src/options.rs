//! Solver parameters: typed options structs declared once with
//! [`solver_options!`](crate::solver_options), which derives serde (defaults for omitted keys,
//! unknown keys rejected), `Default`, and the table of [`Parameter`]s (name, type, doc) that
//! `uavc solvers`, manifests and result columns read.

use serde::{de::DeserializeOwned, Serialize};
use std::fmt::Debug;

/// The type of a parameter as the CLI shows it and result columns store it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParameterType {
    /// A non-negative integer.
    Count,
    /// A finite real number.
    Number,
    /// `true` or `false`.
    Flag,
    /// A non-negative integer or none (`null` in JSON, omitted in TOML).
    OptionalCount,
    /// A finite real number or none.
    OptionalNumber,
}

impl ParameterType {
    pub fn as_str(self) -> &'static str {
        match self {
            ParameterType::Count => "count",
            ParameterType::Number => "number",
            ParameterType::Flag => "flag",
            ParameterType::OptionalCount => "optional-count",
            ParameterType::OptionalNumber => "optional-number",
        }
    }
}

/// Rust types a parameter may have, with their [`ParameterType`].
pub trait ParameterValue {
    const TYPE: ParameterType;
}

macro_rules! parameter_types {
    ($($ty:ty => $kind:ident),* $(,)?) => {
        $(impl ParameterValue for $ty {
            const TYPE: ParameterType = ParameterType::$kind;
        })*
    };
}

parameter_types! {
    u32 => Count, u64 => Count, usize => Count, f64 => Number, bool => Flag,
    Option<u32> => OptionalCount, Option<u64> => OptionalCount, Option<usize> => OptionalCount,
    Option<f64> => OptionalNumber,
}

/// One parameter of a solver's options.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parameter {
    /// The field name: `[solver.NAME]` key, `NAME.PARAM` in sweeps and `--set`, column
    /// `NAME_PARAM` in results.
    pub name: &'static str,
    pub ty: ParameterType,
    /// The field's doc comment.
    pub doc: &'static str,
}

impl Parameter {
    /// The doc comment's first paragraph as one line (a sentence broken over several comment
    /// lines is joined, not cut).
    pub fn summary(&self) -> String {
        self.doc
            .lines()
            .map(str::trim)
            .skip_while(|l| l.is_empty())
            .take_while(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// A parameter value that a solver's options refuse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{parameter}: {reason}")]
pub struct ParameterError {
    pub parameter: String,
    pub reason: String,
}

impl ParameterError {
    pub fn new(parameter: &str, reason: impl Into<String>) -> Self {
        ParameterError {
            parameter: parameter.to_string(),
            reason: reason.into(),
        }
    }
}

/// The table of parameters of an options type (written by
/// [`solver_options!`](crate::solver_options)).
pub trait Parameters {
    const PARAMETERS: &'static [Parameter];
}

/// A solver's options: deserialisable with defaults, and checked by [`SolverOptions::validate`].
pub trait SolverOptions:
    Parameters + Serialize + DeserializeOwned + Default + Clone + Debug + Send + Sync + 'static
{
    /// Refuse values the solver cannot use, naming the parameter.
    fn validate(&self) -> Result<(), ParameterError>;
}

/// Check that a number is finite and non-negative.
pub fn non_negative(parameter: &str, value: f64) -> Result<(), ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParameterError::new(
            parameter,
            format!("must be a non-negative finite number, got {value}"),
        ))
    }
}

/// Check that a wall-clock limit is a positive number of seconds that fits a `Duration`.
pub fn positive_seconds(parameter: &str, seconds: f64) -> Result<(), ParameterError> {
    if seconds.is_finite()
        && seconds > 0.0
        && std::time::Duration::try_from_secs_f64(seconds).is_ok()
    {
        Ok(())
    } else {
        Err(ParameterError::new(
            parameter,
            format!("must be a positive number of seconds that fits a duration, got {seconds}"),
        ))
    }
}

/// Check that a count is at most `limit`.
pub fn at_most(parameter: &str, value: u64, limit: u64) -> Result<(), ParameterError> {
    if value <= limit {
        Ok(())
    } else {
        Err(ParameterError::new(
            parameter,
            format!("must be at most {limit}, got {value}"),
        ))
    }
}

/// Check that a count is at least one.
pub fn at_least_one(parameter: &str, value: u64) -> Result<(), ParameterError> {
    if value >= 1 {
        Ok(())
    } else {
        Err(ParameterError::new(parameter, "must be at least 1"))
    }
}

/// Declare a solver's options struct once: each field with its doc comment, type and default.
///
/// ```
/// use uav_coalitions_solvers::options::{Parameters, ParameterType};
/// uav_coalitions_solvers::solver_options! {
///     /// Options of a toy solver.
///     pub struct ToyOptions {
///         /// How many rounds to run.
///         pub rounds: u64 = 10,
///         /// Optional wall-clock limit, seconds.
///         pub max_seconds: Option<f64> = None,
///     }
/// }
/// assert_eq!(ToyOptions::default().rounds, 10);
/// assert_eq!(ToyOptions::PARAMETERS[1].name, "max_seconds");
/// assert_eq!(ToyOptions::PARAMETERS[1].ty, ParameterType::OptionalNumber);
/// assert_eq!(ToyOptions::PARAMETERS[0].summary(), "How many rounds to run.");
/// // Unknown keys are refused.
/// assert!(serde_json::from_str::<ToyOptions>(r#"{"round": 3}"#).is_err());
/// ```
///
/// The generated code derives `serde::Serialize` and `serde::Deserialize`, so the crate that
/// uses the macro depends on `serde` (with the `derive` feature).
#[macro_export]
macro_rules! solver_options {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[doc = $doc:literal])+
                pub $field:ident : $ty:ty = $default:expr
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        $vis struct $name {
            $(
                $(#[doc = $doc])+
                pub $field: $ty,
            )*
        }

        impl ::core::default::Default for $name {
            fn default() -> Self {
                $name { $($field: $default,)* }
            }
        }

        impl $crate::options::Parameters for $name {
            const PARAMETERS: &'static [$crate::options::Parameter] = &[
                $($crate::options::Parameter {
                    name: stringify!($field),
                    ty: <$ty as $crate::options::ParameterValue>::TYPE,
                    doc: concat!($($doc, "\n"),+),
                },)*
            ];
        }
    };
}

solver_options! {
    /// The options of a solver without parameters.
    pub struct NoOptions {}
}

impl SolverOptions for NoOptions {
    fn validate(&self) -> Result<(), ParameterError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    solver_options! {
        struct Sample {
            /// A count.
            ///
            /// More text.
            pub count: usize = 3,
            /// A factor.
            pub factor: f64 = 0.5,
            /// A switch.
            pub on: bool = true,
        }
    }

    #[test]
    fn the_table_follows_the_fields() {
        let names: Vec<&str> = Sample::PARAMETERS.iter().map(|p| p.name).collect();
        assert_eq!(names, ["count", "factor", "on"]);
        assert_eq!(Sample::PARAMETERS[0].summary(), "A count.");
        assert_eq!(Sample::PARAMETERS[1].ty, ParameterType::Number);
        let json = serde_json::to_value(Sample::default()).unwrap();
        assert_eq!(json["count"], 3);
        let partial: Sample = serde_json::from_str(r#"{"factor": 2}"#).unwrap();
        assert_eq!((partial.count, partial.factor), (3, 2.0));
        let err = serde_json::from_str::<Sample>(r#"{"cuont": 1}"#).unwrap_err();
        assert!(err.to_string().contains("count"), "{err}");
    }

    #[test]
    fn checks_name_the_parameter() {
        assert!(non_negative("inertia", 0.0).is_ok());
        let e = non_negative("inertia", f64::NAN).unwrap_err();
        assert_eq!(e.parameter, "inertia");
        assert!(at_least_one("iterations", 0).is_err());
    }
}
