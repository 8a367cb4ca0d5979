//! Experiment scenario files: the TOML files in `src/study/presets/` that hold
//! every number of the repose and tools presets. The built-in presets are these files, embedded
//! with `include_str!` ([`ReposePreset::quick`] is the parse of `repose_quick.toml`, and so on),
//! so the file a user copies and edits is the same text the report runs. Every key, unit and
//! allowed range: `docs/scenario-format.md`, "Experiment files"; tests:
//! `tests/experiment_scenarios.rs`.
//!
//! A file says which experiment it describes with its top-level `experiment` key (`"repose"` or
//! `"tools"`; a world scenario for `sandfish run` has none, [`experiment_kind`]). Parsing follows
//! `src/scenario/`: plain serde types with `deny_unknown_fields`, then range checks whose errors
//! name the TOML path (`apparatus.lift_speed_m_s`), the value and the allowed range. Never a panic.

use crate::engine::contact::JkrFrictionLoad;
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use serde::Deserialize;
use std::path::Path;

use super::presets::ToolPreset;
use super::repose::{
    MIN_SETTLE_S, ReposeFactors, ReposeJkr, ReposePreset, ReposeRun, RestMeasure,
    STEADY_TOP_TOLERANCE_RADII, TimeStepRule,
};
use super::soil_bin::SoilBinSpec;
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

/// The experiment an experiment file describes (its `experiment` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExperimentKind {
    /// `experiment = "repose"`: the lifting-cylinder test ([`ReposeExperiment`]).
    Repose,
    /// `experiment = "tools"`: wedges and swinging body in a soil bin ([`ToolPreset`]).
    Tools,
}

impl ExperimentKind {
    /// The value of the `experiment` key.
    pub fn key(self) -> &'static str {
        match self {
            ExperimentKind::Repose => "repose",
            ExperimentKind::Tools => "tools",
        }
    }

    /// The commands that run a file of this kind.
    pub fn commands(self) -> &'static str {
        match self {
            ExperimentKind::Repose => {
                "`sandfish repose --scenario FILE` (one run) or `sandfish calibrate --scenario FILE` (the 46 design runs)"
            }
            ExperimentKind::Tools => "`sandfish tools --scenario FILE`",
        }
    }
}

fn format_error(name: &str, e: impl std::fmt::Display) -> SandfishError {
    SandfishError::Format {
        path: name.to_string(),
        message: e.to_string().trim_end().to_string(),
    }
}

/// The experiment a TOML text describes: `None` for a file without a top-level `experiment`
/// key (a world scenario, `src/scenario/`), an error for a text that is not TOML or names an
/// unknown experiment. `name` labels errors (the file's path).
pub fn experiment_kind(text: &str, name: &str) -> Result<Option<ExperimentKind>> {
    let table: toml::Table = toml::from_str(text).map_err(|e| format_error(name, e))?;
    match table.get("experiment") {
        None => Ok(None),
        Some(toml::Value::String(s)) if s == "repose" => Ok(Some(ExperimentKind::Repose)),
        Some(toml::Value::String(s)) if s == "tools" => Ok(Some(ExperimentKind::Tools)),
        Some(other) => Err(SandfishError::invalid(
            "experiment",
            other,
            "\"repose\" or \"tools\"",
        )),
    }
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))
}

// ---------------------------------------------------------------------------------------------
// Range checks: each returns the value or an error naming the TOML path, value and range.

fn finite_positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and > 0"))
    }
}

fn finite_non_negative(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and >= 0"))
    }
}

/// `lo < v <= hi` (`lo_open`) or `lo <= v <= hi`.
fn in_range(field: &str, v: f64, lo: f64, hi: f64, lo_open: bool) -> Result<f64> {
    let ok = v.is_finite() && v <= hi && if lo_open { v > lo } else { v >= lo };
    if ok {
        Ok(v)
    } else {
        let open = if lo_open { "(" } else { "[" };
        Err(SandfishError::invalid(
            field,
            v,
            format!("{open}{lo}, {hi}]"),
        ))
    }
}

fn check_experiment_key(found: &str, expected: ExperimentKind) -> Result<()> {
    if found == expected.key() {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            "experiment",
            format!("\"{found}\""),
            format!("\"{}\"", expected.key()),
        ))
    }
}

