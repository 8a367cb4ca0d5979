//! Two-sided wedge of included angle α (20°–90°) with the same soil-facing area for every α.
//!
//! Construction (sketch in `docs/geometry.md`): the leading edge (tip) lies along y at x = 0,
//! z = 0, of length equal to the width W; the upper and lower working faces run back from it at
//! ±α/2 to the direction of travel (+x) for a fixed slant length s, so each working face has
//! area W·s whatever α: the paper's "area of each wedge facing the soil was consistent". The
//! wedge length is s cos(α/2), its back height 2 s sin(α/2); two vertical side triangles and a
//! vertical back face close the solid. The wedge travels towards +x.

use super::MeshBuilder;
use crate::engine::geometry::mesh::TriangleMesh;
use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// Default width W of the leading edge (m): six 16 mm (sparse) or eight 12 mm (dense) serration
/// pitches fit across it exactly.
pub const DEFAULT_WIDTH_M: f64 = 0.096;
/// Default slant length s of each working face (m).
pub const DEFAULT_FACE_LENGTH_M: f64 = 0.1;
/// Default edge length of the face triangles of a smooth wedge (m), ~2 particle diameters, so
/// per-triangle pressures resolve the face.
pub const DEFAULT_ELEMENT_M: f64 = 0.005;

/// Parameters of a two-sided wedge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WedgeParams {
    /// Included angle α between the two working faces (rad), 20°–90°.
    pub included_angle_rad: f64,
    /// Width W of the leading edge (m).
    pub width_m: f64,
    /// Slant length s of each working face, tip to back (m).
    pub face_length_m: f64,
    /// Target edge length of the face triangles (m).
    pub element_m: f64,
}

impl WedgeParams {
    /// The paper's wedge of included angle `alpha_deg` with the default width and face length.
    pub fn with_angle_deg(alpha_deg: f64) -> Self {
        WedgeParams {
            included_angle_rad: alpha_deg.to_radians(),
            width_m: DEFAULT_WIDTH_M,
            face_length_m: DEFAULT_FACE_LENGTH_M,
            element_m: DEFAULT_ELEMENT_M,
        }
    }

    /// Check ranges: α ∈ [20°, 90°] (the paper's range), positive lengths.
    pub fn validate(&self) -> Result<()> {
        let deg = self.included_angle_rad.to_degrees();
        if !(20.0 - 1e-9..=90.0 + 1e-9).contains(&deg) {
            return Err(SandfishError::invalid("wedge.alpha_deg", deg, "20° to 90°"));
        }
        for (field, v) in [
            ("wedge.width_m", self.width_m),
            ("wedge.face_length_m", self.face_length_m),
            ("wedge.element_m", self.element_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SandfishError::invalid(
                    field,
                    v,
                    "a positive length in metres",
                ));
            }
        }
        Ok(())
    }

    /// Wedge length along x, s cos(α/2) (m).
    pub fn length_m(&self) -> f64 {
        self.face_length_m * (0.5 * self.included_angle_rad).cos()
    }

    /// Height of the back face, 2 s sin(α/2) (m).
    pub fn back_height_m(&self) -> f64 {
        2.0 * self.face_length_m * (0.5 * self.included_angle_rad).sin()
    }

    /// Area of one working face, W·s (m²).
    pub fn face_area_m2(&self) -> f64 {
        self.width_m * self.face_length_m
    }
}

/// Which working face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WedgeFace {
    /// The face with outward normal (sin α/2, 0, cos α/2).
    Upper,
    /// The face with outward normal (sin α/2, 0, −cos α/2).
    Lower,
}

/// Frame of one working face: point(u, w) = u·e_u + w·ŷ, u from the tip (0) to the back (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceFrame {
    /// Unit vector along the face from the tip towards the back.
    pub e_u: Vector3<f64>,
    /// Unit outward normal.
    pub normal: Vector3<f64>,
}

