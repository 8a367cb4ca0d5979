//! The built-in scales of the repose and tools experiments: the files `src/study/presets/*.toml`,
//! embedded with `include_str!`, so the file a user copies and edits is the same text the report
//! runs ([`ReposePreset::quick`] is the parse of `repose_quick.toml`, and so on). The tool scales
//! are described in `docs/tools-in-soil.md` §3, the repose scales in `docs/repose.md`, "Scales";
//! every number is a choice the paper does not fix.

use super::repose_file::ReposeExperiment;
use super::repose_params::ReposePreset;
pub use super::tool_preset::ToolPreset;
use crate::{Result, SandfishError};

/// `src/study/presets/repose_quick.toml`, the text of [`ReposePreset::quick`].
pub const REPOSE_QUICK_TOML: &str = include_str!("../presets/repose_quick.toml");
/// `src/study/presets/repose_reference.toml`.
pub const REPOSE_REFERENCE_TOML: &str = include_str!("../presets/repose_reference.toml");
/// `src/study/presets/repose_paper.toml`.
pub const REPOSE_PAPER_TOML: &str = include_str!("../presets/repose_paper.toml");
/// `src/study/presets/tools_quick.toml`, the text of [`ToolPreset::quick`].
pub const TOOLS_QUICK_TOML: &str = include_str!("../presets/tools_quick.toml");
/// `src/study/presets/tools_reference.toml`.
pub const TOOLS_REFERENCE_TOML: &str = include_str!("../presets/tools_reference.toml");
/// `src/study/presets/tools_paper.toml`.
pub const TOOLS_PAPER_TOML: &str = include_str!("../presets/tools_paper.toml");

/// Every embedded experiment file: (path relative to the crate root, text).
pub const EMBEDDED_EXPERIMENT_FILES: [(&str, &str); 6] = [
    ("src/study/presets/repose_quick.toml", REPOSE_QUICK_TOML),
    (
        "src/study/presets/repose_reference.toml",
        REPOSE_REFERENCE_TOML,
    ),
    ("src/study/presets/repose_paper.toml", REPOSE_PAPER_TOML),
    ("src/study/presets/tools_quick.toml", TOOLS_QUICK_TOML),
    (
        "src/study/presets/tools_reference.toml",
        TOOLS_REFERENCE_TOML,
    ),
    ("src/study/presets/tools_paper.toml", TOOLS_PAPER_TOML),
];

/// The embedded repose file of a built-in scale. Each embedded file is parsed by
/// `tests/experiment_scenarios.rs`, so a failure here is a broken build, not bad user input.
fn embedded_repose(text: &str) -> ReposeExperiment {
    ReposeExperiment::from_toml_str(text, "embedded repose experiment file")
        .expect("embedded repose files parse (tests/experiment_scenarios.rs)")
}

/// The embedded tools file of a built-in scale (parsed by `tests/experiment_scenarios.rs`).
fn embedded_tools(text: &str) -> ToolPreset {
    ToolPreset::from_toml_str(text, "embedded tools experiment file")
        .expect("embedded tools files parse (tests/experiment_scenarios.rs)")
}

impl ReposePreset {
    /// Looks a preset up by name.
    pub fn by_name(name: &str) -> Result<Self> {
        match name {
            "quick" => Ok(Self::quick()),
            "reference" => Ok(Self::reference()),
            "paper" => Ok(Self::paper()),
            _ => Err(SandfishError::invalid(
                "repose.scale",
                name,
                "quick, reference or paper",
            )),
        }
    }

    /// `quick`: k = 2.5 (2.5/5/7.5 mm spheres, ≈ 680 of them), step at 0.4 of the stability
    /// bound (at 0.8 small caged spheres spin up; docs/repose.md), 4 measurement sectors. k = 3
    /// (≈ 390 spheres, 5 grains across the tube) was too coarse: without cohesion the Table 9
    /// column stood and PB run 8 spread to a 2-grain layer (docs/repose.md, "Scales"). The parse of
    /// `src/study/presets/repose_quick.toml`.
    pub fn quick() -> Self {
        embedded_repose(REPOSE_QUICK_TOML).preset
    }

    /// `reference`: k = 1.1 (1.1/2.2/3.3 mm), step at 0.5 of the stability bound (the k = 1.15
    /// variant: validation/repose_reference/scenario.toml).
    /// The parse of `src/study/presets/repose_reference.toml`.
    pub fn reference() -> Self {
        embedded_repose(REPOSE_REFERENCE_TOML).preset
    }

    /// `paper`: the paper's 1/2/3 mm spheres (10 625) and its step, 10 % of Rayleigh. The
    /// parse of `src/study/presets/repose_paper.toml`.
    pub fn paper() -> Self {
        embedded_repose(REPOSE_PAPER_TOML).preset
    }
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
}
