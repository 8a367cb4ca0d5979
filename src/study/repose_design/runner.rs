//! The concurrent, resumable execution of a calibration's tasks: independent simulations on
//! `jobs` threads, each finished one written atomically to the results folder, each one found
//! there read back instead of recomputed.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use super::results_folder::{check_run_inputs, read_finished, record_path};
use super::run_list::DesignRun;
use super::run_record::{RunRecord, record_csv, run_one};
use crate::engine::io::write_atomically;
use crate::study::experiments::repose::ReposePreset;
use crate::{Result, SandfishError};

/// Where [`run_design`] keeps its results, and how it shows progress.
#[derive(Debug, Clone, Default)]
pub struct RunnerOptions {
    /// Folder for `runs/<id>_seed<seed>.csv` (None: keep nothing, compute everything).
    pub out_dir: Option<PathBuf>,
    /// Worker threads (≥ 1).
    pub jobs: usize,
    /// Counts of finished and of all runs, kept up to date for a progress display (None: no
    /// counting).
    pub progress: Option<Arc<RunCounts>>,
}

/// How many runs a table has and how many of them have finished (read back or computed), added
/// up over every [`run_design`] call that shares it; the workers update it as runs finish.
#[derive(Debug, Default)]
pub struct RunCounts {
    pub finished: AtomicUsize,
    pub total: AtomicUsize,
}

