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

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use super::Scenario;
use crate::engine::io::write_atomically;
use crate::engine::record::checkpoint::{RunProgress, read_checkpoint, write_checkpoint};
use crate::engine::record::vtk::{DataArray, particles_vtk, write_vtk};
use crate::engine::world::World;
use crate::{Result, SandfishError};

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

/// The force-series CSV being streamed to `series.csv.tmp`.
struct Series {
    tmp: PathBuf,
    final_path: PathBuf,
    writer: BufWriter<File>,
    bytes: u64,
}

impl Series {
    fn header(world: &World) -> String {
        let mut h = String::from(
            "step,time_s,particles,removed_by_outflow,particle_contacts,wall_contacts,kinetic_energy_j",
        );
        for w in 0..world.walls().len() {
            for c in ["fx_n", "fy_n", "fz_n", "tx_n_m", "ty_n_m", "tz_n_m"] {
                h.push_str(&format!(",wall{w}_{c}"));
            }
        }
        h.push('\n');
        h
    }

    /// Starts `series.csv.tmp` from the first `keep` bytes of `series.csv` (resume) or from the
    /// header (fresh run).
    fn open(out: &Path, world: &World, keep: Option<u64>) -> Result<Series> {
        let final_path = out.join(SERIES_FILE);
        let tmp = out.join(format!("{SERIES_FILE}.tmp"));
        let start = match keep {
            Some(n) => {
                let old =
                    std::fs::read(&final_path).map_err(|e| SandfishError::io(&final_path, e))?;
                if (old.len() as u64) < n {
                    return Err(SandfishError::Format {
                        path: final_path.display().to_string(),
                        message: format!(
                            "{} bytes, but the checkpoint recorded {n}: the series does not belong to this checkpoint",
                            old.len()
                        ),
                    });
                }
                old[..n as usize].to_vec()
            }
            None => Self::header(world).into_bytes(),
        };
        let file = File::create(&tmp).map_err(|e| SandfishError::io(&tmp, e))?;
        let mut writer = BufWriter::new(file);
        writer
            .write_all(&start)
            .map_err(|e| SandfishError::io(&tmp, e))?;
        Ok(Series {
            tmp,
            final_path,
            writer,
            bytes: start.len() as u64,
        })
    }

    fn row(&mut self, world: &World, removed: usize) -> Result<()> {
        let p = world.particles();
        let mut r = format!(
            "{},{},{},{},{},{},{}",
            world.step_count(),
            world.time(),
            p.len(),
            removed,
            world.particle_contact_count(),
            world.wall_contact_count(),
            p.kinetic_energy()
        );
        for wall in world.walls() {
            for c in wall.force.iter().chain(wall.torque.iter()) {
                r.push_str(&format!(",{c}"));
            }
        }
        r.push('\n');
        self.writer
            .write_all(r.as_bytes())
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        self.bytes += r.len() as u64;
        Ok(())
    }

    /// Makes `series.csv` a complete copy of the rows so far (copy, then rename).
    fn publish(&mut self) -> Result<()> {
        self.writer
            .flush()
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        let contents = std::fs::read(&self.tmp).map_err(|e| SandfishError::io(&self.tmp, e))?;
        write_atomically(&self.final_path, &contents)
    }

    /// Final publish; the temporary file is removed.
    fn finish(mut self) -> Result<()> {
        self.writer
            .flush()
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        drop(self.writer);
        std::fs::rename(&self.tmp, &self.final_path)
            .map_err(|e| SandfishError::io(&self.final_path, e))
    }
}

