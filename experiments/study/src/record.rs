//! The run record: a small `run.json` beside every results folder's rows that says what made
//! them — the manifest (by hash), the repetition override, the seed contract and the tool
//! version. `--resume` and `uavc merge` compare it before they add to or join rows, so rows
//! of different manifests, seed contracts or tool versions are never mixed.
//!
//! It also says where and when the rows were made ([`Provenance`]): one entry per run that
//! added rows (the first, each resume, each shard a merge joins), with its start time, host,
//! CPU model, the commit the tool was built from and the worker threads. These describe the
//! compute times; they are never compared, and no row depends on them.

use crate::error::BadInput;
use crate::manifest::Experiment;
use crate::seeds::fnv1a64;
use serde::{Deserialize, Serialize};
use std::path::Path;

// `BUILD_SOURCES`, written by the build script from its own list.
include!(concat!(env!("OUT_DIR"), "/build_sources.rs"));

/// The file name of the run record in a results folder.
pub const RUN_RECORD: &str = "run.json";

/// What made a folder's rows.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// FNV-1a (64 bits, hex) of the manifest's text as written, without the override line.
    pub manifest_hash: String,
    /// Repetitions given on the command line instead of the manifest's.
    pub repetitions_override: Option<usize>,
    /// The version of [`crate::seeds`]'s derivation the instance seeds follow.
    pub seed_contract: u32,
    /// The `uav-coalitions` version that ran the units.
    pub tool_version: String,
    /// Each run that added rows, in order (records written before provenance existed have
    /// none).
    #[serde(default)]
    pub runs: Vec<Provenance>,
}

/// Where and when one run made its rows. Never compared, so a field a later version adds is
/// read past, not refused.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// When it started: UTC, RFC 3339, to the second.
    pub started: String,
    /// The machine's host name, where the system tells it.
    pub host: Option<String>,
    /// The CPU model, where the system tells it.
    pub cpu: Option<String>,
    /// The HEAD commit of the project's git checkout `uavc` was built from, when it was;
    /// followed by `-modified` when the tracked sources it was built from ([`BUILD_SOURCES`])
    /// differed from that commit. None where git could not tell.
    pub commit: Option<String>,
    /// Worker threads (`--jobs`, else the pool's default: `RAYON_NUM_THREADS` or every core).
    pub jobs: usize,
    /// `I/N` for a shard.
    pub shard: Option<String>,
    /// The `uav-coalitions` version.
    pub tool_version: String,
}

impl Provenance {
    /// This run's: now, here, with `jobs` threads (`None`: the pool's default) and `shard`.
    pub fn now(jobs: Option<usize>, shard: Option<(usize, usize)>) -> Provenance {
        use sysinfo::{CpuRefreshKind, RefreshKind, System};
        let system =
            System::new_with_specifics(RefreshKind::nothing().with_cpu(CpuRefreshKind::nothing()));
        let cpu = system
            .cpus()
            .first()
            .map(|c| c.brand().trim().to_string())
            .filter(|b| !b.is_empty());
        Provenance {
            started: chrono::DateTime::<chrono::Utc>::from(std::time::SystemTime::now())
                .to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            host: System::host_name(),
            cpu,
            commit: option_env!("UAVC_COMMIT").map(str::to_string),
            jobs: jobs.unwrap_or_else(rayon::current_num_threads),
            shard: shard.map(|(i, n)| format!("{i}/{n}")),
            tool_version: uav_coalitions::VERSION.to_string(),
        }
    }
}

impl RunRecord {
    /// The record a run of `experiment` with this build writes.
    pub fn of(experiment: &Experiment) -> RunRecord {
        RunRecord {
            manifest_hash: format!("{:016x}", fnv1a64(experiment.manifest_text().as_bytes())),
            repetitions_override: experiment.repetitions_override,
            seed_contract: experiment.seed_contract(),
            tool_version: uav_coalitions::VERSION.to_string(),
            runs: Vec::new(),
        }
    }

    /// This record with `run` added to its runs.
    pub fn with_run(mut self, run: Provenance) -> RunRecord {
        self.runs.push(run);
        self
    }

