//! Solver configurations ([`Variant`]): the unit every row, summary, series, profile and
//! comparison is of.
//!
//! A configuration is a name, a solver and the solver's parameters. A manifest declares them
//! three ways, which combine:
//! - `solvers = ["pso", …]`: one default configuration per solver, named as the solver;
//! - `[[variant]] name = "pso-400" solver = "pso" iterations = 400`: a named one;
//! - a swept solver parameter (`[sweep] pso.iterations = [25, 100]`): every configuration of
//!   that solver becomes one per value, named `pso@iterations=25`, and nothing else runs again.
//!
//! A configuration's parameters are, from weakest to strongest: the solver's defaults, the
//! `[solver.NAME]` table, the `[[variant]]`'s own keys, the swept values. A key a `[[variant]]`
//! sets may not be swept too (which would win is a guess a reader should not have to make).
//! A `[[variant]]` of a seeded solver may also set `seeds = K`: it runs K times per instance,
//! in place of the manifest's `solver_seeds`.

use super::raw::{Context, RawSolverTable, SweepEntry};
use super::sweep::{SweepKey, Value};
use super::{ManifestError, SolverParameters};
use toml::Spanned;
use uav_coalitions_solvers::registry::{ParameterValues, Registry};

/// A named solver configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Unique within the experiment; the `variant` column of every row.
    pub name: String,
    /// The registry name of its solver.
    pub solver: &'static str,
    /// Every parameter of the solver, resolved (defaults filled in).
    pub parameters: ParameterValues,
    /// The swept solver parameters that made it, as (results column, value), in sweep order.
    pub swept: Vec<(String, Value)>,
    /// The parameters its `[[variant]]` table sets itself (they win over `[solver.NAME]`).
    pub own_keys: Vec<String>,
    /// Its solver draws random numbers from the solve's seed: it runs once per solver seed.
    pub seeded: bool,
    /// The solver seeds its `[[variant]]` sets (`seeds = K`), in place of the manifest's.
    pub seeds: Option<usize>,
}

impl Variant {
    /// The value of a results column of its solver's parameters (`pso_iterations`), `None` for
    /// another solver's column.
    pub fn column(&self, column: &str) -> Option<&serde_json::Value> {
        let parameter = column
            .strip_prefix(self.solver)
            .and_then(|rest| rest.strip_prefix('_'))?;
        self.parameters.get(parameter)
    }
}

/// A configuration as written, before the sweep expands it.
pub(super) struct Declared {
    pub(super) name: String,
    pub(super) solver: &'static str,
    /// Its own parameter keys, with where each stands.
    own: Vec<(Spanned<String>, serde_json::Value)>,
    /// Its own solver seeds (`seeds = K`).
    seeds: Option<usize>,
    span: std::ops::Range<usize>,
}

/// Characters a declared configuration's name may have; `@`, `=` and `,` are kept for the
/// names the sweep makes, so the two never clash.
fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')
}

