//! Regions a fill places particles in: an axis-aligned box or a vertical cylinder.

use crate::engine::rng::Rng;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Where particles are placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// Axis-aligned box from `min_m` to `max_m` (corner coordinates, m).
    Box {
        min_m: Vector3<f64>,
        max_m: Vector3<f64>,
    },
    /// Vertical (z-axis) cylinder: centre of the bottom face, radius and height (m).
    Cylinder {
        base_center_m: Vector3<f64>,
        radius_m: f64,
        height_m: f64,
    },
}

impl Region {
    /// Check that the region is non-degenerate and finite.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Region::Box { min_m, max_m } => {
                for a in 0..3 {
                    if !(min_m[a].is_finite() && max_m[a].is_finite() && max_m[a] > min_m[a]) {
                        return Err(SandfishError::invalid(
                            "factory.region.box",
                            format!("min {:?} max {:?}", min_m.as_slice(), max_m.as_slice()),
                            "finite corners with max > min on every axis",
                        ));
                    }
                }
                Ok(())
            }
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let ok = base_center_m.iter().all(|v| v.is_finite())
                    && radius_m.is_finite()
                    && radius_m > 0.0
                    && height_m.is_finite()
                    && height_m > 0.0;
                if ok {
                    Ok(())
                } else {
                    Err(SandfishError::invalid(
                        "factory.region.cylinder",
                        format!("radius {radius_m} m, height {height_m} m"),
                        "finite centre, radius > 0 and height > 0",
                    ))
                }
            }
        }
    }

    /// Volume of the region (m³).
    pub fn volume_m3(&self) -> f64 {
        match *self {
            Region::Box { min_m, max_m } => {
                let e = max_m - min_m;
                e.x * e.y * e.z
            }
            Region::Cylinder {
                radius_m, height_m, ..
            } => PI * radius_m * radius_m * height_m,
        }
    }

    /// Corners of the axis-aligned bounding box (m).
    pub fn bounding_box(&self) -> (Vector3<f64>, Vector3<f64>) {
        match *self {
            Region::Box { min_m, max_m } => (min_m, max_m),
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => (
                base_center_m - Vector3::new(radius_m, radius_m, 0.0),
                base_center_m + Vector3::new(radius_m, radius_m, height_m),
            ),
        }
    }

    /// Whether a sphere of radius `r` centred at `c` lies entirely inside the region.
    pub fn contains_sphere(&self, c: &Vector3<f64>, r: f64) -> bool {
        match *self {
            Region::Box { min_m, max_m } => {
                (0..3).all(|a| c[a] - r >= min_m[a] && c[a] + r <= max_m[a])
            }
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let d = c - base_center_m;
                let rho = (d.x * d.x + d.y * d.y).sqrt();
                rho + r <= radius_m && d.z - r >= 0.0 && d.z + r <= height_m
            }
        }
    }

    /// Whether a sphere of radius `r` fits at all.
    pub(super) fn fits(&self, r: f64) -> bool {
        match *self {
            Region::Box { min_m, max_m } => (0..3).all(|a| max_m[a] - min_m[a] >= 2.0 * r),
            Region::Cylinder {
                radius_m, height_m, ..
            } => radius_m >= r && height_m >= 2.0 * r,
        }
    }

    /// A centre drawn uniformly from the region shrunk by `r` (the sphere then lies inside).
    /// Cylinder: radial coordinate (R − r)·√u gives a uniform density over the disc.
    pub(super) fn sample_center(&self, rng: &mut Rng, r: f64) -> Vector3<f64> {
        match *self {
            Region::Box { min_m, max_m } => Vector3::new(
                rng.uniform_range(min_m.x + r, max_m.x - r),
                rng.uniform_range(min_m.y + r, max_m.y - r),
                rng.uniform_range(min_m.z + r, max_m.z - r),
            ),
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let rho = (radius_m - r) * rng.uniform().sqrt();
                let phi = 2.0 * PI * rng.uniform();
                let z = rng.uniform_range(r, height_m - r);
                base_center_m + Vector3::new(rho * phi.cos(), rho * phi.sin(), z)
            }
        }
    }
}

/// The vertical cylinder of the factory's unit tests (radius 20 mm, height 40 mm, off-origin).
#[cfg(test)]
pub(super) fn cylinder_for_tests() -> Region {
    Region::Cylinder {
        base_center_m: Vector3::new(0.01, -0.02, 0.005),
        radius_m: 0.02,
        height_m: 0.04,
    }
}
