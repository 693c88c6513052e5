//! The sweep runner: units of work, parallel execution, crash-safe persistence, resume, shards.
//!
//! A **unit** is one (cell, repetition, configuration, solver seed, objective), or a gap's
//! bound on one instance. Units run in parallel on a rayon
//! pool; each finished unit is appended as one JSON line to `rows.jsonl` and flushed, so a run
//! killed at any point (even `kill -9`) resumes without redoing finished units. The final tables
//! are built from the rows sorted by unit, so they are identical whatever the thread count,
//! interruptions or sharding (compute-time columns aside).

use crate::manifest::{Cell, Experiment, Kind, Variant};
use crate::progress::{recording, TRACE_RECORDER};
use crate::record::{Provenance, RunRecord, RUN_RECORD};
use crate::schema::RowStatus;
pub use crate::schema::{ResultRow, BOUND};
use anyhow::Context;
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use uav_coalitions::generator::GeneratorError;
use uav_coalitions::{generate, Objective, SolveContext, SolveError};
use uav_coalitions_solvers::mission_time_lower_bound;

mod journal;
mod row;

pub use journal::{check_layout, merge_rows, read_rows};
use journal::{read_journal, same_rows};

/// One unit of work: a configuration (or a gap's bound) on one instance, for one objective.
#[derive(Debug, Clone)]
pub struct Unit {
    pub index: usize,
    pub cell: usize,
    pub rep: usize,
    /// The configuration's name ([`BOUND`] for a gap's bound).
    pub variant: String,
    pub solver: String,
    /// Which solver seed ([`crate::seeds::solver_seed`]).
    pub solver_rep: usize,
    pub objective: Objective,
}

/// How the rows of one (configuration, objective) ended: each status with its count.
pub type StatusCounts = (String, String, Vec<(String, usize)>);

/// How the rows ended, per (configuration, objective) in order of first appearance (unit
/// order: as declared): each status with its count, statuses in [`RowStatus::ALL`] order.
pub fn status_counts<'a>(rows: impl IntoIterator<Item = &'a ResultRow>) -> Vec<StatusCounts> {
    let mut index: HashMap<(String, String), usize> = HashMap::new();
    let mut keys: Vec<(String, String)> = Vec::new();
    let mut counts: Vec<BTreeMap<usize, usize>> = Vec::new();
    for r in rows {
        let rank = r.status.rank();
        let key = (r.variant.clone(), r.objective.clone());
        let at = *index.entry(key.clone()).or_insert_with(|| {
            keys.push(key);
            counts.push(BTreeMap::new());
            keys.len() - 1
        });
        *counts[at].entry(rank).or_default() += 1;
    }
    keys.into_iter()
        .zip(counts)
        .map(|((variant, objective), by_status)| {
            let statuses = by_status
                .into_iter()
                .map(|(rank, n)| {
                    let name = RowStatus::ALL.get(rank).map_or("other", |s| s.as_str());
                    (name.to_string(), n)
                })
                .collect();
            (variant, objective, statuses)
        })
        .collect()
}

/// Every unit of an experiment, in order: cell, repetition, configuration (a gap's bound
/// last), solver seed, objective.
pub fn units(experiment: &Experiment, cells: &[Cell]) -> Vec<Unit> {
    let mut units = Vec::new();
    for cell in cells {
        for rep in 0..experiment.repetitions {
            let mut push = |variant: &str, solver: &str, solver_rep: usize, objective| {
                units.push(Unit {
                    index: units.len(),
                    cell: cell.index,
                    rep,
                    variant: variant.to_string(),
                    solver: solver.to_string(),
                    solver_rep,
                    objective,
                })
            };
            for variant in experiment.cell_variants(cell) {
                for solver_rep in 0..experiment.seeds_of(variant) {
                    for &objective in &experiment.objectives {
                        push(&variant.name, variant.solver, solver_rep, objective);
                    }
                }
            }
            // The LP bound is on mission time only.
            if experiment.kind == Kind::Gap
                && experiment.objectives.contains(&Objective::MissionTime)
            {
                push(BOUND, BOUND, 0, Objective::MissionTime);
            }
        }
    }
    units
}

