//! Agreement of sandfish's angles with the paper's: RMS difference, mean bias and Pearson
//! correlation over the runs with an angle, and Spearman's rank correlation with the standing
//! columns ranked on top.

use super::summary::RunSummary;

/// Agreement of sandfish's angles with the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Runs compared.
    pub n: usize,
    /// √(mean (sandfish − paper)²) (degrees).
    pub rms_difference_deg: f64,
    /// mean (sandfish − paper) (degrees).
    pub mean_bias_deg: f64,
    /// Pearson correlation of sandfish's and the paper's angles.
    pub correlation: f64,
    /// Pooled seed-to-seed standard deviation √(mean sᵢ²) over runs with ≥ 2 seeds (degrees).
    pub pooled_seed_sd_deg: Option<f64>,
}

/// RMS difference, bias and correlation over the summaries that have a paper angle.
pub fn agreement(summaries: &[RunSummary]) -> Option<Agreement> {
    let pairs: Vec<(f64, f64)> = summaries
        .iter()
        .filter(|s| s.mean_deg.is_finite())
        .filter_map(|s| s.run.paper_angle_deg.map(|p| (s.mean_deg, p)))
        .collect();
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let diffs: Vec<f64> = pairs.iter().map(|(s, p)| s - p).collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let bias = diffs.iter().sum::<f64>() / n;
    let (ms, mp) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pairs.iter().map(|(s, p)| (s - ms) * (p - mp)).sum();
    let sxx: f64 = pairs.iter().map(|(s, _)| (s - ms).powi(2)).sum();
    let syy: f64 = pairs.iter().map(|(_, p)| (p - mp).powi(2)).sum();
    let sds: Vec<f64> = summaries.iter().filter_map(|s| s.seed_sd_deg).collect();
    Some(Agreement {
        n: pairs.len(),
        rms_difference_deg: rms,
        mean_bias_deg: bias,
        correlation: if sxx > 0.0 && syy > 0.0 {
            sxy / (sxx * syy).sqrt()
        } else {
            f64::NAN
        },
        pooled_seed_sd_deg: (!sds.is_empty())
            .then(|| (sds.iter().map(|s| s * s).sum::<f64>() / sds.len() as f64).sqrt()),
    })
}

/// Agreement in order when some runs stand as columns (no angle): every compared run with a
/// paper angle, a column ranked above every pile (a free-standing wall is steeper than any
/// slope; the columns tie), Spearman's rank correlation with average ranks for ties (e.g.
/// Hollander & Wolfe, Nonparametric Statistical Methods, §8.5). And the paper's mean angle of
/// the runs that stood and of those that formed piles: if the columns are the paper's steep
/// runs, the first is the larger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankAgreement {
    /// Runs ranked (piles and columns).
    pub n: usize,
    /// Runs that stood as columns.
    pub columns: usize,
    /// Spearman's ρ between the paper's angles and sandfish's (columns at the top rank).
    pub spearman: f64,
    /// The paper's mean angle over the runs that stood in sandfish (degrees; NaN if none).
    pub paper_mean_of_columns_deg: f64,
    /// The paper's mean angle over the runs that formed piles (degrees; NaN if none).
    pub paper_mean_of_piles_deg: f64,
}

/// Average ranks 1..=n (ties share the mean of their ranks).
fn average_ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        for &k in &order[i..=j] {
            ranks[k] = 0.5 * (i + j) as f64 + 1.0;
        }
        i = j + 1;
    }
    ranks
}

/// [`RankAgreement`] over `summaries` (None with fewer than 3 runs or no spread).
pub fn rank_agreement(summaries: &[RunSummary]) -> Option<RankAgreement> {
    let runs: Vec<(f64, f64)> = summaries
        .iter()
        .filter_map(|s| {
            s.run.paper_angle_deg.map(|p| {
                let ours = if s.mean_deg.is_finite() {
                    s.mean_deg
                } else {
                    f64::INFINITY
                };
                (p, ours)
            })
        })
        .collect();
    if runs.len() < 3 {
        return None;
    }
    let rp = average_ranks(&runs.iter().map(|r| r.0).collect::<Vec<_>>());
    let rs = average_ranks(&runs.iter().map(|r| r.1).collect::<Vec<_>>());
    let n = runs.len() as f64;
    let m = 0.5 * (n + 1.0);
    let sxy: f64 = rp.iter().zip(&rs).map(|(a, b)| (a - m) * (b - m)).sum();
    let sxx: f64 = rp.iter().map(|a| (a - m).powi(2)).sum();
    let syy: f64 = rs.iter().map(|b| (b - m).powi(2)).sum();
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    let mean = |v: Vec<f64>| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let columns: Vec<f64> = runs
        .iter()
        .filter(|r| r.1.is_infinite())
        .map(|r| r.0)
        .collect();
    let piles: Vec<f64> = runs
        .iter()
        .filter(|r| r.1.is_finite())
        .map(|r| r.0)
        .collect();
    Some(RankAgreement {
        n: runs.len(),
        columns: columns.len(),
        spearman: sxy / (sxx * syy).sqrt(),
        paper_mean_of_columns_deg: mean(columns),
        paper_mean_of_piles_deg: mean(piles),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::repose_design::summary::one_seed_summary as summary;

    #[test]
    fn rank_agreement_puts_columns_on_top_and_averages_ties() {
        // Paper 20, 30, 40, 50; sandfish 25, 10, column, column. Ranks: paper 1 2 3 4, sandfish
        // 2 1 3.5 3.5: ρ = Σ(a−2.5)(b−2.5)/√(Σ(a−2.5)² Σ(b−2.5)²) = 3.5/√(5 · 4.5) = 0.7379.
        let s = [
            summary(20.0, 25.0),
            summary(30.0, 10.0),
            summary(40.0, f64::NAN),
            summary(50.0, f64::NAN),
        ];
        let r = rank_agreement(&s).unwrap();
        assert_eq!((r.n, r.columns), (4, 2));
        assert!(
            (r.spearman - 3.5 / (5.0f64 * 4.5).sqrt()).abs() < 1e-12,
            "{r:?}"
        );
        assert_eq!(r.paper_mean_of_columns_deg, 45.0);
        assert_eq!(r.paper_mean_of_piles_deg, 25.0);
        assert_eq!(average_ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
    }
}
