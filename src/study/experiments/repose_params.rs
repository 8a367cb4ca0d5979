//! The inputs of a lifting-cylinder run (§3.2.1): the paper's ten factors A–K
//! ([`ReposeFactors`], Table 4), a scale preset ([`ReposePreset`]: coarse-graining factor,
//! apparatus, time step, criteria), the packing seed ([`ReposeRun`]), and the constants of the
//! apparatus. Set-up, criteria, presets and their measured cost: `docs/repose.md`, "Simulation
//! set-up".

use crate::Result;
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use crate::engine::contact::{CohesionModel, JkrFrictionLoad};
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::material::Material;

use super::repose_rest::RestMeasure;

/// How far the tube is moved up once the lift is over (m), out of reach of every sphere.
pub const PARKED_TUBE_LIFT_M: f64 = 1.0;

/// Shortest settling time (s): the settle criterion is not tested before it.
pub const MIN_SETTLE_S: f64 = 0.05;

/// Standard gravity (m/s²).
pub const GRAVITY_M_S2: f64 = 9.81;

/// Largest Poisson ratio the material model accepts is below 0.5 (incompressible); Table 4's
/// level +1 of factor A is 0.5, run at this value instead (E = 2G(1 + ν) changes by 0.07 %;
/// `docs/paper-discrepancies.md`).
pub const POISSON_RATIO_CAP: f64 = 0.499;

/// 65Mn steel of the cylinder and plate (§3.2.2): ν = 0.3, ρ = 7850 kg/m³, G = 79 GPa.
pub fn steel_65mn() -> Material {
    // Constants inside Material::new's valid ranges.
    Material::new(7.9e10, 0.3, 7850.0).expect("65Mn steel constants are valid")
}

/// The paper's ten calibration factors (Table 4), in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReposeFactors {
    /// A: soil Poisson ratio.
    pub poisson_ratio: f64,
    /// B: soil solids density (kg/m³).
    pub density_kg_m3: f64,
    /// C: soil shear modulus (Pa).
    pub shear_modulus_pa: f64,
    /// D: particle–particle coefficient of restitution.
    pub restitution_pp: f64,
    /// E: particle–particle coefficient of static friction.
    pub static_friction_pp: f64,
    /// F: particle–particle coefficient of rolling friction.
    pub rolling_friction_pp: f64,
    /// G: particle–steel coefficient of restitution.
    pub restitution_pw: f64,
    /// H: particle–steel coefficient of static friction.
    pub static_friction_pw: f64,
    /// J: particle–steel coefficient of rolling friction.
    pub rolling_friction_pw: f64,
    /// K: JKR surface energy (J/m²), particle–particle and particle–steel alike.
    pub surface_energy_j_m2: f64,
}

impl ReposeFactors {
    /// From SI values in the paper's column order A, B, C (Pa), D, E, F, G, H, J, K — the form
    /// of `paper_data/` (Table 5 stores C in Pa).
    pub fn from_si_columns(v: [f64; 10]) -> Self {
        ReposeFactors {
            poisson_ratio: v[0],
            density_kg_m3: v[1],
            shear_modulus_pa: v[2],
            restitution_pp: v[3],
            static_friction_pp: v[4],
            rolling_friction_pp: v[5],
            restitution_pw: v[6],
            static_friction_pw: v[7],
            rolling_friction_pw: v[8],
            surface_energy_j_m2: v[9],
        }
    }

    /// From the paper's printed units in its column order A, B, C (MPa), D, E, F, G, H, J, K.
    pub fn from_paper_columns(v: [f64; 10]) -> Self {
        let mut si = v;
        si[2] = v[2] * 1e6;
        Self::from_si_columns(si)
    }

    /// The centre level (0) of every factor of Table 4: the paper's setting of the factors that
    /// Tables 7 and 8 do not vary ("the median value", "the middle level").
    pub fn table4_centre() -> Self {
        Self::from_paper_columns([0.4, 2100.0, 20.0, 0.2, 0.7, 0.2, 0.2, 0.7, 0.3, 2.0])
    }

    /// Table 9, the calibrated set (J = 0.5 and K = 4 as printed there, not the centre levels).
    pub fn table9() -> Self {
        Self::from_paper_columns([0.4, 2100.0, 20.0, 0.187, 0.54, 0.462, 0.355, 0.7, 0.5, 4.0])
    }

    /// The centre levels with D, E, F, G replaced (Tables 7 and 8).
    pub fn with_defg(d: f64, e: f64, f: f64, g: f64) -> Self {
        ReposeFactors {
            restitution_pp: d,
            static_friction_pp: e,
            rolling_friction_pp: f,
            restitution_pw: g,
            ..Self::table4_centre()
        }
    }

    /// The values in the paper's column order (C in MPa).
    pub fn paper_columns(&self) -> [f64; 10] {
        [
            self.poisson_ratio,
            self.density_kg_m3,
            self.shear_modulus_pa * 1e-6,
            self.restitution_pp,
            self.static_friction_pp,
            self.rolling_friction_pp,
            self.restitution_pw,
            self.static_friction_pw,
            self.rolling_friction_pw,
            self.surface_energy_j_m2,
        ]
    }

    /// The soil material (ν capped at [`POISSON_RATIO_CAP`]).
    pub fn soil(&self) -> Result<Material> {
        Material::new(
            self.shear_modulus_pa,
            self.poisson_ratio.min(POISSON_RATIO_CAP),
            self.density_kg_m3,
        )
    }

