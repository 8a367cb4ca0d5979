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

use crate::engine::particles::SphereSpec;
use crate::engine::rng::Rng;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// One size class: a sphere diameter and the fraction of the total mass it carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeClass {
    /// Sphere diameter (m).
    pub diameter_m: f64,
    /// Fraction of the total mass in this class (0 < w ≤ 1).
    pub mass_fraction: f64,
}

/// A validated mass-based size distribution: positive diameters, positive fractions summing to 1.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeDistribution {
    classes: Vec<SizeClass>,
}

impl SizeDistribution {
    /// Validate the classes. Fractions must be positive and sum to 1 within 1e-6 (rounded
    /// percentages such as the paper's); they are then divided by their sum so they add to 1
    /// in floating point as closely as the division allows.
    pub fn new(classes: Vec<SizeClass>) -> Result<Self> {
        if classes.is_empty() {
            return Err(SandfishError::invalid(
                "factory.size_classes",
                "[]",
                "at least one (diameter_m, mass_fraction) class",
            ));
        }
        for (i, c) in classes.iter().enumerate() {
            if !(c.diameter_m.is_finite() && c.diameter_m > 0.0) {
                return Err(SandfishError::invalid(
                    format!("factory.size_classes[{i}].diameter_m"),
                    c.diameter_m,
                    "a finite diameter > 0 m",
                ));
            }
            if !(c.mass_fraction.is_finite() && c.mass_fraction > 0.0 && c.mass_fraction <= 1.0) {
                return Err(SandfishError::invalid(
                    format!("factory.size_classes[{i}].mass_fraction"),
                    c.mass_fraction,
                    "0 < fraction <= 1",
                ));
            }
        }
        let sum: f64 = classes.iter().map(|c| c.mass_fraction).sum();
        if (sum - 1.0).abs() > 1e-6 {
            return Err(SandfishError::invalid(
                "factory.size_classes.mass_fraction (sum)",
                sum,
                "fractions summing to 1 within 1e-6",
            ));
        }
        let classes = classes
            .into_iter()
            .map(|c| SizeClass {
                diameter_m: c.diameter_m,
                mass_fraction: c.mass_fraction / sum,
            })
            .collect();
        Ok(SizeDistribution { classes })
    }

    /// Classes from `(diameter_m, mass_fraction)` pairs (validated as in [`SizeDistribution::new`]).
    pub fn from_pairs(pairs: &[(f64, f64)]) -> Result<Self> {
        SizeDistribution::new(
            pairs
                .iter()
                .map(|&(diameter_m, mass_fraction)| SizeClass {
                    diameter_m,
                    mass_fraction,
                })
                .collect(),
        )
    }

    /// The classes, in the order given.
    pub fn classes(&self) -> &[SizeClass] {
        &self.classes
    }

    /// The same mass fractions with every diameter multiplied by `k` (coarse graining).
    pub fn with_diameters_scaled(&self, k: f64) -> Result<Self> {
        if !(k.is_finite() && k > 0.0) {
            return Err(SandfishError::invalid(
                "coarse_grain.k",
                k,
                "a finite factor > 0",
            ));
        }
        Ok(SizeDistribution {
            classes: self
                .classes
                .iter()
                .map(|c| SizeClass {
                    diameter_m: c.diameter_m * k,
                    mass_fraction: c.mass_fraction,
                })
                .collect(),
        })
    }

    /// Largest diameter (m).
    pub fn max_diameter_m(&self) -> f64 {
        self.classes
            .iter()
            .map(|c| c.diameter_m)
            .fold(0.0, f64::max)
    }

    /// Number fractions pᵢ = (wᵢ/dᵢ³) / Σⱼ (wⱼ/dⱼ³): the share of particles in each class.
    pub fn number_fractions(&self) -> Vec<f64> {
        let raw: Vec<f64> = self
            .classes
            .iter()
            .map(|c| c.mass_fraction / c.diameter_m.powi(3))
            .collect();
        let sum: f64 = raw.iter().sum();
        raw.iter().map(|r| r / sum).collect()
    }
}

/// Volume of a sphere of diameter `d` (m³): π d³ / 6.
pub fn sphere_volume_m3(diameter_m: f64) -> f64 {
    PI * diameter_m.powi(3) / 6.0
}

