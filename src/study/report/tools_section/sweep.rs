//! The Figure 10 wedge-angle sweep: the table beside the paper's resistances, the steady-state
//! check of the window, the minimum's verdict and the plot with the analytic model.

use std::fmt::Write as _;

use super::cells::{csv, drift_cell, force_series_csv, mean_relative_drift, pm};
use crate::Result;
use crate::engine::io::markdown_table;
use crate::study::experiments::study::{ToolStudy, ToolSummary};
use crate::study::experiments::wedge::WedgeRun;
use crate::study::paper::tool_tables::{WedgeResistanceRow, fig10_wedge_resistance};
use crate::study::plot::svg::{Band, LinePlot, Series, SeriesStyle};
use crate::study::theory::wedge_balance::resistance_curve;

/// The paper's Figure 10 resistances and its resistance at 40° (N; NaN if it has none).
fn paper_fig10() -> Result<(Vec<WedgeResistanceRow>, f64)> {
    let paper10 = fig10_wedge_resistance()?;
    let paper40 = paper10
        .iter()
        .find(|r| r.wedge_angle_deg == 40.0)
        .map_or(f64::NAN, |r| r.resistance_n);
    Ok((paper10, paper40))
}

/// The sweep table: sandfish's resistance and R/R(40°) with their 95 % intervals beside the
/// paper's, and `wedge_sweep.csv`.
pub(super) fn sweep_table(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) -> Result<()> {
    let (paper10, paper40) = paper_fig10()?;
    let mut rows = Vec::new();
    let mut csv_rows = Vec::new();
    for s in &study.sweep {
        let alpha: f64 = s.label.parse().unwrap_or(f64::NAN);
        let paper = paper10
            .iter()
            .find(|r| r.wedge_angle_deg == alpha)
            .map(|r| r.resistance_n);
        let pn = paper.map(|r| r / paper40);
        rows.push(vec![
            format!("{alpha:.0}"),
            pm(s.resistance.mean, s.resistance.half_width, 3),
            pm(s.normalised.mean, s.normalised.half_width, 3),
            format!("{:.3}", s.normalised.sd),
            paper.map_or("–".into(), |v| format!("{v:.2}")),
            pn.map_or("–".into(), |v| format!("{v:.4}")),
            pn.map_or("–".into(), |v| format!("{:+.3}", s.normalised.mean - v)),
            drift_cell(s),
        ]);
        csv_rows.push(vec![
            format!("{alpha}"),
            format!("{}", s.resistance.mean),
            format!("{}", s.resistance.half_width),
            format!("{}", s.normalised.mean),
            format!("{}", s.normalised.half_width),
            format!("{}", s.normalised.sd),
            paper.map_or(String::new(), |v| v.to_string()),
            mean_relative_drift(s).to_string(),
            s.runs.iter().filter(|r| r.drift.steady).count().to_string(),
            s.runs.len().to_string(),
        ]);
    }
    md.push_str("### Wedge-angle sweep (Figure 10)\n\n");
    md.push_str(&markdown_table(
        &[
            "α (°)",
            "sandfish R (N), 95 %",
            "R/R(40°), 95 %",
            "seed sd of R/R(40°)",
            "paper R (N)",
            "paper R/R(40°)",
            "difference",
            "window drift ΔR/R (steady seeds)",
        ],
        &rows,
    ));
    files.push((
        "wedge_sweep.csv".into(),
        csv(
            "alpha_deg,resistance_n,resistance_ci95_n,normalised,normalised_ci95,normalised_seed_sd,paper_resistance_n,window_drift_relative_mean,steady_runs,runs",
            &csv_rows,
        ),
    ));
    Ok(())
}

/// How many wedge runs show no drift across the window, and the force series of the 40° wedge.
pub(super) fn steady_state(md: &mut String, files: &mut Vec<(String, String)>, study: &ToolStudy) {
    let p = &study.preset;
    let all_runs: Vec<&WedgeRun> = study
        .sweep
        .iter()
        .chain(&study.serrated)
        .flat_map(|s| &s.runs)
        .collect();
    let steady = all_runs.iter().filter(|r| r.drift.steady).count();
    let _ = writeln!(
        md,
        "\nSteady state: in {steady} of {} wedge runs the resistance shows no drift across the \
         window (slope of the line through the {} block means, |t| < t_0.975; docs/tools-in-soil.md \
         §4); the fitted change across the window is {:+.0} % of the window mean on average. {}\n",
        all_runs.len(),
        p.blocks,
        100.0
            * all_runs
                .iter()
                .map(|r| r.drift.relative_change)
                .sum::<f64>()
            / all_runs.len().max(1) as f64,
        if 2 * steady >= all_runs.len() {
            "The window mean is a steady-state resistance for most runs."
        } else {
            "The window mean is a mean over a rising (or falling) force, not a steady-state \
             resistance; compare tools only as paired means over the same window."
        }
    );
    if let Some(s40) = study.sweep.iter().find(|s| s.label == "40") {
        files.push((
            "wedge_40_force_series.csv".into(),
            force_series_csv(s40, p.speed_m_s),
        ));
        md.push_str(
            "Force series of the 40° wedge, every step and seed: `wedge_40_force_series.csv` \
             (time, travel, −F_x per seed).\n",
        );
    }
}

