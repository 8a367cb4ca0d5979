//! Tables 4–9 and equation (5) (§3.2.2): the EDEM calibration by angle of repose.
//!
//! Factor letters follow Table 4: A soil Poisson ratio, B soil solids density (kg/m³), C soil shear
//! modulus (Pa; printed in MPa), D/E/F particle–particle restitution/static friction/rolling friction,
//! G/H/J particle–steel restitution/static friction/rolling friction, K JKR surface energy (J/m²),
//! L the Plackett–Burman dummy factor (coded −1/+1).

use super::parse_table;
use crate::Result;
use serde::Deserialize;

/// One factor of Table 4 with its three levels, in SI units (`unit_si`; `1` for dimensionless).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct FactorLevelRow {
    /// Factor letter A..K.
    pub factor: String,
    /// Group of the parameter (`bulk material`, `particle-particle`, ...).
    pub group: String,
    /// Parameter name (`shear_modulus`, `coefficient_of_restitution`, ...).
    pub parameter: String,
    /// SI unit of the level values.
    pub unit_si: String,
    /// Level −1.
    pub level_minus1: f64,
    /// Level 0 (as printed; for F and J not the midpoint of ±1).
    pub level_0: f64,
    /// Level +1.
    pub level_plus1: f64,
}

/// One run of the Plackett–Burman design (Table 5), factors A..K in physical SI units.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct PlackettBurmanRow {
    pub run: u32,
    /// A: soil Poisson ratio.
    #[serde(rename = "A")]
    pub a: f64,
    /// B: soil solids density, kg/m³.
    #[serde(rename = "B")]
    pub b: f64,
    /// C: soil shear modulus, Pa.
    #[serde(rename = "C")]
    pub c: f64,
    /// D: particle–particle coefficient of restitution.
    #[serde(rename = "D")]
    pub d: f64,
    /// E: particle–particle coefficient of static friction.
    #[serde(rename = "E")]
    pub e: f64,
    /// F: particle–particle coefficient of rolling friction.
    #[serde(rename = "F")]
    pub f: f64,
    /// G: particle–steel coefficient of restitution.
    #[serde(rename = "G")]
    pub g: f64,
    /// H: particle–steel coefficient of static friction.
    #[serde(rename = "H")]
    pub h: f64,
    /// J: particle–steel coefficient of rolling friction.
    #[serde(rename = "J")]
    pub j: f64,
    /// K: JKR surface energy, J/m².
    #[serde(rename = "K")]
    pub k: f64,
    /// L: dummy factor, coded −1/+1.
    #[serde(rename = "L")]
    pub l_coded: f64,
    /// Simulated angle of repose, degrees.
    pub response_deg: f64,
}

impl PlackettBurmanRow {
    /// Factor values in letter order A, B, C, D, E, F, G, H, J, K (physical SI units).
    pub fn factor_values(&self) -> [f64; 10] {
        [
            self.a, self.b, self.c, self.d, self.e, self.f, self.g, self.h, self.j, self.k,
        ]
    }
}

/// One factor of Table 6 (Plackett–Burman significance analysis).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct PbSignificanceRow {
    /// Factor letter (`A`..`K`) or the printed `AB` row.
    pub factor: String,
    pub standardized_effect: f64,
    pub sum_of_squares: f64,
    /// Share of the total sum of squares, %.
    pub contribution_percent: f64,
    /// Printed "Significance" rank (1 = largest contribution).
    pub rank: u32,
}

/// One run of the steepest ascent ("steepest climbing") experiment (Table 7).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SteepestAscentRow {
    pub run: u32,
    /// D: particle–particle coefficient of restitution.
    #[serde(rename = "D")]
    pub d: f64,
    /// E: particle–particle coefficient of static friction.
    #[serde(rename = "E")]
    pub e: f64,
    /// F: particle–particle coefficient of rolling friction.
    #[serde(rename = "F")]
    pub f: f64,
    /// G: particle–steel coefficient of restitution.
    #[serde(rename = "G")]
    pub g: f64,
    /// Simulated angle of repose, degrees.
    pub response_deg: f64,
    /// Relative error against the measured 53°, % as printed.
    pub relative_error_percent: f64,
}

