//! Verification of the design-of-experiments chain (`src/calibration/`) and its application to
//! the paper's Tables 5–9 and eq. (5). Known-answer tests on synthetic data first, then the
//! paper: each test pins what the paper's data give; where that differs from the paper's printed
//! number the difference is documented in `docs/paper-discrepancies.md` (## Calibration statistics).

use sandfish::study::calibration::anova::{f_upper_tail, model_anova, pure_error};
use sandfish::study::calibration::box_behnken::{
    FactorRange, box_behnken_design, check_box_behnken, to_actual_units, to_coded_units,
};
use sandfish::study::calibration::inverse::{
    InverseSearch, TargetDesirability, evaluate_setting, inverse_solutions,
};
use sandfish::study::calibration::paper_chain as chain;
use sandfish::study::calibration::plackett_burman::{
    PB12_GENERATOR, analyze_screening, check_two_level_design, cyclic_shift_of,
    plackett_burman_design,
};
use sandfish::study::calibration::response_surface::{
    ResponseSurface, coded_to_actual, fit_quadratic, least_squares, quadratic_terms,
};
use sandfish::study::calibration::steepest_ascent::{closest_run, relative_error_percent};
use sandfish::study::calibration::text;
use sandfish::study::paper::calibration_tables as tables;

// ---------------------------------------------------------------- synthetic known answers

#[test]
fn pb12_from_generator_is_balanced_orthogonal_and_cyclic() {
    let design = plackett_burman_design(&PB12_GENERATOR).unwrap();
    assert_eq!(design.len(), 12);
    let check = check_two_level_design(&design).unwrap();
    assert!(check.is_orthogonal_and_balanced(), "{check:?}");
    for (k, row) in design.iter().take(11).enumerate() {
        assert_eq!(cyclic_shift_of(row, &PB12_GENERATOR), Some(k));
    }
    assert!(design[11].iter().all(|&v| v == -1.0));
}

#[test]
fn pb_effects_of_an_exact_linear_model_are_twice_its_slopes() {
    // y = 40 + Σ βⱼxⱼ exactly; on an orthogonal ±1 design the effect (mean(+) − mean(−)) is 2βⱼ
    // and the total sum of squares is Σ N·βⱼ² = Σ SSⱼ. Only round-off of 12-term sums (~1e-13) remains.
    let design = plackett_burman_design(&PB12_GENERATOR).unwrap();
    let beta = [3.0, -1.5, 0.25, 0.0, 7.0, -2.0, 1.0, 0.5, -0.75, 4.0, 0.0];
    let y: Vec<f64> = design
        .iter()
        .map(|r| 40.0 + r.iter().zip(&beta).map(|(x, b)| x * b).sum::<f64>())
        .collect();
    let names = ["A", "B", "C", "D", "E", "F", "G", "H", "J", "K", "L"];
    let dummy: Vec<bool> = names.iter().map(|&n| n == "L").collect();
    let a = analyze_screening(&names, &design, &y, &dummy).unwrap();
    for (e, b) in a.effects.iter().zip(&beta) {
        assert!(
            (e.effect - 2.0 * b).abs() < 1e-12,
            "{} {}",
            e.name,
            e.effect
        );
        assert!((e.sum_of_squares - 12.0 * b * b).abs() < 1e-10);
    }
    let ss_sum: f64 = a.effects.iter().map(|e| e.sum_of_squares).sum();
    assert!((ss_sum - a.total_sum_of_squares).abs() < 1e-9);
    // Largest |β| (E = 7) ranks first; the dummy is not ranked.
    assert_eq!(a.effects[4].rank, Some(1));
    assert_eq!(a.effects[10].rank, None);
}

