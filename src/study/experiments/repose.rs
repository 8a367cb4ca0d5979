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

use crate::engine::coarse_grain::CoarseGrainRecord;
use crate::engine::record::vtk::particles_vtk;
use crate::engine::world::World;
use crate::study::analysis::repose_angle::{
    PileParticle, ReposeMeasurement, ReposeOptions, measure_repose_angle,
};
use crate::{Result, SandfishError};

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
    run_repose_reporting(run, &mut |_, _| {})
}

/// Typical shares of a quick run's time before the lift and before the rest phase (progress
/// fractions; the phases end on criteria, so their lengths are known only afterwards).
const LIFT_STARTS_AT: f64 = 0.4;
const REST_STARTS_AT: f64 = 0.6;

/// [`run_repose`], with `progress(phase, fraction)` at the start of each phase.
pub fn run_repose_reporting(
    run: &ReposeRun,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<ReposeOutcome> {
    let preset = &run.preset;
    progress("fill and settle", 0.0);
    let apparatus = repose_scenario(run)?;
    // The scenario file has no key for the JKR friction load; the builder takes it.
    let mut world = apparatus
        .scenario
        .world_builder()
        .jkr_friction_load(preset.jkr_friction_load)
        .build()?;
    let dt = world.time_step();
    let clock = Instant::now();
    let check_steps = steps_in(preset.check_interval_s, dt);
    let settle_s = settle_fill(&mut world, preset, check_steps)?;
    let settled_fill = pile_in_id_order(&world);
    progress("lift", LIFT_STARTS_AT);
    let lift_end = lift_tube(
        &mut world,
        preset,
        apparatus.tube.clone(),
        apparatus.r_max_m,
        check_steps,
    )?;
    let options = ReposeOptions {
        axis_xy_m: Some((0.0, 0.0)),
        sectors: preset.sectors,
        ..ReposeOptions::default()
    };
    progress("come to rest", REST_STARTS_AT);
    let rest = come_to_rest(&mut world, preset, &options, apparatus.r_min_m, check_steps)?;
    let wall_s = clock.elapsed().as_secs_f64();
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
