//! The sphere and the floor of the mesh-wall tests: one 3 mm grain of the paper's soil
//! (Table 9) against steel, and a flat meshed square. Shared by `tests/mesh_walls.rs` and
//! `tests/mesh_walls_world.rs` (included with `#[path]`).

use nalgebra::Vector3;
use sandfish::engine::geometry::TriangleMesh;
use sandfish::engine::material::Material;

/// Sphere radius (m): the 3 mm class.
pub const RADIUS: f64 = 1.5e-3;
/// Time step (s).
pub const DT: f64 = 5e-6; // ≈ 10 % of the Rayleigh time 5.1e-5 s of a 1.5 mm soil particle

/// Table 9 soil: G = 20 MPa, ν = 0.4, ρ = 2100 kg/m³.
pub fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).unwrap()
}
/// Table 9 steel: G = 79 GPa, ν = 0.3, ρ = 7850 kg/m³.
pub fn steel() -> Material {
    Material::new(7.9e10, 0.3, 7850.0).unwrap()
}
/// Mass of the sphere of radius [`RADIUS`] (kg).
pub fn mass() -> f64 {
    2100.0 * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3)
}

/// A square of side `side` centred on the origin in z = 0, split into n × n cells of two
/// triangles (diagonals alternating, so vertices are shared by 4 or 8 triangles).
pub fn flat_grid(side: f64, n: usize) -> TriangleMesh {
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push(Vector3::new(
                side * (i as f64 / n as f64 - 0.5),
                side * (j as f64 / n as f64 - 0.5),
                0.0,
            ));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            if (i + j) % 2 == 0 {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                t.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                t.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    TriangleMesh::new("flat_grid", v, t).unwrap()
}
