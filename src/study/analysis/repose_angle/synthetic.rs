//! A synthetic cone pile of known angle, to verify the measurement on.

use super::pile::PileParticle;
use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// A synthetic cone of slope angle `angle_deg`, base radius `base_radius_m`, on the floor z = 0
/// around `axis_xy_m`, to verify angle measurements: particles of the paper's 1/2/3 mm
/// distribution packed by random sequential addition in the bounding cylinder (solid fraction
/// 0.3, [`crate::engine::factory::fill_region`] with `seed`), keeping those whose sphere lies wholly
/// inside the cone. The surface is as rough as the packing.
pub fn synthetic_cone_pile(
    angle_deg: f64,
    base_radius_m: f64,
    axis_xy_m: (f64, f64),
    seed: u64,
) -> Result<Vec<PileParticle>> {
    use crate::engine::factory::{FillSpec, FillTarget, Region, fill_region};
    if !(angle_deg.is_finite() && angle_deg > 0.0 && angle_deg < 90.0) {
        return Err(SandfishError::invalid(
            "synthetic_cone.angle_deg",
            angle_deg,
            "0 < angle < 90",
        ));
    }
    let (tan, cos) = (angle_deg.to_radians().tan(), angle_deg.to_radians().cos());
    let height = base_radius_m * tan;
    let region = Region::Cylinder {
        base_center_m: Vector3::new(axis_xy_m.0, axis_xy_m.1, 0.0),
        radius_m: base_radius_m,
        height_m: height,
    };
    let packing = fill_region(&FillSpec {
        distribution: crate::study::theory::soil::paper_sandy_loam()?,
        region,
        target: FillTarget::PackingFraction(0.3),
        seed,
        max_attempts_per_particle: 20_000,
    })?;
    Ok(packing
        .spheres()
        .into_iter()
        .filter(|(c, r)| {
            let rho = (c.x - axis_xy_m.0).hypot(c.y - axis_xy_m.1);
            // Distance from the centre to the cone surface h = H − ρ tan α, inward positive.
            (height - rho * tan - c.z) * cos >= *r
        })
        .map(|(c, r)| PileParticle {
            position_m: c,
            radius_m: r,
        })
        .collect())
}
