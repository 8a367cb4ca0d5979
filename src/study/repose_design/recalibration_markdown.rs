//! The text of the paper's analysis re-done on sandfish's angles: Table 6 side by side, the
//! Table 7 climb, eq. (5) refitted and its ANOVA, the 53° solutions.

use super::recalibration::Recalibration;
use crate::Result;
use crate::engine::io::markdown_table;
use crate::study::calibration::anova::ModelAnova;
use crate::study::calibration::paper_chain as chain;
use crate::study::paper::calibration_tables as tables;

impl Recalibration {
    /// The fit statistics of sandfish's refit beside the same ANOVA of the paper's Table 8
    /// angles and the values printed under eq. (5).
    fn anova_markdown(&self) -> Result<String> {
        let s = match &self.anova {
            Ok(a) => a,
            Err(e) => return Ok(format!("\n**ANOVA of the refit**: not computed ({e}).\n")),
        };
        let paper = chain::refit_anova()?;
        let printed = |name: &str| chain::paper_statistic(name).map(|v| format!("{v}"));
        let lack_of_fit = |a: &ModelAnova| self.lack_of_fit_cell(a);
        let row = |name: &str, s: f64, p: f64, printed: String| {
            vec![
                name.to_string(),
                format!("{s:.4}"),
                format!("{p:.4}"),
                printed,
            ]
        };
        let p = &paper;
        let rows = vec![
            row("R²", s.r_squared, p.r_squared, printed("r_squared")?),
            row(
                "adjusted R²",
                s.adj_r_squared,
                p.adj_r_squared,
                printed("adj_r_squared")?,
            ),
            row(
                "predicted R²",
                s.pred_r_squared,
                p.pred_r_squared,
                "–".into(),
            ),
            row(
                "C.V. (%)",
                s.cv_percent,
                p.cv_percent,
                printed("cv_percent")?,
            ),
            row(
                "adequate precision",
                s.adeq_precision,
                p.adeq_precision,
                printed("adeq_precision")?,
            ),
            row("model F", s.f_value, p.f_value, printed("model_f_value")?),
            row("model p", s.p_value, p.p_value, printed("model_p_value")?),
            vec![
                "lack of fit".into(),
                lack_of_fit(s),
                lack_of_fit(p),
                "–".into(),
            ],
        ];
        let mut md = String::from(
            "\n**ANOVA of the refit** (calibration::anova; Design-Expert's definitions) beside the same \
             analysis of the paper's Table 8 angles and the values printed under eq. (5):\n\n",
        );
        md.push_str(&markdown_table(
            &[
                "statistic",
                "sandfish",
                "paper's angles, refitted",
                "paper, printed",
            ],
            &rows,
        ));
        Ok(md)
    }

    /// The lack-of-fit cell of an ANOVA: its F test, or why there is no pure error.
    fn lack_of_fit_cell(&self, a: &ModelAnova) -> String {
        let no_pure_error = if self.replicates_share_packings {
            "– (the centre-point replicates share packing seeds, so they are not independent \
         repeats: `--replicate-packings distinct`)"
        } else {
            "– (no pure error: the centre-point replicates are identical)"
        };
        a.lack_of_fit
            .as_ref()
            .map_or(no_pure_error.to_string(), |l| {
                format!(
                    "F({}, {}) = {:.2}, p = {:.3}",
                    l.df_lack_of_fit, l.df_pure_error, l.f_value, l.p_value
                )
            })
    }

    /// Table 6 side by side, or the paper's effects alone and why sandfish's are missing.
    fn screening_markdown(&self) -> String {
        let s = match &self.screening {
            Ok(s) => s,
            Err(why) => {
                let rows: Vec<Vec<String>> = self
                    .paper_screening
                    .effects
                    .iter()
                    .map(|p| {
                        vec![
                            p.name.clone(),
                            format!("{:+.2}", p.effect),
                            format!("{:.1}", p.contribution_percent),
                            p.rank.map_or("dummy".into(), |r| r.to_string()),
                        ]
                    })
                    .collect();
                return format!(
                    "**Plackett–Burman effects (Table 6)**: sandfish's are not computed: {why}. The paper's:\n\n{}",
                    markdown_table(
                        &[
                            "factor",
                            "effect paper (°)",
                            "contribution paper (%)",
                            "rank paper"
                        ],
                        &rows,
                    )
                );
            }
        };
        let rows: Vec<Vec<String>> = s
            .effects
            .iter()
            .zip(&self.paper_screening.effects)
            .map(|(s, p)| {
                vec![
                    s.name.clone(),
                    format!("{:+.2}", s.effect),
                    format!("{:+.2}", p.effect),
                    format!("{:.1}", s.contribution_percent),
                    format!("{:.1}", p.contribution_percent),
                    s.rank.map_or("dummy".into(), |r| r.to_string()),
                    p.rank.map_or("dummy".into(), |r| r.to_string()),
                    if s.is_dummy || s.effect.signum() == p.effect.signum() {
                        "".into()
                    } else {
                        "sign differs".into()
                    },
                ]
            })
            .collect();
        format!(
            "**Plackett–Burman effects (Table 6)** from sandfish's 12 angles and from the paper's:\n\n{}",
            markdown_table(
                &[
                    "factor",
                    "effect sandfish (°)",
                    "effect paper (°)",
                    "contribution sandfish (%)",
                    "contribution paper (%)",
                    "rank sandfish",
                    "rank paper",
                    "",
                ],
                &rows,
            )
        )
    }

