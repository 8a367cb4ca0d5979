//! The paper's calibration analysis (§3.2.2) re-done on sandfish's own repose angles: PB effects
//! (its Table 6) from the 12 Table 5 runs, the steepest-ascent path (Table 7) judged against
//! 53°, the quadratic fit to the 29 Box–Behnken runs (its eq. 5), the inverse calibration to 53°
//! and the settings a verification run should use. Each step is returned beside the paper's.
//!
//! A run whose column stands (no angle) leaves a hole only where it is needed: the PB effects
//! are contrasts over all 12 runs, so one missing angle leaves them uncomputed (no substitute
//! angle is invented); a climbing run without an angle is shown as such; the fit of eq. (5)
//! needs all 29 Box–Behnken angles, and without them the chain stops. The later steps use
//! only the Box–Behnken runs, so they run whatever the screen gives.

use crate::study::calibration::anova::{ModelAnova, model_anova};
use crate::study::calibration::box_behnken::FactorRange;
use crate::study::calibration::inverse::{
    InverseSearch, InverseSolution, TargetDesirability, inverse_solutions,
};
use crate::study::calibration::paper_chain as chain;
use crate::study::calibration::plackett_burman::{ScreeningAnalysis, analyze_screening};
use crate::study::calibration::response_surface::{QuadraticFit, fit_quadratic};
use crate::study::calibration::steepest_ascent::relative_error_percent;
use crate::study::paper::calibration_tables as tables;
use crate::{Result, SandfishError};

use super::repose::ReposeFactors;
use super::repose_design::RunSummary;

/// The analysis of one set of 46 angles.
#[derive(Debug, Clone)]
pub struct Recalibration {
    /// Table 6 from sandfish's Table 5 angles, or why it could not be computed (the runs
    /// without an angle).
    pub screening: std::result::Result<ScreeningAnalysis, String>,
    /// Table 6 from the paper's Table 5 angles (the same code, for the comparison).
    pub paper_screening: ScreeningAnalysis,
    /// (run, sandfish angle and relative error to 53° in %) on Table 7's path; None where the
    /// run has no angle.
    pub climbing: Vec<(u32, Option<(f64, f64)>)>,
    /// Run of Table 7 closest to 53° for sandfish among those with an angle (the paper: run 4).
    pub closest_climbing_run: Option<u32>,
    /// Eq. (5) refitted to sandfish's Table 8 angles (actual units).
    pub fit: QuadraticFit,
    /// Its ANOVA (the statistics the paper quotes under eq. (5), and the lack-of-fit test when
    /// the centre-point replicates are independent packings: `calibrate --replicate-packings
    /// distinct`), or why it could not be computed (e.g. every angle equal).
    pub anova: std::result::Result<ModelAnova, String>,
    /// Whether two replicates of a Box–Behnken point share a packing seed. Their angles are
    /// then not independent repeats, so they give no pure error: the lack-of-fit test is
    /// dropped from `anova` (a shared seed averaged with other seeds would fake one).
    pub replicates_share_packings: bool,
    /// Settings of D, E, F, G predicted to give 53°, best first.
    pub solutions: Vec<InverseSolution>,
}

fn summary_of<'a>(summaries: &'a [RunSummary], id: &str) -> Option<&'a RunSummary> {
    summaries.iter().find(|s| s.run.id == id)
}

/// sandfish's angle of run `id`, None if the run is missing or has no finite angle.
fn angle_of(summaries: &[RunSummary], id: &str) -> Option<f64> {
    summary_of(summaries, id)
        .map(|s| s.mean_deg)
        .filter(|a| a.is_finite())
}

/// The angles of `ids`, or the ids without one.
fn angles_of(summaries: &[RunSummary], ids: &[String]) -> std::result::Result<Vec<f64>, String> {
    let angles: Vec<Option<f64>> = ids.iter().map(|id| angle_of(summaries, id)).collect();
    let missing: Vec<&str> = ids
        .iter()
        .zip(&angles)
        .filter(|(_, a)| a.is_none())
        .map(|(id, _)| id.as_str())
        .collect();
    if missing.is_empty() {
        Ok(angles.into_iter().flatten().collect())
    } else {
        Err(missing.join(", "))
    }
}

