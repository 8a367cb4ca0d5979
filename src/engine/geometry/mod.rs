//! Walls made of triangle meshes: mesh topology and coplanar patches ([`mesh`]), sphere–triangle
//! closest points ([`sphere_triangle`]), the sphere–mesh contact rule ([`mesh_contact`]),
//! triangle binning ([`triangle_grid`]), STL files ([`stl`]), prescribed kinematics ([`motion`]),
//! force/pressure recording ([`recording`]), the paper's generated tools ([`shapes`]) and a mesh
//! as a `World` wall ([`mesh_wall`]). Scenario files give mesh walls as `[[geometry]]` entries
//! (`crate::engine::scenario`). Derivations: `docs/geometry.md`.

pub mod mesh;
pub mod mesh_contact;
pub mod mesh_wall;
pub mod motion;
pub mod recording;
pub mod shapes;
pub mod sphere_triangle;
pub mod stl;
pub mod triangle_grid;

pub use mesh::TriangleMesh;
pub use mesh_contact::{
    ContactFeature, MeshContact, MeshContactScratch, MeshHistory, WallVelocity,
    sphere_mesh_contacts,
};
pub use mesh_wall::MeshWall;
pub use sphere_triangle::SphereState;
pub use triangle_grid::TriangleGrid;
