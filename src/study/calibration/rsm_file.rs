//! `sandfish rsm fit FILE.csv`: a response-surface analysis of any CSV design.
//!
//! Format: a header row, then one row per run. A `response_deg` column holds the response, an
//! optional `run` column is ignored, every other column is a factor (its name is the header).
//! Lines starting with `#` are comments. Factors are coded on their observed min/max, which
//! for a Box–Behnken or central composite design are the design's ±1 levels.

use crate::study::calibration::anova::{model_anova, term_tests};
use crate::study::calibration::box_behnken::{FactorRange, to_coded_units};
use crate::study::calibration::inverse::{InverseSearch, TargetDesirability, inverse_solutions};
use crate::study::calibration::response_surface::fit_quadratic;
use crate::study::calibration::text;
use crate::{Result, SandfishError};
use std::path::Path;

/// A design read from CSV: factor names, points (`[run][factor]`) and responses.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignData {
    /// Factor column names, in file order.
    pub factor_names: Vec<String>,
    /// Factor settings per run.
    pub points: Vec<Vec<f64>>,
    /// `response_deg` per run.
    pub responses: Vec<f64>,
}

/// Parse a design CSV (see module docs); `source` names the file in error messages.
pub fn parse_design_csv(source: &str, text: &str) -> Result<DesignData> {
    let fmt = |message: String| SandfishError::Format {
        path: source.to_string(),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| fmt(format!("header: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let response_col = header
        .iter()
        .position(|h| h == "response_deg")
        .ok_or_else(|| fmt(format!("no `response_deg` column (header: {header:?})")))?;
    let factor_cols: Vec<usize> = (0..header.len())
        .filter(|&j| j != response_col && header[j] != "run")
        .collect();
    if factor_cols.is_empty() {
        return Err(fmt(
            "no factor columns besides `run` and `response_deg`".into()
        ));
    }
    let mut points = Vec::new();
    let mut responses = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| fmt(format!("data row {}: {e}", row + 1)))?;
        let value = |j: usize| -> Result<f64> {
            let cell = record.get(j).unwrap_or("");
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    fmt(format!(
                        "data row {}, column `{}`: `{cell}` is not a finite number",
                        row + 1,
                        header[j]
                    ))
                })
        };
        points.push(
            factor_cols
                .iter()
                .map(|&j| value(j))
                .collect::<Result<Vec<_>>>()?,
        );
        responses.push(value(response_col)?);
    }
    if points.is_empty() {
        return Err(fmt("no data rows".into()));
    }
    Ok(DesignData {
        factor_names: factor_cols.iter().map(|&j| header[j].clone()).collect(),
        points,
        responses,
    })
}

/// Read a design CSV from disk.
pub fn read_design_csv(path: &Path) -> Result<DesignData> {
    let text = std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))?;
    parse_design_csv(&path.display().to_string(), &text)
}

/// Observed min/max of every factor (its coding range).
pub fn observed_ranges(data: &DesignData) -> Result<Vec<FactorRange>> {
    (0..data.factor_names.len())
        .map(|j| {
            let lo = data
                .points
                .iter()
                .map(|p| p[j])
                .fold(f64::INFINITY, f64::min);
            let hi = data
                .points
                .iter()
                .map(|p| p[j])
                .fold(f64::NEG_INFINITY, f64::max);
            FactorRange::from_levels(lo, hi).map_err(|_| {
                SandfishError::invalid(
                    format!("design.{}", data.factor_names[j]),
                    format!("constant {lo}"),
                    "at least two levels",
                )
            })
        })
        .collect()
}

/// Text report: coefficients (actual and coded units), ANOVA and fit statistics, and with a
/// target the inverse-calibration solutions (desirability limits: observed response min/max).
pub fn rsm_fit_report(data: &DesignData, target: Option<f64>) -> Result<String> {
    let names: Vec<&str> = data.factor_names.iter().map(String::as_str).collect();
    let ranges = observed_ranges(data)?;
    let fit = fit_quadratic(&names, &data.points, &data.responses)?;
    let coded_points = to_coded_units(&data.points, &ranges);
    let coded = fit_quadratic(&names, &coded_points, &data.responses)?;
    let anova = model_anova(&data.points, &data.responses, &fit.least_squares)?;
    let terms = term_tests(&names, &coded_points, &data.responses)?;
    let mut out = format!(
        "full quadratic model, {} runs, {} factors\n\ncoefficients, actual units\n{}\n\
         coefficients, coded units (observed min/max = -1/+1)\n{}\nANOVA (terms in coded units)\n{}",
        data.points.len(),
        names.len(),
        text::surface_table(&fit.surface),
        text::surface_table(&coded.surface),
        text::anova_table(&anova, &terms)
    );
    if let Some(t) = target {
        let lo = data.responses.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = data
            .responses
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let d = TargetDesirability::new(lo, t, hi)?;
        let sols = inverse_solutions(&fit.surface, &ranges, &d, &InverseSearch::default())?;
        out.push_str(&format!(
            "\ninverse calibration: target {t} (desirability limits {lo} .. {hi}), \
             ranked by desirability then coded distance from the centre\n{}",
            text::solutions_table(&data.factor_names, &sols)
        ));
        if sols.is_empty() {
            out.push_str("no setting inside the design region reaches the target\n");
        }
    }
    Ok(out)
}
