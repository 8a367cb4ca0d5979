//! The text of a calibration: the agreement, the comparison table, the Table 9 set, the paper's
//! analysis on sandfish's angles and the verification.

use super::calibrate::CalibrateOutcome;
use super::results_table::results_markdown;
use super::summary::RunSummary;
use super::verdict::{column_tops, table9_sentence, target_verdict};
use crate::study::calibration::paper_chain::TARGET_REPOSE_DEG;
use crate::study::experiments::repose::ReposePreset;

impl CalibrateOutcome {
    /// Markdown: agreement, the table, the Table 9 set, the re-done analysis, the verification.
    pub fn markdown(&self, preset: &ReposePreset) -> String {
        let mut md = self.agreement_markdown(preset);
        if let Some(t) = &self.table9 {
            md.push_str(&table9_sentence(t));
        }
        md.push_str(&results_markdown(&self.summaries));
        md.push('\n');
        match &self.recalibration {
            Ok(rc) => match rc.markdown() {
                Ok(text) => md.push_str(&text),
                Err(e) => md.push_str(&format!("Analysis table failed: {e}\n")),
            },
            Err(e) => md.push_str(&format!(
                "The paper's analysis could not be re-done on sandfish's angles: {e}\n"
            )),
        }
        md.push_str(&self.verification_markdown());
        md
    }

    /// The agreement sentences: RMS difference, bias and correlation; Spearman's ρ.
    fn agreement_markdown(&self, preset: &ReposePreset) -> String {
        let mut md = String::new();
        if let Some(a) = &self.agreement {
            md.push_str(&format!(
                "Over the paper's {} runs ({} scale): RMS difference **{:.2}°**, mean bias {:+.2}°, \
                 correlation r = **{:.3}**; pooled seed-to-seed sd {}. Targets (reference scale): RMS ≤ 4°, r ≥ 0.9.\n\n",
                a.n,
                preset.name,
                a.rms_difference_deg,
                a.mean_bias_deg,
                a.correlation,
                a.pooled_seed_sd_deg
                    .map_or("– (one seed)".to_string(), |s| format!("{s:.2}°"))
            ));
        }
        if let Some(r) = &self.rank_agreement {
            if r.columns == 0 {
                md.push_str(&format!(
                    "Every run formed a pile: Spearman ρ = **{:.3}** over {} runs.\n\n",
                    r.spearman, r.n
                ));
            } else {
                md.push_str(&format!(
                    "In order, with the {} standing column(s) ranked above every pile: Spearman ρ = **{:.3}** \
                     over {} runs; the paper's mean angle of the runs that stood {:.2}°, of the runs that \
                     formed piles {:.2}°.\n\n",
                    r.columns,
                    r.spearman,
                    r.n,
                    r.paper_mean_of_columns_deg,
                    r.paper_mean_of_piles_deg
                ));
            }
        }
        md
    }

    /// The verification line: its angle and verdict, the standing column, or why it did not run.
    fn verification_markdown(&self) -> String {
        match &self.verification {
            Some(v) => verification_sentence(v),
            None if self.recalibration.is_err() => {
                "\nNo verification run: the analysis above did not run, so there is no 53° solution.\n"
                    .into()
            }
            None => "\nNo verification run (no 53° solution inside the Box–Behnken cube, or not requested).\n".into(),
        }
    }
}

/// The verification run's line: its mean angle over seeds, its difference to 53° and the
/// verdict, or the column tops where no seed gave an angle.
fn verification_sentence(v: &RunSummary) -> String {
    if v.angles_deg.is_empty() {
        return format!(
            "\nVerification run at the best 53° solution (other factors at the centre levels; run `{}`): no angle at any seed (the column stands; tops {}).\n",
            v.run.id,
            column_tops(&v.pile_heights_m)
        );
    }
    format!(
        "\nVerification run at the best 53° solution (other factors at the centre levels; run `{}`): {:.2}° (seeds: {}{}), {:+.2}° from 53° ({}).\n",
        v.run.id,
        v.mean_deg,
        v.angles_deg
            .iter()
            .map(|a| format!("{a:.2}°"))
            .collect::<Vec<_>>()
            .join(", "),
        if v.failed_seeds > 0 {
            format!("; {} seed(s) without angle", v.failed_seeds)
        } else {
            String::new()
        },
        v.mean_deg - TARGET_REPOSE_DEG,
        target_verdict(&v.angles_deg)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::repose_design::summary::one_seed_summary as summary;

    #[test]
    fn verification_line_names_a_standing_column_and_gives_the_verdict_for_a_pile() {
        let outcome = |v: RunSummary| CalibrateOutcome {
            summaries: vec![],
            agreement: None,
            rank_agreement: None,
            table9: None,
            recalibration: Err("not run".into()),
            verification: Some(v),
            records: vec![],
        };
        let md = outcome(summary(53.0, f64::NAN)).markdown(&ReposePreset::quick());
        assert!(
            md.contains("no angle at any seed (the column stands; tops 20.0 mm)"),
            "{md}"
        );
        assert!(!md.contains("NaN"), "{md}");
        let mut pile = summary(53.0, 55.0);
        pile.angles_deg = vec![54.0, 55.0, 56.0];
        let md = outcome(pile).markdown(&ReposePreset::quick());
        assert!(
            md.contains("55.00° (seeds: 54.00°, 55.00°, 56.00°), +2.00° from 53°"),
            "{md}"
        );
        assert!(md.contains("not resolved by these seeds"), "{md}");
    }
}
