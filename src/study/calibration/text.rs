//! Plain-text tables of the calibration results, shared by the CLI (`sandfish rsm fit`) and the
//! snapshot tests. Fixed decimal places so the text is identical on every platform.

use crate::study::calibration::anova::{ModelAnova, TermTest};
use crate::study::calibration::inverse::InverseSolution;
use crate::study::calibration::plackett_burman::ScreeningAnalysis;
use crate::study::calibration::response_surface::ResponseSurface;

/// Screening table: column, effect, t (dummy error), sum of squares, contribution, rank.
pub fn screening_table(analysis: &ScreeningAnalysis) -> String {
    let mut s = format!(
        "{:<6} {:>10} {:>8} {:>12} {:>10} {:>5}\n",
        "factor", "effect", "t", "sum_sq", "contrib_%", "rank"
    );
    for e in &analysis.effects {
        let t = e.t_value.map_or("-".to_string(), |t| format!("{t:.3}"));
        let rank = match (e.is_dummy, e.rank) {
            (true, _) => "dummy".to_string(),
            (false, Some(r)) => r.to_string(),
            (false, None) => "-".to_string(),
        };
        s.push_str(&format!(
            "{:<6} {:>10.4} {:>8} {:>12.4} {:>10.4} {:>5}\n",
            e.name, e.effect, t, e.sum_of_squares, e.contribution_percent, rank
        ));
    }
    s.push_str(&format!(
        "total corrected sum of squares {:.4}\n",
        analysis.total_sum_of_squares
    ));
    s
}

/// Coefficient table of a surface, one term per line.
pub fn surface_table(surface: &ResponseSurface) -> String {
    let mut s = format!("{:<10} {:>16}\n", "term", "coefficient");
    for (label, b) in surface.labels().iter().zip(&surface.coefficients) {
        s.push_str(&format!("{label:<10} {b:>16.6}\n"));
    }
    s
}

/// ANOVA table (model, per-term tests, residual, lack of fit, pure error) and fit statistics.
pub fn anova_table(anova: &ModelAnova, terms: &[TermTest]) -> String {
    let mut s = format!(
        "{:<12} {:>12} {:>4} {:>12} {:>10} {:>10}\n",
        "source", "sum_sq", "df", "mean_sq", "F", "p"
    );
    let line = |name: &str, ss: f64, df: usize, f: Option<f64>, p: Option<f64>| {
        format!(
            "{:<12} {:>12.4} {:>4} {:>12.4} {:>10} {:>10}\n",
            name,
            ss,
            df,
            ss / df as f64,
            f.map_or(String::new(), |v| format!("{v:.4}")),
            p.map_or(String::new(), |v| format!("{v:.6}")),
        )
    };
    s.push_str(&line(
        "model",
        anova.ss_model,
        anova.df_model,
        Some(anova.f_value),
        Some(anova.p_value),
    ));
    for t in terms {
        s.push_str(&line(
            &format!("  {}", t.label),
            t.sum_of_squares,
            1,
            Some(t.f_value),
            Some(t.p_value),
        ));
    }
    s.push_str(&line(
        "residual",
        anova.ss_residual,
        anova.df_residual,
        None,
        None,
    ));
    if let Some(lof) = &anova.lack_of_fit {
        s.push_str(&line(
            "lack of fit",
            lof.ss_lack_of_fit,
            lof.df_lack_of_fit,
            Some(lof.f_value),
            Some(lof.p_value),
        ));
        s.push_str(&line(
            "pure error",
            lof.ss_pure_error,
            lof.df_pure_error,
            None,
            None,
        ));
    }
    s.push_str(&format!(
        "total        {:>12.4} {:>4}\n",
        anova.ss_total,
        anova.n - 1
    ));
    s.push_str(&format!(
        "std dev {:.4}  mean {:.4}  C.V. % {:.4}  PRESS {:.4}\n\
         R2 {:.6}  adj R2 {:.6}  pred R2 {:.6}  adeq precision {:.4}\n",
        anova.std_dev,
        anova.mean,
        anova.cv_percent,
        anova.press,
        anova.r_squared,
        anova.adj_r_squared,
        anova.pred_r_squared,
        anova.adeq_precision
    ));
    s
}

/// Inverse-calibration solutions, best first.
pub fn solutions_table(names: &[String], solutions: &[InverseSolution]) -> String {
    let mut s = format!("{:<4}", "rank");
    for n in names {
        s.push_str(&format!(" {n:>10}"));
    }
    s.push_str(&format!(
        " {:>10} {:>12} {:>10}\n",
        "predicted", "desirability", "distance"
    ));
    for (i, sol) in solutions.iter().enumerate() {
        s.push_str(&format!("{:<4}", i + 1));
        for v in &sol.actual {
            s.push_str(&format!(" {v:>10.5}"));
        }
        s.push_str(&format!(
            " {:>10.4} {:>12.6} {:>10.4}\n",
            sol.predicted, sol.desirability, sol.distance_from_centre
        ));
    }
    s
}
