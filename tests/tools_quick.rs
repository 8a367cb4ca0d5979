//! Second test tier (`cargo test --release -- --ignored`; the fast tier's stand-in is
//! `tests/tools_small.rs`). Quick-scale tools-in-soil checks (docs/tools-in-soil.md §9): a reduced
//! wedge sweep (30°, 40°, 50°) and two serrated wedges (b, e) on the three quick-preset beds, and
//! the swinging body. One study is shared by the tests (about 1.5 minutes of wedges and ≈ 15
//! minutes of CPU for the six eight-period swing runs, which run concurrently on the two cores).
//!
//! Two kinds of check on each result:
//! * an insta snapshot of the values at three decimals: the engine is deterministic (same
//!   input, same bits), so any change of the trajectories shows, and the reviewer decides
//!   whether it is a bug or a new draw of the packing noise;
//! * an explicit band |value − pinned| ≤ 3 σ_mean around the measured three-seed mean, with
//!   σ_mean = s_seed/√3 from the measured seed-to-seed sd s_seed. A code change that only
//!   redraws the grain-scale noise gives a new three-seed mean whose difference from the pinned
//!   one has sd s_seed·√(2/3), so the band is ≈ 2.1 of those (≈ 96 % of redraws pass, fewer with
//!   s_seed estimated from two degrees of freedom); a physical change of more than ≈ 3 standard
//!   errors fails. For the drag reductions the band (e.g. b: 1.86 ± 10.4 points) contains both 0
//!   and the paper's 6.65–10.73 %, so there only the snapshot detects a change.

use sandfish::study::experiments::experiment_files::MIN_TOOL_SEEDS;
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::experiments::study::{StudyOptions, ToolStudy, run_study};
use std::sync::OnceLock;

fn study() -> &'static ToolStudy {
    static STUDY: OnceLock<ToolStudy> = OnceLock::new();
    STUDY.get_or_init(|| {
        let opts = StudyOptions {
            // The first three of the preset's six seeds for the wedges keep their part near 1.5 minutes.
            preset: ToolPreset {
                seeds: vec![1, 2, 3],
                ..ToolPreset::quick()
            },
            angles_deg: vec![30.0, 40.0, 50.0],
            serrated: vec!['b', 'e'],
            larger_bin: false,
            // The swing at all six seeds: its seed mean needs them (docs/tools-in-soil.md §7.4).
            swing_seeds: ToolPreset::quick().seeds,
            vtk: None,
            finished: None,
        };
        run_study(&opts, &mut |_, _| {}).expect("quick study runs")
    })
}

/// |value − pinned| ≤ 3 s_seed/√n: the band of the n-seed mean (module doc).
fn assert_within_seed_noise(what: &str, value: f64, pinned: f64, seed_sd: f64, n: usize) {
    let band = 3.0 * seed_sd / (n as f64).sqrt();
    assert!(
        (value - pinned).abs() <= band,
        "{what}: {value} vs pinned {pinned} ± {band} (3 × seed sd {seed_sd} / √{n})"
    );
}

#[test]
#[ignore = "second tier: the quick tools study, about 11 minutes; cargo test --release -- --ignored"]
fn beds_reload_bit_identically() {
    assert!(study().beds_reload_identical);
    assert_eq!(study().beds.len(), 3);
}

/// Measured at quick scale, seeds 1–3 of the full quick set (validation/reference/tools_quick/README.md;
/// the runs of seeds 1–3 are the same runs as here): (α, mean of R/R(40°) over the three
/// seeds, seed-to-seed sd of R/R(40°)).
const PINNED_SWEEP: [(f64, f64, f64); 2] = [(30.0, PIN30, SD30), (50.0, PIN50, SD50)];
const PIN30: f64 = 0.896;
const SD30: f64 = 0.059;
const PIN50: f64 = 1.117;
const SD50: f64 = 0.112;

#[test]
#[ignore = "second tier: the quick tools study, about 11 minutes; cargo test --release -- --ignored"]
fn normalised_wedge_sweep_snapshot() {
    let mut text = String::new();
    for s in &study().sweep {
        text.push_str(&format!(
            "alpha {} deg: R = {:.3} N, R/R40 = {:.3} (seed sd {:.3})\n",
            s.label, s.resistance.mean, s.normalised.mean, s.normalised.sd
        ));
        assert!(s.normalised.mean.is_finite() && s.resistance.mean > 0.0);
    }
    insta::assert_snapshot!("normalised_wedge_sweep_quick", text);
    for (alpha, pinned, sd) in PINNED_SWEEP {
        let s = study()
            .sweep
            .iter()
            .find(|s| s.label == format!("{alpha:.0}"))
            .expect("angle in the reduced sweep");
        // Band: 3 standard errors of the three-seed mean of the paired ratio (module doc).
        assert_within_seed_noise(
            &format!("R({alpha}°)/R(40°)"),
            s.normalised.mean,
            pinned,
            sd,
            s.normalised.n,
        );
    }
}

/// (wedge, mean drag reduction % over seeds 1–3, seed-to-seed sd in points; sd from the
/// measured 95 % half width h as h √3 / t₀.₉₇₅,₂).
const PINNED_DRAG: [(&str, f64, f64); 2] = [("b", PINB, SDB), ("e", PINE, SDE)];
const PINB: f64 = 1.86;
const SDB: f64 = 6.01;
const PINE: f64 = 3.89;
const SDE: f64 = 3.96;