#[test]
fn box_behnken_generator_codes_and_checks() {
    let coded = box_behnken_design(4, 5).unwrap();
    assert_eq!(coded.len(), 29);
    let check = check_box_behnken(&coded, 0.0).unwrap();
    assert!(check.is_box_behnken());
    assert_eq!(check.n_centre, 5);
    let ranges = [
        FactorRange::from_levels(0.01, 0.2).unwrap(),
        FactorRange::from_levels(0.2, 0.7).unwrap(),
        FactorRange::from_levels(0.4, 0.7).unwrap(),
        FactorRange::from_levels(0.2, 0.4).unwrap(),
    ];
    let back = to_coded_units(&to_actual_units(&coded, &ranges), &ranges);
    for (a, b) in coded.iter().flatten().zip(back.iter().flatten()) {
        // Two affine maps of numbers ≤ 1 in size: round-off ~1e-15.
        assert!((a - b).abs() < 1e-12);
    }
    // A run off the design is detected.
    let mut bad = coded.clone();
    bad[3] = vec![1.0, 1.0, 1.0, 0.0];
    assert_eq!(check_box_behnken(&bad, 0.0).unwrap().other_runs, vec![3]);
}

/// A known quadratic in D, E, F, G (actual units) used by the exact-recovery tests.
fn known_surface() -> ResponseSurface {
    let terms = quadratic_terms(4);
    let coefficients: Vec<f64> = (0..terms.len())
        .map(|i| ((i * 37 % 11) as f64 - 5.0) * 10.0 + 0.5 * i as f64)
        .collect();
    ResponseSurface {
        factor_names: ["D", "E", "F", "G"].iter().map(|s| s.to_string()).collect(),
        terms,
        coefficients,
    }
}

#[test]
fn quadratic_fit_recovers_an_exact_quadratic_to_round_off() {
    let truth = known_surface();
    let ranges = chain::bbd_ranges().unwrap();
    let x = to_actual_units(&box_behnken_design(4, 5).unwrap(), &ranges);
    let y: Vec<f64> = x.iter().map(|p| truth.predict(p)).collect();
    let fit = fit_quadratic(&["D", "E", "F", "G"], &x, &y).unwrap();
    for (b, t) in fit.surface.coefficients.iter().zip(&truth.coefficients) {
        // Backward-stable QR: relative error ≲ κ(X_scaled)·ε. Observed: ≤ 4e-13 on coefficients
        // of size ≤ 60 (7e-15 relative); 1e-9 relative leaves a 1e3 margin for other platforms'
        // summation orders while any formula error would be O(1).
        assert!((b - t).abs() < 1e-9 * 60.0, "{b} vs {t}");
    }
    let lev: f64 = fit.least_squares.leverages.iter().sum();
    assert!((lev - 15.0).abs() < 1e-10, "trace of the hat matrix is p");
    // The same fit in coded units, converted back, is the same polynomial.
    let coded = fit_quadratic(&["D", "E", "F", "G"], &to_coded_units(&x, &ranges), &y).unwrap();
    let converted = coded_to_actual(&coded.surface, &ranges).unwrap();
    for (a, b) in converted.coefficients.iter().zip(&truth.coefficients) {
        assert!((a - b).abs() < 1e-9 * 60.0);
    }
}

#[test]
fn anova_identities_hold_on_noisy_synthetic_data() {
    // Deterministic "noise" (a fixed pattern) on the BBD: check SS_T = SS_M + SS_E,
    // R²_adj from R², pure error from the five centre runs, p-values from statrs.
    let truth = known_surface();
    let x = box_behnken_design(4, 5).unwrap();
    let y: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(i, p)| truth.predict(p) + ((i * 7919 % 13) as f64 - 6.0) * 0.3)
        .collect();
    let fit = fit_quadratic(&["D", "E", "F", "G"], &x, &y).unwrap();
    let a = model_anova(&x, &y, &fit.least_squares).unwrap();
    assert!((a.ss_model + a.ss_residual - a.ss_total).abs() < 1e-9 * a.ss_total);
    let adj = 1.0 - (1.0 - a.r_squared) * 28.0 / 14.0;
    assert!((a.adj_r_squared - adj).abs() < 1e-12);
    let centre: Vec<f64> = (24..29).map(|i| y[i]).collect();
    let m = centre.iter().sum::<f64>() / 5.0;
    let ss_pe: f64 = centre.iter().map(|v| (v - m).powi(2)).sum();
    assert_eq!(pure_error(&x, &y).1, 4);
    assert!((pure_error(&x, &y).0 - ss_pe).abs() < 1e-12);
    // F(1, 1) upper tail at 1 is exactly 1/2 (median of F(1,1) is 1).
    assert!((f_upper_tail(1.0, 1.0, 1.0).unwrap() - 0.5).abs() < 1e-12);
}

