//! Repose experiment files (`experiment = "repose"`): the serde types of the file as written,
//! their range checks, and [`ReposeExperiment`], the validated file `sandfish repose --scenario`
//! runs. Every key, unit and allowed range: `docs/scenario-format.md`, "Experiment files".

use crate::engine::contact::JkrFrictionLoad;
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use serde::Deserialize;
use std::path::Path;

use super::file_checks::{
    ExperimentKind, check_experiment_key, check_name, finite_non_negative, finite_positive,
    format_error, in_range, read,
};
use super::repose_params::{
    MIN_SETTLE_S, ReposeFactors, ReposeJkr, ReposePreset, ReposeRun, STEADY_TOP_TOLERANCE_RADII,
    TimeStepRule,
};
use super::repose_rest::RestMeasure;
use crate::{Result, SandfishError};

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

/// `[grains]`: k ≥ 1 and a fill the factory can reach.
fn check_grains(g: &GrainsSection) -> Result<()> {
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

    Ok(())
}

/// `[apparatus]`: a tube the fill fits in, 8 to [`MAX_CYLINDER_FACES`] faces, a lift.
fn check_apparatus(a: &ApparatusSection) -> Result<()> {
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

    Ok(())
}

/// `[time_step]`: exactly one of the two fractions, in (0, 1].
fn time_step_rule(t: &ReposeTimeStepSection) -> Result<TimeStepRule> {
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

    Ok(time_step)
}

/// `[criteria]`: settle, rest and check interval that fit in each other.
fn check_criteria(c: &CriteriaSection) -> Result<()> {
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

    Ok(())
}

/// `[measurement]`: an even number of sectors from 2 to [`MAX_SECTORS`].
fn check_sectors(sectors: usize) -> Result<usize> {
    if !(2..=MAX_SECTORS).contains(&sectors) || !sectors.is_multiple_of(2) {
        return Err(SandfishError::invalid(
            "measurement.sectors",
            sectors,
            format!("an even number from 2 to {MAX_SECTORS}"),
        ));
    }

    Ok(sectors)
}

fn validate_repose(file: ReposeFile) -> Result<ReposeExperiment> {
    check_experiment_key(&file.experiment, ExperimentKind::Repose)?;
    check_name(&file.name)?;
    let factors = validate_factors(&file.factors)?;
    let (g, a, t, c) = (
        &file.grains,
        &file.apparatus,
        &file.time_step,
        &file.criteria,
    );
    check_grains(g)?;
    check_apparatus(a)?;
    let time_step = time_step_rule(t)?;
    check_criteria(c)?;
    let sectors = check_sectors(file.measurement.sectors)?;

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
