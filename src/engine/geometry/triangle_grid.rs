//! Uniform grid of triangles for sphere–mesh neighbour search: each triangle is listed in every
//! cell its bounding box, expanded by the reach (largest radius + interaction range) plus a skin,
//! overlaps; a sphere then tests only the triangles of the one cell holding its centre. The grid
//! stays valid until some vertex has moved more than the skin since it was built, so a moving
//! mesh is re-binned every skin/v_max/dt steps, not every step. Cost per sphere: O(triangles in
//! one cell), never O(T).

use super::mesh::TriangleMesh;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Upper bound on the number of cells; the cell size grows if the mesh would need more.
const MAX_CELLS: usize = 1 << 22;

/// Triangles binned into cells. Build with [`TriangleGrid::build`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriangleGrid {
    origin: Vector3<f64>,
    cell_size: f64,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    cell_triangles: Vec<u32>,
    /// Reach + skin used to expand the triangle boxes (m).
    expansion: f64,
    skin: f64,
    /// Vertex positions when the grid was built, for the displacement test.
    built_vertices: Vec<Vector3<f64>>,
}

impl TriangleGrid {
    /// Bin `mesh` for spheres whose surface interacts up to `reach` (m) from their centre
    /// (largest radius + largest interaction gap), valid while no vertex moves more than `skin`.
    pub fn build(mesh: &TriangleMesh, reach: f64, skin: f64) -> Result<Self> {
        for (field, value) in [("reach_m", reach), ("skin_m", skin)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SandfishError::invalid(
                    format!("triangle_grid.{field}"),
                    value,
                    "a positive length in metres",
                ));
            }
        }
        let mut grid = TriangleGrid {
            origin: Vector3::zeros(),
            cell_size: 0.0,
            dims: [1; 3],
            cell_start: Vec::new(),
            cell_triangles: Vec::new(),
            expansion: reach + skin,
            skin,
            built_vertices: Vec::new(),
        };
        grid.rebuild(mesh);
        Ok(grid)
    }

    /// Re-bin the triangles at the mesh's current vertex positions.
    pub fn rebuild(&mut self, mesh: &TriangleMesh) {
        let (lo, hi) = mesh.bounding_box();
        let e = self.expansion;
        self.origin = lo - Vector3::repeat(e);
        let extent = hi - lo + Vector3::repeat(2.0 * e);
        // Cell edge e/2: a query sees the triangles within e of its cell, a region 2.5 e wide
        // per axis (3 e cells would give 4 e; the candidate set is filtered by exact distance
        // afterwards, so the cell size changes only the cost, never the contacts).
        let mut cell = 0.5 * e;
        let count = |cell: f64| extent.map(|x| ((x / cell).ceil() as usize).max(1));
        while count(cell).iter().product::<usize>() > MAX_CELLS {
            cell *= 1.5;
        }
        self.cell_size = cell;
        let d = count(cell);
        self.dims = [d.x, d.y, d.z];
        let n_cells = self.dims.iter().product::<usize>();
        // Two passes (count, fill) give a CSR list in triangle order within each cell. The
        // grid's own vectors are cleared and refilled, not reallocated: a moving mesh is
        // re-binned every few hundred steps and the grid can hold millions of cells.
        let mut cursor = vec![0u32; n_cells + 1];
        for pass in 0..2 {
            if pass == 1 {
                self.cell_start.clear();
                self.cell_start.resize(n_cells + 1, 0);
                for (c, &count) in cursor[..n_cells].iter().enumerate() {
                    self.cell_start[c + 1] = self.cell_start[c] + count;
                }
                self.cell_triangles.clear();
                self.cell_triangles
                    .resize(self.cell_start[n_cells] as usize, 0);
                // The counts are spent: the same buffer becomes each cell's fill position.
                cursor.copy_from_slice(&self.cell_start);
            }
            for t in 0..mesh.triangles().len() {
                let [a, b, c] = mesh.triangle_vertices(t);
                let tlo = a.inf(&b).inf(&c) - Vector3::repeat(e);
                let thi = a.sup(&b).sup(&c) + Vector3::repeat(e);
                let ilo = self.cell_index_clamped(&tlo);
                let ihi = self.cell_index_clamped(&thi);
                for k in ilo[2]..=ihi[2] {
                    for j in ilo[1]..=ihi[1] {
                        for i in ilo[0]..=ihi[0] {
                            let id = i + self.dims[0] * (j + self.dims[1] * k);
                            if pass == 0 {
                                cursor[id] += 1;
                            } else {
                                self.cell_triangles[cursor[id] as usize] = t as u32;
                                cursor[id] += 1;
                            }
                        }
                    }
                }
            }
        }
        self.built_vertices.clear();
        self.built_vertices.extend_from_slice(mesh.vertices());
    }

    /// Whether some vertex moved more than the skin since the grid was built.
    pub fn needs_rebuild(&self, mesh: &TriangleMesh) -> bool {
        let s2 = self.skin * self.skin;
        mesh.vertices()
            .iter()
            .zip(&self.built_vertices)
            .any(|(v, b)| (v - b).norm_squared() > s2)
    }

    /// Rebuild if needed; returns whether it did.
    pub fn update(&mut self, mesh: &TriangleMesh) -> bool {
        let stale = self.needs_rebuild(mesh);
        if stale {
            self.rebuild(mesh);
        }
        stale
    }

    /// Triangles that may lie within the reach of a sphere centred at `centre` (each once).
    pub fn candidates(&self, centre: &Vector3<f64>) -> &[u32] {
        let rel = (centre - self.origin) / self.cell_size;
        let mut idx = [0usize; 3];
        for a in 0..3 {
            if !(rel[a] >= 0.0 && rel[a] < self.dims[a] as f64) {
                return &[];
            }
            idx[a] = rel[a] as usize;
        }
        let id = idx[0] + self.dims[0] * (idx[1] + self.dims[1] * idx[2]);
        &self.cell_triangles[self.cell_start[id] as usize..self.cell_start[id + 1] as usize]
    }

    /// Reach the grid was built for (m): spheres whose radius plus interaction gap exceed it
    /// may miss triangles.
    pub fn reach(&self) -> f64 {
        self.expansion - self.skin
    }

    /// Cell edge length (m).
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    fn cell_index_clamped(&self, x: &Vector3<f64>) -> [usize; 3] {
        let mut idx = [0usize; 3];
        for a in 0..3 {
            let r = ((x[a] - self.origin[a]) / self.cell_size).floor();
            idx[a] = r.clamp(0.0, (self.dims[a] - 1) as f64) as usize;
        }
        idx
    }
}
