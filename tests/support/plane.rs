//! A single sphere resting on (or moving along) the plane z = 0 under gravity, and a quasi-static
//! tilt of gravity that turns the plane into an incline: the set-up of the sliding, rolling and
//! incline tests.
#![allow(dead_code)] // each test file uses a subset

use nalgebra::Vector3;
use sandfish::engine::contact::InteractionPair;
use sandfish::engine::contact::hertz::hertz_normal_force;
use sandfish::engine::contact::mindlin::mindlin_tangential_stiffness;
use sandfish::engine::integrator::Integrator;
use sandfish::engine::material::{Material, effective_shear_modulus, effective_young_modulus};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

pub const G: f64 = 9.81;

/// Glass of Chung & Ooi test 1 (E 48 GPa, ν 0.20, ρ 2800 kg/m³), for sphere and plane.
pub fn glass() -> Material {
    Material::new(48e9 / 2.4, 0.20, 2800.0).unwrap()
}

/// Static Hertz overlap of a sphere of weight `load` (N) on a plane of the same material:
/// 4/3 E* √R δ^{3/2} = load, solved by bisection on the library's own force law.
pub fn static_overlap(material: &Material, radius: f64, load: f64) -> f64 {
    let e_star = effective_young_modulus(material, material);
    let closed = (3.0 * load / (4.0 * e_star * radius.sqrt())).powf(2.0 / 3.0);
    debug_assert!((hertz_normal_force(e_star, radius, closed) / load - 1.0).abs() < 1e-12);
    closed
}

/// A sphere of radius R resting under its weight on a plane of its own material: mass, inertia,
/// Hertz contact radius a = √(Rδ), lever ℓ = R − δ/2 and Mindlin stiffness S_t = 8G*a.
pub struct RestingSphere {
    pub mass: f64,
    pub inertia: f64,
    pub contact_radius: f64,
    pub lever: f64,
    pub s_t: f64,
}

/// [`RestingSphere`] of `material` and radius `r` under g = [`G`].
pub fn resting_sphere(material: &Material, r: f64) -> RestingSphere {
    let mass = material.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let delta = static_overlap(material, r, mass * G);
    let contact_radius = (r * delta).sqrt();
    RestingSphere {
        mass,
        inertia: 0.4 * mass * r * r,
        contact_radius,
        lever: r - 0.5 * delta,
        s_t: mindlin_tangential_stiffness(
            effective_shear_modulus(material, material),
            contact_radius,
        ),
    }
}

/// A sphere of radius `r` resting (at its static overlap) on the plane z = 0, gravity −g ẑ,
/// with velocity `v` and angular velocity `w`. The plane's contact law is `pair`.
pub fn sphere_on_plane(
    material: Material,
    pair: InteractionPair,
    r: f64,
    v: Vector3<f64>,
    w: Vector3<f64>,
    dt: f64,
) -> World {
    sphere_on_plane_with(Integrator::VelocityVerlet, material, pair, r, v, w, dt)
}

/// [`sphere_on_plane`] with a chosen integrator.
pub fn sphere_on_plane_with(
    integrator: Integrator,
    material: Material,
    pair: InteractionPair,
    r: f64,
    v: Vector3<f64>,
    w: Vector3<f64>,
    dt: f64,
) -> World {
    let mass = material.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let delta = static_overlap(&material, r, mass * G);
    let mut b = WorldBuilder::new();
    let m = b.add_material(material);
    b.set_interaction(m, m, pair);
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(0.0, 0.0, r - delta), r, m)
            .with_velocity(v)
            .with_angular_velocity(w),
    );
    b.add_wall(Wall::new(
        WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
        m,
    ));
    b.gravity(Vector3::new(0.0, 0.0, -G))
        .time_step(dt)
        .integrator(integrator)
        .max_impact_velocity(1.0)
        .domain(Vector3::repeat(-4.0 * r), Vector3::repeat(4.0 * r));
    b.build().unwrap()
}

/// Gravity of magnitude g tilted by `theta` from −ẑ towards +x̂: the horizontal plane becomes an
/// incline of angle θ whose down-slope direction is +x̂.
pub fn tilted_gravity(theta: f64) -> Vector3<f64> {
    Vector3::new(G * theta.sin(), 0.0, -G * theta.cos())
}

/// Turns gravity from the incline angle `from` to `to` (rad) at a constant rate over `steps`
/// steps (a quasi-static tilt table), then leaves it at `to`.
pub fn tilt(world: &mut World, from: f64, to: f64, steps: u64) {
    for k in 1..=steps {
        let theta = from + (to - from) * (k as f64 / steps as f64);
        world.set_gravity(tilted_gravity(theta)).unwrap();
        world.step().unwrap();
    }
}

/// Position, velocity and angular velocity of particle 0.
pub fn state(world: &World) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let p = world.particles();
    let s = p.slot_of(0).unwrap();
    (p.position[s], p.velocity[s], p.angular_velocity[s])
}