/// Results shared between the experiments of one `uavc paper` run: the same instance, solver,
/// parameters and objective are solved once (Table 1 and Figures 13–14 share their runs).
#[derive(Default)]
pub struct SharedRuns {
    memo: Mutex<HashMap<String, ResultRow>>,
}

/// A run stopped by its interrupt (Ctrl-C): the units finished before it are in the journal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted: {saved} of {total} units are saved")]
pub struct RunInterrupted {
    /// Units of this shard in the journal, from earlier runs included.
    pub saved: usize,
    pub total: usize,
}

fn interrupted(options: &RunOptions) -> bool {
    options
        .interrupt
        .is_some_and(|i| i.load(std::sync::atomic::Ordering::Relaxed))
}

fn run_unit(
    experiment: &Experiment,
    cell: &Cell,
    unit: &Unit,
    shared: Option<&SharedRuns>,
    options: &RunOptions,
) -> anyhow::Result<ResultRow> {
    let seed = cell.instance_seed(experiment.seed, unit.rep);
    let mut row = ResultRow::new(experiment, cell, unit, seed);
    let no_parameters = serde_json::Map::new();
    let parameters = experiment
        .variant(&unit.variant)
        .map_or(&no_parameters, |v: &Variant| &v.parameters);
    let solver_seed = crate::seeds::solver_seed(seed, unit.solver_rep);
    // The same instance, solver, parameters, solver seed and objective give the same
    // measurement.
    let key = format!(
        "{}|{seed}|{}|{}|{solver_seed}|{}|{}",
        serde_json::to_string(&cell.generator)?,
        unit.solver,
        serde_json::to_string(parameters)?,
        unit.objective,
        experiment.traces
    );
    if let Some(shared) = shared {
        if let Some(done) = shared.memo.lock().expect("memo lock").get(&key) {
            row.copy_measurement(done);
            return Ok(row);
        }
    }
    let scenario = match generate(&cell.generator, seed) {
        Ok(s) => s,
        Err(GeneratorError::FilterHopeless { .. } | GeneratorError::FilterExhausted { .. }) => {
            // The cell's settings cannot give an instance: a row that says so, not an abort.
            row.status = RowStatus::NoInstance;
            row.unserved = cell.generator.locations;
            return Ok(row);
        }
        // The caller names the unit.
        Err(e) => return Err(e.into()),
    };
    if unit.solver == BOUND {
        let bound = mission_time_lower_bound(&scenario)?;
        row.status = if bound.mission_time.is_some() {
            RowStatus::Bound
        } else {
            RowStatus::NoBound
        };
        row.mission_time = bound.mission_time;
        row.compute_ms = Some(bound.compute_ms);
    } else {
        let solver = experiment.registry.get(&unit.solver)?.build(parameters)?;
        // The solver seed (the instance seed for the first) drives the solver's own draws:
        // they follow the instance, never the list of solvers, the thread count or the shard.
        let mut context = SolveContext::new(unit.objective).with_seed(solver_seed);
        context.interrupt = options.interrupt;
        if experiment.traces {
            context = context.with_progress(&TRACE_RECORDER);
        }
        let (solved, trace) = recording(|| solver.solve(&scenario, &context));
        row.trace = trace;
        match solved {
            // A solve cut short by the interrupt is no measurement: it is neither journaled
            // nor shared, and runs again on resume.
            Ok(_) if interrupted(options) => {
                return Err(RunInterrupted { saved: 0, total: 0 }.into())
            }
            Ok(report) => row.record(&report),
            Err(SolveError::NeedsFullKnowledge { .. }) => {
                row.status = RowStatus::NeedsFullKnowledge;
                row.unserved = scenario.locations.len();
            }
            Err(e) => return Err(e.into()),
        }
    }
    if let Some(shared) = shared {
        shared
            .memo
            .lock()
            .expect("memo lock")
            .insert(key, row.clone());
    }
    Ok(row)
}