#[test]
#[ignore = "second tier: the quick tools study, about 11 minutes; cargo test --release -- --ignored"]
fn drag_reduction_snapshot() {
    let mut text = String::new();
    for s in &study().serrated {
        text.push_str(&format!(
            "wedge {}: R = {:.3} N, drag reduction = {:.2} % (seed sd {:.2})\n",
            s.label, s.resistance.mean, s.drag_reduction_percent.mean, s.drag_reduction_percent.sd
        ));
    }
    insta::assert_snapshot!("drag_reduction_quick", text);
    for (label, pinned, sd) in PINNED_DRAG {
        let s = study()
            .serrated
            .iter()
            .find(|s| s.label == label)
            .expect("wedge in the reduced set");
        // Band: 3 standard errors of the three-seed mean of the paired reduction (module doc).
        assert_within_seed_noise(
            &format!("drag reduction of {label} (%)"),
            s.drag_reduction_percent.mean,
            pinned,
            sd,
            s.drag_reduction_percent.n,
        );
    }
}

/// The swing's seed mean over the completed seeds (at least MIN_TOOL_SEEDS: a mean and a
/// spread), with the snapshot of its numbers.
fn swing_mean() -> &'static sandfish::study::experiments::swing::SwingMean {
    let ens = study().swing.as_ref().expect("swing requested");
    // Measured: seed 4 stops on the 30 % guard at step 32 205 (0.41 s), a 6 mm and a 3 mm grain
    // 5–9 mm outside the body's sweep at the body's depth (docs/tools-in-soil.md §7.5); the others
    // complete.
    assert!(
        ens.runs.len() >= MIN_TOOL_SEEDS,
        "completed {}, stopped: {:?}",
        ens.runs.len(),
        ens.failed
    );
    ens.mean.as_ref().expect("completed runs")
}

#[test]
#[ignore = "second tier: the quick tools study, about 11 minutes; cargo test --release -- --ignored"]
fn swing_flank_pressures_lock_to_the_wave_frequency_in_anti_phase() {
    let ens = study().swing.as_ref().expect("swing requested");
    let mean = swing_mean();
    let f0 = mean.wave_frequency_hz;
    let resolution = 1.0 / mean.analysed_periods();
    for flank in [&mean.left, &mean.right] {
        // Eight analysed periods: frequencies closer than 1/T = f0/8 are not separable, so the
        // best-fitting frequency of the seed mean must lie within f0/8 of v/λ.
        assert!(
            (flank.dominant_frequency_hz / f0 - 1.0).abs() <= resolution,
            "dominant {} Hz vs v/λ = {f0} Hz",
            flank.dominant_frequency_hz
        );
    }
    // Anti-phase: the body pushes into one flank while it leaves the other. 45° covers the
    // phase shift by the head's asymmetry and the grain noise.
    assert!(
        (mean.phase_difference_deg.abs() - 180.0).abs() < 45.0,
        "phase difference {}°",
        mean.phase_difference_deg
    );
    // Locked to the body's motion, not to one packing: each seed's phase at v/λ on each flank
    // within a quarter period (90°) of the mean's, and each seed's own flanks in anti-phase.
    for (seed, run, _) in &ens.runs {
        for (one, all) in [(&run.left, &mean.left), (&run.right, &mean.right)] {
            let d = (one.phase_rad - all.phase_rad)
                .to_degrees()
                .rem_euclid(360.0);
            assert!(d.min(360.0 - d) < 90.0, "seed {seed}: phase off by {d}°");
        }
        assert!(
            (run.phase_difference_deg.abs() - 180.0).abs() < 45.0,
            "seed {seed}: phase difference {}°",
            run.phase_difference_deg
        );
    }
    // The numbers themselves (deterministic: any change of the trajectories shows here).
    let text = format!(
        "seeds averaged: {}\nbest-fit frequency (Hz): left {:.2}, right {:.2}\namplitude (kPa): left {:.1}, right {:.1}\nR²: left {:.2}, right {:.2}\np: left {:.1e}, right {:.1e}\nphase difference: {:.0}°\n",
        mean.seeds,
        mean.left.dominant_frequency_hz,
        mean.right.dominant_frequency_hz,
        mean.left.amplitude_pa / 1e3,
        mean.right.amplitude_pa / 1e3,
        mean.left.r_squared,
        mean.right.r_squared,
        mean.left.p_value,
        mean.right.p_value,
        mean.phase_difference_deg
    );
    insta::assert_snapshot!("swing_seed_mean_quick", text);
}

/// Four periods gave p = 0.0077 and 0.015 (docs/tools-in-soil.md §7.4); eight, chosen by the
/// power calculation of §7.5 with the 1 % level kept, give 1.0e-5 and 7.5e-6.
#[test]
#[ignore = "second tier: the quick tools study, about 11 minutes; cargo test --release -- --ignored"]
fn swing_periodic_component_is_significant_at_one_percent() {
    let mean = swing_mean();
    for flank in [&mean.left, &mean.right] {
        // The v/λ sinusoid against a constant, F test on the bins discounted for the residual
        // autocorrelation (n_eff), at the 1 % level.
        assert!(
            flank.p_value < 0.01,
            "p = {} (R² {}, n_eff {})",
            flank.p_value,
            flank.r_squared,
            flank.effective_bins
        );
    }
}
