//! Analysis of variance and summary statistics of a least-squares response surface, with the
//! definitions Design-Expert reports (Stat-Ease, Design-Expert help, "ANOVA output" and
//! "Fit statistics"; Myers, Montgomery & Anderson-Cook, *Response Surface Methodology* §2.7).
//!
//! With n runs, p model terms (including the intercept), ŷ the fitted values, ȳ the mean:
//! - `SS_T = Σ(y−ȳ)²`, `SS_E = Σ(y−ŷ)²`, `SS_M = SS_T − SS_E`; `MSE = SS_E/(n−p)`.
//! - Model `F = (SS_M/(p−1)) / MSE`, p-value from the F(p−1, n−p) upper tail.
//! - `R² = SS_M/SS_T`, `R²_adj = 1 − (SS_E/(n−p)) / (SS_T/(n−1))`.
//! - `PRESS = Σ (eᵢ/(1−hᵢᵢ))²`, `R²_pred = 1 − PRESS/SS_T`.
//! - `C.V.% = 100·√MSE / ȳ`.
//! - Adequate precision `= (max ŷ − min ŷ) / √(mean V(ŷ))` over the design points, with
//!   `V(ŷᵢ) = hᵢᵢ·MSE`, hence `mean V(ŷ) = p·MSE/n` (Σ hᵢᵢ = p).
//! - Lack of fit: pure error from replicated points, `SS_PE = Σ_groups Σ (y − ȳ_group)²` with
//!   `Σ (n_g − 1)` degrees of freedom; `SS_LOF = SS_E − SS_PE`; `F = MS_LOF / MS_PE`.
//! - Per-term test: `t = βⱼ / √(MSE·(XᵀX)⁻¹ⱼⱼ)`; partial (type III) `SS = t²·MSE`, `F = t²` on
//!   (1, n−p) degrees of freedom. These depend on the parametrisation; Design-Expert reports them
//!   for coded factors, and so does [`term_tests`].

use crate::study::calibration::response_surface::{LeastSquares, fit_quadratic};
use crate::{Result, SandfishError};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// Upper-tail probability P(F > f) of the F(d1, d2) distribution.
pub fn f_upper_tail(f: f64, d1: f64, d2: f64) -> Result<f64> {
    if !f.is_finite() || f < 0.0 {
        return Ok(if f == f64::INFINITY { 0.0 } else { f64::NAN });
    }
    let dist = FisherSnedecor::new(d1, d2).map_err(|e| SandfishError::Numerical {
        message: format!("F distribution with ({d1}, {d2}) degrees of freedom: {e}"),
    })?;
    Ok(dist.sf(f))
}

/// Lack-of-fit test against replicate (pure) error.
#[derive(Debug, Clone, PartialEq)]
pub struct LackOfFit {
    /// Pure-error sum of squares from replicated points.
    pub ss_pure_error: f64,
    /// Its degrees of freedom Σ (n_g − 1).
    pub df_pure_error: usize,
    /// `SS_E − SS_PE`.
    pub ss_lack_of_fit: f64,
    /// `(n − p) − df_PE`.
    pub df_lack_of_fit: usize,
    /// `MS_LOF / MS_PE`.
    pub f_value: f64,
    /// Upper-tail p-value of `f_value`.
    pub p_value: f64,
}

/// ANOVA table and fit statistics of a least-squares model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelAnova {
    /// Runs.
    pub n: usize,
    /// Model terms including the intercept.
    pub p: usize,
    /// ȳ.
    pub mean: f64,
    /// SS_T.
    pub ss_total: f64,
    /// SS_M.
    pub ss_model: f64,
    /// SS_E.
    pub ss_residual: f64,
    /// p − 1.
    pub df_model: usize,
    /// n − p.
    pub df_residual: usize,
    /// SS_E/(n−p).
    pub mse: f64,
    /// Model F value.
    pub f_value: f64,
    /// Model p-value.
    pub p_value: f64,
    /// R².
    pub r_squared: f64,
    /// Adjusted R².
    pub adj_r_squared: f64,
    /// PRESS.
    pub press: f64,
    /// Predicted R².
    pub pred_r_squared: f64,
    /// √MSE.
    pub std_dev: f64,
    /// 100·√MSE/ȳ.
    pub cv_percent: f64,
    /// (max ŷ − min ŷ)/√(p·MSE/n).
    pub adeq_precision: f64,
    /// Lack-of-fit test (None without replicated points or without lack-of-fit d.o.f.).
    pub lack_of_fit: Option<LackOfFit>,
}

/// Pure-error sum of squares and degrees of freedom: runs with bitwise-equal factor settings
/// form a replicate group. Groups are found by sorting, so the result does not depend on run order.
pub fn pure_error(points: &[Vec<f64>], y: &[f64]) -> (f64, usize) {
    let mut order: Vec<usize> = (0..points.len()).collect();
    let cmp = |a: &Vec<f64>, b: &Vec<f64>| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    };
    order.sort_by(|&a, &b| cmp(&points[a], &points[b]).then(a.cmp(&b)));
    let (mut ss, mut df) = (0.0, 0);
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && cmp(&points[order[start]], &points[order[end]]).is_eq() {
            end += 1;
        }
        let group: Vec<f64> = order[start..end].iter().map(|&i| y[i]).collect();
        let m = group.iter().sum::<f64>() / group.len() as f64;
        ss += group.iter().map(|v| (v - m).powi(2)).sum::<f64>();
        df += group.len() - 1;
        start = end;
    }
    (ss, df)
}