#[test]
fn least_squares_rejects_bad_designs() {
    assert!(least_squares(&[], &[]).is_err());
    // Two identical columns: rank deficient.
    let x = vec![vec![1.0, 1.0], vec![1.0, 1.0], vec![1.0, 1.0]];
    assert!(least_squares(&x, &[1.0, 2.0, 3.0]).is_err());
    // Fewer runs than terms.
    let x = vec![vec![1.0, 2.0, 3.0]];
    assert!(least_squares(&x, &[1.0]).is_err());
}

#[test]
fn target_desirability_is_piecewise_linear() {
    let d = TargetDesirability::new(30.0, 50.0, 70.0).unwrap();
    assert_eq!(d.value(50.0), 1.0);
    assert_eq!(d.value(40.0), 0.5);
    assert_eq!(d.value(65.0), 0.25);
    assert_eq!(d.value(29.0), 0.0);
    assert!(TargetDesirability::new(30.0, 80.0, 70.0).is_err());
}

// ---------------------------------------------------------------- the paper: Tables 5 and 6

#[test]
fn table5_is_a_cyclic_plackett_burman_design() {
    let (coded, _) = chain::table5_coded().unwrap();
    let check = check_two_level_design(&coded).unwrap();
    assert!(check.is_orthogonal_and_balanced(), "{check:?}");
    // Every run but one is the standard generator shifted; each shift once; the other run all −.
    let mut shifts: Vec<usize> = coded
        .iter()
        .filter_map(|r| cyclic_shift_of(r, &PB12_GENERATOR))
        .collect();
    shifts.sort();
    assert_eq!(shifts, (0..11).collect::<Vec<_>>());
    let minus: Vec<usize> = (0..12)
        .filter(|&i| coded[i].iter().all(|&v| v == -1.0))
        .collect();
    assert_eq!(minus, vec![7], "run 8 is the all-minus run");
}

#[test]
fn table6_recomputed_from_table5() {
    let a = chain::recompute_table6().unwrap();
    let printed = tables::table6_pb_significance().unwrap();
    let ours = |name: &str| a.effects.iter().find(|e| e.name == name).unwrap();
    // Design-Expert's "standardized effect" is the effect in coded units (mean(+) − mean(−)):
    // printed to 2 decimals, so agreement within 0.005 (+1e-9 for binary round-off) for the
    // eight factors A, B, C, D, E, G, H, K.
    for name in ["A", "B", "C", "D", "E", "G", "H", "K"] {
        let p = printed.iter().find(|r| r.factor == name).unwrap();
        assert!(
            (ours(name).effect - p.standardized_effect).abs() <= 0.005 + 1e-9,
            "{name}: {} vs {}",
            ours(name).effect,
            p.standardized_effect
        );
    }
    // The t-value definition (effect / se from the dummy column L) does not reproduce them:
    // D's t is −0.902, printed −4.84.
    assert!((ours("D").t_value.unwrap() + 0.9020).abs() < 5e-5);
    // F and J: Table 5 gives 20.1617 and 6.2717; Table 6 prints 10.16 and 1.27 (differences of
    // exactly 10.00 and 5.00 at the printed precision). Pinned to what the data give.
    assert!((ours("F").effect - 20.161_667).abs() < 1e-6);
    assert!((ours("J").effect - 6.271_667).abs() < 1e-6);
    // The printed "AB" row (−5.37) has the magnitude of the dummy column L's effect (+5.3717).
    assert!((ours("L").effect - 5.371_667).abs() < 1e-6);
    // Sums of squares N·effect²/4 and the total: 1705.70 from Table 5, 600.4547 summing Table 6 (five-figure sums).
    assert!((a.total_sum_of_squares - 1705.699425).abs() < 1e-6);
    let printed_total: f64 = printed.iter().map(|r| r.sum_of_squares).sum();
    assert!((printed_total - 600.4547).abs() < 1e-9);
    // Ranks by sum of squares: F, J, D, G, E, H, K, B, A, C (paper: F, D, G, E, H, K, B, A, J, C).
    let order: Vec<&str> = (1..=10)
        .map(|r| {
            a.effects
                .iter()
                .find(|e| e.rank == Some(r))
                .unwrap()
                .name
                .as_str()
        })
        .collect();
    assert_eq!(order, ["F", "J", "D", "G", "E", "H", "K", "B", "A", "C"]);
    // "D, E, F, G account for 85.72 %" (paper); from Table 5: 83.50 %.
    let deg: f64 = ["D", "E", "F", "G"]
        .iter()
        .map(|n| ours(n).contribution_percent)
        .sum();
    assert!((deg - 83.5013).abs() < 1e-4, "{deg}");
}

