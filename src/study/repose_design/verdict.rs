//! The verdict on an angle against the measured 53° ± 2°, and the sentences that state it.

use super::summary::RunSummary;
use crate::study::analysis::window_stats::t_interval;
use crate::study::calibration::paper_chain::TARGET_REPOSE_DEG;

/// The Table 9 line of a summary: the mean angle and its difference to the measured 53°, the
/// seeds that gave no angle, and the column tops where no seed did.
pub(super) fn table9_sentence(t: &RunSummary) -> String {
    let target = TARGET_REPOSE_DEG;
    let failed = if t.failed_seeds > 0 {
        format!("; {} seed(s) without angle", t.failed_seeds)
    } else {
        String::new()
    };
    if t.angles_deg.is_empty() {
        return format!(
            "Table 9 set: no angle at any seed (the column stands; tops {}), measured {target}°: not comparable (target: within 2°).\n\n",
            column_tops(&t.pile_heights_m)
        );
    }
    let seeds: Vec<String> = t.angles_deg.iter().map(|a| format!("{a:.2}°")).collect();
    format!(
        "Table 9 set: sandfish {:.2}° (seeds: {}{failed}), measured {target}°: difference {:+.2}° (target: within 2°; {}).\n\n",
        t.mean_deg,
        seeds.join(", "),
        t.mean_deg - target,
        target_verdict(&t.angles_deg)
    )
}

/// Column tops per seed in mm, e.g. `45.4 mm, 45.9 mm`.
pub(super) fn column_tops(pile_heights_m: &[f64]) -> String {
    pile_heights_m
        .iter()
        .map(|h| format!("{:.1} mm", h * 1e3))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Half width of the repose target: within 2° of the measured 53°.
pub const TARGET_TOLERANCE_DEG: f64 = 2.0;

/// Whether the mean angle over packing seeds is within [`TARGET_TOLERANCE_DEG`] of 53°, judged
/// by the 95 % Student-t interval of the mean (`analysis::window_stats::t_interval`): within when
/// the whole interval is inside 53 ± 2°, outside when none of it is, otherwise not resolved by
/// the seeds run. With one seed there is no interval, and no verdict.
pub fn target_verdict(angles_deg: &[f64]) -> String {
    let target = TARGET_REPOSE_DEG;
    let (lo, hi) = (target - TARGET_TOLERANCE_DEG, target + TARGET_TOLERANCE_DEG);
    let Ok(ci) = t_interval(angles_deg, 0.95) else {
        return format!(
            "{} seed(s) with an angle: no interval, no verdict",
            angles_deg.len()
        );
    };
    let (a, b) = (ci.mean - ci.half_width, ci.mean + ci.half_width);
    let verdict = if a >= lo && b <= hi {
        "within the target"
    } else if b < lo || a > hi {
        "outside the target"
    } else {
        "not resolved by these seeds"
    };
    format!(
        "sd {:.2}° over {} seeds, 95 % interval of the mean {a:.2}–{b:.2}°: {verdict}",
        ci.sd, ci.n
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::repose_design::summary::one_seed_summary as summary;

    #[test]
    fn table9_sentence_names_standing_columns_instead_of_nan() {
        let column = summary(53.0, f64::NAN);
        let text = table9_sentence(&column);
        assert!(text.contains("no angle at any seed"), "{text}");
        assert!(text.contains("tops 20.0 mm"), "{text}");
        assert!(!text.contains("NaN"), "{text}");
        let pile = summary(53.0, 51.5);
        let text = table9_sentence(&pile);
        assert!(text.contains("sandfish 51.50°"), "{text}");
        assert!(text.contains("difference -1.50°"), "{text}");
    }

    #[test]
    fn target_verdict_judges_the_95_percent_interval_against_53_plus_minus_2() {
        // 52.5 and 53.5, five times each: mean 53, sd 0.5·√(10/9) = 0.527, t(0.975, 9) = 2.262,
        // half width 2.262 · 0.527/√10 = 0.377: inside 51–55.
        let tight: Vec<f64> = [52.5, 53.5].repeat(5);
        assert!(
            target_verdict(&tight).ends_with("within the target"),
            "{}",
            target_verdict(&tight)
        );
        // Mean 58, same spread: the whole interval above 55.
        let high: Vec<f64> = tight.iter().map(|a| a + 5.0).collect();
        assert!(target_verdict(&high).ends_with("outside the target"));
        // A verification at three seeds (53.63, 55.46, 57.46): mean 55.52, sd 1.92, half width
        // 4.303 · 1.92/√3 = 4.76: the interval 50.8–60.3° straddles 55.
        let three = [53.63, 55.46, 57.46];
        let v = target_verdict(&three);
        assert!(v.ends_with("not resolved by these seeds"), "{v}");
        assert!(v.contains("50.76–60.28°"), "{v}");
        assert!(target_verdict(&[53.0]).contains("no verdict"));
        assert!(target_verdict(&[]).starts_with("0 seed(s) with an angle"));
    }
}
