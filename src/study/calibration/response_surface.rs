//! Full quadratic response surface fitted by least squares (Myers, Montgomery & Anderson-Cook,
//! *Response Surface Methodology*, ch. 2 and 6).
//!
//! For k factors the model is
//! `y = β₀ + Σᵢ βᵢxᵢ + Σᵢ<ⱼ βᵢⱼxᵢxⱼ + Σᵢ βᵢᵢxᵢ² + ε`, p = 1 + 2k + k(k−1)/2 terms (15 for k = 4),
//! in the order of the paper's eq. (5): intercept, linear, interactions (lexicographic), squares.
//! The coefficients minimise `‖Xβ − y‖₂`, computed from a Householder QR of the column-scaled
//! model matrix (`faer`), never from the normal equations (whose condition number is the square
//! of X's, and X in actual units mixes columns of size 1 and 10⁻⁴).

use crate::{Result, SandfishError};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::householder;
use faer::linalg::qr::no_pivoting::factor;
use faer::reborrow::ReborrowMut;
use faer::{Conj, Mat, Par};

/// One term of a polynomial model in the factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// β₀.
    Intercept,
    /// xᵢ.
    Linear(usize),
    /// xᵢ·xⱼ, i < j.
    Interaction(usize, usize),
    /// xᵢ².
    Square(usize),
}

impl Term {
    /// Value of the term's regressor at the point `x`.
    pub fn value(&self, x: &[f64]) -> f64 {
        match *self {
            Term::Intercept => 1.0,
            Term::Linear(i) => x[i],
            Term::Interaction(i, j) => x[i] * x[j],
            Term::Square(i) => x[i] * x[i],
        }
    }

    /// Label in the paper's style: `intercept`, `D`, `DE`, `D2` (single-letter names) or
    /// `a`, `a*b`, `a^2` (longer names).
    pub fn label(&self, names: &[String]) -> String {
        let short = names.iter().all(|n| n.chars().count() == 1);
        match *self {
            Term::Intercept => "intercept".to_string(),
            Term::Linear(i) => names[i].clone(),
            Term::Interaction(i, j) if short => format!("{}{}", names[i], names[j]),
            Term::Interaction(i, j) => format!("{}*{}", names[i], names[j]),
            Term::Square(i) if short => format!("{}2", names[i]),
            Term::Square(i) => format!("{}^2", names[i]),
        }
    }
}

/// The p = 1 + 2k + k(k−1)/2 terms of the full quadratic model in k factors, in eq. (5) order.
pub fn quadratic_terms(k: usize) -> Vec<Term> {
    let mut terms = vec![Term::Intercept];
    terms.extend((0..k).map(Term::Linear));
    for i in 0..k {
        terms.extend((i + 1..k).map(|j| Term::Interaction(i, j)));
    }
    terms.extend((0..k).map(Term::Square));
    terms
}

/// A polynomial response surface: factor names, terms and their coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSurface {
    /// Factor names, in the order of the coordinates of a point.
    pub factor_names: Vec<String>,
    /// Model terms.
    pub terms: Vec<Term>,
    /// One coefficient per term.
    pub coefficients: Vec<f64>,
}

