//! The scale of the tool experiments (`docs/tools-in-soil.md` §3): bins, tools, runs, windows
//! and packing seeds of the wedge and swing runs. The built-in scales are the files
//! `src/study/presets/tools_*.toml` ([`super::presets`]); a user's file is read by
//! [`ToolPreset::from_file`] ([`super::tools_file`]).

use super::soil_bin::SoilBinSpec;

/// A scale of the wedge and swing experiments.
#[derive(Debug, Clone, PartialEq)]
pub struct ToolPreset {
    /// `quick`, `reference`, `paper` or a user file's `name`.
    pub name: String,
    /// Tool lengths × this (1 = the generated paper-size tools: 96 mm × 100 mm wedge faces).
    pub tool_scale: f64,
    /// Bin and soil (seed overwritten per packing seed).
    pub bin: SoilBinSpec,
    /// Depth of the wedge tip edge below the bed surface (m).
    pub tool_depth_m: f64,
    /// Distance from the bin's front wall to the wedge's back face at the start (m).
    pub start_clearance_m: f64,
    /// Largest overlap (fraction of the smaller radius) a tool run tolerates before it stops:
    /// 0.2 (the world's default) at Table 9 stiffness; 0.3 for the softened quick soil, where
    /// grains pinched between the tool and force chains reach 20 % (docs/tools-in-soil.md §3).
    pub max_overlap_fraction: f64,
    /// Tool speed along +x (m/s).
    pub speed_m_s: f64,
    /// Run length (s) and stable window (s).
    pub duration_s: f64,
    pub window_s: (f64, f64),
    /// Blocks for the block-averaged standard error.
    pub blocks: usize,
    /// Packing seeds (≥ 3).
    pub seeds: Vec<u64>,
    /// Wedge angles of the Figure 10 sweep (degrees).
    pub sweep_angles_deg: Vec<f64>,
    /// Bin length and width × this for the one larger-bin run (40°, first seed).
    pub larger_bin_factor: f64,
    /// Swinging body: body scale, bin, wave speed (m/s), duration (s), analysis start (s).
    pub body_scale: f64,
    pub swing_bin: SoilBinSpec,
    pub body_depth_m: f64,
    pub wave_speed_m_s: f64,
    pub swing_duration_s: f64,
    pub swing_analysis_start_s: f64,
    /// Lateral slip s of the swimming body: it advances at u = (1 − s) v (0: along its own
    /// track, 1: swinging in place).
    pub swing_slip: f64,
    /// Ramp-in time of the wave amplitude (s): smooth start from rest (0: impulsive).
    pub swing_ramp_s: f64,
    /// Wave amplitude over wavelength A/λ of the body (eq. (2): 30/120 = 0.25; the paper's
    /// range 0.25 ± 0.07).
    pub swing_amplitude_wavelength_ratio: f64,
}

impl ToolPreset {
    /// The bin spec for packing seed `seed`.
    pub fn bin_for_seed(&self, seed: u64) -> SoilBinSpec {
        SoilBinSpec {
            seed,
            ..self.bin.clone()
        }
    }
}