#[test]
fn snapshot_recomputed_table6() {
    insta::assert_snapshot!(
        "table6_recomputed",
        text::screening_table(&chain::recompute_table6().unwrap())
    );
}

// ---------------------------------------------------------------- Table 7

#[test]
fn table7_is_a_steepest_ascent_path_along_the_effect_signs() {
    let path = chain::regenerate_table7_path().unwrap();
    let printed = chain::table7_settings().unwrap();
    for (p, q) in path.iter().flatten().zip(printed.iter().flatten()) {
        // start + k·step sums of 2-decimal numbers: round-off ~1e-16.
        assert!((p - q).abs() < 1e-12, "{path:?}");
    }
}

#[test]
fn table7_relative_errors_against_53_degrees() {
    let rows = tables::table7_steepest_ascent().unwrap();
    let ours: Vec<f64> = rows
        .iter()
        .map(|r| relative_error_percent(r.response_deg, chain::TARGET_REPOSE_DEG).unwrap())
        .collect();
    // Printed to 2 decimals: runs 1, 3, 4, 5 agree within 0.005 (+1e-9).
    for i in [0, 2, 3, 4] {
        assert!((ours[i] - rows[i].relative_error_percent).abs() <= 0.005 + 1e-9);
    }
    // Run 2: |31.11 − 53|/53 = 41.30 %, printed 40.87 %.
    assert!((ours[1] - 41.3019).abs() < 1e-4);
    // Run 4: 4.2264 % (table 4.23 %; the text says 4.32 %, a transposition).
    assert!((ours[3] - 4.2264).abs() < 1e-4);
    let y: Vec<f64> = rows.iter().map(|r| r.response_deg).collect();
    assert_eq!(closest_run(&y, chain::TARGET_REPOSE_DEG), Some(3));
}

// ---------------------------------------------------------------- Table 8 and eq. (5)

#[test]
fn table8_is_a_four_factor_box_behnken_design() {
    let ranges = chain::bbd_ranges().unwrap();
    let c: Vec<f64> = ranges.iter().map(|r| r.centre()).collect();
    // Centres 0.105, 0.45, 0.55, 0.3 (D's centre is the midpoint, not Table 7 run 4's 0.1).
    for (a, b) in c.iter().zip([0.105, 0.45, 0.55, 0.3]) {
        assert!((a - b).abs() < 1e-12);
    }
    // Coded levels are ±1/0 up to the round-off of (x − c)/h with 2–3 decimal inputs.
    let check = check_box_behnken(&chain::table8_coded().unwrap(), 1e-9).unwrap();
    assert!(check.is_box_behnken(), "{check:?}");
    assert_eq!(check.n_centre, 5);
}

