//! Particle factory: spheres drawn from a mass-based size distribution and placed, without
//! overlap, inside a box or a vertical cylinder, reproducibly from a seed.
//!
//! Method (derivation and bounds in `docs/repose.md`, section "Particle factory"):
//! 1. [`class_counts`] turns the mass fractions wᵢ into integer counts nᵢ. The ideal (real)
//!    count of class *i* is xᵢ = wᵢ·V_s / vᵢ for a target solid volume V_s (vᵢ = π dᵢ³/6), or
//!    xᵢ = N·pᵢ with number fractions pᵢ ∝ wᵢ/dᵢ³ for a target count N. The integers are chosen by
//!    the largest-remainder rule (Hamilton's method), so |nᵢ − xᵢ| ≤ 1 and the total is exact.
//! 2. [`fill_region`] places the particles largest first by random sequential addition: a
//!    uniform trial centre in the region shrunk by the radius, accepted if it overlaps no placed
//!    sphere (checked against a cell grid of cell size ≥ the largest diameter, so only the 27
//!    neighbouring cells can hold an overlapping sphere), with a bounded number of trials per
//!    particle. If a particle cannot be placed the request is refused with an `Err`; random
//!    sequential addition of spheres jams near a solid fraction of 0.38 (monodisperse), so loose
//!    fills that then settle under gravity are what this factory is for.
//!
//! All particles of a fill have the same material density, so mass fractions equal volume
//! fractions and the factory needs no density except to convert a target mass.
//!
//! Modules: the size distribution ([`SizeDistribution`]), the region ([`Region`]), the counts
//! per class ([`class_counts`]), the placement ([`fill_region`]) with its overlap grid, and the
//! result ([`Packing`]).

mod cell_grid;
mod counts;
mod fill;
mod packing;
mod region;
mod size_distribution;

pub use counts::{FillTarget, MAX_FILL_PARTICLES, class_counts};
pub use fill::{FillSpec, fill_region};
pub use packing::Packing;
pub use region::Region;
#[cfg(test)]
pub(crate) use size_distribution::sandy_loam_for_tests;
pub use size_distribution::{SizeClass, SizeDistribution, sphere_volume_m3};
