//! Sphere–mesh contacts with the coplanar-patch rule and feature elimination.
//!
//! Rule (derivation and sources in `docs/geometry.md`, "Contact rule"):
//! 1. Candidate triangles come from the [`TriangleGrid`] cell of the sphere centre; each gives
//!    its closest point (face, edge or vertex region).
//! 2. Per coplanar patch keep only the closest triangle (ties: lower triangle index): a flat
//!    surface meshed into many triangles yields at most one candidate.
//! 3. If that closest point lies on the face, on a flat edge or on a flat vertex (interior to
//!    the patch), the contact is resolved against the *patch plane*: distance n·c − d, normal
//!    ±n. This makes a meshed plane bit-identical to the analytic plane with the same n and d.
//! 4. Otherwise the point is on a real feature (an edge between non-coplanar patches, a rim
//!    edge, a corner) and the normal runs from the closest point to the centre. Such a feature
//!    contact is dropped when another patch incident to the same edge or vertex has a contact
//!    that is closer (ties: lower patch id): the feature point then belongs to a surface
//!    already in contact (LIGGGHTS-style inactive edges, Kloss et al. 2012; the feature
//!    elimination of Su et al. 2011).

use super::mesh::{NO_TRIANGLE, TriangleMesh};
use super::sphere_triangle::{
    SphereState, TriangleFeature, closest_point_on_triangle, sphere_wall_geometry,
};
use super::triangle_grid::TriangleGrid;
use crate::engine::contact::{ContactGeometry, ContactHistory};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// How the wall moves at a point, so its velocity can enter the contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum WallVelocity {
    /// Rigid motion: v(x) = linear + angular × (x − origin).
    Rigid {
        /// Velocity of `origin` (m/s).
        linear: Vector3<f64>,
        /// Angular velocity (rad/s).
        angular: Vector3<f64>,
        /// Reference point of the rotation (m).
        origin: Vector3<f64>,
    },
    /// Deforming mesh: one velocity per vertex, interpolated linearly over each triangle.
    PerVertex(Vec<Vector3<f64>>),
}

impl WallVelocity {
    /// A wall at rest.
    pub fn at_rest() -> Self {
        WallVelocity::Rigid {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
            origin: Vector3::zeros(),
        }
    }

    /// Velocity of the wall material at `point`, which lies on triangle `tri` of `mesh` with
    /// barycentric weights `bary`.
    pub fn at(
        &self,
        mesh: &TriangleMesh,
        tri: usize,
        bary: &[f64; 3],
        point: &Vector3<f64>,
    ) -> Vector3<f64> {
        match self {
            WallVelocity::Rigid {
                linear,
                angular,
                origin,
            } => linear + angular.cross(&(point - origin)),
            WallVelocity::PerVertex(v) => {
                let t = mesh.triangles()[tri];
                v[t[0] as usize] * bary[0] + v[t[1] as usize] * bary[1] + v[t[2] as usize] * bary[2]
            }
        }
    }
}

/// Where on the mesh a contact was resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactFeature {
    /// Against the plane of a coplanar patch (face, or edge/vertex inside the patch).
    PatchPlane,
    /// Against a real edge (mesh edge id).
    Edge(u32),
    /// Against a real corner (mesh vertex id).
    Vertex(u32),
}

/// One sphere–mesh contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshContact {
    /// Shape-independent kinematics for the contact law.
    pub geometry: ContactGeometry,
    /// Coplanar patch owning the contact: the key of its history (with particle and wall).
    pub patch: u32,
    /// Triangle holding the closest point: receives the force for pressure recording.
    pub triangle: u32,
    /// Which feature resolved it.
    pub feature: ContactFeature,
    /// Velocity of the wall material at the contact point (m/s), already in `geometry`.
    pub wall_velocity: Vector3<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Candidate {
    patch: u32,
    triangle: u32,
    distance_sq: f64,
    point: Vector3<f64>,
    barycentric: [f64; 3],
    feature: TriangleFeature,
    /// Resolved distance, normal and feature (filled after per-patch selection).
    distance: f64,
    normal: Vector3<f64>,
    resolved: ContactFeature,
}

/// Reusable buffers for [`sphere_mesh_contacts`], so the per-step path does not allocate once
/// the buffers have grown to the largest candidate count.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeshContactScratch {
    candidates: Vec<Candidate>,
}

