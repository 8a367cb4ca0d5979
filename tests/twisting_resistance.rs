//! Marshall's twisting spring–dashpot–slider against the mechanics of a sphere twisting on a plane
//! (derivation in docs/contact-models.md §Twisting, checks listed in docs/verification.md).
//!
//! A sphere of inertia I resting on a plane with the Hertz contact radius a = √(R δ) and load
//! N = mg, spinning at Ω about the plane's normal, feels only the twisting torque (its contact
//! point does not slip, so the tangential spring sees nothing):
//! - while the slider slips, the torque is M_c = ⅔ a μ_s N, so the spin falls linearly,
//!   Ω(t) = Ω₀ − M_c t / I, and stops at t = I Ω₀ / M_c;
//! - below the slider's limit and without damping (restitution 1), the twist is a harmonic
//!   oscillator of stiffness k_tw = ½ S_t a², Ω(t) = Ω₀ cos(√(k_tw/I) t).

#[path = "support/plane.rs"]
mod plane;

use nalgebra::Vector3;
use plane::{G, RestingSphere, glass, resting_sphere, sphere_on_plane};
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::twisting::{
    TwistingContact, TwistingResistance, marshall_twisting_torque, twist_rate,
};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::timestep::rayleigh_time_step;
use sandfish::engine::world::{World, WorldBuilder};

const R: f64 = 0.005;
const MU_S: f64 = 0.5;

fn resting() -> RestingSphere {
    resting_sphere(&glass(), R)
}

fn dt() -> f64 {
    0.1 * rayleigh_time_step(R, &glass())
}

