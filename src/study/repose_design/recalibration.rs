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

use super::summary::RunSummary;
use crate::study::experiments::repose::ReposeFactors;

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

/// Runs the chain on `summaries` (the runs of [`super::run_list::paper_design`]; every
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
}