    /// Particle–particle pair with surface energy `gamma` (J/m², after coarse graining),
    /// carried by the JKR law `jkr` (plain Hertz–Mindlin when γ = 0).
    pub(crate) fn pair_pp(&self, gamma: f64, jkr: ReposeJkr) -> Result<InteractionPair> {
        let cohesion = match (gamma > 0.0, jkr) {
            (false, _) => CohesionModel::None,
            (true, ReposeJkr::JkrEdem) => CohesionModel::JkrEdem,
            (true, ReposeJkr::JkrHysteretic) => CohesionModel::JkrHysteretic,
        };
        InteractionPair::new(PairFields {
            restitution: self.restitution_pp,
            static_friction: self.static_friction_pp,
            rolling_friction: self.rolling_friction_pp,
            surface_energy_j_m2: gamma,
            cohesion,
            ..PairFields::default()
        })
    }

    /// Particle–steel pair: no cohesion. Table 4 lists JKR (K) as the "physical interaction
    /// model" and gives the particle–steel interaction only e, μ_s, μ_r, so K is read as the
    /// soil's own cohesion; with K on steel too, the spheres touching the tube (pull-off
    /// 1.5πγR ≈ 100× their weight at 3 mm, γ = 4 J/m²) are carried up with it and the column
    /// never collapses (docs/repose.md).
    pub(crate) fn pair_pw(&self) -> Result<InteractionPair> {
        InteractionPair::new(PairFields {
            restitution: self.restitution_pw,
            static_friction: self.static_friction_pw,
            rolling_friction: self.rolling_friction_pw,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
    }
}

/// Which JKR law carries the surface energy K between grains (`[grains] jkr_model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReposeJkr {
    /// EDEM's non-hysteretic Hertz–Mindlin with JKR (the paper's model; default).
    #[default]
    JkrEdem,
    /// The classical hysteretic JKR (contact forms at δ = 0, breaks at δ_min): an
    /// investigation of "JKR details" (docs/repose.md).
    JkrHysteretic,
}

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStepRule {
    /// A fraction of the Rayleigh step of the smallest sphere (EDEM's rule; the paper: 0.1).
    RayleighFraction(f64),
    /// A fraction of [`stable_time_step`] of the stiffest contact (smallest spheres, soil–soil
    /// and soil–steel) at [`ReposePreset::max_impact_velocity_m_s`].
    StabilityFraction(f64),
}

/// A named scale of the repose test: particle size, apparatus, time step and criteria. The
/// built-in scales are the files `src/study/presets/repose_*.toml`; a user's file
/// is read by [`super::repose_file::ReposeExperiment::from_file`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReposePreset {
    /// Name (`quick`, `reference`, `paper`, or a user file's `name`).
    pub name: String,
    /// Coarse-graining factor k on the paper's 1/2/3 mm diameters ([`CoarseGrainRule::FixedApparatus`]).
    pub coarse_grain_k: f64,
    /// Inner radius of the cylinder (m).
    pub cylinder_radius_m: f64,
    /// Height of the loose fill region inside the cylinder (m); the cylinder is taller by
    /// [`ReposePreset::cylinder_headroom_m`].
    pub fill_height_m: f64,
    /// Cylinder height above the fill region (m).
    pub cylinder_headroom_m: f64,
    /// Solid volume fraction of the loose random fill (the factory's random sequential
    /// addition; ≤ 0.40 for this mixture).
    pub fill_packing_fraction: f64,
    /// Lift speed of the cylinder (m/s).
    pub lift_speed_m_s: f64,
    /// Flat faces of the polygonal tube (its apothem is the cylinder radius).
    pub cylinder_faces: usize,
    /// Time-step rule.
    pub time_step: TimeStepRule,
    /// Largest impact speed the stability check resolves (m/s).
    pub max_impact_velocity_m_s: f64,
    /// Settling criterion: rms particle speed √(2E_k/M) below this (m/s).
    pub settle_rms_speed_m_s: f64,
    /// Longest settling time (s); a run that has not settled by then is refused.
    pub settle_max_s: f64,
    /// Rest criterion after the lift: the speed of [`ReposePreset::rest_measure`] below this
    /// (m/s; an rms speed by default, the largest grain speed under `FastestGrain`, the rms
    /// translational speed beside the steady shape under `SteadyAngle`).
    pub rest_rms_speed_m_s: f64,
    /// What the rest criterion watches (the rms speed of translation and rotation by default).
    pub rest_measure: RestMeasure,
    /// `SteadyAngle`: the largest change of each sector's angle over the window (degrees).
    pub rest_angle_tolerance_deg: f64,
    /// `SteadyAngle`: the window of checks the shape must hold over (s).
    pub rest_window_s: f64,
    /// Longest time after the lift (s); a pile not at rest by then is measured and flagged.
    pub rest_max_s: f64,
    /// Interval between criterion checks (s).
    pub check_interval_s: f64,
    /// Azimuth sectors of the angle measurement.
    pub sectors: usize,
    /// How rolling resistance is applied (the default constraint, or EDEM's explicit torque
    /// for comparison).
    pub rolling_resistance: RollingResistance,
    /// Whether contacts resist a relative twist (none by default, as EDEM).
    pub twisting_resistance: TwistingResistance,
    /// Which JKR law carries K (EDEM's by default).
    pub jkr_model: ReposeJkr,
    /// The load friction and rolling resistance act with under JKR (F_JKR + 2F_c by default).
    pub jkr_friction_load: JkrFrictionLoad,
}

/// One repose simulation: factors, scale and packing seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ReposeRun {
    pub factors: ReposeFactors,
    pub preset: ReposePreset,
    /// Seed of the random fill.
    pub seed: u64,
}

/// Under `RestMeasure::SteadyAngle`, the largest change of the pile top over the window, in
/// smallest radii: a tenth of a radius, far below a grain rolling off the top.
pub const STEADY_TOP_TOLERANCE_RADII: f64 = 0.1;
