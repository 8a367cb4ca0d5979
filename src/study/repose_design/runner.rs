//! The concurrent, resumable execution of a calibration's tasks: independent simulations on
//! `jobs` threads, each finished one written atomically to the results folder, each one found
//! there read back instead of recomputed.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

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
    /// Show an indicatif progress bar with ETA on stderr.
    pub progress: bool,
}

/// Runs every (run, seed) task on `options.jobs` threads; returns the records in task order.
/// Finished tasks found in `out_dir` are read back, not recomputed.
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
    let bar = progress_bar(options.progress, tasks.len(), pending.len(), preset);
    let results = run_pending(tasks, preset, options, &pending, results, &bar)?;
    bar.finish_and_clear();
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

/// An indicatif bar with ETA over `tasks` runs, `pending` of them still to run (hidden unless
/// `shown`).
fn progress_bar(
    shown: bool,
    tasks: usize,
    pending: usize,
    preset: &ReposePreset,
) -> indicatif::ProgressBar {
    if !shown {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(tasks as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(format!("repose {} scale", preset.name));
    bar.set_position((tasks - pending) as u64);
    bar.reset_eta();
    bar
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
    bar: &indicatif::ProgressBar,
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
                        if let Some(dir) = &options.out_dir {
                            write_atomically(
                                &record_path(dir, &run.id, *seed),
                                record_csv(&record)?.as_bytes(),
                            )?;
                        }
                        Ok(record)
                    });
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(outcome);
                    }
                    bar.inc(1);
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
            progress: false,
        };
        let err = run_design(&[(run.clone(), 1)], &preset, &options).unwrap_err();
        assert!(err.to_string().contains("found run verify seed 1"), "{err}");
        // The same record under its own id is read back as it is.
        let own = RunRecord {
            id: run.id.clone(),
            ..record
        };
        std::fs::write(&path, record_csv(&own).unwrap()).unwrap();
        let back = run_design(&[(run, 1)], &preset, &options).unwrap();
        assert_eq!(back, vec![own]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
