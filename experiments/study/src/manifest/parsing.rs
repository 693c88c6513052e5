//! A manifest's text to a checked [`Experiment`]: TOML parsed with spans, every table checked,
//! cells and configurations expanded, limits enforced; and a manifest stored beside its
//! results, with the repetition override it may record.

use super::checks::{check_charts, check_compare, checked_sweep, solver_overrides, sweep_entries};
use super::raw::{line_column, Context, RawManifest};
use super::{
    generator_key_type, units_within_limit, variants, Experiment, Kind, ManifestError, SweepKey,
    Variant, MAX_CELLS, ORACLE, REPETITIONS_OVERRIDE,
};
use std::sync::Arc;
use toml::Spanned;
use uav_coalitions::{GeneratorSettings, Objective};
use uav_coalitions_solvers::registry::Registry;

/// The `pair_over` list, each name one of [`crate::seeds::PAIRABLE`], none twice.
fn paired(
    cx: &Context<'_>,
    raw: &Option<toml::Spanned<Vec<toml::Spanned<String>>>>,
) -> Result<Vec<String>, ManifestError> {
    let Some(list) = raw else {
        return Ok(Vec::new());
    };
    let mut names: Vec<String> = Vec::new();
    for name in list.get_ref() {
        let n = name.get_ref();
        if !crate::seeds::PAIRABLE.contains(&n.as_str()) {
            return Err(cx.error(
                name.span(),
                "pair_over",
                format!(
                    "'{n}' changes the instances' layout; only {} can be paired",
                    crate::seeds::PAIRABLE.join(", ")
                ),
            ));
        }
        if names.contains(n) {
            return Err(cx.error(name.span(), "pair_over", format!("'{n}' is listed twice")));
        }
        names.push(n.clone());
    }
    Ok(names)
}

