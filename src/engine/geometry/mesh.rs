//! Triangle meshes used as walls: vertices, triangles, face normals, edge/vertex topology and the
//! coplanar *patches* that make a flat surface meshed into many triangles act as one plane.
//! Contact rule and its derivation: `docs/geometry.md` ("Coplanar patches").

use crate::{Result, SandfishError};
use nalgebra::{Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// Two faces sharing an edge are coplanar (same patch) when the angle between their normals is
/// below this bound (rad). Generated shapes are either exactly flat (angle 0 up to round-off,
/// ~1e-16) or bent by at least ~0.05 rad (a 128-segment cylinder), so the bound separates them
/// by ten orders of magnitude.
pub const COPLANAR_ANGLE_RAD: f64 = 1e-6;

/// Marker for "no triangle" in [`Edge::triangles`] (a boundary edge has one triangle).
pub const NO_TRIANGLE: u32 = u32::MAX;

/// An edge of the mesh with the (at most two) triangles that share it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// Vertex indices, smaller first.
    pub vertices: [u32; 2],
    /// Adjacent triangles; the second is [`NO_TRIANGLE`] for a boundary edge.
    pub triangles: [u32; 2],
    /// True when both triangles exist and lie in the same coplanar patch: the edge is not a
    /// geometric feature and contacts on it are resolved against the patch plane.
    pub flat: bool,
}

/// A triangle mesh wall. Vertices are in metres in the world frame (the current configuration);
/// [`TriangleMesh::set_vertices`] moves them and refreshes normals and patch planes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriangleMesh {
    /// Name used in error messages (file name or generated shape name).
    name: String,
    vertices: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vector3<f64>>,
    edges: Vec<Edge>,
    /// Edge ids of each triangle: (v0,v1), (v1,v2), (v2,v0).
    triangle_edges: Vec<[u32; 3]>,
    /// CSR list of triangles incident to each vertex.
    vertex_triangle_start: Vec<u32>,
    vertex_triangle_list: Vec<u32>,
    /// True when every edge incident to the vertex is flat (the vertex is interior to one patch).
    vertex_flat: Vec<bool>,
    patch_of_triangle: Vec<u32>,
    patch_normal: Vec<Vector3<f64>>,
    patch_offset: Vec<f64>,
    /// Sorted pairs (p, q), p < q, of patches sharing an edge or a vertex.
    patch_neighbours: Vec<(u32, u32)>,
    /// Reused buffers of [`TriangleMesh::build_patches`] and the patch planes, so a deforming
    /// mesh re-derives its patches every step without allocating.
    #[serde(skip)]
    scratch_parent: Vec<u32>,
    #[serde(skip)]
    scratch_root: Vec<u32>,
    #[serde(skip)]
    scratch_area: Vec<f64>,
}

