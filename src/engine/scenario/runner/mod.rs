//! Runs a scenario: steps the world, applies the outflow boundary and the runtime guards, writes
//! the force series, VTK snapshots and checkpoints, and stops cleanly on an interrupt.
//! Guide: `docs/running-long-simulations.md`; tests: `tests/checkpoint.rs`.
//!
//! Files in the output folder:
//! - `series.csv`: one row per series interval. While running, rows stream into
//!   `series.csv.tmp`; at each checkpoint and at the end a complete copy replaces `series.csv`
//!   atomically, so `series.csv` always ends on a whole row.
//! - `particles_NNNNNN.vtk` and `walls_NNNNNN.vtk` (or `.vtu` with `vtk_format = "binary"`):
//!   snapshots, each written atomically, indexed with their times by `particles.vtk.series`
//!   and `walls.vtk.series` (or `particles.pvd`, `walls.pvd`); see `outputs`.
//! - `pile.csv`: the particles at the end (`x,y,z,radius`, what `sandfish repose-angle` reads).
//! - `checkpoint.bin`: the latest checkpoint (`record::checkpoint`), written atomically.
//! - `summary.md`: what ran and why it stopped, written atomically at the end.

mod outputs;
mod series;

use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use super::{OutputSteps, Scenario};
use crate::engine::io::prepare_output_folder;
use crate::engine::record::checkpoint::{RunProgress, read_checkpoint, write_checkpoint};
use crate::engine::world::World;
use crate::{Result, SandfishError};
pub use outputs::PILE_FILE;
use outputs::{Snapshots, write_pile, write_summary};
use series::Series;

/// Name of the checkpoint file in the output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";
/// Name of the force-series file in the output folder.
pub const SERIES_FILE: &str = "series.csv";

/// Extensions of the files a run writes (series, snapshots and their ParaView index, pile files,
/// checkpoint, summary, temporary files): what `--force` clears from an output folder.
pub const RUN_OUTPUT_EXTENSIONS: [&str; 9] = [
    "csv", "vtk", "vtp", "vtu", "pvd", "series", "bin", "md", "tmp",
];

/// Readies `out` for a run before any work: the folder exists (created if missing), is a folder
/// and can be written ([`prepare_output_folder`]). Unless resuming, it must be empty: a folder
/// that holds files is refused, or with `force` the files of an earlier run (extensions
/// [`RUN_OUTPUT_EXTENSIONS`]) are removed first, so no stale snapshot of a longer earlier run
/// stays beside the new series. `flag` names the option the folder came from.
pub fn prepare_run_folder(flag: &str, out: &Path, resume: bool, force: bool) -> Result<()> {
    prepare_output_folder(flag, out)?;
    if resume {
        return Ok(());
    }
    let entries: Vec<PathBuf> = std::fs::read_dir(out)
        .map_err(|e| SandfishError::io(out, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    if !force {
        return Err(SandfishError::invalid(
            flag,
            format!(
                "{} (holds {} entries, e.g. {})",
                out.display(),
                entries.len(),
                entries[0].display()
            ),
            "an empty or new folder; continue the earlier run with --resume, clear its files with \
             --force, or choose another folder",
        ));
    }
    for path in entries.iter().filter(|p| p.is_file() && is_run_output(p)) {
        std::fs::remove_file(path).map_err(|e| SandfishError::io(path, e))?;
    }
    Ok(())
}

/// Whether `path` has the extension of a file a run writes.
fn is_run_output(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| RUN_OUTPUT_EXTENSIONS.contains(&e))
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Step the world reached.
    pub final_step: u64,
    /// Simulated time reached (s).
    pub time_s: f64,
    /// Steps taken by this invocation (after resuming, only the new ones).
    pub steps_taken: u64,
    /// Stable ids of particles removed by the outflow boundary over the whole run.
    pub removed_by_outflow: Vec<u32>,
    /// Whether the run stopped early on an interrupt (a checkpoint was written).
    pub interrupted: bool,
}

/// Where and how to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder (created if missing).
    pub out_dir: PathBuf,
    /// Continue from `out_dir/checkpoint.bin` instead of starting at step 0.
    pub resume: bool,
    /// Stop after this step even if the scenario runs longer (tests, staged runs); a checkpoint
    /// is written there.
    pub stop_at_step: Option<u64>,
}

