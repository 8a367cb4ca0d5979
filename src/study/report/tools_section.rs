//! Report section "Tools in soil": the Figure 10 wedge sweep, the Table 11 serrated wedges with
//! their 2³ factorial analysis, the pressure maps and the swinging body (Figure 8), each beside
//! the paper's numbers (`docs/tools-in-soil.md`).

use super::Section;
use crate::Result;
use crate::engine::io::markdown_table;
use crate::study::experiments::presets::ToolPreset;
use crate::study::experiments::study::{StudyOptions, ToolStudy, ToolSummary, run_study};
use crate::study::experiments::wedge::{WedgeRun, upper_face_pressure_map};
use crate::study::paper::tool_tables::{fig10_wedge_resistance, table11_serrated_wedges};
use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};
use crate::study::theory::wedge_balance::resistance_curve;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;

/// The full study at `preset` with every angle, all eight serrated wedges, the larger-bin check
/// and the swing at every seed.
pub fn full_options(preset: ToolPreset) -> StudyOptions {
    StudyOptions {
        angles_deg: preset.sweep_angles_deg.clone(),
        serrated: "abcdefgh".chars().collect(),
        larger_bin: true,
        swing_seeds: preset.seeds.clone(),
        vtk: None,
        preset,
    }
}

/// Run `opts` with a progress bar on stderr.
pub fn run_with_progress(opts: &StudyOptions) -> Result<ToolStudy> {
    let bar = ProgressBar::new(1000);
    if let Ok(style) = ProgressStyle::with_template("tools [{elapsed_precise}] {bar:30} {msg}") {
        bar.set_style(style);
    }
    let study = run_study(opts, &mut |stage, fraction| {
        bar.set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
        if bar.message() != stage {
            bar.set_message(stage.to_string());
        }
    });
    bar.finish_and_clear();
    study
}

/// The section at quick scale (the `reproduce` default).
pub fn section() -> Result<Section> {
    let study = run_with_progress(&full_options(ToolPreset::quick()))?;
    render(&study)
}

fn pm(m: f64, h: f64, digits: usize) -> String {
    format!("{m:.digits$} ± {h:.digits$}")
}

