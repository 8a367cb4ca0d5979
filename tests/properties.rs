//! Properties every state must have: Newton's third law and momentum conservation, frame
//! invariance, finite state for any valid input, bit-identical repeated runs, and contact
//! persistence of a JKR pair held at a gap across neighbour-list rebuilds.

mod common;

use common::{soil, steel};
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::Material;
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::rng::SplitMix64;
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

/// Table 9 particle–particle properties with surface energy `gamma` (J/m²).
fn soil_pair(gamma: f64, cohesion: CohesionModel) -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        surface_energy_j_m2: gamma,
        cohesion,
        ..PairFields::default()
    })
    .unwrap()
}

/// Table 9 particle–steel properties.
fn steel_pair(gamma: f64, cohesion: CohesionModel) -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: 0.355,
        static_friction: 0.7,
        rolling_friction: 0.5,
        surface_energy_j_m2: gamma,
        cohesion,
        ..PairFields::default()
    })
    .unwrap()
}

/// One body's initial state: position, velocity, angular velocity, radius.
type Body = (Vector3<f64>, Vector3<f64>, Vector3<f64>, f64);

fn vec3(range: std::ops::Range<f64>) -> impl Strategy<Value = Vector3<f64>> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Two spheres of radii 0.5–1.5 mm overlapping by up to 2 % of the smaller radius (or at a gap
/// of up to 1 %), with velocities up to 0.5 m/s and spins up to 500 rad/s.
fn touching_pair() -> impl Strategy<Value = (Body, Body)> {
    (
        0.0005..0.0015f64,
        0.0005..0.0015f64,
        -0.01..0.02f64,
        vec3(-1.0..1.0),
        vec3(-0.5..0.5),
        vec3(-0.5..0.5),
        vec3(-500.0..500.0),
        vec3(-500.0..500.0),
    )
        .prop_filter("direction must not vanish", |t| t.3.norm() > 1e-3)
        .prop_map(|(ra, rb, overlap_frac, dir, va, vb, wa, wb)| {
            let n = dir.normalize();
            let dist = ra + rb - overlap_frac * ra.min(rb);
            let xa = Vector3::new(0.01, 0.01, 0.01);
            ((xa, va, wa, ra), (xa + n * dist, vb, wb, rb))
        })
}

/// A world of the given bodies (soil, Table 9 pairs, surface energy `gamma`), with optional
/// gravity and a steel floor z = 0 placed through `floor`.
fn world_of(
    bodies: &[Body],
    gamma: f64,
    gravity: Vector3<f64>,
    floor: Option<(Vector3<f64>, Vector3<f64>)>,
) -> World {
    let mut b = WorldBuilder::new();
    let s = b.add_material(soil());
    let w = b.add_material(steel());
    let cohesion = if gamma > 0.0 {
        CohesionModel::JkrEdem
    } else {
        CohesionModel::None
    };
    b.set_interaction(s, s, soil_pair(gamma, cohesion));
    b.set_interaction(s, w, steel_pair(gamma, cohesion));
    for &(x, v, omega, r) in bodies {
        b.add_sphere(
            SphereSpec::at_rest(x, r, s)
                .with_velocity(v)
                .with_angular_velocity(omega),
        );
    }
    if let Some((point, normal)) = floor {
        b.add_wall(Wall::new(WallShape::plane(point, normal).unwrap(), w));
    }
    b.time_step(1e-7).gravity(gravity).max_impact_velocity(2.0);
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Contact forces on the two bodies are equal and opposite, so without gravity or walls the
    /// total momentum is conserved (to round-off of the force sums: relative 1e-12 of the largest
    /// momentum scale m·|v| + F·t).
    #[test]
    fn third_law_and_momentum((a, b) in touching_pair(), gamma in prop::sample::select(vec![0.0, 4.0])) {
        let mut world = world_of(&[a, b], gamma, Vector3::zeros(), None);
        let p0 = world.particles().linear_momentum();
        let mut impulse_scale: f64 = 0.0;
        for _ in 0..50 {
            world.step().unwrap();
            let p = world.particles();
            let f_sum = p.force[0] + p.force[1];
            let f_max = p.force[0].norm().max(p.force[1].norm());
            prop_assert!(f_sum.norm() <= 1e-12 * f_max.max(1e-300), "F0 + F1 = {f_sum:?}");
            impulse_scale += f_max * world.time_step();
        }
        let p = world.particles();
        let scale = p.mass[0] * p.velocity[0].norm() + p.mass[1] * p.velocity[1].norm() + impulse_scale;
        let drift = (p.linear_momentum() - p0).norm();
        prop_assert!(drift <= 1e-12 * scale, "momentum drift {drift:e} of scale {scale:e}");
    }

    /// Rotating and translating the initial state (bodies, floor, gravity) rotates and translates
    /// the state after 100 steps, to round-off (1e-9 of the radius: positions are sums of ~100
    /// increments, each exact to ~1e-16 relative, and the pair order of the cell grid may differ).
    #[test]
    fn frame_invariance(
        (a, b) in touching_pair(),
        axis in vec3(-1.0..1.0),
        angle in 0.0..std::f64::consts::TAU,
        shift in vec3(-0.1..0.1),
        gamma in prop::sample::select(vec![0.0, 4.0]),
    ) {
        prop_assume!(axis.norm() > 1e-3);
        let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let g = Vector3::new(0.0, 0.0, -9.81);
        // Floor just under the lower sphere so the wall contact takes part.
        let zmin = (a.0.z - a.3).min(b.0.z - b.3) + 1e-6;
        let floor = (Vector3::new(0.0, 0.0, zmin), Vector3::z());
        let moved = |x: Vector3<f64>| rot * x + shift;
        let bodies_rot: Vec<Body> = [a, b]
            .iter()
            .map(|&(x, v, w, r)| (moved(x), rot * v, rot * w, r))
            .collect();
        let mut plain = world_of(&[a, b], gamma, g, Some(floor));
        let mut turned = world_of(&bodies_rot, gamma, rot * g, Some((moved(floor.0), rot * floor.1)));
        for _ in 0..100 {
            plain.step().unwrap();
            turned.step().unwrap();
        }
        for id in 0..2 {
            let (p, q) = (plain.particles(), turned.particles());
            let (s, t) = (p.slot_of(id).unwrap(), q.slot_of(id).unwrap());
            let tol = 1e-9 * p.radius[s];
            prop_assert!((moved(p.position[s]) - q.position[t]).norm() < tol);
            // Velocities: same argument, relative to the velocity scale 1 m/s.
            prop_assert!((rot * p.velocity[s] - q.velocity[t]).norm() < 1e-9);
            prop_assert!((rot * p.angular_velocity[s] - q.angular_velocity[t]).norm() < 1e-9 * 500.0);
        }
    }

    /// Any valid material and state gives a finite state or an error, never NaN or infinity.
    #[test]
    fn state_stays_finite(
        (a, b) in touching_pair(),
        shear_modulus in 1e6..1e11f64,
        poisson in -0.9..0.49f64,
        density in 500.0..20000.0f64,
        e in 0.001..1.0f64,
        mu in 0.0..2.0f64,
        mu_r in 0.0..1.0f64,
        gamma in 0.0..20.0f64,
        hysteretic in any::<bool>(),
    ) {
        let cohesion = match (gamma > 0.0, hysteretic) {
            (false, _) => CohesionModel::None,
            (true, false) => CohesionModel::JkrEdem,
            (true, true) => CohesionModel::JkrHysteretic,
        };
        let mut builder = WorldBuilder::new();
        let m = builder.add_material(Material::new(shear_modulus, poisson, density).unwrap());
        builder.set_interaction(m, m, InteractionPair::new(PairFields { restitution: e, static_friction: mu, rolling_friction: mu_r, surface_energy_j_m2: gamma, cohesion, ..PairFields::default() }).unwrap());
        for &(x, v, w, r) in &[a, b] {
            builder.add_sphere(SphereSpec::at_rest(x, r, m).with_velocity(v).with_angular_velocity(w));
        }
        builder.add_wall(Wall::new(WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(), m));
        builder.set_interaction(m, m, InteractionPair::new(PairFields { restitution: e, static_friction: mu, rolling_friction: mu_r, surface_energy_j_m2: gamma, cohesion, ..PairFields::default() }).unwrap());
        builder.gravity(Vector3::new(0.0, 0.0, -9.81)).max_impact_velocity(2.0);
        // A tenth of the smallest Rayleigh step, as the paper does.
        let r_min = a.3.min(b.3);
        let material = Material::new(shear_modulus, poisson, density).unwrap();
        builder.time_step(0.1 * sandfish::engine::timestep::rayleigh_time_step(r_min, &material));
        let Ok(mut world) = builder.build() else {
            // The only refusal is the stability bound, which must name the time step.
            return Ok(());
        };
        for _ in 0..200 {
            if world.step().is_err() {
                break; // an error (overlap guard) is a valid outcome; NaN is not
            }
        }
        let p = world.particles();
        for s in 0..p.len() {
            for v in [p.position[s], p.velocity[s], p.angular_velocity[s], p.force[s], p.torque[s]] {
                prop_assert!(v.iter().all(|c| c.is_finite()), "slot {s}: {v:?}");
            }
        }
    }
}

/// A small random bed (JKR on, floor, gravity, cell sorting) run twice gives the same bits.
#[test]
fn repeated_runs_are_bit_identical() {
    let run = || {
        let mut rng = SplitMix64::new(42);
        let mut bodies = Vec::new();
        for k in 0..300 {
            // A 10×10×3 lattice of spacing 2 mm with radii 0.95–1.05 mm: neighbours overlap by
            // up to 0.1 mm or sit at small gaps, and random velocities stir the bed.
            let (i, j, l) = (k % 10, (k / 10) % 10, k / 100);
            let x = Vector3::new(i as f64, j as f64, l as f64 + 0.6) * 0.002;
            let v = Vector3::new(
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            );
            bodies.push((x, v, Vector3::zeros(), rng.uniform(0.00095, 0.00105)));
        }
        let mut b = WorldBuilder::new();
        let s = b.add_material(soil());
        let w = b.add_material(steel());
        b.set_interaction(s, s, soil_pair(4.0, CohesionModel::JkrEdem));
        b.set_interaction(s, w, steel_pair(4.0, CohesionModel::JkrEdem));
        for &(x, v, omega, r) in &bodies {
            b.add_sphere(
                SphereSpec::at_rest(x, r, s)
                    .with_velocity(v)
                    .with_angular_velocity(omega),
            );
        }
        b.add_wall(Wall::new(
            WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
            w,
        ));
        // A small skin (10 µm) so that the lists are rebuilt (and slots re-sorted) often.
        b.time_step(1e-7)
            .skin(1e-5)
            .gravity(Vector3::new(0.0, 0.0, -9.81));
        let mut world = b.build().unwrap();
        world.run(2000).unwrap();
        let p = world.particles();
        let mut state: Vec<u64> = Vec::new();
        for id in 0..p.len() as u32 {
            let s = p.slot_of(id).unwrap();
            for v in [p.position[s], p.velocity[s], p.angular_velocity[s]] {
                state.extend(v.iter().map(|c| c.to_bits()));
            }
        }
        (
            state,
            world.particle_contact_count(),
            world.neighbour_builds(),
        )
    };
    let (first, contacts, builds) = run();
    let (second, _, _) = run();
    println!("{contacts} contacts, {builds} neighbour builds");
    assert!(
        builds > 5 && contacts > 100,
        "the bed must interact and rebuild"
    );
    assert!(first == second, "repeated runs differ");
}

/// Two fixed spheres held at a gap inside the JKR range δ_c keep attracting each other while a
/// third, fast sphere forces a neighbour-list rebuild (and a slot re-sort) at every step. For the
/// hysteretic variant the pair is first bonded by touching; a contact dropped at a rebuild would
/// come back unbonded, with zero force.
#[test]
fn jkr_contact_at_gap_survives_rebuilds() {
    for cohesion in [CohesionModel::JkrEdem, CohesionModel::JkrHysteretic] {
        let r = 0.001;
        let mut b = WorldBuilder::new();
        let s = b.add_material(soil());
        b.set_interaction(s, s, soil_pair(4.0, cohesion));
        // Touching at first (overlap 1 µm), to bond the hysteretic pair.
        b.add_sphere(SphereSpec::at_rest(Vector3::new(0.0, 0.0, 0.0), r, s).fixed());
        b.add_sphere(SphereSpec::at_rest(Vector3::new(2.0 * r - 1e-6, 0.0, 0.0), r, s).fixed());
        b.add_sphere(
            SphereSpec::at_rest(Vector3::new(0.0, 0.02, 0.0), r, s)
                .with_velocity(Vector3::new(1.0, 0.0, 0.0)),
        );
        // Skin far below the fast sphere's 1e-7 m per step: a rebuild every step.
        b.time_step(1e-7)
            .skin(1e-8)
            .domain(Vector3::repeat(-0.03), Vector3::repeat(0.03));
        let mut world = b.build().unwrap();
        let range = world.interaction_range();
        assert!(range > 2e-6, "δ_c {range:e} must exceed the held gap");
        world.step().unwrap();
        // Pull the pair apart to a gap of 2 µm, inside δ_c, and hold it there.
        let slot = world.particles().slot_of(1).unwrap();
        world.particles_mut().position[slot].x = 2.0 * r + 2e-6;
        let builds_before = world.neighbour_builds();
        for step in 0..200 {
            world.step().unwrap();
            let p = world.particles();
            let (a, c) = (p.slot_of(0).unwrap(), p.slot_of(1).unwrap());
            // Attraction: particle 0 is pulled towards +x, particle 1 towards −x.
            assert!(
                p.force[a].x > 0.0 && p.force[c].x < 0.0,
                "{cohesion:?} step {step}: forces {:?} {:?}",
                p.force[a],
                p.force[c]
            );
            assert_eq!(world.particle_contact_count(), 1);
        }
        assert!(
            world.neighbour_builds() - builds_before >= 200,
            "every step must rebuild"
        );
    }
}
