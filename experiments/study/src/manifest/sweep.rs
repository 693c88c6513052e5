//! What a sweep may vary: generator settings and solver parameters ([`SweepKey`]), their
//! values ([`Value`]), and the results columns of solver parameters ([`ParameterColumn`]).

use uav_coalitions::GeneratorSettings;
use uav_coalitions_solvers::options::Parameter;
use uav_coalitions_solvers::Registry;

/// A value of a swept parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl Value {
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Int(i) => i as f64,
            Value::Float(f) => f,
            Value::Bool(b) => b as u8 as f64,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x}"),
            Value::Bool(b) => write!(f, "{b}"),
        }
    }
}

pub use crate::schema::{
    generator_column, generator_key_type, ColumnType, GeneratorColumn, GENERATOR_COLUMNS,
};

/// What a sweep key sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepKey {
    Generator(&'static str),
    Solver {
        solver: &'static str,
        parameter: &'static str,
    },
}

impl SweepKey {
    /// `uavs`, or `NAME.PARAM` / `NAME_PARAM` of a registered solver.
    pub fn parse(registry: &Registry, key: &str) -> Option<SweepKey> {
        if let Some(g) = generator_column(key) {
            return Some(SweepKey::Generator(g.name));
        }
        registry.iter().find_map(|d| {
            let rest = key.strip_prefix(d.name())?;
            let name = rest.strip_prefix('.').or_else(|| rest.strip_prefix('_'))?;
            let parameter = d.parameter(name)?;
            Some(SweepKey::Solver {
                solver: d.name(),
                parameter: parameter.name,
            })
        })
    }

    /// The results column this key fills.
    pub fn column(self) -> String {
        match self {
            SweepKey::Generator(g) => g.to_string(),
            SweepKey::Solver { solver, parameter } => format!("{solver}_{parameter}"),
        }
    }

    /// Every key a sweep accepts, for messages.
    pub fn known(registry: &Registry) -> String {
        let mut keys: Vec<String> = GENERATOR_COLUMNS
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        for d in registry.iter() {
            keys.extend(
                d.parameters
                    .iter()
                    .map(|p| format!("{}.{}", d.name(), p.name)),
            );
        }
        keys.join(", ")
    }
}

/// A results column of a solver parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterColumn {
    pub solver: &'static str,
    pub parameter: &'static Parameter,
    /// `NAME_PARAM`.
    pub column: String,
}

/// Apply one swept value to the generator settings.
pub fn apply_generator(
    key: &str,
    value: Value,
    generator: &mut GeneratorSettings,
) -> Result<(), String> {
    let as_count = |v: Value| -> Result<usize, String> {
        match v {
            Value::Int(i) if i >= 0 => Ok(i as usize),
            other => Err(format!("expected a non-negative integer, got {other}")),
        }
    };
    let as_number = |v: Value| -> Result<f64, String> {
        match v {
            Value::Int(i) => Ok(i as f64),
            Value::Float(f) if f.is_finite() => Ok(f),
            other => Err(format!("expected a finite number, got {other}")),
        }
    };
    let as_u32 = |v: Value| -> Result<u32, String> {
        as_count(v).and_then(|c| u32::try_from(c).map_err(|_| format!("{c} is too large")))
    };
    match key {
        "uavs" => generator.uavs = as_count(value)?,
        "locations" => generator.locations = as_count(value)?,
        "resource_types" => generator.resource_types = as_count(value)?,
        "side" => generator.side = as_number(value)?,
        "margin" => generator.margin = as_number(value)?,
        "speed" => generator.speed = as_number(value)?,
        "min_turn_radius" => generator.min_turn_radius = as_number(value)?,
        "sensor_range" => generator.sensor_range = as_number(value)?,
        "requirement_max" => generator.requirement_max = as_u32(value)?,
        "capacity_max" => generator.capacity_max = Some(as_u32(value)?),
        "feasibility_filter" => match value {
            Value::Bool(b) => generator.feasibility_filter = b,
            other => return Err(format!("expected true or false, got {other}")),
        },
        other => return Err(format!("'{other}' is not a generator setting")),
    }
    Ok(())
}

impl Value {
    pub(crate) fn to_json(self) -> serde_json::Value {
        match self {
            Value::Int(i) => i.into(),
            Value::Float(f) => f.into(),
            Value::Bool(b) => b.into(),
        }
    }
}