impl ResponseSurface {
    /// ŷ(x) = Σ βₜ·termₜ(x).
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .zip(&self.coefficients)
            .map(|(t, b)| b * t.value(x))
            .sum()
    }

    /// ∂ŷ/∂xᵢ at `x`, analytically from the terms.
    pub fn gradient(&self, x: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.factor_names.len()];
        for (t, b) in self.terms.iter().zip(&self.coefficients) {
            match *t {
                Term::Intercept => {}
                Term::Linear(i) => g[i] += b,
                Term::Interaction(i, j) => {
                    g[i] += b * x[j];
                    g[j] += b * x[i];
                }
                Term::Square(i) => g[i] += 2.0 * b * x[i],
            }
        }
        g
    }

    /// Term labels (`intercept`, `D`, …, `DE`, …, `D2`, …).
    pub fn labels(&self) -> Vec<String> {
        self.terms
            .iter()
            .map(|t| t.label(&self.factor_names))
            .collect()
    }

    /// Build a surface from labelled coefficients (e.g. the paper's eq. (5)); every term of the
    /// full quadratic model in `factor_names` must be given exactly once.
    pub fn from_labelled(factor_names: &[&str], labelled: &[(String, f64)]) -> Result<Self> {
        let names: Vec<String> = factor_names.iter().map(|s| s.to_string()).collect();
        let terms = quadratic_terms(names.len());
        let mut coefficients = Vec::with_capacity(terms.len());
        for t in &terms {
            let label = t.label(&names);
            let hits: Vec<f64> = labelled
                .iter()
                .filter(|(l, _)| *l == label)
                .map(|(_, c)| *c)
                .collect();
            match hits.as_slice() {
                [c] => coefficients.push(*c),
                _ => {
                    return Err(SandfishError::invalid(
                        format!("response_surface.coefficient.{label}"),
                        format!("{} entries", hits.len()),
                        "exactly one coefficient per term",
                    ));
                }
            }
        }
        if labelled.len() != terms.len() {
            return Err(SandfishError::invalid(
                "response_surface.coefficients",
                labelled.len(),
                format!("{} terms of the full quadratic model", terms.len()),
            ));
        }
        Ok(Self {
            factor_names: names,
            terms,
            coefficients,
        })
    }
}

/// A least-squares solution with the by-products the ANOVA needs.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquares {
    /// β minimising ‖Xβ − y‖₂.
    pub coefficients: Vec<f64>,
    /// ŷ = Xβ.
    pub fitted: Vec<f64>,
    /// e = y − ŷ.
    pub residuals: Vec<f64>,
    /// Hat-matrix diagonal hᵢᵢ = ‖row i of Q‖² (leverages; Σ hᵢᵢ = p).
    pub leverages: Vec<f64>,
    /// Diagonal of (XᵀX)⁻¹ (times MSE it is the variance of each coefficient).
    pub inverse_gram_diagonal: Vec<f64>,
}

/// Least squares for the model matrix `x` (`x[run][term]`) and responses `y` by Householder QR
/// (`faer`, sequential) of the column-scaled matrix (each column divided by its 2-norm, which leaves the solution
/// unchanged and makes the rank test scale-free). Errors on n < p or a rank-deficient matrix.
pub fn least_squares(x: &[Vec<f64>], y: &[f64]) -> Result<LeastSquares> {
    let p = check_least_squares_data(x, y)?;
    let scale: Vec<f64> = (0..p)
        .map(|j| x.iter().map(|r| r[j] * r[j]).sum::<f64>().sqrt())
        .collect();
    if let Some(j) = scale.iter().position(|&s| s == 0.0) {
        return Err(SandfishError::Numerical {
            message: format!("model column {j} is identically zero"),
        });
    }
    let ScaledQr { qr, qty, q } = ScaledQr::new(x, y, &scale)?;
    let (n, r) = (x.len(), qr.as_ref());
    let leverages = (0..n)
        .map(|i| (0..p).map(|j| q[(i, j)] * q[(i, j)]).sum())
        .collect();
    // Columns of R⁻¹ by back substitution, R z = e_col (R is p×p upper triangular with a
    // non-zero diagonal, checked above).
    let r_inv_columns: Vec<Vec<f64>> = (0..p)
        .map(|col| {
            let mut z = vec![0.0; p];
            for row in (0..=col).rev() {
                let rhs = if row == col { 1.0 } else { 0.0 };
                let s: f64 = (row + 1..=col).map(|m| r[(row, m)] * z[m]).sum();
                z[row] = (rhs - s) / r[(row, row)];
            }
            z
        })
        .collect();
    // βs = R⁻¹ (Qᵀy)[..p]; β = S⁻¹ βs.
    let coefficients: Vec<f64> = (0..p)
        .map(|j| {
            (0..p)
                .map(|k| r_inv_columns[k][j] * qty[(k, 0)])
                .sum::<f64>()
                / scale[j]
        })
        .collect();
    // (XsᵀXs)⁻¹ = R⁻¹R⁻ᵀ and X = Xs·S, so (XᵀX)⁻¹ⱼⱼ = ‖row j of R⁻¹‖² / sⱼ².
    let inverse_gram_diagonal = (0..p)
        .map(|j| r_inv_columns.iter().map(|z| z[j] * z[j]).sum::<f64>() / (scale[j] * scale[j]))
        .collect();
    let fitted: Vec<f64> = x
        .iter()
        .map(|row| row.iter().zip(&coefficients).map(|(a, b)| a * b).sum())
        .collect();
    let residuals = y.iter().zip(&fitted).map(|(a, b)| a - b).collect();
    Ok(LeastSquares {
        coefficients,
        fitted,
        residuals,
        leverages,
        inverse_gram_diagonal,
    })
}

