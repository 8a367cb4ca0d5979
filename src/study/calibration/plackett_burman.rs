//! Plackett–Burman two-level screening designs and their main-effect analysis.
//!
//! Design (Plackett & Burman 1946, *Biometrika* 33:305): for N = 12 runs, the first row is the
//! generator `+ + − + + + − − − + −`; each following row is the previous one shifted cyclically
//! one place to the right; the last row is all `−`. Every column then has six `+` and six `−`
//! and every pair of columns is orthogonal.
//!
//! Analysis (Montgomery, *Design and Analysis of Experiments*, §6–8): with factor levels coded
//! ±1, the main effect of a column `x` is `mean(y | x = +1) − mean(y | x = −1) = Σ xᵢyᵢ / (N/2)`,
//! its sum of squares is `N·effect²/4`, and its contribution is that sum of squares as a
//! percentage of the total corrected sum of squares `Σ (yᵢ − ȳ)²`.

use crate::{Result, SandfishError};

/// Generator row of the 12-run Plackett–Burman design (Plackett & Burman 1946).
pub const PB12_GENERATOR: [i8; 11] = [1, 1, -1, 1, 1, 1, -1, -1, -1, 1, -1];

/// Build an N-run Plackett–Burman design (N = generator length + 1) from its cyclic generator:
/// row k (k = 0..N−2) is the generator shifted right by k places, the last row is all −1.
pub fn plackett_burman_design(generator: &[i8]) -> Result<Vec<Vec<f64>>> {
    if generator.is_empty() || generator.iter().any(|&g| g != 1 && g != -1) {
        return Err(SandfishError::invalid(
            "plackett_burman.generator",
            format!("{generator:?}"),
            "a non-empty row of +1/-1",
        ));
    }
    let k = generator.len();
    let mut rows: Vec<Vec<f64>> = (0..k)
        .map(|shift| {
            cyclic_shift_right(generator, shift)
                .iter()
                .map(|&g| f64::from(g))
                .collect()
        })
        .collect();
    rows.push(vec![-1.0; k]);
    Ok(rows)
}

/// The generator shifted cyclically `shift` places to the right.
pub fn cyclic_shift_right(generator: &[i8], shift: usize) -> Vec<i8> {
    let k = generator.len();
    (0..k).map(|j| generator[(j + k - shift % k) % k]).collect()
}

/// If `row` (coded ±1) is the generator shifted right by some number of places, that number.
pub fn cyclic_shift_of(row: &[f64], generator: &[i8]) -> Option<usize> {
    if row.len() != generator.len() {
        return None;
    }
    (0..generator.len()).find(|&shift| {
        cyclic_shift_right(generator, shift)
            .iter()
            .zip(row)
            .all(|(&g, &r)| f64::from(g) == r)
    })
}

/// Code a column of two physical levels to ±1 (the larger value is +1). Errors if the column
/// does not hold exactly two distinct values.
pub fn code_two_level_column(name: &str, values: &[f64]) -> Result<Vec<f64>> {
    let low = values.iter().copied().fold(f64::INFINITY, f64::min);
    let high = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if values.iter().any(|&v| v != low && v != high) || low >= high {
        return Err(SandfishError::invalid(
            format!("plackett_burman.{name}"),
            format!("{values:?}"),
            "exactly two distinct levels",
        ));
    }
    Ok(values
        .iter()
        .map(|&v| if v == high { 1.0 } else { -1.0 })
        .collect())
}

/// Balance and orthogonality of a two-level design (rows of ±1).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLevelDesignCheck {
    /// Σ xᵢ of each column (0 for a balanced column).
    pub column_sums: Vec<f64>,
    /// Column pairs (i, j, Σ xᵢxⱼ) with a non-zero inner product (empty if orthogonal).
    pub non_orthogonal_pairs: Vec<(usize, usize, f64)>,
}

impl TwoLevelDesignCheck {
    /// Balanced (every column sums to 0) and orthogonal (every pair of columns has Σ xᵢxⱼ = 0).
    pub fn is_orthogonal_and_balanced(&self) -> bool {
        self.column_sums.iter().all(|&s| s == 0.0) && self.non_orthogonal_pairs.is_empty()
    }
}

/// Column sums and pairwise inner products of a coded two-level design.
pub fn check_two_level_design(coded: &[Vec<f64>]) -> Result<TwoLevelDesignCheck> {
    let k = design_width(coded)?;
    let column = |j: usize| coded.iter().map(move |row| row[j]);
    let column_sums = (0..k).map(|j| column(j).sum()).collect();
    let mut non_orthogonal_pairs = Vec::new();
    for i in 0..k {
        for j in i + 1..k {
            let dot: f64 = coded.iter().map(|row| row[i] * row[j]).sum();
            if dot != 0.0 {
                non_orthogonal_pairs.push((i, j, dot));
            }
        }
    }
    Ok(TwoLevelDesignCheck {
        column_sums,
        non_orthogonal_pairs,
    })
}

/// Main effect of one column of a screening design.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorEffect {
    /// Column name (A, B, ..., L).
    pub name: String,
    /// `mean(y|+1) − mean(y|−1)`; Design-Expert's "standardized effect" (effect in coded units).
    pub effect: f64,
    /// `N·effect²/4`.
    pub sum_of_squares: f64,
    /// Sum of squares as % of the total corrected sum of squares.
    pub contribution_percent: f64,
    /// `effect / se(effect)` with `se = 2·√(MS_dummy/N)` from the dummy columns (None if there
    /// are no dummy columns).
    pub t_value: Option<f64>,
    /// 1 for the largest sum of squares among the real factors (dummies are not ranked).
    pub rank: Option<usize>,
    /// Whether this column is a dummy (unassigned) column.
    pub is_dummy: bool,
}

