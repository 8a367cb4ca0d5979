//! The design's parameter sets: every run of the paper's Tables 5, 7 and 8 and the Table 9 set,
//! with their ids (`pb01`–`pb12`, `sa1`–`sa5`, `bbd01`–`bbd29`, `table9`).

use crate::study::experiments::repose::ReposeFactors;
use crate::study::paper::calibration_tables as tables;
use crate::{Result, SandfishError};

/// One parameter set of the paper's design.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRun {
    /// Stable identifier: `pb01`–`pb12`, `sa1`–`sa5`, `bbd01`–`bbd29`.
    pub id: String,
    /// Which table: `5`, `7` or `8` (or `verify` for a verification run).
    pub table: String,
    /// Run number within the table.
    pub run: u32,
    /// The ten factors.
    pub factors: ReposeFactors,
    /// The paper's simulated angle (degrees), if it has one.
    pub paper_angle_deg: Option<f64>,
}

/// Every run of Tables 5, 7 and 8 (46), the factors the tables do not list at Table 4's centre
/// levels, as §3.2.2 states ("the levels of other factors were set at the median value").
pub fn paper_design() -> Result<Vec<DesignRun>> {
    let mut runs = Vec::new();
    for r in tables::table5_plackett_burman()? {
        runs.push(DesignRun {
            id: format!("pb{:02}", r.run),
            table: "5".into(),
            run: r.run,
            factors: ReposeFactors::from_si_columns(r.factor_values()),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    for r in tables::table7_steepest_ascent()? {
        runs.push(DesignRun {
            id: format!("sa{}", r.run),
            table: "7".into(),
            run: r.run,
            factors: ReposeFactors::with_defg(r.d, r.e, r.f, r.g),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    for r in tables::table8_box_behnken()? {
        runs.push(DesignRun {
            id: format!("bbd{:02}", r.run),
            table: "8".into(),
            run: r.run,
            factors: ReposeFactors::with_defg(r.d, r.e, r.f, r.g),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    Ok(runs)
}

/// The Table 9 set as a design run (paper's measured target 53°).
pub fn table9_run() -> DesignRun {
    DesignRun {
        id: "table9".into(),
        table: "9".into(),
        run: 1,
        factors: ReposeFactors::table9(),
        paper_angle_deg: Some(crate::study::calibration::paper_chain::TARGET_REPOSE_DEG),
    }
}

/// The design's run ids in task order (Tables 5, 7, 8, then `table9`): what `--runs` and a
/// listed seed subset accept.
fn design_run_ids() -> Result<Vec<String>> {
    let mut ids: Vec<String> = paper_design()?.into_iter().map(|r| r.id).collect();
    ids.push(table9_run().id);
    Ok(ids)
}

/// Checks that every id names a design run; the error names the first one that does not.
pub fn check_run_ids(field: &str, ids: &[String]) -> Result<()> {
    let known = design_run_ids()?;
    match ids.iter().find(|id| !known.contains(id)) {
        Some(bad) => Err(SandfishError::invalid(
            field,
            bad,
            "run ids of Tables 5, 7, 8 (pb01..pb12, sa1..sa5, bbd01..bbd29) or table9",
        )),
        None => Ok(()),
    }
}

/// The id (and record file name) of the verification run at `factors`: `verify-` and the
/// FNV-1a hash of the factors' exact Debug text. A folder resumed with more runs or other
/// replicate packings may reach another 53° solution; its verification is then a new run, never
/// the record of the old solution read back under the same name.
pub fn verification_id(factors: &ReposeFactors) -> String {
    let text = format!("{factors:?}");
    format!(
        "verify-{:016x}",
        crate::engine::record::hash::fnv1a_64(text.as_bytes())
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verification_id_is_the_fnv_hash_of_the_exact_factors() {
        // Pinned, so that the record name of a verification is the same on every machine; the
        // value is FNV-1a of the text after `table9 ` on the table9 line of
        // validation/reference/repose_quick/runs/inputs.txt (the factors' Debug text), computed
        // independently in Python.
        let table9 = table9_run().factors;
        assert_eq!(verification_id(&table9), "verify-a58f1b8075addd94");
        let mut nudged = table9;
        nudged.static_friction_pp = f64::from_bits(table9.static_friction_pp.to_bits() + 1);
        assert_ne!(verification_id(&nudged), verification_id(&table9));
    }
}