/// Runs `scenario` into `options.out_dir`, checking `interrupt` after every step (Ctrl-C sets it):
/// when set, a checkpoint is written and the run returns with `interrupted = true`.
///
/// A guard failure (overlap, non-finite state, particle outside the domain) returns the
/// diagnostic as an `Err` after publishing the series up to the failing step and writing
/// `summary.md`; the last checkpoint is left as it was (it holds a good state).
pub fn run_scenario(
    scenario: &Scenario,
    options: &RunOptions,
    interrupt: &AtomicBool,
) -> Result<RunOutcome> {
    run_scenario_reporting(scenario, options, interrupt, &mut |_, _| {})
}

/// [`run_scenario`], calling `progress(step, last)` after every step (`last`: the step the run
/// stops at).
pub fn run_scenario_reporting(
    scenario: &Scenario,
    options: &RunOptions,
    interrupt: &AtomicBool,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<RunOutcome> {
    let mut run = Run::start(scenario, options)?;
    let last = options
        .stop_at_step
        .map_or(scenario.steps(), |s| s.min(scenario.steps()));
    let outcome = match run.step_until(last, interrupt, progress) {
        Ok(failure) => run.finish(failure),
        Err(e) => {
            drop(run);
            Err(e)
        }
    };
    if outcome.is_err() {
        // An output that could not be written ends the run; the published `series.csv` (up to
        // the last checkpoint) stays, its streaming copy goes.
        let _ = std::fs::remove_file(options.out_dir.join(format!("{SERIES_FILE}.tmp")));
    }
    outcome
}

/// A run in progress: the world, what has been written so far and where.
struct Run<'a> {
    scenario: &'a Scenario,
    out: &'a Path,
    checkpoint_path: PathBuf,
    world: World,
    progress: RunProgress,
    series: Option<Series>,
    snapshots: Snapshots,
    cadence: OutputSteps,
    first_step: u64,
    interrupted: bool,
}

impl<'a> Run<'a> {
    /// The world at step 0, or at the checkpoint in the output folder when resuming, with the
    /// series file opened to continue from it.
    fn start(scenario: &'a Scenario, options: &'a RunOptions) -> Result<Run<'a>> {
        let out = &options.out_dir;
        std::fs::create_dir_all(out).map_err(|e| SandfishError::io(out, e))?;
        let checkpoint_path = out.join(CHECKPOINT_FILE);
        let (world, progress) = if options.resume {
            let c = read_checkpoint(&checkpoint_path, scenario.hash())?;
            (c.world, c.progress)
        } else {
            (scenario.build_world()?, RunProgress::default())
        };
        let cadence = scenario.output_steps();
        let series = match cadence.series {
            Some(_) => Some(Series::open(
                out,
                &world,
                options.resume.then_some(progress.series_bytes),
            )?),
            None => None,
        };
        let snapshots = Snapshots::open(
            out,
            scenario,
            !world.walls().is_empty(),
            progress.vtk_written,
        );
        Ok(Run {
            scenario,
            out,
            snapshots,
            checkpoint_path,
            first_step: world.step_count(),
            world,
            progress,
            series,
            cadence,
            interrupted: false,
        })
    }

    /// Steps until step `last` or an interrupt, applying the outflow boundary, the domain guard
    /// and the outputs after each step. A guard failure ends the stepping and is returned as
    /// `Ok(Some(failure))`; an output that cannot be written is an `Err`.
    fn step_until(
        &mut self,
        last: u64,
        interrupt: &AtomicBool,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Option<SandfishError>> {
        let (lo, hi) = self.scenario.domain();
        let z_min = self.scenario.outflow_z_min_m();
        while self.world.step_count() < last {
            if let Err(e) = self.world.step() {
                return Ok(Some(e));
            }
            if let Some(z) = z_min {
                let removed = self.world.remove_particles(|p, s| p.position[s].z < z);
                self.progress.removed_by_outflow.extend(removed);
            }
            if let Err(e) = check_domain(&self.world, &lo, &hi) {
                return Ok(Some(e));
            }
            let step = self.world.step_count();
            self.write_outputs(step)?;
            progress(step, last);
            if interrupt.load(Ordering::Relaxed) {
                self.interrupted = true;
                break;
            }
            if every(self.cadence.checkpoint, step) && step < last {
                self.checkpoint()?;
            }
        }
        Ok(None)
    }

    /// The series row and VTK snapshot due at `step`.
    fn write_outputs(&mut self, step: u64) -> Result<()> {
        if let Some(s) = self
            .series
            .as_mut()
            .filter(|_| every(self.cadence.series, step))
        {
            s.row(&self.world, self.progress.removed_by_outflow.len())?;
        }
        if every(self.cadence.vtk, step) {
            self.snapshots.write(&self.world)?;
            self.progress.vtk_written += 1;
        }
        Ok(())
    }

    /// Publishes the series and writes the checkpoint of the current state.
    fn checkpoint(&mut self) -> Result<()> {
        if let Some(s) = self.series.as_mut() {
            s.publish()?;
            self.progress.series_bytes = s.bytes;
        }
        write_checkpoint(
            &self.checkpoint_path,
            self.scenario.hash(),
            &self.world,
            &self.progress,
        )
    }

    /// Closes the series and writes `summary.md`; without a guard `failure`, first the final
    /// checkpoint.
    fn finish(mut self, failure: Option<SandfishError>) -> Result<RunOutcome> {
        let outcome = RunOutcome {
            final_step: self.world.step_count(),
            time_s: self.world.time(),
            steps_taken: self.world.step_count() - self.first_step,
            removed_by_outflow: self.progress.removed_by_outflow.clone(),
            interrupted: self.interrupted,
        };
        if let Some(e) = failure {
            if let Some(s) = self.series.take() {
                s.finish()?;
            }
            write_summary(self.out, self.scenario, &outcome, &format!("guard: {e}"))?;
            return Err(e);
        }
        self.checkpoint()?;
        if let Some(s) = self.series.take() {
            s.finish()?;
        }
        write_pile(self.out, &self.world)?;
        let stop = if self.interrupted {
            "interrupted; resume with `sandfish run --resume`".to_string()
        } else if self.world.step_count() < self.scenario.steps() {
            format!("stopped at step {} on request", self.world.step_count())
        } else {
            "run complete".to_string()
        };
        write_summary(self.out, self.scenario, &outcome, &stop)?;
        Ok(outcome)
    }
}

