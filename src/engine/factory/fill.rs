//! Random sequential addition: particles placed largest first at uniform trial centres that
//! overlap no placed sphere (step 2 of the factory docs).

use super::cell_grid::CellGrid;
use super::counts::{FillTarget, class_counts};
use super::packing::Packing;
use super::region::Region;
use super::size_distribution::SizeDistribution;
use crate::engine::interrupt;
use crate::engine::rng::Rng;
use crate::{Result, SandfishError};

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

/// Generate a packing for `spec` (step 2 of the factory docs). Deterministic: the same spec
/// gives the same bits. An interrupt (Ctrl-C, [`crate::engine::interrupt`]) stops the fill
/// between two particles with an `Err`; polling the flag draws nothing from the random sequence.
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
            interrupt::check("the particle fill")?;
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
                         before {} trial positions for a {} m sphere all overlapped; a random fill \
                         jams near a solid fraction of 0.30 (equal spheres) to 0.40 (mixed sizes)",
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

#[cfg(test)]
mod tests {
    use super::super::region::cylinder_for_tests as cylinder;
    use super::super::size_distribution::{SizeClass, sandy_loam_for_tests, sphere_volume_m3};
    use super::*;
    use nalgebra::Vector3;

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
