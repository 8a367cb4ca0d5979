//! The three scales of the tool experiments (`docs/tools-in-soil.md` §3): `quick` (the report's
//! default, minutes on two cores), `reference` and `paper`. Every number here is a choice the
//! paper does not fix; the doc gives the reasons and the measured cost.

use super::soil_bin::SoilBinSpec;
use crate::{Result, SandfishError};

/// A scale of the wedge and swing experiments.
#[derive(Debug, Clone, PartialEq)]
pub struct ToolPreset {
    pub name: &'static str,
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
}

fn bin(length_m: f64, width_m: f64, bed_height_m: f64, k: f64, g_pa: f64) -> SoilBinSpec {
    SoilBinSpec {
        length_m,
        width_m,
        bed_height_m,
        coarse_grain_k: k,
        soil_shear_modulus_pa: g_pa,
        time_step_fraction: 0.25,
        seed: 1,
        settled_ke_per_mass_j_kg: 2e-5,
        min_settle_s: 0.06,
        max_settle_s: 0.25,
    }
}

impl ToolPreset {
    /// About 3–4 minutes on one core (measured: docs/tools-in-soil.md), six packing seeds: k = 3 grains (3–9 mm),
    /// Table 9 stiffness (G = 20 MPa), tools at 0.2 × paper size in a 140 × 70 mm bin (the
    /// 80 × 50 mm bin jammed the soil ahead of the tool against the far wall), 0.035 s runs at
    /// 0.5 m/s (window 0.01–0.035 s; the resistance still rises through it, and later grains
    /// pinched ahead of the tool pass the 30 % overlap guard). A pipeline check whose numbers are dominated by
    /// grain-scale noise, not a converged result.
    pub fn quick() -> Self {
        ToolPreset {
            name: "quick",
            tool_scale: 0.2,
            bin: bin(0.14, 0.07, 0.04, 3.0, 20e6),
            tool_depth_m: 0.018,
            start_clearance_m: 0.006,
            max_overlap_fraction: 0.3,
            speed_m_s: 0.5,
            duration_s: 0.035,
            window_s: (0.01, 0.035),
            blocks: 8,
            seeds: vec![1, 2, 3, 4, 5, 6],
            sweep_angles_deg: (2..=9).map(|i| f64::from(i) * 10.0).collect(),
            larger_bin_factor: 1.4,
            body_scale: 0.4,
            swing_bin: bin(0.09, 0.09, 0.03, 3.0, 20e6),
            body_depth_m: 0.015,
            wave_speed_m_s: 0.48,
            swing_duration_s: 0.25,
            swing_analysis_start_s: 0.05,
        }
    }

    /// Table 9 stiffness (G = 20 MPa), k = 3, tools at 0.3 × paper size, 0.1 s runs at
    /// 0.3 m/s (window 0.03–0.1 s), three seeds: ≈ 2.4 h on two cores (estimate from the
    /// measured cost per grain-step, docs/tools-in-soil.md).
    pub fn reference() -> Self {
        ToolPreset {
            name: "reference",
            tool_scale: 0.3,
            bin: bin(0.1, 0.07, 0.055, 3.0, 20e6),
            tool_depth_m: 0.026,
            start_clearance_m: 0.008,
            max_overlap_fraction: 0.2,
            speed_m_s: 0.3,
            duration_s: 0.1,
            window_s: (0.03, 0.1),
            blocks: 10,
            seeds: vec![1, 2, 3],
            sweep_angles_deg: (2..=9).map(|i| f64::from(i) * 10.0).collect(),
            larger_bin_factor: 1.4,
            body_scale: 0.6,
            swing_bin: bin(0.13, 0.07, 0.04, 3.0, 20e6),
            body_depth_m: 0.02,
            wave_speed_m_s: 0.36,
            swing_duration_s: 0.3,
            swing_analysis_start_s: 0.1,
        }
    }

    /// The paper's grains (k = 1, 1–3 mm), paper-size tools, the generated 0.4 × 0.2 m bin, the
    /// paper's window 0.1–0.3 s: weeks per run at the current engine speed.
    pub fn paper() -> Self {
        ToolPreset {
            name: "paper",
            tool_scale: 1.0,
            bin: bin(0.4, 0.2, 0.15, 1.0, 20e6),
            tool_depth_m: 0.075,
            start_clearance_m: 0.03,
            max_overlap_fraction: 0.2,
            speed_m_s: 0.2,
            duration_s: 0.4,
            window_s: (0.1, 0.3),
            blocks: 10,
            seeds: vec![1, 2, 3],
            sweep_angles_deg: (2..=9).map(|i| f64::from(i) * 10.0).collect(),
            larger_bin_factor: 1.25,
            body_scale: 1.0,
            swing_bin: bin(0.22, 0.12, 0.05, 1.0, 20e6),
            body_depth_m: 0.025,
            wave_speed_m_s: 0.3,
            swing_duration_s: 0.6,
            swing_analysis_start_s: 0.2,
        }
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
