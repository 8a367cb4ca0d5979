//! The world of one lifting-cylinder run as an engine scenario: the soil and 65Mn steel, their
//! two pairs (coarse grained, [`crate::engine::coarse_grain`]), the loose random fill inside the
//! tube (the scenario's factory), the steel plate and the tube's faces, the time step of the
//! preset's rule, gravity and the grid domain. The order is the order of the world: materials
//! soil then steel, pairs soil–soil then soil–steel, walls the plate then the tube's faces.

use std::ops::Range;

use nalgebra::Vector3;

use crate::engine::coarse_grain::{
    CoarseGrainParams, CoarseGrainRecord, CoarseGrainRule, coarse_grain,
};
use crate::engine::contact::ContactParams;
use crate::engine::contact::InteractionPair;
use crate::engine::material::Material;
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::{
    FactoryEntry, GeometryEntry, GuardSection, InteractionEntry, MaterialEntry, OutputSection,
    RegionEntry, RunSection, ScenarioFile, SizeDistributionEntry, TimeStepSection, Vec3,
    WorldSection,
};
use crate::engine::timestep::{rayleigh_time_step, stable_time_step};
use crate::{Result, SandfishError};

use super::protocol::scenario_of;
use super::repose_params::{GRAVITY_M_S2, ReposeRun, TimeStepRule, steel_65mn};

/// The scenario of a run and what its protocol needs to know of it.
#[derive(Debug, Clone)]
pub struct ReposeWorld {
    /// The world at step 0.
    pub scenario: Scenario,
    /// Wall indices of the tube's faces (the plate is wall 0).
    pub tube: Range<usize>,
    /// Smallest and largest sphere radius of the fill (m).
    pub r_min_m: f64,
    pub r_max_m: f64,
    /// The coarse-graining record (which parameters changed and why).
    pub coarse_grain: CoarseGrainRecord,
}

/// The grains after coarse graining: their sizes, the soil–soil surface energy and the record.
struct Grains {
    /// (diameter before coarse graining (m), mass fraction) of the paper's sandy loam.
    classes: Vec<(f64, f64)>,
    /// Smallest and largest diameter after coarse graining (m).
    d_min_m: f64,
    d_max_m: f64,
    surface_energy_pp_j_m2: f64,
    record: CoarseGrainRecord,
}

fn grains(run: &ReposeRun, soil: &Material) -> Result<Grains> {
    let f = &run.factors;
    let (scaled, record) = coarse_grain(
        &CoarseGrainParams {
            distribution: crate::study::theory::soil::paper_sandy_loam()?,
            surface_energy_pp_j_m2: f.surface_energy_j_m2,
            surface_energy_pw_j_m2: 0.0,
            particle_shear_modulus_pa: f.shear_modulus_pa,
            rolling_friction_pp: f.rolling_friction_pp,
            rolling_friction_pw: f.rolling_friction_pw,
            time_step_s: 0.1 * rayleigh_time_step(0.0005, soil),
        },
        run.preset.coarse_grain_k,
        CoarseGrainRule::FixedApparatus,
    )?;
    let d = scaled.distribution.classes().iter().map(|c| c.diameter_m);
    Ok(Grains {
        classes: crate::study::theory::soil::dem_size_distribution()?,
        d_min_m: d.clone().fold(f64::INFINITY, f64::min),
        d_max_m: d.fold(0.0, f64::max),
        surface_energy_pp_j_m2: scaled.surface_energy_pp_j_m2,
        record,
    })
}

/// The smallest stability bound over soil–soil and soil–steel contacts of the smallest sphere.
fn stability_bound(
    soil: &Material,
    steel: &Material,
    pairs: [&InteractionPair; 2],
    r_min: f64,
    v_max: f64,
) -> f64 {
    let m = soil.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r_min.powi(3);
    let cpp = ContactParams::between_particles(soil, soil, pairs[0], r_min, m, r_min, m);
    let cpw = ContactParams::particle_wall(soil, steel, pairs[1], r_min, m);
    stable_time_step(&cpp, v_max).min(stable_time_step(&cpw, v_max))
}

