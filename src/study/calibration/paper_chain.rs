//! The paper's calibration chain (§3.2.2) recomputed from its own tables: Table 5 → Table 6,
//! Table 6 signs → Table 7 path, Table 7 runs 3/5 → Box–Behnken ranges → Table 8 → eq. (5),
//! eq. (5) → the 53° settings of Table 9. Every function reads `paper_data/` through
//! [`crate::study::paper::calibration_tables`]; nothing here retypes a number from the paper.

use crate::study::calibration::anova::{ModelAnova, TermTest, model_anova, term_tests};
use crate::study::calibration::box_behnken::{FactorRange, to_coded_units};
use crate::study::calibration::plackett_burman::{
    ScreeningAnalysis, analyze_screening, code_two_level_column,
};
use crate::study::calibration::response_surface::{
    QuadraticFit, ResponseSurface, coded_to_actual, fit_quadratic,
};
use crate::study::calibration::steepest_ascent::{PathFactor, steepest_ascent_path};
use crate::study::paper::calibration_tables as tables;
use crate::{Result, SandfishError};

/// Column names of Table 5 (L is the dummy column).
pub const PB_COLUMNS: [&str; 11] = ["A", "B", "C", "D", "E", "F", "G", "H", "J", "K", "L"];
/// The four factors retained after screening (Tables 7–9, eq. 5).
pub const RSM_FACTORS: [&str; 4] = ["D", "E", "F", "G"];
/// Measured repose angle of the sandy loam at 21 % moisture (§3.2.1), the calibration target.
pub const TARGET_REPOSE_DEG: f64 = 53.0;

/// Table 5 coded to ±1 (`result[run][column]`, columns [`PB_COLUMNS`]) and its responses.
pub fn table5_coded() -> Result<(Vec<Vec<f64>>, Vec<f64>)> {
    let rows = tables::table5_plackett_burman()?;
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(PB_COLUMNS.len());
    for (j, name) in PB_COLUMNS.iter().enumerate().take(10) {
        let values: Vec<f64> = rows.iter().map(|r| r.factor_values()[j]).collect();
        columns.push(code_two_level_column(name, &values)?);
    }
    columns.push(code_two_level_column(
        "L",
        &rows.iter().map(|r| r.l_coded).collect::<Vec<_>>(),
    )?);
    let coded = (0..rows.len())
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect();
    Ok((coded, rows.iter().map(|r| r.response_deg).collect()))
}

/// Table 6 recomputed from Table 5 (L treated as the dummy column).
pub fn recompute_table6() -> Result<ScreeningAnalysis> {
    let (coded, y) = table5_coded()?;
    let dummy: Vec<bool> = PB_COLUMNS.iter().map(|&c| c == "L").collect();
    analyze_screening(&PB_COLUMNS, &coded, &y, &dummy)
}

/// Table 4 ranges (levels −1 and +1) of the factors `names`.
pub fn table4_ranges(names: &[&str]) -> Result<Vec<FactorRange>> {
    let levels = tables::table4_factor_levels()?;
    names
        .iter()
        .map(|name| {
            let row = levels.iter().find(|r| r.factor == *name).ok_or_else(|| {
                SandfishError::invalid("table4.factor", name, "a factor letter A..K of Table 4")
            })?;
            FactorRange::from_levels(row.level_minus1, row.level_plus1)
        })
        .collect()
}

/// Table 7's factor settings (`result[run][D, E, F, G]`).
pub fn table7_settings() -> Result<Vec<Vec<f64>>> {
    Ok(tables::table7_steepest_ascent()?
        .iter()
        .map(|r| vec![r.d, r.e, r.f, r.g])
        .collect())
}

/// The climbing path regenerated from the signs of the recomputed D, E, F, G effects, with
/// the step per run read off Table 7's interior runs (run 3 − run 2), the start extrapolated
/// two steps back from run 3, and clamping to the Table 4 range.
pub fn regenerate_table7_path() -> Result<Vec<Vec<f64>>> {
    let settings = table7_settings()?;
    if settings.len() < 3 {
        return Err(SandfishError::invalid(
            "table7.runs",
            settings.len(),
            "at least 3 runs",
        ));
    }
    let screening = recompute_table6()?;
    let ranges = table4_ranges(&RSM_FACTORS)?;
    let factors: Vec<PathFactor> = RSM_FACTORS
        .iter()
        .enumerate()
        .map(|(i, name)| {
            // recompute_table6 returns one effect per PB column, and D..G are PB columns.
            let effect = screening
                .effects
                .iter()
                .find(|e| e.name == *name)
                .expect("D, E, F, G are Plackett-Burman columns")
                .effect;
            let step = (settings[2][i] - settings[1][i]).abs();
            PathFactor {
                start: settings[2][i] - 2.0 * effect.signum() * step,
                effect,
                step,
                low: ranges[i].low,
                high: ranges[i].high,
            }
        })
        .collect();
    steepest_ascent_path(&factors, settings.len())
}

