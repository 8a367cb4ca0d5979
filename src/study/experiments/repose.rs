//! The lifting-cylinder angle-of-repose test of the paper (§3.2.1, Figures 6–7) in sandfish:
//! fill a bottomless steel cylinder standing on a steel plate with the paper's soil spheres,
//! settle them under gravity, lift the cylinder at a constant speed, let the pile come to rest
//! and measure its angle with [`crate::study::analysis::repose_angle`].
//!
//! A run ([`ReposeRun`], `super::repose_params`) is turned into an engine scenario
//! (`super::repose_scenario`), which builds the world; the run is then the protocol of
//! `super::repose_phases`. It is serial and deterministic: same inputs, same bits. Set-up,
//! criteria, presets and their measured cost: `docs/repose.md`, "Simulation set-up".

use std::time::Instant;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::coarse_grain::CoarseGrainRecord;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::record::vtk::particles_vtk;
use crate::engine::world::World;
use crate::study::analysis::repose_angle::{
    PileParticle, ReposeMeasurement, ReposeOptions, measure_repose_angle,
};
use crate::{Result, SandfishError};

use super::finished_runs::FinishedRuns;
use super::protocol::steps_in;
pub use super::repose_params::{
    GRAVITY_M_S2, MIN_SETTLE_S, PARKED_TUBE_LIFT_M, POISSON_RATIO_CAP, ReposeFactors, ReposeJkr,
    ReposePreset, ReposeRun, STEADY_TOP_TOLERANCE_RADII, TimeStepRule, steel_65mn,
};
use super::repose_phases::{
    Rest, come_to_rest, id_order, lift_tube, pile_in_id_order, settle_fill,
};
pub use super::repose_rest::{
    RestMeasure, fastest_grain_speed, rms_speed, rms_translational_speed,
};
use super::repose_scenario::repose_scenario;

/// What a run produced.
#[derive(Debug, Clone)]
pub struct ReposeOutcome {
    /// The angle measurement of the final pile, or why there is none (e.g. the column stood and
    /// has no flank to fit).
    pub measurement: std::result::Result<ReposeMeasurement, SandfishError>,
    /// The settled fill inside the closed cylinder, just before the lift (centres and radii, m,
    /// in particle-id order): the common starting state to hand to another DEM engine.
    pub settled_fill: Vec<PileParticle>,
    /// The final pile (centres and radii, m, in particle-id order).
    pub pile: Vec<PileParticle>,
    /// Final particle velocities (m/s), in pile order.
    pub velocities_m_s: Vec<Vector3<f64>>,
    /// Angular velocity of each sphere at the end (rad/s), in `pile` order.
    pub angular_velocities_rad_s: Vec<Vector3<f64>>,
    /// Number of spheres.
    pub particles: usize,
    /// Time step used (s).
    pub time_step_s: f64,
    /// Simulated time of settling, lifting and coming to rest (s).
    pub settle_s: f64,
    pub lift_s: f64,
    pub rest_s: f64,
    /// Whether the rest criterion was met (false: measured at `rest_max_s`).
    pub at_rest: bool,
    /// rms particle speed √(2E_k/M) when measured (m/s).
    pub final_rms_speed_m_s: f64,
    /// rms translational speed √(Σ m|v|²/M) when measured (m/s).
    pub final_rms_translational_speed_m_s: f64,
    /// The fastest grain's translational speed when measured (m/s).
    pub final_fastest_grain_speed_m_s: f64,
    /// Under `RestMeasure::SteadyAngle`, whether the shape held over the last window when
    /// measured (`None` under the speed measures).
    pub final_shape_held: Option<bool>,
    /// Total steps.
    pub steps: u64,
    /// Wall-clock seconds of the simulation.
    pub wall_s: f64,
    /// Wall-clock microseconds per particle-step.
    pub us_per_particle_step: f64,
    /// The coarse-graining record (which parameters changed and why).
    pub coarse_grain: CoarseGrainRecord,
}

/// Runs the lifting-cylinder test: the run's scenario ([`repose_scenario`]) builds the world,
/// then the three phases of [`super::repose_phases`] and the angle measurement.
pub fn run_repose(run: &ReposeRun) -> Result<ReposeOutcome> {
    run_repose_kept(run, None, &mut |_, _| {})
}