fn csv(header: &str, rows: &[Vec<String>]) -> String {
    let mut s = format!("{header}\n");
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

/// The sweep table's drift cell: mean relative change across the window over the seeds, and
/// how many seeds' windows are steady.
fn drift_cell(s: &ToolSummary) -> String {
    format!(
        "{:+.0} % ({}/{})",
        100.0 * mean_relative_drift(s),
        s.runs.iter().filter(|r| r.drift.steady).count(),
        s.runs.len()
    )
}

fn mean_relative_drift(s: &ToolSummary) -> f64 {
    s.runs.iter().map(|r| r.drift.relative_change).sum::<f64>() / s.runs.len().max(1) as f64
}

/// CSV of −F_x every step for each seed's run of one tool: time (s), travel (m), one column per
/// seed (rows up to the shortest run).
fn force_series_csv(s: &ToolSummary, speed_m_s: f64) -> String {
    let header = std::iter::once("time_s,travel_m".to_string())
        .chain(s.runs.iter().map(|r| format!("minus_fx_n_seed{}", r.seed)))
        .collect::<Vec<_>>()
        .join(",");
    let n = s.runs.iter().map(|r| r.series.len()).min().unwrap_or(0);
    let rows: Vec<Vec<String>> = (0..n)
        .map(|i| {
            let t = s.runs[0].series[i].0;
            let mut row = vec![t.to_string(), (speed_m_s * t).to_string()];
            row.extend(s.runs.iter().map(|r| r.series[i].1.to_string()));
            row
        })
        .collect();
    csv(&header, &rows)
}

/// Markdown, CSV and SVG of a finished study.
pub fn render(study: &ToolStudy) -> Result<Section> {
    let p = &study.preset;
    let mut md = String::new();
    let mut files = Vec::new();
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

    // Figure 10.
    let paper10 = fig10_wedge_resistance()?;
    let paper40 = paper10
        .iter()
        .find(|r| r.wedge_angle_deg == 40.0)
        .map_or(f64::NAN, |r| r.resistance_n);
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
    // Plot: sandfish, paper and the analytic model (face angle α/2, φ = atan 0.7, τ s = G).
    let ours: Vec<(f64, f64)> = study
        .sweep
        .iter()
        .map(|s| (s.label.parse().unwrap_or(f64::NAN), s.normalised.mean))
        .collect();
    let lo: Vec<(f64, f64)> = study
        .sweep
        .iter()
        .map(|s| {
            (
                s.label.parse().unwrap_or(f64::NAN),
                s.normalised.mean - s.normalised.half_width,
            )
        })
        .collect();
    let hi: Vec<(f64, f64)> = study
        .sweep
        .iter()
        .map(|s| {
            (
                s.label.parse().unwrap_or(f64::NAN),
                s.normalised.mean + s.normalised.half_width,
            )
        })
        .collect();
    let paper_pts: Vec<(f64, f64)> = paper10
        .iter()
        .map(|r| (r.wedge_angle_deg, r.resistance_n / paper40))
        .collect();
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
    let plot = LinePlot::new(
        format!("Wedge resistance normalised to 40° ({} preset)", p.name),
        "included wedge angle α (°)",
        "R / R(40°)",
    )
    .with_series(Series::new(
        "sandfish (mean of seeds)",
        ours,
        SeriesStyle::LineAndMarkers,
    ))
    .with_series(Series::new(
        "sandfish 95 % low",
        lo,
        SeriesStyle::DashedLine,
    ))
    .with_series(Series::new(
        "sandfish 95 % high",
        hi,
        SeriesStyle::DashedLine,
    ))
    .with_series(Series::new(
        "paper (Figure 10)",
        paper_pts,
        SeriesStyle::LineAndMarkers,
    ))
    .with_series(Series::new(
        "eqs 6–10, face α/2, φ = atan 0.7, τs = G",
        model_pts,
        SeriesStyle::Line,
    ));
    files.push(("wedge_sweep.svg".into(), plot.to_svg()));
    md.push_str(
        "Plot: `wedge_sweep.svg` (with the analytic model of eqs 6–10, W/h normalised to 40°).\n\n",
    );

    // Table 11.
    if !study.serrated.is_empty() {
        let paper11 = table11_serrated_wedges()?;
        let smooth = study.sweep.iter().find(|s| s.label == "40");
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
        let best = study.serrated.iter().max_by(|a, b| {
            a.drag_reduction_percent
                .mean
                .total_cmp(&b.drag_reduction_percent.mean)
        });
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
        // Pressure maps (first seed).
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
    }

    if let Some(Err(e)) = &study.larger_bin {
        let _ = writeln!(
            md,
            "### Bin size check\n\nThe 40° run in the {} × larger bin stopped: {e}. No wall-effect \
             check at this scale.\n",
            p.larger_bin_factor
        );
    }
    if let Some(Ok((run, bed))) = &study.larger_bin {
        let base = study
            .sweep
            .iter()
            .find(|s| s.label == "40")
            .and_then(|s| s.runs.first());
        if let Some(b) = base {
            let d = run.resistance.mean - b.resistance.mean;
            let se = (run.resistance.standard_error.powi(2) + b.resistance.standard_error.powi(2))
                .sqrt();
            let _ = writeln!(
                md,
                "### Bin size check\n\n40° wedge, seed {}: bin {:.0} × {:.0} mm: R = {} N (block SE); bin × {} \
                 ({:.0} × {:.0} mm, {} grains): R = {} N. Difference {:+.3} N = {:.1} combined SE; \
                 {}.\n",
                b.seed,
                p.bin.length_m * 1e3,
                p.bin.width_m * 1e3,
                pm(b.resistance.mean, b.resistance.standard_error, 3),
                p.larger_bin_factor,
                bed.length_m * 1e3,
                bed.width_m * 1e3,
                bed.positions.len(),
                pm(run.resistance.mean, run.resistance.standard_error, 3),
                d,
                d.abs() / se.max(1e-300),
                if d.abs() <= 2.0 * se {
                    "within 2 SE: no detectable wall effect"
                } else {
                    "beyond 2 SE: the bin is too small at this scale"
                }
            );
        }
    }

    if let Some(ens) = &study.swing {
        swing_markdown(&mut md, &mut files, p, ens);
    }
    Ok(Section {
        title: "Tools in soil: wedges, serrated wedges, swinging body".into(),
        markdown: md,
        files,
    })
}

/// The range of heights (m) as "min–max mm", one decimal; one value alone if they are equal.
fn mm_range(heights_m: impl Iterator<Item = f64>) -> String {
    let (lo, hi) = heights_m.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
        (lo.min(z), hi.max(z))
    });
    let (lo, hi) = (format!("{:.1}", lo * 1e3), format!("{:.1}", hi * 1e3));
    if lo == hi {
        format!("{lo} mm")
    } else {
        format!("{lo}–{hi} mm")
    }
}