fn arr(v: Vector3<f64>) -> Vec3 {
    [v.x, v.y, v.z]
}

/// The lifting tube as `faces` bounded planes (rectangles) of `material`, forming a regular
/// polygonal prism of apothem `radius_m` and height `height_m` on z = 0, normals towards the
/// axis.
///
/// Why planes and not the triangulated [`crate::engine::geometry::shapes::cylinder`]: a moving
/// wall is tested against every sphere every step, and the mesh query costs about 6 µs per
/// sphere-step (the triangle grid's cells are sized by the largest sphere's reach, so a 50 mm
/// tube lands in a few cells holding most triangles), against about 0.9 µs for the rest of the
/// step; a plane costs one dot product. The faces touch each other at the polygon's corners
/// (half-width R·tan(π/n), 1 % wider so no sphere slips between faces); only spheres whose centre
/// projects inside a face's rectangle feel it, so the rim edge is not modelled (docs/repose.md).
pub fn lifting_tube(
    radius_m: f64,
    height_m: f64,
    faces: usize,
    material: &str,
) -> Result<Vec<GeometryEntry>> {
    if faces < 8 {
        return Err(SandfishError::invalid(
            "repose.cylinder_faces",
            faces,
            "at least 8",
        ));
    }
    let half_u = 1.01 * radius_m * (std::f64::consts::PI / faces as f64).tan();
    Ok((0..faces)
        .map(|i| {
            let phi = 2.0 * std::f64::consts::PI * i as f64 / faces as f64;
            let radial = Vector3::new(phi.cos(), phi.sin(), 0.0);
            GeometryEntry::Plane {
                material: material.to_string(),
                point_m: arr(radial * radius_m + Vector3::new(0.0, 0.0, 0.5 * height_m)),
                normal: arr(-radial),
                half_extent_m: Some([half_u, 0.5 * height_m]),
                u_axis: Some(arr(Vector3::new(-phi.sin(), phi.cos(), 0.0))),
                motion: None,
            }
        })
        .collect())
}

/// The loose random packing inside the cylinder (radius 0.1 mm short of the faces).
fn fill_factory(run: &ReposeRun, grains: &Grains) -> FactoryEntry {
    let p = &run.preset;
    let (diameter_m, mass_fraction) = grains.classes.iter().cloned().unzip();
    FactoryEntry {
        material: "soil".into(),
        seed: run.seed,
        region: RegionEntry::Cylinder {
            base_center_m: [0.0; 3],
            radius_m: p.cylinder_radius_m - 1e-4,
            height_m: p.fill_height_m,
        },
        size_distribution: SizeDistributionEntry::Classes {
            diameter_m,
            mass_fraction,
            scale: p.coarse_grain_k,
        },
        count: None,
        mass_kg: None,
        packing_fraction: Some(p.fill_packing_fraction),
        velocity_m_s: [0.0; 3],
        max_attempts_per_particle: Some(100_000),
    }
}