/// Where particles are placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// Axis-aligned box from `min_m` to `max_m` (corner coordinates, m).
    Box {
        min_m: Vector3<f64>,
        max_m: Vector3<f64>,
    },
    /// Vertical (z-axis) cylinder: centre of the bottom face, radius and height (m).
    Cylinder {
        base_center_m: Vector3<f64>,
        radius_m: f64,
        height_m: f64,
    },
}

impl Region {
    /// Check that the region is non-degenerate and finite.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Region::Box { min_m, max_m } => {
                for a in 0..3 {
                    if !(min_m[a].is_finite() && max_m[a].is_finite() && max_m[a] > min_m[a]) {
                        return Err(SandfishError::invalid(
                            "factory.region.box",
                            format!("min {:?} max {:?}", min_m.as_slice(), max_m.as_slice()),
                            "finite corners with max > min on every axis",
                        ));
                    }
                }
                Ok(())
            }
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let ok = base_center_m.iter().all(|v| v.is_finite())
                    && radius_m.is_finite()
                    && radius_m > 0.0
                    && height_m.is_finite()
                    && height_m > 0.0;
                if ok {
                    Ok(())
                } else {
                    Err(SandfishError::invalid(
                        "factory.region.cylinder",
                        format!("radius {radius_m} m, height {height_m} m"),
                        "finite centre, radius > 0 and height > 0",
                    ))
                }
            }
        }
    }

    /// Volume of the region (m³).
    pub fn volume_m3(&self) -> f64 {
        match *self {
            Region::Box { min_m, max_m } => {
                let e = max_m - min_m;
                e.x * e.y * e.z
            }
            Region::Cylinder {
                radius_m, height_m, ..
            } => PI * radius_m * radius_m * height_m,
        }
    }

    /// Corners of the axis-aligned bounding box (m).
    pub fn bounding_box(&self) -> (Vector3<f64>, Vector3<f64>) {
        match *self {
            Region::Box { min_m, max_m } => (min_m, max_m),
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => (
                base_center_m - Vector3::new(radius_m, radius_m, 0.0),
                base_center_m + Vector3::new(radius_m, radius_m, height_m),
            ),
        }
    }

    /// Whether a sphere of radius `r` centred at `c` lies entirely inside the region.
    pub fn contains_sphere(&self, c: &Vector3<f64>, r: f64) -> bool {
        match *self {
            Region::Box { min_m, max_m } => {
                (0..3).all(|a| c[a] - r >= min_m[a] && c[a] + r <= max_m[a])
            }
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let d = c - base_center_m;
                let rho = (d.x * d.x + d.y * d.y).sqrt();
                rho + r <= radius_m && d.z - r >= 0.0 && d.z + r <= height_m
            }
        }
    }

    /// Whether a sphere of radius `r` fits at all.
    fn fits(&self, r: f64) -> bool {
        match *self {
            Region::Box { min_m, max_m } => (0..3).all(|a| max_m[a] - min_m[a] >= 2.0 * r),
            Region::Cylinder {
                radius_m, height_m, ..
            } => radius_m >= r && height_m >= 2.0 * r,
        }
    }

    /// A centre drawn uniformly from the region shrunk by `r` (the sphere then lies inside).
    /// Cylinder: radial coordinate (R − r)·√u gives a uniform density over the disc.
    fn sample_center(&self, rng: &mut Rng, r: f64) -> Vector3<f64> {
        match *self {
            Region::Box { min_m, max_m } => Vector3::new(
                rng.uniform_range(min_m.x + r, max_m.x - r),
                rng.uniform_range(min_m.y + r, max_m.y - r),
                rng.uniform_range(min_m.z + r, max_m.z - r),
            ),
            Region::Cylinder {
                base_center_m,
                radius_m,
                height_m,
            } => {
                let rho = (radius_m - r) * rng.uniform().sqrt();
                let phi = 2.0 * PI * rng.uniform();
                let z = rng.uniform_range(r, height_m - r);
                base_center_m + Vector3::new(rho * phi.cos(), rho * phi.sin(), z)
            }
        }
    }
}

/// How much to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FillTarget {
    /// A total number of particles.
    Count(usize),
    /// A total mass (kg) of particles of one material density (kg/m³).
    Mass { total_kg: f64, density_kg_m3: f64 },
    /// Solid volume fraction of the region, φ = Σ particle volume / region volume.
    PackingFraction(f64),
}

