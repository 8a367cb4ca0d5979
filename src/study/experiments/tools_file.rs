//! Tools experiment files (`experiment = "tools"`): the serde types of the file as written,
//! their range checks, and the parse into a [`ToolPreset`] that `sandfish tools --scenario`
//! runs. Every key, unit and allowed range: `docs/scenario-format.md`, "Experiment files".

use serde::Deserialize;
use std::path::Path;

use super::file_checks::{
    ExperimentKind, check_experiment_key, check_name, finite_non_negative, finite_positive,
    format_error, in_range, read,
};
use super::soil_bin::SoilBinSpec;
use super::tool_preset::ToolPreset;
use crate::{Result, SandfishError};

/// A tools experiment file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ToolsFile {
    experiment: String,
    name: String,
    #[serde(default)]
    description: String,
    seeds: Vec<u64>,
    max_overlap_fraction: f64,
    soil_bin: SoilBinSection,
    wedges: WedgesSection,
    swing: SwingSection,
}

/// `[soil_bin]` and `[swing.soil_bin]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SoilBinSection {
    length_m: f64,
    width_m: f64,
    bed_height_m: f64,
    coarse_grain_k: f64,
    soil_shear_modulus_pa: f64,
    surface_energy_j_m2: f64,
    time_step_fraction: f64,
    settled_ke_per_mass_j_kg: f64,
    min_settle_s: f64,
    max_settle_s: f64,
}

/// `[wedges]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct WedgesSection {
    tool_scale: f64,
    tool_depth_m: f64,
    start_clearance_m: f64,
    speed_m_s: f64,
    duration_s: f64,
    window_s: [f64; 2],
    blocks: usize,
    sweep_angles_deg: Vec<f64>,
    larger_bin_factor: f64,
}

/// `[swing]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct SwingSection {
    body_scale: f64,
    body_depth_m: f64,
    wave_speed_m_s: f64,
    duration_s: f64,
    analysis_start_s: f64,
    slip: f64,
    ramp_s: f64,
    amplitude_wavelength_ratio: f64,
    soil_bin: SoilBinSection,
}

/// Fewest packing seeds of a tools study: a mean, a seed-to-seed spread and a t interval need
/// at least three beds (docs/tools-in-soil.md §4).
pub const MIN_TOOL_SEEDS: usize = 3;
/// Most blocks of the block-averaged standard error.
pub const MAX_BLOCKS: usize = 1000;

fn validate_bin(path: &str, b: &SoilBinSection, seed: u64) -> Result<SoilBinSpec> {
    let f = |key: &str| format!("{path}.{key}");
    finite_positive(&f("length_m"), b.length_m)?;
    finite_positive(&f("width_m"), b.width_m)?;
    finite_positive(&f("bed_height_m"), b.bed_height_m)?;
    if !(b.coarse_grain_k.is_finite() && b.coarse_grain_k >= 1.0) {
        return Err(SandfishError::invalid(
            f("coarse_grain_k"),
            b.coarse_grain_k,
            "finite and >= 1 (1: the paper's 1/2/3 mm grains)",
        ));
    }
    finite_positive(&f("soil_shear_modulus_pa"), b.soil_shear_modulus_pa)?;
    finite_non_negative(&f("surface_energy_j_m2"), b.surface_energy_j_m2)?;
    in_range(
        &f("time_step_fraction"),
        b.time_step_fraction,
        0.0,
        1.0,
        true,
    )?;
    finite_positive(&f("settled_ke_per_mass_j_kg"), b.settled_ke_per_mass_j_kg)?;
    finite_non_negative(&f("min_settle_s"), b.min_settle_s)?;
    if !(b.max_settle_s.is_finite() && b.max_settle_s > b.min_settle_s) {
        return Err(SandfishError::invalid(
            f("max_settle_s"),
            b.max_settle_s,
            format!("finite and > {path}.min_settle_s = {}", b.min_settle_s),
        ));
    }
    let spec = SoilBinSpec {
        length_m: b.length_m,
        width_m: b.width_m,
        bed_height_m: b.bed_height_m,
        coarse_grain_k: b.coarse_grain_k,
        soil_shear_modulus_pa: b.soil_shear_modulus_pa,
        surface_energy_j_m2: b.surface_energy_j_m2,
        time_step_fraction: b.time_step_fraction,
        seed,
        settled_ke_per_mass_j_kg: b.settled_ke_per_mass_j_kg,
        min_settle_s: b.min_settle_s,
        max_settle_s: b.max_settle_s,
    };
    // The material and coarse-graining checks of the run itself.
    spec.soil_model()
        .map_err(|e| crate::engine::scenario::at(path, e))?;
    Ok(spec)
}

