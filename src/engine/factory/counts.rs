//! Integer particle counts per size class for a fill target (step 1 of the factory docs).

use super::region::Region;
use super::size_distribution::{SizeDistribution, sphere_volume_m3};
use crate::{Result, SandfishError};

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

/// Most particles one fill may hold: a typo in a length (mm written as m) must give an error,
/// not exhaust the memory. The paper-scale tool bin, the largest preset, is ≈ 2·10⁶.
pub const MAX_FILL_PARTICLES: usize = 10_000_000;

/// Integer particle counts per class for `target` (step 1 of the factory docs).
///
/// Largest-remainder rounding: nᵢ = ⌊xᵢ⌋, then the leftover count goes one each to the classes
/// with the largest fractional parts (ties to the lower class index, so the result is
/// deterministic). The total is N for a count target and round(Σxᵢ) otherwise.
pub fn class_counts(
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> Result<Vec<usize>> {
    let ideal = ideal_counts(distribution, region, target)?;
    let total = checked_total(&ideal, region, target)?;
    Ok(largest_remainder(&ideal, total))
}

/// The real-valued counts xᵢ of `target`: xᵢ = N·pᵢ for a count N, xᵢ = wᵢ·V_s / vᵢ for a mass
/// (V_s = M/ρ) or a packing fraction (V_s = φ·V_region).
fn ideal_counts(
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> Result<Vec<f64>> {
    match target {
        FillTarget::Count(n) => {
            if n == 0 {
                return Err(SandfishError::invalid(
                    "factory.target.count",
                    n,
                    "at least 1 particle",
                ));
            }
            Ok(distribution
                .number_fractions()
                .iter()
                .map(|p| p * n as f64)
                .collect())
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
            Ok(ideal_counts_for_volume(
                distribution,
                total_kg / density_kg_m3,
            ))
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
            Ok(ideal_counts_for_volume(
                distribution,
                phi * region.volume_m3(),
            ))
        }
    }
}

/// The total count (N, or round(Σxᵢ)), refused when it is 0 or above [`MAX_FILL_PARTICLES`].
fn checked_total(ideal: &[f64], region: &Region, target: FillTarget) -> Result<usize> {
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
    Ok(total)
}

/// Hamilton's method: nᵢ = ⌊xᵢ⌋, then one more each for the largest fractional parts until the
/// counts add up to `total`.
fn largest_remainder(ideal: &[f64], total: usize) -> Vec<usize> {
    let mut counts: Vec<usize> = ideal.iter().map(|x| x.floor() as usize).collect();
    let assigned: usize = counts.iter().sum();
    let mut order: Vec<usize> = (0..ideal.len()).collect();
    // Largest fractional part first; equal parts keep index order (stable sort).
    order.sort_by(|&a, &b| {
        let fa = ideal[a] - ideal[a].floor();
        let fb = ideal[b] - ideal[b].floor();
        fb.total_cmp(&fa)
    });
    for &i in order.iter().cycle().take(total.saturating_sub(assigned)) {
        counts[i] += 1;
    }
    counts
}

/// xᵢ = wᵢ·V_s / vᵢ: real-valued counts that carry solid volume V_s in the target proportions.
fn ideal_counts_for_volume(distribution: &SizeDistribution, solid_volume_m3: f64) -> Vec<f64> {
    distribution
        .classes()
        .iter()
        .map(|c| c.mass_fraction * solid_volume_m3 / sphere_volume_m3(c.diameter_m))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::packing::Packing;
    use super::super::region::cylinder_for_tests as cylinder;
    use super::super::size_distribution::sandy_loam_for_tests;
    use super::*;
    use nalgebra::Vector3;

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
}