fn check_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    if ok {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            "name",
            format!("\"{name}\""),
            "a non-empty name of letters, digits, '_', '-' and '.' (it labels output files)",
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// Repose files.

/// A repose experiment file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReposeFile {
    experiment: String,
    name: String,
    #[serde(default)]
    description: String,
    seed: u64,
    factors: ReposeFactorsSection,
    grains: GrainsSection,
    apparatus: ApparatusSection,
    time_step: ReposeTimeStepSection,
    criteria: CriteriaSection,
    measurement: MeasurementSection,
}

/// `[factors]`: Table 4's factors A–K in SI units.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReposeFactorsSection {
    poisson_ratio: f64,
    density_kg_m3: f64,
    shear_modulus_pa: f64,
    restitution_pp: f64,
    static_friction_pp: f64,
    rolling_friction_pp: f64,
    restitution_pw: f64,
    static_friction_pw: f64,
    rolling_friction_pw: f64,
    surface_energy_j_m2: f64,
}

/// `[grains]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct GrainsSection {
    coarse_grain_k: f64,
    fill_packing_fraction: f64,
    /// `constraint` (default), `explicit_torque`, `relative_spin`, `rvd`, `relative_spin_spring`,
    /// `rvd_spring` or `liggghts_epsd2`.
    #[serde(default)]
    rolling_resistance: RollingResistance,
    /// `none` (default) or `marshall`.
    #[serde(default)]
    twisting_resistance: TwistingResistance,
    /// `jkr_edem` (default) or `jkr_hysteretic`.
    #[serde(default)]
    jkr_model: ReposeJkr,
    /// `thornton` (default: F_JKR + 2F_c) or `net` (max(F_JKR, 0)).
    #[serde(default)]
    jkr_friction_load: JkrFrictionLoad,
}

/// `[apparatus]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ApparatusSection {
    cylinder_radius_m: f64,
    fill_height_m: f64,
    cylinder_headroom_m: f64,
    cylinder_faces: usize,
    lift_speed_m_s: f64,
}

/// `[time_step]`: exactly one of the two fractions.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReposeTimeStepSection {
    #[serde(default)]
    stability_fraction: Option<f64>,
    #[serde(default)]
    rayleigh_fraction: Option<f64>,
    max_impact_velocity_m_s: f64,
}

/// `[criteria]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct CriteriaSection {
    settle_rms_speed_m_s: f64,
    settle_max_s: f64,
    rest_rms_speed_m_s: f64,
    /// `kinetic_energy` (default), `translational`, `fastest_grain` or `steady_angle`.
    #[serde(default)]
    rest_measure: RestMeasure,
    /// `steady_angle`: largest change of each sector's angle over the window (degrees; default 0.1).
    #[serde(default = "default_rest_angle_tolerance_deg")]
    rest_angle_tolerance_deg: f64,
    /// `steady_angle`: the window (s; default 0.05).
    #[serde(default = "default_rest_window_s")]
    rest_window_s: f64,
    rest_max_s: f64,
    check_interval_s: f64,
}

fn default_rest_angle_tolerance_deg() -> f64 {
    0.1
}

fn default_rest_window_s() -> f64 {
    0.05
}

/// `[measurement]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasurementSection {
    sectors: usize,
}

/// Most faces of the lifting tube: one plane per face is tested against every sphere every
/// step, so beyond this the tube costs more than the grains (a typo is likelier).
pub const MAX_CYLINDER_FACES: usize = 360;
/// Most azimuth sectors of the angle measurement.
pub const MAX_SECTORS: usize = 64;

/// A validated repose experiment file: the scale preset, the parameter set and the packing seed
/// that `sandfish repose --scenario` runs (`sandfish calibrate --scenario` uses the preset only).
#[derive(Debug, Clone, PartialEq)]
pub struct ReposeExperiment {
    /// Free text from the file.
    pub description: String,
    /// Apparatus, grains, time step, criteria, measurement.
    pub preset: ReposePreset,
    /// The soil parameter set of `[factors]`.
    pub factors: ReposeFactors,
    /// Packing seed of the fill.
    pub seed: u64,
}

