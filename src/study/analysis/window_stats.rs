//! Statistics of a force series over a stable window and across packing seeds
//! (`docs/tools-in-soil.md` §4): block averaging for the standard error of a correlated series,
//! the Student-t interval over independent seeds, and the 2^k factorial effects of a blocked
//! (seed-replicated) design.

use crate::{Result, SandfishError};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// Mean of a correlated series and its standard error from block averaging.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockMean {
    /// Mean of the samples used (the block means' mean).
    pub mean: f64,
    /// Standard error s_B/√B, s_B the sample standard deviation of the B block means.
    pub standard_error: f64,
    /// Number of blocks B.
    pub blocks: usize,
}

/// The means of `blocks` contiguous blocks of equal length (a remainder at the end is
/// dropped); at least `min_blocks` blocks and one sample per block, else an error on `field`.
fn block_means(field: &str, samples: &[f64], blocks: usize, min_blocks: usize) -> Result<Vec<f64>> {
    if blocks < min_blocks || samples.len() < blocks {
        return Err(SandfishError::invalid(
            field,
            format!("{blocks} blocks of {} samples", samples.len()),
            format!("at least {min_blocks} blocks and one sample per block"),
        ));
    }
    let len = samples.len() / blocks;
    Ok(samples
        .chunks_exact(len)
        .take(blocks)
        .map(|c| c.iter().sum::<f64>() / len as f64)
        .collect())
}

/// Block average (Flyvbjerg & Petersen 1989): the series is cut into `blocks` contiguous blocks
/// of equal length (a remainder at the end is dropped); if the blocks are longer than the
/// correlation time their means are independent and SE = s_B/√B.
pub fn block_average(samples: &[f64], blocks: usize) -> Result<BlockMean> {
    let means = block_means("block_average.blocks", samples, blocks, 2)?;
    let (mean, sd) = mean_and_sd(&means);
    Ok(BlockMean {
        mean,
        standard_error: sd / (blocks as f64).sqrt(),
        blocks,
    })
}

/// Drift of a series across its window: a least-squares line through the B block means
/// (block centres equally spaced), its change from the first block centre to the last, and
/// the t statistic of the slope (residual sd with B − 2 degrees of freedom). A steady series
/// has |t| below t_{0.975, B−2}; a ramp has t far above it. Textbook regression slope test
/// (e.g. Montgomery & Runger, Applied Statistics, §11.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowDrift {
    /// Fitted change across the window, slope × (B − 1) block lengths (units of the samples).
    pub change: f64,
    /// `change` / mean of the block means.
    pub relative_change: f64,
    /// Slope / its standard error (infinite for a noise-free ramp, NaN for a constant series).
    pub t_statistic: f64,
    /// |t| < t_{0.975, B−2}: no drift detectable at the 5 % level.
    pub steady: bool,
}

/// [`WindowDrift`] of `samples` cut into `blocks` blocks (at least 3; a remainder is dropped as
/// in [`block_average`]).
pub fn window_drift(samples: &[f64], blocks: usize) -> Result<WindowDrift> {
    let means = block_means("window_drift.blocks", samples, blocks, 3)?;
    let b = blocks as f64;
    let x_mean = 0.5 * (b - 1.0);
    let y_mean = means.iter().sum::<f64>() / b;
    let sxx: f64 = (0..blocks).map(|i| (i as f64 - x_mean).powi(2)).sum();
    let sxy: f64 = means
        .iter()
        .enumerate()
        .map(|(i, y)| (i as f64 - x_mean) * (y - y_mean))
        .sum();
    let slope = sxy / sxx;
    let residual_ss: f64 = means
        .iter()
        .enumerate()
        .map(|(i, y)| (y - y_mean - slope * (i as f64 - x_mean)).powi(2))
        .sum();
    let slope_se = (residual_ss / (b - 2.0) / sxx).sqrt();
    let t_statistic = slope / slope_se;
    let critical = t_quantile(0.95, b - 2.0)?;
    let change = slope * (b - 1.0);
    Ok(WindowDrift {
        change,
        relative_change: change / y_mean,
        t_statistic,
        steady: t_statistic.abs() < critical,
    })
}

/// Sample mean and sample standard deviation (n − 1 in the denominator; 0 for one value).
pub fn mean_and_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
    (mean, (ss / (n - 1.0)).sqrt())
}