/// The scenario file of `run` with step `dt_s` and largest radius `r_max_m` (the grid's margin
/// below the plate and above the fill). `[run]` is one step: the protocol's phases decide how
/// long the world runs.
fn scenario_file(
    run: &ReposeRun,
    materials: [&Material; 2],
    pairs: [&InteractionPair; 2],
    grains: &Grains,
    dt_s: f64,
    r_max_m: f64,
) -> Result<ScenarioFile> {
    let p = &run.preset;
    // The pile spreads to a few cylinder radii; the grid covers ±6 R and the fill height.
    let half = 6.0 * p.cylinder_radius_m;
    let plate = GeometryEntry::Plane {
        material: "steel".into(),
        point_m: [0.0; 3],
        normal: [0.0, 0.0, 1.0],
        half_extent_m: None,
        u_axis: None,
        motion: None,
    };
    let tube_height = p.fill_height_m + p.cylinder_headroom_m;
    let mut geometry = vec![plate];
    geometry.extend(lifting_tube(
        p.cylinder_radius_m,
        tube_height,
        p.cylinder_faces,
        "steel",
    )?);
    Ok(ScenarioFile {
        name: format!("repose_{}", p.name),
        description: String::new(),
        world: WorldSection {
            gravity_m_s2: [0.0, 0.0, -GRAVITY_M_S2],
            domain_min_m: [-half, -half, -2.0 * r_max_m],
            domain_max_m: [half, half, p.fill_height_m + 2.0 * r_max_m],
            rolling_resistance: p.rolling_resistance,
            twisting_resistance: p.twisting_resistance,
            ..WorldSection::default()
        },
        time_step: TimeStepSection {
            seconds: Some(dt_s),
            rayleigh_fraction: None,
            max_impact_velocity_m_s: Some(p.max_impact_velocity_m_s),
        },
        run: RunSection {
            duration_s: None,
            steps: Some(1),
        },
        materials: vec![
            MaterialEntry::of("soil", materials[0]),
            MaterialEntry::of("steel", materials[1]),
        ],
        interactions: [["soil", "soil"], ["soil", "steel"]]
            .into_iter()
            .zip(pairs)
            .map(|(names, pair)| InteractionEntry {
                jkr_friction_load: Some(p.jkr_friction_load),
                ..InteractionEntry::of(names, pair)
            })
            .collect(),
        particles: Vec::new(),
        factories: vec![fill_factory(run, grains)],
        geometry,
        outflow: None,
        guards: GuardSection::default(),
        output: OutputSection::default(),
    })
}

/// The time step of the preset's rule at smallest radius `r_min`.
fn time_step(
    run: &ReposeRun,
    materials: [&Material; 2],
    pairs: [&InteractionPair; 2],
    r_min: f64,
) -> f64 {
    let p = &run.preset;
    match p.time_step {
        TimeStepRule::RayleighFraction(x) => x * rayleigh_time_step(r_min, materials[0]),
        TimeStepRule::StabilityFraction(x) => {
            let [soil, steel] = materials;
            x * stability_bound(soil, steel, pairs, r_min, p.max_impact_velocity_m_s)
        }
    }
}

/// The smallest and largest radius of the scenario's spheres (m).
fn radius_range(scenario: &Scenario) -> (f64, f64) {
    let r = scenario.spheres().iter().map(|s| s.radius_m);
    (
        r.clone().fold(f64::INFINITY, f64::min),
        r.fold(0.0, f64::max),
    )
}

/// The scenario of `run`. Time step and grid margin depend on the fill's smallest and largest
/// radius; they are first taken at the smallest and largest class, and a fill that misses one of
/// them (a very small apparatus) is composed again at its own radii.
pub fn repose_scenario(run: &ReposeRun) -> Result<ReposeWorld> {
    let f = &run.factors;
    let soil = f.soil()?;
    let steel = steel_65mn();
    let grains = grains(run, &soil)?;
    let pp = f.pair_pp(grains.surface_energy_pp_j_m2, run.preset.jkr_model)?;
    let pw = f.pair_pw()?;
    let (materials, pairs) = ([&soil, &steel], [&pp, &pw]);
    let name = format!("repose scenario `{}`", run.preset.name);
    let compose = |r_min: f64, r_max: f64| -> Result<Scenario> {
        let dt = time_step(run, materials, pairs, r_min);
        scenario_of(
            &scenario_file(run, materials, pairs, &grains, dt, r_max)?,
            &name,
        )
    };
    let classes = (0.5 * grains.d_min_m, 0.5 * grains.d_max_m);
    let mut scenario = compose(classes.0, classes.1)?;
    let (r_min_m, r_max_m) = radius_range(&scenario);
    if (r_min_m, r_max_m) != classes {
        scenario = compose(r_min_m, r_max_m)?;
    }
    let first = 1;
    Ok(ReposeWorld {
        scenario,
        tube: first..first + run.preset.cylinder_faces,
        r_min_m,
        r_max_m,
        coarse_grain: grains.record,
    })
}