fn validate_factors(f: &ReposeFactorsSection) -> Result<ReposeFactors> {
    // Table 4's level +1 of A is 0.5, run at POISSON_RATIO_CAP (docs/paper-discrepancies.md).
    if !(f.poisson_ratio.is_finite() && f.poisson_ratio > -1.0 && f.poisson_ratio <= 0.5) {
        return Err(SandfishError::invalid(
            "factors.poisson_ratio",
            f.poisson_ratio,
            "(-1, 0.5] (0.5 is run at 0.499)",
        ));
    }
    finite_positive("factors.density_kg_m3", f.density_kg_m3)?;
    finite_positive("factors.shear_modulus_pa", f.shear_modulus_pa)?;
    in_range("factors.restitution_pp", f.restitution_pp, 0.0, 1.0, true)?;
    finite_non_negative("factors.static_friction_pp", f.static_friction_pp)?;
    finite_non_negative("factors.rolling_friction_pp", f.rolling_friction_pp)?;
    in_range("factors.restitution_pw", f.restitution_pw, 0.0, 1.0, true)?;
    finite_non_negative("factors.static_friction_pw", f.static_friction_pw)?;
    finite_non_negative("factors.rolling_friction_pw", f.rolling_friction_pw)?;
    finite_non_negative("factors.surface_energy_j_m2", f.surface_energy_j_m2)?;
    let factors = ReposeFactors {
        poisson_ratio: f.poisson_ratio,
        density_kg_m3: f.density_kg_m3,
        shear_modulus_pa: f.shear_modulus_pa,
        restitution_pp: f.restitution_pp,
        static_friction_pp: f.static_friction_pp,
        rolling_friction_pp: f.rolling_friction_pp,
        restitution_pw: f.restitution_pw,
        static_friction_pw: f.static_friction_pw,
        rolling_friction_pw: f.rolling_friction_pw,
        surface_energy_j_m2: f.surface_energy_j_m2,
    };
    // The material model's own checks, so `check` refuses what `run_repose` would.
    factors
        .soil()
        .map_err(|e| crate::engine::scenario::at("factors", e))?;
    Ok(factors)
}