/// Main-effect analysis of a two-level screening design.
#[derive(Debug, Clone, PartialEq)]
pub struct ScreeningAnalysis {
    /// One entry per column, in column order.
    pub effects: Vec<FactorEffect>,
    /// `Σ (yᵢ − ȳ)²`.
    pub total_sum_of_squares: f64,
    /// Mean square of the dummy columns (the error estimate), if any.
    pub dummy_mean_square: Option<f64>,
}

/// Effects, sums of squares, contributions, t-values and ranks of every column of a coded
/// two-level design (`coded[run][column]` = ±1); `dummy[j]` marks unassigned columns whose
/// sums of squares estimate the error. Ranks are by sum of squares (largest = 1), ties by
/// column order.
pub fn analyze_screening(
    names: &[&str],
    coded: &[Vec<f64>],
    responses: &[f64],
    dummy: &[bool],
) -> Result<ScreeningAnalysis> {
    let (k, n) = check_screening_data(names, coded, responses, dummy)?;
    let nf = n as f64;
    let mean = responses.iter().sum::<f64>() / nf;
    let total_sum_of_squares: f64 = responses.iter().map(|y| (y - mean).powi(2)).sum();
    if !(total_sum_of_squares > 0.0 && total_sum_of_squares.is_finite()) {
        return Err(SandfishError::invalid(
            "plackett_burman.responses",
            format!("{responses:?}"),
            "finite responses that are not all equal",
        ));
    }
    let effects_ss: Vec<(f64, f64)> = (0..k)
        .map(|j| {
            let contrast: f64 = coded.iter().zip(responses).map(|(row, y)| row[j] * y).sum();
            let effect = contrast / (nf / 2.0);
            (effect, nf * effect * effect / 4.0)
        })
        .collect();
    let n_dummy = dummy.iter().filter(|&&d| d).count();
    let dummy_mean_square = (n_dummy > 0).then(|| {
        effects_ss
            .iter()
            .zip(dummy)
            .filter(|(_, d)| **d)
            .map(|((_, ss), _)| ss)
            .sum::<f64>()
            / n_dummy as f64
    });
    let se_effect = dummy_mean_square.map(|ms| 2.0 * (ms / nf).sqrt());
    let mut order: Vec<usize> = (0..k).filter(|&j| !dummy[j]).collect();
    order.sort_by(|&a, &b| effects_ss[b].1.total_cmp(&effects_ss[a].1).then(a.cmp(&b)));
    let effects = (0..k)
        .map(|j| FactorEffect {
            name: names[j].to_string(),
            effect: effects_ss[j].0,
            sum_of_squares: effects_ss[j].1,
            contribution_percent: 100.0 * effects_ss[j].1 / total_sum_of_squares,
            t_value: se_effect.map(|se| effects_ss[j].0 / se),
            rank: order.iter().position(|&o| o == j).map(|p| p + 1),
            is_dummy: dummy[j],
        })
        .collect();
    Ok(ScreeningAnalysis {
        effects,
        total_sum_of_squares,
        dummy_mean_square,
    })
}

/// The (columns, runs) of a screening design, after checking one name and dummy flag per
/// column, one response per run and coded levels of ±1 only.
fn check_screening_data(
    names: &[&str],
    coded: &[Vec<f64>],
    responses: &[f64],
    dummy: &[bool],
) -> Result<(usize, usize)> {
    let k = design_width(coded)?;
    let n = coded.len();
    if names.len() != k || dummy.len() != k {
        return Err(SandfishError::invalid(
            "plackett_burman.names",
            format!("{} names, {} dummy flags", names.len(), dummy.len()),
            format!("one per column ({k})"),
        ));
    }
    if responses.len() != n {
        return Err(SandfishError::invalid(
            "plackett_burman.responses",
            responses.len(),
            format!("one per run ({n})"),
        ));
    }
    if let Some((i, j)) = coded
        .iter()
        .enumerate()
        .flat_map(|(i, row)| row.iter().enumerate().map(move |(j, &v)| (i, j, v)))
        .find(|&(_, _, v)| v != 1.0 && v != -1.0)
        .map(|(i, j, _)| (i, j))
    {
        return Err(SandfishError::invalid(
            format!("plackett_burman.coded[{i}][{j}]"),
            coded[i][j],
            "+1 or -1",
        ));
    }
    Ok((k, n))
}

/// Number of columns of a rectangular, non-empty design.
pub(crate) fn design_width(rows: &[Vec<f64>]) -> Result<usize> {
    let k = rows.first().map(Vec::len).unwrap_or(0);
    if k == 0 {
        return Err(SandfishError::invalid(
            "design",
            "empty",
            "at least one run and one factor",
        ));
    }
    if let Some(i) = rows.iter().position(|r| r.len() != k) {
        return Err(SandfishError::invalid(
            format!("design.run[{i}]"),
            format!("{} factors", rows[i].len()),
            format!("{k} factors like run 0"),
        ));
    }
    Ok(k)
}
