//! The lifting-cylinder angle-of-repose test of the paper (§3.2.1, Figures 6–7) in sandfish:
//! fill a bottomless steel cylinder standing on a steel plate with the paper's soil spheres,
//! settle them under gravity, lift the cylinder at a constant speed, let the pile come to rest
//! and measure its angle with [`crate::study::analysis::repose_angle`].
//!
//! Every run is described by the paper's ten factors A–K ([`ReposeFactors`], Table 4), a scale
//! preset ([`ReposePreset`]: coarse-graining factor, apparatus, time step, criteria) and a packing
//! seed. The run is serial and deterministic: same inputs, same bits. Set-up, criteria, presets
//! and their measured cost: `docs/repose.md`, "Simulation set-up".

use std::time::Instant;

use nalgebra::Vector3;

use crate::engine::coarse_grain::{
    CoarseGrainParams, CoarseGrainRecord, CoarseGrainRule, coarse_grain,
};
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use crate::engine::contact::{CohesionModel, ContactParams, JkrFrictionLoad};
use crate::engine::factory::{FillSpec, FillTarget, Region, fill_region};
use crate::engine::material::{InteractionPair, Material};
use crate::engine::record::vtk::particles_vtk;
use crate::engine::timestep::{rayleigh_time_step, stable_time_step};
use crate::engine::walls::{Wall, WallMotion, WallShape};
use crate::engine::world::{World, WorldBuilder};
use crate::study::analysis::repose_angle::{
    MIN_PILE_PARTICLES, PileParticle, ReposeMeasurement, ReposeOptions, measure_repose_angle,
    sector_angles_deg,
};
use crate::{Result, SandfishError};

use super::repose_rest::{PileShape, SteadyShape, steady_window_checks};
pub use super::repose_rest::{
    RestMeasure, fastest_grain_speed, rms_speed, rms_translational_speed,
};

/// How far the tube is moved up once the lift is over (m), out of reach of every sphere.
pub const PARKED_TUBE_LIFT_M: f64 = 1.0;