impl TriangleMesh {
    /// Build and validate a mesh. `name` appears in every error (a file name for imports).
    ///
    /// Errors: an empty mesh, a vertex index out of range, a non-finite coordinate, a degenerate
    /// face (repeated vertex or area below 1e-12 of the squared bounding-box diagonal) or an edge
    /// shared by more than two faces, each naming the face or edge.
    pub fn new(
        name: impl Into<String>,
        vertices: Vec<Vector3<f64>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Self> {
        let name = name.into();
        let format_err = |message: String| SandfishError::Format {
            path: name.clone(),
            message,
        };
        if triangles.is_empty() {
            return Err(format_err("mesh has no faces".into()));
        }
        for (i, v) in vertices.iter().enumerate() {
            if !v.iter().all(|c| c.is_finite()) {
                return Err(format_err(format!(
                    "vertex {i} has a non-finite coordinate {v:?}"
                )));
            }
        }
        let diag2 = bounding_box(&vertices)
            .map(|(lo, hi)| (hi - lo).norm_squared())
            .unwrap_or(0.0);
        for (f, t) in triangles.iter().enumerate() {
            if t.iter().any(|&v| v as usize >= vertices.len()) {
                return Err(format_err(format!(
                    "face {f} refers to vertex {:?} but the mesh has {} vertices",
                    t,
                    vertices.len()
                )));
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(format_err(format!(
                    "face {f} is degenerate: repeated vertex {t:?}"
                )));
            }
            let twice_area = face_cross(&vertices, t).norm();
            // Relative bound: a face whose area is 1e-12 of the mesh's squared size is a sliver
            // that no sphere can resolve and whose normal is dominated by round-off.
            if twice_area <= 1e-12 * diag2 {
                return Err(format_err(format!(
                    "face {f} is degenerate: area {:.3e} m² (vertices {:?})",
                    0.5 * twice_area,
                    t
                )));
            }
        }
        let mut mesh = TriangleMesh {
            name,
            vertices,
            triangles,
            normals: Vec::new(),
            edges: Vec::new(),
            triangle_edges: Vec::new(),
            vertex_triangle_start: Vec::new(),
            vertex_triangle_list: Vec::new(),
            vertex_flat: Vec::new(),
            patch_of_triangle: Vec::new(),
            patch_normal: Vec::new(),
            patch_offset: Vec::new(),
            patch_neighbours: Vec::new(),
            scratch_parent: Vec::new(),
            scratch_root: Vec::new(),
            scratch_area: Vec::new(),
        };
        mesh.build_topology()?;
        mesh.refresh_normals();
        mesh.build_patches();
        Ok(mesh)
    }

    fn build_topology(&mut self) -> Result<()> {
        // Edges: sort (min, max, triangle, local edge) so grouping is deterministic (no hashing).
        let mut half: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(3 * self.triangles.len());
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                half.push((a.min(b), a.max(b), t as u32, k as u8));
            }
        }
        half.sort_unstable();
        self.triangle_edges = vec![[0; 3]; self.triangles.len()];
        let mut i = 0;
        while i < half.len() {
            let mut j = i + 1;
            while j < half.len() && half[j].0 == half[i].0 && half[j].1 == half[i].1 {
                j += 1;
            }
            if j - i > 2 {
                return Err(SandfishError::Format {
                    path: self.name.clone(),
                    message: format!(
                        "edge ({}, {}) is shared by {} faces (faces {:?}); a wall mesh must be \
                         a manifold surface",
                        half[i].0,
                        half[i].1,
                        j - i,
                        half[i..j].iter().map(|h| h.2).collect::<Vec<_>>()
                    ),
                });
            }
            let id = self.edges.len() as u32;
            let second = if j - i == 2 {
                half[i + 1].2
            } else {
                NO_TRIANGLE
            };
            self.edges.push(Edge {
                vertices: [half[i].0, half[i].1],
                triangles: [half[i].2, second],
                flat: false,
            });
            for h in &half[i..j] {
                self.triangle_edges[h.2 as usize][h.3 as usize] = id;
            }
            i = j;
        }
        // Vertex → triangles (CSR).
        let nv = self.vertices.len();
        let mut count = vec![0u32; nv + 1];
        for tri in &self.triangles {
            for &v in tri {
                count[v as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            count[v + 1] += count[v];
        }
        let mut fill = count.clone();
        let mut list = vec![0u32; count[nv] as usize];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &v in tri {
                list[fill[v as usize] as usize] = t as u32;
                fill[v as usize] += 1;
            }
        }
        self.vertex_triangle_start = count;
        self.vertex_triangle_list = list;
        Ok(())
    }

    fn refresh_normals(&mut self) {
        self.normals.clear();
        for tri in &self.triangles {
            // Non-zero by validation; a moved mesh keeps its areas (rigid) or is re-validated.
            self.normals
                .push(face_cross(&self.vertices, tri).normalize());
        }
    }

