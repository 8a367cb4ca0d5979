//! Mass-based size distributions: sphere diameters and the fraction of the mass each carries.

use crate::{Result, SandfishError};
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
}
