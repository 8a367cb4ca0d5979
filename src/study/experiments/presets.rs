//! The three scales of the tool experiments (`docs/tools-in-soil.md` §3): `quick` (the report's
//! default, minutes on two cores), `reference` and `paper`. Their numbers live in
//! `src/study/presets/tools_*.toml` (embedded; parsed by
//! [`ToolPreset::from_toml_str`] in [`super::experiment_files`]). Every number is a choice the
//! paper does not fix; the doc gives the reasons and the measured cost.

use super::experiment_files::{
    TOOLS_PAPER_TOML, TOOLS_QUICK_TOML, TOOLS_REFERENCE_TOML, embedded_tools,
};
use super::soil_bin::SoilBinSpec;
use crate::{Result, SandfishError};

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
    /// About 3–5 minutes (measured: docs/tools-in-soil.md), six packing seeds: k = 3 grains
    /// (3–9 mm), Table 9 stiffness (G = 20 MPa), tools at 0.2 × paper size in a 140 × 70 mm bin
    /// (the 80 × 50 mm bin jammed the soil ahead of the tool against the far wall), 0.035 s runs
    /// at 0.5 m/s (window 0.01–0.035 s; the resistance still rises through it). A pipeline check
    /// whose numbers are dominated by grain-scale noise, not a converged result. The parse of
    /// `src/study/presets/tools_quick.toml`.
    pub fn quick() -> Self {
        embedded_tools(TOOLS_QUICK_TOML)
    }

    /// Table 9 stiffness (G = 20 MPa), k = 3, tools at 0.3 × paper size, 0.1 s runs at
    /// 0.3 m/s (window 0.03–0.1 s), three seeds: ≈ 10–15 min per tool set on one core (estimate
    /// after the triangle-grid fix, docs/tools-in-soil.md §10; not run). The parse of
    /// `src/study/presets/tools_reference.toml`.
    pub fn reference() -> Self {
        embedded_tools(TOOLS_REFERENCE_TOML)
    }

    /// The paper's grains (k = 1, 1–3 mm), paper-size tools, the generated 0.4 × 0.2 m bin, the
    /// paper's window 0.1–0.3 s: weeks per run at the current engine speed. The parse of
    /// `src/study/presets/tools_paper.toml`.
    pub fn paper() -> Self {
        embedded_tools(TOOLS_PAPER_TOML)
    }

    /// `quick`, `reference` or `paper`.
    pub fn by_name(name: &str) -> Result<Self> {
        match name {
            "quick" => Ok(Self::quick()),
            "reference" => Ok(Self::reference()),
            "paper" => Ok(Self::paper()),
            other => Err(SandfishError::invalid(
                "preset",
                other,
                "quick, reference or paper",
            )),
        }
    }

    /// The bin spec for packing seed `seed`.
    pub fn bin_for_seed(&self, seed: u64) -> SoilBinSpec {
        SoilBinSpec {
            seed,
            ..self.bin.clone()
        }
    }
}
