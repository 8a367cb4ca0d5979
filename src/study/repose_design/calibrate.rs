//! The whole comparison: the design's runs (and the Table 9 set), the paper's analysis re-done on
//! their angles, and the verification run at the 53° solution.

use super::agreement::{Agreement, RankAgreement, agreement, rank_agreement};
use super::config::CalibrateConfig;
use super::reading::read_factors;
use super::recalibration::{Recalibration, recalibrate};
use super::run_list::{DesignRun, verification_id};
use super::run_record::RunRecord;
use super::runner::run_design;
use super::summary::{RunSummary, summarize};
use super::tasks::design_tasks;
use crate::Result;
use crate::study::calibration::paper_chain::TARGET_REPOSE_DEG;

/// Everything the 46-run comparison produced.
#[derive(Debug, Clone)]
pub struct CalibrateOutcome {
    pub summaries: Vec<RunSummary>,
    /// Agreement over the 46 runs of Tables 5, 7, 8.
    pub agreement: Option<Agreement>,
    /// Agreement in order with the standing columns ranked on top.
    pub rank_agreement: Option<RankAgreement>,
    /// The Table 9 set (seed-averaged).
    pub table9: Option<RunSummary>,
    /// The paper's analysis on sandfish's angles (None if some run gave no angle).
    pub recalibration: std::result::Result<Recalibration, String>,
    /// The verification run at the recalibrated 53° solution.
    pub verification: Option<RunSummary>,
    /// Records of every task (including the verification), task order.
    pub records: Vec<RunRecord>,
}

/// Runs the 46 runs (+ Table 9, + verification) and analyses them.
pub fn calibrate(config: &CalibrateConfig) -> Result<CalibrateOutcome> {
    let (design, tasks) = design_tasks(config)?;
    let mut records = run_design(&tasks, &config.preset, &config.runner)?;
    let summaries = summarize(&design, &records);
    let compared: Vec<RunSummary> = summaries
        .iter()
        .filter(|s| s.run.table != "9")
        .cloned()
        .collect();
    let recalibration = recalibrate(&summaries).map_err(|e| e.to_string());
    let mut verification = None;
    if config.verify_seeds > 0
        && let Ok(rc) = &recalibration
        && let Some(factors) = rc.verification_factors()
    {
        let factors = read_factors(&config.readings, factors);
        let run = DesignRun {
            id: verification_id(&factors),
            table: "verify".into(),
            run: 1,
            factors,
            paper_angle_deg: Some(TARGET_REPOSE_DEG),
        };
        let vtasks: Vec<(DesignRun, u64)> = (1..=config.verify_seeds)
            .map(|s| (run.clone(), s))
            .collect();
        let vrecords = run_design(&vtasks, &config.preset, &config.runner)?;
        verification = summarize(std::slice::from_ref(&run), &vrecords)
            .into_iter()
            .next();
        records.extend(vrecords);
    }
    Ok(CalibrateOutcome {
        agreement: agreement(&compared),
        rank_agreement: rank_agreement(&compared),
        table9: summaries.iter().find(|s| s.run.table == "9").cloned(),
        summaries,
        recalibration,
        verification,
        records,
    })
}
