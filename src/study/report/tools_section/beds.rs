//! The tools section's set-up: the preset, the soil model, the settled beds and the runs the
//! overlap guard stopped.

use std::fmt::Write as _;

use super::cells::mm_range;
use crate::engine::io::markdown_table;
use crate::study::experiments::study::ToolStudy;

/// The preset line, the soil model's record, the table of settled beds and whether they reload
/// bit-identically; the bed files.
pub(super) fn preset_and_beds(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    study: &ToolStudy,
) {
    let p = &study.preset;
    let _ = writeln!(
        md,
        "Preset `{}`: tools at {} × paper size, wedge tip {} mm below the surface, speed {} m/s, \
         run {} s, stable window {}–{} s ({} blocks), seeds {:?}; bin {} × {} mm, bed surface \
         at z = {}; soil G = {} MPa; time step {:.3e} s. Set-up and choices: \
         docs/tools-in-soil.md.\n",
        p.name,
        p.tool_scale,
        p.tool_depth_m * 1e3,
        p.speed_m_s,
        p.duration_s,
        p.window_s.0,
        p.window_s.1,
        p.blocks,
        p.seeds,
        p.bin.length_m * 1e3,
        p.bin.width_m * 1e3,
        mm_range(study.beds.iter().map(|b| b.1.surface_z_m)),
        p.bin.soil_shear_modulus_pa / 1e6,
        study.model.time_step_s,
    );
    md.push_str(&study.model.record.to_markdown());
    md.push('\n');
    let bed_rows: Vec<Vec<String>> = study
        .beds
        .iter()
        .map(|(seed, b)| {
            vec![
                seed.to_string(),
                b.positions.len().to_string(),
                format!("{:.3}", b.settle_time_s),
                format!("{:.2e}", b.ke_per_mass_j_kg),
                format!("{:.1}", b.surface_z_m * 1e3),
            ]
        })
        .collect();
    md.push_str(&markdown_table(
        &[
            "seed",
            "grains",
            "settle time (s)",
            "E_k/M, slowest 98 % (J/kg)",
            "surface (mm)",
        ],
        &bed_rows,
    ));
    let _ = writeln!(
        md,
        "\nSettled when E_k/M of the slowest 98 % of grains (2 % rattlers excluded) < {:.0e} J/kg (after ≥ {} s, at most {} s). Saved and reloaded \
         bit-identically: **{}** (bed files `bed_*.txt`, f64 bit patterns).\n",
        p.bin.settled_ke_per_mass_j_kg,
        p.bin.min_settle_s,
        p.bin.max_settle_s,
        if study.beds_reload_identical {
            "yes"
        } else {
            "NO"
        }
    );
    files.extend(study.bed_files.iter().cloned());
}

/// The wedge runs stopped by the overlap guard, or that every one completed.
pub(super) fn failed_runs(md: &mut String, study: &ToolStudy) {
    let failures: Vec<String> = study
        .sweep
        .iter()
        .chain(&study.serrated)
        .flat_map(|s| {
            s.failed
                .iter()
                .map(move |(seed, e)| format!("* tool {}, seed {seed}: {e}", s.label))
        })
        .collect();
    if failures.is_empty() {
        md.push_str("Every wedge run completed.\n\n");
    } else {
        let _ = writeln!(
            md,
            "Runs stopped by the overlap guard (left out; ratios pair runs of the same seed):\n\n{}\n",
            failures.join("\n")
        );
    }
}
