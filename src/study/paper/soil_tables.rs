//! Tables 1–3 and the Figure 5c particle size table (§3.2.1): soil moisture, density and texture.

use super::parse_table;
use crate::Result;
use serde::Deserialize;

/// One group of Table 1 (dry-basis moisture by the drying method, eq. 3).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct MoistureRow {
    /// Measurement group (1, 2, 3).
    pub group: u32,
    /// Wet soil mass m0, g (as printed).
    pub m0_g: f64,
    /// Dry soil mass md, g (as printed).
    pub md_g: f64,
    /// Dry-basis moisture content ω0 as printed, %.
    pub omega0_percent: f64,
}

/// One group of Table 2 (density by the cutting ring method, eq. 4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct DensityRow {
    /// Measurement group (1, 2, 3).
    pub group: u32,
    /// Soil mass in the ring, kg.
    pub m_kg: f64,
    /// Inner volume of the cutting ring, m³.
    pub v_m3: f64,
    /// Density as printed, kg/m³.
    pub density_kg_m3: f64,
}

/// One size bin of the Figure 5c laser particle size table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ParticleSizeRow {
    /// Lower bin edge, µm (as printed).
    pub size_lo_um: f64,
    /// Upper bin edge, µm (as printed).
    pub size_hi_um: f64,
    /// Content of the bin, % (the paper labels the table "Quantity Percentage").
    pub content_percent: f64,
    /// Cumulative content up to `size_hi_um`, % (as printed).
    pub accumulation_percent: f64,
}

/// One texture class of Table 3 (international / ISSS class limits).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct TextureRow {
    /// `sand`, `silt` or `clay`.
    pub class: String,
    /// Lower class limit, mm.
    pub size_lo_mm: f64,
    /// Upper class limit, mm.
    pub size_hi_mm: f64,
    /// Mass percentage as printed, %.
    pub mass_percent: f64,
}

/// Table 1: soil moisture content measurement results (3 groups).
pub fn table1_moisture() -> Result<Vec<MoistureRow>> {
    parse_table(
        "table1_moisture.csv",
        include_str!("../../../paper_data/table1_moisture.csv"),
    )
}

/// Table 2: soil density measurement results (3 groups).
pub fn table2_density() -> Result<Vec<DensityRow>> {
    parse_table(
        "table2_density.csv",
        include_str!("../../../paper_data/table2_density.csv"),
    )
}

/// Figure 5c: particle size distribution (16 bins, 0–150 µm).
pub fn fig5c_particle_sizes() -> Result<Vec<ParticleSizeRow>> {
    parse_table(
        "fig5c_particle_sizes.csv",
        include_str!("../../../paper_data/fig5c_particle_sizes.csv"),
    )
}

/// Table 3: sand, silt and clay mass percentages (in that order).
pub fn table3_texture() -> Result<Vec<TextureRow>> {
    parse_table(
        "table3_texture.csv",
        include_str!("../../../paper_data/table3_texture.csv"),
    )
}