fn validate_repose(file: ReposeFile) -> Result<ReposeExperiment> {
    check_experiment_key(&file.experiment, ExperimentKind::Repose)?;
    check_name(&file.name)?;
    let factors = validate_factors(&file.factors)?;

    let g = &file.grains;
    if !(g.coarse_grain_k.is_finite() && g.coarse_grain_k >= 1.0) {
        return Err(SandfishError::invalid(
            "grains.coarse_grain_k",
            g.coarse_grain_k,
            "finite and >= 1 (1: the paper's 1/2/3 mm grains)",
        ));
    }
    // The factory's random sequential addition reaches at most about 0.40 for this mixture.
    in_range(
        "grains.fill_packing_fraction",
        g.fill_packing_fraction,
        0.0,
        0.4,
        true,
    )?;

    let a = &file.apparatus;
    // The fill region is 0.1 mm inside the faces (run_repose).
    if !(a.cylinder_radius_m.is_finite() && a.cylinder_radius_m > 1e-4) {
        return Err(SandfishError::invalid(
            "apparatus.cylinder_radius_m",
            a.cylinder_radius_m,
            "finite and > 1e-4",
        ));
    }
    finite_positive("apparatus.fill_height_m", a.fill_height_m)?;
    finite_non_negative("apparatus.cylinder_headroom_m", a.cylinder_headroom_m)?;
    if !(8..=MAX_CYLINDER_FACES).contains(&a.cylinder_faces) {
        return Err(SandfishError::invalid(
            "apparatus.cylinder_faces",
            a.cylinder_faces,
            format!("8 to {MAX_CYLINDER_FACES}"),
        ));
    }
    finite_positive("apparatus.lift_speed_m_s", a.lift_speed_m_s)?;

    let t = &file.time_step;
    let time_step = match (t.stability_fraction, t.rayleigh_fraction) {
        (Some(x), None) => TimeStepRule::StabilityFraction(in_range(
            "time_step.stability_fraction",
            x,
            0.0,
            1.0,
            true,
        )?),
        (None, Some(x)) => TimeStepRule::RayleighFraction(in_range(
            "time_step.rayleigh_fraction",
            x,
            0.0,
            1.0,
            true,
        )?),
        (s, r) => {
            return Err(SandfishError::invalid(
                "time_step",
                format!("stability_fraction = {s:?}, rayleigh_fraction = {r:?}"),
                "exactly one of stability_fraction and rayleigh_fraction",
            ));
        }
    };
    finite_positive(
        "time_step.max_impact_velocity_m_s",
        t.max_impact_velocity_m_s,
    )?;

    let c = &file.criteria;
    finite_positive("criteria.settle_rms_speed_m_s", c.settle_rms_speed_m_s)?;
    if !(c.settle_max_s.is_finite() && c.settle_max_s > MIN_SETTLE_S) {
        return Err(SandfishError::invalid(
            "criteria.settle_max_s",
            c.settle_max_s,
            format!("finite and > {MIN_SETTLE_S} (the shortest settling run_repose allows)"),
        ));
    }
    finite_positive("criteria.rest_rms_speed_m_s", c.rest_rms_speed_m_s)?;
    finite_positive("criteria.rest_max_s", c.rest_max_s)?;
    let shortest = c.settle_max_s.min(c.rest_max_s);
    if !(c.check_interval_s.is_finite()
        && c.check_interval_s > 0.0
        && c.check_interval_s <= shortest)
    {
        return Err(SandfishError::invalid(
            "criteria.check_interval_s",
            c.check_interval_s,
            format!("(0, {shortest}] (at most criteria.settle_max_s and criteria.rest_max_s)"),
        ));
    }

    if c.rest_measure.watches_shape() {
        finite_positive(
            "criteria.rest_angle_tolerance_deg",
            c.rest_angle_tolerance_deg,
        )?;
        // The first check is one interval after the lift, so a window can hold at most the
        // checks of rest_max_s - check_interval_s.
        let longest = c.rest_max_s - c.check_interval_s;
        if !(c.rest_window_s.is_finite()
            && c.rest_window_s >= c.check_interval_s
            && c.rest_window_s <= longest)
        {
            return Err(SandfishError::invalid(
                "criteria.rest_window_s",
                c.rest_window_s,
                format!(
                    "[{}, {longest}] (from criteria.check_interval_s to criteria.rest_max_s - \
                     criteria.check_interval_s, so that a full window fits after the lift)",
                    c.check_interval_s
                ),
            ));
        }
    }

    let sectors = file.measurement.sectors;
    if !(2..=MAX_SECTORS).contains(&sectors) || !sectors.is_multiple_of(2) {
        return Err(SandfishError::invalid(
            "measurement.sectors",
            sectors,
            format!("an even number from 2 to {MAX_SECTORS}"),
        ));
    }

    Ok(ReposeExperiment {
        description: file.description,
        factors,
        seed: file.seed,
        preset: ReposePreset {
            name: file.name,
            coarse_grain_k: g.coarse_grain_k,
            cylinder_radius_m: a.cylinder_radius_m,
            fill_height_m: a.fill_height_m,
            cylinder_headroom_m: a.cylinder_headroom_m,
            fill_packing_fraction: g.fill_packing_fraction,
            lift_speed_m_s: a.lift_speed_m_s,
            cylinder_faces: a.cylinder_faces,
            time_step,
            max_impact_velocity_m_s: t.max_impact_velocity_m_s,
            settle_rms_speed_m_s: c.settle_rms_speed_m_s,
            settle_max_s: c.settle_max_s,
            rest_rms_speed_m_s: c.rest_rms_speed_m_s,
            rest_measure: c.rest_measure,
            rest_angle_tolerance_deg: c.rest_angle_tolerance_deg,
            rest_window_s: c.rest_window_s,
            rest_max_s: c.rest_max_s,
            check_interval_s: c.check_interval_s,
            sectors,
            rolling_resistance: g.rolling_resistance,
            twisting_resistance: g.twisting_resistance,
            jkr_model: g.jkr_model,
            jkr_friction_load: g.jkr_friction_load,
        },
    })
}

impl ReposeExperiment {
    /// Parses and validates a repose experiment file's text; `name` labels errors.
    pub fn from_toml_str(text: &str, name: &str) -> Result<Self> {
        let file: ReposeFile = toml::from_str(text).map_err(|e| format_error(name, e))?;
        validate_repose(file)
    }

    /// Reads, parses and validates the repose experiment file at `path`.
    pub fn from_file(path: &Path) -> Result<Self> {
        Self::from_toml_str(&read(path)?, &path.display().to_string())
    }

    /// The run `sandfish repose --scenario` does: the file's factors, preset and seed.
    pub fn run(&self) -> ReposeRun {
        ReposeRun {
            factors: self.factors,
            preset: self.preset.clone(),
            seed: self.seed,
        }
    }

