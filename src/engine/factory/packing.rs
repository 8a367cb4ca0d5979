//! The particles a fill generated, as plain data for the World builder.

use super::size_distribution::{SizeDistribution, sphere_volume_m3};
use crate::engine::particles::SphereSpec;
use nalgebra::Vector3;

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