/// What the phases finished so far have measured; kept with the world at each phase's end.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct PhaseState {
    settle_s: Option<f64>,
    settled_fill: Vec<PileParticle>,
    lift_end_s: Option<f64>,
    rest: Option<Rest>,
    /// Wall-clock seconds spent in the phases so far.
    wall_s: f64,
}

/// Where a run's phases are kept: the store, the run's key and the clock of this start.
struct KeptPhases<'a> {
    store: Option<&'a FinishedRuns>,
    key: u64,
    clock: Instant,
}

impl KeptPhases<'_> {
    /// The world and state at the end of the latest phase kept, if any.
    fn latest(&self) -> Result<Option<(World, PhaseState)>> {
        let Some(store) = self.store else {
            return Ok(None);
        };
        for phase in ["rested", "lifted", "settled"] {
            if let Some(kept) = store.phase(self.key, phase)? {
                return Ok(Some(kept));
            }
        }
        Ok(None)
    }

    /// Wall-clock seconds of the phases so far: those of `state` and this start's.
    fn elapsed(&self, state: &PhaseState) -> f64 {
        state.wall_s + self.clock.elapsed().as_secs_f64()
    }

    /// Keeps the world at the end of `phase` with `state`.
    fn keep(&self, phase: &str, world: &World, state: &PhaseState) -> Result<()> {
        let Some(store) = self.store else {
            return Ok(());
        };
        let wall_s = self.elapsed(state);
        store.keep_phase(
            self.key,
            phase,
            world,
            &PhaseState {
                wall_s,
                ..state.clone()
            },
        )
    }
}

/// Typical shares of a quick run's time before the lift and before the rest phase (progress
/// fractions; the phases end on criteria, so their lengths are known only afterwards).
const LIFT_STARTS_AT: f64 = 0.4;
const REST_STARTS_AT: f64 = 0.6;