/// The configurations the manifest declares: one per listed solver, then each `[[variant]]`
/// in file order; names unique, solvers registered; `runs_once` for an experiment that runs
/// each configuration once (trace, energy), where a `[[variant]]`'s seeds must be 1.
pub(super) fn declared(
    cx: &Context<'_>,
    solvers: &[Spanned<String>],
    tables: &[Spanned<RawSolverTable>],
    registry: &Registry,
    runs_once: bool,
) -> Result<Vec<Declared>, ManifestError> {
    let mut out: Vec<Declared> = Vec::new();
    for s in solvers {
        let descriptor = registry
            .get(s.get_ref())
            .map_err(|e| cx.error(s.span(), "solvers", e.to_string()))?;
        if out.iter().any(|d| d.name == descriptor.name()) {
            return Err(cx.error(
                s.span(),
                "solvers",
                format!("'{}' is listed twice", s.get_ref()),
            ));
        }
        out.push(Declared {
            name: descriptor.name().to_string(),
            solver: descriptor.name(),
            own: Vec::new(),
            seeds: None,
            span: s.span(),
        });
    }
    for table in tables {
        let text = |key: &str| -> Result<Spanned<String>, ManifestError> {
            let Some((k, v)) = table.get_ref().iter().find(|(k, _)| k.get_ref() == key) else {
                return Err(cx.error(
                    table.span(),
                    &format!("variant.{key}"),
                    format!(
                        "is missing: a [[variant]] names itself and its solver ({key} = \"…\")"
                    ),
                ));
            };
            match v.get_ref() {
                toml::Value::String(t) => Ok(Spanned::new(k.span(), t.clone())),
                other => Err(cx.error(
                    v.span(),
                    &format!("variant.{key}"),
                    format!("expected a string, got {other}"),
                )),
            }
        };
        let name = text("name")?;
        let solver = text("solver")?;
        let n = name.get_ref();
        if n.is_empty() || !n.chars().all(is_name_char) {
            return Err(cx.error(
                name.span(),
                "variant.name",
                format!("'{n}' must be non-empty letters, digits, '_', '-' or '.'"),
            ));
        }
        let key = |k: &str| format!("variant.{n}.{k}");
        let descriptor = registry
            .get(solver.get_ref())
            .map_err(|e| cx.error(solver.span(), &key("solver"), e.to_string()))?;
        // A name that is a solver's, in any case, must be that very solver's own default.
        let lower = n.to_ascii_lowercase();
        let names_another = registry
            .iter()
            .any(|d| d.name() == lower && (d.name() != descriptor.name() || lower != *n));
        if names_another || lower == crate::schema::BOUND {
            return Err(cx.error(
                name.span(),
                "variant.name",
                format!("'{n}' names another solver; choose a name of its own"),
            ));
        }
        // Names differing only in case would share a legend label (labels are capitals).
        if out.iter().any(|d| d.name.eq_ignore_ascii_case(n)) {
            return Err(cx.error(
                name.span(),
                "variant.name",
                format!("a configuration is named '{n}' already"),
            ));
        }
        let mut own = Vec::new();
        let mut seeds = None;
        for (k, v) in table.get_ref() {
            if matches!(k.get_ref().as_str(), "name" | "solver") {
                continue;
            }
            if k.get_ref() == "seeds" {
                if descriptor.parameter("seeds").is_some() {
                    return Err(cx.error(
                        k.span(),
                        &key("seeds"),
                        format!(
                            "a [[variant]]'s seeds are its solver seeds, so {}'s own parameter 'seeds' cannot be set here; set it in [solver.{}]",
                            descriptor.name(),
                            descriptor.name()
                        ),
                    ));
                }
                let max = crate::seeds::MAX_SOLVER_SEEDS;
                let count = match v.get_ref() {
                    toml::Value::Integer(i) => usize::try_from(*i).ok(),
                    _ => None,
                };
                let count = count.filter(|c| (1..=max).contains(c)).ok_or_else(|| {
                    cx.error(
                        v.span(),
                        &key("seeds"),
                        format!(
                            "must be a whole number from 1 to {max}, got {}",
                            v.get_ref()
                        ),
                    )
                })?;
                if runs_once && count != 1 {
                    return Err(cx.error(
                        v.span(),
                        &key("seeds"),
                        "a trace or energy experiment runs each solver once: seeds must be 1",
                    ));
                }
                if count > 1 && !descriptor.info.seeded {
                    return Err(cx.error(
                        v.span(),
                        &key("seeds"),
                        format!(
                            "{} draws no random numbers: more seeds would run it again for nothing",
                            descriptor.name()
                        ),
                    ));
                }
                seeds = Some(count);
                continue;
            }
            if descriptor.parameter(k.get_ref()).is_none() {
                let known: Vec<&str> = descriptor.parameters.iter().map(|p| p.name).collect();
                return Err(cx.error(
                    k.span(),
                    &key(k.get_ref()),
                    format!(
                        "{} has no parameter '{}' (known: {})",
                        descriptor.name(),
                        k.get_ref(),
                        known.join(", ")
                    ),
                ));
            }
            let json = serde_json::to_value(v.get_ref())
                .map_err(|e| cx.error(v.span(), &key(k.get_ref()), e.to_string()))?;
            own.push((k.clone(), json));
        }
        out.push(Declared {
            name: n.clone(),
            solver: descriptor.name(),
            own,
            seeds,
            span: table.span(),
        });
    }
    Ok(out)
}

/// One swept solver parameter: its key as written, its solver and parameter, its values.
pub(super) struct SolverSweep<'e> {
    pub(super) entry: &'e SweepEntry,
    pub(super) solver: &'static str,
    pub(super) parameter: &'static str,
    pub(super) values: Vec<Value>,
}

