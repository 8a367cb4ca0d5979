//! The 40° wedge with triangular serrations on both working faces (Figure 3e, Table 10,
//! Figure 11 a–h).
//!
//! One serration (face coordinates u along the slant from the tip, w across, h along the outward
//! normal): a triangular base with its apex A = (u₀, w_c) towards the tip and its tail edge of
//! width W at u₀ + L; the tail midpoint rises to height H: T = (u₀ + L, w_c, H). Its faces are two
//! sloping flanks (A, tail corner, T) and the vertical tail (tail corners, T), so the serration is
//! a ramp that rises from the face to its tail, like the raised free edge of a scale. The face
//! around it is triangulated conformingly (the serration shares its foot edges with the face),
//! so the feature rule of `mesh_contact` sees its foot as a concave edge.
//!
//! Serrations sit in cells of pitch p_u (along u) × p_w (across); *parallel* rows are aligned,
//! *staggered* rows are shifted by p_w/2. Numeric levels (the paper gives only ratios; see
//! `docs/geometry.md`): L = 8 mm, W = 8 mm (W/L = 1.0); tail low H = 2.4 mm (H/L = 0.3), high
//! H = 4.0 mm (H/L = 0.5); sparse pitch 16 mm × 16 mm, dense 12 mm × 12 mm.

use super::MeshBuilder;
use super::wedge::{FaceFrame, WedgeFace, WedgeParams, close_wedge};
use crate::engine::geometry::mesh::TriangleMesh;
use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// Table 10, distribution method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arrangement {
    /// Rows aligned (level −1).
    Parallel,
    /// Alternate rows shifted by half a pitch (level +1).
    Staggered,
}

/// Table 10, distribution density.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Density {
    /// Pitch 2 L × 2 W (level −1).
    Sparse,
    /// Pitch 1.5 L × 1.5 W (level +1).
    Dense,
}

/// Table 10, serrated tail height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TailHeight {
    /// H/L = 0.3 (level −1), the low end of the measured range.
    Low,
    /// H/L = 0.5 (level +1), the high end.
    High,
}

/// Serration length L (m) of the generated levels.
pub const SERRATION_LENGTH_M: f64 = 0.008;
/// Serration width W (m): W/L = 1.0, the middle of the measured 0.8–1.1.
pub const SERRATION_WIDTH_M: f64 = 0.008;
/// Smallest plain margin between the serration rows and the tip or the back of a face (m).
const MIN_MARGIN_M: f64 = 0.004;

/// The three factors of Table 10.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SerrationLevels {
    /// Parallel or staggered rows.
    pub arrangement: Arrangement,
    /// Sparse or dense.
    pub density: Density,
    /// Low or high tail.
    pub tail: TailHeight,
}

/// Figure 11's eight wedges, in the paper's order a–h.
pub fn figure11_variants() -> [(char, SerrationLevels); 8] {
    use Arrangement::*;
    use Density::*;
    use TailHeight::*;
    let v = |arrangement, density, tail| SerrationLevels {
        arrangement,
        density,
        tail,
    };
    [
        ('a', v(Staggered, Sparse, Low)),
        ('b', v(Parallel, Sparse, Low)),
        ('c', v(Staggered, Dense, Low)),
        ('d', v(Parallel, Dense, Low)),
        ('e', v(Staggered, Sparse, High)),
        ('f', v(Parallel, Sparse, High)),
        ('g', v(Staggered, Dense, High)),
        ('h', v(Parallel, Dense, High)),
    ]
}

/// Parameters of a serrated wedge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SerratedWedgeParams {
    /// The underlying wedge (40° in the paper).
    pub wedge: WedgeParams,
    /// Serration length L along the face (m).
    pub length_m: f64,
    /// Serration tail width W (m).
    pub width_m: f64,
    /// Serration tail height H (m).
    pub height_m: f64,
    /// Row pitch along the face (m).
    pub pitch_u_m: f64,
    /// Pitch across the face (m); the wedge width must be a whole number of pitches.
    pub pitch_w_m: f64,
    /// Parallel or staggered rows.
    pub arrangement: Arrangement,
}

impl SerratedWedgeParams {
    /// The documented numeric levels on the default 40° wedge.
    pub fn from_levels(levels: SerrationLevels) -> Self {
        let (l, w) = (SERRATION_LENGTH_M, SERRATION_WIDTH_M);
        let h_over_l = match levels.tail {
            TailHeight::Low => 0.3,
            TailHeight::High => 0.5,
        };
        let pitch_factor = match levels.density {
            Density::Sparse => 2.0,
            Density::Dense => 1.5,
        };
        SerratedWedgeParams {
            wedge: WedgeParams::with_angle_deg(40.0),
            length_m: l,
            width_m: w,
            height_m: h_over_l * l,
            pitch_u_m: pitch_factor * l,
            pitch_w_m: pitch_factor * w,
            arrangement: levels.arrangement,
        }
    }

