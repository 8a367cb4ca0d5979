//! Shared set-ups for the impact tests: two spheres head-on, or a sphere onto a plane, with no
//! gravity, measured from first touch to separation.
#![allow(dead_code)] // each test file uses a subset

use nalgebra::Vector3;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::integrator::Integrator;
use sandfish::engine::material::Material;
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

/// Chung & Ooi (2011) test 1 glass: E = 48 GPa, ν = 0.20, ρ = 2800 kg/m³ (G = E/(2(1+ν))).
pub fn glass() -> Material {
    Material::new(48e9 / 2.4, 0.20, 2800.0).unwrap()
}

/// Table 9 soil: G = 20 MPa, ν = 0.4, ρ = 2100 kg/m³.
pub fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).unwrap()
}

/// Table 9 steel: G = 79 GPa, ν = 0.3, ρ = 7850 kg/m³.
pub fn steel() -> Material {
    Material::new(79e9, 0.3, 7850.0).unwrap()
}

/// Frictionless, non-cohesive pair with restitution `e`.
pub fn pair(e: f64) -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: e,
        static_friction: 0.0,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap()
}

/// What an impact did.
#[derive(Debug, Clone, Copy)]
pub struct Impact {
    /// Largest overlap seen (m).
    pub max_overlap: f64,
    /// Time with overlap > 0 (s), counted in whole steps.
    pub duration: f64,
    /// Normal relative velocity after separation divided by that before (sign flipped).
    pub restitution: f64,
    /// Kinetic energy before and after (J).
    pub energy_before: f64,
    pub energy_after: f64,
}

/// Two equal spheres of radius `r` approaching head-on along x at relative speed `v`,
/// starting `gap_steps` steps of travel apart.
pub fn two_spheres(
    material: Material,
    e: f64,
    r: f64,
    v: f64,
    dt: f64,
    integrator: Integrator,
) -> World {
    let mut b = WorldBuilder::new();
    let m = b.add_material(material);
    b.set_interaction(m, m, pair(e));
    let gap = 2.0 * v * dt;
    let half = r + 0.5 * gap;
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(-half, 0.0, 0.0), r, m).with_velocity(Vector3::new(
            0.5 * v,
            0.0,
            0.0,
        )),
    );
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(half, 0.0, 0.0), r, m).with_velocity(Vector3::new(
            -0.5 * v,
            0.0,
            0.0,
        )),
    );
    b.time_step(dt)
        .integrator(integrator)
        .max_impact_velocity(v)
        .domain(Vector3::repeat(-4.0 * r), Vector3::repeat(4.0 * r));
    b.build().unwrap()
}

/// A sphere of radius `r` falling (without gravity) at speed `v` onto the plane z = 0.
pub fn sphere_on_plane(
    sphere: Material,
    wall: Material,
    e: f64,
    r: f64,
    v: f64,
    dt: f64,
    integrator: Integrator,
) -> World {
    let mut b = WorldBuilder::new();
    let s = b.add_material(sphere);
    let w = b.add_material(wall);
    b.set_interaction(s, w, pair(e));
    b.set_interaction(s, s, pair(e));
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(0.0, 0.0, r + 2.0 * v * dt), r, s)
            .with_velocity(Vector3::new(0.0, 0.0, -v)),
    );
    b.add_wall(Wall::new(
        WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
        w,
    ));
    b.time_step(dt)
        .integrator(integrator)
        .max_impact_velocity(v)
        .domain(Vector3::repeat(-4.0 * r), Vector3::repeat(4.0 * r));
    b.build().unwrap()
}

/// Overlap of the first two spheres, or of sphere 0 with the plane z = 0 if there is one.
fn overlap(world: &World) -> f64 {
    let p = world.particles();
    let a = p.slot_of(0).unwrap();
    if p.len() == 1 {
        return p.radius[a] - p.position[a].z;
    }
    let b = p.slot_of(1).unwrap();
    p.radius[a] + p.radius[b] - (p.position[a] - p.position[b]).norm()
}

/// Normal approach velocity: along x for two spheres, along −z for a sphere on the plane.
fn approach_speed(world: &World) -> f64 {
    let p = world.particles();
    let a = p.slot_of(0).unwrap();
    if p.len() == 1 {
        return -p.velocity[a].z;
    }
    let b = p.slot_of(1).unwrap();
    p.velocity[a].x - p.velocity[b].x
}

/// Runs until the bodies have touched and separated again.
pub fn run_impact(world: &mut World) -> Impact {
    let v_before = approach_speed(world);
    let energy_before = world.particles().kinetic_energy();
    let mut max_overlap: f64 = 0.0;
    let mut steps_in_contact = 0u64;
    let mut touched = false;
    for _ in 0..10_000_000u64 {
        world.step().unwrap();
        let d = overlap(world);
        if d > 0.0 {
            touched = true;
            steps_in_contact += 1;
            max_overlap = max_overlap.max(d);
        } else if touched {
            break;
        }
    }
    assert!(touched, "the bodies never met");
    Impact {
        max_overlap,
        duration: steps_in_contact as f64 * world.time_step(),
        restitution: -approach_speed(world) / v_before,
        energy_before,
        energy_after: world.particles().kinetic_energy(),
    }
}
