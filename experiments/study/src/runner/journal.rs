//! Results folders read back: the `rows.jsonl` journal (a torn last line left out), the layout
//! of rows written before configurations existed, a stored manifest compared with the one run,
//! and the read-only merge of shard folders.

use super::{units, ResultRow};
use crate::manifest::Experiment;
use crate::record::{Provenance, RunRecord};
use anyhow::Context;
use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// Read the rows of a results folder, never writing to it: a torn last line (a run killed
/// mid-write, or a shard still writing) is left out, so its unit counts as not done.
pub fn read_rows(dir: &Path) -> anyhow::Result<Vec<ResultRow>> {
    Ok(read_journal(&dir.join("rows.jsonl"))?.rows)
}

/// The rows of a journal file and, when its last line is torn, where the whole lines end.
pub(super) struct Journal {
    pub(super) rows: Vec<ResultRow>,
    pub(super) torn_after: Option<u64>,
    /// Some row has no configuration: it was written before configurations existed.
    pub(super) before_configurations: bool,
}

/// Rows written before configurations existed cannot be read as an experiment that sweeps a
/// solver parameter: that sweep made cells then, configurations now, and the units differ.
pub fn check_layout(experiment: &Experiment, older: bool, path: &Path) -> anyhow::Result<()> {
    if older && experiment.sweeps_solver_parameters() {
        return crate::error::bad_input(format!(
            "{}: written before solver configurations existed, when a swept solver parameter made cells; its units are not this manifest's: run it again into a new folder",
            path.display()
        ));
    }
    Ok(())
}

pub(super) fn read_journal(path: &Path) -> anyhow::Result<Journal> {
    let mut journal = Journal {
        rows: Vec::new(),
        torn_after: None,
        before_configurations: false,
    };
    if !path.exists() {
        return Ok(journal);
    }
    let file = std::fs::File::open(path).with_context(|| format!("reading {}", path.display()))?;
    let mut good_bytes = 0u64;
    let mut lines = std::io::BufReader::new(file).split(b'\n').peekable();
    let mut number = 0;
    while let Some(line) = lines.next() {
        let line = line?;
        number += 1;
        let is_last = lines.peek().is_none();
        match serde_json::from_slice::<ResultRow>(&line) {
            Ok(row)
                if row
                    .parameters
                    .values()
                    .any(|v| !(v.is_number() || v.is_boolean() || v.is_null())) =>
            {
                let (name, value) = row
                    .parameters
                    .iter()
                    .find(|(_, v)| !(v.is_number() || v.is_boolean() || v.is_null()))
                    .expect("found above");
                return crate::error::bad_input(format!(
                    "{}: line {number}, field '{name}': {value} is not a parameter value (a number, true or false)",
                    path.display()
                ));
            }
            Ok(mut row) => {
                good_bytes += line.len() as u64 + 1;
                if row.variant.is_empty() {
                    journal.before_configurations = true;
                    row.variant = row.solver.clone();
                }
                row.solver_seed.get_or_insert(row.seed);
                journal.rows.push(row);
            }
            // A run killed mid-write leaves a torn last line, one that is not whole JSON:
            // resume drops it. A whole line that is no row (an unknown status, say) is damage.
            Err(_) if is_last && serde_json::from_slice::<serde_json::Value>(&line).is_err() => {
                journal.torn_after = Some(good_bytes)
            }
            // A whole line with a value no row may have: the field is named (serde's
            // position within the line is left out: the line number says where).
            Err(e) if e.classify() == serde_json::error::Category::Data => {
                let mut reader = serde_json::Deserializer::from_slice(&line);
                let (field, message) =
                    match serde_path_to_error::deserialize::<_, ResultRow>(&mut reader) {
                        Err(e) => (e.path().to_string(), e.into_inner().to_string()),
                        Ok(_) => (String::from("?"), e.to_string()),
                    };
                let message = message
                    .rsplit_once(" at line ")
                    .map_or(&*message, |(m, _)| m);
                return crate::error::bad_input(format!(
                    "{}: line {number}, field '{field}': {message}",
                    path.display()
                ));
            }
            Err(e) => {
                return crate::error::bad_input(format!(
                    "{}: line {number}: a damaged row: {e}",
                    path.display()
                ))
            }
        }
    }
    Ok(journal)
}

/// The experiment of a folder's stored manifest `text` when it makes the same rows as
/// `experiment`; otherwise the first field that differs (or why the text does not parse).
pub(super) fn same_rows(
    experiment: &Experiment,
    path: &Path,
    text: &str,
) -> Result<Experiment, String> {
    let stored =
        crate::manifest::parse_stored(&path.display().to_string(), text, &experiment.registry)
            .map_err(|e| format!("its stored manifest no longer parses ({e})"))?;
    match experiment.first_difference(&stored) {
        Some(field) => Err(field),
        None => Ok(stored),
    }
}

/// The rows of several shard folders, checked to be of one manifest and one run record and to
/// cover every unit; returns them with that record. Reads only: a shard still running is left
/// as it is (its torn last line, if any, is not counted).
pub fn merge_rows(
    experiment: &Experiment,
    dirs: &[PathBuf],
) -> anyhow::Result<(Vec<ResultRow>, RunRecord)> {
    let mut rows: BTreeMap<usize, ResultRow> = BTreeMap::new();
    let mut first_record: Option<RunRecord> = None;
    // Every shard's runs: the merged record says where all its rows were made.
    let mut runs: Vec<Provenance> = Vec::new();
    for dir in dirs {
        let text = std::fs::read_to_string(dir.join("manifest.toml")).or_else(|e| {
            crate::error::bad_input(format!(
                "{}: no manifest.toml ({e}); not a results folder",
                dir.display()
            ))
        })?;
        let path = dir.join("manifest.toml");
        let stored = if text == experiment.source {
            None
        } else {
            Some(same_rows(experiment, &path, &text).map_err(|field| {
                crate::error::BadInput(format!(
                    "{} holds results of a different manifest: {field}",
                    dir.display()
                ))
            })?)
        };
        let found = RunRecord::read(dir)?;
        runs.extend(found.iter().flat_map(|f| f.runs.iter().cloned()));
        match &first_record {
            None => {
                let Some(found) = found else {
                    return Err(RunRecord::missing(dir).into());
                };
                // The shards' own record (their build), checked against the manifest read.
                let expected = RunRecord {
                    tool_version: found.tool_version.clone(),
                    ..RunRecord::of(stored.as_ref().unwrap_or(experiment))
                };
                expected.check_against(Some(&found), dir)?;
                first_record = Some(found);
            }
            Some(first) => first.check_against(found.as_ref(), dir)?,
        }
        let path = dir.join("rows.jsonl");
        let journal = read_journal(&path)?;
        check_layout(experiment, journal.before_configurations, &path)?;
        for r in journal.rows {
            rows.insert(r.unit, r);
        }
    }
    let expected = units(experiment, experiment.cells()).len();
    if rows.len() != expected {
        return crate::error::bad_input(format!(
            "the folders hold {} of the manifest's {expected} units; run the missing shards (or --resume them) first",
            rows.len()
        ));
    }
    let mut record = first_record.ok_or_else(|| anyhow::anyhow!("no folder to merge"))?;
    record.runs = runs;
    Ok((rows.into_values().collect(), record))
}
