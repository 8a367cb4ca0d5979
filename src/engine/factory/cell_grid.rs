//! The uniform cell grid that answers overlap queries while a fill places particles.

use super::region::Region;
use nalgebra::Vector3;

/// Uniform cell grid over the region's bounding box for overlap queries during insertion.
/// Cell edge ≥ largest diameter, so two overlapping spheres are in the same or adjacent cells.
pub(super) struct CellGrid {
    origin: Vector3<f64>,
    cell_m: f64,
    dims: [usize; 3],
    cells: Vec<Vec<usize>>,
}

impl CellGrid {
    pub(super) fn new(region: &Region, max_diameter_m: f64, expected_particles: usize) -> Self {
        let (lo, hi) = region.bounding_box();
        let extent = hi - lo;
        // A cell no smaller than the largest diameter, and no more cells than particles, so a
        // sparse fill of a large region does not allocate a huge grid.
        let per_particle =
            (extent.x * extent.y * extent.z / expected_particles.max(1) as f64).cbrt();
        let cell_m = max_diameter_m.max(per_particle);
        let dims = [0, 1, 2].map(|a| ((extent[a] / cell_m).ceil() as usize).max(1));
        CellGrid {
            origin: lo,
            cell_m,
            dims,
            cells: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
        }
    }

    fn cell_of(&self, c: &Vector3<f64>) -> [usize; 3] {
        [0, 1, 2].map(|a| {
            let k = ((c[a] - self.origin[a]) / self.cell_m).floor();
            (k.max(0.0) as usize).min(self.dims[a] - 1)
        })
    }

    pub(super) fn insert(&mut self, c: &Vector3<f64>, index: usize) {
        let [i, j, k] = self.cell_of(c);
        let flat = (k * self.dims[1] + j) * self.dims[0] + i;
        self.cells[flat].push(index);
    }

    pub(super) fn overlaps(
        &self,
        c: &Vector3<f64>,
        r: f64,
        positions: &[Vector3<f64>],
        radii: &[f64],
    ) -> bool {
        let [i, j, k] = self.cell_of(c);
        let range = |v: usize, n: usize| v.saturating_sub(1)..=(v + 1).min(n - 1);
        for kk in range(k, self.dims[2]) {
            for jj in range(j, self.dims[1]) {
                for ii in range(i, self.dims[0]) {
                    let flat = (kk * self.dims[1] + jj) * self.dims[0] + ii;
                    for &p in &self.cells[flat] {
                        let reach = r + radii[p];
                        if (positions[p] - c).norm_squared() < reach * reach {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}