    /// Check the paper's ratios W/L ∈ [0.8, 1.1], H/L ∈ [0.3, 0.5], and that the serrations fit
    /// their cells and the cells the face.
    pub fn validate(&self) -> Result<()> {
        self.wedge.validate()?;
        let tol = 1e-9;
        let wl = self.width_m / self.length_m;
        if !(self.length_m > 0.0 && (0.8 - tol..=1.1 + tol).contains(&wl)) {
            return Err(SandfishError::invalid(
                "serrated.width_over_length",
                wl,
                "0.8 to 1.1 (SEM measurement)",
            ));
        }
        let hl = self.height_m / self.length_m;
        if !(0.3 - tol..=0.5 + tol).contains(&hl) {
            return Err(SandfishError::invalid(
                "serrated.height_over_length",
                hl,
                "0.3 to 0.5 (SEM measurement)",
            ));
        }
        if self.pitch_u_m.partial_cmp(&self.length_m) != Some(std::cmp::Ordering::Greater) {
            return Err(SandfishError::invalid(
                "serrated.pitch_u_m",
                self.pitch_u_m,
                "greater than the serration length",
            ));
        }
        if self.pitch_w_m.partial_cmp(&self.width_m) != Some(std::cmp::Ordering::Greater) {
            return Err(SandfishError::invalid(
                "serrated.pitch_w_m",
                self.pitch_w_m,
                "greater than the serration width",
            ));
        }
        let columns = self.wedge.width_m / self.pitch_w_m;
        if (columns - columns.round()).abs() > 1e-9 || columns.round() < 2.0 {
            return Err(SandfishError::invalid(
                "serrated.pitch_w_m",
                self.pitch_w_m,
                format!(
                    "a whole fraction (at least 2 columns) of the wedge width {} m",
                    self.wedge.width_m
                ),
            ));
        }
        if self.rows() == 0 {
            return Err(SandfishError::invalid(
                "serrated.pitch_u_m",
                self.pitch_u_m,
                "small enough for one row on the face",
            ));
        }
        Ok(())
    }

    /// Number of columns of cells across the face.
    pub fn columns(&self) -> usize {
        (self.wedge.width_m / self.pitch_w_m).round() as usize
    }

    /// Number of serration rows along the face (margins ≥ 4 mm at tip and back).
    pub fn rows(&self) -> usize {
        ((self.wedge.face_length_m - 2.0 * MIN_MARGIN_M) / self.pitch_u_m)
            .floor()
            .max(0.0) as usize
    }
}

/// One generated serration, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Serration {
    /// Which working face it sits on.
    pub face: WedgeFace,
    /// Row index from the tip.
    pub row: usize,
    /// Face coordinate w of its centre line (m).
    pub centre_w_m: f64,
    /// Apex A on the face (towards the tip).
    pub apex: Vector3<f64>,
    /// Tail corners on the face (w − W/2, w + W/2).
    pub tail_corners: [Vector3<f64>; 2],
    /// Raised tail point T, H above the tail midpoint.
    pub tail_top: Vector3<f64>,
}

/// A generated serrated wedge.
#[derive(Debug, Clone)]
pub struct SerratedWedge {
    /// The closed, outward-oriented mesh.
    pub mesh: TriangleMesh,
    /// Its parameters.
    pub params: SerratedWedgeParams,
    /// Every serration.
    pub serrations: Vec<Serration>,
}

