//! Report section "Calibration by angle of repose": Table 6 recomputed from Table 5, Table 7's
//! path and relative errors, eq. (5) refitted to Table 8 with its ANOVA, and the 53° inverse
//! calibration beside Table 9 — each next to the paper's value with the difference.

use super::Section;
use crate::Result;
use crate::engine::io::markdown_table;
use crate::study::calibration::inverse::{
    InverseSearch, InverseSolution, TargetDesirability, evaluate_setting, inverse_solutions,
};
use crate::study::calibration::paper_chain as chain;
use crate::study::calibration::steepest_ascent::relative_error_percent;
use crate::study::paper::calibration_tables::{table6_pb_significance, table7_steepest_ascent};

fn csv_text(header: &str, rows: &[Vec<String>]) -> String {
    let mut s = format!("{header}\n");
    for row in rows {
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// The section, with `table6_recomputed.csv`, `table7_recomputed.csv`, `eq5_refit.csv`,
/// `eq5_statistics_recomputed.csv` and `inverse_solutions.csv`.
pub fn section() -> Result<Section> {
    let mut md = String::new();
    let mut files = Vec::new();
    table6(&mut md, &mut files)?;
    table7(&mut md, &mut files)?;
    eq5_refit(&mut md, &mut files)?;
    eq5_statistics(&mut md, &mut files)?;
    inverse_calibration(&mut md, &mut files)?;
    Ok(Section {
        title: "Calibration by angle of repose (Tables 5–9, eq. 5)".to_string(),
        markdown: md,
        files,
    })
}

/// Table 6 recomputed from Table 5 beside the printed effects, sums of squares, contributions
/// and ranks.
fn table6(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let screening = chain::recompute_table6()?;
    let printed6 = table6_pb_significance()?;
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for e in &screening.effects {
        // The printed "AB" row has the magnitude of the dummy column L's effect.
        let label = if e.is_dummy { "AB" } else { e.name.as_str() };
        let p = printed6.iter().find(|r| r.factor == label);
        let cell = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v}"));
        rows.push(vec![
            if e.is_dummy {
                format!("{} (dummy; paper \"AB\")", e.name)
            } else {
                e.name.clone()
            },
            format!("{:.4}", e.effect),
            cell(p.map(|p| p.standardized_effect)),
            p.map_or("–".into(), |p| {
                format!("{:+.4}", e.effect - p.standardized_effect)
            }),
            format!("{:.4}", e.sum_of_squares),
            cell(p.map(|p| p.sum_of_squares)),
            format!("{:.4}", e.contribution_percent),
            cell(p.map(|p| p.contribution_percent)),
            e.rank.map_or("dummy".into(), |r| r.to_string()),
            cell(p.map(|p| f64::from(p.rank))),
        ]);
        csv.push(vec![
            e.name.clone(),
            e.effect.to_string(),
            e.sum_of_squares.to_string(),
            e.contribution_percent.to_string(),
            e.rank.map_or(String::new(), |r| r.to_string()),
            p.map_or(String::new(), |p| p.standardized_effect.to_string()),
            p.map_or(String::new(), |p| p.sum_of_squares.to_string()),
            p.map_or(String::new(), |p| p.contribution_percent.to_string()),
            p.map_or(String::new(), |p| p.rank.to_string()),
        ]);
    }
    md.push_str("### Table 6 recomputed from Table 5 (Plackett–Burman main effects)\n\n");
    md.push_str(&markdown_table(
        &[
            "factor",
            "effect",
            "paper",
            "diff",
            "SS",
            "paper SS",
            "contrib %",
            "paper %",
            "rank",
            "paper rank",
        ],
        &rows,
    ));
    md.push_str(&format!(
        "\nTotal corrected SS from Table 5: {:.4} (Table 6's rows sum to {:.4}). Effects of A, B, C, D, E, G, H, K \
         agree to the printed 2 decimals; F and J do not (Table 5 gives {:.4} and {:.4}). \
         See docs/paper-discrepancies.md.\n\n",
        screening.total_sum_of_squares,
        printed6.iter().map(|r| r.sum_of_squares).sum::<f64>(),
        screening.effects[5].effect,
        screening.effects[8].effect,
    ));
    files.push((
        "table6_recomputed.csv".to_string(),
        csv_text(
            "factor,effect,sum_of_squares,contribution_percent,rank,paper_effect,paper_sum_of_squares,paper_contribution_percent,paper_rank",
            &csv,
        ),
    ));
    Ok(())
}

/// Table 7's steepest-ascent path regenerated from Table 6's effects, and its relative errors
/// against 53°.
fn table7(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let path = chain::regenerate_table7_path()?;
    let t7 = table7_steepest_ascent()?;
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (r, p) in t7.iter().zip(&path) {
        let err = relative_error_percent(r.response_deg, chain::TARGET_REPOSE_DEG)?;
        let fmt_path = p
            .iter()
            .map(|v| format!("{v:.4}"))
            .collect::<Vec<_>>()
            .join(", ");
        rows.push(vec![
            r.run.to_string(),
            format!("{}, {}, {}, {}", r.d, r.e, r.f, r.g),
            fmt_path,
            format!("{}", r.response_deg),
            format!("{err:.4}"),
            format!("{}", r.relative_error_percent),
            format!("{:+.4}", err - r.relative_error_percent),
        ]);
        csv.push(vec![
            r.run.to_string(),
            p[0].to_string(),
            p[1].to_string(),
            p[2].to_string(),
            p[3].to_string(),
            r.response_deg.to_string(),
            err.to_string(),
            r.relative_error_percent.to_string(),
        ]);
    }
    md.push_str("### Table 7: steepest-ascent path and relative errors against 53°\n\n");
    md.push_str(&markdown_table(
        &[
            "run",
            "paper D, E, F, G",
            "regenerated path",
            "response °",
            "rel. error %",
            "paper %",
            "diff",
        ],
        &rows,
    ));
    md.push_str("\nThe text quotes 4.32 % for run 4; the table and the data give 4.23 %.\n\n");
    files.push((
        "table7_recomputed.csv".to_string(),
        csv_text(
            "run,D,E,F,G,response_deg,relative_error_percent,paper_relative_error_percent",
            &csv,
        ),
    ));
    Ok(())
}

/// Eq. (5) refitted to Table 8 beside the printed coefficients, also with F coded on 0.3/0.5.
fn eq5_refit(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let fit = chain::refit_eq5()?;
    let paper = chain::paper_eq5()?;
    let recoded = chain::refit_with_f_recoded()?;
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (((label, b), p), r) in fit
        .surface
        .labels()
        .iter()
        .zip(&fit.surface.coefficients)
        .zip(&paper.coefficients)
        .zip(&recoded.coefficients)
    {
        rows.push(vec![
            label.clone(),
            format!("{b:.4}"),
            format!("{p}"),
            format!("{:+.4}", b - p),
            format!("{r:.4}"),
            format!("{:+.4}", r - p),
        ]);
        csv.push(vec![
            label.clone(),
            b.to_string(),
            p.to_string(),
            r.to_string(),
        ]);
    }
    md.push_str(
        "### Equation (5) refitted to Table 8 (full quadratic, QR least squares, actual units)\n\n",
    );
    md.push_str(&markdown_table(
        &[
            "term",
            "refit",
            "paper eq. (5)",
            "diff",
            "refit, F coded 0.3/0.5",
            "diff",
        ],
        &rows,
    ));
    md.push_str(
        "\nWith F coded on 0.4/0.7 (Table 8) the F terms differ from eq. (5) by factors 1.5 (DF, EF, FG) and \
         2.25 (F²); coding F on 0.3/0.5 reproduces eq. (5) term by term within 2.5 %.\n\n",
    );
    files.push((
        "eq5_refit.csv".to_string(),
        csv_text(
            "term,refit_coefficient,paper_coefficient,refit_f_recoded_coefficient",
            &csv,
        ),
    ));
    Ok(())
}

/// The ANOVA statistics of the refit beside the values printed under eq. (5).
fn eq5_statistics(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let anova = chain::refit_anova()?;
    let stats = [
        ("R²", "r_squared", anova.r_squared),
        ("adjusted R²", "adj_r_squared", anova.adj_r_squared),
        ("C.V. %", "cv_percent", anova.cv_percent),
        ("adequate precision", "adeq_precision", anova.adeq_precision),
        ("model F", "model_f_value", anova.f_value),
        ("model p", "model_p_value", anova.p_value),
    ];
    let mut rows = Vec::new();
    let mut csv = Vec::new();
    for (name, key, ours) in stats {
        let p = chain::paper_statistic(key)?;
        rows.push(vec![
            name.to_string(),
            format!("{ours:.6}"),
            format!("{p}"),
            format!("{:+.6}", ours - p),
        ]);
        csv.push(vec![key.to_string(), ours.to_string(), p.to_string()]);
    }
    rows.push(vec![
        "predicted R²".into(),
        format!("{:.6}", anova.pred_r_squared),
        "–".into(),
        "–".into(),
    ]);
    if let Some(lof) = &anova.lack_of_fit {
        rows.push(vec![
            format!(
                "lack of fit F ({}, {})",
                lof.df_lack_of_fit, lof.df_pure_error
            ),
            format!("{:.4} (p = {:.4})", lof.f_value, lof.p_value),
            "–".into(),
            "–".into(),
        ]);
    }
    md.push_str(&markdown_table(
        &["statistic", "recomputed", "paper", "diff"],
        &rows,
    ));
    md.push_str("\nThe paper's p = 0.0001 is Design-Expert's \"< 0.0001\".\n\n");
    files.push((
        "eq5_statistics_recomputed.csv".to_string(),
        csv_text("statistic,recomputed,paper", &csv),
    ));
    Ok(())
}

/// The 53° solutions on the refit and on the paper's eq. (5), and Table 9's setting on both.
fn inverse_calibration(md: &mut String, files: &mut Vec<(String, String)>) -> Result<()> {
    let fit = chain::refit_eq5()?;
    let paper = chain::paper_eq5()?;
    let ranges = chain::bbd_ranges()?;
    let (_, y) = chain::table8_actual()?;
    let lo = y.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let d = TargetDesirability::new(lo, chain::TARGET_REPOSE_DEG, hi)?;
    let sols = inverse_solutions(&fit.surface, &ranges, &d, &InverseSearch::default())?;
    let s9 = chain::table9_setting()?;
    let paper_sols = inverse_solutions(
        &paper,
        &ranges,
        &d,
        &InverseSearch {
            max_solutions: 3,
            ..InverseSearch::default()
        },
    )?;
    let mut named: Vec<(String, InverseSolution)> = Vec::new();
    named.extend(
        sols.into_iter()
            .enumerate()
            .map(|(i, s)| (format!("refit solution {}", i + 1), s)),
    );
    named.extend(
        paper_sols
            .into_iter()
            .enumerate()
            .map(|(i, s)| (format!("paper eq. (5) solution {}", i + 1), s)),
    );
    named.push((
        "Table 9 on refit".into(),
        evaluate_setting(&fit.surface, &ranges, &d, &s9),
    ));
    named.push((
        "Table 9 on paper eq. (5)".into(),
        evaluate_setting(&paper, &ranges, &d, &s9),
    ));
    let rows: Vec<Vec<String>> = named.iter().map(|(n, s)| solution_row(n, s)).collect();
    let csv: Vec<Vec<String>> = named.iter().map(|(n, s)| solution_csv_row(n, s)).collect();
    md.push_str(&format!(
        "### Inverse calibration to {}° (Derringer target desirability on [{lo}, {hi}], ties by coded distance from the centre)\n\n",
        chain::TARGET_REPOSE_DEG
    ));
    md.push_str(&markdown_table(
        &[
            "setting",
            "D, E, F, G",
            "predicted °",
            "desirability",
            "coded distance",
        ],
        &rows,
    ));
    md.push_str(
        "\nTable 9's setting lies inside the design cube but far from its centre (coded distance 1.23) and predicts 54.23° even on the paper's \
         own eq. (5).\n",
    );
    files.push((
        "inverse_solutions.csv".to_string(),
        csv_text(
            "setting,D,E,F,G,predicted_deg,desirability,coded_distance",
            &csv,
        ),
    ));
    Ok(())
}

/// A named setting's markdown row: D, E, F, G, the predicted angle, desirability and coded
/// distance from the centre.
fn solution_row(name: &str, s: &InverseSolution) -> Vec<String> {
    vec![
        name.to_string(),
        s.actual
            .iter()
            .map(|v| format!("{v:.4}"))
            .collect::<Vec<_>>()
            .join(", "),
        format!("{:.3}", s.predicted),
        format!("{:.4}", s.desirability),
        format!("{:.3}", s.distance_from_centre),
    ]
}

/// The same row at full precision for the CSV file.
fn solution_csv_row(name: &str, s: &InverseSolution) -> Vec<String> {
    let mut row = vec![name.to_string()];
    row.extend(s.actual.iter().map(|v| v.to_string()));
    row.extend([
        s.predicted.to_string(),
        s.desirability.to_string(),
        s.distance_from_centre.to_string(),
    ]);
    row
}