    /// Group triangles into coplanar patches (union–find over edges whose two faces have
    /// parallel normals), then mark flat edges and vertices and compute each patch's plane.
    fn build_patches(&mut self) {
        let nt = self.triangles.len();
        let mut parent = std::mem::take(&mut self.scratch_parent);
        parent.clear();
        parent.extend(0..nt as u32);
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                parent[x as usize] = parent[parent[x as usize] as usize];
                x = parent[x as usize];
            }
            x
        }
        let cos_tol = COPLANAR_ANGLE_RAD.cos();
        for e in &mut self.edges {
            e.flat = false;
            if e.triangles[1] == NO_TRIANGLE {
                continue;
            }
            let (a, b) = (e.triangles[0], e.triangles[1]);
            if self.normals[a as usize].dot(&self.normals[b as usize]) >= cos_tol {
                e.flat = true;
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                // Root is the smaller index, so patch numbering follows triangle order.
                if ra != rb {
                    parent[ra.max(rb) as usize] = ra.min(rb);
                }
            }
        }
        // Number patches in order of their first triangle.
        let mut patch_of_root = std::mem::take(&mut self.scratch_root);
        patch_of_root.clear();
        patch_of_root.resize(nt, u32::MAX);
        self.patch_of_triangle.clear();
        self.patch_of_triangle.resize(nt, 0);
        let mut n_patches = 0u32;
        for t in 0..nt {
            let r = find(&mut parent, t as u32) as usize;
            if patch_of_root[r] == u32::MAX {
                patch_of_root[r] = n_patches;
                n_patches += 1;
            }
            self.patch_of_triangle[t] = patch_of_root[r];
        }
        // A flat edge joins two faces of one patch by construction; a vertex is flat when all
        // its incident edges are flat (it lies inside one patch, not on its rim).
        self.scratch_parent = parent;
        self.scratch_root = patch_of_root;
        self.vertex_flat.clear();
        self.vertex_flat.resize(self.vertices.len(), true);
        for e in &self.edges {
            if !e.flat {
                self.vertex_flat[e.vertices[0] as usize] = false;
                self.vertex_flat[e.vertices[1] as usize] = false;
            }
        }
        self.refresh_patch_planes();
        // Patch adjacency through shared vertices (covers shared edges too).
        let mut pairs = std::mem::take(&mut self.patch_neighbours);
        pairs.clear();
        for v in 0..self.vertices.len() {
            let tris = self.vertex_triangles(v as u32);
            for (k, &a) in tris.iter().enumerate() {
                for &b in &tris[k + 1..] {
                    let (p, q) = (
                        self.patch_of_triangle[a as usize],
                        self.patch_of_triangle[b as usize],
                    );
                    if p != q {
                        pairs.push((p.min(q), p.max(q)));
                    }
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        self.patch_neighbours = pairs;
    }

    /// Each patch's plane: the area-weighted mean normal of its faces (exact for axis-aligned
    /// flat meshes) and the offset n·x averaged over the faces' centroids.
    fn refresh_patch_planes(&mut self) {
        let np = self
            .patch_of_triangle
            .iter()
            .map(|&p| p as usize + 1)
            .max()
            .unwrap_or(0);
        self.patch_normal.clear();
        self.patch_normal.resize(np, Vector3::zeros());
        self.patch_offset.clear();
        self.patch_offset.resize(np, 0.0);
        let mut area = std::mem::take(&mut self.scratch_area);
        area.clear();
        area.resize(np, 0.0);
        for (t, tri) in self.triangles.iter().enumerate() {
            let p = self.patch_of_triangle[t] as usize;
            self.patch_normal[p] += face_cross(&self.vertices, tri);
        }
        for n in &mut self.patch_normal {
            // Faces of a patch have parallel normals, so the sum cannot vanish.
            *n = n.normalize();
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            let p = self.patch_of_triangle[t] as usize;
            let a = 0.5 * face_cross(&self.vertices, tri).norm();
            let centroid = (self.vertices[tri[0] as usize]
                + self.vertices[tri[1] as usize]
                + self.vertices[tri[2] as usize])
                / 3.0;
            self.patch_offset[p] += a * self.patch_normal[p].dot(&centroid);
            area[p] += a;
        }
        for (o, a) in self.patch_offset.iter_mut().zip(&area) {
            *o /= a;
        }
        self.scratch_area = area;
    }

    /// Replace the vertex positions (same topology), e.g. after a prescribed motion, and refresh
    /// normals, patches and patch planes. A motion that deforms the mesh may split or merge
    /// patches; the patch numbering then changes, which is why history is carried by adjacency
    /// (see `docs/geometry.md`).
    pub fn set_vertices(&mut self, vertices: &[Vector3<f64>]) -> Result<()> {
        if vertices.len() != self.vertices.len() {
            return Err(SandfishError::invalid(
                format!("{}.vertices", self.name),
                vertices.len(),
                format!(
                    "exactly {} vertices (the mesh's topology)",
                    self.vertices.len()
                ),
            ));
        }
        self.vertices.copy_from_slice(vertices);
        self.refresh_normals();
        self.build_patches();
        Ok(())
    }

    /// Replace the vertex positions after a *rigid* motion (same shape): normals and patch planes
    /// are refreshed, the patch partition is kept (a rigid motion cannot change coplanarity).
    pub fn set_vertices_rigid(&mut self, vertices: &[Vector3<f64>]) -> Result<()> {
        if vertices.len() != self.vertices.len() {
            return Err(SandfishError::invalid(
                format!("{}.vertices", self.name),
                vertices.len(),
                format!(
                    "exactly {} vertices (the mesh's topology)",
                    self.vertices.len()
                ),
            ));
        }
        self.vertices.copy_from_slice(vertices);
        self.refresh_normals();
        self.refresh_patch_planes();
        Ok(())
    }

    /// Rigidly move the mesh in place: x → R x + t. Patches are unchanged by a rigid motion;
    /// only their planes move.
    pub fn transform(&mut self, rotation: &Rotation3<f64>, translation: &Vector3<f64>) {
        for v in &mut self.vertices {
            *v = rotation * *v + translation;
        }
        self.refresh_normals();
        self.refresh_patch_planes();
    }

    /// Translate the mesh by `offset` (m).
    pub fn translate(&mut self, offset: &Vector3<f64>) {
        self.transform(&Rotation3::identity(), offset);
    }

    /// Rotate the mesh by `angle_rad` about the axis through `point` with direction `axis`.
    pub fn rotate_about(
        &mut self,
        point: &Vector3<f64>,
        axis: &Unit<Vector3<f64>>,
        angle_rad: f64,
    ) {
        let r = Rotation3::from_axis_angle(axis, angle_rad);
        let t = point - r * point;
        self.transform(&r, &t);
    }

    /// Append another mesh (disjoint vertex sets) and rebuild the topology.
    pub fn merged(&self, other: &TriangleMesh) -> Result<TriangleMesh> {
        let offset = self.vertices.len() as u32;
        let mut vertices = self.vertices.clone();
        vertices.extend_from_slice(&other.vertices);
        let mut triangles = self.triangles.clone();
        triangles.extend(other.triangles.iter().map(|t| t.map(|v| v + offset)));
        TriangleMesh::new(self.name.clone(), vertices, triangles)
    }

    /// Name used in messages.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Vertex positions (m).
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }
    /// Triangles as vertex index triples (counter-clockwise seen from the normal's side).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    /// Unit normal of triangle `t` (right-hand rule on its vertex order).
    pub fn normal(&self, t: usize) -> Vector3<f64> {
        self.normals[t]
    }
    /// Unit normals of all triangles.
    pub fn normals(&self) -> &[Vector3<f64>] {
        &self.normals
    }
    /// The three vertex positions of triangle `t`.
    pub fn triangle_vertices(&self, t: usize) -> [Vector3<f64>; 3] {
        self.triangles[t].map(|v| self.vertices[v as usize])
    }
    /// Area of triangle `t` (m²).
    pub fn triangle_area(&self, t: usize) -> f64 {
        0.5 * face_cross(&self.vertices, &self.triangles[t]).norm()
    }
    /// Total area (m²).
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.triangle_area(t))
            .sum()
    }
    /// All edges with their adjacent triangles.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }
    /// Edge ids of triangle `t`: (v0,v1), (v1,v2), (v2,v0).
    pub fn triangle_edges(&self, t: usize) -> [u32; 3] {
        self.triangle_edges[t]
    }
    /// Triangles incident to vertex `v`.
    pub fn vertex_triangles(&self, v: u32) -> &[u32] {
        let s = self.vertex_triangle_start[v as usize] as usize;
        let e = self.vertex_triangle_start[v as usize + 1] as usize;
        &self.vertex_triangle_list[s..e]
    }
    /// Whether vertex `v` lies inside one coplanar patch (all its edges flat).
    pub fn vertex_is_flat(&self, v: u32) -> bool {
        self.vertex_flat[v as usize]
    }
    /// Coplanar patch of triangle `t`.
    pub fn patch_of_triangle(&self, t: usize) -> u32 {
        self.patch_of_triangle[t]
    }
    /// Number of coplanar patches.
    pub fn patch_count(&self) -> usize {
        self.patch_normal.len()
    }
    /// Plane of patch `p`: unit normal n and offset d with n·x = d on the plane.
    pub fn patch_plane(&self, p: u32) -> (Vector3<f64>, f64) {
        (self.patch_normal[p as usize], self.patch_offset[p as usize])
    }
    /// Whether patches `p` and `q` share an edge or a vertex (or are the same patch).
    pub fn patches_adjacent(&self, p: u32, q: u32) -> bool {
        p == q
            || self
                .patch_neighbours
                .binary_search(&(p.min(q), p.max(q)))
                .is_ok()
    }
    /// Axis-aligned bounding box (min, max) of the vertices.
    pub fn bounding_box(&self) -> (Vector3<f64>, Vector3<f64>) {
        // A validated mesh has at least one face, hence vertices.
        bounding_box(&self.vertices).unwrap_or((Vector3::zeros(), Vector3::zeros()))
    }
    /// Number of boundary edges (0 for a closed surface).
    pub fn boundary_edge_count(&self) -> usize {
        self.edges
            .iter()
            .filter(|e| e.triangles[1] == NO_TRIANGLE)
            .count()
    }
    /// Enclosed volume (m³) by the divergence theorem; meaningful for closed, outward-oriented
    /// surfaces only.
    pub fn enclosed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| self.vertices[v as usize]);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }
}