/// Generate the serrated wedge.
pub fn serrated_wedge(params: &SerratedWedgeParams) -> Result<SerratedWedge> {
    params.validate()?;
    let wp = &params.wedge;
    let rows = params.rows();
    let cols = params.columns();
    let margin = 0.5 * (wp.face_length_m - rows as f64 * params.pitch_u_m);
    let mut u_lines = vec![0.0];
    for r in 0..=rows {
        u_lines.push(margin + r as f64 * params.pitch_u_m);
    }
    u_lines.push(wp.face_length_m);
    let half_pitch = 0.5 * params.pitch_w_m;
    let w_lines: Vec<f64> = (0..=2 * cols)
        .map(|h| -0.5 * wp.width_m + h as f64 * half_pitch)
        .collect();
    let gap = 0.5 * (params.pitch_u_m - params.length_m);
    let mut b = MeshBuilder::default();
    let mut serrations = Vec::new();
    for face in [WedgeFace::Upper, WedgeFace::Lower] {
        let f = FaceFrame::new(face, wp.included_angle_rad);
        for (band, u) in u_lines.windows(2).enumerate() {
            // Bands 1..=rows hold serration row band − 1; band 0 and the last are margins.
            let row = (1..=rows).contains(&band).then(|| band - 1);
            let shifted =
                row.is_some_and(|r| params.arrangement == Arrangement::Staggered && r % 2 == 1);
            for h in 0..2 * cols {
                // Serration k occupies half-cells (2k, 2k+1), or (2k−1, 2k) in a shifted row.
                let low_half = if shifted {
                    h % 2 == 1 && h + 1 < 2 * cols
                } else {
                    h % 2 == 0
                };
                let high_half = if shifted {
                    h % 2 == 0 && h > 0
                } else {
                    h % 2 == 1
                };
                let (ua, ub, wa, wb) = (u[0], u[1], w_lines[h], w_lines[h + 1]);
                match row {
                    Some(_) if low_half => {
                        half_cell_with_serration(&mut b, &f, params, gap, ua, ub, wa, wb)
                    }
                    Some(_) if high_half => {
                        half_cell_with_serration(&mut b, &f, params, gap, ua, ub, wb, wa)
                    }
                    _ => b.quad(
                        f.point(ua, wa),
                        f.point(ub, wa),
                        f.point(ub, wb),
                        f.point(ua, wb),
                        &f.normal,
                    ),
                }
                if let (Some(r), true) = (row, low_half) {
                    serrations.push(add_serration(&mut b, &f, face, params, r, u[0] + gap, wb));
                }
            }
        }
    }
    close_wedge(&mut b, wp, &u_lines, &w_lines);
    let mesh = b.finish("serrated_wedge")?;
    Ok(SerratedWedge {
        mesh,
        params: *params,
        serrations,
    })
}

/// One half-cell [ua, ub] × [w_out, w_mid] (w_out is the cell's outer side, either sign) with
/// the matching half of a serration base cut out, triangulated to share every rim vertex.
#[allow(clippy::too_many_arguments)]
fn half_cell_with_serration(
    b: &mut MeshBuilder,
    f: &FaceFrame,
    p: &SerratedWedgeParams,
    gap: f64,
    ua: f64,
    ub: f64,
    w_out: f64,
    w_mid: f64,
) {
    let side = (w_out - w_mid).signum();
    let u_tail = ua + gap + p.length_m;
    let c1 = f.point(ua, w_out);
    let c2 = f.point(ub, w_out);
    let mb = f.point(ub, w_mid);
    let mf = f.point(ua, w_mid);
    let apex = f.point(ua + gap, w_mid);
    let corner = f.point(u_tail, w_mid + side * 0.5 * p.width_m);
    let tail_mid = f.point(u_tail, w_mid);
    let n = &f.normal;
    b.triangle(c1, c2, corner, n);
    b.triangle(c1, corner, apex, n);
    b.triangle(c1, apex, mf, n);
    b.triangle(c2, mb, tail_mid, n);
    b.triangle(c2, tail_mid, corner, n);
}

/// The raised part of a serration with apex at (u0, w_c): two flanks and the split tail face.
fn add_serration(
    b: &mut MeshBuilder,
    f: &FaceFrame,
    face: WedgeFace,
    p: &SerratedWedgeParams,
    row: usize,
    u0: f64,
    w_c: f64,
) -> Serration {
    let apex = f.point(u0, w_c);
    let u_tail = u0 + p.length_m;
    let left = f.point(u_tail, w_c - 0.5 * p.width_m);
    let right = f.point(u_tail, w_c + 0.5 * p.width_m);
    let tail_mid = f.point(u_tail, w_c);
    let top = tail_mid + f.normal * p.height_m;
    let inside = (apex + left + right + top) / 4.0;
    let out = |a: &Vector3<f64>, c: &Vector3<f64>, d: &Vector3<f64>| (a + c + d) / 3.0 - inside;
    b.triangle(apex, left, top, &out(&apex, &left, &top));
    b.triangle(apex, top, right, &out(&apex, &top, &right));
    b.triangle(left, tail_mid, top, &f.e_u);
    b.triangle(tail_mid, right, top, &f.e_u);
    Serration {
        face,
        row,
        centre_w_m: w_c,
        apex,
        tail_corners: [left, right],
        tail_top: top,
    }
}

impl SerratedWedge {
    /// The mesh (convenience).
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }
}
