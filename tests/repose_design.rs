//! The paper's 46 design runs as sandfish runs them (`study::repose_design`): every factor of
//! every run in SI units and inside Table 4's range. (Table 5's shear modulus is stored in Pa in
//! `paper_data/`; read as MPa, the PB runs would be simulated at G × 10⁶, with a time step 1000×
//! shorter, and never finish: this test fails on that.)

use sandfish::study::experiments::repose::{ReposeFactors, ReposePreset};
use sandfish::study::paper::calibration_tables::table4_factor_levels;
use sandfish::study::repose_design::calibrate::calibrate;
use sandfish::study::repose_design::config::{CalibrateConfig, ReplicatePackings, SeedSubset};
use sandfish::study::repose_design::reading::DesignReading;
use sandfish::study::repose_design::run_list::{paper_design, table9_run};
use sandfish::study::repose_design::runner::RunnerOptions;
use sandfish::study::repose_design::tasks::{MAX_SEEDS, design_tasks};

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
    use sandfish::study::experiments::repose::ReposePreset;
    use sandfish::study::repose_design::runner::run_design;
    let dir = std::env::temp_dir().join(format!("sandfish_inputs_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let options = RunnerOptions {
        out_dir: Some(dir.clone()),
        jobs: 1,
        progress: None,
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

fn config(seeds: u64, seed_subset: SeedSubset, only_runs: Option<&[&str]>) -> CalibrateConfig {
    CalibrateConfig {
        preset: ReposePreset::quick(),
        seeds,
        seed_subset,
        only_runs: only_runs.map(|ids| ids.iter().map(|s| s.to_string()).collect()),
        runner: RunnerOptions {
            out_dir: None,
            jobs: 1,
            progress: None,
        },
        verify_seeds: 0,
        readings: vec![DesignReading::AsPrinted],
        replicate_packings: ReplicatePackings::Shared,
    }
}

fn task_ids(config: &CalibrateConfig) -> Vec<String> {
    let (_, tasks) = design_tasks(config).unwrap();
    tasks
        .iter()
        .map(|(run, seed)| format!("{}#{seed}", run.id))
        .collect()
}

#[test]
fn table8_centre_points_are_five_identical_inputs() {
    // Why `--seed-subset bbd02` stands for the five centre points: Table 8 repeats the same set
    // (D 0.105, E 0.45, F 0.55, G 0.3) as runs 2, 12, 16, 20, 29; only the packing differs.
    let design = paper_design().unwrap();
    let centre: Vec<_> = design
        .iter()
        .filter(|r| r.table == "8" && r.factors == design_run("bbd02").factors)
        .map(|r| r.id.as_str())
        .collect();
    assert_eq!(centre, ["bbd02", "bbd12", "bbd16", "bbd20", "bbd29"]);
}

fn design_run(id: &str) -> sandfish::study::repose_design::run_list::DesignRun {
    paper_design()
        .unwrap()
        .into_iter()
        .find(|r| r.id == id)
        .unwrap()
}

#[test]
fn run_selection_and_seed_subsets_give_the_stated_tasks() {
    // Default: Table 9 at every seed first, then seed 1 of the 46 runs, then the PB seeds.
    let all = task_ids(&config(3, SeedSubset::PlackettBurmanAndTable9, None));
    assert_eq!(all.len(), 3 + 46 + 2 * 12);
    assert_eq!(&all[..4], ["table9#1", "table9#2", "table9#3", "pb01#1"]);
    // The paper-scale centre-point set: Table 9 once, the centre point at five seeds.
    let centre = task_ids(&config(
        5,
        SeedSubset::Listed(vec!["bbd02".into()]),
        Some(&["table9", "bbd02"]),
    ));
    assert_eq!(
        centre,
        [
            "table9#1", "bbd02#1", "bbd02#2", "bbd02#3", "bbd02#4", "bbd02#5"
        ]
    );
}

#[test]
fn distinct_replicate_packings_give_each_centre_point_its_own_seeds() {
    // Shared (the default): the five centre points run at the same packing seeds, so they are
    // one run five times. Distinct: the i-th repeat over the whole design (bbd02 0, bbd12 1,
    // bbd16 2, bbd20 3, bbd29 4, whichever runs are selected) runs at seeds i·n + 1..=i·n + n;
    // runs that are not repeats (and the Table 9 set) keep seeds 1..=n.
    let mut cfg = config(
        2,
        SeedSubset::Listed(vec!["bbd02".into(), "bbd12".into(), "bbd29".into()]),
        Some(&["table9", "bbd01", "bbd02", "bbd12", "bbd16", "bbd29"]),
    );
    assert_eq!(
        task_ids(&cfg),
        [
            "table9#1", "bbd01#1", "bbd02#1", "bbd12#1", "bbd16#1", "bbd29#1", "bbd02#2",
            "bbd12#2", "bbd29#2"
        ]
    );
    cfg.replicate_packings = ReplicatePackings::Distinct;
    assert_eq!(
        task_ids(&cfg),
        [
            "table9#1", "bbd01#1", "bbd02#1", "bbd12#3", "bbd16#5", "bbd29#9", "bbd02#2",
            "bbd12#4", "bbd29#10"
        ]
    );
    // Every (factors, packing seed) pair is distinct, which is what the pure error needs.
    let (_, tasks) = design_tasks(&cfg).unwrap();
    for (i, a) in tasks.iter().enumerate() {
        for b in &tasks[..i] {
            assert!(
                a.0.factors != b.0.factors || a.1 != b.1,
                "{} {}",
                a.0.id,
                b.0.id
            );
        }
    }
    // A repeat keeps its seeds when run alone (resuming a folder with other --runs).
    cfg.only_runs = Some(vec!["bbd16".into()]);
    assert_eq!(task_ids(&cfg), ["bbd16#5"]);
    let err = ReplicatePackings::from_name("random")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("calibrate.replicate_packings") && err.contains("random"),
        "{err}"
    );
}

#[test]
fn unknown_run_ids_and_bad_factors_are_refused_before_any_simulation() {
    for (cfg, field, value) in [
        (
            config(1, SeedSubset::All, Some(&["bbd30"])),
            "calibrate.runs",
            "bbd30",
        ),
        (
            config(2, SeedSubset::Listed(vec!["pb13".into()]), None),
            "calibrate.seed_subset",
            "pb13",
        ),
        (config(0, SeedSubset::All, None), "calibrate.seeds", "0"),
        (
            config(u64::MAX, SeedSubset::All, None),
            "calibrate.seeds",
            "18446744073709551615",
        ),
        (
            CalibrateConfig {
                verify_seeds: MAX_SEEDS + 1,
                ..config(1, SeedSubset::All, None)
            },
            "calibrate.verify_seeds",
            "10001",
        ),
    ] {
        let message = design_tasks(&cfg).unwrap_err().to_string();
        assert!(
            message.contains(field) && message.contains(value),
            "{message}"
        );
    }
    let mut cfg = config(1, SeedSubset::All, None);
    cfg.readings = vec![DesignReading::SurfaceEnergyScaled(-1.0)];
    let message = calibrate(&cfg).unwrap_err().to_string();
    assert!(message.contains("surface_energy_factor"), "{message}");
}

#[test]
fn friction_readings_exchange_the_named_columns_only() {
    // PB run 6 prints E = 1.2, F = 0.1, H = 1.2, J = 0.7.
    let mut cfg = config(1, SeedSubset::All, Some(&["pb06"]));
    let factors = |cfg: &CalibrateConfig| design_tasks(cfg).unwrap().1[0].0.factors;
    let printed = factors(&cfg);
    assert_eq!(
        (printed.static_friction_pp, printed.rolling_friction_pp),
        (1.2, 0.1)
    );
    cfg.readings = vec![DesignReading::friction_from_name("swapped-pp").unwrap()];
    let pp = factors(&cfg);
    assert_eq!((pp.static_friction_pp, pp.rolling_friction_pp), (0.1, 1.2));
    assert_eq!((pp.static_friction_pw, pp.rolling_friction_pw), (1.2, 0.7));
    cfg.readings = vec![DesignReading::friction_from_name("swapped-all").unwrap()];
    let all = factors(&cfg);
    assert_eq!(
        (all.static_friction_pw, all.rolling_friction_pw),
        (0.7, 1.2)
    );
    assert_eq!(
        ReposeFactors {
            static_friction_pp: printed.static_friction_pp,
            rolling_friction_pp: printed.rolling_friction_pp,
            static_friction_pw: printed.static_friction_pw,
            rolling_friction_pw: printed.rolling_friction_pw,
            ..all
        },
        printed,
        "nothing else changes"
    );
    assert!(
        DesignReading::friction_from_name("swapped")
            .unwrap_err()
            .to_string()
            .contains("friction_reading")
    );
}

/// The paper's analysis re-done on a set of angles (`repose_design::recalibration::recalibrate`), fed
/// the paper's own 46 angles, is the paper's chain: Table 6's effects, run 4 of Table 7 as the
/// closest to 53°, eq. (5) as refitted from Table 8, and a 53° setting inside the cube.
#[test]
fn recalibration_of_the_papers_own_angles_is_the_papers_chain() {
    use sandfish::study::calibration::paper_chain;
    use sandfish::study::repose_design::recalibration::recalibrate;
    use sandfish::study::repose_design::summary::RunSummary;
    // Each run at its own packing seed, as EDEM's random fills were.
    let summaries: Vec<RunSummary> = paper_design()
        .unwrap()
        .into_iter()
        .zip(1..)
        .map(|(run, seed)| {
            let a = run.paper_angle_deg.unwrap();
            RunSummary {
                run,
                seeds: vec![seed],
                angles_deg: vec![a],
                mean_deg: a,
                seed_sd_deg: None,
                at_rest: true,
                failed_seeds: 0,
                pile_heights_m: vec![0.02],
            }
        })
        .collect();
    let rc = recalibrate(&summaries).unwrap();
    // Same code, same numbers: equal to the last bit.
    assert_eq!(rc.screening.as_ref().unwrap(), &rc.paper_screening);
    assert_eq!(rc.closest_climbing_run, Some(4));
    let refit = paper_chain::refit_eq5().unwrap();
    assert_eq!(rc.fit.surface.coefficients, refit.surface.coefficients);
    // Its ANOVA is the paper-chain refit's, and the paper's centre points (48.54–53.52°) give a
    // lack-of-fit test on (10, 4) degrees of freedom (29 runs − 15 terms = 14 residual d.o.f.,
    // less 4 of pure error), in the sandfish column and in the paper's.
    let anova = rc.anova.as_ref().unwrap();
    assert_eq!(anova, &paper_chain::refit_anova().unwrap());
    let lof = anova
        .lack_of_fit
        .as_ref()
        .expect("pure error from the replicates");
    assert_eq!((lof.df_lack_of_fit, lof.df_pure_error), (10, 4));
    let md = rc.markdown().unwrap();
    assert!(md.contains("**ANOVA of the refit**"), "{md}");
    assert_eq!(md.matches("F(10, 4)").count(), 2, "{md}");
    // The same angles with the replicates at one shared seed are not independent repeats: no
    // lack-of-fit test in sandfish's column (the paper's keeps its own).
    let mut shared = summaries.clone();
    for s in &mut shared {
        s.seeds = vec![1];
    }
    let rc_shared = recalibrate(&shared).unwrap();
    assert!(rc_shared.replicates_share_packings);
    assert!(rc_shared.anova.as_ref().unwrap().lack_of_fit.is_none());
    let md = rc_shared.markdown().unwrap();
    assert!(md.contains("share packing seeds"), "{md}");
    assert_eq!(md.matches("F(10, 4)").count(), 1, "{md}");
    // Identical replicates (a deterministic engine at one seed) leave no pure error, and the
    // summary says so instead of printing an infinite F.
    let mut identical = summaries.clone();
    let centre_angle = identical
        .iter()
        .find(|s| s.run.id == "bbd02")
        .unwrap()
        .mean_deg;
    for s in identical
        .iter_mut()
        .filter(|s| ["bbd02", "bbd12", "bbd16", "bbd20", "bbd29"].contains(&s.run.id.as_str()))
    {
        s.mean_deg = centre_angle;
    }
    let flat = recalibrate(&identical).unwrap();
    assert!(!flat.replicates_share_packings);
    assert!(flat.anova.as_ref().unwrap().lack_of_fit.is_none());
    assert!(flat.markdown().unwrap().contains("no pure error"));
    let best = rc.solutions.first().expect("a 53° solution");
    // The desirability falls linearly from 1 at 53° to 0 at 53 ± 10°, so d > 0.99 is
    // |ŷ − 53°| < 0.1°: the refitted surface reaches 53° inside the Box–Behnken cube.
    assert!(best.desirability > 0.99, "{best:?}");
    let v = rc.verification_factors().expect("verification run");
    let centre = ReposeFactors::table4_centre();
    assert_eq!(v.surface_energy_j_m2, centre.surface_energy_j_m2);
    assert_eq!(v.restitution_pp, best.actual[0]);
    // Standing columns (no angle) in the screen and on the path leave those steps with the
    // runs named and the rest of the chain as it was: the fit uses the Box–Behnken runs alone.
    let mut standing = summaries.clone();
    for s in standing
        .iter_mut()
        .filter(|s| ["pb02", "pb12", "sa4"].contains(&s.run.id.as_str()))
    {
        s.mean_deg = f64::NAN;
    }
    let partial = recalibrate(&standing).unwrap();
    let why = partial.screening.as_ref().unwrap_err();
    assert!(why.contains("pb02, pb12"), "{why}");
    assert_eq!(partial.climbing[3], (4, None));
    assert_eq!(partial.climbing[2].1, rc.climbing[2].1);
    // Without run 4 (4.2 % from 53°), run 5 (62.55°, 18.0 %) is closer than run 3 (42.67°, 19.5 %).
    assert_eq!(
        partial.closest_climbing_run,
        Some(5),
        "{:?}",
        partial.climbing
    );
    assert_eq!(
        partial.fit.surface.coefficients,
        rc.fit.surface.coefficients
    );
    assert_eq!(partial.solutions, rc.solutions);
    let md = partial.markdown().unwrap();
    assert!(
        md.contains("sandfish's are not computed: no angle at pb02, pb12,"),
        "{md}"
    );
    assert!(md.contains("| 4 | no angle |"), "{md}");
    // A Box–Behnken run without an angle stops the chain with the run named.
    let mut missing = summaries.clone();
    let hole = missing.iter_mut().find(|s| s.run.id == "bbd05").unwrap();
    hole.mean_deg = f64::NAN;
    let err = recalibrate(&missing).unwrap_err().to_string();
    assert!(err.contains("bbd05") && err.contains("all 29"), "{err}");
}
