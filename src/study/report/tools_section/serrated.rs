//! The Table 11 serrated wedges: resistances and drag reductions beside the paper's, the best
//! wedge, the 2³ factorial analysis and the upper-face pressure maps.

use std::fmt::Write as _;

use super::cells::{csv, pm};
use crate::Result;
use crate::engine::io::markdown_table;
use crate::study::experiments::study::{ToolStudy, ToolSummary};
use crate::study::experiments::wedge::upper_face_pressure_map;
use crate::study::paper::tool_tables::table11_serrated_wedges;

/// The serrated-wedge subsection (nothing if no serrated wedge ran).
pub(super) fn serrated_section(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) -> Result<()> {
    if study.serrated.is_empty() {
        return Ok(());
    }
    serrated_table(md, files, study)?;
    best_wedge(md, study);
    factorial(md, files, study);
    pressure_maps(md, files, study)
}

/// The smooth 40° wedge, the reference of the drag reductions.
fn smooth_wedge(study: &ToolStudy) -> Option<&ToolSummary> {
    study.sweep.iter().find(|s| s.label == "40")
}

/// The serrated wedge with the largest mean drag reduction (the last of equals).
fn best_serrated(study: &ToolStudy) -> Option<&ToolSummary> {
    study.serrated.iter().max_by(|a, b| {
        a.drag_reduction_percent
            .mean
            .total_cmp(&b.drag_reduction_percent.mean)
    })
}

/// Table 11: the smooth and serrated wedges' resistance and drag reduction beside the paper's,
/// and `serrated_wedges.csv`.
fn serrated_table(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) -> Result<()> {
    let paper11 = table11_serrated_wedges()?;
    let smooth = smooth_wedge(study);
    let mut rows = Vec::new();
    let mut csv_rows = Vec::new();
    let mut line = |s: &ToolSummary, smooth_row: bool| {
        let key = if smooth_row {
            "smooth".to_string()
        } else {
            s.label.clone()
        };
        let paper = paper11.iter().find(|r| r.wedge == key);
        rows.push(vec![
            key.clone(),
            pm(s.resistance.mean, s.resistance.half_width, 3),
            if smooth_row {
                "–".into()
            } else {
                pm(
                    s.drag_reduction_percent.mean,
                    s.drag_reduction_percent.half_width,
                    2,
                )
            },
            paper.map_or("–".into(), |r| format!("{:.2}", r.resistance_n)),
            paper
                .and_then(|r| r.drag_reduction_percent)
                .map_or("–".into(), |v| format!("{v:.2}")),
        ]);
        csv_rows.push(vec![
            key,
            s.resistance.mean.to_string(),
            s.resistance.half_width.to_string(),
            s.drag_reduction_percent.mean.to_string(),
            s.drag_reduction_percent.half_width.to_string(),
        ]);
    };
    if let Some(s) = smooth {
        line(s, true);
    }
    for s in &study.serrated {
        line(s, false);
    }
    md.push_str("### Serrated wedges (Table 11)\n\n");
    md.push_str(&markdown_table(
        &[
            "wedge",
            "sandfish R (N), 95 %",
            "drag reduction (%), paired 95 %",
            "paper R (N)",
            "paper DR (%)",
        ],
        &rows,
    ));
    files.push((
        "serrated_wedges.csv".into(),
        csv("wedge,resistance_n,resistance_ci95_n,drag_reduction_percent,drag_reduction_ci95_percent", &csv_rows),
    ));
    Ok(())
}

/// The best serrated wedge's sentence: its drag reduction and whether its interval excludes 0.
fn best_wedge(md: &mut String, study: &ToolStudy) {
    let best = best_serrated(study);
    if let Some(b) = best {
        let lo = b.drag_reduction_percent.mean - b.drag_reduction_percent.half_width;
        let _ = writeln!(
            md,
            "\nBest serrated wedge: **{}** (paper: e), drag reduction {} % (paper 6.65–10.73 %). \
             Its interval {} zero.\n",
            b.label,
            pm(
                b.drag_reduction_percent.mean,
                b.drag_reduction_percent.half_width,
                2
            ),
            if lo > 0.0 { "excludes" } else { "includes" }
        );
    }
}

/// The 2³ factorial on the resistance, and `serrated_factorial.csv`; or why it is missing.
fn factorial(md: &mut String, files: &mut Vec<(String, String)>, study: &ToolStudy) {
    if let Some(Err(why)) = &study.factorial {
        let _ = writeln!(md, "2³ factorial not computed: {why}.\n");
    }
    if let Some(Ok(effects)) = &study.factorial {
        let rows: Vec<Vec<String>> = effects
            .iter()
            .map(|e| {
                vec![
                    e.name.clone(),
                    format!("{:+.4}", e.effect),
                    format!("{:.4}", e.standard_error),
                    format!("{:.3}", e.p_value),
                    if e.p_value < 0.05 {
                        "yes".into()
                    } else {
                        "no".into()
                    },
                ]
            })
            .collect();
        md.push_str(
            "2³ factorial on the resistance (A distribution: parallel −1 / staggered +1; B density: \
             sparse −1 / dense +1; C tail height: low −1 / high +1; seeds as blocks, error = run × \
             seed interaction):\n\n",
        );
        md.push_str(&markdown_table(
            &["effect", "ΔR (N)", "SE (N)", "p", "significant at 5 %"],
            &rows,
        ));
        md.push('\n');
        files.push((
            "serrated_factorial.csv".into(),
            csv(
                "effect,effect_n,standard_error_n,p_value",
                &effects
                    .iter()
                    .map(|e| {
                        vec![
                            e.name.clone(),
                            e.effect.to_string(),
                            e.standard_error.to_string(),
                            e.p_value.to_string(),
                        ]
                    })
                    .collect::<Vec<_>>(),
            ),
        ));
    }
}

/// The upper-face pressure maps (first seed) of the smooth 40° wedge and the best serrated one.
fn pressure_maps(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) -> Result<()> {
    let (smooth, best) = (smooth_wedge(study), best_serrated(study));
    let mut maps = Vec::new();
    if let Some(run) = smooth.and_then(|s| s.runs.first()) {
        maps.push(("pressure_smooth40.svg".to_string(), run));
    }
    if let Some(run) = best.and_then(|s| s.runs.first()) {
        maps.push((format!("pressure_serrated_{}.svg", run.label), run));
    }
    for (name, run) in maps {
        if run.triangle_pressure_pa.is_some() {
            files.push((
                name.clone(),
                upper_face_pressure_map(run, 10, 10)?.to_svg()?,
            ));
            let _ = writeln!(
                md,
                "Pressure map: `{name}` (upper face, window mean, seed {}).",
                run.seed
            );
        }
    }
    md.push('\n');
    Ok(())
}