/// Everything a fill needs.
#[derive(Debug, Clone, PartialEq)]
pub struct FillSpec {
    pub distribution: SizeDistribution,
    pub region: Region,
    pub target: FillTarget,
    /// Seed of the [`Rng`] that draws the trial centres.
    pub seed: u64,
    /// Trial centres per particle before the request is refused (e.g. 10 000).
    pub max_attempts_per_particle: usize,
}

/// The generated particles: plain data for the World builder, in placement order (largest
/// class first).
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    /// Sphere centres (m).
    pub positions: Vec<Vector3<f64>>,
    /// Sphere radii (m).
    pub radii_m: Vec<f64>,
    /// Index into [`SizeDistribution::classes`] of each particle.
    pub class_index: Vec<usize>,
    /// Number of particles per class (same order as the distribution's classes).
    pub class_counts: Vec<usize>,
}

impl Packing {
    /// Total solid volume Σ 4/3 π r³ (m³).
    pub fn solid_volume_m3(&self) -> f64 {
        self.radii_m.iter().map(|r| sphere_volume_m3(2.0 * r)).sum()
    }

    /// Realized mass fraction of each class (equal densities: volume fractions).
    pub fn mass_fractions(&self, distribution: &SizeDistribution) -> Vec<f64> {
        let vols: Vec<f64> = distribution
            .classes()
            .iter()
            .zip(&self.class_counts)
            .map(|(c, &n)| n as f64 * sphere_volume_m3(c.diameter_m))
            .collect();
        let total: f64 = vols.iter().sum();
        vols.iter().map(|v| v / total).collect()
    }

    /// The particles as [`SphereSpec`]s of one material, at rest, for `WorldBuilder::add_sphere`.
    pub fn sphere_specs(&self, material: usize) -> Vec<SphereSpec> {
        self.positions
            .iter()
            .zip(&self.radii_m)
            .map(|(&position, &radius_m)| SphereSpec {
                position,
                velocity: Vector3::zeros(),
                angular_velocity: Vector3::zeros(),
                radius_m,
                material,
                fixed: false,
            })
            .collect()
    }

    /// (centre, radius) pairs.
    pub fn spheres(&self) -> Vec<(Vector3<f64>, f64)> {
        self.positions
            .iter()
            .copied()
            .zip(self.radii_m.iter().copied())
            .collect()
    }
}

/// Most particles one fill may hold: a typo in a length (mm written as m) must give an error,
/// not exhaust the memory. The paper-scale tool bin, the largest preset, is ≈ 2·10⁶.
pub const MAX_FILL_PARTICLES: usize = 10_000_000;

/// Integer particle counts per class for `target` (step 1 of the module docs).
///
/// Largest-remainder rounding: nᵢ = ⌊xᵢ⌋, then the leftover count goes one each to the classes
/// with the largest fractional parts (ties to the lower class index, so the result is
/// deterministic). The total is N for a count target and round(Σxᵢ) otherwise.
pub fn class_counts(
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> Result<Vec<usize>> {
    let classes = distribution.classes();
    let ideal: Vec<f64> = match target {
        FillTarget::Count(n) => {
            if n == 0 {
                return Err(SandfishError::invalid(
                    "factory.target.count",
                    n,
                    "at least 1 particle",
                ));
            }
            distribution
                .number_fractions()
                .iter()
                .map(|p| p * n as f64)
                .collect()
        }
        FillTarget::Mass {
            total_kg,
            density_kg_m3,
        } => {
            if !(total_kg.is_finite() && total_kg > 0.0) {
                return Err(SandfishError::invalid(
                    "factory.target.mass_kg",
                    total_kg,
                    "a finite mass > 0 kg",
                ));
            }
            if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
                return Err(SandfishError::invalid(
                    "factory.target.density_kg_m3",
                    density_kg_m3,
                    "a finite density > 0 kg/m^3",
                ));
            }
            ideal_counts_for_volume(distribution, total_kg / density_kg_m3)
        }
        FillTarget::PackingFraction(phi) => {
            if !(phi.is_finite() && phi > 0.0 && phi < 1.0) {
                return Err(SandfishError::invalid(
                    "factory.target.packing_fraction",
                    phi,
                    "0 < phi < 1",
                ));
            }
            region.validate()?;
            ideal_counts_for_volume(distribution, phi * region.volume_m3())
        }
    };
    let total = match target {
        FillTarget::Count(n) => n,
        _ => ideal.iter().sum::<f64>().round() as usize,
    };
    if total == 0 {
        return Err(SandfishError::invalid(
            "factory.target",
            format!("{target:?}"),
            "a target holding at least one particle",
        ));
    }
    if total > MAX_FILL_PARTICLES {
        return Err(SandfishError::invalid(
            "factory.target",
            format!(
                "{target:?} in a region of {:.3e} m^3: {total} particles",
                region.volume_m3()
            ),
            format!(
                "at most {MAX_FILL_PARTICLES} particles (about 1 kB each with their contacts); \
                 check the region's lengths (metres) or coarse-grain"
            ),
        ));
    }
    let mut counts: Vec<usize> = ideal.iter().map(|x| x.floor() as usize).collect();
    let assigned: usize = counts.iter().sum();
    let mut order: Vec<usize> = (0..classes.len()).collect();
    // Largest fractional part first; equal parts keep index order (stable sort).
    order.sort_by(|&a, &b| {
        let fa = ideal[a] - ideal[a].floor();
        let fb = ideal[b] - ideal[b].floor();
        fb.total_cmp(&fa)
    });
    for &i in order.iter().cycle().take(total.saturating_sub(assigned)) {
        counts[i] += 1;
    }
    Ok(counts)
}

