//! The comparison with the paper's angles as a CSV table, a markdown table and a parity plot.

use super::summary::RunSummary;
use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};

const FACTOR_HEADER: [&str; 10] = [
    "A_poisson",
    "B_density_kg_m3",
    "C_shear_modulus_mpa",
    "D_restitution_pp",
    "E_static_friction_pp",
    "F_rolling_friction_pp",
    "G_restitution_pw",
    "H_static_friction_pw",
    "J_rolling_friction_pw",
    "K_surface_energy_j_m2",
];

/// The comparison table as CSV: run, parameters, paper's angle, sandfish's angle (mean over
/// seeds, per-seed angles, seed sd), difference.
pub fn results_csv(summaries: &[RunSummary]) -> String {
    let mut s = format!(
        "id,table,run,{},paper_angle_deg,sandfish_angle_deg,seed_angles_deg,seed_sd_deg,difference_deg,at_rest,failed_seeds,seed_pile_heights_m\n",
        FACTOR_HEADER.join(",")
    );
    for r in summaries {
        let cols: Vec<String> = r
            .run
            .factors
            .paper_columns()
            .iter()
            .map(|v| format!("{v}"))
            .collect();
        let paper = r.run.paper_angle_deg;
        s.push_str(&format!(
            "{},{},{},{},{},{:.3},{},{},{},{},{},{}\n",
            r.run.id,
            r.run.table,
            r.run.run,
            cols.join(","),
            paper.map_or(String::new(), |p| p.to_string()),
            r.mean_deg,
            r.angles_deg
                .iter()
                .map(|a| format!("{a:.3}"))
                .collect::<Vec<_>>()
                .join(";"),
            r.seed_sd_deg.map_or(String::new(), |v| format!("{v:.3}")),
            paper.map_or(String::new(), |p| format!("{:.3}", r.mean_deg - p)),
            r.at_rest,
            r.failed_seeds,
            r.pile_heights_m
                .iter()
                .map(|h| format!("{h:.5}"))
                .collect::<Vec<_>>()
                .join(";")
        ));
    }
    s
}

/// The comparison table as markdown (factors abbreviated to the letters).
pub fn results_markdown(summaries: &[RunSummary]) -> String {
    let rows: Vec<Vec<String>> = summaries
        .iter()
        .map(|r| {
            let c = r.run.factors.paper_columns();
            let paper = r.run.paper_angle_deg;
            vec![
                r.run.id.clone(),
                c.iter()
                    .map(|v| format!("{v}"))
                    .collect::<Vec<_>>()
                    .join(" / "),
                paper.map_or("–".into(), |p| format!("{p:.2}")),
                format!("{:.2}", r.mean_deg),
                r.seed_sd_deg.map_or("–".into(), |v| format!("{v:.2}")),
                paper.map_or("–".into(), |p| format!("{:+.2}", r.mean_deg - p)),
                if r.failed_seeds > 0 {
                    format!("{} seed(s) without angle", r.failed_seeds)
                } else if r.at_rest {
                    "yes".into()
                } else {
                    "no".into()
                },
                r.pile_heights_m
                    .iter()
                    .map(|h| format!("{:.1}", h * 1e3))
                    .collect::<Vec<_>>()
                    .join(" / "),
            ]
        })
        .collect();
    crate::engine::io::markdown_table(
        &[
            "run",
            "A / B / C (MPa) / D / E / F / G / H / J / K",
            "paper (°)",
            "sandfish (°)",
            "seed sd (°)",
            "difference (°)",
            "at rest",
            "pile top (mm), per seed",
        ],
        &rows,
    )
}

/// Parity plot: sandfish's angle against the paper's, one marker series per table, and y = x.
pub fn parity_plot(summaries: &[RunSummary], scale: &str) -> LinePlot {
    let mut plot = LinePlot::new(
        format!("Repose angle: sandfish ({scale} scale) vs the paper's EDEM runs"),
        "paper's angle (°)",
        "sandfish angle (°)",
    );
    let (lo, hi) = summaries
        .iter()
        .flat_map(|s| [Some(s.mean_deg), s.run.paper_angle_deg])
        .flatten()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() {
        plot = plot.with_series(
            Series::new("y = x", vec![(lo, lo), (hi, hi)], SeriesStyle::DashedLine)
                .with_color("#7f7f7f"),
        );
    }
    for (table, label, color) in [
        ("5", "Table 5 (Plackett–Burman)", "#1f77b4"),
        ("7", "Table 7 (steepest ascent)", "#2ca02c"),
        ("8", "Table 8 (Box–Behnken)", "#d62728"),
        ("9", "Table 9 (calibrated)", "#000000"),
    ] {
        let points: Vec<(f64, f64)> = summaries
            .iter()
            .filter(|s| s.run.table == table)
            .filter(|s| s.mean_deg.is_finite())
            .filter_map(|s| s.run.paper_angle_deg.map(|p| (p, s.mean_deg)))
            .collect();
        if !points.is_empty() {
            plot = plot
                .with_series(Series::new(label, points, SeriesStyle::Markers).with_color(color));
        }
    }
    plot
}