/// One run of the Box–Behnken design (Table 8).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct BoxBehnkenRow {
    pub run: u32,
    /// D: particle–particle coefficient of restitution.
    #[serde(rename = "D")]
    pub d: f64,
    /// E: particle–particle coefficient of static friction.
    #[serde(rename = "E")]
    pub e: f64,
    /// F: particle–particle coefficient of rolling friction.
    #[serde(rename = "F")]
    pub f: f64,
    /// G: particle–steel coefficient of restitution.
    #[serde(rename = "G")]
    pub g: f64,
    /// Simulated angle of repose, degrees.
    pub response_deg: f64,
}

/// One coefficient of equation (5), physical (uncoded) units; `term` is `intercept`, `D`, `DE`, `D2`, ...
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Eq5Coefficient {
    pub term: String,
    pub coefficient: f64,
}

/// One fit statistic quoted under equation (5) (`r_squared`, `adj_r_squared`, `cv_percent`,
/// `adeq_precision`, `model_f_value`, `model_p_value`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Eq5Statistic {
    pub statistic: String,
    pub value: f64,
}

/// One calibrated parameter of Table 9, SI units.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct CalibratedParameterRow {
    /// `sandy loam soil`, `65Mn steel`, `particle-particle`, ...
    pub group: String,
    pub parameter: String,
    /// Table 4 factor letter, where the parameter is one of the calibrated factors.
    pub factor: Option<String>,
    pub value_si: f64,
    pub unit_si: String,
}

/// Table 4: the ten EDEM factors A..K and their levels (SI).
pub fn table4_factor_levels() -> Result<Vec<FactorLevelRow>> {
    parse_table(
        "table4_factor_levels.csv",
        include_str!("../../../paper_data/table4_factor_levels.csv"),
    )
}

/// Table 5: the 12-run Plackett–Burman design and its repose angles.
pub fn table5_plackett_burman() -> Result<Vec<PlackettBurmanRow>> {
    parse_table(
        "table5_plackett_burman.csv",
        include_str!("../../../paper_data/table5_plackett_burman.csv"),
    )
}

/// Table 6: significance of the Plackett–Burman factors (11 printed rows).
pub fn table6_pb_significance() -> Result<Vec<PbSignificanceRow>> {
    parse_table(
        "table6_pb_significance.csv",
        include_str!("../../../paper_data/table6_pb_significance.csv"),
    )
}

/// Table 7: the 5-run steepest ascent path.
pub fn table7_steepest_ascent() -> Result<Vec<SteepestAscentRow>> {
    parse_table(
        "table7_steepest_ascent.csv",
        include_str!("../../../paper_data/table7_steepest_ascent.csv"),
    )
}

/// Table 8: the 29-run Box–Behnken design.
pub fn table8_box_behnken() -> Result<Vec<BoxBehnkenRow>> {
    parse_table(
        "table8_box_behnken.csv",
        include_str!("../../../paper_data/table8_box_behnken.csv"),
    )
}

/// Equation (5): the 15 coefficients of the quadratic repose-angle model.
pub fn eq5_coefficients() -> Result<Vec<Eq5Coefficient>> {
    parse_table(
        "eq5_coefficients.csv",
        include_str!("../../../paper_data/eq5_coefficients.csv"),
    )
}

/// The fit statistics quoted under equation (5).
pub fn eq5_statistics() -> Result<Vec<Eq5Statistic>> {
    parse_table(
        "eq5_statistics.csv",
        include_str!("../../../paper_data/eq5_statistics.csv"),
    )
}

/// Table 9: the calibrated EDEM parameters (SI).
pub fn table9_calibrated_parameters() -> Result<Vec<CalibratedParameterRow>> {
    parse_table(
        "table9_calibrated_parameters.csv",
        include_str!("../../../paper_data/table9_calibrated_parameters.csv"),
    )
}