#[test]
fn refit_statistics_match_the_quoted_ones() {
    let a = chain::refit_anova().unwrap();
    let paper = |s| chain::paper_statistic(s).unwrap();
    // R², adj R² quoted to 4 decimals: agree within 1e-4.
    assert!(
        (a.r_squared - paper("r_squared")).abs() < 1e-4,
        "{}",
        a.r_squared
    );
    assert!((a.adj_r_squared - paper("adj_r_squared")).abs() < 1e-4);
    // Pinned recomputed values (round-off of a 29-run fit, 1e-9 relative).
    assert!((a.r_squared - 0.933_096_539).abs() < 1e-8);
    assert!((a.adj_r_squared - 0.866_193_078).abs() < 1e-8);
    assert!((a.cv_percent - 6.874_115).abs() < 1e-5, "{}", a.cv_percent); // quoted 6.88
    assert!(
        (a.adeq_precision - 14.270_802).abs() < 1e-5,
        "{}",
        a.adeq_precision
    ); // 14.2648
    assert!((a.f_value - 13.946_910).abs() < 1e-5); // quoted 13.94
    assert!(a.p_value < paper("model_p_value")); // 7.2e-6; Design-Expert prints "< 0.0001"
    assert!((a.pred_r_squared - 0.635_137).abs() < 1e-5);
    let lof = a.lack_of_fit.unwrap();
    assert_eq!((lof.df_lack_of_fit, lof.df_pure_error), (10, 4));
    assert!((lof.f_value - 5.079_284).abs() < 1e-5);
    assert!((lof.p_value - 0.065_607).abs() < 1e-5);
}

#[test]
fn refit_coefficients_against_eq5() {
    let fit = chain::refit_eq5().unwrap().surface;
    let paper = chain::paper_eq5().unwrap();
    let recoded = chain::refit_with_f_recoded().unwrap();
    for ((label, (b, p)), r) in fit
        .labels()
        .iter()
        .zip(fit.coefficients.iter().zip(&paper.coefficients))
        .zip(&recoded.coefficients)
    {
        // Recoded vs printed: every term within 2.5 % (largest G2 2.4 %, then F2 0.4 %, intercept
        // and G 0.3 %, DG 0.1 %); the rest agree to the printed 2 decimals.
        assert!(
            (r - p).abs() <= 0.025 * p.abs().max(1.0),
            "{label}: {r} vs {p} (refit {b})"
        );
    }
    let idx = |l: &str| fit.labels().iter().position(|x| x == l).unwrap();
    // Terms free of F agree with the printed 2-decimal values within 0.005 (DE, EG) or within
    // 0.3 % (D2, E2); F-terms differ by the factor 1.5 (DF, EF, FG) or 2.25 (F2).
    for l in ["DE", "EG"] {
        assert!((fit.coefficients[idx(l)] - paper.coefficients[idx(l)]).abs() <= 0.005 + 1e-9);
    }
    // With F coded on 0.3/0.5 instead of 0.4/0.7, the interactions with F match to 2 decimals.
    for l in ["DF", "EF", "FG"] {
        assert!(
            (recoded.coefficients[idx(l)] - paper.coefficients[idx(l)]).abs() <= 0.005 + 1e-9,
            "{l}"
        );
    }
}

