//! Box–Behnken three-level designs (Box & Behnken 1960, *Technometrics* 2:455).
//!
//! For k factors coded −1/0/+1 the design is, for every pair (i < j) of factors, the four runs
//! `(xᵢ, xⱼ) = (±1, ±1)` with every other factor at 0 (the midpoints of the 2·k·(k−1) cube edges),
//! plus `n₀` centre runs. For k = 4: 6 pairs × 4 = 24 edge runs. Coding between actual and coded
//! units is linear: `x_coded = (x − centre) / half_range`, `centre = (low + high)/2`,
//! `half_range = (high − low)/2`.

use crate::{Result, SandfishError};

/// Low and high actual level of one factor (coded −1 and +1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorRange {
    /// Actual value at coded −1.
    pub low: f64,
    /// Actual value at coded +1.
    pub high: f64,
}

impl FactorRange {
    /// Range from two levels in either order (the smaller becomes `low`).
    pub fn from_levels(a: f64, b: f64) -> Result<Self> {
        if !(a.is_finite() && b.is_finite()) || a == b {
            return Err(SandfishError::invalid(
                "factor_range",
                format!("({a}, {b})"),
                "two distinct finite levels",
            ));
        }
        Ok(Self {
            low: a.min(b),
            high: a.max(b),
        })
    }
    /// Midpoint (coded 0).
    pub fn centre(&self) -> f64 {
        0.5 * (self.low + self.high)
    }
    /// Half-width (one coded unit in actual units).
    pub fn half_range(&self) -> f64 {
        0.5 * (self.high - self.low)
    }
    /// Actual → coded.
    pub fn to_coded(&self, actual: f64) -> f64 {
        (actual - self.centre()) / self.half_range()
    }
    /// Coded → actual.
    pub fn to_actual(&self, coded: f64) -> f64 {
        self.centre() + coded * self.half_range()
    }
}

/// The k-factor Box–Behnken design in coded units: pairs (i < j) in lexicographic order, within
/// a pair `(−,−), (+,−), (−,+), (+,+)`, then `n_centre` centre runs.
pub fn box_behnken_design(k: usize, n_centre: usize) -> Result<Vec<Vec<f64>>> {
    if k < 3 {
        return Err(SandfishError::invalid(
            "box_behnken.factors",
            k,
            "at least 3 factors",
        ));
    }
    let mut runs = Vec::with_capacity(2 * k * (k - 1) + n_centre);
    for i in 0..k {
        for j in i + 1..k {
            for (si, sj) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                let mut run = vec![0.0; k];
                run[i] = si;
                run[j] = sj;
                runs.push(run);
            }
        }
    }
    runs.extend((0..n_centre).map(|_| vec![0.0; k]));
    Ok(runs)
}

/// Convert a coded design to actual units (`ranges[factor]`).
pub fn to_actual_units(coded: &[Vec<f64>], ranges: &[FactorRange]) -> Vec<Vec<f64>> {
    coded
        .iter()
        .map(|run| {
            run.iter()
                .zip(ranges)
                .map(|(&c, r)| r.to_actual(c))
                .collect()
        })
        .collect()
}

/// Convert an actual design to coded units (`ranges[factor]`).
pub fn to_coded_units(actual: &[Vec<f64>], ranges: &[FactorRange]) -> Vec<Vec<f64>> {
    actual
        .iter()
        .map(|run| {
            run.iter()
                .zip(ranges)
                .map(|(&a, r)| r.to_coded(a))
                .collect()
        })
        .collect()
}

/// What a run of a three-level design is, in coded units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DesignPoint {
    /// Every factor at 0.
    Centre,
    /// Factors `i < j` at `±1`, every other factor at 0.
    Edge {
        /// First factor at ±1.
        i: usize,
        /// Second factor at ±1.
        j: usize,
        /// Level of factor i.
        sign_i: i8,
        /// Level of factor j.
        sign_j: i8,
    },
    /// Anything else (not a Box–Behnken point).
    Other,
}

/// Classify a coded run; a level counts as −1, 0 or +1 if within `tol` of it.
pub fn classify_point(coded: &[f64], tol: f64) -> DesignPoint {
    let level = |x: f64| -> Option<i8> {
        [-1i8, 0, 1]
            .into_iter()
            .find(|&l| (x - f64::from(l)).abs() <= tol)
    };
    let levels: Option<Vec<i8>> = coded.iter().map(|&x| level(x)).collect();
    let Some(levels) = levels else {
        return DesignPoint::Other;
    };
    let nonzero: Vec<usize> = (0..levels.len()).filter(|&i| levels[i] != 0).collect();
    match nonzero.as_slice() {
        [] => DesignPoint::Centre,
        &[i, j] => DesignPoint::Edge {
            i,
            j,
            sign_i: levels[i],
            sign_j: levels[j],
        },
        _ => DesignPoint::Other,
    }
}

/// Result of checking a coded design against the Box–Behnken definition.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxBehnkenCheck {
    /// Number of centre runs.
    pub n_centre: usize,
    /// How often each of the 2·k·(k−1) edge points occurs, in [`box_behnken_design`] order.
    pub edge_counts: Vec<usize>,
    /// Indices of runs that are neither an edge point nor the centre.
    pub other_runs: Vec<usize>,
}

impl BoxBehnkenCheck {
    /// Every edge point exactly once, at least one centre run, nothing else.
    pub fn is_box_behnken(&self) -> bool {
        self.other_runs.is_empty() && self.n_centre > 0 && self.edge_counts.iter().all(|&c| c == 1)
    }
}

/// Classify every run of a coded k-factor design (tolerance `tol` on the levels).
pub fn check_box_behnken(coded: &[Vec<f64>], tol: f64) -> Result<BoxBehnkenCheck> {
    let k = crate::study::calibration::plackett_burman::design_width(coded)?;
    let reference = box_behnken_design(k, 0)?;
    let mut edge_counts = vec![0; reference.len()];
    let mut n_centre = 0;
    let mut other_runs = Vec::new();
    for (run, point) in coded.iter().enumerate() {
        match classify_point(point, tol) {
            DesignPoint::Centre => n_centre += 1,
            DesignPoint::Edge { .. } => {
                // Every edge point of k factors is in the reference design, so the search succeeds.
                let idx = reference
                    .iter()
                    .position(|r| r.iter().zip(point).all(|(a, b)| (a - b).abs() <= tol))
                    .expect("an edge point of k factors is in the k-factor design");
                edge_counts[idx] += 1;
            }
            DesignPoint::Other => other_runs.push(run),
        }
    }
    Ok(BoxBehnkenCheck {
        n_centre,
        edge_counts,
        other_runs,
    })
}