/// Where sandfish's mean is lowest against the paper's 30–50°, and whether the paper's 50° vs
/// 40° difference is above the seed-to-seed noise.
pub(super) fn sweep_minimum(md: &mut String, study: &ToolStudy) {
    let argmin = study
        .sweep
        .iter()
        .min_by(|a, b| a.normalised.mean.total_cmp(&b.normalised.mean))
        .map(|s| s.label.clone())
        .unwrap_or_default();
    let min_alpha: f64 = argmin.parse().unwrap_or(f64::NAN);
    let noise50 = study
        .sweep
        .iter()
        .find(|s| s.label == "50")
        .map(|s| s.normalised.sd);
    let _ = writeln!(
        md,
        "\nMinimum of sandfish's mean at α = {argmin}°: {} the paper's 30–50°. Paper 50° vs 40°: \
         {:+.2} %; sandfish's seed-to-seed sd of R(50°)/R(40°): {}. Verdict: {}.\n",
        if (30.0..=50.0).contains(&min_alpha) {
            "inside"
        } else {
            "outside"
        },
        100.0 * (86.51 / 86.07 - 1.0),
        noise50.map_or("–".into(), |v| format!("{:.2} %", 100.0 * v)),
        match noise50 {
            Some(sd) if 100.0 * sd > 0.51 =>
                "the paper's 0.5 % difference is smaller than the seed-to-seed noise, so it cannot be resolved from a single packing",
            Some(_) => "the seed noise is below the paper's 0.5 % difference",
            None => "50° not run",
        }
    );
}

/// (α, `value` of the tool) for every angle of the sweep.
fn sweep_points(study: &ToolStudy, value: impl Fn(&ToolSummary) -> f64) -> Vec<(f64, f64)> {
    study
        .sweep
        .iter()
        .map(|s| (s.label.parse().unwrap_or(f64::NAN), value(s)))
        .collect()
}

/// The analytic model of eqs 6–10 (face angle α/2, φ = atan 0.7, τ s = G): W/h normalised to
/// 40° for α = 20..90°.
fn model_points() -> Result<Vec<(f64, f64)>> {
    let angles: Vec<f64> = (20..=90).map(f64::from).collect();
    let halves: Vec<f64> = angles.iter().map(|a| 0.5 * a).collect();
    let curve = resistance_curve(&halves, 0.7f64.atan().to_degrees(), 1.0, 1.0, 1.0)?;
    let model40 = curve
        .iter()
        .find(|c| c.wedge_angle_deg == 20.0)
        .and_then(|c| c.balance.map(|b| b.lifting_work_per_height_n))
        .unwrap_or(f64::NAN);
    let model_pts: Vec<(f64, f64)> = curve
        .iter()
        .filter_map(|c| {
            c.balance.map(|b| {
                (
                    2.0 * c.wedge_angle_deg,
                    b.lifting_work_per_height_n / model40,
                )
            })
        })
        .collect();
    Ok(model_pts)
}

/// Colour of sandfish's mean and its band in the sweep plot.
const PALETTE_BLUE: &str = "#1f77b4";

/// `wedge_sweep.svg`: sandfish's mean and 95 % band, the paper's Figure 10 and the model.
pub(super) fn sweep_plot(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) -> Result<()> {
    let p = &study.preset;
    let (paper10, paper40) = paper_fig10()?;
    let ours = sweep_points(study, |s| s.normalised.mean);
    let lo = sweep_points(study, |s| s.normalised.mean - s.normalised.half_width);
    let hi = sweep_points(study, |s| s.normalised.mean + s.normalised.half_width);
    let band: Vec<(f64, f64, f64)> = lo.iter().zip(&hi).map(|(l, h)| (l.0, l.1, h.1)).collect();
    let paper_pts: Vec<(f64, f64)> = paper10
        .iter()
        .map(|r| (r.wedge_angle_deg, r.resistance_n / paper40))
        .collect();
    let model_pts = model_points()?;
    let plot = LinePlot::new(
        format!("Wedge resistance normalised to 40° ({} preset)", p.name),
        "included wedge angle α (°)",
        "R / R(40°)",
    )
    .with_band(Band::new("sandfish 95 % interval", band, PALETTE_BLUE))
    .with_series(
        Series::new(
            "sandfish (mean of seeds)",
            ours,
            SeriesStyle::LineAndMarkers,
        )
        .with_color(PALETTE_BLUE),
    )
    .with_series(
        Series::new("paper (Figure 10)", paper_pts, SeriesStyle::LineAndMarkers)
            .with_color("#ff7f0e"),
    )
    .with_series(
        Series::new(
            "eqs 6–10, face α/2, φ = atan 0.7, τs = G",
            model_pts,
            SeriesStyle::Line,
        )
        .with_color("#2ca02c"),
    );
    files.push(("wedge_sweep.svg".into(), plot.to_svg()));
    md.push_str(
        "Plot: `wedge_sweep.svg` (with the analytic model of eqs 6–10, W/h normalised to 40°).\n\n",
    );
    Ok(())
}