/// How to run: threads, shard, resume, progress, interrupt (default: all cores, no shard, a
/// fresh run, no progress report, no interrupt).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub jobs: Option<usize>,
    /// `(index, count)`: run units with `unit % count == index`.
    pub shard: Option<(usize, usize)>,
    pub resume: bool,
    /// Report progress on stderr: a bar on a terminal, otherwise a line every
    /// [`PROGRESS_EVERY`].
    pub progress: bool,
    /// Set to stop the run: no unit starts after it, the running ones stop, and
    /// [`run_units`] fails with [`RunInterrupted`].
    pub interrupt: Option<&'static std::sync::atomic::AtomicBool>,
}

/// How often a run off a terminal (a batch job's log) prints a progress line.
pub const PROGRESS_EVERY: std::time::Duration = std::time::Duration::from_secs(10);

/// Run `units` on a rayon pool with a progress bar (`already` of the total done before), calling
/// `on_row` as each finishes; the rows come back in the order of `units`.
pub fn execute_units(
    experiment: &Experiment,
    cells: &[Cell],
    units: &[&Unit],
    options: &RunOptions,
    already: usize,
    shared: Option<&SharedRuns>,
    on_row: &(dyn Fn(&ResultRow) -> anyhow::Result<()> + Sync),
) -> anyhow::Result<Vec<ResultRow>> {
    let total = units.len() + already;
    let on_terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let progress = if options.progress && on_terminal {
        indicatif::ProgressBar::new(total as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    progress.set_style(
        indicatif::ProgressStyle::with_template("{msg:24} {bar:40} {pos}/{len} units, ETA {eta}")
            .expect("valid template"),
    );
    progress.set_message(experiment.name.clone());
    progress.set_position(already as u64);
    // Off a terminal the bar is hidden; a line now and then says how far the run is.
    let started = std::time::Instant::now();
    let finished = std::sync::atomic::AtomicUsize::new(already);
    let last_line = Mutex::new(started);
    let log_line = || {
        let done = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if !options.progress || on_terminal {
            return;
        }
        let mut last = last_line.lock().expect("progress lock");
        if last.elapsed() >= PROGRESS_EVERY || done == total {
            *last = std::time::Instant::now();
            let seconds = started.elapsed().as_secs_f64();
            let fresh = done - already;
            let left = (total - done) as f64 * seconds / fresh.max(1) as f64;
            eprintln!(
                "{}: {done}/{total} units, {seconds:.0} s, about {left:.0} s left",
                experiment.name
            );
        }
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.unwrap_or(0))
        .build()?;
    // Collecting into a `Result` stops handing out units at the first failure; the rows
    // finished before it are already in the journal.
    let results: anyhow::Result<Vec<ResultRow>> = pool.install(|| {
        use rayon::prelude::*;
        units
            .par_iter()
            .map(|unit| {
                if interrupted(options) {
                    return Err(RunInterrupted { saved: 0, total: 0 }.into());
                }
                let row = run_unit(experiment, &cells[unit.cell], unit, shared, options).map_err(
                    |e| {
                        // An interruption is not the unit's failure: it is not named.
                        if e.is::<RunInterrupted>() {
                            return e;
                        }
                        e.context(format!(
                            "unit {} (cell {}, repetition {}, configuration {}, solver seed {}, objective {})",
                            unit.index,
                            cells[unit.cell].describe(),
                            unit.rep,
                            unit.variant,
                            unit.solver_rep,
                            unit.objective
                        ))
                    },
                )?;
                on_row(&row)?;
                progress.inc(1);
                log_line();
                Ok(row)
            })
            .collect()
    });
    progress.finish_and_clear();
    results
}

/// Run (or resume) an experiment's units into `dir`; returns every row of this shard, by unit.
pub fn run_units(
    experiment: &Experiment,
    dir: &Path,
    options: &RunOptions,
    shared: Option<&SharedRuns>,
) -> anyhow::Result<Vec<ResultRow>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let manifest_path = dir.join("manifest.toml");
    let rows_path = dir.join("rows.jsonl");
    let mut record = RunRecord::of(experiment);
    if manifest_path.exists() {
        let previous = std::fs::read_to_string(&manifest_path)?;
        if previous != experiment.source {
            let stored = same_rows(experiment, &manifest_path, &previous).map_err(|field| {
                crate::error::BadInput(format!(
                    "{} holds results of a different manifest: {field}; choose another --out or remove it",
                    dir.display()
                ))
            })?;
            // The same rows from another text (a comment, an order): the folder keeps its own
            // manifest, and the record it was written with.
            record = RunRecord::of(&stored);
        }
        if !options.resume && rows_path.exists() {
            return crate::error::bad_input(format!(
                "{} already holds results of this manifest; pass --resume to finish them, or remove it",
                dir.display()
            ));
        }
    } else {
        crate::files::write_atomic(&manifest_path, experiment.source.as_bytes())?;
    }
    let run = Provenance::now(options.jobs, options.shard);
    // Resuming, the rows there must come from this very run; the record adds this run only
    // once it is known to add rows (below).
    let resumed = if rows_path.exists() {
        let found = RunRecord::read(dir)?;
        record.check_against(found.as_ref(), dir)?;
        found
    } else {
        let record = record.with_run(run.clone());
        crate::files::write_atomic(&dir.join(RUN_RECORD), record.to_json().as_bytes())?;
        None
    };
    let cells = experiment.cells();
    let all = units(experiment, cells);
    let mine: Vec<&Unit> = all
        .iter()
        .filter(|u| options.shard.is_none_or(|(i, n)| u.index % n == i))
        .collect();
    let journal = read_journal(&rows_path)?;
    check_layout(experiment, journal.before_configurations, &rows_path)?;
    if let Some(whole) = journal.torn_after {
        // This run owns the folder: drop the torn line so its unit runs again.
        let f = std::fs::OpenOptions::new().write(true).open(&rows_path)?;
        f.set_len(whole)?;
    }
    let done: BTreeMap<usize, ResultRow> = journal.rows.into_iter().map(|r| (r.unit, r)).collect();
    let pending: Vec<&Unit> = mine
        .iter()
        .copied()
        .filter(|u| !done.contains_key(&u.index))
        .collect();
    if let (Some(found), false) = (resumed, pending.is_empty()) {
        let record = found.with_run(run);
        crate::files::write_atomic(&dir.join(RUN_RECORD), record.to_json().as_bytes())?;
    }
    let written = std::sync::atomic::AtomicUsize::new(0);
    let writer = Mutex::new(
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&rows_path)
            .with_context(|| format!("opening {}", rows_path.display()))?,
    );
    let results = execute_units(
        experiment,
        cells,
        &pending,
        options,
        mine.len() - pending.len(),
        shared,
        &|row| {
            let mut line = serde_json::to_vec(row)?;
            line.push(b'\n');
            let mut f = writer.lock().expect("writer lock");
            f.write_all(&line)?;
            f.flush()?;
            written.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            Ok(())
        },
    )
    .map_err(|e| {
        if e.is::<RunInterrupted>() {
            let saved = done.len() + written.load(std::sync::atomic::Ordering::Relaxed);
            RunInterrupted {
                saved,
                total: mine.len(),
            }
            .into()
        } else {
            e
        }
    })?;
    let mut rows: BTreeMap<usize, ResultRow> = done;
    for r in results {
        rows.insert(r.unit, r);
    }
    let mine: std::collections::HashSet<usize> = mine.iter().map(|u| u.index).collect();
    Ok(rows
        .into_values()
        .filter(|r| mine.contains(&r.unit))
        .collect())
}

#[cfg(test)]
mod tests;
