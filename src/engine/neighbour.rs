//! Neighbour search: a linked-cell grid filled by counting sort, and Verlet candidate-pair lists
//! rebuilt when any particle has moved more than half the skin. Derivation and measurements:
//! `docs/neighbour-search.md`; tests: `tests/properties.rs` (rebuild-survival) and the unit tests
//! below (grid pairs equal the brute-force pairs on random sets).
//!
//! Each candidate pair is listed once, under the particle with the smaller stable id (its
//! *owner*), and each owner's partners are sorted by stable id: the pair order depends only on
//! particle ids and which pairs are near, which makes force sums reproducible bit for bit.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::error::{Result, SandfishError};
use crate::engine::particles::Particles;

/// Largest number of cells the grid allocates; coarser cells are used beyond it.
const MAX_CELLS: usize = 1 << 24;

/// Uniform grid of cubic cells over the world box; particles outside the box are binned into
/// the nearest boundary cell, which keeps every near pair in the same or adjacent cells.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CellGrid {
    origin: Vector3<f64>,
    cell_size: f64,
    inv_cell_size: f64,
    dims: [usize; 3],
    /// `cell_start[c]..cell_start[c + 1]` indexes `cell_particles` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle slots in cell order (counting sort, ascending slot within a cell).
    cell_particles: Vec<u32>,
    /// Cell of each particle slot.
    cell_of: Vec<u32>,
    /// Cells in Morton (Z-curve) order, for a cache-friendly particle order.
    cells_by_morton: Vec<u32>,
}

impl CellGrid {
    /// A grid covering `[min, max]` with cells of edge at least `min_cell_size_m`.
    pub fn new(min: Vector3<f64>, max: Vector3<f64>, min_cell_size_m: f64) -> Result<Self> {
        if !(min_cell_size_m.is_finite() && min_cell_size_m > 0.0) {
            return Err(SandfishError::invalid(
                "neighbour.cell_size_m",
                min_cell_size_m,
                "finite and > 0",
            ));
        }
        let extent = max - min;
        if !extent.iter().all(|e| e.is_finite() && *e > 0.0) {
            return Err(SandfishError::invalid(
                "world.domain",
                format!("min {min:?} max {max:?}"),
                "finite, max > min on every axis",
            ));
        }
        let mut cell_size = min_cell_size_m;
        let dims = loop {
            let d = [0, 1, 2].map(|k| ((extent[k] / cell_size).floor() as usize).max(1));
            if d[0].saturating_mul(d[1]).saturating_mul(d[2]) <= MAX_CELLS {
                break d;
            }
            cell_size *= 2.0;
        };
        // Stretch cells to tile the box exactly: each edge is extent/dims >= cell_size.
        let cell_size = (0..3)
            .map(|k| extent[k] / dims[k] as f64)
            .fold(f64::INFINITY, f64::min);
        let n_cells = dims[0] * dims[1] * dims[2];
        let mut cells_by_morton: Vec<u32> = (0..n_cells as u32).collect();
        cells_by_morton.sort_unstable_by_key(|&c| {
            let c = c as usize;
            let (x, y, z) = (
                c % dims[0],
                (c / dims[0]) % dims[1],
                c / (dims[0] * dims[1]),
            );
            morton_key(x as u64, y as u64, z as u64)
        });
        Ok(CellGrid {
            origin: min,
            cell_size,
            inv_cell_size: 1.0 / cell_size,
            dims,
            cell_start: vec![0; n_cells + 1],
            cell_particles: Vec::new(),
            cell_of: Vec::new(),
            cells_by_morton,
        })
    }

