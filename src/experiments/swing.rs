//! The swinging sandfish body (Figure 8, `docs/tools-in-soil.md` §7): the body of
//! `shapes::sandfish_body` buried in the bed, deformed by the travelling wave of eq. (1); the
//! lateral pressure on its left (−y) and right (+y) flanks over time, its dominant frequency,
//! the phase between the flanks, the amplitude and the contact-area fraction over a cycle.

use nalgebra::{Matrix3, Vector3};

use super::presets::ToolPreset;
use super::soil_bin::{SettledBed, SoilModel};
use super::tool_run::{ToolRunSpec, VtkOutput, run_tool};
use crate::Result;
use crate::geometry::motion::{Motion, TravellingWave};
use crate::geometry::shapes::sandfish_body::{SandfishBodyParams, sandfish_body};

/// Length of the analysed front flank segment, in wavelengths (the phase span of its
/// sections is 360° × this).
pub const FLANK_SEGMENT_WAVELENGTHS: f64 = 0.25;

/// Flank pressures of one swing run and their periodicity analysis.
#[derive(Debug, Clone)]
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
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankFit {
    /// Frequency maximising the explained variance of a + b cos 2πft + c sin 2πft (Hz).
    pub dominant_frequency_hz: f64,
    /// At v/λ: mean (Pa), amplitude √(b² + c²) (Pa), phase atan2(−c, b) (rad), R² of the fit.
    pub mean_pa: f64,
    pub amplitude_pa: f64,
    pub phase_rad: f64,
    pub r_squared: f64,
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
    FlankFit {
        dominant_frequency_hz: best.0,
        mean_pa: a,
        amplitude_pa: (b * b + c * c).sqrt(),
        phase_rad: (-c).atan2(b),
        r_squared: r2,
        mean_contact_fraction: contact.iter().sum::<f64>() / contact.len().max(1) as f64,
    }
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

/// Swim the body through `bed` by eq. (1): the wave runs along the body at v, each section
/// moves laterally by it (amplitude ramped in over `swing_ramp_s`), and the body advances at
/// u = (1 − slip) v; centred in the bin half-way through the run, at the preset's depth.
pub fn run_swing(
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
    let spec = ToolRunSpec {
        start_offset_m: Vector3::new(
            // Centred in the bin half-way through the run: the head starts u T/2 behind the
            // centred position.
            0.5 * (bed.length_m + params.body_length_m
                - wave.advance_speed_m_s * preset.swing_duration_s),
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
    };
    let rec = run_tool(bed, model, &body, &spec, progress)?;
    // Flanks from the body-frame normals: left n_y < −0.5, right n_y > 0.5 (top and bottom have
    // n ≈ ±z), on the front λ/4 of the body (head cheeks and neck, centroid x > −λ/4; the tip
    // is at x = 0). Why not the whole flank: along a body of 1/0.7 wavelengths the sections'
    // phases kx₀ span 515°, so the pushing and the retreating parts of one flank cancel in its
    // total; over λ/4 they span 90° and the segment pushes and retreats as one, like the cheeks
    // of the paper's §3.2.3 (docs/tools-in-soil.md §7).
    let nt = body.triangles().len();
    let front = |t: usize| {
        let [a, b, c] = body.triangle_vertices(t);
        (a.x + b.x + c.x) / 3.0 > -FLANK_SEGMENT_WAVELENGTHS * params.wavelength_m
    };
    let side = |t: usize| body.normal(t).y;
    let left: Vec<usize> = (0..nt).filter(|&t| front(t) && side(t) < -0.5).collect();
    let right: Vec<usize> = (0..nt).filter(|&t| front(t) && side(t) > 0.5).collect();
    let area = |set: &[usize]| set.iter().map(|&t| body.triangle_area(t)).sum::<f64>();
    let (a_left, a_right) = (area(&left), area(&right));
    let mut samples = Vec::new();
    let mut contact_fraction = Vec::new();
    for (row, &t) in rec.triangle_forces.iter().zip(&rec.triangle_times_s) {
        // Soil pushing on the left flank pushes the body towards +y: lateral pressure F_y/A.
        let p_left: f64 = left.iter().map(|&i| row[i].y).sum::<f64>() / a_left;
        let p_right: f64 = -right.iter().map(|&i| row[i].y).sum::<f64>() / a_right;
        let touched = |set: &[usize], a: f64| {
            set.iter()
                .filter(|&&i| row[i] != Vector3::zeros())
                .map(|&i| body.triangle_area(i))
                .sum::<f64>()
                / a
        };
        samples.push((t, p_left, p_right));
        contact_fraction.push((touched(&left, a_left), touched(&right, a_right)));
    }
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
    let mut dphi = (right_fit.phase_rad - left_fit.phase_rad).to_degrees();
    while dphi > 180.0 {
        dphi -= 360.0;
    }
    while dphi <= -180.0 {
        dphi += 360.0;
    }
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

#[cfg(test)]
mod tests {
    use super::*;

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
