//! The swinging sandfish body (Figure 8, `docs/tools-in-soil.md` §7): the body of
//! `shapes::sandfish_body` buried in the bed, deformed by the travelling wave of eq. (1); the
//! lateral pressure on its left (−y) and right (+y) flanks over time, its dominant frequency,
//! the phase between the flanks, the amplitude and the contact-area fraction over a cycle.

use nalgebra::{Matrix3, Vector3};

use super::finished_runs::FinishedRuns;
use super::presets::ToolPreset;
use super::soil_bin::{SettledBed, SoilModel};
use super::tool_run::{ToolRunRecord, ToolRunSpec, VtkOutput, run_tool};
use crate::Result;
use crate::engine::geometry::TriangleMesh;
use crate::engine::geometry::motion::{Motion, TravellingWave};
use crate::engine::geometry::shapes::sandfish_body::{SandfishBodyParams, sandfish_body};
use crate::engine::record::hash::fnv1a_64;
use crate::study::calibration::anova::f_upper_tail;

/// Length of the analysed front flank segment, in wavelengths (the phase span of its
/// sections is 360° × this).
pub const FLANK_SEGMENT_WAVELENGTHS: f64 = 0.25;

/// Flank pressures of one swing run and their periodicity analysis.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SwingResult {
    /// Wave frequency v/λ (Hz).
    pub wave_frequency_hz: f64,
    /// Samples: time (s), left and right lateral flank pressure (Pa).
    pub samples: Vec<(f64, f64, f64)>,
    /// Bin means of the samples over 1/16 of a period: time at the bin centre (s), left and
    /// right pressure (Pa); the input of the fits.
    pub binned: Vec<(f64, f64, f64)>,
    /// Fraction of each flank's area in contact, per sample.
    pub contact_fraction: Vec<(f64, f64)>,
    /// Analysis over [analysis_start, end]: the best-fitting frequency of each flank (Hz).
    pub left: FlankFit,
    pub right: FlankFit,
    /// Phase of the right flank minus the left at v/λ (degrees, in (−180, 180]).
    pub phase_difference_deg: f64,
    pub grains: usize,
    pub steps: u64,
}

/// Sinusoid fitted to one flank's pressure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlankFit {
    /// Frequency maximising the explained variance of a + b cos 2πft + c sin 2πft (Hz).
    pub dominant_frequency_hz: f64,
    /// At v/λ: mean (Pa), amplitude √(b² + c²) (Pa), phase atan2(−c, b) (rad), R² of the fit.
    pub mean_pa: f64,
    pub amplitude_pa: f64,
    pub phase_rad: f64,
    pub r_squared: f64,
    /// Significance of the v/λ sinusoid against a constant: P(F > f) for
    /// F = (R²/2) / ((1 − R²)/(n_eff − 3)) on (2, n_eff − 3) degrees of freedom, with the
    /// bins discounted for the lag-1 autocorrelation ρ₁ of the residuals,
    /// n_eff = n (1 − ρ₁)/(1 + ρ₁) (ρ₁ < 0 counted as 0). NaN if n_eff ≤ 3.
    pub p_value: f64,
    /// The effective number of bins n_eff of that test.
    pub effective_bins: f64,
    /// Mean contact-area fraction over the analysis interval.
    pub mean_contact_fraction: f64,
}

/// Bins per wave period of the fitted bin means.
pub const BINS_PER_PERIOD: f64 = 16.0;

/// Means of `y` over consecutive bins [t₀ + i w, t₀ + (i + 1) w) (bins without samples are
/// skipped); returns bin centres and means.
pub fn bin_means(t: &[f64], y: &[f64], t0: f64, width: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut tc, mut m) = (Vec::new(), Vec::new());
    let mut current: Option<(i64, f64, usize)> = None;
    for (&ti, &yi) in t.iter().zip(y) {
        let bin = ((ti - t0) / width).floor() as i64;
        match current {
            Some((b, sum, n)) if b == bin => current = Some((b, sum + yi, n + 1)),
            _ => {
                if let Some((b, sum, n)) = current {
                    tc.push(t0 + (b as f64 + 0.5) * width);
                    m.push(sum / n as f64);
                }
                current = Some((bin, yi, 1));
            }
        }
    }
    if let Some((b, sum, n)) = current {
        tc.push(t0 + (b as f64 + 0.5) * width);
        m.push(sum / n as f64);
    }
    (tc, m)
}

