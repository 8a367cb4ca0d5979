//! The swinging sandfish body (Figure 8): the set-up, the per-seed and seed-mean fits of the
//! flank pressures, Figure 8's verdict on the mean, the plot and the CSVs.

use std::fmt::Write as _;

use super::cells::{csv, mm_range};
use crate::engine::io::markdown_table;
use crate::study::experiments::presets::ToolPreset;
use crate::study::experiments::swing::{
    ANTI_PHASE_TOLERANCE_DEG, FlankFit, SIGNIFICANCE_LEVEL, SwingEnsemble, SwingMean,
};
use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};

/// The swing subsection: per-seed fits, the seed mean, Figure 8's verdict on the mean, the
/// plot of the mean and the CSVs (every sample of every seed; the binned mean).
pub(super) fn swing_section(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    p: &ToolPreset,
    ens: &SwingEnsemble,
) {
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
    set_up(md, p, ens, mean);
    fit_table(md, ens, mean);
    verdict(md, ens, mean);
    swing_files(md, files, ens, mean);
}

/// The body, its motion, the bed and what is measured.
fn set_up(md: &mut String, p: &ToolPreset, ens: &SwingEnsemble, mean: &SwingMean) {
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
}

/// The flank fits of every seed and of the seed mean, and the seeds that stopped.
fn fit_table(md: &mut String, ens: &SwingEnsemble, mean: &SwingMean) {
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
}

/// The phase difference and Figure 8's three tests on the seed mean.
fn verdict(md: &mut String, ens: &SwingEnsemble, mean: &SwingMean) {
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
}

/// `swing_flanks.svg` (the seed mean), `swing_flanks.csv` (every sample of every seed) and
/// `swing_flanks_seed_mean.csv` (the binned seed mean).
fn swing_files(
    md: &mut String,
    files: &mut Vec<(String, String)>,
    ens: &SwingEnsemble,
    mean: &SwingMean,
) {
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