/// All contacts of `sphere` with `mesh` whose gap is below `max_gap` (m; 0 for pure Hertz, the
/// JKR range δ_c otherwise), appended to `out` in increasing patch order.
pub fn sphere_mesh_contacts(
    mesh: &TriangleMesh,
    grid: &TriangleGrid,
    wall_velocity: &WallVelocity,
    sphere: &SphereState,
    max_gap: f64,
    scratch: &mut MeshContactScratch,
    out: &mut Vec<MeshContact>,
) {
    let cands = &mut scratch.candidates;
    gather_candidates(mesh, grid, sphere, max_gap, cands);
    if cands.is_empty() {
        return;
    }
    keep_closest_per_patch(cands);
    for cand in cands.iter_mut() {
        resolve(mesh, &sphere.centre, cand);
    }
    push_surviving_contacts(mesh, wall_velocity, sphere, cands, out);
}

/// Step 1: the closest point of every grid candidate triangle within reach R + `max_gap` of
/// the centre, into `cands` (cleared first).
fn gather_candidates(
    mesh: &TriangleMesh,
    grid: &TriangleGrid,
    sphere: &SphereState,
    max_gap: f64,
    cands: &mut Vec<Candidate>,
) {
    let c = sphere.centre;
    let reach = sphere.radius + max_gap;
    let reach_sq = reach * reach;
    cands.clear();
    for &t in grid.candidates(&c) {
        let [a, b, v2] = mesh.triangle_vertices(t as usize);
        let cp = closest_point_on_triangle(&c, &a, &b, &v2);
        let distance_sq = (c - cp.point).norm_squared();
        if distance_sq < reach_sq {
            cands.push(Candidate {
                patch: mesh.patch_of_triangle(t as usize),
                triangle: t,
                distance_sq,
                point: cp.point,
                barycentric: cp.barycentric,
                feature: cp.feature,
                distance: 0.0,
                normal: Vector3::zeros(),
                resolved: ContactFeature::PatchPlane,
            });
        }
    }
}

