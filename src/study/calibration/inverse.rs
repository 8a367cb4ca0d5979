//! Inverse calibration: parameter sets inside the design region whose predicted response meets
//! a target (the paper's "optimisation" to 53° behind Table 9).
//!
//! Desirability (Derringer & Suich 1980, *J. Quality Technology* 12:214), target-is-best form
//! with weights 1: for limits L < T < U,
//! `d(y) = (y − L)/(T − L)` on [L, T], `(U − y)/(U − T)` on [T, U], 0 outside.
//! The set {ŷ = T} is a (k−1)-dimensional surface, so many settings have d = 1; the search
//! reports several, ranked by desirability (compared to 1e-6) and then by the Euclidean distance
//! from the design centre in coded units (the least extrapolating setting first).
//!
//! Search (deterministic, no random starts): every point of a regular grid in the coded cube
//! [−1, 1]ᵏ is moved onto the target surface by Newton steps along the gradient,
//! `x ← clamp(x − (ŷ(x) − T)·∇ŷ/‖∇ŷ‖², −1, 1)` (the minimum-norm linearised correction), then
//! solutions closer than a minimum separation to a better-ranked one are dropped.

use crate::study::calibration::box_behnken::FactorRange;
use crate::study::calibration::response_surface::ResponseSurface;
use crate::{Result, SandfishError};

/// Target-is-best desirability with limits `low < target < high` (weights 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetDesirability {
    /// Response at which desirability falls to 0 from below.
    pub low: f64,
    /// Response with desirability 1.
    pub target: f64,
    /// Response at which desirability falls to 0 from above.
    pub high: f64,
}

impl TargetDesirability {
    /// Validated desirability; requires `low < target < high`.
    pub fn new(low: f64, target: f64, high: f64) -> Result<Self> {
        if !(low < target && target < high) {
            return Err(SandfishError::invalid(
                "desirability.target",
                format!("low {low}, target {target}, high {high}"),
                "low < target < high (the target inside the observed response range)",
            ));
        }
        Ok(Self { low, target, high })
    }

    /// d(y) ∈ [0, 1].
    pub fn value(&self, y: f64) -> f64 {
        if y <= self.low || y >= self.high || !y.is_finite() {
            0.0
        } else if y <= self.target {
            (y - self.low) / (self.target - self.low)
        } else {
            (self.high - y) / (self.high - self.target)
        }
    }
}

/// One candidate setting.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseSolution {
    /// Factor values in actual units.
    pub actual: Vec<f64>,
    /// Factor values in coded units.
    pub coded: Vec<f64>,
    /// Predicted response ŷ.
    pub predicted: f64,
    /// d(ŷ).
    pub desirability: f64,
    /// ‖coded‖₂, distance from the design centre.
    pub distance_from_centre: f64,
}

/// Search settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseSearch {
    /// Grid levels per factor over [−1, 1] (odd, so the centre is a start).
    pub grid_levels: usize,
    /// Newton iterations per start.
    pub max_iterations: usize,
    /// Minimum coded distance between reported solutions.
    pub min_separation: f64,
    /// Number of solutions reported.
    pub max_solutions: usize,
}

impl Default for InverseSearch {
    fn default() -> Self {
        Self {
            grid_levels: 9,
            max_iterations: 50,
            min_separation: 0.5,
            max_solutions: 5,
        }
    }
}

/// Evaluate one setting (actual units) on a surface.
pub fn evaluate_setting(
    surface: &ResponseSurface,
    ranges: &[FactorRange],
    desirability: &TargetDesirability,
    actual: &[f64],
) -> InverseSolution {
    let coded: Vec<f64> = actual
        .iter()
        .zip(ranges)
        .map(|(&a, r)| r.to_coded(a))
        .collect();
    let predicted = surface.predict(actual);
    InverseSolution {
        actual: actual.to_vec(),
        distance_from_centre: coded.iter().map(|c| c * c).sum::<f64>().sqrt(),
        coded,
        predicted,
        desirability: desirability.value(predicted),
    }
}