#[test]
fn eq5_as_printed_does_not_reproduce_table8() {
    let (x, y) = chain::table8_actual().unwrap();
    let paper = chain::paper_eq5().unwrap();
    let fit = chain::refit_eq5().unwrap().surface;
    let max_abs = |f: &dyn Fn(&[f64]) -> f64| {
        x.iter()
            .zip(&y)
            .map(|(p, yi)| (f(p) - yi).abs())
            .fold(0.0, f64::max)
    };
    let eq5_misfit = max_abs(&|p| paper.predict(p));
    let refit_misfit = max_abs(&|p| fit.predict(p));
    // Rounding every refit coefficient to 2 decimals moves a prediction by at most
    // 0.005·Σ|termₜ(x)|, which is below 0.02° on this region.
    let rounding_bound = x
        .iter()
        .map(|p| {
            fit.terms
                .iter()
                .map(|t| 0.005 * t.value(p).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    // The F-recoded refit evaluated with F mapped 0.4/0.55/0.7 → 0.3/0.4/0.5 agrees with eq. (5)
    // on the same mapped points up to the remaining coefficient differences (DG, squares).
    let recoded = chain::refit_with_f_recoded().unwrap();
    let map_f = |p: &[f64]| vec![p[0], p[1], 0.4 + (p[2] - 0.55) / 0.15 * 0.1, p[3]];
    let recoded_vs_eq5 = x
        .iter()
        .map(|p| (recoded.predict(&map_f(p)) - paper.predict(&map_f(p))).abs())
        .fold(0.0, f64::max);
    let eq5_mapped_misfit = max_abs(&|p| paper.predict(&map_f(p)));
    // Values pinned to 1e-4 (4-decimal printouts of round-off-level computations).
    // eq. (5) as printed misses Table 8 by up to 18.92° (run 11: 49.06 vs 31.18), 760 times the
    // 2-decimal rounding bound (0.0249°): the printed coefficients are not a rounding of the fit.
    assert!((eq5_misfit - 18.9223).abs() < 1e-4, "{eq5_misfit}");
    assert!(rounding_bound < 0.025, "{rounding_bound}");
    // The refit's largest residual is 6.195°; eq. (5) with F mapped onto 0.3/0.4/0.5 misses by
    // at most 6.293°, i.e. with that mapping eq. (5) describes Table 8 as well as the refit.
    assert!((refit_misfit - 6.1950).abs() < 1e-4, "{refit_misfit}");
    assert!(
        (eq5_mapped_misfit - 6.2932).abs() < 1e-4,
        "{eq5_mapped_misfit}"
    );
    // Remaining difference between eq. (5) and the F-recoded refit: at most 0.26° (DG and the
    // square terms differ by 0.1–2.5 %).
    assert!((recoded_vs_eq5 - 0.2596).abs() < 1e-4, "{recoded_vs_eq5}");
}

#[test]
fn snapshot_refitted_eq5() {
    let fit = chain::refit_eq5().unwrap();
    let coded = chain::refit_eq5_coded().unwrap();
    let out = format!(
        "actual units (D, E, F, G as in Table 8)\n{}\ncoded units (Table 7 runs 3/5 as limits)\n{}\n{}",
        text::surface_table(&fit.surface),
        text::surface_table(&coded.surface),
        text::anova_table(
            &chain::refit_anova().unwrap(),
            &chain::refit_term_tests().unwrap()
        )
    );
    insta::assert_snapshot!("eq5_refit", out);
}

// ---------------------------------------------------------------- inverse calibration, Table 9

#[test]
fn inverse_solutions_meet_53_degrees_inside_the_design() {
    let fit = chain::refit_eq5().unwrap().surface;
    let ranges = chain::bbd_ranges().unwrap();
    let (_, y) = chain::table8_actual().unwrap();
    let lo = y.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let d = TargetDesirability::new(lo, chain::TARGET_REPOSE_DEG, hi).unwrap();
    let sols = inverse_solutions(&fit, &ranges, &d, &InverseSearch::default()).unwrap();
    assert_eq!(sols.len(), 5);
    for s in &sols {
        // Newton on a quadratic converges quadratically; the stop test is 1e-12·53.
        assert!((s.predicted - 53.0).abs() < 1e-9);
        assert!(s.coded.iter().all(|c| c.abs() <= 1.0));
    }
    for w in sols.windows(2) {
        assert!(w[0].distance_from_centre <= w[1].distance_from_centre);
    }
    // Best solution: near Table 7 run 4 (0.1, 0.45, 0.55, 0.3). Pinned to 1e-6 (the Newton
    // iterate from the centre start; deterministic).
    for (a, b) in sols[0]
        .actual
        .iter()
        .zip([0.099_757, 0.440_469, 0.561_871, 0.298_840])
    {
        assert!((a - b).abs() < 1e-6, "{:?}", sols[0].actual);
    }
}

#[test]
fn table9_setting_on_eq5_and_on_the_refit() {
    let s9 = chain::table9_setting().unwrap();
    let ranges = chain::bbd_ranges().unwrap();
    let d = TargetDesirability::new(31.18, 53.0, 76.03).unwrap();
    let on_eq5 = evaluate_setting(&chain::paper_eq5().unwrap(), &ranges, &d, &s9);
    let on_refit = evaluate_setting(&chain::refit_eq5().unwrap().surface, &ranges, &d, &s9);
    // F = 0.462 read on the 0.3/0.5 coding is 0.55 + (0.462 − 0.4)/0.1·0.15 = 0.643 on Table 8's.
    let mut s9_mapped = s9.clone();
    s9_mapped[2] = 0.55 + (s9[2] - 0.4) / 0.1 * 0.15;
    let on_refit_mapped = evaluate_setting(
        &chain::refit_eq5().unwrap().surface,
        &ranges,
        &d,
        &s9_mapped,
    );
    // Pinned to 1e-4°: evaluations of a polynomial, round-off ~1e-13.
    // eq. (5) itself gives 54.23° at Table 9 (not 53°): desirability 0.947 on [31.18, 76.03].
    assert!((on_eq5.predicted - 54.2318).abs() < 1e-4, "{on_eq5:?}");
    // The refit (F as in Table 8) gives 42.09°; with F mapped to 0.643 it gives 54.01°.
    assert!((on_refit.predicted - 42.0934).abs() < 1e-4, "{on_refit:?}");
    assert!(
        (on_refit_mapped.predicted - 54.0140).abs() < 1e-4,
        "{on_refit_mapped:?}"
    );
    // Table 9's D and G are far from the centre (coded 0.86 and 0.55): distance 1.23.
    assert!((on_eq5.distance_from_centre - 1.2334).abs() < 1e-4);
}

// ---------------------------------------------------------------- `sandfish rsm fit` input

#[test]
fn rsm_csv_reader_accepts_table8_and_rejects_bad_files() {
    use sandfish::study::calibration::rsm_file::{parse_design_csv, rsm_fit_report};
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("paper_data/table8_box_behnken.csv"),
    )
    .unwrap();
    let data = parse_design_csv("table8", &text).unwrap();
    assert_eq!(data.factor_names, ["D", "E", "F", "G"]);
    assert_eq!(data.points.len(), 29);
    let report = rsm_fit_report(&data, Some(53.0)).unwrap();
    assert!(report.contains("R2 0.933097"), "{report}");
    for bad in [
        "run,response_deg\n1,2\n",        // no factor column
        "D,E\n1,2\n",                     // no response column
        "D,E,response_deg\n",             // no rows
        "D,E,response_deg\n1,x,3\n",      // not a number
        "D,E,response_deg\n1,2,3\n1,2\n", // short row
    ] {
        assert!(parse_design_csv("bad", bad).is_err(), "{bad}");
    }
    // A constant factor cannot be coded; too few runs for 6 terms is an error, not a panic.
    let data = parse_design_csv("c", "D,E,response_deg\n1,2,3\n1,3,4\n1,4,5\n").unwrap();
    assert!(rsm_fit_report(&data, None).is_err());
}

#[test]
fn report_section_builds_with_its_csv_files() {
    let s = sandfish::study::report::calibration_section::section().unwrap();
    let names: Vec<&str> = s.files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "table6_recomputed.csv",
            "table7_recomputed.csv",
            "eq5_refit.csv",
            "eq5_statistics_recomputed.csv",
            "inverse_solutions.csv"
        ]
    );
    // 11 Table 6 rows, 5 Table 7 rows, 15 terms, 6 statistics, 5 refit + 3 eq. (5) solutions
    // + 2 Table 9 rows.
    let lines = |i: usize| s.files[i].1.lines().count() - 1;
    assert_eq!(
        [lines(0), lines(1), lines(2), lines(3), lines(4)],
        [11, 5, 15, 6, 10]
    );
    assert!(s.markdown.contains("| R² | 0.933097 | 0.933 |"));
}