/// The lifting tube as `faces` bounded planes (rectangles) forming a regular polygonal prism of
/// apothem `radius_m` and height `height_m` on z = 0, normals towards the axis.
///
/// Why planes and not the triangulated [`crate::engine::geometry::shapes::cylinder`]: a moving wall is
/// tested against every sphere every step, and the mesh query costs about 6 µs per sphere-step
/// (the triangle grid's cells are sized by the largest sphere's reach, so a 50 mm tube lands in
/// a few cells holding most triangles), against about 0.9 µs for the rest of the step; a plane
/// costs one dot product. The faces touch each other at the polygon's corners (half-width
/// R·tan(π/n), 1 % wider so no sphere slips between faces); only spheres whose centre projects
/// inside a face's rectangle feel it, so the rim edge is not modelled (docs/repose.md).
pub fn lifting_tube_walls(
    radius_m: f64,
    height_m: f64,
    faces: usize,
    material: usize,
) -> Result<Vec<Wall>> {
    if faces < 8 {
        return Err(SandfishError::invalid(
            "repose.cylinder_faces",
            faces,
            "at least 8",
        ));
    }
    let half_u = 1.01 * radius_m * (std::f64::consts::PI / faces as f64).tan();
    (0..faces)
        .map(|i| {
            let phi = 2.0 * std::f64::consts::PI * i as f64 / faces as f64;
            let radial = Vector3::new(phi.cos(), phi.sin(), 0.0);
            let shape = WallShape::rectangle(
                radial * radius_m + Vector3::new(0.0, 0.0, 0.5 * height_m),
                -radial,
                Vector3::new(-phi.sin(), phi.cos(), 0.0),
                half_u,
                0.5 * height_m,
            )?;
            Ok(Wall::new(shape, material))
        })
        .collect()
}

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
    fn pair_pp(&self, gamma: f64, jkr: ReposeJkr) -> Result<InteractionPair> {
        let cohesion = match (gamma > 0.0, jkr) {
            (false, _) => CohesionModel::None,
            (true, ReposeJkr::JkrEdem) => CohesionModel::JkrEdem,
            (true, ReposeJkr::JkrHysteretic) => CohesionModel::JkrHysteretic,
        };
        InteractionPair::new(
            self.restitution_pp,
            self.static_friction_pp,
            self.rolling_friction_pp,
            gamma,
            cohesion,
        )
    }

    /// Particle–steel pair: no cohesion. Table 4 lists JKR (K) as the "physical interaction
    /// model" and gives the particle–steel interaction only e, μ_s, μ_r, so K is read as the
    /// soil's own cohesion; with K on steel too, the spheres touching the tube (pull-off
    /// 1.5πγR ≈ 100× their weight at 3 mm, γ = 4 J/m²) are carried up with it and the column
    /// never collapses (docs/repose.md).
    fn pair_pw(&self) -> Result<InteractionPair> {
        InteractionPair::new(
            self.restitution_pw,
            self.static_friction_pw,
            self.rolling_friction_pw,
            0.0,
            CohesionModel::None,
        )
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

/// What a run produced.
#[derive(Debug, Clone)]
pub struct ReposeOutcome {
    /// The angle measurement of the final pile, or why there is none (e.g. the column stood and
    /// has no flank to fit).
    pub measurement: std::result::Result<ReposeMeasurement, SandfishError>,
    /// The settled fill inside the closed cylinder, just before the lift (centres and radii, m,
    /// in particle-id order): the common starting state to hand to another DEM engine.
    pub settled_fill: Vec<PileParticle>,
    /// The final pile (centres and radii, m, in particle-id order).
    pub pile: Vec<PileParticle>,
    /// Final particle velocities (m/s), in pile order.
    pub velocities_m_s: Vec<Vector3<f64>>,
    /// Angular velocity of each sphere at the end (rad/s), in `pile` order.
    pub angular_velocities_rad_s: Vec<Vector3<f64>>,
    /// Number of spheres.
    pub particles: usize,
    /// Time step used (s).
    pub time_step_s: f64,
    /// Simulated time of settling, lifting and coming to rest (s).
    pub settle_s: f64,
    pub lift_s: f64,
    pub rest_s: f64,
    /// Whether the rest criterion was met (false: measured at `rest_max_s`).
    pub at_rest: bool,
    /// rms particle speed √(2E_k/M) when measured (m/s).
    pub final_rms_speed_m_s: f64,
    /// rms translational speed √(Σ m|v|²/M) when measured (m/s).
    pub final_rms_translational_speed_m_s: f64,
    /// The fastest grain's translational speed when measured (m/s).
    pub final_fastest_grain_speed_m_s: f64,
    /// Under `RestMeasure::SteadyAngle`, whether the shape held over the last window when
    /// measured (`None` under the speed measures).
    pub final_shape_held: Option<bool>,
    /// Total steps.
    pub steps: u64,
    /// Wall-clock seconds of the simulation.
    pub wall_s: f64,
    /// Wall-clock microseconds per particle-step.
    pub us_per_particle_step: f64,
    /// The coarse-graining record (which parameters changed and why).
    pub coarse_grain: CoarseGrainRecord,
}

/// Under `RestMeasure::SteadyAngle`, the largest change of the pile top over the window, in
/// smallest radii: a tenth of a radius, far below a grain rolling off the top.
pub const STEADY_TOP_TOLERANCE_RADII: f64 = 0.1;

/// The pile's sector angles (`None` where a sector has no flank) and its top; a pile too small
/// for the measurement has no sector angles, and any other refusal (a grain at a non-finite
/// position) is an error.
fn pile_shape(world: &World, options: &ReposeOptions) -> Result<PileShape> {
    let pile = pile_in_id_order(world);
    let top_m = pile
        .iter()
        .map(|p| p.position_m.z + p.radius_m)
        .fold(f64::NEG_INFINITY, f64::max);
    let sector_angles_deg = if pile.len() < MIN_PILE_PARTICLES {
        Vec::new()
    } else {
        sector_angles_deg(&pile, options)?
    };
    Ok(PileShape {
        sector_angles_deg,
        top_m,
    })
}

/// The smallest stability bound over soil–soil and soil–steel contacts of the smallest sphere.
fn stability_bound(
    soil: &Material,
    steel: &Material,
    pp: &InteractionPair,
    pw: &InteractionPair,
    r_min: f64,
    v_max: f64,
) -> f64 {
    let m = soil.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r_min.powi(3);
    let cpp = ContactParams::between_particles(soil, soil, pp, r_min, m, r_min, m);
    let cpw = ContactParams::particle_wall(soil, steel, pw, r_min, m);
    stable_time_step(&cpp, v_max).min(stable_time_step(&cpw, v_max))
}

/// Storage slots of the World's spheres sorted by particle id (the World reorders its storage
/// for locality; ids are the fill's order).
fn id_order(world: &World) -> Vec<usize> {
    let p = world.particles();
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&s| p.id[s]);
    order
}

