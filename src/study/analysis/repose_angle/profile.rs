//! Steps 1–3 of the measurement: the pile axis (given, or the footprint centroid), the pile
//! height and the surface profile of the highest top per square column.

use super::pile::{PileParticle, ReposeOptions, validate};
use crate::Result;

/// A point of the surface profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Sector index (0..S).
    pub sector: usize,
    /// Azimuth of the point from +x (degrees, 0..360).
    pub azimuth_deg: f64,
    /// Horizontal distance from the pile axis (m).
    pub radial_m: f64,
    /// Height of the particle top above the floor (m).
    pub height_m: f64,
    /// Whether the point is in the slope region used by the fit.
    pub in_fit: bool,
}

/// Steps 1–3 of the module docs: the axis, the pile height and the surface profile, with the
/// slope band (lo, hi) in metres above the floor.
pub(super) struct SurfaceProfile {
    pub(super) axis: (f64, f64),
    pub(super) pile_height: f64,
    pub(super) band: (f64, f64),
    pub(super) sector_width: f64,
    pub(super) profile: Vec<ProfilePoint>,
}

/// Steps 1–3 for `particles`: validated, the axis, the highest top per column and each top's
/// sector, radius and height.
pub(super) fn surface_profile(
    particles: &[PileParticle],
    options: &ReposeOptions,
) -> Result<SurfaceProfile> {
    validate(particles, options)?;
    let z0 = options.floor_z_m;
    let r_max = particles.iter().map(|p| p.radius_m).fold(0.0, f64::max);
    let axis = options
        .axis_xy_m
        .unwrap_or_else(|| footprint_centroid(particles, z0, r_max));
    let column = options.column_m.unwrap_or(2.0 * r_max);
    let s_count = options.sectors;

    // Step 2: highest top per square column, columns keyed by integer (i, j) in a BTreeMap so
    // iteration order (and so the profile order) is deterministic.
    let mut columns: std::collections::BTreeMap<(i64, i64), usize> = Default::default();
    for (k, p) in particles.iter().enumerate() {
        let key = (
            ((p.position_m.x - axis.0) / column).floor() as i64,
            ((p.position_m.y - axis.1) / column).floor() as i64,
        );
        let top = p.position_m.z + p.radius_m;
        columns
            .entry(key)
            .and_modify(|best| {
                let b = &particles[*best];
                if top > b.position_m.z + b.radius_m {
                    *best = k;
                }
            })
            .or_insert(k);
    }
    let pile_height = particles
        .iter()
        .map(|p| p.position_m.z + p.radius_m - z0)
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (
        options.slope_band.0 * pile_height,
        options.slope_band.1 * pile_height,
    );
    let sector_width = 360.0 / s_count as f64;
    let profile: Vec<ProfilePoint> = columns
        .values()
        .map(|&k| {
            let p = &particles[k];
            let (dx, dy) = (p.position_m.x - axis.0, p.position_m.y - axis.1);
            let azimuth = dy.atan2(dx).to_degrees().rem_euclid(360.0);
            let sector =
                (((azimuth + 0.5 * sector_width) / sector_width).floor() as usize) % s_count;
            let height = p.position_m.z + p.radius_m - z0;
            ProfilePoint {
                sector,
                azimuth_deg: azimuth,
                radial_m: dx.hypot(dy),
                height_m: height,
                in_fit: false,
            }
        })
        .collect();
    Ok(SurfaceProfile {
        axis,
        pile_height,
        band: (lo, hi),
        sector_width,
        profile,
    })
}

/// Step 1: r²-weighted centroid of the particles whose bottom is within `r_max` of the floor.
/// Falls back to all particles if none is that low (a pile hovering above the given floor).
fn footprint_centroid(particles: &[PileParticle], z0: f64, r_max: f64) -> (f64, f64) {
    let low = |p: &&PileParticle| p.position_m.z - p.radius_m - z0 <= r_max;
    let pick: Vec<&PileParticle> = if particles.iter().any(|p| low(&p)) {
        particles.iter().filter(low).collect()
    } else {
        particles.iter().collect()
    };
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    for p in pick {
        let w = p.radius_m * p.radius_m;
        sx += w * p.position_m.x;
        sy += w * p.position_m.y;
        sw += w;
    }
    (sx / sw, sy / sw)
}
