//! The phases of the lifting-cylinder test (docs/repose.md, "Phases and criteria"), each run
//! with [`run_phase`] at one check every `criteria.check_interval_s`:
//!
//! 1. [`settle_fill`]: the fill settles inside the closed tube until its rms speed √(2E_k/M) is
//!    below the settle threshold (not before [`MIN_SETTLE_S`]); not settled by `settle_max_s` is
//!    an error.
//! 2. [`lift_tube`]: the tube rises at the lift speed until its rim is above the highest sphere
//!    top (or the rise that must clear it has been run), then is parked out of reach.
//! 3. [`come_to_rest`]: the pile runs until the preset's rest measure holds, or `rest_max_s`.
//!
//! The measurements of the pile (in particle-id order) are here too.

use std::ops::Range;

use nalgebra::Vector3;

use crate::engine::walls::WallMotion;
use crate::engine::world::World;
use crate::study::analysis::repose_angle::{
    MIN_PILE_PARTICLES, PileParticle, ReposeOptions, sector_angles_deg,
};
use crate::{Result, SandfishError};

use super::protocol::{Check, run_phase};
use super::repose_params::{
    MIN_SETTLE_S, PARKED_TUBE_LIFT_M, ReposePreset, STEADY_TOP_TOLERANCE_RADII,
};
use super::repose_rest::{PileShape, SteadyShape, rms_speed, steady_window_checks};

/// Phase 1: settle inside the closed tube; the simulated time at the end (s).
pub fn settle_fill(world: &mut World, preset: &ReposePreset, check_steps: u64) -> Result<f64> {
    let settle_steps_max = (preset.settle_max_s / world.time_step()).ceil() as u64;
    run_phase(world, check_steps, |w| {
        if rms_speed(w) < preset.settle_rms_speed_m_s && w.time() > MIN_SETTLE_S {
            return Ok(Check::Stop(()));
        }
        if w.step_count() >= settle_steps_max {
            return Err(SandfishError::Simulation {
                message: format!(
                    "repose fill did not settle within {} s (rms speed {:.4} m/s > {} m/s)",
                    preset.settle_max_s,
                    rms_speed(w),
                    preset.settle_rms_speed_m_s
                ),
            });
        }
        Ok(Check::Continue)
    })?;
    Ok(world.time())
}

/// The highest sphere top (m; 0 for spheres below the plate).
fn highest_top(world: &World) -> f64 {
    let p = world.particles();
    (0..p.len())
        .map(|s| p.position[s].z + p.radius[s])
        .fold(0.0, f64::max)
}

/// Phase 2: lift the tube's faces `tube` at constant speed until the rim is above the highest
/// sphere top (checked every check interval) or the rise to the settled top plus two largest
/// radii has been run, then park the tube [`PARKED_TUBE_LIFT_M`] higher, at rest. The lift
/// starts at simulated time `settle_s`; returns the time at its end (s).
pub fn lift_tube(
    world: &mut World,
    preset: &ReposePreset,
    tube: Range<usize>,
    r_max: f64,
    check_steps: u64,
) -> Result<f64> {
    let settle_s = world.time();
    let dt = world.time_step();
    let lift_max_steps =
        ((highest_top(world) + 2.0 * r_max) / preset.lift_speed_m_s / dt).ceil() as u64;
    for w in &mut world.walls_mut()[tube.clone()] {
        w.motion = WallMotion {
            velocity: Vector3::new(0.0, 0.0, preset.lift_speed_m_s),
            ..WallMotion::at_rest()
        };
    }
    let lift_start = world.step_count();
    run_phase(world, check_steps, |w| {
        let rim = preset.lift_speed_m_s * (w.time() - settle_s);
        let done = rim > highest_top(w) || w.step_count() - lift_start >= lift_max_steps;
        Ok(if done {
            Check::Stop(())
        } else {
            Check::Continue
        })
    })?;
    let park = WallMotion {
        velocity: Vector3::new(0.0, 0.0, PARKED_TUBE_LIFT_M),
        ..WallMotion::at_rest()
    };
    for w in &mut world.walls_mut()[tube] {
        w.motion = WallMotion::at_rest();
        w.shape.advance(&park, 1.0);
    }
    Ok(world.time())
}

/// How phase 3 ended.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rest {
    /// Whether the rest criterion was met (false: stopped at `rest_max_s`).
    pub at_rest: bool,
    /// Under a shape-watching measure, whether the shape held over the last window.
    pub shape_held: Option<bool>,
}

/// Phase 3: run until the preset's rest measure holds or `rest_max_s` has passed. `options` is
/// the angle measurement's; `r_min` the smallest radius (the pile top's tolerance).
pub fn come_to_rest(
    world: &mut World,
    preset: &ReposePreset,
    options: &ReposeOptions,
    r_min: f64,
    check_steps: u64,
) -> Result<Rest> {
    let rest_steps_max = (preset.rest_max_s / world.time_step()).ceil() as u64;
    let rest_start = world.step_count();
    let mut steady = SteadyShape::new(
        steady_window_checks(preset.rest_window_s, preset.check_interval_s),
        preset.rest_angle_tolerance_deg,
        STEADY_TOP_TOLERANCE_RADII * r_min,
    );
    let mut shape_held = None;
    let at_rest = run_phase(world, check_steps, |w| {
        let slow = preset.rest_measure.speed(w) < preset.rest_rms_speed_m_s;
        // The shape is pushed at every check, so the window has no gaps.
        let still = if preset.rest_measure.watches_shape() {
            let held = steady.push(pile_shape(w, options)?);
            shape_held = Some(held);
            held && slow
        } else {
            slow
        };
        Ok(if still {
            Check::Stop(true)
        } else if w.step_count() - rest_start >= rest_steps_max {
            Check::Stop(false)
        } else {
            Check::Continue
        })
    })?;
    Ok(Rest {
        at_rest,
        shape_held,
    })
}

/// The pile's sector angles (`None` where a sector has no flank) and its top; a pile too small
/// for the measurement has no sector angles, and any other refusal (a grain at a non-finite
/// position) is an error.
fn pile_shape(world: &World, options: &ReposeOptions) -> Result<PileShape> {
    let pile = pile_in_id_order(world);
    let top_m = pile
        .iter()
        .map(|p| p.position_m.z + p.radius_m)
        .fold(f64::NEG_INFINITY, f64::max);
    let sector_angles_deg = if pile.len() < MIN_PILE_PARTICLES {
        Vec::new()
    } else {
        sector_angles_deg(&pile, options)?
    };
    Ok(PileShape {
        sector_angles_deg,
        top_m,
    })
}

/// Storage slots of the World's spheres sorted by particle id (the World reorders its storage
/// for locality; ids are the fill's order).
pub fn id_order(world: &World) -> Vec<usize> {
    let p = world.particles();
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&s| p.id[s]);
    order
}

/// Centres and radii of the World's spheres, in particle-id order.
pub fn pile_in_id_order(world: &World) -> Vec<PileParticle> {
    let p = world.particles();
    id_order(world)
        .into_iter()
        .map(|s| PileParticle {
            position_m: p.position[s],
            radius_m: p.radius[s],
        })
        .collect()
}
