//! The paper's tools, generated parametrically as closed (or deliberately open) triangle meshes in
//! metres: two-sided wedges ([`wedge`]), serrated 40° wedges of Table 10 / Figure 11
//! ([`serrated`]), the sandfish body of eqs (1)–(2) ([`sandfish_body`]), the repose-test cylinder
//! ([`cylinder`]) and the soil bin ([`bin`]). Constructions and sketches: `docs/geometry.md`.

pub mod bin;
pub mod cylinder;
pub mod sandfish_body;
pub mod serrated;
pub mod wedge;

use super::mesh::TriangleMesh;
use crate::Result;
use nalgebra::Vector3;

/// Vertices closer than this (m) are one vertex: generated coordinates reached along different
/// paths differ by round-off (~1e-18 m), while the smallest generated feature is ~1e-4 m.
const WELD_TOLERANCE_M: f64 = 1e-10;

/// Collects triangles with a prescribed outward side and welds coincident vertices, so faces
/// generated separately share their edges (needed by the coplanar and feature rules).
#[derive(Debug, Default)]
pub(crate) struct MeshBuilder {
    vertices: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
}

impl MeshBuilder {
    /// Add triangle (a, b, c), ordered so its normal points along `outward`.
    pub(crate) fn triangle(
        &mut self,
        a: Vector3<f64>,
        b: Vector3<f64>,
        c: Vector3<f64>,
        outward: &Vector3<f64>,
    ) {
        let i = self.vertices.len() as u32;
        if (b - a).cross(&(c - a)).dot(outward) >= 0.0 {
            self.vertices.extend_from_slice(&[a, b, c]);
        } else {
            self.vertices.extend_from_slice(&[a, c, b]);
        }
        self.triangles.push([i, i + 1, i + 2]);
    }

    /// Add the planar quad a–b–c–d (in order around its rim) as two triangles facing `outward`.
    pub(crate) fn quad(
        &mut self,
        a: Vector3<f64>,
        b: Vector3<f64>,
        c: Vector3<f64>,
        d: Vector3<f64>,
        outward: &Vector3<f64>,
    ) {
        self.triangle(a, b, c, outward);
        self.triangle(a, c, d, outward);
    }

    /// Weld and validate.
    pub(crate) fn finish(self, name: &str) -> Result<TriangleMesh> {
        let (vertices, triangles) = weld(&self.vertices, &self.triangles, WELD_TOLERANCE_M);
        TriangleMesh::new(name, vertices, triangles)
    }
}

/// Merge vertices within `tol` of an earlier one (sorted sweep along x; deterministic).
fn weld(
    vertices: &[Vector3<f64>],
    triangles: &[[u32; 3]],
    tol: f64,
) -> (Vec<Vector3<f64>>, Vec<[u32; 3]>) {
    let mut order: Vec<u32> = (0..vertices.len() as u32).collect();
    order.sort_by(|&a, &b| {
        vertices[a as usize]
            .x
            .total_cmp(&vertices[b as usize].x)
            .then(a.cmp(&b))
    });
    let mut representative: Vec<u32> = (0..vertices.len() as u32).collect();
    for (k, &i) in order.iter().enumerate() {
        if representative[i as usize] != i {
            continue;
        }
        let xi = vertices[i as usize];
        for &j in &order[k + 1..] {
            let xj = vertices[j as usize];
            if xj.x - xi.x > tol {
                break;
            }
            if representative[j as usize] == j && (xj - xi).norm() <= tol {
                representative[j as usize] = i;
            }
        }
    }
    // Keep representatives in first-index order.
    let mut new_id = vec![u32::MAX; vertices.len()];
    let mut out = Vec::new();
    for i in 0..vertices.len() {
        if representative[i] as usize == i {
            new_id[i] = out.len() as u32;
            out.push(vertices[i]);
        }
    }
    let tris = triangles
        .iter()
        .map(|t| t.map(|v| new_id[representative[v as usize] as usize]))
        .collect();
    (out, tris)
}

/// A generated shape by name, as the CLI (`sandfish geometry export`) and scenarios ask for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NamedShape {
    /// Smooth two-sided wedge of included angle `alpha_deg`.
    Wedge {
        /// Included angle (degrees), 20–90.
        alpha_deg: f64,
    },
    /// Serrated 40° wedge, Figure 11 variant 'a'–'h'.
    Serrated {
        /// Figure 11 letter.
        variant: char,
    },
    /// The sandfish body of eq. (2) with its 27° head.
    SandfishBody,
    /// The repose-test cylinder.
    Cylinder,
    /// The soil bin.
    Bin,
}

impl NamedShape {
    /// Parse `name` (wedge, serrated, sandfish-body, cylinder, bin) with its options.
    pub fn parse(name: &str, alpha_deg: Option<f64>, variant: Option<char>) -> Result<Self> {
        match name {
            "wedge" => Ok(NamedShape::Wedge {
                alpha_deg: alpha_deg.unwrap_or(40.0),
            }),
            "serrated" => {
                let variant = variant.unwrap_or('e');
                if !('a'..='h').contains(&variant) {
                    return Err(crate::SandfishError::invalid(
                        "variant",
                        variant,
                        "a letter a–h (Figure 11)",
                    ));
                }
                Ok(NamedShape::Serrated { variant })
            }
            "sandfish-body" => Ok(NamedShape::SandfishBody),
            "cylinder" => Ok(NamedShape::Cylinder),
            "bin" => Ok(NamedShape::Bin),
            other => Err(crate::SandfishError::invalid(
                "shape",
                other,
                "wedge, serrated, sandfish-body, cylinder or bin",
            )),
        }
    }

    /// Generate the mesh with the documented default dimensions.
    pub fn generate(&self) -> Result<TriangleMesh> {
        match *self {
            NamedShape::Wedge { alpha_deg } => {
                Ok(wedge::wedge(&wedge::WedgeParams::with_angle_deg(alpha_deg))?.mesh)
            }
            NamedShape::Serrated { variant } => {
                let levels = serrated::figure11_variants()
                    .iter()
                    .find(|v| v.0 == variant)
                    .map(|v| v.1)
                    .ok_or_else(|| {
                        crate::SandfishError::invalid(
                            "variant",
                            variant,
                            "a letter a–h (Figure 11)",
                        )
                    })?;
                Ok(
                    serrated::serrated_wedge(&serrated::SerratedWedgeParams::from_levels(levels))?
                        .mesh,
                )
            }
            NamedShape::SandfishBody => Ok(sandfish_body::sandfish_body(
                &sandfish_body::SandfishBodyParams::default(),
            )?
            .mesh),
            NamedShape::Cylinder => cylinder::cylinder(&cylinder::CylinderParams::default()),
            NamedShape::Bin => bin::bin(&bin::BinParams::default()),
        }
    }
}
