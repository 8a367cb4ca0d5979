//! Path of steepest ascent (climbing) from a screening result.
//!
//! Box & Wilson (1951); Montgomery, *Design and Analysis of Experiments* §11.2: starting from a
//! point, each factor moves by a fixed step per run in the direction that increases the
//! response, i.e. along `sign(effect)`. Run k (k = 0, 1, …) is
//! `xᵢ(k) = clamp(startᵢ + k·sign(effectᵢ)·|stepᵢ|, lowᵢ, highᵢ)`; the clamp keeps the path inside
//! the admissible factor range (the paper replaces a nominal restitution coefficient of 0 by its
//! lower level 0.01). The run closest to the target response brackets the region for the
//! response-surface design.

use crate::{Result, SandfishError};

/// One factor of a climbing path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFactor {
    /// Value at run 0.
    pub start: f64,
    /// Screening main effect; only its sign is used (direction of increasing response).
    pub effect: f64,
    /// Step per run (its magnitude is used; the sign comes from `effect`).
    pub step: f64,
    /// Lowest admissible value.
    pub low: f64,
    /// Highest admissible value.
    pub high: f64,
}

/// The `n_runs` points of the steepest-ascent path (`result[run][factor]`).
pub fn steepest_ascent_path(factors: &[PathFactor], n_runs: usize) -> Result<Vec<Vec<f64>>> {
    for (i, f) in factors.iter().enumerate() {
        if f.low.is_nan()
            || f.high.is_nan()
            || f.low > f.high
            || !f.start.is_finite()
            || !f.step.is_finite()
        {
            return Err(SandfishError::invalid(
                format!("steepest_ascent.factor[{i}]"),
                format!("{f:?}"),
                "finite start and step, low <= high",
            ));
        }
        if f.effect == 0.0 || !f.effect.is_finite() {
            return Err(SandfishError::invalid(
                format!("steepest_ascent.factor[{i}].effect"),
                f.effect,
                "a finite non-zero effect (its sign sets the direction)",
            ));
        }
    }
    Ok((0..n_runs)
        .map(|k| {
            factors
                .iter()
                .map(|f| {
                    let value = f.start + k as f64 * f.effect.signum() * f.step.abs();
                    value.clamp(f.low, f.high)
                })
                .collect()
        })
        .collect())
}

/// Relative error `|y − target| / |target|` in percent, the paper's criterion for Table 7.
pub fn relative_error_percent(response: f64, target: f64) -> Result<f64> {
    if target == 0.0 || !target.is_finite() {
        return Err(SandfishError::invalid(
            "steepest_ascent.target",
            target,
            "a finite non-zero target",
        ));
    }
    Ok(100.0 * (response - target).abs() / target.abs())
}

/// Index of the run whose response is closest to `target` (first one on ties).
pub fn closest_run(responses: &[f64], target: f64) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, y) in responses.iter().enumerate() {
        let d = (y - target).abs();
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((i, d));
        }
    }
    best.map(|(i, _)| i)
}
