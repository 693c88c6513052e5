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

/// How a parameter's values are stored in the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    Integer,
    Number,
    Flag,
}

/// A generator setting as a results column: declared once, read by the sweep, the cells, the
/// rows, the results table and the chart titles.
#[derive(Debug, Clone, Copy)]
pub struct GeneratorColumn {
    pub name: &'static str,
    pub ty: ColumnType,
    /// The axis title, with its unit.
    pub title: &'static str,
    /// Its value in a cell's settings (a flag as 1 or 0; `capacity_max` as the generator uses
    /// it, following the location count when unset).
    pub value: fn(&GeneratorSettings) -> f64,
}

/// Generator settings a sweep may list, in the results table's column order.
pub const GENERATOR_COLUMNS: [GeneratorColumn; 11] = [
    GeneratorColumn {
        name: "uavs",
        ty: ColumnType::Integer,
        title: "Number of UAVs",
        value: |g| g.uavs as f64,
    },
    GeneratorColumn {
        name: "locations",
        ty: ColumnType::Integer,
        title: "Number of locations",
        value: |g| g.locations as f64,
    },
    GeneratorColumn {
        name: "resource_types",
        ty: ColumnType::Integer,
        title: "Number of resource types",
        value: |g| g.resource_types as f64,
    },
    GeneratorColumn {
        name: "sensor_range",
        ty: ColumnType::Number,
        title: "Sensor range (m)",
        value: |g| g.sensor_range,
    },
    GeneratorColumn {
        name: "side",
        ty: ColumnType::Number,
        title: "Side of the area (m)",
        value: |g| g.side,
    },
    GeneratorColumn {
        name: "margin",
        ty: ColumnType::Number,
        title: "Margin of the fly zone (m)",
        value: |g| g.margin,
    },
    GeneratorColumn {
        name: "speed",
        ty: ColumnType::Number,
        title: "Speed (m/s)",
        value: |g| g.speed,
    },
    GeneratorColumn {
        name: "min_turn_radius",
        ty: ColumnType::Number,
        title: "Minimum turning radius (m)",
        value: |g| g.min_turn_radius,
    },
    GeneratorColumn {
        name: "requirement_max",
        ty: ColumnType::Integer,
        title: "Largest requirement per resource type",
        value: |g| g.requirement_max as f64,
    },
    GeneratorColumn {
        name: "capacity_max",
        ty: ColumnType::Integer,
        title: "Largest capacity per resource type",
        value: |g| g.effective_capacity_max() as f64,
    },
    GeneratorColumn {
        name: "feasibility_filter",
        ty: ColumnType::Flag,
        title: "Feasibility filter",
        value: |g| g.feasibility_filter as u8 as f64,
    },
];

/// The generator setting named `name`.
pub fn generator_column(name: &str) -> Option<&'static GeneratorColumn> {
    GENERATOR_COLUMNS.iter().find(|c| c.name == name)
}

/// The column type of a generator setting, if `key` is one.
pub fn generator_key_type(key: &str) -> Option<ColumnType> {
    generator_column(key).map(|c| c.ty)
}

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