    /// Markdown: Table 6 side by side, Table 7 climbing, eq. (5) coefficients side by side,
    /// their ANOVA, the 53° solutions.
    pub fn markdown(&self) -> Result<String> {
        let mut md = String::new();
        md.push_str(&self.screening_markdown());
        md.push_str(&self.climbing_markdown()?);
        md.push_str(&self.eq5_markdown()?);
        md.push_str(&self.anova_markdown()?);
        md.push_str(&self.solutions_markdown());
        Ok(md)
    }

    /// Table 7: sandfish's angles on the paper's path and the run closest to 53°.
    fn climbing_markdown(&self) -> Result<String> {
        let mut md = String::new();
        md.push_str("\n**Steepest ascent (Table 7)**, sandfish's angles on the paper's path:\n\n");
        let paper7 = tables::table7_steepest_ascent()?;
        let rows: Vec<Vec<String>> = self
            .climbing
            .iter()
            .zip(&paper7)
            .map(|((run, judged), p)| {
                let (angle, rel) = judged.map_or(("no angle".into(), "–".into()), |(a, rel)| {
                    (format!("{a:.2}"), format!("{rel:.1}"))
                });
                vec![
                    run.to_string(),
                    angle,
                    rel,
                    format!("{:.2}", p.response_deg),
                    format!("{:.1}", p.relative_error_percent),
                ]
            })
            .collect();
        md.push_str(&markdown_table(
            &[
                "run",
                "sandfish (°)",
                "rel. error to 53° (%)",
                "paper (°)",
                "paper rel. error (%)",
            ],
            &rows,
        ));
        md.push_str(&match self.closest_climbing_run {
            Some(run) => format!("\nClosest to 53°: run {run} (the paper: run 4).\n\n"),
            None => "\nNo climbing run has an angle (the paper: run 4 closest to 53°).\n\n".into(),
        });
        Ok(md)
    }

    /// Eq. (5) refitted to sandfish's Box–Behnken angles beside the printed coefficients.
    fn eq5_markdown(&self) -> Result<String> {
        let mut md = String::new();
        md.push_str("**Eq. (5) refitted to sandfish's 29 Box–Behnken angles** (actual units) beside the paper's printed coefficients:\n\n");
        let paper = chain::paper_eq5()?;
        let labels = self.fit.surface.labels();
        let rows: Vec<Vec<String>> = labels
            .iter()
            .zip(&self.fit.surface.coefficients)
            .map(|(l, c)| {
                let p = paper
                    .labels()
                    .iter()
                    .position(|pl| pl == l)
                    .map(|i| paper.coefficients[i]);
                vec![
                    l.clone(),
                    format!("{c:.2}"),
                    p.map_or("–".into(), |p| format!("{p:.2}")),
                ]
            })
            .collect();
        md.push_str(&markdown_table(
            &["term", "sandfish", "paper eq. (5)"],
            &rows,
        ));
        Ok(md)
    }

    /// The 53° solutions on sandfish's surface.
    fn solutions_markdown(&self) -> String {
        let mut md = String::new();
        md.push_str("\n**Inverse calibration to 53°** on sandfish's surface (D, E, F, G; Table 9: 0.187, 0.54, 0.462, 0.355):\n\n");
        let rows: Vec<Vec<String>> = self
            .solutions
            .iter()
            .map(|s| {
                vec![
                    s.actual
                        .iter()
                        .map(|v| format!("{v:.3}"))
                        .collect::<Vec<_>>()
                        .join(" / "),
                    format!("{:.2}", s.predicted),
                    format!("{:.3}", s.desirability),
                ]
            })
            .collect();
        md.push_str(&markdown_table(
            &["D / E / F / G", "predicted (°)", "desirability"],
            &rows,
        ));
        md
    }
}