/// Two-sided Student-t quantile t_{1−(1−c)/2, df}.
pub fn t_quantile(confidence: f64, degrees_of_freedom: f64) -> Result<f64> {
    if !(confidence > 0.0 && confidence < 1.0 && degrees_of_freedom >= 1.0) {
        return Err(SandfishError::invalid(
            "t_quantile",
            format!("confidence {confidence}, df {degrees_of_freedom}"),
            "0 < confidence < 1 and df >= 1",
        ));
    }
    let t = StudentsT::new(0.0, 1.0, degrees_of_freedom)
        .map_err(|e| SandfishError::invalid("t_quantile.df", degrees_of_freedom, e.to_string()))?;
    Ok(t.inverse_cdf(0.5 + 0.5 * confidence))
}

/// Mean over independent replicates (packing seeds) with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanInterval {
    pub mean: f64,
    /// Half width t·s/√n of the interval.
    pub half_width: f64,
    /// Sample standard deviation of the replicates.
    pub sd: f64,
    pub n: usize,
}

/// Mean of `values` with the two-sided Student-t interval at `confidence` (e.g. 0.95).
pub fn t_interval(values: &[f64], confidence: f64) -> Result<MeanInterval> {
    if values.len() < 2 {
        return Err(SandfishError::invalid(
            "t_interval.replicates",
            values.len(),
            "at least 2 replicates",
        ));
    }
    let (mean, sd) = mean_and_sd(values);
    let n = values.len();
    let t = t_quantile(confidence, (n - 1) as f64)?;
    Ok(MeanInterval {
        mean,
        half_width: t * sd / (n as f64).sqrt(),
        sd,
        n,
    })
}

/// One effect of a two-level factorial design.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorialEffect {
    /// `A`, `B`, `AB`, ... (letters in the order the factors were given).
    pub name: String,
    /// Effect = mean response at + minus mean at − of the contrast column.
    pub effect: f64,
    /// Standard error 2 s/√N from the blocked error mean square.
    pub standard_error: f64,
    /// Two-sided p-value of t = effect/SE with the error degrees of freedom.
    pub p_value: f64,
}