impl Scenario {
    /// Builds the world and takes its first step, with the outflow boundary and the domain guard
    /// of a run, on a world that is then dropped: what would stop a run at step 1 (a particle
    /// inside a wall, an overlap above the guard, a particle leaving the domain) is refused
    /// when the scenario is validated, so `sandfish check` reports it.
    pub(super) fn check_first_step(&self) -> Result<()> {
        let mut world = self.build_world()?;
        let at_first_step = |e: SandfishError| SandfishError::Simulation {
            message: format!(
                "a run of this scenario would stop at its first step: {}",
                e.to_string().trim_start_matches("simulation stopped: ")
            ),
        };
        world.step().map_err(at_first_step)?;
        if let Some(z) = self.outflow_z_min_m() {
            world.remove_particles(|p, s| p.position[s].z < z);
        }
        let (lo, hi) = self.domain();
        check_domain(&world, &lo, &hi).map_err(at_first_step)
    }
}

/// Whether an output with cadence `n` (steps) is due at `step`.
fn every(n: Option<u64>, step: u64) -> bool {
    n.is_some_and(|n| step.is_multiple_of(n))
}

/// Stops the run if a particle is outside the domain box (after the outflow boundary).
fn check_domain(world: &World, lo: &Vector3<f64>, hi: &Vector3<f64>) -> Result<()> {
    let p = world.particles();
    for s in 0..p.len() {
        let x = &p.position[s];
        if (0..3).any(|k| !(x[k] >= lo[k] && x[k] <= hi[k])) {
            return Err(SandfishError::Simulation {
                message: format!(
                    "particle {} left the domain at step {} (t = {} s): position {:?}, velocity {:?}, \
                     domain {:?}..{:?} (enlarge [world] domain, add walls, or set [outflow] z_min_m)",
                    p.id[s],
                    world.step_count(),
                    world.time(),
                    x.as_slice(),
                    p.velocity[s].as_slice(),
                    lo.as_slice(),
                    hi.as_slice()
                ),
            });
        }
    }
    Ok(())
}