/// Step 2: one candidate per patch, the closest (ties: lower triangle index), in patch order.
fn keep_closest_per_patch(cands: &mut Vec<Candidate>) {
    cands.sort_unstable_by(|x, y| {
        (x.patch, x.distance_sq, x.triangle)
            .partial_cmp(&(y.patch, y.distance_sq, y.triangle))
            // Distances are finite (validated mesh, finite centre), so the order is total.
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut kept = 0;
    for i in 0..cands.len() {
        if i == 0 || cands[i].patch != cands[kept - 1].patch {
            cands[kept] = cands[i];
            kept += 1;
        }
    }
    cands.truncate(kept);
}

/// Steps 3 and 4: the feature that resolves `cand`, and its distance and normal — against the
/// patch plane (distance |n·c − d|, normal ±n) or from the feature point to the centre `c`.
fn resolve(mesh: &TriangleMesh, c: &Vector3<f64>, cand: &mut Candidate) {
    let feature = resolved_feature(mesh, cand);
    cand.resolved = feature;
    let (n, d) = mesh.patch_plane(cand.patch);
    let to_centre = c - cand.point;
    let dist = cand.distance_sq.sqrt();
    match feature {
        ContactFeature::PatchPlane => {
            let signed = n.dot(c) - d;
            cand.distance = signed.abs();
            cand.normal = if signed >= 0.0 { n } else { -n };
        }
        _ if dist > 0.0 => {
            cand.distance = dist;
            cand.normal = to_centre / dist;
        }
        _ => {
            // Centre exactly on the feature: fall back to the face normal.
            cand.distance = 0.0;
            cand.normal = mesh.normal(cand.triangle as usize);
        }
    }
}

/// The patch plane for a face point or a point on a flat edge or vertex; the real edge or
/// vertex otherwise.
fn resolved_feature(mesh: &TriangleMesh, cand: &Candidate) -> ContactFeature {
    match cand.feature {
        TriangleFeature::Face => ContactFeature::PatchPlane,
        TriangleFeature::Edge(k) => {
            let e = mesh.triangle_edges(cand.triangle as usize)[k as usize];
            if mesh.edges()[e as usize].flat {
                ContactFeature::PatchPlane
            } else {
                ContactFeature::Edge(e)
            }
        }
        TriangleFeature::Vertex(k) => {
            let v = mesh.triangles()[cand.triangle as usize][k as usize];
            if mesh.vertex_is_flat(v) {
                ContactFeature::PatchPlane
            } else {
                ContactFeature::Vertex(v)
            }
        }
    }
}

/// Step 4, feature elimination: every resolved candidate becomes a [`MeshContact`] unless it is
/// a feature contact of a patch that another, closer contact touches (ties: lower patch id).
/// The contact point sits at the branch length R − δ/2 from the centre along −normal.
fn push_surviving_contacts(
    mesh: &TriangleMesh,
    wall_velocity: &WallVelocity,
    sphere: &SphereState,
    cands: &[Candidate],
    out: &mut Vec<MeshContact>,
) {
    for (i, cand) in cands.iter().enumerate() {
        if cand.resolved != ContactFeature::PatchPlane
            && cands.iter().enumerate().any(|(j, other)| {
                j != i
                    && (other.distance < cand.distance
                        || (other.distance == cand.distance && other.patch < cand.patch))
                    && feature_touches_patch(mesh, cand.resolved, other.patch)
            })
        {
            continue;
        }
        let branch_len = sphere.radius - 0.5 * (sphere.radius - cand.distance);
        let contact_point = sphere.centre - branch_len * cand.normal;
        let v_wall = wall_velocity.at(
            mesh,
            cand.triangle as usize,
            &cand.barycentric,
            &contact_point,
        );
        out.push(MeshContact {
            geometry: sphere_wall_geometry(sphere, &cand.normal, cand.distance, &v_wall),
            patch: cand.patch,
            triangle: cand.triangle,
            feature: cand.resolved,
            wall_velocity: v_wall,
        });
    }
}

/// Whether patch `p` contains the edge or vertex `feature`.
fn feature_touches_patch(mesh: &TriangleMesh, feature: ContactFeature, p: u32) -> bool {
    match feature {
        ContactFeature::PatchPlane => false,
        ContactFeature::Edge(e) => mesh.edges()[e as usize]
            .triangles
            .iter()
            .any(|&t| t != NO_TRIANGLE && mesh.patch_of_triangle(t as usize) == p),
        ContactFeature::Vertex(v) => mesh
            .vertex_triangles(v)
            .iter()
            .any(|&t| mesh.patch_of_triangle(t as usize) == p),
    }
}

/// Tangential (and JKR bond) history of sphere–mesh contacts, keyed by (particle, patch) for one
/// wall, carried across patches: a new contact on patch q inherits the history of a contact of
/// the same particle on an adjacent patch p that ended this step (the sphere rolled over the
/// shared edge or corner). Within one coplanar patch the key does not change at all, so a sphere
/// rolling over a meshed plane keeps its history exactly as on the analytic plane.
///
/// Use per step: [`MeshHistory::begin_step`], then for each particle in increasing order
/// [`MeshHistory::take`] for each of its contacts (in increasing patch order) and
/// [`MeshHistory::store`] of the updated history, then [`MeshHistory::end_step`].
#[derive(Debug, Clone, Default)]
pub struct MeshHistory {
    previous: Vec<(u32, u32, ContactHistory)>,
    current: Vec<(u32, u32, ContactHistory)>,
}

impl MeshHistory {
    /// Start a step: the last step's contacts become the previous ones.
    pub fn begin_step(&mut self) {
        self.current.clear();
    }

    /// History for the contact of `particle` on `patch`, given all patches this particle
    /// touches this step (`new_patches`, sorted). Same patch first; otherwise the lowest-numbered
    /// adjacent patch whose contact ended; otherwise a fresh history.
    pub fn take(
        &self,
        mesh: &TriangleMesh,
        particle: u32,
        patch: u32,
        new_patches: &[u32],
    ) -> ContactHistory {
        let start = self.previous.partition_point(|e| e.0 < particle);
        let end = self.previous.partition_point(|e| e.0 <= particle);
        let old = &self.previous[start..end];
        if let Ok(k) = old.binary_search_by_key(&patch, |e| e.1) {
            return old[k].2;
        }
        old.iter()
            .find(|e| new_patches.binary_search(&e.1).is_err() && mesh.patches_adjacent(e.1, patch))
            .map(|e| e.2)
            .unwrap_or_default()
    }

    /// Record the updated history of the contact of `particle` on `patch` (call in increasing
    /// (particle, patch) order).
    pub fn store(&mut self, particle: u32, patch: u32, history: ContactHistory) {
        self.current.push((particle, patch, history));
    }

    /// Finish a step: what was stored becomes the previous contacts of the next step.
    pub fn end_step(&mut self) {
        std::mem::swap(&mut self.previous, &mut self.current);
    }

    /// Number of contacts stored at the last completed step.
    pub fn len(&self) -> usize {
        self.previous.len()
    }

    /// Whether no contact was stored at the last completed step.
    pub fn is_empty(&self) -> bool {
        self.previous.is_empty()
    }
}
