//! The paper's 46 design runs as sandfish runs them (`experiments::repose_design`): every factor
//! of every run in SI units and inside Table 4's range. (A first version read Table 5's shear
//! modulus, stored in Pa in `paper_data/`, as MPa: the PB runs were simulated at G × 10⁶, a time
//! step 1000× shorter, and never finished; this test fails on that.)

use sandfish::experiments::repose::ReposeFactors;
use sandfish::experiments::repose_design::{paper_design, table9_run};
use sandfish::paper::calibration_tables::table4_factor_levels;

#[test]
fn every_design_run_lies_inside_table4_in_si_units() {
    let levels = table4_factor_levels().unwrap();
    let design = paper_design().unwrap();
    assert_eq!(design.len(), 12 + 5 + 29);
    for run in design.iter().chain(std::iter::once(&table9_run())) {
        // paper_columns gives C in MPa; Table 4's file holds Pa.
        let mut v = run.factors.paper_columns();
        v[2] *= 1e6;
        for (value, level) in v.iter().zip(&levels) {
            let (lo, hi) = (level.level_minus1, level.level_plus1);
            // Exact comparison: the design values are Table 4's levels or points between them,
            // copied from the paper's tables (no arithmetic), so no round-off slack is needed.
            assert!(
                (lo..=hi).contains(value),
                "{} factor {}: {value} outside Table 4's [{lo}, {hi}] {}",
                run.id,
                level.factor,
                level.unit_si
            );
        }
    }
}

#[test]
fn table5_run1_is_read_in_si() {
    let pb01 = &paper_design().unwrap()[0];
    assert_eq!(pb01.id, "pb01");
    // Table 5 run 1 prints C = 30 MPa.
    assert_eq!(pb01.factors.shear_modulus_pa, 30e6);
    // from_si_columns and from_paper_columns agree on the same set in their own units.
    let mut si = ReposeFactors::table9().paper_columns();
    si[2] *= 1e6;
    assert_eq!(ReposeFactors::from_si_columns(si), ReposeFactors::table9());
}

#[test]
fn a_results_folder_refuses_runs_from_other_inputs() {
    use sandfish::experiments::repose::ReposePreset;
    use sandfish::experiments::repose_design::{RunnerOptions, run_design};
    let dir = std::env::temp_dir().join(format!("sandfish_inputs_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let options = RunnerOptions {
        out_dir: Some(dir.clone()),
        jobs: 1,
        progress: false,
    };
    // No tasks: only the folder's inputs record is written and compared (no simulation).
    let quick = ReposePreset::quick();
    run_design(&[], &quick, &options).unwrap();
    assert!(dir.join("runs/inputs.txt").exists());
    run_design(&[], &quick, &options).expect("same inputs resume");
    let coarser = ReposePreset {
        coarse_grain_k: 3.0,
        ..quick
    };
    let err = run_design(&[], &coarser, &options).unwrap_err().to_string();
    assert!(
        err.contains("calibrate.out") && err.contains("inputs.txt"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