/// Parse and check a manifest; `file` is how errors name it.
pub fn parse(
    file: &str,
    text: &str,
    registry: &Arc<Registry>,
) -> Result<Experiment, ManifestError> {
    let cx = Context { file, text };
    let raw: RawManifest = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let message = e.message().to_string();
        // serde names an unknown or missing key in its message ("unknown field `x`"); for
        // other errors the key is the one assigned on the offending line.
        let named = (message.starts_with("unknown field") || message.starts_with("missing field"))
            .then(|| message.split('`').nth(1).map(str::to_string))
            .flatten();
        let key = named.unwrap_or_else(|| {
            let (line, _) = line_column(text, span.start);
            let source_line = text.lines().nth(line - 1).unwrap_or("");
            match source_line.split_once('=') {
                Some((k, _)) => k.trim().trim_matches('"').to_string(),
                None => source_line.trim().to_string(),
            }
        });
        cx.error(span, &key, message)
    })?;
    let name = raw.name.get_ref().clone();
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(cx.error(
            raw.name.span(),
            "name",
            "must be non-empty letters, digits, '_' or '-' (it names the output folder)",
        ));
    }
    let kind = match raw.kind.as_ref().map(|k| k.get_ref().as_str()) {
        None | Some("sweep") => Kind::Sweep,
        Some("gap") => Kind::Gap,
        Some("trace") => Kind::Trace,
        Some("energy") => Kind::Energy,
        Some(other) => {
            return Err(cx.error(
                raw.kind.as_ref().expect("some").span(),
                "kind",
                format!("unknown kind '{other}' (known: sweep, gap, trace, energy)"),
            ))
        }
    };
    let reps = *raw.repetitions.get_ref();
    if reps < 1 {
        return Err(cx.error(
            raw.repetitions.span(),
            "repetitions",
            format!("must be at least 1, got {reps}"),
        ));
    }
    let listed: &[Spanned<String>] = raw.solvers.as_ref().map_or(&[], |l| l.get_ref());
    if listed.is_empty() && raw.variant.is_empty() {
        match &raw.solvers {
            Some(list) if kind != Kind::Energy => {
                return Err(cx.error(list.span(), "solvers", "lists no solver"))
            }
            None if kind != Kind::Energy => {
                return Err(cx.error(
                    0..0,
                    "solvers",
                    format!(
                        "is missing, and no [[variant]] names a solver (known: {})",
                        registry.names().join(", ")
                    ),
                ))
            }
            _ => {}
        }
    }
    let runs_once = matches!(kind, Kind::Trace | Kind::Energy);
    let declared = variants::declared(&cx, listed, &raw.variant, registry, runs_once)?;
    let mut solvers: Vec<String> = Vec::new();
    for d in &declared {
        if !solvers.iter().any(|s| s == d.solver) {
            solvers.push(d.solver.to_string());
        }
    }
    // The gap's reference is the configuration named `oracle`: added when none is declared.
    // The solvers whose parameters the run records: the listed ones, and the oracle of a gap.
    let mut run_solvers = solvers.clone();
    if kind == Kind::Gap && !run_solvers.iter().any(|s| s == ORACLE) {
        registry.get(ORACLE).map_err(|e| {
            cx.error(
                0..0,
                "kind",
                format!("a gap experiment needs the oracle: {e}"),
            )
        })?;
        run_solvers.push(ORACLE.to_string());
    }
    let overrides = solver_overrides(&cx, &raw.solver, registry, &run_solvers)?;
    let objectives: Vec<Objective> = match &raw.objectives {
        Some(list) => {
            if list.get_ref().is_empty() {
                return Err(cx.error(list.span(), "objectives", "lists no objective"));
            }
            list.get_ref()
                .iter()
                .map(|o| {
                    o.get_ref()
                        .parse()
                        .map_err(|e: String| cx.error(o.span(), "objectives", e))
                })
                .collect::<Result<_, _>>()?
        }
        None => vec![Objective::MissionTime],
    };
    let (generator, generator_span) = match &raw.generator {
        Some(g) => (g.get_ref().clone(), g.span()),
        None => (GeneratorSettings::default(), 0..0),
    };
    let entries = sweep_entries(&cx, &raw.sweep)?;
    let sweep = checked_sweep(&cx, &entries, registry, &overrides)?;
    let solver_sweeps = variants::solver_sweeps(registry, &entries, &sweep);
    // Sizes before anything is built: a sweep's product and its units grow multiplicatively.
    // Only generator settings make cells; a solver's swept parameter makes configurations.
    variants::within_limit(&cx, &declared, &solver_sweeps, MAX_CELLS)?;
    let variants = variants::expand(&cx, &declared, &overrides, &solver_sweeps, registry)?;
    // The gap's reference is the configuration named `oracle`; when none is (a swept oracle
    // parameter renames it), the reference is added with the `[solver.oracle]` parameters.
    let adds_oracle = kind == Kind::Gap && !variants.iter().any(|v| v.name == ORACLE);
    let gap_oracle = if adds_oracle {
        let parameters = registry
            .get(ORACLE)
            .and_then(|d| d.resolve(overrides.get(ORACLE).unwrap_or(&Default::default())))
            .map_err(|e| cx.error(0..0, "solver.oracle", e.to_string()))?;
        Some(Variant {
            name: ORACLE.to_string(),
            solver: ORACLE,
            parameters,
            swept: Vec::new(),
            own_keys: Vec::new(),
            seeded: false,
            seeds: None,
        })
    } else {
        None
    };
    let cell_count = sweep
        .iter()
        .filter(|(k, _)| generator_key_type(k).is_some())
        .try_fold(1usize, |n, (_, values)| n.checked_mul(values.len()))
        .filter(|&n| n <= MAX_CELLS);
    let Some(cell_count) = cell_count else {
        return Err(cx.error(
            0..0,
            "sweep",
            format!("the sweep's product has more than {MAX_CELLS} cells"),
        ));
    };
    let mut experiment = Experiment {
        name,
        kind,
        description: raw.description,
        notes: raw.notes,
        repetitions: reps as usize,
        seed: raw.seed,
        solvers,
        variants,
        gap_oracle,
        objectives,
        generator,
        registry: Arc::clone(registry),
        sweep,
        charts: raw.chart.iter().map(|c| c.get_ref().clone()).collect(),
        oracle_max_uavs: raw.oracle_max_uavs.unwrap_or(5),
        paper_table: raw.paper_table.as_ref().map(|t| t.get_ref().clone()),
        compare: None,
        source: text.to_string(),
        repetitions_override: None,
        pair_over: paired(&cx, &raw.pair_over)?,
        solver_seeds: match &raw.solver_seeds {
            None => 1,
            Some(k) => {
                let max = crate::seeds::MAX_SOLVER_SEEDS;
                match usize::try_from(*k.get_ref()) {
                    Ok(n) if (1..=max).contains(&n) => n,
                    _ => {
                        return Err(cx.error(
                            k.span(),
                            "solver_seeds",
                            format!("must be 1 to {max}, got {}", k.get_ref()),
                        ))
                    }
                }
            }
        },
        traces: raw.traces,
        cells: Vec::new(),
    };
    units_within_limit(
        cell_count,
        experiment.repetitions,
        experiment.units_per_repetition(),
    )
    .map_err(|message| cx.error(raw.repetitions.span(), "repetitions", message))?;
    // Every cell's settings must be valid before anything runs.
    experiment.cells = experiment.build_cells().map_err(|(key, message)| {
        let span = if generator_key_type(&key).is_some() || key == "generator" {
            generator_span.clone()
        } else {
            entries
                .iter()
                .find(|e| {
                    SweepKey::parse(registry, &e.key).map(SweepKey::column) == Some(key.clone())
                })
                .map_or(0..0, |e| e.key_span.clone())
        };
        let named = if key == "generator" {
            key
        } else {
            format!("sweep.{key}")
        };
        cx.error(span, &named, message)
    })?;
    if let Some(c) = &raw.compare {
        let names: Vec<String> = experiment.run_variants().map(|v| v.name.clone()).collect();
        experiment.compare = Some(check_compare(&cx, c, &names)?);
    }
    if let Some(t) = &raw.paper_table {
        if t.get_ref() != "table1" {
            return Err(cx.error(
                t.span(),
                "paper_table",
                format!("unknown paper table '{}' (known: table1)", t.get_ref()),
            ));
        }
    }
    // The oracle refuses more UAVs than it can enumerate: say so now, not hours into a run.
    for cell in &experiment.cells {
        let runs_oracle = experiment.solvers.iter().any(|s| s == ORACLE)
            || (kind == Kind::Gap && cell.generator.uavs <= experiment.oracle_max_uavs);
        if runs_oracle && cell.generator.uavs > uav_coalitions_solvers::oracle::MAX_UAVS {
            return Err(cx.error(
                0..0,
                "sweep.uavs",
                format!(
                    "cell {} has {} UAVs; the oracle enumerates member subsets of at most {} (drop it, or lower oracle_max_uavs)",
                    cell.describe(),
                    cell.generator.uavs,
                    uav_coalitions_solvers::oracle::MAX_UAVS
                ),
            ));
        }
    }
    if kind == Kind::Trace && experiment.cells.len() != 1 {
        return Err(cx.error(
            0..0,
            "sweep",
            format!(
                "a trace experiment draws one mission: its sweep must have one cell, not {}",
                experiment.cells.len()
            ),
        ));
    }
    if matches!(kind, Kind::Trace | Kind::Energy) && experiment.traces {
        return Err(cx.error(
            0..0,
            "traces",
            "only a sweep or gap experiment keeps incumbent traces",
        ));
    }
    // Only the seeded configurations without seeds of their own run with it.
    if experiment.solver_seeds > 1
        && !experiment
            .run_variants()
            .any(|v| v.seeded && v.seeds.is_none())
    {
        let span = raw.solver_seeds.as_ref().map_or(0..0, |k| k.span());
        return Err(cx.error(
            span,
            "solver_seeds",
            "no configuration here runs with it: none draws random numbers (PSO and ALNS do), or each that does sets its own seeds; more seeds would run nothing",
        ));
    }
    if matches!(kind, Kind::Trace | Kind::Energy) && experiment.solver_seeds != 1 {
        let span = raw.solver_seeds.as_ref().map_or(0..0, |k| k.span());
        return Err(cx.error(
            span,
            "solver_seeds",
            "a trace or energy experiment runs each solver once: solver_seeds must be 1",
        ));
    }
    if kind == Kind::Trace && reps != 1 {
        return Err(cx.error(
            raw.repetitions.span(),
            "repetitions",
            format!("a trace experiment draws one mission: repetitions must be 1, not {reps}"),
        ));
    }
    check_charts(&cx, &raw.chart, &mut experiment)?;
    let sweep_keys: Vec<&str> = experiment.sweep.iter().map(|(k, _)| k.as_str()).collect();
    if kind == Kind::Energy && !(sweep_keys.contains(&"uavs") && sweep_keys.contains(&"locations"))
    {
        return Err(cx.error(
            0..0,
            "sweep",
            "an energy experiment sweeps uavs and locations",
        ));
    }
    Ok(experiment)
}

/// Parse a manifest stored beside its results, with the repetition override it may record.
pub fn parse_stored(
    file: &str,
    text: &str,
    registry: &Arc<Registry>,
) -> Result<Experiment, ManifestError> {
    let mut experiment = parse(file, text, registry)?;
    if let Some(r) = text
        .lines()
        .last()
        .and_then(|l| l.strip_prefix(REPETITIONS_OVERRIDE))
        .and_then(|r| r.trim().parse().ok())
    {
        experiment.repetitions = r;
        experiment.repetitions_override = Some(r);
    }
    Ok(experiment)
}