    /// The record in `dir`, if there is one; a malformed one is bad input.
    pub fn read(dir: &Path) -> Result<Option<RunRecord>, BadInput> {
        let path = dir.join(RUN_RECORD);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(BadInput(format!("cannot read {}: {e}", path.display()))),
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| BadInput(format!("{}: not a run record: {e}", path.display())))
    }

    /// Write this record into `dir` (for the kinds without rows to resume).
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        crate::files::write_atomic(&dir.join(RUN_RECORD), self.to_json().as_bytes())
    }

    pub fn to_json(&self) -> String {
        // Strings, numbers and an option: serialisation cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The refusal of a folder that has rows but no record.
    pub fn missing(dir: &Path) -> BadInput {
        BadInput(format!(
            "{} has rows but no {RUN_RECORD} (written by an older uavc): its seeds and manifest cannot be checked; start a fresh run in another folder",
            dir.display()
        ))
    }

    /// Refuse to add `self`'s rows to a folder whose record is `found`; the message names the
    /// first field that differs and what to do.
    pub fn check_against(&self, found: Option<&RunRecord>, dir: &Path) -> Result<(), BadInput> {
        let Some(found) = found else {
            return Err(RunRecord::missing(dir));
        };
        let dir = dir.display();
        let differs = |field: &str, theirs: String, ours: String| {
            Err(BadInput(format!(
                "{dir}/{RUN_RECORD}: {field} is {theirs}, this run's is {ours}; rows of different runs are never mixed (use another --out)"
            )))
        };
        if found.manifest_hash != self.manifest_hash {
            return differs(
                "manifest_hash",
                found.manifest_hash.clone(),
                format!("{} (a different manifest)", self.manifest_hash),
            );
        }
        if found.repetitions_override != self.repetitions_override {
            let show = |r: Option<usize>| r.map_or("none".to_string(), |r| r.to_string());
            return differs(
                "repetitions_override",
                show(found.repetitions_override),
                show(self.repetitions_override),
            );
        }
        if found.seed_contract != self.seed_contract {
            return differs(
                "seed_contract",
                found.seed_contract.to_string(),
                self.seed_contract.to_string(),
            );
        }
        if found.tool_version != self.tool_version {
            return differs(
                "tool_version",
                found.tool_version.clone(),
                self.tool_version.clone(),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::parse;
    use crate::Registry;
    use std::sync::Arc;

    fn experiment() -> Experiment {
        let text = "name = \"r\"\nrepetitions = 2\nsolvers = [\"ptcfa\"]\n[sweep]\nuavs = [3]\n";
        parse("r.toml", text, &Arc::new(Registry::builtin())).unwrap()
    }

    #[test]
    fn a_record_accepts_itself_and_names_what_differs() {
        let dir = Path::new("out");
        let ours = RunRecord::of(&experiment());
        assert!(ours.check_against(Some(&ours), dir).is_ok());
        let back: RunRecord = serde_json::from_str(&ours.to_json()).unwrap();
        assert_eq!(back, ours);
        let mut overridden = experiment();
        overridden.override_repetitions(5).unwrap();
        let theirs = RunRecord::of(&overridden);
        // The override changes the source text but not the manifest's hash.
        assert_eq!(theirs.manifest_hash, ours.manifest_hash);
        let e = ours.check_against(Some(&theirs), dir).unwrap_err().0;
        assert!(
            e.contains("repetitions_override is 5") && e.contains("none"),
            "{e}"
        );
        let older = RunRecord {
            seed_contract: 0,
            ..ours.clone()
        };
        let e = ours.check_against(Some(&older), dir).unwrap_err().0;
        assert!(e.contains("seed_contract is 0"), "{e}");
        let e = ours.check_against(None, dir).unwrap_err().0;
        assert!(e.contains("no run.json"), "{e}");
    }

    #[test]
    fn provenance_is_recorded_and_never_compared() {
        let dir = Path::new("out");
        let ours = RunRecord::of(&experiment());
        let run = Provenance::now(Some(3), Some((1, 4)));
        assert_eq!((run.jobs, run.shard.as_deref()), (3, Some("1/4")));
        // 2026-12-16T19:23:18Z: a date, a time and the zone, to the second.
        assert_eq!(run.started.len(), 20, "{}", run.started);
        assert!(run.started.ends_with('Z') && run.started.as_bytes()[10] == b'T');
        assert!(Provenance::now(None, None).jobs >= 1);
        let recorded = ours.clone().with_run(run);
        assert!(ours.check_against(Some(&recorded), dir).is_ok());
        let back: RunRecord = serde_json::from_str(&recorded.to_json()).unwrap();
        assert_eq!(back, recorded);
        // A record written before provenance existed reads with no runs.
        let older = "{\"manifest_hash\": \"00\", \"repetitions_override\": null, \
                     \"seed_contract\": 1, \"tool_version\": \"0.1.0\"}";
        let older: RunRecord = serde_json::from_str(older).unwrap();
        assert!(older.runs.is_empty());
    }

    #[test]
    fn overriding_twice_keeps_one_override_line() {
        let mut e = experiment();
        let text = e.manifest_text().to_string();
        e.override_repetitions(5).unwrap();
        e.override_repetitions(7).unwrap();
        assert_eq!(e.manifest_text(), text);
        assert_eq!(e.source.matches("overridden").count(), 1);
        assert_eq!(e.repetitions, 7);
    }
}