/// (v1 − v0) × (v2 − v0): twice the area times the unit normal.
fn face_cross(vertices: &[Vector3<f64>], tri: &[u32; 3]) -> Vector3<f64> {
    let [a, b, c] = tri.map(|v| vertices[v as usize]);
    (b - a).cross(&(c - a))
}

fn bounding_box(vertices: &[Vector3<f64>]) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let first = *vertices.first()?;
    Some(
        vertices
            .iter()
            .fold((first, first), |(lo, hi), v| (lo.inf(v), hi.sup(v))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square in z = 0 split into 2·n² triangles.
    pub(crate) fn grid(n: u32) -> TriangleMesh {
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                v.push(Vector3::new(i as f64 / n as f64, j as f64 / n as f64, 0.0));
            }
        }
        let mut t = Vec::new();
        let id = |i: u32, j: u32| j * (n + 1) + i;
        for j in 0..n {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        TriangleMesh::new("grid", v, t).unwrap()
    }

    #[test]
    fn flat_grid_is_one_patch_with_exact_plane() {
        let m = grid(4);
        assert_eq!(m.patch_count(), 1);
        let (n, d) = m.patch_plane(0);
        // Axis-aligned edges give an exactly representable normal and offset.
        assert_eq!(n, Vector3::z());
        assert_eq!(d, 0.0);
        // 5×5 vertices, the inner 3×3 are flat.
        assert_eq!((0..25).filter(|&v| m.vertex_is_flat(v)).count(), 9);
        // Area 1 m² to round-off (32 triangles summed).
        assert!((m.area() - 1.0).abs() < 1e-14);
        assert_eq!(m.boundary_edge_count(), 16);
    }

    #[test]
    fn degenerate_face_is_named() {
        let v = vec![
            Vector3::zeros(),
            Vector3::x(),
            Vector3::y(),
            2.0 * Vector3::x(),
        ];
        let err = TriangleMesh::new("part.stl", v, vec![[0, 1, 2], [0, 1, 3]]).unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("part.stl") && msg.contains("face 1"), "{msg}");
    }

    #[test]
    fn rotation_keeps_patches_and_area() {
        let mut m = grid(3);
        let axis = Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0));
        m.rotate_about(&Vector3::new(0.3, 0.1, 0.0), &axis, 0.7);
        assert_eq!(m.patch_count(), 1);
        // Rotation preserves area; 18 faces of round-off each.
        assert!((m.area() - 1.0).abs() < 1e-13);
        let (n, _) = m.patch_plane(0);
        assert!((n - Rotation3::from_axis_angle(&axis, 0.7) * Vector3::z()).norm() < 1e-14);
    }
}