/// Stops the run if a particle is outside the domain box (after the outflow boundary).
fn check_domain(
    world: &World,
    lo: &nalgebra::Vector3<f64>,
    hi: &nalgebra::Vector3<f64>,
) -> Result<()> {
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

fn write_snapshot(out: &Path, world: &World, index: u64) -> Result<()> {
    let p = world.particles();
    let ids: Vec<f64> = p.id.iter().map(|&i| f64::from(i)).collect();
    let text = particles_vtk(
        &format!(
            "sandfish step {} t = {} s",
            world.step_count(),
            world.time()
        ),
        &p.position,
        &p.radius,
        &[
            DataArray::Scalars("id", &ids),
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
        ],
    )?;
    write_vtk(&out.join(format!("particles_{index:06}.vtk")), &text)
}

fn write_summary(out: &Path, scenario: &Scenario, outcome: &RunOutcome, stop: &str) -> Result<()> {
    let text = format!(
        "# Run of scenario `{}`\n\n{}\n- final step: {} (t = {} s)\n- steps in this invocation: {}\n\
         - particles removed by the outflow boundary: {}\n- stopped: {stop}\n",
        scenario.file().name,
        scenario
            .summary()
            .lines()
            .map(|l| format!("- {l}\n"))
            .collect::<String>(),
        outcome.final_step,
        outcome.time_s,
        outcome.steps_taken,
        outcome.removed_by_outflow.len(),
    );
    write_atomically(&out.join("summary.md"), text.as_bytes())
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
    let out = &options.out_dir;
    std::fs::create_dir_all(out).map_err(|e| SandfishError::io(out, e))?;
    let checkpoint_path = out.join(CHECKPOINT_FILE);
    let (mut world, mut progress) = if options.resume {
        let c = read_checkpoint(&checkpoint_path, scenario.hash())?;
        (c.world, c.progress)
    } else {
        (scenario.build_world()?, RunProgress::default())
    };
    let cadence = scenario.output_steps();
    let mut series = match cadence.series {
        Some(_) => Some(Series::open(
            out,
            &world,
            options.resume.then_some(progress.series_bytes),
        )?),
        None => None,
    };
    let (lo, hi) = scenario.domain();
    let z_min = scenario.outflow_z_min_m();
    let last = options
        .stop_at_step
        .map_or(scenario.steps(), |s| s.min(scenario.steps()));
    let first = world.step_count();
    let every = |n: Option<u64>, step: u64| n.is_some_and(|n| step.is_multiple_of(n));

    let checkpoint = |world: &World, progress: &mut RunProgress, series: &mut Option<Series>| {
        if let Some(s) = series.as_mut() {
            s.publish()?;
            progress.series_bytes = s.bytes;
        }
        write_checkpoint(&checkpoint_path, scenario.hash(), world, progress)
    };

    let mut interrupted = false;
    let mut failure = None;
    while world.step_count() < last {
        if let Err(e) = world.step() {
            failure = Some(e);
            break;
        }
        if let Some(z) = z_min {
            let removed = world.remove_particles(|p, s| p.position[s].z < z);
            progress.removed_by_outflow.extend(removed);
        }
        if let Err(e) = check_domain(&world, &lo, &hi) {
            failure = Some(e);
            break;
        }
        let step = world.step_count();
        if let Some(s) = series.as_mut().filter(|_| every(cadence.series, step)) {
            s.row(&world, progress.removed_by_outflow.len())?;
        }
        if every(cadence.vtk, step) {
            write_snapshot(out, &world, progress.vtk_written)?;
            progress.vtk_written += 1;
        }
        if interrupt.load(Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        if every(cadence.checkpoint, step) && step < last {
            checkpoint(&world, &mut progress, &mut series)?;
        }
    }
    let outcome = RunOutcome {
        final_step: world.step_count(),
        time_s: world.time(),
        steps_taken: world.step_count() - first,
        removed_by_outflow: progress.removed_by_outflow.clone(),
        interrupted,
    };
    if let Some(e) = failure {
        if let Some(s) = series {
            s.finish()?;
        }
        write_summary(out, scenario, &outcome, &format!("guard: {e}"))?;
        return Err(e);
    }
    checkpoint(&world, &mut progress, &mut series)?;
    if let Some(s) = series {
        s.finish()?;
    }
    let stop = if interrupted {
        "interrupted; resume with `sandfish run --resume`".to_string()
    } else if world.step_count() < scenario.steps() {
        format!("stopped at step {} on request", world.step_count())
    } else {
        "run complete".to_string()
    };
    write_summary(out, scenario, &outcome, &stop)?;
    Ok(outcome)
}