/// Effects of a full 2^k factorial replicated in blocks (packing seeds): `levels[run][factor]`
/// is ±1, `responses[run][block]` the response of run `run` on block `block`. The error mean
/// square is the run × block interaction (randomised complete blocks: the same bed serves every
/// run of a block), df = (runs − 1)(blocks − 1).
pub fn blocked_factorial(
    levels: &[Vec<i8>],
    responses: &[Vec<f64>],
) -> Result<Vec<FactorialEffect>> {
    let runs = levels.len();
    let k = levels.first().map_or(0, Vec::len);
    let blocks = responses.first().map_or(0, Vec::len);
    if runs != 1 << k || k == 0 || responses.len() != runs || blocks < 2 {
        return Err(SandfishError::invalid(
            "factorial.design",
            format!("{runs} runs, {k} factors, {blocks} blocks"),
            "a full 2^k design with at least 2 blocks",
        ));
    }
    if responses.iter().any(|r| r.len() != blocks) || levels.iter().any(|l| l.len() != k) {
        return Err(SandfishError::invalid(
            "factorial.responses",
            "ragged table",
            "one response per run and block",
        ));
    }
    let n = (runs * blocks) as f64;
    let grand = responses.iter().flatten().sum::<f64>() / n;
    let run_mean: Vec<f64> = responses
        .iter()
        .map(|r| r.iter().sum::<f64>() / blocks as f64)
        .collect();
    let block_mean: Vec<f64> = (0..blocks)
        .map(|b| responses.iter().map(|r| r[b]).sum::<f64>() / runs as f64)
        .collect();
    let mut ss_error = 0.0;
    for (i, r) in responses.iter().enumerate() {
        for (b, y) in r.iter().enumerate() {
            ss_error += (y - run_mean[i] - block_mean[b] + grand).powi(2);
        }
    }
    let df = ((runs - 1) * (blocks - 1)) as f64;
    let s = (ss_error / df).sqrt();
    let se = 2.0 * s / n.sqrt();
    let t_dist = StudentsT::new(0.0, 1.0, df)
        .map_err(|e| SandfishError::invalid("factorial.df", df, e.to_string()))?;
    let letters: Vec<char> = (0..k).map(|f| (b'A' + f as u8) as char).collect();
    let mut effects = Vec::new();
    for mask in 1..(1usize << k) {
        let name: String = (0..k)
            .filter(|f| mask & (1 << f) != 0)
            .map(|f| letters[f])
            .collect();
        let contrast: f64 = (0..runs)
            .map(|i| {
                let sign: i32 = (0..k)
                    .filter(|f| mask & (1 << f) != 0)
                    .map(|f| i32::from(levels[i][f]))
                    .product();
                f64::from(sign) * run_mean[i]
            })
            .sum();
        let effect = contrast / (runs as f64 / 2.0);
        let p_value = if se > 0.0 {
            2.0 * (1.0 - t_dist.cdf((effect / se).abs()))
        } else {
            0.0
        };
        effects.push(FactorialEffect {
            name,
            effect,
            standard_error: se,
            p_value,
        });
    }
    // Main effects first, then two-factor, then higher interactions.
    effects.sort_by_key(|e| e.name.len());
    Ok(effects)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_drift_recovers_a_ramp_and_passes_a_symmetric_series() {
        // Block means 0, 1, 3 (one sample per block): least squares slope 1.5 per block, change
        // 3 from the first block to the last, mean 4/3 (hand computation).
        let d = window_drift(&[0.0, 1.0, 3.0], 3).unwrap();
        assert!((d.change - 3.0).abs() < 1e-12, "{d:?}");
        assert!((d.relative_change - 3.0 / (4.0 / 3.0)).abs() < 1e-12);
        // A ramp 1..=10 with ±0.1 alternating noise (+ at even i): the noise adds
        // Σ(i − 4.5)(±0.1) = −0.5 to Sxy; with Sxx = 82.5 the slope is 1 − 0.5/82.5 and the change
        // 9 (1 − 0.5/82.5) = 8.94545… (hand computation, to round-off); t ≫ t_{0.975,8} = 2.31.
        let ramp: Vec<f64> = (0..10)
            .map(|i| 1.0 + i as f64 + if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        let d = window_drift(&ramp, 10).unwrap();
        assert!(
            (d.change - 9.0 * (1.0 - 0.5 / 82.5)).abs() < 1e-12
                && d.t_statistic > 20.0
                && !d.steady,
            "{d:?}"
        );
        // Palindromic block means have slope exactly 0: steady.
        let flat = [1.0, 3.0, 2.0, 5.0, 4.0, 4.0, 5.0, 2.0, 3.0, 1.0];
        let d = window_drift(&flat, 10).unwrap();
        assert!(d.change.abs() < 1e-12 && d.steady, "{d:?}");
        assert!(window_drift(&flat, 2).is_err());
    }

    #[test]
    fn block_average_of_alternating_series() {
        // Blocks of even length of ±1 alternating: every block mean is exactly 0 + offset.
        let s: Vec<f64> = (0..100)
            .map(|i| 5.0 + if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let b = block_average(&s, 10).unwrap();
        assert_eq!(b.mean, 5.0);
        assert_eq!(b.standard_error, 0.0);
    }

    #[test]
    fn t_interval_matches_table_value() {
        // t_{0.975, 2} = 4.302653 (standard tables, 6 digits).
        let m = t_interval(&[1.0, 2.0, 3.0], 0.95).unwrap();
        assert!((m.half_width - 4.302653 * 1.0 / 3f64.sqrt()).abs() < 1e-5);
    }

    #[test]
    fn factorial_recovers_planted_effects() {
        // y = 10 + 1.5 A − 0.5 C + 0.25 AB + block offset (0, 0.3) + tiny block×run noise.
        let mut levels = Vec::new();
        let mut responses = Vec::new();
        for i in 0..8 {
            let l: Vec<i8> = (0..3)
                .map(|f| if i & (1 << f) != 0 { 1 } else { -1 })
                .collect();
            let (a, b, c) = (f64::from(l[0]), f64::from(l[1]), f64::from(l[2]));
            let y = 10.0 + 1.5 * a - 0.5 * c + 0.25 * a * b;
            let noise = if i % 3 == 0 { 1e-3 } else { -1e-3 };
            responses.push(vec![y + noise, y + 0.3 - noise]);
            levels.push(l);
        }
        let e = blocked_factorial(&levels, &responses).unwrap();
        let get = |n: &str| e.iter().find(|x| x.name == n).unwrap();
        // Effect = 2 × coefficient; the planted noise is ±1e-3, so effects to 1e-2.
        assert!((get("A").effect - 3.0).abs() < 1e-2);
        assert!((get("C").effect + 1.0).abs() < 1e-2);
        assert!((get("AB").effect - 0.5).abs() < 1e-2);
        assert!(get("B").effect.abs() < 1e-2);
        assert!(get("A").p_value < 1e-6 && get("B").p_value > 0.05);
    }
}