    /// Edge length of a cell (m): no smaller than requested.
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// Number of cells along x, y, z.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Integer cell coordinates of a point, clamped into the grid.
    fn coords(&self, x: &Vector3<f64>) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            let c = ((x[k] - self.origin[k]) * self.inv_cell_size).floor();
            // `as usize` saturates NaN and negatives to 0; the min clamps the top.
            (c.max(0.0) as usize).min(self.dims[k] - 1)
        })
    }

    fn linear(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Bins all particles by counting sort, reusing the buffers.
    pub fn bin(&mut self, positions: &[Vector3<f64>]) {
        let n = positions.len();
        self.cell_of.clear();
        for x in positions {
            let c = self.linear(self.coords(x));
            self.cell_of.push(c as u32);
        }
        self.cell_start.iter_mut().for_each(|s| *s = 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 1..self.cell_start.len() {
            self.cell_start[c] += self.cell_start[c - 1];
        }
        self.cell_particles.clear();
        self.cell_particles.resize(n, 0);
        // Fill using cell_start as running cursors, then shift back.
        for (slot, &c) in self.cell_of.iter().enumerate() {
            let cursor = &mut self.cell_start[c as usize];
            self.cell_particles[*cursor as usize] = slot as u32;
            *cursor += 1;
        }
        for c in (1..self.cell_start.len()).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Particle slots ordered by cell along a Morton (Z-order) curve (valid after
    /// [`CellGrid::bin`]): cells near in space are near in the order along all three axes, so
    /// the 27-cell neighbourhood of a particle stays within a small window of memory. (Plain
    /// row-major cell order puts the cells above and below a whole layer of cells away.)
    pub fn locality_order(&self, order: &mut Vec<u32>) {
        order.clear();
        for &c in &self.cells_by_morton {
            let c = c as usize;
            let cell = self.cell_start[c] as usize..self.cell_start[c + 1] as usize;
            order.extend_from_slice(&self.cell_particles[cell]);
        }
    }

    /// Calls `visit(q)` for every particle slot in the 27 cells around `x` (itself included).
    fn for_each_near(&self, x: &Vector3<f64>, mut visit: impl FnMut(usize)) {
        let c = self.coords(x);
        let lo = c.map(|k| k.saturating_sub(1));
        let hi = [0, 1, 2].map(|k| (c[k] + 1).min(self.dims[k] - 1));
        for cz in lo[2]..=hi[2] {
            for cy in lo[1]..=hi[1] {
                let row = self.linear([lo[0], cy, cz]);
                let row_end = self.linear([hi[0], cy, cz]);
                // Cells lo[0]..=hi[0] of one row are contiguous: one range in cell_particles.
                let begin = self.cell_start[row] as usize;
                let end = self.cell_start[row_end + 1] as usize;
                for &q in &self.cell_particles[begin..end] {
                    visit(q as usize);
                }
            }
        }
    }
}

/// Interleaves the bits of three cell coordinates (each below 2²¹) into a Morton key.
fn morton_key(x: u64, y: u64, z: u64) -> u64 {
    let spread = |mut v: u64| {
        v &= 0x1F_FFFF;
        v = (v | (v << 32)) & 0x1F_0000_0000_FFFF;
        v = (v | (v << 16)) & 0x1F_0000_FF00_00FF;
        v = (v | (v << 8)) & 0x100F_00F0_0F00_F00F;
        v = (v | (v << 4)) & 0x10C3_0C30_C30C_30C3;
        v = (v | (v << 2)) & 0x1249_2492_4924_9249;
        v
    };
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

/// Verlet candidate-pair lists in compressed rows: the partners of owner slot `p` are
/// `partner[start[p]..start[p + 1]]`, sorted by stable id, each with a larger stable id than `p`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct NeighbourList {
    /// Row starts, one per particle slot plus one.
    pub start: Vec<u32>,
    /// Partner slots.
    pub partner: Vec<u32>,
    /// Positions at the last build, for the skin criterion.
    reference_position: Vec<Vector3<f64>>,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighbourList {
    /// An empty list.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether any particle moved more than `skin/2` since the last build (or none was made).
    pub fn needs_rebuild(&self, positions: &[Vector3<f64>], skin_m: f64) -> bool {
        if self.reference_position.len() != positions.len() || self.builds == 0 {
            return true;
        }
        let limit = 0.25 * skin_m * skin_m;
        positions
            .iter()
            .zip(&self.reference_position)
            .any(|(x, x0)| (x - x0).norm_squared() > limit)
    }

    /// Lists every pair whose surface gap is below `max_gap_m` (interaction range plus skin);
    /// `grid` must have been binned with the current positions and have cells at least
    /// `2 r_max + max_gap_m` wide.
    pub fn build(&mut self, grid: &CellGrid, particles: &Particles, max_gap_m: f64) {
        let n = particles.len();
        let (x, r, id) = (&particles.position, &particles.radius, &particles.id);
        self.start.clear();
        self.partner.clear();
        self.start.push(0);
        for p in 0..n {
            let row_begin = self.partner.len();
            grid.for_each_near(&x[p], |q| {
                if id[q] > id[p] {
                    let reach = r[p] + r[q] + max_gap_m;
                    if (x[p] - x[q]).norm_squared() < reach * reach {
                        self.partner.push(q as u32);
                    }
                }
            });
            self.partner[row_begin..].sort_unstable_by_key(|&q| id[q as usize]);
            self.start.push(self.partner.len() as u32);
        }
        self.reference_position.clear();
        self.reference_position.extend_from_slice(x);
        self.builds += 1;
    }

    /// Number of candidate pairs.
    pub fn len(&self) -> usize {
        self.partner.len()
    }

    /// Whether there are no candidate pairs.
    pub fn is_empty(&self) -> bool {
        self.partner.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::particles::SphereSpec;
    use crate::engine::rng::SplitMix64;

    fn random_set(n: usize, seed: u64) -> Particles {
        let mut rng = SplitMix64::new(seed);
        let mut p = Particles::new();
        for _ in 0..n {
            let x = Vector3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 0.02;
            let r = rng.uniform(0.0005, 0.0015);
            p.push(&SphereSpec::at_rest(x, r, 0), 1000.0).unwrap();
        }
        p
    }

    #[test]
    fn morton_interleaves_bits() {
        assert_eq!(morton_key(1, 0, 0), 1);
        assert_eq!(morton_key(0, 1, 0), 2);
        assert_eq!(morton_key(0, 0, 1), 4);
        assert_eq!(morton_key(3, 3, 3), 63);
        assert_eq!(morton_key(2, 0, 0), 8);
    }

    /// The grid finds exactly the brute-force pair set (the O(N²) loop exists only here).
    #[test]
    fn grid_pairs_equal_brute_force() {
        let particles = random_set(400, 3);
        let gap = 0.0002;
        // Box smaller than the cloud: boundary clamping must not lose pairs.
        let mut grid = CellGrid::new(
            Vector3::repeat(0.002),
            Vector3::repeat(0.018),
            2.0 * 0.0015 + gap,
        )
        .unwrap();
        grid.bin(&particles.position);
        let mut list = NeighbourList::new();
        list.build(&grid, &particles, gap);
        let mut found = Vec::new();
        for p in 0..particles.len() {
            for k in list.start[p]..list.start[p + 1] {
                found.push((p, list.partner[k as usize] as usize));
            }
        }
        let mut brute = Vec::new();
        for p in 0..particles.len() {
            for q in p + 1..particles.len() {
                let reach = particles.radius[p] + particles.radius[q] + gap;
                if (particles.position[p] - particles.position[q]).norm() < reach {
                    brute.push((p, q));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(found, brute);
    }
}