/// The number of terms p of `x`, after checking one finite response per run, finite entries and
/// at least as many runs as terms.
fn check_least_squares_data(x: &[Vec<f64>], y: &[f64]) -> Result<usize> {
    let p = crate::study::calibration::plackett_burman::design_width(x)?;
    let n = x.len();
    if y.len() != n {
        return Err(SandfishError::invalid(
            "least_squares.responses",
            y.len(),
            format!("one per run ({n})"),
        ));
    }
    if n < p {
        return Err(SandfishError::invalid(
            "least_squares.runs",
            n,
            format!("at least as many runs as terms ({p})"),
        ));
    }
    if let Some(v) = x.iter().flatten().chain(y).find(|v| !v.is_finite()) {
        return Err(SandfishError::invalid(
            "least_squares.data",
            v,
            "finite numbers",
        ));
    }
    Ok(p)
}

/// The Householder QR of the column-scaled model matrix Xs = X·S⁻¹ and what the solution needs
/// from it.
struct ScaledQr {
    /// R on and above the diagonal (the Householder basis below it).
    qr: Mat<f64>,
    /// Qᵀy (n × 1).
    qty: Mat<f64>,
    /// The thin Q (n × p): Q applied to the first p columns of the identity.
    q: Mat<f64>,
}

impl ScaledQr {
    /// Factors X·S⁻¹ (`scale` the column norms) sequentially (`Par::Seq`), so that the bits do
    /// not depend on the number of threads; errors if R is rank deficient.
    fn new(x: &[Vec<f64>], y: &[f64], scale: &[f64]) -> Result<Self> {
        let (n, p) = (x.len(), scale.len());
        let mut qr = Mat::from_fn(n, p, |i, j| x[i][j] / scale[j]);
        let block_size = factor::recommended_block_size::<f64>(n, p);
        let mut mem = MemBuffer::new(StackReq::any_of(&[
            factor::qr_in_place_scratch::<f64>(n, p, block_size, Par::Seq, Default::default()),
            householder::apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<
                f64,
            >(n, block_size, 1),
            householder::apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(
                n, block_size, p,
            ),
        ]));
        let mut stack = MemStack::new(&mut mem);
        let mut householder_factor = Mat::zeros(block_size, p);
        factor::qr_in_place(
            qr.as_mut(),
            householder_factor.as_mut(),
            Par::Seq,
            stack.rb_mut(),
            Default::default(),
        );
        let r = qr.as_ref();
        // Rank test: a diagonal entry of R below 1e-10 of the largest means a column is (to
        // round-off, ~1e-16 relative) a combination of the others — the design cannot separate
        // them.
        let rmax = (0..p).map(|j| r[(j, j)].abs()).fold(0.0, f64::max);
        if let Some(j) = (0..p).find(|&j| r[(j, j)].abs() <= 1e-10 * rmax) {
            return Err(SandfishError::Numerical {
                message: format!(
                    "model matrix is rank deficient at column {j}: the design cannot estimate every term"
                ),
            });
        }
        let mut qty = Mat::from_fn(n, 1, |i, _| y[i]);
        householder::apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
            r,
            householder_factor.as_ref(),
            Conj::Yes,
            qty.as_mut(),
            Par::Seq,
            stack.rb_mut(),
        );
        let mut q = Mat::from_fn(n, p, |i, j| if i == j { 1.0 } else { 0.0 });
        householder::apply_block_householder_sequence_on_the_left_in_place_with_conj(
            r,
            householder_factor.as_ref(),
            Conj::No,
            q.as_mut(),
            Par::Seq,
            stack.rb_mut(),
        );
        Ok(Self { qr, qty, q })
    }
}

/// Model matrix of `terms` at the points `x` (`result[run][term]`).
pub fn model_matrix(terms: &[Term], x: &[Vec<f64>]) -> Vec<Vec<f64>> {
    x.iter()
        .map(|pt| terms.iter().map(|t| t.value(pt)).collect())
        .collect()
}