/// Box–Behnken ranges implied by the text: Table 7 runs 3 and 5 are the two limits of each factor.
pub fn bbd_ranges() -> Result<Vec<FactorRange>> {
    let s = table7_settings()?;
    if s.len() < 5 {
        return Err(SandfishError::invalid("table7.runs", s.len(), "5 runs"));
    }
    (0..RSM_FACTORS.len())
        .map(|i| FactorRange::from_levels(s[2][i], s[4][i]))
        .collect()
}

/// Table 8 points in actual units (`[run][D, E, F, G]`) and responses.
pub fn table8_actual() -> Result<(Vec<Vec<f64>>, Vec<f64>)> {
    let rows = tables::table8_box_behnken()?;
    Ok((
        rows.iter().map(|r| vec![r.d, r.e, r.f, r.g]).collect(),
        rows.iter().map(|r| r.response_deg).collect(),
    ))
}

/// Table 8 points in coded units of [`bbd_ranges`].
pub fn table8_coded() -> Result<Vec<Vec<f64>>> {
    Ok(to_coded_units(&table8_actual()?.0, &bbd_ranges()?))
}

/// The full quadratic model refitted to Table 8 in actual units (compare with eq. (5)).
pub fn refit_eq5() -> Result<QuadraticFit> {
    let (x, y) = table8_actual()?;
    fit_quadratic(&RSM_FACTORS, &x, &y)
}

/// The full quadratic model refitted to Table 8 in coded units of [`bbd_ranges`].
pub fn refit_eq5_coded() -> Result<QuadraticFit> {
    let (_, y) = table8_actual()?;
    fit_quadratic(&RSM_FACTORS, &table8_coded()?, &y)
}

/// Levels (−1, +1) of F under which the coded refit, converted to actual units, reproduces the
/// printed eq. (5): 0.3/0.5 (centre 0.4) instead of Table 8's 0.4/0.7 (centre 0.55). A
/// hypothesis about how the factor was entered in Design-Expert, tested in
/// `tests/calibration.rs` and documented in `docs/paper-discrepancies.md`.
pub const EQ5_F_LEVELS_HYPOTHESIS: (f64, f64) = (0.3, 0.5);

/// The coded refit converted to actual units with F coded on [`EQ5_F_LEVELS_HYPOTHESIS`]
/// (D, E, G as in [`bbd_ranges`]).
pub fn refit_with_f_recoded() -> Result<ResponseSurface> {
    let mut ranges = bbd_ranges()?;
    ranges[2] = FactorRange::from_levels(EQ5_F_LEVELS_HYPOTHESIS.0, EQ5_F_LEVELS_HYPOTHESIS.1)?;
    coded_to_actual(&refit_eq5_coded()?.surface, &ranges)
}

/// ANOVA of the refit.
pub fn refit_anova() -> Result<ModelAnova> {
    let (x, y) = table8_actual()?;
    model_anova(&x, &y, &refit_eq5()?.least_squares)
}

/// Per-term tests of the refit in coded units.
pub fn refit_term_tests() -> Result<Vec<TermTest>> {
    term_tests(&RSM_FACTORS, &table8_coded()?, &table8_actual()?.1)
}

/// The paper's eq. (5) as printed (2-decimal coefficients, actual units).
pub fn paper_eq5() -> Result<ResponseSurface> {
    let labelled: Vec<(String, f64)> = tables::eq5_coefficients()?
        .into_iter()
        .map(|c| (c.term, c.coefficient))
        .collect();
    ResponseSurface::from_labelled(&RSM_FACTORS, &labelled)
}

/// One statistic quoted under eq. (5) (`r_squared`, `adj_r_squared`, `cv_percent`,
/// `adeq_precision`, `model_f_value`, `model_p_value`).
pub fn paper_statistic(name: &str) -> Result<f64> {
    tables::eq5_statistics()?
        .into_iter()
        .find(|s| s.statistic == name)
        .map(|s| s.value)
        .ok_or_else(|| {
            SandfishError::invalid(
                "eq5_statistics.statistic",
                name,
                "a row of eq5_statistics.csv",
            )
        })
}

/// Table 9's calibrated D, E, F, G.
pub fn table9_setting() -> Result<Vec<f64>> {
    let rows = tables::table9_calibrated_parameters()?;
    RSM_FACTORS
        .iter()
        .map(|name| {
            rows.iter()
                .find(|r| r.factor.as_deref() == Some(*name))
                .map(|r| r.value_si)
                .ok_or_else(|| SandfishError::invalid("table9.factor", name, "a row of Table 9"))
        })
        .collect()
}
