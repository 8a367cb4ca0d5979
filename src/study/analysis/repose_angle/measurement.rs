//! Step 5 of the measurement: the mean angle over the sectors, its spread and standard errors,
//! and the left/right pairs of opposite sectors.

use super::fit::{SectorFit, fit_sector};
use super::pile::{PileParticle, ReposeOptions};
use super::profile::{ProfilePoint, SurfaceProfile, surface_profile};
use crate::Result;

/// Result of [`measure_repose_angle`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReposeMeasurement {
    /// Pile axis used (m).
    pub axis_xy_m: (f64, f64),
    /// Pile height H: highest particle top above the floor (m).
    pub pile_height_m: f64,
    /// Mean of the sector angles (degrees).
    pub mean_angle_deg: f64,
    /// Sample standard deviation of the sector angles (degrees).
    pub sector_sd_deg: f64,
    /// Standard error of the mean from the sector spread, sd/√S (degrees).
    pub mean_se_deg: f64,
    /// Mean fit standard error combined over sectors, √(Σ seₛ²)/S (degrees).
    pub fit_se_deg: f64,
    /// Per-sector fits.
    pub sectors: Vec<SectorFit>,
    /// (left, right) angles of opposite sectors (s + S/2, s) for s in 0..S/2 (degrees); entry 0
    /// is the −x / +x pair, what a camera looking along +y sees.
    pub left_right_deg: Vec<(f64, f64)>,
    /// The surface profile, all sectors.
    pub profile: Vec<ProfilePoint>,
}

/// Measure the angle of repose of `particles` (steps 1–5 of the module docs).
pub fn measure_repose_angle(
    particles: &[PileParticle],
    options: &ReposeOptions,
) -> Result<ReposeMeasurement> {
    let surface = surface_profile(particles, options)?;
    let s_count = options.sectors;
    let mut in_fit = vec![false; surface.profile.len()];
    let mut fits = Vec::with_capacity(s_count);
    for s in 0..s_count {
        let (fit, chosen) = fit_sector(&surface, s, options)?;
        for &k in &chosen {
            in_fit[k] = true;
        }
        fits.push(fit);
    }
    let SurfaceProfile {
        axis,
        pile_height,
        profile,
        ..
    } = surface;
    let profile: Vec<ProfilePoint> = profile
        .into_iter()
        .zip(in_fit)
        .map(|(p, used)| ProfilePoint { in_fit: used, ..p })
        .collect();

    // Step 5.
    let n = s_count as f64;
    let mean = fits.iter().map(|f| f.angle_deg).sum::<f64>() / n;
    let sd = (fits
        .iter()
        .map(|f| (f.angle_deg - mean).powi(2))
        .sum::<f64>()
        / (n - 1.0))
        .sqrt();
    let fit_se = fits
        .iter()
        .map(|f| f.angle_se_deg.powi(2))
        .sum::<f64>()
        .sqrt()
        / n;
    let half = s_count / 2;
    let left_right = (0..half)
        .map(|s| (fits[s + half].angle_deg, fits[s].angle_deg))
        .collect();
    Ok(ReposeMeasurement {
        axis_xy_m: axis,
        pile_height_m: pile_height,
        mean_angle_deg: mean,
        sector_sd_deg: sd,
        mean_se_deg: sd / n.sqrt(),
        fit_se_deg: fit_se,
        sectors: fits,
        left_right_deg: left_right,
        profile,
    })
}
