//! `[[particles]]`: explicitly placed spheres, each inside the domain box, none
//! interpenetrating another by more than `guards.max_initial_overlap_fraction` of the smaller
//! radius (0 by default: they may only touch).

use nalgebra::Vector3;

use super::fields::{finite3, inside, positive, v3};
use super::materials::Materials;
use super::schema::ParticleEntry;
use crate::engine::particles::SphereSpec;
use crate::{Result, SandfishError};

/// The explicit spheres of `entries`, in file order.
pub(super) fn explicit_spheres(
    entries: &[ParticleEntry],
    materials: &Materials,
    domain: &(Vector3<f64>, Vector3<f64>),
    max_overlap_fraction: f64,
) -> Result<Vec<SphereSpec>> {
    let mut spheres = Vec::new();
    for (k, p) in entries.iter().enumerate() {
        let path = format!("particles[{k}]");
        let m = materials.index(&format!("{path}.material"), &p.material)?;
        positive(&format!("{path}.radius_m"), p.radius_m)?;
        finite3(&format!("{path}.position_m"), p.position_m)?;
        finite3(&format!("{path}.velocity_m_s"), p.velocity_m_s)?;
        finite3(
            &format!("{path}.angular_velocity_rad_s"),
            p.angular_velocity_rad_s,
        )?;
        let x = v3(p.position_m);
        if !inside(&x, domain) {
            return Err(SandfishError::invalid(
                format!("{path}.position_m"),
                format!("{:?}", p.position_m),
                "inside the world domain box",
            ));
        }
        let mut s = SphereSpec::at_rest(x, p.radius_m, m)
            .with_velocity(v3(p.velocity_m_s))
            .with_angular_velocity(v3(p.angular_velocity_rad_s));
        s.fixed = p.fixed;
        spheres.push(s);
    }
    check_overlaps(&spheres, max_overlap_fraction)?;
    Ok(spheres)
}

/// Refuses explicit spheres that overlap by more than `max_fraction` of the smaller radius
/// (sorted sweep along x: O(n log n) for sparse sets).
fn check_overlaps(spheres: &[SphereSpec], max_fraction: f64) -> Result<()> {
    let mut order: Vec<usize> = (0..spheres.len()).collect();
    order.sort_by(|&a, &b| {
        (spheres[a].position.x - spheres[a].radius_m)
            .total_cmp(&(spheres[b].position.x - spheres[b].radius_m))
    });
    let r_max = spheres.iter().map(|s| s.radius_m).fold(0.0, f64::max);
    for (k, &a) in order.iter().enumerate() {
        let sa = &spheres[a];
        for &b in &order[k + 1..] {
            let sb = &spheres[b];
            if sb.position.x - sb.radius_m > sa.position.x + sa.radius_m + r_max {
                break;
            }
            let gap = (sa.position - sb.position).norm() - sa.radius_m - sb.radius_m;
            if -gap > max_fraction * sa.radius_m.min(sb.radius_m) {
                let (i, j) = (a.min(b), a.max(b));
                return Err(SandfishError::invalid(
                    format!("particles[{j}].position_m"),
                    format!("overlap {:.3e} m with particles[{i}]", -gap),
                    format!(
                        "an overlap of at most guards.max_initial_overlap_fraction = \
                         {max_fraction} of the smaller radius"
                    ),
                ));
            }
        }
    }
    Ok(())
}