fn depth_below_surface(field: &str, depth: f64, bed_field: &str, bed: f64) -> Result<f64> {
    if depth.is_finite() && depth > 0.0 && depth < bed {
        Ok(depth)
    } else {
        Err(SandfishError::invalid(
            field,
            depth,
            format!("(0, {bed}) (inside the bed: {bed_field} = {bed})"),
        ))
    }
}

/// `seeds`: at least [`MIN_TOOL_SEEDS`], all distinct.
fn check_seeds(seeds: &[u64]) -> Result<()> {
    if seeds.len() < MIN_TOOL_SEEDS {
        return Err(SandfishError::invalid(
            "seeds",
            format!("{seeds:?}"),
            format!("at least {MIN_TOOL_SEEDS} packing seeds"),
        ));
    }
    if (1..seeds.len()).any(|i| seeds[..i].contains(&seeds[i])) {
        return Err(SandfishError::invalid(
            "seeds",
            format!("{seeds:?}"),
            "distinct seeds (a repeated seed repeats its bed)",
        ));
    }
    Ok(())
}

/// `max_overlap_fraction`: in (0, 1).
fn check_overlap_limit(file: &ToolsFile) -> Result<()> {
    // Above 1 the spheres' centres could pass each other.
    if !(file.max_overlap_fraction.is_finite()
        && file.max_overlap_fraction > 0.0
        && file.max_overlap_fraction < 1.0)
    {
        return Err(SandfishError::invalid(
            "max_overlap_fraction",
            file.max_overlap_fraction,
            "(0, 1)",
        ));
    }
    Ok(())
}

/// `[wedges]`: the tool inside the bed of height `bed_height_m`, a window inside the run,
/// a sweep in [20, 90] degrees that holds 40.
fn check_wedges(w: &WedgesSection, bed_height_m: f64) -> Result<()> {
    finite_positive("wedges.tool_scale", w.tool_scale)?;
    depth_below_surface(
        "wedges.tool_depth_m",
        w.tool_depth_m,
        "soil_bin.bed_height_m",
        bed_height_m,
    )?;
    finite_non_negative("wedges.start_clearance_m", w.start_clearance_m)?;
    finite_positive("wedges.speed_m_s", w.speed_m_s)?;
    finite_positive("wedges.duration_s", w.duration_s)?;
    let [t0, t1] = w.window_s;
    if !(t0.is_finite() && t1.is_finite() && 0.0 <= t0 && t0 < t1 && t1 <= w.duration_s) {
        return Err(SandfishError::invalid(
            "wedges.window_s",
            format!("{:?}", w.window_s),
            format!(
                "[start, end] with 0 <= start < end <= wedges.duration_s = {}",
                w.duration_s
            ),
        ));
    }
    if !(3..=MAX_BLOCKS).contains(&w.blocks) {
        return Err(SandfishError::invalid(
            "wedges.blocks",
            w.blocks,
            format!("3 to {MAX_BLOCKS} (the drift line needs 3)"),
        ));
    }
    for (i, &a) in w.sweep_angles_deg.iter().enumerate() {
        in_range(
            &format!("wedges.sweep_angles_deg[{i}]"),
            a,
            20.0,
            90.0,
            false,
        )?;
    }
    if !w.sweep_angles_deg.contains(&40.0) {
        return Err(SandfishError::invalid(
            "wedges.sweep_angles_deg",
            format!("{:?}", w.sweep_angles_deg),
            "angles in [20, 90] including 40 (the normalisation of Figure 10)",
        ));
    }
    if !(w.larger_bin_factor.is_finite() && w.larger_bin_factor >= 1.0) {
        return Err(SandfishError::invalid(
            "wedges.larger_bin_factor",
            w.larger_bin_factor,
            "finite and >= 1",
        ));
    }

    Ok(())
}

/// `[swing]` (its bin checked apart): the body inside the bed of height `bed_height_m`, the
/// analysis after the ramp, slip in [0, 1], A/λ in (0, 0.5].
fn check_swing(s: &SwingSection, bed_height_m: f64) -> Result<()> {
    finite_positive("swing.body_scale", s.body_scale)?;
    depth_below_surface(
        "swing.body_depth_m",
        s.body_depth_m,
        "swing.soil_bin.bed_height_m",
        bed_height_m,
    )?;
    finite_positive("swing.wave_speed_m_s", s.wave_speed_m_s)?;
    finite_positive("swing.duration_s", s.duration_s)?;
    if !(s.analysis_start_s.is_finite()
        && s.analysis_start_s >= 0.0
        && s.analysis_start_s < s.duration_s)
    {
        return Err(SandfishError::invalid(
            "swing.analysis_start_s",
            s.analysis_start_s,
            format!("[0, swing.duration_s = {})", s.duration_s),
        ));
    }

    if !(s.slip.is_finite() && (0.0..=1.0).contains(&s.slip)) {
        return Err(SandfishError::invalid(
            "swing.slip",
            s.slip,
            "[0, 1] (advance speed (1 − slip) × wave speed)",
        ));
    }
    if !(s.ramp_s.is_finite() && s.ramp_s >= 0.0 && s.ramp_s <= s.analysis_start_s) {
        return Err(SandfishError::invalid(
            "swing.ramp_s",
            s.ramp_s,
            format!(
                "[0, swing.analysis_start_s = {}] (the analysis starts after the ramp)",
                s.analysis_start_s
            ),
        ));
    }
    if !(s.amplitude_wavelength_ratio.is_finite()
        && s.amplitude_wavelength_ratio > 0.0
        && s.amplitude_wavelength_ratio <= 0.5)
    {
        return Err(SandfishError::invalid(
            "swing.amplitude_wavelength_ratio",
            s.amplitude_wavelength_ratio,
            "(0, 0.5] (the paper: 0.25 ± 0.07)",
        ));
    }

    Ok(())
}

