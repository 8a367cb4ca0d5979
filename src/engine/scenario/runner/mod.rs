//! Runs a scenario: steps the world, applies the outflow boundary and the runtime guards, writes
//! the force series, VTK snapshots and checkpoints, and stops cleanly on an interrupt.
//! Guide: `docs/running-long-simulations.md`; tests: `tests/checkpoint.rs`.
//!
//! Files in the output folder:
//! - `series.csv`: one row per series interval. While running, rows stream into
//!   `series.csv.tmp`; at each checkpoint and at the end a complete copy replaces `series.csv`
//!   atomically, so `series.csv` always ends on a whole row.
//! - `particles_NNNNNN.vtk`: snapshots, each written atomically.
//! - `checkpoint.bin`: the latest checkpoint (`record::checkpoint`), written atomically.
//! - `summary.md`: what ran and why it stopped, written atomically at the end.

mod outputs;
mod series;

use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use super::{OutputSteps, Scenario};
use crate::engine::record::checkpoint::{RunProgress, read_checkpoint, write_checkpoint};
use crate::engine::world::World;
use crate::{Result, SandfishError};
use outputs::{write_snapshot, write_summary};
use series::Series;

/// Name of the checkpoint file in the output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";
/// Name of the force-series file in the output folder.
pub const SERIES_FILE: &str = "series.csv";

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
    let failure = run.step_until(last, interrupt, progress)?;
    run.finish(failure)
}

/// A run in progress: the world, what has been written so far and where.
struct Run<'a> {
    scenario: &'a Scenario,
    out: &'a Path,
    checkpoint_path: PathBuf,
    world: World,
    progress: RunProgress,
    series: Option<Series>,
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
        Ok(Run {
            scenario,
            out,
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
            write_snapshot(self.out, &self.world, self.progress.vtk_written)?;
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
