//! The `[[materials]]` of Table 9's soil and 65Mn steel as scenario text, shared by the tests
//! that compose small scenarios around them.

/// Soil (G = 20 MPa, ν = 0.4, ρ = 2100 kg/m³) and steel (G = 79 GPa, ν = 0.3, ρ = 7850 kg/m³).
pub const SOIL_AND_STEEL: &str = r#"
[[materials]]
name = "soil"
shear_modulus_pa = 20.0e6
poisson_ratio = 0.4
density_kg_m3 = 2100.0

[[materials]]
name = "steel"
shear_modulus_pa = 79.0e9
poisson_ratio = 0.3
density_kg_m3 = 7850.0
"#;