fn validate_tools(file: ToolsFile) -> Result<ToolPreset> {
    check_experiment_key(&file.experiment, ExperimentKind::Tools)?;
    check_name(&file.name)?;
    check_seeds(&file.seeds)?;
    check_overlap_limit(&file)?;
    let seeds = file.seeds;
    let bin = validate_bin("soil_bin", &file.soil_bin, seeds[0])?;
    let w = &file.wedges;
    check_wedges(w, bin.bed_height_m)?;
    let s = &file.swing;
    let swing_bin = validate_bin("swing.soil_bin", &s.soil_bin, seeds[0])?;
    check_swing(s, swing_bin.bed_height_m)?;
    let [t0, t1] = w.window_s;

    Ok(ToolPreset {
        name: file.name,
        tool_scale: w.tool_scale,
        bin,
        tool_depth_m: w.tool_depth_m,
        start_clearance_m: w.start_clearance_m,
        max_overlap_fraction: file.max_overlap_fraction,
        speed_m_s: w.speed_m_s,
        duration_s: w.duration_s,
        window_s: (t0, t1),
        blocks: w.blocks,
        seeds,
        sweep_angles_deg: w.sweep_angles_deg.clone(),
        larger_bin_factor: w.larger_bin_factor,
        body_scale: s.body_scale,
        swing_bin,
        body_depth_m: s.body_depth_m,
        wave_speed_m_s: s.wave_speed_m_s,
        swing_duration_s: s.duration_s,
        swing_analysis_start_s: s.analysis_start_s,
        swing_slip: s.slip,
        swing_ramp_s: s.ramp_s,
        swing_amplitude_wavelength_ratio: s.amplitude_wavelength_ratio,
    })
}

impl ToolPreset {
    /// Parses and validates a tools experiment file's text; `name` labels errors. The bins'
    /// `seed` is the first packing seed (every run overwrites it with its own seed).
    pub fn from_toml_str(text: &str, name: &str) -> Result<Self> {
        let file: ToolsFile = toml::from_str(text).map_err(|e| format_error(name, e))?;
        validate_tools(file)
    }

    /// Reads, parses and validates the tools experiment file at `path`.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_toml_str(&read(path)?, &path.display().to_string())
    }

    /// A few lines for `sandfish check`: bins, tools, run, window, seeds.
    pub fn summary(&self) -> String {
        let b = &self.bin;
        let s = &self.swing_bin;
        format!(
            "tools experiment `{}`\n\
             soil bin: {} × {} m, bed {} m, k = {}, G = {} Pa, step {} × Rayleigh\n\
             wedges: scale {}, tip {} m deep, {} m/s for {} s, window {:?} s, {} blocks, angles {:?}°\n\
             swing: body scale {}, {} m deep, wave {} m/s (A/λ {}, slip {}, ramp {} s) for {} s (averages from {} s), bin {} × {} m, bed {} m\n\
             seeds {:?}, overlap limit {} of the smaller radius\n",
            self.name,
            b.length_m,
            b.width_m,
            b.bed_height_m,
            b.coarse_grain_k,
            b.soil_shear_modulus_pa,
            b.time_step_fraction,
            self.tool_scale,
            self.tool_depth_m,
            self.speed_m_s,
            self.duration_s,
            self.window_s,
            self.blocks,
            self.sweep_angles_deg,
            self.body_scale,
            self.body_depth_m,
            self.wave_speed_m_s,
            self.swing_amplitude_wavelength_ratio,
            self.swing_slip,
            self.swing_ramp_s,
            self.swing_duration_s,
            self.swing_analysis_start_s,
            s.length_m,
            s.width_m,
            s.bed_height_m,
            self.seeds,
            self.max_overlap_fraction
        )
    }
}