/// The swing subsection: per-seed fits, the seed mean, Figure 8's verdict on the mean, the
/// plot of the mean and the CSVs (every sample of every seed; the binned mean).
fn swing_markdown(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    p: &ToolPreset,
    ens: &crate::study::experiments::swing::SwingEnsemble,
) {
    use crate::study::experiments::swing::{
        ANTI_PHASE_TOLERANCE_DEG, FlankFit, SIGNIFICANCE_LEVEL,
    };
    md.push_str("### Swinging sandfish body (Figure 8)\n\n");
    let Some(mean) = &ens.mean else {
        let why: Vec<String> = ens
            .failed
            .iter()
            .map(|(seed, e)| format!("seed {seed}: {e}"))
            .collect();
        let _ = writeln!(
            md,
            "Every swing run stopped ({}). Verdict: not reproduced at this scale.\n",
            why.join("; ")
        );
        return;
    };
    let (_, first, bed) = &ens.runs[0];
    let _ = writeln!(
        md,
        "Body at {} × the generated size (A/λ = {}), swimming by eq. (1): wave speed {} m/s \
         (v/λ = {:.3} Hz), advance (1 − {}) × v, amplitude ramped in over {} s; origin {} mm below \
         the bed surface (surface at z = {}) in a {:.0} × {:.0} mm bed of {} grains, at packing \
         seeds {}. Lateral pressure on the left and \
         right flanks of the front λ/4 (head cheeks and neck), sampled every 4 steps, as means \
         over 1/16-period bins from {} s ({:.1} periods); each seed is fitted, and so is the seed \
         mean of the binned series, which the verdict uses (docs/tools-in-soil.md §7).\n",
        p.body_scale,
        p.swing_amplitude_wavelength_ratio,
        p.wave_speed_m_s,
        first.wave_frequency_hz,
        p.swing_slip,
        p.swing_ramp_s,
        p.body_depth_m * 1e3,
        mm_range(ens.runs.iter().map(|(_, _, b)| b.surface_z_m)),
        bed.length_m * 1e3,
        bed.width_m * 1e3,
        first.grains,
        ens.runs
            .iter()
            .map(|(s, _, _)| s.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        p.swing_analysis_start_s,
        mean.analysed_periods(),
    );
    let row = |who: &str, name: &str, f: &FlankFit| {
        vec![
            who.to_string(),
            name.to_string(),
            format!("{:.2}", f.dominant_frequency_hz),
            format!("{:.0}", f.mean_pa),
            format!("{:.0}", f.amplitude_pa),
            format!("{:.0}", f.phase_rad.to_degrees()),
            format!("{:.2}", f.r_squared),
            format!("{:.1e} ({:.0})", f.p_value, f.effective_bins),
            format!("{:.3}", f.mean_contact_fraction),
        ]
    };
    let mut rows = Vec::new();
    for (seed, run, _) in &ens.runs {
        rows.push(row(&seed.to_string(), "left (−y)", &run.left));
        rows.push(row(&seed.to_string(), "right (+y)", &run.right));
    }
    let label = format!("mean of {}", mean.seeds);
    rows.push(row(&label, "left (−y)", &mean.left));
    rows.push(row(&label, "right (+y)", &mean.right));
    md.push_str(&markdown_table(
        &[
            "seed",
            "flank",
            "best-fit frequency (Hz)",
            "mean (Pa)",
            "amplitude at v/λ (Pa)",
            "phase at v/λ (°)",
            "R² at v/λ",
            "p of the v/λ sinusoid (n_eff bins)",
            "contact-area fraction",
        ],
        &rows,
    ));
    for (seed, e) in &ens.failed {
        let _ = writeln!(md, "\nSeed {seed} stopped: {e}.");
    }
    let per_seed: Vec<String> = ens
        .runs
        .iter()
        .map(|(seed, r, _)| format!("{:.0}° (seed {seed})", r.phase_difference_deg))
        .collect();
    let v = mean.verdict();
    let yes_no = |b: bool| if b { "yes" } else { "no" };
    let _ = writeln!(
        md,
        "\nPhase right − left at v/λ: {:.1}° for the seed mean; {}.\n\n\
         Figure 8 on the seed mean: best-fit frequency within 1/T = {:.2} Hz of v/λ on both \
         flanks: **{}**; v/λ sinusoid significant (p < {SIGNIFICANCE_LEVEL}) on both flanks: \
         **{}**; anti-phase within {ANTI_PHASE_TOLERANCE_DEG}°: **{}**. Verdict: {}.\n",
        mean.phase_difference_deg,
        per_seed.join(", "),
        mean.wave_frequency_hz / mean.analysed_periods(),
        yes_no(v.frequency_matches),
        yes_no(v.significant),
        yes_no(v.anti_phase),
        if v.reproduced() && ens.failed.is_empty() {
            "periodic at v/λ and in anti-phase, as Figure 8 shows".to_string()
        } else if v.reproduced() {
            format!(
                "periodic at v/λ and in anti-phase on the {} seeds that completed",
                mean.seeds
            )
        } else {
            "not reproduced as a periodic anti-phase at this scale".to_string()
        }
    );
    let left: Vec<(f64, f64)> = mean.binned.iter().map(|s| (s.0, s.1)).collect();
    let right: Vec<(f64, f64)> = mean.binned.iter().map(|s| (s.0, s.2)).collect();
    let plot = LinePlot::new(
        format!(
            "Sandfish body: lateral pressure on the front flanks (1/16-period means, mean of {} seeds)",
            mean.seeds
        ),
        "time (s)",
        "pressure (Pa)",
    )
    .with_series(Series::new("left flank", left, SeriesStyle::Line))
    .with_series(Series::new("right flank", right, SeriesStyle::Line));
    files.push(("swing_flanks.svg".into(), plot.to_svg()));
    let mut sample_rows = Vec::new();
    for (seed, run, _) in &ens.runs {
        for (s, c) in run.samples.iter().zip(&run.contact_fraction) {
            sample_rows.push(vec![
                seed.to_string(),
                s.0.to_string(),
                s.1.to_string(),
                s.2.to_string(),
                c.0.to_string(),
                c.1.to_string(),
            ]);
        }
    }
    files.push((
        "swing_flanks.csv".into(),
        csv(
            "seed,time_s,left_pressure_pa,right_pressure_pa,left_contact_fraction,right_contact_fraction",
            &sample_rows,
        ),
    ));
    files.push((
        "swing_flanks_seed_mean.csv".into(),
        csv(
            "bin_centre_s,left_pressure_pa,right_pressure_pa",
            &mean
                .binned
                .iter()
                .map(|b| vec![b.0.to_string(), b.1.to_string(), b.2.to_string()])
                .collect::<Vec<_>>(),
        ),
    ));
    md.push_str(
        "Plot: `swing_flanks.svg` (seed mean); samples of every seed: `swing_flanks.csv`; the \
         binned seed mean: `swing_flanks_seed_mean.csv`.\n",
    );
}

#[cfg(test)]
mod tests {
    use super::mm_range;

    #[test]
    fn mm_range_prints_millimetres_and_collapses_equal_ends() {
        assert_eq!(
            mm_range([0.0377, 0.0382, 0.0380].into_iter()),
            "37.7–38.2 mm"
        );
        assert_eq!(mm_range([0.05704, 0.05696].into_iter()), "57.0 mm");
    }
}
