//! Materials and the effective quantities of a contact between two of them (EDEM's
//! Hertz–Mindlin formulation; derivation in `docs/contact-models.md`, checked in
//! `tests/contact_laws.rs`).
//!
//! A [`Material`] is what Table 9 gives per body: shear modulus, Poisson ratio and density. It
//! validates on construction and on deserialisation, so a scenario file with a bad value is an
//! error naming the field, never a panic later. What Table 9 gives per pair of materials is an
//! [`InteractionPair`](crate::engine::contact::InteractionPair), on the contact side.

use crate::{Result, SandfishError};
use serde::{Deserialize, Serialize};

/// Elastic and inertial properties of one material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "MaterialFields")]
pub struct Material {
    /// Shear modulus G (Pa), > 0.
    pub shear_modulus_pa: f64,
    /// Poisson ratio ν, in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Solids density ρ (kg/m³), > 0.
    pub density_kg_m3: f64,
}

/// Unvalidated mirror of [`Material`], the target of deserialisation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFields {
    shear_modulus_pa: f64,
    poisson_ratio: f64,
    density_kg_m3: f64,
}

impl TryFrom<MaterialFields> for Material {
    type Error = SandfishError;
    fn try_from(f: MaterialFields) -> Result<Self> {
        Material::new(f.shear_modulus_pa, f.poisson_ratio, f.density_kg_m3)
    }
}

impl Material {
    /// A validated material: G > 0, −1 < ν < 0.5, ρ > 0 (all finite).
    pub fn new(shear_modulus_pa: f64, poisson_ratio: f64, density_kg_m3: f64) -> Result<Self> {
        if !(shear_modulus_pa.is_finite() && shear_modulus_pa > 0.0) {
            return Err(SandfishError::invalid(
                "shear_modulus_pa",
                shear_modulus_pa,
                "finite and > 0",
            ));
        }
        // ν = 0.5 (incompressible) makes 1 − ν² fine but E = 3G is still finite; it is excluded
        // because EDEM and the Rayleigh formula are stated for compressible solids, ν < 0.5.
        if !(poisson_ratio > -1.0 && poisson_ratio < 0.5) {
            return Err(SandfishError::invalid(
                "poisson_ratio",
                poisson_ratio,
                "in (-1, 0.5)",
            ));
        }
        if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
            return Err(SandfishError::invalid(
                "density_kg_m3",
                density_kg_m3,
                "finite and > 0",
            ));
        }
        Ok(Material {
            shear_modulus_pa,
            poisson_ratio,
            density_kg_m3,
        })
    }

    /// Young's modulus E = 2G(1 + ν) (Pa), isotropic elasticity.
    pub fn young_modulus(&self) -> f64 {
        2.0 * self.shear_modulus_pa * (1.0 + self.poisson_ratio)
    }

    /// This material's share of 1/E*: (1 − ν²)/E.
    fn normal_compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.young_modulus()
    }

    /// This material's share of 1/G*: 2(2 − ν)(1 + ν)/E.
    fn tangential_compliance(&self) -> f64 {
        2.0 * (2.0 - self.poisson_ratio) * (1.0 + self.poisson_ratio) / self.young_modulus()
    }
}

/// Effective Young's modulus E* of two materials: 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂.
pub fn effective_young_modulus(a: &Material, b: &Material) -> f64 {
    1.0 / (a.normal_compliance() + b.normal_compliance())
}

/// Effective shear modulus G* of two materials (EDEM's Mindlin form):
/// 1/G* = 2(2 − ν₁)(1 + ν₁)/E₁ + 2(2 − ν₂)(1 + ν₂)/E₂.
pub fn effective_shear_modulus(a: &Material, b: &Material) -> f64 {
    1.0 / (a.tangential_compliance() + b.tangential_compliance())
}

/// Effective radius R*: 1/R* = 1/R₁ + 1/R₂; a wall is `f64::INFINITY` and gives R* = R₁.
pub fn effective_radius(radius_1: f64, radius_2: f64) -> f64 {
    harmonic_combination(radius_1, radius_2)
}

/// Effective mass m*: 1/m* = 1/m₁ + 1/m₂; a wall is `f64::INFINITY` and gives m* = m₁.
pub fn effective_mass(mass_1: f64, mass_2: f64) -> f64 {
    harmonic_combination(mass_1, mass_2)
}

/// 1/(1/x + 1/y), exact for y = ∞ (1/∞ = 0 in IEEE arithmetic).
fn harmonic_combination(x: f64, y: f64) -> f64 {
    1.0 / (1.0 / x + 1.0 / y)
}

/// Moment of inertia of a solid homogeneous sphere, I = 2/5 m R².
pub fn solid_sphere_inertia(mass_kg: f64, radius_m: f64) -> f64 {
    0.4 * mass_kg * radius_m * radius_m
}
