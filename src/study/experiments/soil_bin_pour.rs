//! Pouring and settling the soil bin. The bin being poured is an engine scenario: soil and steel, the Table 9 pairs (soil–soil,
//! soil–steel, steel–steel), the factory's random fill of the box 1.5 × the nominal bed height,
//! the bin's five steel planes, gravity, the time step of the coarse-grained soil and the pour's
//! overlap guard. The order is the order of the world: materials soil then steel, walls the
//! floor, then the walls at x = 0, x = L, y = 0 and y = W. The settle phase runs it to the
//! kinetic-energy criterion ([`settle_bed`]).

use nalgebra::Vector3;

use crate::Result;
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::{
    FactoryEntry, GeometryEntry, GuardSection, OutputSection, RegionEntry, RunSection,
    ScenarioFile, SizeDistributionEntry, TimeStepSection, Vec3, WorldSection,
};

use super::protocol::{Check, interaction_entry, material_entry, run_phase, scenario_of};
use super::soil_bin::{
    FILL_PACKING_FRACTION, GRAVITY_M_S2, MAX_IMPACT_SPEED_M_S, POUR_MAX_OVERLAP_FRACTION,
    SettledBed, SoilBinSpec, SoilModel, bed_from_world, bin_planes,
};

/// The fill is this many times the nominal bed height: RSA at φ = 0.38 over 1.5 × the nominal
/// height; a cohesionless bed would settle to φ ≈ 0.55–0.6, i.e. about that height; the cohesive
/// Table 9 beds stop at φ_bulk ≈ 0.44.
pub const FILL_HEIGHT_FACTOR: f64 = 1.5;

fn arr(v: Vector3<f64>) -> Vec3 {
    [v.x, v.y, v.z]
}

fn scenario_file(spec: &SoilBinSpec, model: &SoilModel) -> Result<ScenarioFile> {
    let fill_height = spec.bed_height_m * FILL_HEIGHT_FACTOR;
    let (diameter_m, mass_fraction) = crate::study::theory::soil::dem_size_distribution()?
        .into_iter()
        .unzip();
    let walls = bin_planes(spec.length_m, spec.width_m).map(|(p, n)| GeometryEntry::Plane {
        material: "steel".into(),
        point_m: arr(p),
        normal: arr(n),
        half_extent_m: None,
        u_axis: None,
        motion: None,
    });
    Ok(ScenarioFile {
        name: "soil_bin".into(),
        description: String::new(),
        world: WorldSection {
            gravity_m_s2: [0.0, 0.0, -GRAVITY_M_S2],
            domain_min_m: [0.0; 3],
            domain_max_m: [spec.length_m, spec.width_m, fill_height],
            integrator: Default::default(),
            rolling_resistance: Default::default(),
            twisting_resistance: Default::default(),
        },
        time_step: TimeStepSection {
            seconds: Some(model.time_step_s),
            rayleigh_fraction: None,
            max_impact_velocity_m_s: Some(MAX_IMPACT_SPEED_M_S),
        },
        // The settle phase decides how long the world runs.
        run: RunSection {
            duration_s: None,
            steps: Some(1),
        },
        materials: vec![
            material_entry("soil", &model.soil),
            material_entry("steel", &model.steel),
        ],
        interactions: vec![
            interaction_entry(["soil", "soil"], &model.soil_soil),
            interaction_entry(["soil", "steel"], &model.soil_steel),
            interaction_entry(["steel", "steel"], &model.soil_steel),
        ],
        particles: Vec::new(),
        factories: vec![FactoryEntry {
            material: "soil".into(),
            seed: spec.seed,
            region: RegionEntry::Box {
                min_m: [0.0; 3],
                max_m: [spec.length_m, spec.width_m, fill_height],
            },
            size_distribution: SizeDistributionEntry::Classes {
                diameter_m,
                mass_fraction,
                scale: spec.coarse_grain_k,
            },
            count: None,
            mass_kg: None,
            packing_fraction: Some(FILL_PACKING_FRACTION),
            velocity_m_s: [0.0; 3],
            max_attempts_per_particle: Some(10_000),
        }],
        geometry: walls.into(),
        outflow: None,
        guards: GuardSection {
            max_overlap_fraction: POUR_MAX_OVERLAP_FRACTION,
            ..GuardSection::default()
        },
        output: OutputSection::default(),
    })
}

/// The scenario of the bin of `spec` with the materials, pairs and step of `model`
/// ([`SoilBinSpec::soil_model`]).
pub fn bin_scenario(spec: &SoilBinSpec, model: &SoilModel) -> Result<Scenario> {
    scenario_of(&scenario_file(spec, model)?, "soil bin scenario")
}

/// Fill the bin with the factory and settle it under gravity; `progress(t, t_max)` is called
/// every 0.01 s of simulated time.
pub fn settle_bed(spec: &SoilBinSpec, progress: &mut dyn FnMut(f64, f64)) -> Result<SettledBed> {
    let model = spec.soil_model()?;
    // The scenario file has no key for the largest radius the grid is sized for.
    let mut world = bin_scenario(spec, &model)?
        .world_builder()
        .max_radius(0.5 * model.distribution.max_diameter_m())
        .build()?;
    let check_steps = (0.01 / model.time_step_s).round().max(1.0) as u64;
    let ke = run_phase(&mut world, check_steps, |w| {
        let ke = bulk_ke_per_mass(w.particles());
        progress(w.time(), spec.max_settle_s);
        let settled = w.time() >= spec.min_settle_s && ke < spec.settled_ke_per_mass_j_kg;
        Ok(if settled || w.time() >= spec.max_settle_s {
            Check::Stop(ke)
        } else {
            Check::Continue
        })
    })?;
    Ok(bed_from_world(&world, spec.length_m, spec.width_m, ke))
}

/// Share of the fastest grains left out of the settling criterion (rattlers).
pub const RATTLER_FRACTION: f64 = 0.02;

/// Kinetic energy (translation + rotation) per unit mass of the slowest 98 % of the grains by
/// specific kinetic energy (J/kg).
pub fn bulk_ke_per_mass(p: &crate::engine::particles::Particles) -> f64 {
    let mut e: Vec<(f64, f64, f64)> = (0..p.len())
        .map(|s| {
            let ke = 0.5 * p.mass[s] * p.velocity[s].norm_squared()
                + 0.5 * p.inertia[s] * p.angular_velocity[s].norm_squared();
            (ke / p.mass[s], ke, p.mass[s])
        })
        .collect();
    e.sort_by(|a, b| a.0.total_cmp(&b.0));
    let keep = e.len() - (RATTLER_FRACTION * e.len() as f64).floor() as usize;
    let (ke, m) = e[..keep]
        .iter()
        .fold((0.0, 0.0), |acc, x| (acc.0 + x.1, acc.1 + x.2));
    if m > 0.0 { ke / m } else { 0.0 }
}