impl RunCounts {
    /// (finished, total) now.
    pub fn get(&self) -> (usize, usize) {
        (
            self.finished.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
}

/// Runs every (run, seed) task on `options.jobs` threads; returns the records in task order.
/// Finished tasks found in `out_dir` are read back, not recomputed, and a task that repeats an
/// earlier one's factors and seed is simulated once ([`split_repeats`]).
pub fn run_design(
    tasks: &[(DesignRun, u64)],
    preset: &ReposePreset,
    options: &RunnerOptions,
) -> Result<Vec<RunRecord>> {
    if options.jobs == 0 {
        return Err(SandfishError::invalid("calibrate.jobs", 0, ">= 1"));
    }
    if let Some(dir) = &options.out_dir {
        let runs = dir.join("runs");
        std::fs::create_dir_all(&runs).map_err(|e| SandfishError::io(&runs, e))?;
        check_run_inputs(&runs, tasks, preset)?;
    }
    let mut results: Vec<Option<Result<RunRecord>>> = vec![None; tasks.len()];
    let mut pending = Vec::new();
    for (i, (run, seed)) in tasks.iter().enumerate() {
        let done = options
            .out_dir
            .as_ref()
            .map(|d| record_path(d, &run.id, *seed))
            .filter(|p| p.exists());
        match done {
            Some(path) => results[i] = Some(read_finished(&path, run, *seed, preset)),
            None => pending.push(i),
        }
    }
    if let Some(counts) = &options.progress {
        counts.total.fetch_add(tasks.len(), Ordering::Relaxed);
        counts
            .finished
            .fetch_add(tasks.len() - pending.len(), Ordering::Relaxed);
    }
    let (originals, copies) = split_repeats(tasks, &pending);
    let mut results = run_pending(tasks, preset, options, &originals, results)?;
    for (copy, original) in copies {
        let (run, seed) = &tasks[copy];
        let outcome = results[original].clone().map(|r| {
            r.and_then(|record| {
                let record = RunRecord {
                    id: run.id.clone(),
                    ..record
                };
                write_record(options, run, *seed, &record)?;
                Ok(record)
            })
        });
        results[copy] = outcome;
        if let Some(counts) = &options.progress {
            counts.finished.fetch_add(1, Ordering::Relaxed);
        }
    }
    results
        .into_iter()
        .zip(tasks)
        .map(|(r, (run, seed))| {
            r.unwrap_or_else(|| {
                Err(SandfishError::Simulation {
                    message: format!("run {} seed {seed} was not executed", run.id),
                })
            })
        })
        .collect()
}

/// The pending tasks to simulate, and the (copy, original) pairs of pending tasks whose factors
/// and seed equal an earlier pending task's (Table 8's repeated centre point at shared
/// packings): a run is deterministic, so a copy's record is its original's under its own id.
fn split_repeats(
    tasks: &[(DesignRun, u64)],
    pending: &[usize],
) -> (Vec<usize>, Vec<(usize, usize)>) {
    let mut originals: Vec<usize> = Vec::new();
    let mut copies = Vec::new();
    for &i in pending {
        let (run, seed) = &tasks[i];
        let same = |&&j: &&usize| tasks[j].1 == *seed && tasks[j].0.factors == run.factors;
        match originals.iter().find(same) {
            Some(&j) => copies.push((i, j)),
            None => originals.push(i),
        }
    }
    (originals, copies)
}

/// Write `record` to the results folder, if there is one.
fn write_record(
    options: &RunnerOptions,
    run: &DesignRun,
    seed: u64,
    record: &RunRecord,
) -> Result<()> {
    match &options.out_dir {
        Some(dir) => write_atomically(
            &record_path(dir, &run.id, seed),
            record_csv(record)?.as_bytes(),
        ),
        None => Ok(()),
    }
}

/// Runs the tasks at the indices `pending` on `options.jobs` threads, each taking the next
/// pending task when it is free, and fills their slots of `results`; a finished record is
/// written to the results folder.
fn run_pending(
    tasks: &[(DesignRun, u64)],
    preset: &ReposePreset,
    options: &RunnerOptions,
    pending: &[usize],
    results: Vec<Option<Result<RunRecord>>>,
) -> Result<Vec<Option<Result<RunRecord>>>> {
    let results = Mutex::new(results);
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.min(pending.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&i) = pending.get(k) else { break };
                    let (run, seed) = &tasks[i];
                    let outcome = run_one(run, preset, *seed).and_then(|record| {
                        write_record(options, run, *seed, &record)?;
                        Ok(record)
                    });
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(outcome);
                    }
                    if let Some(counts) = &options.progress {
                        counts.finished.fetch_add(1, Ordering::Relaxed);
                    }
                }
            });
        }
    });
    results.into_inner().map_err(|_| SandfishError::Simulation {
        message: "a worker thread panicked".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::repose_design::run_list::paper_design;

    #[test]
    fn a_record_read_back_must_be_the_tasks_own() {
        // A record renamed by hand (e.g. an old verify_seed1.csv under a new name) still says
        // which run and seed it is; it is refused, not silently dropped from the summary.
        let dir = std::env::temp_dir().join(format!("sandfish_record_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let preset = ReposePreset::quick();
        let run = paper_design().unwrap().remove(0);
        let record = RunRecord {
            id: "verify".into(),
            seed: 1,
            scale: preset.name.clone(),
            angle_deg: 30.0,
            angle_se_deg: 0.1,
            sector_sd_deg: 0.2,
            left_deg: 30.0,
            right_deg: 30.0,
            pile_height_m: 0.02,
            at_rest: true,
            particles: 680,
            time_step_s: 5e-6,
            steps: 1,
            wall_s: 1.0,
            us_per_particle_step: 0.1,
            note: String::new(),
        };
        std::fs::create_dir_all(dir.join("runs")).unwrap();
        let path = record_path(&dir, &run.id, 1);
        std::fs::write(&path, record_csv(&record).unwrap()).unwrap();
        let options = RunnerOptions {
            out_dir: Some(dir.clone()),
            jobs: 1,
            progress: None,
        };
        let err = run_design(&[(run.clone(), 1)], &preset, &options).unwrap_err();
        assert!(err.to_string().contains("found run verify seed 1"), "{err}");
        // The same record under its own id is read back as it is.
        let own = RunRecord {
            id: run.id.clone(),
            ..record
        };
        std::fs::write(&path, record_csv(&own).unwrap()).unwrap();
        let counts = Arc::new(RunCounts::default());
        let options = RunnerOptions {
            progress: Some(Arc::clone(&counts)),
            ..options
        };
        let back = run_design(&[(run, 1)], &preset, &options).unwrap();
        assert_eq!(back, vec![own]);
        // A run read back counts as finished for the progress display.
        assert_eq!(counts.get(), (1, 1));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
