//! The lifting cylinder of the repose test (Figure 6): an open, bottomless tube of radius R and
//! height H, triangulated into `segments` × `rings` quads with normals towards the axis (the side
//! the soil is on); it is lifted with [`crate::engine::geometry::motion::Motion::Translation`] at the lift
//! speed. The axis is z, the bottom rim at z = 0.

use super::MeshBuilder;
use crate::engine::geometry::mesh::TriangleMesh;
use crate::engine::geometry::motion::Motion;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Parameters of the repose cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderParams {
    /// Inner radius R (m), at the polygon's vertices.
    pub radius_m: f64,
    /// Height H (m).
    pub height_m: f64,
    /// Lift speed (m/s) along +z.
    pub lift_speed_m_s: f64,
    /// Facets around the circumference.
    pub segments: usize,
    /// Facet rows along the height.
    pub rings: usize,
}

impl Default for CylinderParams {
    /// R = 25 mm, H = 100 mm (a 2:1 tube holding ~30 000 particles of the paper's mix),
    /// 0.05 m/s lift, 64 facets (chord sag R(1 − cos(π/64)) = 0.03 mm, 1.5 % of the smallest
    /// particle radius), 10 rings.
    fn default() -> Self {
        CylinderParams {
            radius_m: 0.025,
            height_m: 0.1,
            lift_speed_m_s: 0.05,
            segments: 64,
            rings: 10,
        }
    }
}

impl CylinderParams {
    /// Check positivity and facet counts.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [
            ("cylinder.radius_m", self.radius_m),
            ("cylinder.height_m", self.height_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SandfishError::invalid(
                    field,
                    v,
                    "a positive length in metres",
                ));
            }
        }
        if !self.lift_speed_m_s.is_finite() {
            return Err(SandfishError::invalid(
                "cylinder.lift_speed_m_s",
                self.lift_speed_m_s,
                "a finite speed",
            ));
        }
        if self.segments < 8 {
            return Err(SandfishError::invalid(
                "cylinder.segments",
                self.segments,
                "at least 8",
            ));
        }
        if self.rings < 1 {
            return Err(SandfishError::invalid(
                "cylinder.rings",
                self.rings,
                "at least 1",
            ));
        }
        Ok(())
    }

    /// The lift: constant translation along +z.
    pub fn lift_motion(&self) -> Motion {
        Motion::Translation {
            velocity: Vector3::new(0.0, 0.0, self.lift_speed_m_s),
        }
    }
}

/// Generate the open tube.
pub fn cylinder(params: &CylinderParams) -> Result<TriangleMesh> {
    params.validate()?;
    let point = |i: usize, k: usize| {
        let phi = 2.0 * PI * (i % params.segments) as f64 / params.segments as f64;
        Vector3::new(
            params.radius_m * phi.cos(),
            params.radius_m * phi.sin(),
            params.height_m * k as f64 / params.rings as f64,
        )
    };
    let mut b = MeshBuilder::default();
    for k in 0..params.rings {
        for i in 0..params.segments {
            let (a, c) = (point(i, k), point(i + 1, k + 1));
            let mid = 0.5 * (a + c);
            let inward = -Vector3::new(mid.x, mid.y, 0.0);
            b.quad(a, point(i + 1, k), c, point(i, k + 1), &inward);
        }
    }
    b.finish("repose_cylinder")
}
