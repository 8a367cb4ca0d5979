//! Report section "Angle of repose: the paper's 46 runs in sandfish": the 46 parameter sets of
//! Tables 5, 7 and 8 and the Table 9 set through the lifting-cylinder test at quick scale, beside
//! the paper's angles, with the paper's analysis re-done on sandfish's angles
//! (`docs/repose.md`, "Simulation set-up").

use super::Section;
use crate::Result;
use crate::study::experiments::repose::ReposePreset;
use crate::study::repose_design::calibrate::calibrate;
use crate::study::repose_design::config::{CalibrateConfig, ReplicatePackings, SeedSubset};
use crate::study::repose_design::reading::DesignReading;
use crate::study::repose_design::results_table::{parity_plot, results_csv};
use crate::study::repose_design::runner::{RunCounts, RunnerOptions};
use std::path::PathBuf;
use std::sync::Arc;

/// Packing seeds of the Table 9 set in the report (the other runs: seed 1).
pub const REPORT_SEEDS: u64 = 3;

/// The section, with `repose_quick_results.csv` and `repose_quick_parity.svg`. Runs the
/// simulations on two threads (about 8 minutes on two idle cores), counting them in `progress`.
pub fn section(progress: Option<Arc<RunCounts>>, runs_dir: Option<PathBuf>) -> Result<Section> {
    let preset = ReposePreset::quick();
    let started = std::time::Instant::now();
    let outcome = calibrate(&CalibrateConfig {
        preset: preset.clone(),
        seeds: REPORT_SEEDS,
        seed_subset: SeedSubset::Table9,
        only_runs: None,
        runner: RunnerOptions {
            out_dir: runs_dir,
            jobs: 2,
            progress,
        },
        verify_seeds: REPORT_SEEDS,
        readings: vec![DesignReading::AsPrinted],
        replicate_packings: ReplicatePackings::Shared,
    })?;
    let mut md = format!(
        "The paper's 46 calibration parameter sets (Tables 5, 7, 8; the factors a table does not \
         list at Table 4's centre levels) and the Table 9 set, each run through sandfish's \
         lifting-cylinder test at the `quick` scale (coarse graining k = {}, fixed apparatus: \
         {} mm cylinder radius, {} mm fill, lift {} m/s; set-up and criteria in docs/repose.md). \
         The quick scale is for speed, not fidelity: compare with caution. Seeds: Table 9 set \
         {} packing seeds, every other run seed 1. Computed in {:.0} s.\n\n",
        preset.coarse_grain_k,
        preset.cylinder_radius_m * 1e3,
        preset.fill_height_m * 1e3,
        preset.lift_speed_m_s,
        REPORT_SEEDS,
        started.elapsed().as_secs_f64()
    );
    md.push_str(&outcome.markdown(&preset));
    md.push_str("\n![parity](repose_quick_parity.svg)\n");
    Ok(Section {
        title: "Angle of repose: the paper's 46 runs in sandfish (quick scale)".into(),
        markdown: md,
        files: vec![
            (
                "repose_quick_results.csv".into(),
                results_csv(&outcome.summaries),
            ),
            (
                "repose_quick_parity.svg".into(),
                parity_plot(&outcome.summaries, &preset.name).to_svg(),
            ),
        ],
    })
}
