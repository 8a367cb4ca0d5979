//! `[output]`, `[outflow]` and `[guards]`: output cadences, the outflow boundary and the
//! runtime guard on overlaps.

use super::fields::{positive, steps_for};
use super::schema::{GuardSection, OutflowSection, OutputSection};
use crate::engine::particles::SphereSpec;
use crate::{Result, SandfishError};

/// Output cadence in steps (`None`: not written).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputSteps {
    /// Rows of `series.csv`.
    pub series: Option<u64>,
    /// VTK snapshots.
    pub vtk: Option<u64>,
    /// Checkpoints.
    pub checkpoint: Option<u64>,
}

impl OutputSteps {
    /// The intervals of `o` in whole steps of `dt` (validated by [`check_output_intervals`]).
    pub(super) fn of(o: &OutputSection, dt: f64) -> OutputSteps {
        // Checked by `check_output_intervals`, so `steps_for` cannot fail here; `ok()` keeps it
        // total.
        let to_steps = |v: Option<f64>| v.and_then(|s| steps_for("", s, dt).ok());
        OutputSteps {
            series: to_steps(o.series_interval_s),
            vtk: to_steps(o.vtk_interval_s),
            checkpoint: to_steps(o.checkpoint_interval_s),
        }
    }
}

/// Refuses a `guards.max_overlap_fraction` outside (0, 1] and a
/// `guards.max_initial_overlap_fraction` outside [0, max_overlap_fraction].
pub(super) fn check_guards(g: &GuardSection) -> Result<()> {
    let f = g.max_overlap_fraction;
    if !(f > 0.0 && f <= 1.0) {
        return Err(SandfishError::invalid(
            "guards.max_overlap_fraction",
            f,
            "in (0, 1]",
        ));
    }
    let f0 = g.max_initial_overlap_fraction;
    if !(f0 >= 0.0 && f0 <= f) {
        return Err(SandfishError::invalid(
            "guards.max_initial_overlap_fraction",
            f0,
            format!("in [0, guards.max_overlap_fraction = {f}]"),
        ));
    }
    Ok(())
}

/// Refuses an output interval that is not finite and > 0 or exceeds the step limit at `dt`.
pub(super) fn check_output_intervals(o: &OutputSection, dt: f64) -> Result<()> {
    for (field, v) in [
        ("output.series_interval_s", o.series_interval_s),
        ("output.vtk_interval_s", o.vtk_interval_s),
        ("output.checkpoint_interval_s", o.checkpoint_interval_s),
    ] {
        if let Some(v) = v {
            positive(field, v)?;
            steps_for(field, v, dt)?;
        }
    }
    Ok(())
}

/// Refuses an outflow height that is not finite or lies above an initial particle centre.
pub(super) fn check_outflow(
    outflow: Option<&OutflowSection>,
    spheres: &[SphereSpec],
) -> Result<()> {
    let Some(out) = outflow else {
        return Ok(());
    };
    if !out.z_min_m.is_finite() {
        return Err(SandfishError::invalid(
            "outflow.z_min_m",
            out.z_min_m,
            "finite",
        ));
    }
    match spheres.iter().position(|s| s.position.z < out.z_min_m) {
        None => Ok(()),
        Some(k) => Err(SandfishError::invalid(
            "outflow.z_min_m",
            out.z_min_m,
            format!("below every initial particle centre (particle {k} starts below it)"),
        )),
    }
}