    /// A few lines for `sandfish check`: scale, grains, apparatus, step rule, criteria.
    pub fn summary(&self) -> String {
        let p = &self.preset;
        let step = match p.time_step {
            TimeStepRule::StabilityFraction(x) => format!(
                "{x} × stability bound at {} m/s impact",
                p.max_impact_velocity_m_s
            ),
            TimeStepRule::RayleighFraction(x) => format!("{x} × Rayleigh step"),
        };
        let rest = match p.rest_measure {
            RestMeasure::SteadyAngle => format!(
                "rest: each sector's angle steady within {}° and the top within {} smallest \
                 radius over {} s, and rms translational speed < {} m/s",
                p.rest_angle_tolerance_deg,
                STEADY_TOP_TOLERANCE_RADII,
                p.rest_window_s,
                p.rest_rms_speed_m_s
            ),
            m => format!("rest ({}) < {} m/s", m.file_name(), p.rest_rms_speed_m_s),
        };
        format!(
            "repose experiment `{}`: {}\n\
             grains: k = {} (diameters {}/{}/{} mm), fill solid fraction {}, rolling resistance {:?}, twisting {:?}, {:?}, JKR friction load {:?}\n\
             apparatus: cylinder radius {} m ({} faces), fill {} m + {} m headroom, lift {} m/s\n\
             time step: {step}\n\
             criteria: settle < {} m/s (≤ {} s), {rest} (≤ {} s), every {} s; {} sectors\n\
             factors A–K (paper units): {:?}; seed {}\n",
            p.name,
            self.description,
            p.coarse_grain_k,
            scaled_diameter_mm(1.0, p.coarse_grain_k),
            scaled_diameter_mm(2.0, p.coarse_grain_k),
            scaled_diameter_mm(3.0, p.coarse_grain_k),
            p.fill_packing_fraction,
            p.rolling_resistance,
            p.twisting_resistance,
            p.jkr_model,
            p.jkr_friction_load,
            p.cylinder_radius_m,
            p.cylinder_faces,
            p.fill_height_m,
            p.cylinder_headroom_m,
            p.lift_speed_m_s,
            p.settle_rms_speed_m_s,
            p.settle_max_s,
            p.rest_max_s,
            p.check_interval_s,
            p.sectors,
            self.factors.paper_columns(),
            self.seed
        )
    }
}

/// The paper's diameter `d_mm` × k, rounded to 1 nm so that the summary reads 3.3 mm, not
/// the binary 3.3000000000000003 of 3 × 1.1.
fn scaled_diameter_mm(d_mm: f64, k: f64) -> f64 {
    (d_mm * k * 1e6).round() / 1e6
}

/// The embedded repose file of a built-in scale. Each embedded file is parsed by
/// `tests/experiment_scenarios.rs`, so a failure here is a broken build, not bad user input.
pub(crate) fn embedded_repose(text: &str) -> ReposeExperiment {
    ReposeExperiment::from_toml_str(text, "embedded repose experiment file")
        .expect("embedded repose files parse (tests/experiment_scenarios.rs)")
}

// ---------------------------------------------------------------------------------------------
// Tools files.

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

fn validate_tools(file: ToolsFile) -> Result<ToolPreset> {
    check_experiment_key(&file.experiment, ExperimentKind::Tools)?;
    check_name(&file.name)?;
    let seeds = file.seeds;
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
    let bin = validate_bin("soil_bin", &file.soil_bin, seeds[0])?;

    let w = &file.wedges;
    finite_positive("wedges.tool_scale", w.tool_scale)?;
    depth_below_surface(
        "wedges.tool_depth_m",
        w.tool_depth_m,
        "soil_bin.bed_height_m",
        bin.bed_height_m,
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

    let s = &file.swing;
    let swing_bin = validate_bin("swing.soil_bin", &s.soil_bin, seeds[0])?;
    finite_positive("swing.body_scale", s.body_scale)?;
    depth_below_surface(
        "swing.body_depth_m",
        s.body_depth_m,
        "swing.soil_bin.bed_height_m",
        swing_bin.bed_height_m,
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

/// The embedded tools file of a built-in scale (parsed by `tests/experiment_scenarios.rs`).
pub(crate) fn embedded_tools(text: &str) -> ToolPreset {
    ToolPreset::from_toml_str(text, "embedded tools experiment file")
        .expect("embedded tools files parse (tests/experiment_scenarios.rs)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_prints_scaled_diameters_without_binary_noise() {
        // 3 × 1.1 is 3.3000000000000003 in binary; the summary must read 3.3.
        assert_eq!(format!("{}", scaled_diameter_mm(3.0, 1.1)), "3.3");
        let quick = include_str!("../presets/repose_quick.toml");
        let text = quick.replace("coarse_grain_k = 2.5", "coarse_grain_k = 1.1");
        assert_ne!(text, quick, "the quick preset's k line");
        let summary = ReposeExperiment::from_toml_str(&text, "k = 1.1")
            .unwrap()
            .summary();
        assert!(summary.contains("(diameters 1.1/2.2/3.3 mm)"), "{summary}");
    }
}