/// Runs the chain on `summaries` (the runs of [`super::repose_design::paper_design`]; every
/// Box–Behnken run must have an angle, see the module comment for the others).
pub fn recalibrate(summaries: &[RunSummary]) -> Result<Recalibration> {
    let (coded, paper_y) = chain::table5_coded()?;
    let pb_ids: Vec<String> = (1..=coded.len()).map(|r| format!("pb{r:02}")).collect();
    let dummy: Vec<bool> = chain::PB_COLUMNS.iter().map(|&c| c == "L").collect();
    let screening = match angles_of(summaries, &pb_ids) {
        Ok(pb_y) => {
            analyze_screening(&chain::PB_COLUMNS, &coded, &pb_y, &dummy).map_err(|e| e.to_string())
        }
        Err(missing) => Err(format!(
            "no angle at {missing}, a standing column or a missing run; each effect is a \
             contrast over all 12 runs, and no substitute angle is put in their place"
        )),
    };
    let paper_screening = analyze_screening(&chain::PB_COLUMNS, &coded, &paper_y, &dummy)?;

    let mut climbing = Vec::new();
    for r in tables::table7_steepest_ascent()? {
        let angle = angle_of(summaries, &format!("sa{}", r.run));
        let judged = match angle {
            Some(a) => Some((a, relative_error_percent(a, chain::TARGET_REPOSE_DEG)?)),
            None => None,
        };
        climbing.push((r.run, judged));
    }
    let closest_climbing_run = climbing
        .iter()
        .filter_map(|(run, judged)| judged.map(|(_, rel)| (*run, rel)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(run, _)| run);

    let (x, _) = chain::table8_actual()?;
    let bbd_ids: Vec<String> = (1..=x.len()).map(|r| format!("bbd{r:02}")).collect();
    let bbd_y = angles_of(summaries, &bbd_ids).map_err(|missing| {
        SandfishError::invalid(
            "recalibration.runs",
            &missing,
            "a finite sandfish angle for every Box–Behnken run of Table 8 (the fit of eq. 5 \
             needs all 29)",
        )
    })?;
    let fit = fit_quadratic(&chain::RSM_FACTORS, &x, &bbd_y)?;
    let bbd_seeds: Vec<&[u64]> = (1..=x.len())
        .map(|r| summary_of(summaries, &format!("bbd{r:02}")).map_or(&[][..], |s| &s.seeds[..]))
        .collect();
    let replicates_share_packings = (0..x.len()).any(|i| {
        (0..i).any(|j| x[i] == x[j] && bbd_seeds[i].iter().any(|s| bbd_seeds[j].contains(s)))
    });
    let anova = model_anova(&x, &bbd_y, &fit.least_squares)
        .map(|mut a| {
            if replicates_share_packings {
                a.lack_of_fit = None;
            }
            a
        })
        .map_err(|e| e.to_string());
    let ranges: Vec<FactorRange> = chain::bbd_ranges()?;
    let target = chain::TARGET_REPOSE_DEG;
    let desirability = TargetDesirability::new(target - 10.0, target, target + 10.0)?;
    let solutions = inverse_solutions(
        &fit.surface,
        &ranges,
        &desirability,
        &InverseSearch::default(),
    )?;
    Ok(Recalibration {
        screening,
        paper_screening,
        climbing,
        closest_climbing_run,
        fit,
        anova,
        replicates_share_packings,
        solutions,
    })
}

impl Recalibration {
    /// The factors of the verification run: the best 53° solution for D, E, F, G, the other
    /// factors at Table 4's centre ("other factors at the medium level", §3.2.2). None if the
    /// fitted surface reaches 53° nowhere in the Box–Behnken cube.
    pub fn verification_factors(&self) -> Option<ReposeFactors> {
        let best = self.solutions.first()?;
        (best.desirability > 0.99).then(|| {
            ReposeFactors::with_defg(
                best.actual[0],
                best.actual[1],
                best.actual[2],
                best.actual[3],
            )
        })
    }

    /// The fit statistics of sandfish's refit beside the same ANOVA of the paper's Table 8
    /// angles and the values printed under eq. (5).
    fn anova_markdown(&self) -> Result<String> {
        let s = match &self.anova {
            Ok(a) => a,
            Err(e) => return Ok(format!("\n**ANOVA of the refit**: not computed ({e}).\n")),
        };
        let paper = chain::refit_anova()?;
        let printed = |name: &str| chain::paper_statistic(name).map(|v| format!("{v}"));
        let no_pure_error = if self.replicates_share_packings {
            "– (the centre-point replicates share packing seeds, so they are not independent \
             repeats: `--replicate-packings distinct`)"
        } else {
            "– (no pure error: the centre-point replicates are identical)"
        };
        let lack_of_fit = |a: &ModelAnova| {
            a.lack_of_fit
                .as_ref()
                .map_or(no_pure_error.to_string(), |l| {
                    format!(
                        "F({}, {}) = {:.2}, p = {:.3}",
                        l.df_lack_of_fit, l.df_pure_error, l.f_value, l.p_value
                    )
                })
        };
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
        md.push_str(&crate::engine::io::markdown_table(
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
                    crate::engine::io::markdown_table(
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
            crate::engine::io::markdown_table(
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
        md.push_str(&crate::engine::io::markdown_table(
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
        md.push_str(&crate::engine::io::markdown_table(
            &["term", "sandfish", "paper eq. (5)"],
            &rows,
        ));
        md.push_str(&self.anova_markdown()?);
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
        md.push_str(&crate::engine::io::markdown_table(
            &["D / E / F / G", "predicted (°)", "desirability"],
            &rows,
        ));
        Ok(md)
    }
}