/// ANOVA of a least-squares fit with `p` terms (including the intercept) at the design points
/// `points[run][factor]` with responses `y`.
pub fn model_anova(points: &[Vec<f64>], y: &[f64], fit: &LeastSquares) -> Result<ModelAnova> {
    let n = y.len();
    let p = fit.coefficients.len();
    if n <= p || points.len() != n || fit.fitted.len() != n {
        return Err(SandfishError::invalid(
            "anova.runs",
            n,
            format!("more runs than model terms ({p}) and one point per response"),
        ));
    }
    let nf = n as f64;
    let mean = y.iter().sum::<f64>() / nf;
    let ss_total: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    if !(ss_total > 0.0 && ss_total.is_finite()) {
        return Err(SandfishError::invalid(
            "anova.responses",
            format!("total sum of squares {ss_total}"),
            "finite responses that are not all equal",
        ));
    }
    let ss_residual: f64 = fit.residuals.iter().map(|e| e * e).sum();
    let ss_model = ss_total - ss_residual;
    let (df_model, df_residual) = (p - 1, n - p);
    let mse = ss_residual / df_residual as f64;
    let f_value = (ss_model / df_model as f64) / mse;
    let p_value = f_upper_tail(f_value, df_model as f64, df_residual as f64)?;
    let press: f64 = fit
        .residuals
        .iter()
        .zip(&fit.leverages)
        .map(|(e, h)| (e / (1.0 - h)).powi(2))
        .sum();
    let y_hat_max = fit.fitted.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let y_hat_min = fit.fitted.iter().copied().fold(f64::INFINITY, f64::min);
    let (ss_pe, df_pe) = pure_error(points, y);
    // Replicates that agree to the bit (a deterministic engine re-running one input) leave no
    // pure error to test against: no lack-of-fit test rather than an infinite F.
    let lack_of_fit = (df_pe > 0 && ss_pe > 0.0 && df_residual > df_pe).then(|| {
        let df_lof = df_residual - df_pe;
        let ss_lof = ss_residual - ss_pe;
        let f = (ss_lof / df_lof as f64) / (ss_pe / df_pe as f64);
        (ss_lof, df_lof, f)
    });
    let lack_of_fit = match lack_of_fit {
        Some((ss_lof, df_lof, f)) => Some(LackOfFit {
            ss_pure_error: ss_pe,
            df_pure_error: df_pe,
            ss_lack_of_fit: ss_lof,
            df_lack_of_fit: df_lof,
            f_value: f,
            p_value: f_upper_tail(f, df_lof as f64, df_pe as f64)?,
        }),
        None => None,
    };
    Ok(ModelAnova {
        n,
        p,
        mean,
        ss_total,
        ss_model,
        ss_residual,
        df_model,
        df_residual,
        mse,
        f_value,
        p_value,
        r_squared: ss_model / ss_total,
        adj_r_squared: 1.0 - (ss_residual / df_residual as f64) / (ss_total / (nf - 1.0)),
        press,
        pred_r_squared: 1.0 - press / ss_total,
        std_dev: mse.sqrt(),
        cv_percent: 100.0 * mse.sqrt() / mean,
        adeq_precision: (y_hat_max - y_hat_min) / (p as f64 * mse / nf).sqrt(),
        lack_of_fit,
    })
}

/// Significance test of one model term (coded factors).
#[derive(Debug, Clone, PartialEq)]
pub struct TermTest {
    /// Term label (`D`, `DE`, `D2`, …).
    pub label: String,
    /// Coefficient in coded units.
    pub coefficient: f64,
    /// Its standard error √(MSE·(XᵀX)⁻¹ⱼⱼ).
    pub standard_error: f64,
    /// Partial (type III) sum of squares t²·MSE.
    pub sum_of_squares: f64,
    /// Partial F = t² on (1, n − p) d.o.f.
    pub f_value: f64,
    /// Upper-tail p-value of `f_value`.
    pub p_value: f64,
}

/// Per-term tests of the full quadratic model fitted to coded points `coded[run][factor]`
/// (intercept excluded, as in Design-Expert's ANOVA table).
pub fn term_tests(names: &[&str], coded: &[Vec<f64>], y: &[f64]) -> Result<Vec<TermTest>> {
    let fit = fit_quadratic(names, coded, y)?;
    let ls = &fit.least_squares;
    let n = y.len();
    let p = ls.coefficients.len();
    if n <= p {
        return Err(SandfishError::invalid(
            "anova.runs",
            n,
            format!("more runs than model terms ({p})"),
        ));
    }
    let mse = ls.residuals.iter().map(|e| e * e).sum::<f64>() / (n - p) as f64;
    fit.surface
        .labels()
        .into_iter()
        .enumerate()
        .skip(1)
        .map(|(j, label)| {
            let coefficient = ls.coefficients[j];
            let standard_error = (mse * ls.inverse_gram_diagonal[j]).sqrt();
            let f_value = (coefficient / standard_error).powi(2);
            Ok(TermTest {
                label,
                coefficient,
                standard_error,
                sum_of_squares: f_value * mse,
                f_value,
                p_value: f_upper_tail(f_value, 1.0, (n - p) as f64)?,
            })
        })
        .collect()
}
