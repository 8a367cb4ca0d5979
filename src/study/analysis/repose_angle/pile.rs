//! The particles of a pile and the choices of the measurement, and the checks on both.

use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// One sphere of a pile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PileParticle {
    /// Centre (m).
    pub position_m: Vector3<f64>,
    /// Radius (m).
    pub radius_m: f64,
}

/// Choices of the measurement; [`ReposeOptions::default`] is the documented standard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReposeOptions {
    /// Height of the floor the pile rests on (m).
    pub floor_z_m: f64,
    /// Pile axis (x, y) in metres; `None`: the footprint centroid.
    pub axis_xy_m: Option<(f64, f64)>,
    /// Number of azimuth sectors S (even, ≥ 2).
    pub sectors: usize,
    /// Edge of the surface-map columns (m); `None`: the largest particle diameter.
    pub column_m: Option<f64>,
    /// Slope region as fractions of the pile height (lower, upper).
    pub slope_band: (f64, f64),
}

impl Default for ReposeOptions {
    fn default() -> Self {
        ReposeOptions {
            floor_z_m: 0.0,
            axis_xy_m: None,
            sectors: 8,
            column_m: None,
            slope_band: (0.2, 0.8),
        }
    }
}

/// Fewest particles accepted as a pile: below this there is no slope to speak of.
pub const MIN_PILE_PARTICLES: usize = 50;

/// The error of a pile that gives no angle.
pub(super) fn too_small(message: String) -> SandfishError {
    SandfishError::Numerical {
        message: format!("cannot measure an angle of repose: {message}"),
    }
}

/// Refuses fewer than [`MIN_PILE_PARTICLES`] particles, non-finite or non-positive radii and
/// coordinates, and options outside their ranges.
pub(super) fn validate(particles: &[PileParticle], options: &ReposeOptions) -> Result<()> {
    if particles.len() < MIN_PILE_PARTICLES {
        return Err(too_small(format!(
            "{} particles given, need at least {MIN_PILE_PARTICLES}",
            particles.len()
        )));
    }
    if options.sectors < 2 || !options.sectors.is_multiple_of(2) {
        return Err(SandfishError::invalid(
            "repose.sectors",
            options.sectors,
            "an even number >= 2 (opposite sectors are paired)",
        ));
    }
    let (a, b) = options.slope_band;
    if !(a.is_finite() && b.is_finite() && 0.0 <= a && a < b && b <= 1.0) {
        return Err(SandfishError::invalid(
            "repose.slope_band",
            format!("({a}, {b})"),
            "0 <= lower < upper <= 1",
        ));
    }
    if let Some(w) = options.column_m
        && !(w.is_finite() && w > 0.0)
    {
        return Err(SandfishError::invalid(
            "repose.column_m",
            w,
            "a finite width > 0 m",
        ));
    }
    if !options.floor_z_m.is_finite() {
        return Err(SandfishError::invalid(
            "repose.floor_z_m",
            options.floor_z_m,
            "finite",
        ));
    }
    for (i, p) in particles.iter().enumerate() {
        if !(p.position_m.iter().all(|v| v.is_finite())
            && p.radius_m.is_finite()
            && p.radius_m > 0.0)
        {
            return Err(SandfishError::invalid(
                format!("pile.particles[{i}]"),
                format!("{:?} r={}", p.position_m.as_slice(), p.radius_m),
                "finite coordinates and radius > 0",
            ));
        }
    }
    Ok(())
}
