//! Table 10, Table 11 and the Figure 10 resistances (§3.2.4): smooth and serrated wedges.

use super::parse_table;
use crate::Result;
use serde::Deserialize;

/// One factor of Table 10 (serrated surface design) with its two levels.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SerrationFactorRow {
    /// `distribution_method`, `distribution_density` or `serrated_tail_height`.
    pub factor: String,
    pub level_minus1: String,
    pub level_plus1: String,
}

/// One 40° wedge of Table 11: the smooth wedge or one of the serrated wedges a..h (Figure 11).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SerratedWedgeRow {
    /// `smooth` or `a`..`h`.
    pub wedge: String,
    /// `low`/`high`; empty for the smooth wedge.
    pub serrated_tail_height: Option<String>,
    /// `sparse`/`dense`; empty for the smooth wedge.
    pub distribution_density: Option<String>,
    /// `staggered`/`parallel`; empty for the smooth wedge.
    pub distribution_method: Option<String>,
    /// Mean motion resistance over the stable interval, N.
    pub resistance_n: f64,
    /// Drag reduction against the smooth wedge as printed, %; none for the smooth wedge.
    pub drag_reduction_percent: Option<f64>,
}

/// Mean motion resistance of a smooth wedge (Figure 10, quoted in the text of §3.2.4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct WedgeResistanceRow {
    pub wedge_angle_deg: f64,
    pub resistance_n: f64,
}

/// Table 10: the three serration factors.
pub fn table10_serration_factors() -> Result<Vec<SerrationFactorRow>> {
    parse_table(
        "table10_serration_factors.csv",
        include_str!("../../../paper_data/table10_serration_factors.csv"),
    )
}

/// Table 11: resistance and drag reduction of the smooth and the eight serrated 40° wedges.
pub fn table11_serrated_wedges() -> Result<Vec<SerratedWedgeRow>> {
    parse_table(
        "table11_serrated_wedges.csv",
        include_str!("../../../paper_data/table11_serrated_wedges.csv"),
    )
}

/// Figure 10: mean resistance of the smooth wedges of 20°..90°.
pub fn fig10_wedge_resistance() -> Result<Vec<WedgeResistanceRow>> {
    parse_table(
        "fig10_wedge_resistance.csv",
        include_str!("../../../paper_data/fig10_wedge_resistance.csv"),
    )
}