/// xᵢ = wᵢ·V_s / vᵢ: real-valued counts that carry solid volume V_s in the target proportions.
fn ideal_counts_for_volume(distribution: &SizeDistribution, solid_volume_m3: f64) -> Vec<f64> {
    distribution
        .classes()
        .iter()
        .map(|c| c.mass_fraction * solid_volume_m3 / sphere_volume_m3(c.diameter_m))
        .collect()
}

/// Generate a packing for `spec` (step 2 of the module docs). Deterministic: the same spec
/// gives the same bits.
pub fn fill_region(spec: &FillSpec) -> Result<Packing> {
    spec.region.validate()?;
    if spec.max_attempts_per_particle == 0 {
        return Err(SandfishError::invalid(
            "factory.max_attempts_per_particle",
            0,
            "at least 1",
        ));
    }
    let classes = spec.distribution.classes();
    let counts = class_counts(&spec.distribution, &spec.region, spec.target)?;
    for (i, c) in classes.iter().enumerate() {
        if counts[i] > 0 && !spec.region.fits(0.5 * c.diameter_m) {
            return Err(SandfishError::invalid(
                format!("factory.size_classes[{i}].diameter_m"),
                c.diameter_m,
                "a diameter that fits inside the region",
            ));
        }
    }
    let total: usize = counts.iter().sum();
    let mut grid = CellGrid::new(&spec.region, spec.distribution.max_diameter_m(), total);
    let mut rng = Rng::new(spec.seed);
    let mut packing = Packing {
        positions: Vec::with_capacity(total),
        radii_m: Vec::with_capacity(total),
        class_index: Vec::with_capacity(total),
        class_counts: counts.clone(),
    };
    // Largest first: big spheres are the hard ones to fit once small ones fill the gaps.
    let mut order: Vec<usize> = (0..classes.len()).collect();
    order.sort_by(|&a, &b| classes[b].diameter_m.total_cmp(&classes[a].diameter_m));
    for &ci in &order {
        let r = 0.5 * classes[ci].diameter_m;
        for _ in 0..counts[ci] {
            let placed = (0..spec.max_attempts_per_particle).find_map(|_| {
                let c = spec.region.sample_center(&mut rng, r);
                (!grid.overlaps(&c, r, &packing.positions, &packing.radii_m)).then_some(c)
            });
            let Some(c) = placed else {
                let phi = packing.solid_volume_m3() / spec.region.volume_m3();
                return Err(SandfishError::invalid(
                    "factory.target",
                    format!("{:?}", spec.target),
                    format!(
                        "a request the region can hold: placed {} of {} particles (solid fraction {:.3}) \
                         before {} trial positions for a {} m sphere all overlapped",
                        packing.positions.len(),
                        total,
                        phi,
                        spec.max_attempts_per_particle,
                        classes[ci].diameter_m
                    ),
                ));
            };
            grid.insert(&c, packing.positions.len());
            packing.positions.push(c);
            packing.radii_m.push(r);
            packing.class_index.push(ci);
        }
    }
    Ok(packing)
}

/// Uniform cell grid over the region's bounding box for overlap queries during insertion.
/// Cell edge ≥ largest diameter, so two overlapping spheres are in the same or adjacent cells.
struct CellGrid {
    origin: Vector3<f64>,
    cell_m: f64,
    dims: [usize; 3],
    cells: Vec<Vec<usize>>,
}