/// A fitted full quadratic surface and its least-squares by-products.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadraticFit {
    /// The fitted surface (in the units of the `x` given to [`fit_quadratic`]).
    pub surface: ResponseSurface,
    /// Least-squares details (fitted values, residuals, leverages, (XᵀX)⁻¹ diagonal).
    pub least_squares: LeastSquares,
}

/// Fit the full quadratic model in the factors `names` to the points `x[run][factor]` and
/// responses `y`.
pub fn fit_quadratic(names: &[&str], x: &[Vec<f64>], y: &[f64]) -> Result<QuadraticFit> {
    let k = crate::study::calibration::plackett_burman::design_width(x)?;
    if names.len() != k {
        return Err(SandfishError::invalid(
            "response_surface.factor_names",
            names.len(),
            format!("one name per factor ({k})"),
        ));
    }
    let terms = quadratic_terms(k);
    let least_squares = least_squares(&model_matrix(&terms, x), y)?;
    Ok(QuadraticFit {
        surface: ResponseSurface {
            factor_names: names.iter().map(|s| s.to_string()).collect(),
            terms,
            coefficients: least_squares.coefficients.clone(),
        },
        least_squares,
    })
}

/// Rewrite a full quadratic surface in coded factors `z = (x − c)/h` as the same surface in
/// actual factors x (`ranges[i]` gives cᵢ and hᵢ). Substituting zᵢ = (xᵢ − cᵢ)/hᵢ:
/// `aᵢⱼ = bᵢⱼ/(hᵢhⱼ)`, `aᵢᵢ = bᵢᵢ/hᵢ²`, `aᵢ = bᵢ/hᵢ − Σⱼ≠ᵢ bᵢⱼcⱼ/(hᵢhⱼ) − 2bᵢᵢcᵢ/hᵢ²`,
/// `a₀ = b₀ − Σ bᵢcᵢ/hᵢ + Σᵢ<ⱼ bᵢⱼcᵢcⱼ/(hᵢhⱼ) + Σ bᵢᵢcᵢ²/hᵢ²`.
pub fn coded_to_actual(
    coded: &ResponseSurface,
    ranges: &[crate::study::calibration::box_behnken::FactorRange],
) -> Result<ResponseSurface> {
    let k = coded.factor_names.len();
    if ranges.len() != k || coded.terms != quadratic_terms(k) {
        return Err(SandfishError::invalid(
            "response_surface.coded_to_actual",
            format!("{} terms, {} ranges", coded.terms.len(), ranges.len()),
            format!("the full quadratic model in {k} factors and one range per factor"),
        ));
    }
    let c: Vec<f64> = ranges.iter().map(|r| r.centre()).collect();
    let h: Vec<f64> = ranges.iter().map(|r| r.half_range()).collect();
    let mut actual = vec![0.0; coded.terms.len()];
    for (t, b) in coded.terms.iter().zip(&coded.coefficients) {
        let idx = |term: Term| coded.terms.iter().position(|&u| u == term);
        // Every term below is in the full quadratic model (checked above), so `idx` is Some.
        let at = |term: Term| idx(term).expect("term of the full quadratic model");
        match *t {
            Term::Intercept => actual[at(Term::Intercept)] += b,
            Term::Linear(i) => {
                actual[at(Term::Linear(i))] += b / h[i];
                actual[at(Term::Intercept)] -= b * c[i] / h[i];
            }
            Term::Interaction(i, j) => {
                let s = b / (h[i] * h[j]);
                actual[at(Term::Interaction(i, j))] += s;
                actual[at(Term::Linear(i))] -= s * c[j];
                actual[at(Term::Linear(j))] -= s * c[i];
                actual[at(Term::Intercept)] += s * c[i] * c[j];
            }
            Term::Square(i) => {
                let s = b / (h[i] * h[i]);
                actual[at(Term::Square(i))] += s;
                actual[at(Term::Linear(i))] -= 2.0 * s * c[i];
                actual[at(Term::Intercept)] += s * c[i] * c[i];
            }
        }
    }
    Ok(ResponseSurface {
        factor_names: coded.factor_names.clone(),
        terms: coded.terms.clone(),
        coefficients: actual,
    })
}