#[test]
fn steepest_ascent_steps_along_effect_signs_and_clamps() {
    use sandfish::study::calibration::steepest_ascent::{PathFactor, steepest_ascent_path};
    let factors = [
        PathFactor {
            start: 1.0,
            effect: -3.0,
            step: 0.25,
            low: 0.4,
            high: 1.0,
        },
        PathFactor {
            start: 0.0,
            effect: 2.0,
            step: -0.5,
            low: 0.0,
            high: 10.0,
        },
    ];
    let path = steepest_ascent_path(&factors, 4).unwrap();
    // Exact binary fractions: no round-off at all.
    assert_eq!(
        path,
        vec![
            vec![1.0, 0.0],
            vec![0.75, 0.5],
            vec![0.5, 1.0],
            vec![0.4, 1.5]
        ]
    );
    let zero = [PathFactor {
        start: 0.0,
        effect: 0.0,
        step: 1.0,
        low: 0.0,
        high: 1.0,
    }];
    assert!(steepest_ascent_path(&zero, 2).is_err());
    assert!(relative_error_percent(1.0, 0.0).is_err());
    // Constant responses cannot be screened.
    let design = plackett_burman_design(&PB12_GENERATOR).unwrap();
    let names = ["A", "B", "C", "D", "E", "F", "G", "H", "J", "K", "L"];
    assert!(analyze_screening(&names, &design, &[1.0; 12], &[false; 11]).is_err());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Any quadratic with coefficients in [−100, 100], sampled without noise on the paper's BBD
    /// in actual units, is recovered by the QR fit. Backward-stable QR: error ≲ κ·ε·‖β‖ with
    /// κ ~1e3 for the scaled matrix, so 1e-8·(1 + max|β|) leaves a wide margin over ~1e-12.
    #[test]
    fn quadratic_fit_recovers_any_exact_quadratic(
        coefficients in proptest::collection::vec(-100.0f64..100.0, 15)
    ) {
        let truth = ResponseSurface {
            factor_names: ["D", "E", "F", "G"].iter().map(|s| s.to_string()).collect(),
            terms: quadratic_terms(4),
            coefficients,
        };
        let x = to_actual_units(&box_behnken_design(4, 5).unwrap(), &chain::bbd_ranges().unwrap());
        let y: Vec<f64> = x.iter().map(|p| truth.predict(p)).collect();
        let fit = fit_quadratic(&["D", "E", "F", "G"], &x, &y).unwrap();
        let scale = 1.0 + truth.coefficients.iter().fold(0.0f64, |m, b| m.max(b.abs()));
        for (b, t) in fit.surface.coefficients.iter().zip(&truth.coefficients) {
            proptest::prop_assert!((b - t).abs() < 1e-8 * scale, "{} vs {}", b, t);
        }
    }
}

#[test]
fn identical_replicates_give_no_lack_of_fit_test() {
    // Table 8's design with every centre replicate (runs 2, 12, 16, 20, 29) at the same angle,
    // as a deterministic engine gives for one input at one seed: SS_PE = 0, so there is no
    // lack-of-fit F (it would be infinite), and the rest of the ANOVA still stands.
    let (x, mut y) = chain::table8_actual().unwrap();
    for run in [12usize, 16, 20, 29] {
        y[run - 1] = y[1];
    }
    let fit = fit_quadratic(&chain::RSM_FACTORS, &x, &y).unwrap();
    let a = model_anova(&x, &y, &fit.least_squares).unwrap();
    assert!(a.lack_of_fit.is_none(), "{:?}", a.lack_of_fit);
    assert!(a.r_squared.is_finite() && a.f_value.is_finite());
}