/// Lag-1 autocorrelation of the residuals of a + b cos ωt + c sin ωt at `frequency_hz`
/// (Σ eᵢ eᵢ₊₁ / Σ eᵢ²; 0 for a zero residual).
pub fn residual_lag1_autocorrelation(t: &[f64], y: &[f64], frequency_hz: f64) -> f64 {
    let (a, b, c, _) = fit_sinusoid(t, y, frequency_hz);
    let w = 2.0 * std::f64::consts::PI * frequency_hz;
    let e: Vec<f64> = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| yi - (a + b * (w * ti).cos() + c * (w * ti).sin()))
        .collect();
    let ss: f64 = e.iter().map(|v| v * v).sum();
    if ss > 0.0 {
        e.windows(2).map(|p| p[0] * p[1]).sum::<f64>() / ss
    } else {
        0.0
    }
}

/// Least-squares fit of a + b cos ωt + c sin ωt; returns (a, b, c, R²).
pub fn fit_sinusoid(t: &[f64], y: &[f64], frequency_hz: f64) -> (f64, f64, f64, f64) {
    let w = 2.0 * std::f64::consts::PI * frequency_hz;
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let row = Vector3::new(1.0, (w * ti).cos(), (w * ti).sin());
        ata += row * row.transpose();
        atb += row * yi;
    }
    let Some(x) = ata.lu().solve(&atb) else {
        return (0.0, 0.0, 0.0, 0.0);
    };
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for (&ti, &yi) in t.iter().zip(y) {
        let fit = x[0] + x[1] * (w * ti).cos() + x[2] * (w * ti).sin();
        ss_res += (yi - fit).powi(2);
        ss_tot += (yi - mean).powi(2);
    }
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        0.0
    };
    (x[0], x[1], x[2], r2)
}

/// Fit at v/λ and scan 0.25–4 × v/λ (steps of 0.01 × v/λ) for the best-fitting frequency.
pub fn analyse_flank(t: &[f64], y: &[f64], contact: &[f64], f0: f64) -> FlankFit {
    let mut best = (f0, f64::NEG_INFINITY);
    for i in 25..=400 {
        let f = f0 * f64::from(i) / 100.0;
        let r2 = fit_sinusoid(t, y, f).3;
        if r2 > best.1 {
            best = (f, r2);
        }
    }
    let (a, b, c, r2) = fit_sinusoid(t, y, f0);
    let rho = residual_lag1_autocorrelation(t, y, f0).max(0.0);
    let n_eff = t.len() as f64 * (1.0 - rho) / (1.0 + rho);
    let p_value = if n_eff > 3.0 && r2 < 1.0 {
        let f = (r2 / 2.0) / ((1.0 - r2) / (n_eff - 3.0));
        f_upper_tail(f.max(0.0), 2.0, n_eff - 3.0).unwrap_or(f64::NAN)
    } else if r2 >= 1.0 {
        0.0
    } else {
        f64::NAN
    };
    FlankFit {
        dominant_frequency_hz: best.0,
        mean_pa: a,
        amplitude_pa: (b * b + c * c).sqrt(),
        phase_rad: (-c).atan2(b),
        r_squared: r2,
        p_value,
        effective_bins: n_eff,
        mean_contact_fraction: contact.iter().sum::<f64>() / contact.len().max(1) as f64,
    }
}

/// Phase of the right flank minus the left (degrees), wrapped to (−180°, 180°].
pub fn phase_difference_deg(left: &FlankFit, right: &FlankFit) -> f64 {
    let mut dphi = (right.phase_rad - left.phase_rad).to_degrees();
    while dphi > 180.0 {
        dphi -= 360.0;
    }
    while dphi <= -180.0 {
        dphi += 360.0;
    }
    dphi
}