/// [`run_repose`], keeping the world at the end of each phase in `finished` and starting from
/// the latest phase it holds for this run (an interrupted run continues bit for bit), with
/// `progress(phase, fraction)` at the start of each phase.
pub fn run_repose_kept(
    run: &ReposeRun,
    finished: Option<&FinishedRuns>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<ReposeOutcome> {
    let preset = &run.preset;
    progress("fill and settle", 0.0);
    let apparatus = repose_scenario(run)?;
    let kept = KeptPhases {
        store: finished,
        key: fnv1a_64(format!("{:016x} {run:?}", apparatus.scenario.hash()).as_bytes()),
        clock: Instant::now(),
    };
    let (mut world, mut state) = match kept.latest()? {
        Some(latest) => latest,
        None => (apparatus.scenario.build_world()?, PhaseState::default()),
    };
    let check_steps = steps_in(preset.check_interval_s, world.time_step());
    if state.settle_s.is_none() {
        state.settle_s = Some(settle_fill(&mut world, preset, check_steps)?);
        state.settled_fill = pile_in_id_order(&world);
        kept.keep("settled", &world, &state)?;
    }
    if state.lift_end_s.is_none() {
        progress("lift", LIFT_STARTS_AT);
        let (tube, r_max) = (apparatus.tube.clone(), apparatus.r_max_m);
        state.lift_end_s = Some(lift_tube(&mut world, preset, tube, r_max, check_steps)?);
        kept.keep("lifted", &world, &state)?;
    }
    let options = ReposeOptions {
        axis_xy_m: Some((0.0, 0.0)),
        sectors: preset.sectors,
        ..ReposeOptions::default()
    };
    if state.rest.is_none() {
        progress("come to rest", REST_STARTS_AT);
        let r_min = apparatus.r_min_m;
        state.rest = Some(come_to_rest(
            &mut world,
            preset,
            &options,
            r_min,
            check_steps,
        )?);
        kept.keep("rested", &world, &state)?;
    }
    let wall_s = kept.elapsed(&state);
    let PhaseState {
        settle_s: Some(settle_s),
        lift_end_s: Some(lift_end),
        rest: Some(rest),
        settled_fill,
        ..
    } = state
    else {
        unreachable!("each phase above has run or was read back");
    };
    let phases = Phases {
        settle_s,
        lift_s: lift_end - settle_s,
        rest_s: world.time() - lift_end,
        rest,
        wall_s,
    };
    Ok(outcome(
        &world,
        &options,
        settled_fill,
        phases,
        apparatus.coarse_grain,
    ))
}

/// The simulated time of each phase, how the rest phase ended, and the wall-clock time.
struct Phases {
    settle_s: f64,
    lift_s: f64,
    rest_s: f64,
    rest: Rest,
    wall_s: f64,
}

/// The outcome of a run whose world is at the end of its rest phase.
fn outcome(
    world: &World,
    options: &ReposeOptions,
    settled_fill: Vec<PileParticle>,
    phases: Phases,
    coarse_grain: CoarseGrainRecord,
) -> ReposeOutcome {
    let p = world.particles();
    let order = id_order(world);
    let pile = pile_in_id_order(world);
    let steps = world.step_count();
    ReposeOutcome {
        measurement: measure_repose_angle(&pile, options),
        particles: pile.len(),
        settled_fill,
        velocities_m_s: order.iter().map(|&s| p.velocity[s]).collect(),
        angular_velocities_rad_s: order.iter().map(|&s| p.angular_velocity[s]).collect(),
        pile,
        time_step_s: world.time_step(),
        settle_s: phases.settle_s,
        lift_s: phases.lift_s,
        rest_s: phases.rest_s,
        at_rest: phases.rest.at_rest,
        final_rms_speed_m_s: rms_speed(world),
        final_rms_translational_speed_m_s: rms_translational_speed(world),
        final_fastest_grain_speed_m_s: fastest_grain_speed(world),
        final_shape_held: phases.rest.shape_held,
        steps,
        wall_s: phases.wall_s,
        us_per_particle_step: phases.wall_s * 1e6 / (steps as f64 * p.len().max(1) as f64),
        coarse_grain,
    }
}

impl ReposeOutcome {
    /// Legacy VTK snapshot of the final pile (radius, velocity and angular velocity per sphere).
    pub fn pile_vtk(&self, title: &str) -> Result<String> {
        let positions: Vec<Vector3<f64>> = self.pile.iter().map(|p| p.position_m).collect();
        let radii: Vec<f64> = self.pile.iter().map(|p| p.radius_m).collect();
        particles_vtk(
            title,
            &positions,
            &radii,
            &[
                crate::engine::record::vtk::DataArray::Vectors(
                    "velocity_m_s",
                    &self.velocities_m_s,
                ),
                crate::engine::record::vtk::DataArray::Vectors(
                    "angular_velocity_rad_s",
                    &self.angular_velocities_rad_s,
                ),
            ],
        )
    }

    /// One-paragraph summary: angle ± standard error, particles, step, phases, cost.
    pub fn summary(&self) -> String {
        let angle = match &self.measurement {
            Ok(m) => format!(
                "angle of repose {:.2}° ± {:.2}° (sector sd {:.2}°, fit se {:.2}°, left/right {:.2}°/{:.2}°), pile height {:.1} mm",
                m.mean_angle_deg,
                m.mean_se_deg,
                m.sector_sd_deg,
                m.fit_se_deg,
                m.left_right_deg[0].0,
                m.left_right_deg[0].1,
                m.pile_height_m * 1e3
            ),
            Err(e) => format!("no angle: {e}"),
        };
        format!(
            "{angle}; {} spheres, dt = {:.3e} s, settle {:.3} s, lift {:.3} s, rest {:.3} s{}; \
             {} steps in {:.1} s ({:.3} µs per particle-step)",
            self.particles,
            self.time_step_s,
            self.settle_s,
            self.lift_s,
            self.rest_s,
            if self.at_rest {
                String::new()
            } else {
                let shape = match self.final_shape_held {
                    Some(true) => ", the shape held over the last window",
                    Some(false) => ", the shape did not hold over the last window",
                    None => "",
                };
                format!(
                    " (NOT at rest: rms speed {:.4} m/s, translational {:.4} m/s, fastest grain {:.4} m/s{shape})",
                    self.final_rms_speed_m_s,
                    self.final_rms_translational_speed_m_s,
                    self.final_fastest_grain_speed_m_s
                )
            },
            self.steps,
            self.wall_s,
            self.us_per_particle_step
        )
    }
}
