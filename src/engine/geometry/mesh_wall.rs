//! A triangle mesh as a `World` wall ([`crate::engine::walls::WallShape::Mesh`]): the mesh, its own
//! deformation in the body frame (the sandfish travelling wave), the rigid placement accumulated
//! from the wall's [`crate::engine::walls::WallMotion`], the triangle grid, and per-triangle forces of the
//! last force pass for pressure recording.
//!
//! World position of a vertex: x = R (deformed body-frame vertex at t) + T, with R, T the rigid
//! placement. The wall velocity at a contact point is the rigid part (added by `World` from the
//! `WallMotion`) plus R times the deformation velocity interpolated over the triangle, which this
//! module reports as the surface velocity.

use super::mesh::TriangleMesh;
use super::mesh_contact::{MeshContact, MeshContactScratch, WallVelocity, sphere_mesh_contacts};
use super::motion::Motion;
use super::sphere_triangle::SphereState;
use super::triangle_grid::TriangleGrid;
use crate::Result;
use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

/// A mesh wall. Build with [`MeshWall::new`], place it in a `World` with
/// [`crate::engine::walls::WallShape::mesh`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshWall {
    mesh: TriangleMesh,
    body_reference: Vec<Vector3<f64>>,
    deformation: Motion,
    rotation: Rotation3<f64>,
    translation: Vector3<f64>,
    time_s: f64,
    grid: Option<TriangleGrid>,
    deformation_velocity: WallVelocity,
    positions: Vec<Vector3<f64>>,
    #[serde(skip)]
    scratch: MeshContactScratch,
    /// Contacts of the current query (cleared before each use, so not checkpoint state).
    #[serde(skip)]
    contacts: Vec<MeshContact>,
    triangle_force: Vec<Vector3<f64>>,
}

impl MeshWall {
    /// A wall from `mesh` (its vertices are the body frame and the placement at t = 0) with a
    /// body-frame `deformation` ([`Motion::Fixed`] for a rigid tool; rigid translation and
    /// rotation are better given as the wall's `WallMotion`, which also carries the torque
    /// reference point).
    pub fn new(mesh: TriangleMesh, deformation: Motion) -> Result<Self> {
        Self::placed(mesh, deformation, Rotation3::identity(), Vector3::zeros())
    }

    /// A wall whose body frame is `mesh`'s coordinates (where `deformation` acts, e.g. the
    /// travelling wave along the body's x), placed in the world at x = R b + T.
    pub fn placed(
        mesh: TriangleMesh,
        deformation: Motion,
        rotation: Rotation3<f64>,
        translation: Vector3<f64>,
    ) -> Result<Self> {
        deformation.validate()?;
        let body_reference = mesh.vertices().to_vec();
        let n_tri = mesh.triangles().len();
        let mut w = MeshWall {
            positions: body_reference.clone(),
            body_reference,
            mesh,
            deformation,
            rotation,
            translation,
            time_s: 0.0,
            grid: None,
            deformation_velocity: WallVelocity::at_rest(),
            scratch: MeshContactScratch::default(),
            contacts: Vec::new(),
            triangle_force: vec![Vector3::zeros(); n_tri],
        };
        if !matches!(deformation, Motion::Fixed)
            || rotation != Rotation3::identity()
            || translation != Vector3::zeros()
        {
            w.place()?;
        }
        Ok(w)
    }

    /// Whether the mesh changes shape or moves by itself (so it must be advanced every step even
    /// when its `WallMotion` is at rest).
    pub fn moves_by_itself(&self) -> bool {
        !matches!(self.deformation, Motion::Fixed)
    }

    /// An upper bound on the speed of any point of the mesh (m/s): the largest vertex speed
    /// under the rigid `motion` plus the largest deformation speed (points inside a triangle
    /// move with a convex combination of its vertices' velocities, so vertices bound them).
    pub fn max_vertex_speed(&self, motion: &crate::engine::walls::WallMotion) -> f64 {
        let rigid = self
            .positions
            .iter()
            .map(|x| motion.velocity_at(x).norm())
            .fold(0.0, f64::max);
        let deformation = match &self.deformation_velocity {
            WallVelocity::PerVertex(v) => v.iter().map(|u| u.norm()).fold(0.0, f64::max),
            WallVelocity::Rigid {
                linear,
                angular,
                origin,
            } => self
                .positions
                .iter()
                .map(|x| (linear + angular.cross(&(x - origin))).norm())
                .fold(0.0, f64::max),
        };
        rigid + deformation
    }