/// The body parameters at the preset's scale.
pub fn body_params(preset: &ToolPreset) -> SandfishBodyParams {
    let d = SandfishBodyParams::default();
    let s = preset.body_scale;
    SandfishBodyParams {
        amplitude_m: preset.swing_amplitude_wavelength_ratio * d.wavelength_m * s,
        wavelength_m: d.wavelength_m * s,
        body_length_m: d.body_length_m * s,
        width_m: d.width_m * s,
        height_m: d.height_m * s,
        head_angle_rad: d.head_angle_rad,
        section_spacing_m: d.section_spacing_m * s,
    }
}

/// The run of the body through `bed`: centred in the bin half-way through the run, at the
/// preset's depth, moving by the travelling wave `wave`.
fn swing_spec(
    preset: &ToolPreset,
    bed: &SettledBed,
    body_length_m: f64,
    wave: TravellingWave,
    vtk: Option<VtkOutput>,
) -> ToolRunSpec {
    ToolRunSpec {
        start_offset_m: Vector3::new(
            // Centred in the bin half-way through the run: the head starts u T/2 behind the
            // centred position.
            0.5 * (bed.length_m + body_length_m - wave.advance_speed_m_s * preset.swing_duration_s),
            0.5 * bed.width_m,
            bed.surface_z_m - preset.body_depth_m,
        ),
        velocity_m_s: Vector3::zeros(),
        deformation: Motion::TravellingWave(wave),
        duration_s: preset.swing_duration_s,
        max_overlap_fraction: preset.max_overlap_fraction,
        window_s: (0.0, preset.swing_duration_s),
        triangle_every: 4,
        keep_triangle_rows: true,
        vtk,
        // The swing keeps its analysed result ([`run_swing`]), not the raw record: its
        // per-triangle rows are about 280 MB at quick scale.
        finished: None,
    }
}

/// The triangles of the two front flanks of the body and their areas.
struct Flanks {
    left: Vec<usize>,
    right: Vec<usize>,
    a_left: f64,
    a_right: f64,
}

/// Flanks from the body-frame normals: left n_y < −0.5, right n_y > 0.5 (top and bottom have
/// n ≈ ±z), on the front λ/4 of the body (head cheeks and neck, centroid x > −λ/4; the tip is
/// at x = 0). Why not the whole flank: along a body of 1/0.7 wavelengths the sections' phases
/// kx₀ span 515°, so the pushing and the retreating parts of one flank cancel in its total;
/// over λ/4 they span 90° and the segment pushes and retreats as one, like the cheeks of the
/// paper's §3.2.3 (docs/tools-in-soil.md §7).
fn front_flanks(body: &TriangleMesh, wavelength_m: f64) -> Flanks {
    let nt = body.triangles().len();
    let front = |t: usize| {
        let [a, b, c] = body.triangle_vertices(t);
        (a.x + b.x + c.x) / 3.0 > -FLANK_SEGMENT_WAVELENGTHS * wavelength_m
    };
    let side = |t: usize| body.normal(t).y;
    let left: Vec<usize> = (0..nt).filter(|&t| front(t) && side(t) < -0.5).collect();
    let right: Vec<usize> = (0..nt).filter(|&t| front(t) && side(t) > 0.5).collect();
    let area = |set: &[usize]| set.iter().map(|&t| body.triangle_area(t)).sum::<f64>();
    Flanks {
        a_left: area(&left),
        a_right: area(&right),
        left,
        right,
    }
}

/// Lateral pressure samples (t, p_left, p_right) and the flanks' touched area fractions, one
/// per recorded row of triangle forces.
type FlankSamples = (Vec<(f64, f64, f64)>, Vec<(f64, f64)>);