/// The sphere on the plane, twisting at `spin` about the normal, with `restitution` and no
/// rolling friction (so that only the twisting law acts on the spin).
fn twisting_sphere(spin: f64, restitution: f64, model: TwistingResistance) -> World {
    let pair = InteractionPair::new(PairFields {
        restitution,
        static_friction: MU_S,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap();
    let mut world = sphere_on_plane(
        glass(),
        pair,
        R,
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, spin),
        dt(),
    );
    world.set_twisting_resistance(model);
    world
}

fn spin_z(world: &World) -> f64 {
    world.particles().angular_velocity[0].z
}

#[test]
fn marshall_update_is_a_spring_dashpot_below_its_limit_and_slides_at_two_thirds_mu_n_a() {
    let contact = TwistingContact {
        contact_radius: 1e-4,
        tangential_stiffness: 2e5,
        tangential_damping: 3.0,
        sliding_limit: 0.2,
        dt: 1e-6,
    };
    let a2 = 1e-8;
    let (k, c, limit) = (0.5 * 2e5 * a2, 0.5 * 3.0 * a2, 2.0 / 3.0 * 1e-4 * 0.2);
    // Below the limit: ψ ← ψ + Ω Δt, M = −k ψ − c Ω.
    let (torque, angle) = marshall_twisting_torque(1e-3, 5.0, &contact);
    let psi = 1e-3 + 5.0 * 1e-6;
    assert_eq!(angle, psi);
    assert!((torque - (-k * psi - c * 5.0)).abs() <= 1e-15 * limit);
    assert!(torque.abs() < limit);
    // Past the limit: |M| = ⅔ a μ_s N, opposite to the twist, and the angle truncated to what
    // the slider holds, so that the next step starts on the limit.
    let (torque, angle) = marshall_twisting_torque(0.5, 5.0, &contact);
    assert!((torque + limit).abs() <= 1e-15 * limit, "{torque}");
    assert!(
        (-k * angle - c * 5.0 - torque).abs() <= 1e-12 * limit,
        "{angle}"
    );
    let (torque, _) = marshall_twisting_torque(-0.5, -5.0, &contact);
    assert!((torque - limit).abs() <= 1e-15 * limit);
    // The rate is the relative spin about the normal; a pair turning rigidly together has none.
    let n = Vector3::new(0.0, 0.6, 0.8);
    let w = Vector3::new(1.0, 2.0, 3.0);
    assert_eq!(twist_rate(w, w, n), 0.0);
    assert!((twist_rate(w, Vector3::zeros(), n) - 3.6).abs() < 1e-15);
}

#[test]
fn a_twisting_sphere_on_a_plane_slows_at_two_thirds_mu_n_a_over_i_and_stops() {
    let c = resting();
    let limit = 2.0 / 3.0 * c.contact_radius * MU_S * c.mass * G;
    let stiffness = 0.5 * c.s_t * c.contact_radius * c.contact_radius;
    let deceleration = limit / c.inertia;
    let spin = 0.2;
    let stop_time = spin / deceleration;
    // The spring first winds up to the slider's limit, at the angle M_c/k_tw: after about
    // M_c/(k_tw Ω₀) (14 % of the stop time here), so the slope is measured from 0.3 to 0.6 of
    // the stop time, where the slider slips throughout.
    let winding = limit / (stiffness * spin);
    assert!(winding < 0.25 * stop_time, "{winding} {stop_time}");
    let mut world = twisting_sphere(spin, 0.5, TwistingResistance::Marshall);
    let mut free = twisting_sphere(spin, 0.5, TwistingResistance::None);
    let at = |fraction: f64| (fraction * stop_time / dt()) as u64;
    let run_to = |world: &mut World, free: &mut World, from: u64, to: u64| {
        for _ in from..to {
            world.step().unwrap();
            free.step().unwrap();
        }
        spin_z(world)
    };
    let early = run_to(&mut world, &mut free, 0, at(0.3));
    let late = run_to(&mut world, &mut free, at(0.3), at(0.6));
    let slope = (early - late) / ((at(0.6) - at(0.3)) as f64 * dt());
    println!(
        "stop time {stop_time:.4e} s, winding {winding:.3e} s; slope {slope:.6e} rad/s² \
         (⅔ a μ_s N / I = {deceleration:.6e})"
    );
    // The sphere starts at its static overlap, so N = mg and a = √(Rδ) up to the overlap's
    // small ringing (as in tests/rolling_friction.rs): 0.5 %.
    assert!((slope / deceleration - 1.0).abs() < 0.005);
    // Without a twisting law nothing resists the twist: to the bit.
    assert_eq!(spin_z(&free), spin);
    // It stops after I Ω₀ / M_c plus less than the winding time. The slider then holds, and the
    // spring, wound to M_c, unwinds: its energy ½ M_c²/k_tw swings the spin to at most
    // M_c/√(k_tw I), whatever Ω₀. The dashpot ½ c_t a² damps that swing at a ratio of order
    // a/R (≈ 6e-4 here), so over one period of the swing, 2π√(I/k_tw), its peak is within 10 % of the bound.
    let end = at(1.0) + (winding / dt()) as u64;
    run_to(&mut world, &mut free, at(0.6), end);
    let period = 2.0 * std::f64::consts::PI * (c.inertia / stiffness).sqrt();
    let mut largest = 0.0_f64;
    for _ in 0..(period / dt()) as u64 {
        world.step().unwrap();
        largest = largest.max(spin_z(&world).abs());
    }
    let swing = limit / (stiffness * c.inertia).sqrt();
    println!(
        "largest spin over one twist period ({period:.3e} s) after stopping: {largest:.4e} rad/s \
         (M_c/√(k_tw I) = {swing:.4e})"
    );
    assert!(
        largest <= swing * 1.001 && largest > 0.9 * swing,
        "{largest}"
    );
}

#[test]
fn an_undamped_twist_below_the_limit_swings_at_the_spring_frequency() {
    let c = resting();
    let stiffness = 0.5 * c.s_t * c.contact_radius * c.contact_radius;
    let frequency = (stiffness / c.inertia).sqrt();
    let limit = 2.0 / 3.0 * c.contact_radius * MU_S * c.mass * G;
    // Peak torque I Ω₀ ω_tw a third of the slider's limit: the swing stays elastic.
    let spin = limit / (3.0 * c.inertia * frequency);
    let mut world = twisting_sphere(spin, 1.0, TwistingResistance::Marshall);
    // The first zero of Ω₀ cos(ω_tw t) is at a quarter period; find the crossing step.
    let quarter = std::f64::consts::FRAC_PI_2 / frequency;
    let mut steps = 0_u64;
    while spin_z(&world) > 0.0 {
        world.step().unwrap();
        steps += 1;
        assert!(steps as f64 * dt() < 2.0 * quarter, "no zero crossing");
    }
    let crossing = steps as f64 * dt();
    println!(
        "quarter period {quarter:.6e} s, crossing after {crossing:.6e} s ({} steps)",
        steps
    );
    // Measured 8e-6 off; one step of resolution is dt/quarter = 2.4e-5, and the overlap's
    // ringing moves a (hence k_tw) slightly: allowed 1e-4, four steps.
    assert!((crossing / quarter - 1.0).abs() < 1e-4);
    // Undamped and elastic: the swing comes back to −Ω₀ at half a period. Velocity Verlet
    // keeps the amplitude to O((ω_tw Δt)²) ≈ 1e-9; allowed 1e-6 for the ringing of a.
    let mut lowest = 0.0_f64;
    for _ in 0..steps + steps / 10 {
        world.step().unwrap();
        lowest = lowest.min(spin_z(&world));
    }
    println!("lowest spin {lowest:.9e} against −Ω₀ = {:.9e}", -spin);
    assert!(
        (lowest / -spin - 1.0).abs() < 1e-6,
        "{lowest} against {spin}"
    );
}

#[test]
fn a_pair_twisting_against_each_other_exchanges_equal_and_opposite_torques() {
    // Two equal spheres overlapping along x, spinning at ±Ω about x (no gravity): the twisting
    // torques are equal and opposite, so the pair's angular momentum about x is conserved while
    // each spin is braked; turning together about x (Ω, Ω) they feel none.
    let mat = glass();
    let build = |w_i: f64, w_j: f64| {
        let mut b = WorldBuilder::new();
        let m = b.add_material(mat);
        let pair = InteractionPair::new(PairFields {
            restitution: 0.5,
            static_friction: MU_S,
            rolling_friction: 0.0,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
        .unwrap();
        b.set_interaction(m, m, pair);
        for (x, w) in [(-R + 1e-7, w_i), (R - 1e-7, w_j)] {
            b.add_sphere(
                SphereSpec::at_rest(Vector3::new(x, 0.0, 0.0), R, m)
                    .with_angular_velocity(Vector3::new(w, 0.0, 0.0)),
            );
        }
        b.time_step(dt())
            .twisting_resistance(TwistingResistance::Marshall)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
        b.build().unwrap()
    };
    let spins = |world: &World| {
        let p = world.particles();
        let (i, j) = (p.slot_of(0).unwrap(), p.slot_of(1).unwrap());
        (p.angular_velocity[i].x, p.angular_velocity[j].x)
    };
    let mut against = build(5.0, -5.0);
    let mut together = build(5.0, 5.0);
    for _ in 0..20 {
        against.step().unwrap();
        together.step().unwrap();
    }
    let (wi, wj) = spins(&against);
    println!("against: {wi} {wj}; together: {:?}", spins(&together));
    assert!(wi < 5.0 && wj > -5.0, "braked: {wi} {wj}");
    // Equal inertias: ΔΩ_i = −ΔΩ_j, to round-off of the spins.
    assert!(((wi - 5.0) + (wj + 5.0)).abs() <= 1e-12 * 5.0, "{wi} {wj}");
    assert_eq!(spins(&together), (5.0, 5.0));
}

#[test]
fn switching_the_model_off_and_on_starts_the_spring_unwound() {
    // Wound to the slider's limit, switched off and on again: the next step's torque is the
    // spring's from zero, k_tw Ω Δt + c_tw Ω, far below the limit M_c, not M_c.
    let c = resting();
    let limit = 2.0 / 3.0 * c.contact_radius * MU_S * c.mass * G;
    let stiffness = 0.5 * c.s_t * c.contact_radius * c.contact_radius;
    let spin = 0.2;
    let mut world = twisting_sphere(spin, 0.5, TwistingResistance::Marshall);
    let winding = limit / (stiffness * spin);
    for _ in 0..(2.0 * winding / dt()) as u64 {
        world.step().unwrap();
    }
    let before = spin_z(&world);
    world.step().unwrap();
    let on_the_limit = before - spin_z(&world);
    world.set_twisting_resistance(TwistingResistance::None);
    world.set_twisting_resistance(TwistingResistance::Marshall);
    let before = spin_z(&world);
    world.step().unwrap();
    let restarted = before - spin_z(&world);
    println!("spin lost in a step: on the limit {on_the_limit:e}, restarted {restarted:e}");
    // On the limit the step loses M_c Δt/I (to the ringing of N, 0.5 %). Restarted, the
    // velocity-Verlet step closes with half a kick of the old torque M_c and opens with half a
    // kick of the new one, k_tw Ω Δt + c_tw Ω ≈ 2.5e-3 M_c (the dashpot): half the loss and
    // 1.25e-3 (measured 0.50125). Kept wound, it would be the whole loss.
    assert!((on_the_limit / (limit * dt() / c.inertia) - 1.0).abs() < 0.005);
    assert!(
        (restarted / on_the_limit - 0.5).abs() < 0.005,
        "{restarted:e}"
    );
}