    /// The mesh in its current world placement.
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }

    /// Time of the deformation (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Force on each triangle during the last force pass (N), indexed like the triangles.
    pub fn triangle_forces(&self) -> &[Vector3<f64>] {
        &self.triangle_force
    }

    /// Contacts of a sphere (centre, radius) within `max_gap` (m), as
    /// (triangle, normal, overlap, surface velocity) — the triangle holding the closest point is
    /// the contact's feature key.
    pub fn sphere_contacts(
        &mut self,
        centre: &Vector3<f64>,
        radius: f64,
        max_gap: f64,
        emit: &mut impl FnMut(u32, Vector3<f64>, f64, Vector3<f64>),
    ) {
        let need = radius + max_gap;
        let stale = self.grid.as_ref().is_none_or(|g| g.reach() < need);
        if stale {
            // Sized with a factor 1.25 so spheres up to 1.25 × the first one seen do not
            // re-bin (a size distribution re-bins once per larger class at most); the skin
            // (need/4) sets how far the mesh may move before re-binning. Both enter the
            // candidate region (2.5 × (reach + skin) per axis), so a tight grid is cheaper per
            // query than the rare re-bins it causes. Positive by construction (radius > 0),
            // so the build cannot fail.
            self.grid = TriangleGrid::build(&self.mesh, 1.25 * need, 0.25 * need).ok();
        }
        let Some(grid) = self.grid.as_ref() else {
            return;
        };
        let sphere = SphereState {
            centre: *centre,
            radius,
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        };
        self.contacts.clear();
        sphere_mesh_contacts(
            &self.mesh,
            grid,
            &self.deformation_velocity,
            &sphere,
            max_gap,
            &mut self.scratch,
            &mut self.contacts,
        );
        for c in &self.contacts {
            emit(
                c.triangle,
                c.geometry.normal,
                c.geometry.overlap,
                c.wall_velocity,
            );
        }
    }

    /// Whether a contact's history on triangle `old` may pass to a new contact on triangle
    /// `new` (same or adjacent coplanar patch): the sphere moved across a shared edge or vertex.
    pub fn history_may_pass(&self, old: u32, new: u32) -> bool {
        let n = self.mesh.triangles().len() as u32;
        old < n
            && new < n
            && self.mesh.patches_adjacent(
                self.mesh.patch_of_triangle(old as usize),
                self.mesh.patch_of_triangle(new as usize),
            )
    }

    /// Start a force pass: zero the per-triangle forces.
    pub fn begin_force_pass(&mut self) {
        self.triangle_force
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
    }

    /// Credit a contact's force on the wall (N) to `triangle`.
    pub fn record_force(&mut self, triangle: u32, force_on_wall: &Vector3<f64>) {
        if let Some(f) = self.triangle_force.get_mut(triangle as usize) {
            *f += force_on_wall;
        }
    }

    /// Advance by `dt`: compose the rigid step x → pivot + R_step (x − pivot) + shift with the
    /// placement, advance the deformation clock, move the vertices and re-bin if needed.
    pub fn advance(
        &mut self,
        rotation_step: &Rotation3<f64>,
        pivot: &Vector3<f64>,
        shift: &Vector3<f64>,
        dt: f64,
    ) {
        self.rotation = rotation_step * self.rotation;
        self.translation = pivot + rotation_step * (self.translation - pivot) + shift;
        self.time_s += dt;
        // Vertex count matches by construction, so placing cannot fail.
        let _ = self.place();
    }

    /// Put the vertices at R·deformed(t) + T and refresh the deformation velocities.
    fn place(&mut self) -> Result<()> {
        let (r, t, time) = (self.rotation, self.translation, self.time_s);
        for (p, b) in self.positions.iter_mut().zip(&self.body_reference) {
            *p = r * self.deformation.position(b, time) + t;
        }
        if self.deformation.is_rigid() {
            self.mesh.set_vertices_rigid(&self.positions)?;
        } else {
            self.mesh.set_vertices(&self.positions)?;
        }
        if !matches!(self.deformation, Motion::Fixed) {
            let mut v =
                match std::mem::replace(&mut self.deformation_velocity, WallVelocity::at_rest()) {
                    WallVelocity::PerVertex(v) => v,
                    WallVelocity::Rigid { .. } => Vec::with_capacity(self.body_reference.len()),
                };
            v.clear();
            v.extend(
                self.body_reference
                    .iter()
                    .map(|b| r * self.deformation.velocity(b, time)),
            );
            self.deformation_velocity = WallVelocity::PerVertex(v);
        }
        if let Some(g) = self.grid.as_mut() {
            g.update(&self.mesh);
        }
        Ok(())
    }
}
