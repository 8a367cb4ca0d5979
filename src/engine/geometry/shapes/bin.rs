//! The soil bin: an open-top box of inner length L (x), width W (y) and height H (z) with the
//! floor at z = 0 centred on the z axis; normals point into the box (towards the soil). The
//! floor and walls share their edges, so the floor–wall edges are concave features.

use super::MeshBuilder;
use crate::engine::geometry::mesh::TriangleMesh;
use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// Parameters of the bin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BinParams {
    /// Inner length along x (m).
    pub length_m: f64,
    /// Inner width along y (m).
    pub width_m: f64,
    /// Wall height (m).
    pub height_m: f64,
}

impl Default for BinParams {
    /// 0.4 m × 0.2 m × 0.15 m: room for the 100 mm wedge to travel 0.2 m in soil at depth.
    fn default() -> Self {
        BinParams {
            length_m: 0.4,
            width_m: 0.2,
            height_m: 0.15,
        }
    }
}

/// Generate the open box.
pub fn bin(params: &BinParams) -> Result<TriangleMesh> {
    for (field, v) in [
        ("bin.length_m", params.length_m),
        ("bin.width_m", params.width_m),
        ("bin.height_m", params.height_m),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(SandfishError::invalid(
                field,
                v,
                "a positive length in metres",
            ));
        }
    }
    let (x, y, h) = (0.5 * params.length_m, 0.5 * params.width_m, params.height_m);
    let p = |sx: f64, sy: f64, z: f64| Vector3::new(sx * x, sy * y, z);
    let mut b = MeshBuilder::default();
    b.quad(
        p(-1., -1., 0.),
        p(1., -1., 0.),
        p(1., 1., 0.),
        p(-1., 1., 0.),
        &Vector3::z(),
    );
    b.quad(
        p(-1., -1., 0.),
        p(1., -1., 0.),
        p(1., -1., h),
        p(-1., -1., h),
        &Vector3::y(),
    );
    b.quad(
        p(-1., 1., 0.),
        p(1., 1., 0.),
        p(1., 1., h),
        p(-1., 1., h),
        &-Vector3::y(),
    );
    b.quad(
        p(-1., -1., 0.),
        p(-1., 1., 0.),
        p(-1., 1., h),
        p(-1., -1., h),
        &Vector3::x(),
    );
    b.quad(
        p(1., -1., 0.),
        p(1., 1., 0.),
        p(1., 1., h),
        p(1., -1., h),
        &-Vector3::x(),
    );
    b.finish("soil_bin")
}