/// Whether the declared configurations, expanded over the swept parameters of their solvers,
/// stay within `limit`; the error points at the first swept solver key.
pub(super) fn within_limit(
    cx: &Context<'_>,
    declared: &[Declared],
    sweeps: &[SolverSweep<'_>],
    limit: usize,
) -> Result<(), ManifestError> {
    let count = declared.iter().try_fold(0usize, |total, d| {
        let own = sweeps
            .iter()
            .filter(|s| s.solver == d.solver)
            .try_fold(1usize, |n, s| n.checked_mul(s.values.len()))?;
        total.checked_add(own)
    });
    match count {
        Some(n) if n <= limit => Ok(()),
        _ => {
            let (span, key) = sweeps.first().map_or((0..0, "sweep".to_string()), |s| {
                (s.entry.key_span.clone(), format!("sweep.{}", s.entry.key))
            });
            Err(cx.error(
                span,
                &key,
                format!("the swept solver parameters make more than {limit} configurations"),
            ))
        }
    }
}

/// Every configuration that runs: each declared one, expanded over the swept parameters of its
/// solver, in declaration order (within one, the first swept key varies slowest).
pub(super) fn expand(
    cx: &Context<'_>,
    declared: &[Declared],
    overrides: &SolverParameters,
    sweeps: &[SolverSweep<'_>],
    registry: &Registry,
) -> Result<Vec<Variant>, ManifestError> {
    for s in sweeps {
        if !declared.iter().any(|d| d.solver == s.solver) {
            return Err(cx.error(
                s.entry.key_span.clone(),
                &format!("sweep.{}", s.entry.key),
                format!(
                    "{} has no configuration in this experiment (list it in solvers or a [[variant]])",
                    s.solver
                ),
            ));
        }
    }
    let mut variants = Vec::new();
    for d in declared {
        let descriptor = registry
            .get(d.solver)
            .map_err(|e| cx.error(d.span.clone(), "solvers", e.to_string()))?;
        let mut base = overrides.get(d.solver).cloned().unwrap_or_default();
        for (k, v) in &d.own {
            base.insert(k.get_ref().clone(), v.clone());
        }
        let own: Vec<&SolverSweep> = sweeps.iter().filter(|s| s.solver == d.solver).collect();
        for s in &own {
            if overrides
                .get(d.solver)
                .is_some_and(|o| o.contains_key(s.parameter))
            {
                return Err(cx.error(
                    s.entry.key_span.clone(),
                    &format!("sweep.{}", s.entry.key),
                    format!(
                        "is swept and set in [solver.{}]; set it or sweep it, not both",
                        d.solver
                    ),
                ));
            }
            if let Some((k, _)) = d.own.iter().find(|(k, _)| k.get_ref() == s.parameter) {
                return Err(cx.error(
                    k.span(),
                    &format!("variant.{}.{}", d.name, s.parameter),
                    format!(
                        "is set here and swept as {}; set it or sweep it, not both",
                        s.entry.key
                    ),
                ));
            }
        }
        // The product of the swept values, the first key slowest (as the cells are).
        let mut combinations: Vec<Vec<(usize, Value)>> = vec![Vec::new()];
        for (i, s) in own.iter().enumerate() {
            combinations = combinations
                .into_iter()
                .flat_map(|c| {
                    s.values.iter().map(move |v| {
                        let mut next = c.clone();
                        next.push((i, *v));
                        next
                    })
                })
                .collect();
        }
        for combination in combinations {
            let mut values = base.clone();
            let mut swept = Vec::new();
            let mut label = Vec::new();
            for &(i, v) in &combination {
                values.insert(own[i].parameter.to_string(), v.to_json());
                swept.push((format!("{}_{}", d.solver, own[i].parameter), v));
                label.push(format!("{}={v}", own[i].parameter));
            }
            let name = if label.is_empty() {
                d.name.clone()
            } else {
                format!("{}@{}", d.name, label.join(","))
            };
            let parameters = descriptor.resolve(&values).map_err(|e| {
                let parameter = super::checks::registry_error_parameter(&e).unwrap_or("");
                // Point at the key that set the refused value: the variant's own, the swept
                // one, or the configuration as a whole.
                let (span, key) =
                    if let Some((k, _)) = d.own.iter().find(|(k, _)| k.get_ref() == parameter) {
                        (k.span(), format!("variant.{}.{parameter}", d.name))
                    } else if let Some(s) = own.iter().find(|s| s.parameter == parameter) {
                        (s.entry.key_span.clone(), format!("sweep.{}", s.entry.key))
                    } else {
                        (d.span.clone(), format!("variant.{}", d.name))
                    };
                cx.error(span, &key, format!("configuration {name}: {e}"))
            })?;
            variants.push(Variant {
                name,
                solver: d.solver,
                parameters,
                swept,
                own_keys: d.own.iter().map(|(k, _)| k.get_ref().clone()).collect(),
                seeded: descriptor.info.seeded,
                seeds: d.seeds,
            });
        }
    }
    Ok(variants)
}

/// The sweep's solver keys, split from its generator keys.
pub(super) fn solver_sweeps<'e>(
    registry: &Registry,
    entries: &'e [SweepEntry],
    sweep: &[(String, Vec<Value>)],
) -> Vec<SolverSweep<'e>> {
    entries
        .iter()
        .filter_map(|entry| match SweepKey::parse(registry, &entry.key)? {
            SweepKey::Solver { solver, parameter } => {
                let column = format!("{solver}_{parameter}");
                let values = sweep.iter().find(|(c, _)| *c == column)?.1.clone();
                Some(SolverSweep {
                    entry,
                    solver,
                    parameter,
                    values,
                })
            }
            SweepKey::Generator(_) => None,
        })
        .collect()
}

#[cfg(test)]
mod tests;