/// Centres and radii of the World's spheres, in particle-id order.
fn pile_in_id_order(world: &World) -> Vec<PileParticle> {
    let p = world.particles();
    id_order(world)
        .into_iter()
        .map(|s| PileParticle {
            position_m: p.position[s],
            radius_m: p.radius[s],
        })
        .collect()
}

/// Runs the lifting-cylinder test.
pub fn run_repose(run: &ReposeRun) -> Result<ReposeOutcome> {
    let preset = &run.preset;
    let f = &run.factors;
    let soil = f.soil()?;
    let steel = steel_65mn();
    let dt_paper = 0.1 * rayleigh_time_step(0.0005, &soil);
    let (scaled, record) = coarse_grain(
        &CoarseGrainParams {
            distribution: crate::study::theory::soil::paper_sandy_loam()?,
            surface_energy_pp_j_m2: f.surface_energy_j_m2,
            surface_energy_pw_j_m2: 0.0,
            particle_shear_modulus_pa: f.shear_modulus_pa,
            rolling_friction_pp: f.rolling_friction_pp,
            rolling_friction_pw: f.rolling_friction_pw,
            time_step_s: dt_paper,
        },
        preset.coarse_grain_k,
        CoarseGrainRule::FixedApparatus,
    )?;
    let pp = f.pair_pp(scaled.surface_energy_pp_j_m2, preset.jkr_model)?;
    let pw = f.pair_pw()?;

    // Fill: the loose random packing inside the cylinder (radius 0.1 mm short of the faces).
    let packing = fill_region(&FillSpec {
        distribution: scaled.distribution.clone(),
        region: Region::Cylinder {
            base_center_m: Vector3::zeros(),
            radius_m: preset.cylinder_radius_m - 1e-4,
            height_m: preset.fill_height_m,
        },
        target: FillTarget::PackingFraction(preset.fill_packing_fraction),
        seed: run.seed,
        max_attempts_per_particle: 100_000,
    })?;
    let r_min = packing
        .radii_m
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let r_max = packing.radii_m.iter().cloned().fold(0.0, f64::max);

    let dt = match preset.time_step {
        TimeStepRule::RayleighFraction(x) => x * rayleigh_time_step(r_min, &soil),
        TimeStepRule::StabilityFraction(x) => {
            x * stability_bound(
                &soil,
                &steel,
                &pp,
                &pw,
                r_min,
                preset.max_impact_velocity_m_s,
            )
        }
    };

    let mut b = WorldBuilder::new();
    let soil_id = b.add_material(soil);
    let steel_id = b.add_material(steel);
    b.set_interaction(soil_id, soil_id, pp);
    b.set_interaction(soil_id, steel_id, pw);
    for s in packing.sphere_specs(soil_id) {
        b.add_sphere(s);
    }
    let plate = b.add_wall(Wall::new(
        WallShape::plane(Vector3::zeros(), Vector3::z())?,
        steel_id,
    ));
    let first = plate + 1;
    for wall in lifting_tube_walls(
        preset.cylinder_radius_m,
        preset.fill_height_m + preset.cylinder_headroom_m,
        preset.cylinder_faces,
        steel_id,
    )? {
        b.add_wall(wall);
    }
    let tube = first..first + preset.cylinder_faces;
    // The pile spreads to a few cylinder radii; the grid covers ±6 R and the fill height.
    let half = 6.0 * preset.cylinder_radius_m;
    b.time_step(dt)
        .rolling_resistance(preset.rolling_resistance)
        .twisting_resistance(preset.twisting_resistance)
        .jkr_friction_load(preset.jkr_friction_load)
        .gravity(Vector3::new(0.0, 0.0, -GRAVITY_M_S2))
        .max_impact_velocity(preset.max_impact_velocity_m_s)
        .domain(
            Vector3::new(-half, -half, -2.0 * r_max),
            Vector3::new(half, half, preset.fill_height_m + 2.0 * r_max),
        );
    let mut world = b.build()?;

    let clock = Instant::now();
    let check_steps = ((preset.check_interval_s / dt).ceil() as u64).max(1);
    // 1. Settle inside the cylinder.
    let settle_steps_max = (preset.settle_max_s / dt).ceil() as u64;
    loop {
        world.run(check_steps)?;
        if rms_speed(&world) < preset.settle_rms_speed_m_s && world.time() > MIN_SETTLE_S {
            break;
        }
        if world.step_count() >= settle_steps_max {
            return Err(SandfishError::Simulation {
                message: format!(
                    "repose fill did not settle within {} s (rms speed {:.4} m/s > {} m/s)",
                    preset.settle_max_s,
                    rms_speed(&world),
                    preset.settle_rms_speed_m_s
                ),
            });
        }
    }
    let settle_s = world.time();
    let settled_fill = pile_in_id_order(&world);

    // 2. Lift at constant speed until the rim is above the highest sphere top (checked every
    // check interval), then park the tube far out of reach.
    let top = |w: &World| {
        let p = w.particles();
        (0..p.len())
            .map(|s| p.position[s].z + p.radius[s])
            .fold(0.0, f64::max)
    };
    let lift_max_steps = ((top(&world) + 2.0 * r_max) / preset.lift_speed_m_s / dt).ceil() as u64;
    for w in &mut world.walls_mut()[tube.clone()] {
        w.motion = WallMotion {
            velocity: Vector3::new(0.0, 0.0, preset.lift_speed_m_s),
            ..WallMotion::at_rest()
        };
    }
    let lift_start = world.step_count();
    loop {
        world.run(check_steps)?;
        let rim = preset.lift_speed_m_s * (world.time() - settle_s);
        if rim > top(&world) || world.step_count() - lift_start >= lift_max_steps {
            break;
        }
    }
    let park = WallMotion {
        velocity: Vector3::new(0.0, 0.0, PARKED_TUBE_LIFT_M),
        ..WallMotion::at_rest()
    };
    for w in &mut world.walls_mut()[tube.clone()] {
        w.motion = WallMotion::at_rest();
        w.shape.advance(&park, 1.0);
    }
    let lift_end = world.time();
    let lift_s = lift_end - settle_s;

    // 3. Come to rest.
    let rest_steps_max = (preset.rest_max_s / dt).ceil() as u64;
    let rest_start = world.step_count();
    let options = ReposeOptions {
        axis_xy_m: Some((0.0, 0.0)),
        sectors: preset.sectors,
        ..ReposeOptions::default()
    };
    let mut steady = SteadyShape::new(
        steady_window_checks(preset.rest_window_s, preset.check_interval_s),
        preset.rest_angle_tolerance_deg,
        STEADY_TOP_TOLERANCE_RADII * r_min,
    );
    let mut shape_held = None;
    let at_rest = loop {
        world.run(check_steps)?;
        let slow = preset.rest_measure.speed(&world) < preset.rest_rms_speed_m_s;
        // The shape is pushed at every check, so the window has no gaps.
        let still = if preset.rest_measure.watches_shape() {
            let held = steady.push(pile_shape(&world, &options)?);
            shape_held = Some(held);
            held && slow
        } else {
            slow
        };
        if still {
            break true;
        }
        if world.step_count() - rest_start >= rest_steps_max {
            break false;
        }
    };
    let rest_s = world.time() - lift_end;
    let wall_s = clock.elapsed().as_secs_f64();

    let p = world.particles();
    let pile = pile_in_id_order(&world);
    let velocities_m_s = id_order(&world).iter().map(|&s| p.velocity[s]).collect();
    let angular_velocities_rad_s = id_order(&world)
        .iter()
        .map(|&s| p.angular_velocity[s])
        .collect();
    let measurement = measure_repose_angle(&pile, &options);
    let steps = world.step_count();
    Ok(ReposeOutcome {
        measurement,
        particles: pile.len(),
        settled_fill,
        pile,
        velocities_m_s,
        angular_velocities_rad_s,
        time_step_s: dt,
        settle_s,
        lift_s,
        rest_s,
        at_rest,
        final_rms_speed_m_s: rms_speed(&world),
        final_rms_translational_speed_m_s: rms_translational_speed(&world),
        final_fastest_grain_speed_m_s: fastest_grain_speed(&world),
        final_shape_held: shape_held,
        steps,
        wall_s,
        us_per_particle_step: wall_s * 1e6 / (steps as f64 * p.len().max(1) as f64),
        coarse_grain: record,
    })
}