fn flank_samples(rec: &ToolRunRecord, body: &TriangleMesh, f: &Flanks) -> FlankSamples {
    let mut samples = Vec::new();
    let mut contact_fraction = Vec::new();
    for (row, &t) in rec.triangle_forces.iter().zip(&rec.triangle_times_s) {
        // Soil pushing on the left flank pushes the body towards +y: lateral pressure F_y/A.
        let p_left: f64 = f.left.iter().map(|&i| row[i].y).sum::<f64>() / f.a_left;
        let p_right: f64 = -f.right.iter().map(|&i| row[i].y).sum::<f64>() / f.a_right;
        let touched = |set: &[usize], a: f64| {
            set.iter()
                .filter(|&&i| row[i] != Vector3::zeros())
                .map(|&i| body.triangle_area(i))
                .sum::<f64>()
                / a
        };
        samples.push((t, p_left, p_right));
        contact_fraction.push((touched(&f.left, f.a_left), touched(&f.right, f.a_right)));
    }
    (samples, contact_fraction)
}

/// Swim the body through `bed` by eq. (1): the wave runs along the body at v, each section
/// moves laterally by it (amplitude ramped in over `swing_ramp_s`), and the body advances at
/// u = (1 − slip) v; centred in the bin half-way through the run, at the preset's depth.
pub fn run_swing(
    preset: &ToolPreset,
    bed: &SettledBed,
    model: &SoilModel,
    outputs: (Option<VtkOutput>, Option<FinishedRuns>),
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SwingResult> {
    let (vtk, finished) = outputs;
    let Some(store) = finished else {
        return swing_in_bed(preset, bed, model, vtk, progress);
    };
    // Everything the result depends on: the preset (body, wave, run), the soil and the bed.
    let inputs = format!(
        "{preset:?} {model:?} {:016x}",
        fnv1a_64(bed.to_text().as_bytes())
    );
    let key = fnv1a_64(inputs.as_bytes());
    store.simulation("swing", key, || {
        swing_in_bed(preset, bed, model, vtk, progress)
    })
}

/// [`run_swing`] without a store.
fn swing_in_bed(
    preset: &ToolPreset,
    bed: &SettledBed,
    model: &SoilModel,
    vtk: Option<VtkOutput>,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SwingResult> {
    let params = body_params(preset);
    let body = sandfish_body(&params)?.mesh;
    let wave = TravellingWave {
        amplitude_m: params.amplitude_m,
        wavelength_m: params.wavelength_m,
        wave_speed_m_s: preset.wave_speed_m_s,
        advance_speed_m_s: (1.0 - preset.swing_slip) * preset.wave_speed_m_s,
        ramp_s: preset.swing_ramp_s,
    };
    let f0 = preset.wave_speed_m_s / params.wavelength_m;
    let spec = swing_spec(preset, bed, params.body_length_m, wave, vtk);
    let rec = run_tool(bed, model, &body, &spec, progress)?;
    let flanks = front_flanks(&body, params.wavelength_m);
    let (samples, contact_fraction) = flank_samples(&rec, &body, &flanks);
    let chosen: Vec<usize> = (0..samples.len())
        .filter(|&i| samples[i].0 >= preset.swing_analysis_start_s)
        .collect();
    let t: Vec<f64> = chosen.iter().map(|&i| samples[i].0).collect();
    let yl: Vec<f64> = chosen.iter().map(|&i| samples[i].1).collect();
    let yr: Vec<f64> = chosen.iter().map(|&i| samples[i].2).collect();
    let cl: Vec<f64> = chosen.iter().map(|&i| contact_fraction[i].0).collect();
    let cr: Vec<f64> = chosen.iter().map(|&i| contact_fraction[i].1).collect();
    // The fits see bin means over 1/BINS_PER_PERIOD of a period: single grain contacts last
    // a few hundred steps and would otherwise dominate the variance.
    let width = 1.0 / (f0 * BINS_PER_PERIOD);
    let (tb, ylb) = bin_means(&t, &yl, preset.swing_analysis_start_s, width);
    let (_, yrb) = bin_means(&t, &yr, preset.swing_analysis_start_s, width);
    let left_fit = analyse_flank(&tb, &ylb, &cl, f0);
    let right_fit = analyse_flank(&tb, &yrb, &cr, f0);
    let binned = tb
        .iter()
        .zip(ylb.iter().zip(&yrb))
        .map(|(&t, (&l, &r))| (t, l, r))
        .collect();
    let dphi = phase_difference_deg(&left_fit, &right_fit);
    Ok(SwingResult {
        wave_frequency_hz: f0,
        samples,
        binned,
        contact_fraction,
        left: left_fit,
        right: right_fit,
        phase_difference_deg: dphi,
        grains: rec.grains,
        steps: rec.steps,
    })
}

/// The swing at several packing seeds: each seed's run (or the guard error that stopped it)
/// and the analysis of the seed mean of the completed runs' flank pressures.
#[derive(Debug, Clone)]
pub struct SwingEnsemble {
    /// Completed runs in seed order, with the bed each ran in.
    pub runs: Vec<(u64, SwingResult, SettledBed)>,
    /// Seeds stopped by the overlap guard, with the error.
    pub failed: Vec<(u64, String)>,
    /// The seed mean; None if no run completed.
    pub mean: Option<SwingMean>,
}

/// Phase-locked mean over seeds: the body's motion is the same in every bed, so the mean of
/// the binned series at equal times estimates the expected flank pressure, with the grain
/// noise of one packing reduced by √(seeds).
#[derive(Debug, Clone)]
pub struct SwingMean {
    pub wave_frequency_hz: f64,
    /// Seeds averaged.
    pub seeds: usize,
    /// Bin centre (s), mean left and right pressure (Pa).
    pub binned: Vec<(f64, f64, f64)>,
    pub left: FlankFit,
    pub right: FlankFit,
    /// Right − left at v/λ (degrees, in (−180, 180]).
    pub phase_difference_deg: f64,
}

/// Largest p-value of the v/λ sinusoid on each flank that counts as a periodic component.
pub const SIGNIFICANCE_LEVEL: f64 = 0.01;
/// Largest departure of the phase difference from 180° that counts as anti-phase (degrees):
/// the head's asymmetry and the grain noise shift it.
pub const ANTI_PHASE_TOLERANCE_DEG: f64 = 45.0;

/// Figure 8's three claims, tested on the seed mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Figure8Verdict {
    /// On both flanks the best-fitting frequency is within the frequency resolution 1/T of the
    /// analysed interval T of v/λ (two frequencies closer than 1/T are not separable).
    pub frequency_matches: bool,
    /// On both flanks the v/λ sinusoid is significant at [`SIGNIFICANCE_LEVEL`].
    pub significant: bool,
    /// The phase difference is within [`ANTI_PHASE_TOLERANCE_DEG`] of 180°.
    pub anti_phase: bool,
}

impl Figure8Verdict {
    pub fn reproduced(&self) -> bool {
        self.frequency_matches && self.significant && self.anti_phase
    }
}

impl SwingMean {
    /// Length of the analysed interval in wave periods.
    pub fn analysed_periods(&self) -> f64 {
        self.binned.len() as f64 / BINS_PER_PERIOD
    }

    pub fn verdict(&self) -> Figure8Verdict {
        let resolution = 1.0 / self.analysed_periods();
        let f0 = self.wave_frequency_hz;
        let flanks = [&self.left, &self.right];
        Figure8Verdict {
            frequency_matches: flanks
                .iter()
                .all(|f| (f.dominant_frequency_hz / f0 - 1.0).abs() <= resolution),
            significant: flanks.iter().all(|f| f.p_value < SIGNIFICANCE_LEVEL),
            anti_phase: (self.phase_difference_deg.abs() - 180.0).abs() < ANTI_PHASE_TOLERANCE_DEG,
        }
    }
}

/// The seed mean of completed swing runs (same preset, so the same bin times); the series are
/// cut to the shortest. None for no runs.
pub fn seed_mean(runs: &[&SwingResult]) -> Option<SwingMean> {
    let first = runs.first()?;
    let n = runs.iter().map(|r| r.binned.len()).min()?;
    let k = runs.len() as f64;
    let binned: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| {
            let (l, r) = runs.iter().fold((0.0, 0.0), |acc, run| {
                (acc.0 + run.binned[i].1, acc.1 + run.binned[i].2)
            });
            (first.binned[i].0, l / k, r / k)
        })
        .collect();
    let t: Vec<f64> = binned.iter().map(|b| b.0).collect();
    let yl: Vec<f64> = binned.iter().map(|b| b.1).collect();
    let yr: Vec<f64> = binned.iter().map(|b| b.2).collect();
    let cl: Vec<f64> = runs.iter().map(|r| r.left.mean_contact_fraction).collect();
    let cr: Vec<f64> = runs.iter().map(|r| r.right.mean_contact_fraction).collect();
    let f0 = first.wave_frequency_hz;
    let left = analyse_flank(&t, &yl, &cl, f0);
    let right = analyse_flank(&t, &yr, &cr, f0);
    Some(SwingMean {
        wave_frequency_hz: f0,
        seeds: runs.len(),
        binned,
        phase_difference_deg: phase_difference_deg(&left, &right),
        left,
        right,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run whose binned series is `left(t)`, `right(t)` on four periods of 16 bins at 10 Hz.
    fn run_of(left: impl Fn(f64) -> f64, right: impl Fn(f64) -> f64) -> SwingResult {
        let f0 = 10.0;
        let binned: Vec<(f64, f64, f64)> = (0..64)
            .map(|i| {
                let t = 0.05 + (f64::from(i) + 0.5) / (16.0 * f0);
                (t, left(t), right(t))
            })
            .collect();
        let t: Vec<f64> = binned.iter().map(|b| b.0).collect();
        let l: Vec<f64> = binned.iter().map(|b| b.1).collect();
        let r: Vec<f64> = binned.iter().map(|b| b.2).collect();
        let (left, right) = (
            analyse_flank(&t, &l, &[0.1], f0),
            analyse_flank(&t, &r, &[0.2], f0),
        );
        SwingResult {
            wave_frequency_hz: f0,
            samples: Vec::new(),
            binned,
            contact_fraction: Vec::new(),
            phase_difference_deg: phase_difference_deg(&left, &right),
            left,
            right,
            grains: 0,
            steps: 0,
        }
    }

    /// Grain-like noise: a fixed pseudo-random sequence in (−1, 1) of a bin's centre time.
    fn noise(t: f64) -> f64 {
        let x = (t * 1.0e4).round() * 12.9898;
        let v = (x.sin() * 43_758.545_3).fract();
        2.0 * v.abs() - 1.0
    }

    /// The closed form of docs/tools-in-soil.md §7.5: on (2, m) degrees of freedom the F tail
    /// is (1 + 2F/m)^(−m/2), so the p of the v/λ sinusoid is (1 − R²)^(m/2), m = n_eff − 3.
    #[test]
    fn p_value_is_the_closed_form_of_the_two_parameter_f_tail() {
        let w = 2.0 * std::f64::consts::PI * 10.0;
        let run = run_of(
            |t| 5.0 + (w * t).cos() + 2.0 * noise(t),
            |t| 5.0 - (w * t).cos() + 4.0 * noise(t),
        );
        for flank in [&run.left, &run.right] {
            let m = flank.effective_bins - 3.0;
            let closed = (1.0 - flank.r_squared).powf(m / 2.0);
            // Both sides are evaluated in f64; the incomplete beta agrees to ~1e-12 relative.
            assert!(
                (flank.p_value / closed - 1.0).abs() < 1e-9,
                "p {} vs closed form {closed} (R² {}, n_eff {})",
                flank.p_value,
                flank.r_squared,
                flank.effective_bins
            );
            assert!(flank.p_value > 0.0 && flank.p_value < 1.0);
        }
    }

    #[test]
    fn seed_mean_cancels_noise_of_opposite_sign_and_passes_figure8() {
        let w = 2.0 * std::f64::consts::PI * 10.0;
        let s = |t: f64| 5.0 + 3.0 * (w * t).cos();
        // Seed A carries +noise, seed B −noise (5 × the signal): the mean is the sinusoid.
        let a = run_of(
            |t| s(t) + 15.0 * noise(t),
            |t| 10.0 - s(t) + 15.0 * noise(t),
        );
        let b = run_of(
            |t| s(t) - 15.0 * noise(t),
            |t| 10.0 - s(t) - 15.0 * noise(t),
        );
        assert!(a.left.p_value > SIGNIFICANCE_LEVEL, "p {}", a.left.p_value);
        let m = seed_mean(&[&a, &b]).unwrap();
        assert_eq!(m.seeds, 2);
        assert_eq!(m.analysed_periods(), 4.0);
        // The mean is exact to round-off: R² = 1, p = 0, amplitude 3, phases 0 and 180°.
        assert!((m.left.r_squared - 1.0).abs() < 1e-12);
        assert!(m.left.p_value < 1e-12 && m.right.p_value < 1e-12);
        assert!((m.left.amplitude_pa - 3.0).abs() < 1e-9);
        assert!((m.phase_difference_deg.abs() - 180.0).abs() < 1e-6);
        assert!((m.left.mean_contact_fraction - 0.1).abs() < 1e-15);
        assert!(m.verdict().reproduced(), "{:?}", m.verdict());
    }

    #[test]
    fn figure8_verdict_rejects_in_phase_flanks_and_another_frequency() {
        let w = 2.0 * std::f64::consts::PI * 10.0;
        let in_phase = run_of(|t| (w * t).cos(), |t| (w * t).cos());
        let v = seed_mean(&[&in_phase]).unwrap().verdict();
        assert!(
            v.frequency_matches && v.significant && !v.anti_phase,
            "{v:?}"
        );
        // At 2 v/λ the v/λ sinusoid explains nothing (orthogonal over whole periods) and the
        // scan finds 2 f0, outside the resolution 1/T = f0/4.
        let double = run_of(|t| (2.0 * w * t).cos(), |t| -(2.0 * w * t).cos());
        let v = seed_mean(&[&double]).unwrap().verdict();
        assert!(!v.frequency_matches && !v.significant, "{v:?}");
    }

    #[test]
    fn effective_bins_discount_correlated_residuals() {
        let w = 2.0 * std::f64::consts::PI * 10.0;
        // A slow drift is a residual correlated from bin to bin: ρ₁ close to 1, few effective
        // bins (without the discount n_eff would be n = 64; a residual that is a smooth ramp
        // has ρ₁ = 1 − O(1/n), so n_eff = O(1), far below the bound 10); alternating residuals
        // (ρ₁ < 0) count as independent (n_eff = n).
        let drift = run_of(|t| (w * t).cos() + 40.0 * t, |t| (w * t).cos());
        assert!(
            drift.left.effective_bins < 10.0,
            "{}",
            drift.left.effective_bins
        );
        let alternating = run_of(
            |t| {
                let i = ((t - 0.05) * 160.0).floor() as i64;
                (w * t).cos() + if i % 2 == 0 { 0.5 } else { -0.5 }
            },
            |t| (w * t).cos(),
        );
        assert_eq!(alternating.left.effective_bins, 64.0);
    }

    #[test]
    fn sinusoid_fit_recovers_frequency_amplitude_and_phase() {
        let f = 5.0;
        let t: Vec<f64> = (0..400).map(|i| 0.1 + f64::from(i) * 5e-4).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 100.0 + 20.0 * (2.0 * std::f64::consts::PI * f * t - 0.7).cos())
            .collect();
        let fit = analyse_flank(&t, &y, &[], f);
        // 400 samples at 0.5 ms in 10 ms bins starting half a sample early (no sample on a
        // bin edge): 20 bins of 20 samples each.
        let (tb, yb) = bin_means(&t, &y, 0.1 - 2.5e-4, 0.01);
        assert_eq!(tb.len(), 20);
        assert!((tb[0] - (0.1 - 2.5e-4 + 0.005)).abs() < 1e-12);
        let mean0 = y[..20].iter().sum::<f64>() / 20.0;
        assert!((yb[0] - mean0).abs() < 1e-9);
        // Exact data: the fit is exact to round-off; the scan grid is 0.01 f.
        assert!((fit.dominant_frequency_hz - f).abs() < 0.011 * f);
        assert!((fit.amplitude_pa - 20.0).abs() < 1e-9);
        assert!((fit.mean_pa - 100.0).abs() < 1e-9);
        assert!((fit.phase_rad + 0.7).abs() < 1e-9);
    }
}