impl CellGrid {
    fn new(region: &Region, max_diameter_m: f64, expected_particles: usize) -> Self {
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

    fn insert(&mut self, c: &Vector3<f64>, index: usize) {
        let [i, j, k] = self.cell_of(c);
        let flat = (k * self.dims[1] + j) * self.dims[0] + i;
        self.cells[flat].push(index);
    }

    fn overlaps(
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

/// The three-class sandy loam of the paper's soil (1/2/3 mm at 8.65/34.09/57.26 % of the mass,
/// the values `study::theory::soil::paper_sandy_loam` computes from Table 3), for unit tests of
/// the engine that need a realistic mixture.
#[cfg(test)]
pub(crate) fn sandy_loam_for_tests() -> SizeDistribution {
    SizeDistribution::from_pairs(&[
        (1e-3, 0.08650000000000001),
        (2e-3, 0.34090000000000004),
        (3e-3, 0.5726),
    ])
    .unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder() -> Region {
        Region::Cylinder {
            base_center_m: Vector3::new(0.01, -0.02, 0.005),
            radius_m: 0.02,
            height_m: 0.04,
        }
    }

    #[test]
    fn a_fill_too_large_for_memory_is_refused_before_allocating() {
        // A 1 m³ box of the paper's grains (a bin written in mm read as m would be far larger):
        // 0.38 m³ of solid at a number-mean volume of ≈ 3.5 mm³ is ≈ 1·10⁸ particles.
        let dist = sandy_loam_for_tests();
        let region = Region::Box {
            min_m: Vector3::zeros(),
            max_m: Vector3::new(1.0, 1.0, 1.0),
        };
        let e = class_counts(&dist, &region, FillTarget::PackingFraction(0.38)).unwrap_err();
        let message = e.to_string();
        assert!(
            message.contains("factory.target") && message.contains("at most 10000000"),
            "{message}"
        );
        let e = class_counts(&dist, &region, FillTarget::Count(MAX_FILL_PARTICLES + 1));
        assert!(e.is_err());
    }

    /// Realized mass fractions deviate from the targets only by the rounding of counts:
    /// with nᵢ = xᵢ + eᵢ (|eᵢ| ≤ 1) and realized solid volume V′,
    /// |fᵢ − wᵢ| = |eᵢvᵢ − wᵢ Σⱼ eⱼvⱼ| / V′ ≤ (vᵢ + wᵢ Σⱼ vⱼ) / V′ — of the order of one particle
    /// of the largest class over the total.
    #[test]
    fn counts_realize_mass_fractions_within_discreteness() {
        let dist = sandy_loam_for_tests();
        for n in [3usize, 10, 57, 1000, 12_345] {
            let counts = class_counts(&dist, &cylinder(), FillTarget::Count(n)).unwrap();
            assert_eq!(counts.iter().sum::<usize>(), n);
            let vols: Vec<f64> = dist
                .classes()
                .iter()
                .map(|c| sphere_volume_m3(c.diameter_m))
                .collect();
            let v_real: f64 = counts.iter().zip(&vols).map(|(&c, v)| c as f64 * v).sum();
            let v_sum: f64 = vols.iter().sum();
            for (i, c) in dist.classes().iter().enumerate() {
                let f = counts[i] as f64 * vols[i] / v_real;
                let bound = (vols[i] + c.mass_fraction * v_sum) / v_real;
                assert!(
                    (f - c.mass_fraction).abs() <= bound,
                    "n={n} class {i}: f={f} w={} bound={bound}",
                    c.mass_fraction
                );
            }
        }
        // A mass target: 50 g of soil at 2100 kg/m³ → about 5 900 particles; the fractions are
        // then within 0.002 of 8.65 / 34.09 / 57.26 %.
        let target = FillTarget::Mass {
            total_kg: 0.05,
            density_kg_m3: 2100.0,
        };
        let counts = class_counts(&dist, &cylinder(), target).unwrap();
        let packing = Packing {
            positions: vec![],
            radii_m: vec![],
            class_index: vec![],
            class_counts: counts,
        };
        let f = packing.mass_fractions(&dist);
        for (fi, c) in f.iter().zip(dist.classes()) {
            // One 3 mm particle (0.0297 g) over 50 g is 6e-4; the bound above is ≤ 1.3e-3.
            assert!((fi - c.mass_fraction).abs() < 1.3e-3, "{f:?}");
        }
    }

    /// Brute-force O(N²) check that no two spheres overlap and all lie inside the region.
    fn assert_valid(packing: &Packing, region: &Region) {
        let n = packing.positions.len();
        for i in 0..n {
            assert!(region.contains_sphere(&packing.positions[i], packing.radii_m[i]));
            for j in 0..i {
                let d = (packing.positions[i] - packing.positions[j]).norm();
                assert!(
                    d >= packing.radii_m[i] + packing.radii_m[j],
                    "particles {i} and {j} overlap"
                );
            }
        }
    }

    #[test]
    fn fill_is_overlap_free_inside_and_deterministic() {
        let dist = sandy_loam_for_tests();
        let boxed = Region::Box {
            min_m: Vector3::new(-0.01, 0.0, 0.0),
            max_m: Vector3::new(0.01, 0.015, 0.02),
        };
        for region in [cylinder(), boxed] {
            let spec = FillSpec {
                distribution: dist.clone(),
                region,
                target: FillTarget::PackingFraction(0.25),
                seed: 11,
                max_attempts_per_particle: 10_000,
            };
            let a = fill_region(&spec).unwrap();
            assert!(a.positions.len() > 400, "{}", a.positions.len());
            assert_valid(&a, &region);
            let b = fill_region(&spec).unwrap();
            assert_eq!(a, b, "same seed, same packing");
            let specs = a.sphere_specs(0);
            assert_eq!(specs.len(), a.positions.len());
            assert!(
                specs
                    .iter()
                    .zip(&a.radii_m)
                    .all(|(s, &r)| s.radius_m == r && !s.fixed)
            );
            let c = fill_region(&FillSpec { seed: 12, ..spec }).unwrap();
            assert_ne!(a.positions, c.positions);
            // Target solid fraction reached up to the rounding of the counts: V′ − V_s = Σ eᵢvᵢ
            // with |eᵢ| ≤ 1, so |φ′ − φ| ≤ Σᵢ vᵢ / V_region (one particle of each class).
            let phi = a.solid_volume_m3() / region.volume_m3();
            let one_of_each: f64 = dist
                .classes()
                .iter()
                .map(|c| sphere_volume_m3(c.diameter_m))
                .sum();
            assert!((phi - 0.25).abs() <= one_of_each / region.volume_m3());
        }
    }

    #[test]
    fn paper_distribution_is_one_two_three_mm() {
        let d = sandy_loam_for_tests();
        let pairs: Vec<(f64, f64)> = d
            .classes()
            .iter()
            .map(|c| (c.diameter_m, c.mass_fraction))
            .collect();
        // The percentages sum to exactly 100.00, so normalisation changes them by round-off only.
        for ((d, w), (d0, w0)) in pairs
            .iter()
            .zip([(1e-3, 0.0865), (2e-3, 0.3409), (3e-3, 0.5726)])
        {
            assert_eq!(*d, d0);
            assert!((w - w0).abs() < 1e-15);
        }
    }

    #[test]
    fn impossible_requests_are_errors() {
        let dist = sandy_loam_for_tests();
        let tiny = Region::Box {
            min_m: Vector3::zeros(),
            max_m: Vector3::new(0.002, 0.01, 0.01),
        };
        let spec = FillSpec {
            distribution: dist.clone(),
            region: tiny,
            target: FillTarget::Count(100),
            seed: 1,
            max_attempts_per_particle: 100,
        };
        assert!(
            fill_region(&spec).is_err(),
            "3 mm spheres cannot fit a 2 mm slab"
        );
        // φ = 0.6 is far beyond the random-sequential-addition jamming limit (≈ 0.38).
        let dense = FillSpec {
            region: cylinder(),
            target: FillTarget::PackingFraction(0.6),
            max_attempts_per_particle: 2_000,
            ..spec.clone()
        };
        assert!(matches!(
            fill_region(&dense),
            Err(SandfishError::InvalidParameter { .. })
        ));
        assert!(
            fill_region(&FillSpec {
                target: FillTarget::Count(0),
                ..spec.clone()
            })
            .is_err()
        );
        assert!(
            SizeDistribution::new(vec![SizeClass {
                diameter_m: 1e-3,
                mass_fraction: 0.5
            }])
            .is_err()
        );
    }
}