impl FaceFrame {
    /// Frame of `face` for included angle `alpha_rad`.
    pub fn new(face: WedgeFace, alpha_rad: f64) -> Self {
        let (s, c) = (0.5 * alpha_rad).sin_cos();
        match face {
            WedgeFace::Upper => FaceFrame {
                e_u: Vector3::new(-c, 0.0, s),
                normal: Vector3::new(s, 0.0, c),
            },
            WedgeFace::Lower => FaceFrame {
                e_u: Vector3::new(-c, 0.0, -s),
                normal: Vector3::new(s, 0.0, -c),
            },
        }
    }
    /// World point of face coordinates (u, w) (m).
    pub fn point(&self, u: f64, w: f64) -> Vector3<f64> {
        self.e_u * u + Vector3::y() * w
    }
}

/// A generated wedge.
#[derive(Debug, Clone)]
pub struct Wedge {
    /// The closed, outward-oriented mesh.
    pub mesh: TriangleMesh,
    /// Its parameters.
    pub params: WedgeParams,
}

/// Smooth two-sided wedge (working faces meshed into squares of about `element_m`).
pub fn wedge(params: &WedgeParams) -> Result<Wedge> {
    params.validate()?;
    let nu = (params.face_length_m / params.element_m).ceil().max(1.0) as usize;
    let nw = (params.width_m / params.element_m).ceil().max(1.0) as usize;
    let u_lines: Vec<f64> = (0..=nu)
        .map(|i| params.face_length_m * i as f64 / nu as f64)
        .collect();
    let w_lines: Vec<f64> = (0..=nw)
        .map(|j| params.width_m * (j as f64 / nw as f64 - 0.5))
        .collect();
    let mut b = MeshBuilder::default();
    for face in [WedgeFace::Upper, WedgeFace::Lower] {
        let f = FaceFrame::new(face, params.included_angle_rad);
        for u in u_lines.windows(2) {
            for w in w_lines.windows(2) {
                b.quad(
                    f.point(u[0], w[0]),
                    f.point(u[1], w[0]),
                    f.point(u[1], w[1]),
                    f.point(u[0], w[1]),
                    &f.normal,
                );
            }
        }
    }
    close_wedge(&mut b, params, &u_lines, &w_lines);
    let name = format!("wedge_{:.0}deg", params.included_angle_rad.to_degrees());
    Ok(Wedge {
        mesh: b.finish(&name)?,
        params: *params,
    })
}

/// Side triangles/ladders and the back face, sharing the working faces' rim vertices
/// (`u_lines` along the slant, `w_lines` across the width).
pub(crate) fn close_wedge(
    b: &mut MeshBuilder,
    params: &WedgeParams,
    u_lines: &[f64],
    w_lines: &[f64],
) {
    let up = FaceFrame::new(WedgeFace::Upper, params.included_angle_rad);
    let lo = FaceFrame::new(WedgeFace::Lower, params.included_angle_rad);
    let half = 0.5 * params.width_m;
    for (w, outward) in [(-half, -Vector3::y()), (half, Vector3::y())] {
        for u in u_lines.windows(2) {
            if u[0] == 0.0 {
                b.triangle(
                    up.point(0.0, w),
                    up.point(u[1], w),
                    lo.point(u[1], w),
                    &outward,
                );
            } else {
                b.quad(
                    up.point(u[0], w),
                    up.point(u[1], w),
                    lo.point(u[1], w),
                    lo.point(u[0], w),
                    &outward,
                );
            }
        }
    }
    let s = params.face_length_m;
    for w in w_lines.windows(2) {
        b.quad(
            up.point(s, w[0]),
            up.point(s, w[1]),
            lo.point(s, w[1]),
            lo.point(s, w[0]),
            &-Vector3::x(),
        );
    }
}

/// Total area of the triangles whose normal is within 1e-9 of `normal` (m²): the measured
/// facing area of a working face.
pub fn area_facing(mesh: &TriangleMesh, normal: &Vector3<f64>) -> f64 {
    (0..mesh.triangles().len())
        .filter(|&t| mesh.normal(t).dot(normal) > 1.0 - 1e-9)
        .map(|t| mesh.triangle_area(t))
        .sum()
}
