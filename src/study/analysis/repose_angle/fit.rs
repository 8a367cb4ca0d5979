//! Step 4 of the measurement: the least-squares line h = a + b·ρ of each sector's slope region
//! and its angle atan(−b), with standard error se(b)/(1 + b²).

use super::pile::{PileParticle, ReposeOptions, too_small};
use super::profile::{ProfilePoint, SurfaceProfile, surface_profile};
use crate::Result;

/// Fewest surface points in a sector's slope region for a line fit with an error estimate.
pub const MIN_POINTS_PER_SECTOR: usize = 5;

/// Line fit of one sector's slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectorFit {
    pub sector: usize,
    /// Azimuth of the sector centre (degrees).
    pub azimuth_deg: f64,
    /// Fitted height at the axis, a (m).
    pub intercept_m: f64,
    /// Fitted slope dh/dρ, b (negative on a pile).
    pub slope: f64,
    /// atan(−b) in degrees.
    pub angle_deg: f64,
    /// Standard error of the angle from the fit residuals (degrees).
    pub angle_se_deg: f64,
    /// Number of points fitted.
    pub points: usize,
}

/// Step 4 for sector `s`: a first fit on the height band, then the band converted to a radial
/// range with that line and the fit repeated on points selected by radius. Selecting on the
/// fitted variable h would cut off the low points at the toe end and the high points at the top
/// end and flatten the line (truncation bias); selecting on ρ does not. Returns the fit and the
/// profile points it used.
pub(super) fn fit_sector(
    surface: &SurfaceProfile,
    s: usize,
    options: &ReposeOptions,
) -> Result<(SectorFit, Vec<usize>)> {
    let SurfaceProfile {
        axis,
        pile_height,
        band: (lo, hi),
        sector_width,
        ref profile,
    } = *surface;
    let select = |keep: &dyn Fn(&ProfilePoint) -> bool| -> Vec<usize> {
        (0..profile.len())
            .filter(|&k| profile[k].sector == s && keep(&profile[k]))
            .collect()
    };
    let by_height = select(&|q| q.height_m >= lo && q.height_m <= hi);
    let first = fit_points(profile, &by_height);
    let chosen = match first {
        Some(f) if f.slope < 0.0 => {
            let rho_lo = (f.intercept - hi) / -f.slope;
            let rho_hi = (f.intercept - lo) / -f.slope;
            select(&|q| q.radial_m >= rho_lo && q.radial_m <= rho_hi)
        }
        _ => by_height,
    };
    let fit = fit_points(profile, &chosen).ok_or_else(|| too_small(format!(
        "sector {s} (azimuth {:.0}°) has {} surface points in the slope region {:.0}–{:.0} % of the \
         pile height {:.4} m, need at least {MIN_POINTS_PER_SECTOR} with a spread in radius",
        s as f64 * sector_width,
        chosen.len(),
        100.0 * options.slope_band.0,
        100.0 * options.slope_band.1,
        pile_height
    )))?;
    if fit.slope >= 0.0 {
        return Err(too_small(format!(
            "sector {s}: the surface rises outward (slope {:.3}); not a pile around axis ({:.4}, {:.4}) m",
            fit.slope, axis.0, axis.1
        )));
    }
    let angle = (-fit.slope).atan();
    let points = chosen.len();
    Ok((
        SectorFit {
            sector: s,
            azimuth_deg: s as f64 * sector_width,
            intercept_m: fit.intercept,
            slope: fit.slope,
            angle_deg: angle.to_degrees(),
            angle_se_deg: (fit.slope_se / (1.0 + fit.slope * fit.slope)).to_degrees(),
            points,
        },
        chosen,
    ))
}

/// Each sector's angle (degrees), `None` where that sector has no measurable flank (too few
/// surface points in its slope band, or a surface rising outward): what
/// [`super::measure_repose_angle`] fits, sector by sector, also for a pile that stands in part.
/// Errors only where the pile as a whole is refused (too few particles, bad options).
pub fn sector_angles_deg(
    particles: &[PileParticle],
    options: &ReposeOptions,
) -> Result<Vec<Option<f64>>> {
    let surface = surface_profile(particles, options)?;
    Ok((0..options.sectors)
        .map(|s| {
            fit_sector(&surface, s, options)
                .ok()
                .map(|(f, _)| f.angle_deg)
        })
        .collect())
}

fn fit_points(profile: &[ProfilePoint], chosen: &[usize]) -> Option<LineFit> {
    let pts: Vec<(f64, f64)> = chosen
        .iter()
        .map(|&k| (profile[k].radial_m, profile[k].height_m))
        .collect();
    fit_line(&pts)
}

struct LineFit {
    intercept: f64,
    slope: f64,
    slope_se: f64,
}

/// Ordinary least squares h = a + bρ with se(b) = √(SSR/(n−2) / Sρρ); `None` for fewer than
/// [`MIN_POINTS_PER_SECTOR`] points or no spread in ρ.
fn fit_line(pts: &[(f64, f64)]) -> Option<LineFit> {
    if pts.len() < MIN_POINTS_PER_SECTOR {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ssr: f64 = pts
        .iter()
        .map(|p| (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    Some(LineFit {
        intercept,
        slope,
        slope_se: (ssr / (n - 2.0) / sxx).sqrt(),
    })
}
