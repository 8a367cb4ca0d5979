//! `[time_step]` and `[run]`: the step, absolute or as a fraction of the Rayleigh time step of
//! the smallest particle, and the run length in steps.

use super::MAX_STEPS;
use super::fields::{positive, steps_for};
use super::schema::{RunSection, TimeStepSection};
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::timestep::rayleigh_time_step;
use crate::{Result, SandfishError};

/// Refuses a `max_impact_velocity_m_s` that is not finite and > 0.
pub(super) fn check_max_impact_velocity(ts: &TimeStepSection) -> Result<()> {
    if let Some(v) = ts.max_impact_velocity_m_s {
        positive("time_step.max_impact_velocity_m_s", v)?;
    }
    Ok(())
}

/// The smallest Rayleigh time step of the spheres (s), each at its own radius and material.
pub(super) fn rayleigh_time_step_s(spheres: &[SphereSpec], materials: &[Material]) -> f64 {
    spheres
        .iter()
        .map(|s| rayleigh_time_step(s.radius_m, &materials[s.material]))
        .fold(f64::INFINITY, f64::min)
}

/// The time step (s): exactly one of `seconds` or `rayleigh_fraction` × `rayleigh_s`.
pub(super) fn time_step_s(ts: &TimeStepSection, rayleigh_s: f64) -> Result<f64> {
    match (ts.seconds, ts.rayleigh_fraction) {
        (Some(s), None) => positive("time_step.seconds", s),
        (None, Some(f)) if f > 0.0 && f <= 1.0 => Ok(f * rayleigh_s),
        (None, Some(f)) => Err(SandfishError::invalid(
            "time_step.rayleigh_fraction",
            f,
            "in (0, 1]",
        )),
        _ => Err(SandfishError::invalid(
            "time_step",
            "both or neither of seconds, rayleigh_fraction",
            "exactly one of seconds (s) or rayleigh_fraction",
        )),
    }
}

/// Steps of the run: exactly one of `duration_s` (rounded to whole steps of `dt`) or `steps`.
pub(super) fn run_steps(run: &RunSection, dt: f64) -> Result<u64> {
    match (run.duration_s, run.steps) {
        (Some(d), None) => {
            positive("run.duration_s", d)?;
            steps_for("run.duration_s", d, dt)
        }
        (None, Some(n)) if (1..=MAX_STEPS).contains(&n) => Ok(n),
        (None, Some(n)) => Err(SandfishError::invalid(
            "run.steps",
            n,
            format!("1 ..= {MAX_STEPS}"),
        )),
        _ => Err(SandfishError::invalid(
            "run",
            "both or neither of duration_s, steps",
            "exactly one of duration_s (s) or steps",
        )),
    }
}