/// Settings inside the coded cube whose prediction meets the target, best first (see module docs).
pub fn inverse_solutions(
    surface: &ResponseSurface,
    ranges: &[FactorRange],
    desirability: &TargetDesirability,
    search: &InverseSearch,
) -> Result<Vec<InverseSolution>> {
    let k = surface.factor_names.len();
    if ranges.len() != k {
        return Err(SandfishError::invalid(
            "inverse.ranges",
            ranges.len(),
            format!("one range per factor ({k})"),
        ));
    }
    if search.grid_levels < 2 || search.max_solutions == 0 {
        return Err(SandfishError::invalid(
            "inverse.search",
            format!("{search:?}"),
            "grid_levels >= 2 and max_solutions >= 1",
        ));
    }
    let levels = search.grid_levels;
    let n_starts = levels.pow(k as u32);
    let mut candidates = Vec::new();
    for index in 0..n_starts {
        let start: Vec<f64> = (0..k)
            .map(|i| {
                let l = (index / levels.pow(i as u32)) % levels;
                -1.0 + 2.0 * l as f64 / (levels - 1) as f64
            })
            .collect();
        let coded = newton_to_target(surface, ranges, desirability, search, start);
        let solution = evaluate_setting(surface, ranges, desirability, &to_actual(ranges, &coded));
        if solution.desirability > 0.0 {
            candidates.push(solution);
        }
    }
    candidates.sort_by(|a, b| {
        let key = |s: &InverseSolution| (s.desirability * 1e6).round();
        key(b)
            .total_cmp(&key(a))
            .then(a.distance_from_centre.total_cmp(&b.distance_from_centre))
            .then_with(|| {
                a.coded
                    .iter()
                    .zip(&b.coded)
                    .map(|(x, y)| x.total_cmp(y))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
    });
    Ok(separated(candidates, search))
}

/// The actual units of a coded setting.
fn to_actual(ranges: &[FactorRange], coded: &[f64]) -> Vec<f64> {
    coded
        .iter()
        .zip(ranges)
        .map(|(&c, r)| r.to_actual(c))
        .collect()
}

/// Minimum-norm Newton steps from the coded setting `coded` toward ŷ = target, each clamped to
/// the cube, until the residual vanishes, the gradient does, or `search.max_iterations`.
fn newton_to_target(
    surface: &ResponseSurface,
    ranges: &[FactorRange],
    desirability: &TargetDesirability,
    search: &InverseSearch,
    mut coded: Vec<f64>,
) -> Vec<f64> {
    for _ in 0..search.max_iterations {
        let actual = to_actual(ranges, &coded);
        let residual = surface.predict(&actual) - desirability.target;
        // Chain rule: ∂ŷ/∂x_coded = ∂ŷ/∂x_actual · half_range.
        let grad: Vec<f64> = surface
            .gradient(&actual)
            .iter()
            .zip(ranges)
            .map(|(g, r)| g * r.half_range())
            .collect();
        let g2: f64 = grad.iter().map(|g| g * g).sum();
        if residual.abs() <= 1e-12 * desirability.target.abs().max(1.0) || g2 == 0.0 {
            break;
        }
        for (c, g) in coded.iter_mut().zip(&grad) {
            *c = (*c - residual * g / g2).clamp(-1.0, 1.0);
        }
    }
    coded
}

/// The sorted `candidates` kept best first, each at least `search.min_separation` (coded) from
/// every one kept before it, at most `search.max_solutions`.
fn separated(candidates: Vec<InverseSolution>, search: &InverseSearch) -> Vec<InverseSolution> {
    let mut kept: Vec<InverseSolution> = Vec::new();
    for c in candidates {
        if kept.len() == search.max_solutions {
            break;
        }
        let far = kept.iter().all(|s| {
            s.coded
                .iter()
                .zip(&c.coded)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                >= search.min_separation
        });
        if far {
            kept.push(c);
        }
    }
    kept
}