impl ReposeOutcome {
    /// Legacy VTK snapshot of the final pile (radius, velocity and angular velocity per sphere).
    pub fn pile_vtk(&self, title: &str) -> Result<String> {
        let positions: Vec<Vector3<f64>> = self.pile.iter().map(|p| p.position_m).collect();
        let radii: Vec<f64> = self.pile.iter().map(|p| p.radius_m).collect();
        particles_vtk(
            title,
            &positions,
            &radii,
            &[
                crate::engine::record::vtk::DataArray::Vectors(
                    "velocity_m_s",
                    &self.velocities_m_s,
                ),
                crate::engine::record::vtk::DataArray::Vectors(
                    "angular_velocity_rad_s",
                    &self.angular_velocities_rad_s,
                ),
            ],
        )
    }

    /// One-paragraph summary: angle ± standard error, particles, step, phases, cost.
    pub fn summary(&self) -> String {
        let angle = match &self.measurement {
            Ok(m) => format!(
                "angle of repose {:.2}° ± {:.2}° (sector sd {:.2}°, fit se {:.2}°, left/right {:.2}°/{:.2}°), pile height {:.1} mm",
                m.mean_angle_deg,
                m.mean_se_deg,
                m.sector_sd_deg,
                m.fit_se_deg,
                m.left_right_deg[0].0,
                m.left_right_deg[0].1,
                m.pile_height_m * 1e3
            ),
            Err(e) => format!("no angle: {e}"),
        };
        format!(
            "{angle}; {} spheres, dt = {:.3e} s, settle {:.3} s, lift {:.3} s, rest {:.3} s{}; \
             {} steps in {:.1} s ({:.3} µs per particle-step)",
            self.particles,
            self.time_step_s,
            self.settle_s,
            self.lift_s,
            self.rest_s,
            if self.at_rest {
                String::new()
            } else {
                let shape = match self.final_shape_held {
                    Some(true) => ", the shape held over the last window",
                    Some(false) => ", the shape did not hold over the last window",
                    None => "",
                };
                format!(
                    " (NOT at rest: rms speed {:.4} m/s, translational {:.4} m/s, fastest grain {:.4} m/s{shape})",
                    self.final_rms_speed_m_s,
                    self.final_rms_translational_speed_m_s,
                    self.final_fastest_grain_speed_m_s
                )
            },
            self.steps,
            self.wall_s,
            self.us_per_particle_step
        )
    }
}
