//! EDEM's constant directional torque (CDT) rolling resistance against rigid-body mechanics, in
//! the real World (analytic verification item 5 of the specification; derivation in docs/verification.md
//! §Rolling friction).
//!
//! A sphere rolling without slip on a plane feels the friction force f at the contact point and
//! the rolling torque μ_r N ℓ opposing ω (ℓ = R − δ/2, the World's centre-to-contact distance):
//!   m dv/dt = f,   I dω/dt = −ℓ f − μ_r N ℓ,   v = ℓ ω
//! ⇒ dv/dt = −μ_r N / (m (1 + I/(mℓ²))) = −μ_r g / (1 + I/(mℓ²))  (≈ −5/7 μ_r g).
//! On an incline θ (N = mg cos θ, gravity mg sin θ down the slope) the same balance gives
//!   dv/dt = g (sin θ − μ_r cos θ) / (1 + I/(mℓ²))
//! and at rest f = mg sin θ, ℓ f ≤ μ_r N ℓ: the sphere can rest iff tan θ ≤ μ_r. The inertia
//! cancels from the threshold (it is a static balance) and sets only the rate above it.
//!
//! The World applies the CDT as a per-particle constraint (src/contact/rolling.rs): the full
//! μ_r N ℓ opposite to the predicted spin while rolling, and exactly the torque that keeps the
//! spin at zero while the other torques stay below μ_r N ℓ. So a sphere that stops stays stopped,
//! and below tan θ = μ_r there is no creep: what moves is round-off.

#[path = "support/plane.rs"]
mod plane;

use nalgebra::Vector3;
use plane::{G, RestingSphere, glass, resting_sphere, sphere_on_plane, state, tilt};
use sandfish::engine::contact::hertz::{damping_beta, damping_coefficient};
use sandfish::engine::contact::mindlin::mindlin_tangential_stiffness;
use sandfish::engine::contact::rolling::{
    RollingResistance, elastic_plastic_rolling_torque, explicit_rolling_torque,
    liggghts_epsd2_rolling_torque, relative_spin_rolling_torque, rvd_rolling_torque,
};
use sandfish::engine::contact::{CohesionModel, ContactParams};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::effective_shear_modulus;
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::timestep::{
    rayleigh_time_step, rolling_spring_frequency_factor, stable_time_step, stable_time_step_for,
};
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::World;
use sandfish::engine::world::WorldBuilder;

const R: f64 = 0.005;
const MU_S: f64 = 0.5;
const MU_R: f64 = 0.1;
const E: f64 = 0.5;

fn rolling_pair() -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: E,
        static_friction: MU_S,
        rolling_friction: MU_R,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap()
}

fn resting() -> RestingSphere {
    resting_sphere(&glass(), R)
}

fn dt() -> f64 {
    0.1 * rayleigh_time_step(R, &glass())
}

/// Steps of the quasi-static tilt: 60 periods of the resting sphere's tangential spring (mass
/// m I/(I + mℓ²) of rolling without slip), as in tests/coulomb_sliding.rs.
fn ramp_steps() -> u64 {
    let c = resting();
    let m_t = c.mass * c.inertia / (c.inertia + c.mass * c.lever * c.lever);
    let period = 2.0 * std::f64::consts::PI * (m_t / c.s_t).sqrt();
    (60.0 * period / dt()) as u64
}

#[test]
fn rolling_sphere_decelerates_at_cdt_rate_and_stops_without_chatter() {
    let c = resting();
    let v0 = 0.05;
    let dt = dt();
    let mut world: World = sphere_on_plane(
        glass(),
        rolling_pair(),
        R,
        Vector3::new(v0, 0.0, 0.0),
        Vector3::new(0.0, v0 / c.lever, 0.0),
        dt,
    );
    let factor = 1.0 + c.inertia / (c.mass * c.lever * c.lever);
    let a = MU_R * G / factor;
    let t_stop = v0 / a;

    // Deceleration from the velocities at 20 % and 80 % of the stopping time.
    let n1 = (0.2 * t_stop / dt) as u64;
    let n2 = (0.8 * t_stop / dt) as u64;
    world.run(n1).unwrap();
    let (_, v1, _) = state(&world);
    let t1 = world.time();
    world.run(n2 - n1).unwrap();
    let (_, v2, _) = state(&world);
    let a_meas = (v1.x - v2.x) / (world.time() - t1);
    println!(
        "deceleration {a_meas:.6} vs {a:.6} m/s² (rel {:+.2e})",
        a_meas / a - 1.0
    );
    // The spring starts unloaded and rings once the rolling torque loads it: the centre
    // velocity swings by at most f/(m ω_t) (f = m a the friction force, ω_t = √(S_t/m_t),
    // m_t = m I/(I + mℓ²)), i.e. ~2e-5 m/s, against a velocity change of 0.6 v₀ = 0.03 m/s:
    // 2 × that amplitude is 1.4e-3 relative; by 0.2 t_stop (~200 spring periods) the ringing
    // has decayed anyway, leaving the dt error of the half-step torque (~1e-6).
    let m_t = c.mass * c.inertia / (c.inertia + c.mass * c.lever * c.lever);
    let ringing = a / (c.s_t / m_t).sqrt();
    assert!(
        (a_meas - a).abs() * (world.time() - t1) < 2.0 * ringing,
        "deceleration {a_meas}"
    );

    // Run to 1.2 t_stop, then watch for 0.5 t_stop: no reversal, no chatter.
    let n3 = (1.2 * t_stop / dt) as u64;
    world.run(n3 - n2).unwrap();
    let (x_stop, _, _) = state(&world);
    let mut max_spin: f64 = 0.0;
    let mut max_speed: f64 = 0.0;
    let hold = (0.5 * t_stop / dt) as u64;
    for _ in 0..hold {
        world.step().unwrap();
        let (_, v, w) = state(&world);
        max_spin = max_spin.max(w.norm());
        max_speed = max_speed.max(v.norm());
    }
    let (x_end, _, w_end) = state(&world);
    // Stopping distance of the rigid-body solution: v₀²/(2a) from the start.
    let x_rigid = v0 * v0 / (2.0 * a);
    println!(
        "stopped at x {:.6e} (rigid {x_rigid:.6e}); after: max |ω| {max_spin:.3e} rad/s, \
         max |v| {max_speed:.3e} m/s, drift {:.3e} m, final |ω| {:.3e}",
        x_stop.x,
        x_end.x - x_stop.x,
        w_end.norm()
    );
    // Stopping point: the deceleration holds to the relative tolerance above.
    assert!(
        (x_stop.x / x_rigid - 1.0).abs() < 1e-3,
        "x_stop {}",
        x_stop.x
    );
    // After the stop the remaining torque (the spring's, at most ℓ f with f = m a, as it
    // unloads) is below the capacity μ_r m g ℓ, so the constraint cancels it: the spin stays zero
    // up to the round-off of that cancellation, a few ulps of T dt / I (T dt / I = 1.5e-4 rad/s;
    // the old viscous regularisation left exactly that, ω = T dt / I).
    let spin_bound = 4.0 * f64::EPSILON * c.lever * c.mass * a * dt / c.inertia;
    assert!(
        max_spin <= spin_bound,
        "spin after stop {max_spin:e} > {spin_bound:e}"
    );
    assert!(w_end.norm() <= spin_bound, "final spin {:e}", w_end.norm());
}

/// A sphere resting on a plane turned into an incline of tan θ over `ramp` steps.
fn sphere_on_incline(tan_theta: f64, ramp: u64) -> World {
    let mut world = sphere_on_plane(
        glass(),
        rolling_pair(),
        R,
        Vector3::zeros(),
        Vector3::zeros(),
        dt(),
    );
    tilt(&mut world, 0.0, tan_theta.atan(), ramp);
    world
}

/// Runs `hold` steps; returns (down-slope distance, velocity gained, time, largest |ω|).
fn hold(world: &mut World, hold: u64) -> (f64, f64, f64, f64) {
    let (x0, v0, _) = state(world);
    let mut max_spin: f64 = 0.0;
    for _ in 0..hold {
        world.step().unwrap();
        max_spin = max_spin.max(state(world).2.norm());
    }
    let (x1, v1, _) = state(world);
    (x1.x - x0.x, v1.x - v0.x, hold as f64 * dt(), max_spin)
}

#[test]
fn sphere_rests_below_and_rolls_above_tan_theta_mu_r() {
    let c = resting();
    let dt = dt();
    let m_t = c.mass * c.inertia / (c.inertia + c.mass * c.lever * c.lever);
    let period = 2.0 * std::f64::consts::PI * (m_t / c.s_t).sqrt();
    // Quasi-static tilt over ~60 spring periods (as in tests/coulomb_sliding.rs): the spring
    // load follows m g sin θ to ~0.5 %, inside the ±2 % bracket.
    let ramp = (60.0 * period / dt) as u64;
    let hold_steps = (60.0 * period / dt) as u64;
    let factor = 1.0 + c.inertia / (c.mass * c.lever * c.lever);

    // Below: the constraint holds the torque ℓ m g sin θ < μ_r N ℓ at ω = 0. After the ramp the
    // spring's lag decays (tangential damping; 60 periods take it from ~1e-12 m to round-off);
    // then, over a long hold (0.1 s, 155 000 steps), nothing may move but round-off.
    let tan = 0.98 * MU_R;
    let theta = tan.atan();
    let mut world = sphere_on_incline(tan, ramp);
    hold(&mut world, ramp);
    let long = (0.1 / dt) as u64;
    let (creep, _, t, max_spin) = hold(&mut world, long);
    let (x, _, _) = state(&world);
    // What the old viscous regularisation (torque capped at I|ω|/dt per contact) gave here:
    // the fixed point ω = T dt/I, i.e. a creep at v_c = ℓ² m g sin θ dt / I (1.55e-6 m/s).
    let v_creep = c.lever * c.lever * c.mass * G * theta.sin() * dt / c.inertia;
    println!(
        "tan θ = 0.98 μ_r: moved {creep:.3e} m in {t:.3} s (viscous regularisation: {:.3e} m), \
         max |ω| {max_spin:.3e} rad/s",
        v_creep * t
    );
    // Round-off bound. The spring force f = m g sin θ balances gravity with ξ = f/S_t; an
    // update ξ += v_t dt smaller than half an ulp of ξ (≤ ε ξ / 2) is lost, and a damping force
    // c_t v below the round-off of the force sum (ε f) changes nothing, so the velocity can stall
    // at |v| ≤ ε f max(1/(S_t dt), 1/c_t) (8.4e-19 m/s here). Each drift step then moves the
    // centre by at most that times dt plus one rounding of x (ε|x|).
    let f = c.mass * G * theta.sin();
    let c_t = damping_coefficient(damping_beta(E), c.s_t, c.mass);
    let v_stall = f64::EPSILON * f * (1.0 / (c.s_t * dt)).max(1.0 / c_t);
    let bound = long as f64 * (v_stall * dt + f64::EPSILON * x.x.abs());
    println!("round-off bound {bound:.3e} m (stall speed {v_stall:.3e} m/s)");
    assert!(
        creep.abs() <= bound,
        "moved {creep:e} m > round-off bound {bound:e} m"
    );
    // The spin: the cancellation of T = ℓ f by the rolling torque leaves a few ulps of
    // T dt / I (3.1e-4 rad/s).
    let spin_bound = 4.0 * f64::EPSILON * c.lever * f * dt / c.inertia;
    assert!(max_spin <= spin_bound, "spin {max_spin:e} > {spin_bound:e}");

    // The wall feels the reaction of the rolling torque as well as of the force. The sphere is
    // in equilibrium, so about the plane's pivot o the wall's torque is that of the weight,
    // (x − o) × m g (7.0e-6 N·m); without the rolling couple (−ℓ f, the same size) it would be
    // ~0. Both sides are sums of terms ~7e-6 N·m at rest to round-off: 1e-12 relative.
    let wall = &world.walls()[0];
    let weight = world.particles().mass[0] * world.gravity();
    let expected = (x - wall.motion.pivot).cross(&weight);
    println!(
        "wall torque {:?} vs (x − o) × m g {expected:?}",
        wall.torque
    );
    assert!(
        (wall.torque - expected).norm() <= 1e-12 * expected.norm(),
        "wall torque {:?}",
        wall.torque
    );

    // Above: it rolls with dv/dt = g (sin θ − μ_r cos θ) / (1 + I/(mℓ²)).
    for tan in [1.02 * MU_R, 2.0 * MU_R] {
        let theta = f64::atan(tan);
        let mut world = sphere_on_incline(tan, ramp);
        let (dist, dv, t, _) = hold(&mut world, hold_steps);
        let a = G * (theta.sin() - MU_R * theta.cos()) / factor;
        println!(
            "tan θ = {:.2} μ_r: a {:.6e} vs {a:.6e} m/s² (rel {:+.2e}), {dist:.3e} m",
            tan / MU_R,
            dv / t,
            dv / t / a - 1.0
        );
        // Rolling at full CDT torque: the only departure is the spring's ringing after the
        // ramp (velocity amplitude ≤ f/(m ω_t), f = m g sin θ − m a) against dv = a t: the bound
        // is twice that amplitude, ~1 % at 1.02 μ_r, 1e-4 at 2 μ_r.
        let f = c.mass * (G * theta.sin() - a);
        let bound = 2.0 * f / (c.mass * (c.s_t / m_t).sqrt());
        assert!(
            (dv - a * t).abs() < bound,
            "dv {dv:e} vs {:e} ± {bound:e}",
            a * t
        );
        // Starting from rest or rolling down-slope (it may start during the ramp's end), it
        // covers at least a t²/2, less the ringing's displacement.
        assert!(
            dist > 0.5 * a * t * t - bound * t,
            "sphere did not roll: {dist:e} m"
        );
    }
}

#[test]
fn explicit_torque_is_the_cdt_opposite_to_the_current_spin() {
    let spin = Vector3::new(3.0, -4.0, 0.0);
    // Magnitude C, direction −ω̂ (|ω| = 5); one rounding of ω·(C/|ω|) per component.
    let tau = explicit_rolling_torque(2.0, spin);
    assert!((tau - Vector3::new(-1.2, 1.6, 0.0)).norm() <= 4.0 * f64::EPSILON);
    assert_eq!(
        explicit_rolling_torque(2.0, Vector3::zeros()),
        Vector3::zeros()
    );
}

#[test]
fn explicit_torque_variant_creeps_where_the_constraint_holds() {
    // The incline of `sphere_rests_below_and_rolls_above_tan_theta_mu_r` (tan θ = 0.98 μ_r),
    // switched to EDEM's explicit torque after the same quasi-static ramp: at rest the torque
    // is zero, gravity spins the sphere up by T dt/I, the next step's torque −μ_r N ℓ ω̂
    // overshoots, and the spin chatters about zero instead of staying there. The sphere moves
    // down the slope although tan θ < μ_r: the behaviour the constraint form removes
    // (docs/contact-models.md §Rolling), kept as an option to compare with EDEM.
    let c = resting();
    let dt = dt();
    let ramp = ramp_steps();
    let tan = 0.98 * MU_R;
    let mut world = sphere_on_incline(tan, ramp);
    hold(&mut world, ramp);
    world.set_rolling_resistance(RollingResistance::ExplicitTorque);
    assert_eq!(
        world.rolling_resistance(),
        RollingResistance::ExplicitTorque
    );
    let long = (0.1 / dt) as u64;
    let (creep, _, t, max_spin) = hold(&mut world, long);
    // Scale of the chatter: one step's spin-up T dt/I with T = ℓ m g sin θ.
    let theta = tan.atan();
    let chatter = c.lever * c.mass * G * theta.sin() * dt / c.inertia;
    println!(
        "explicit torque, tan θ = 0.98 μ_r: moved {creep:.3e} m in {t:.3} s, max |ω| \
         {max_spin:.3e} rad/s (one step's spin-up {chatter:.3e} rad/s)"
    );
    // Measured: 1.1e-7 m in 0.1 s, max |ω| 2 × T dt/I. The constraint's bound for the same hold
    // is below 1e-15 m (the test above), so 1e-9 m (100× below the measured creep) separates
    // the two behaviours with room for another platform's rounding.
    assert!(
        creep > 1e-9,
        "explicit torque held the sphere: moved {creep:e} m"
    );
    assert!(
        max_spin >= 0.5 * chatter,
        "no chatter: max |ω| {max_spin:e}"
    );
}

#[test]
fn relative_spin_torque_is_the_pairs_cdt_without_its_twist() {
    // Relative spin (3, 0, 4) rad/s, normal x̂: ŵ = (0.6, 0, 0.8), twist part 0.6 x̂ removed,
    // so τ_i = −μ_r N R* (0, 0, 0.8) with μ_r N = 2 N, R* = 0.5 m.
    let tau = relative_spin_rolling_torque(
        2.0,
        0.5,
        Vector3::new(3.0, 0.0, 4.0),
        Vector3::new(1.0, 0.0, 0.0),
    );
    assert!((tau - Vector3::new(0.0, 0.0, -0.8)).norm() <= 4.0 * f64::EPSILON);
    // No relative spin, or a pure twist: no torque.
    assert_eq!(
        relative_spin_rolling_torque(2.0, 0.5, Vector3::zeros(), Vector3::x()),
        Vector3::zeros()
    );
    assert!(
        relative_spin_rolling_torque(2.0, 0.5, Vector3::new(5.0, 0.0, 0.0), Vector3::x()).norm()
            <= 4.0 * f64::EPSILON
    );
}

/// Two equal spheres pressed together by an overlap `delta` along x̂, without gravity, turning
/// together as one rigid body at `spin` about ŷ about their common centre (each centre moving
/// at spin × its position): the contact point does not slip, so the only torque a step can
/// give is the rolling resistance.
fn rigidly_turning_pair(model: RollingResistance, spin: f64, delta: f64) -> World {
    let mat = glass();
    let mut b = WorldBuilder::new();
    let m = b.add_material(mat);
    b.set_interaction(m, m, rolling_pair());
    let w = Vector3::new(0.0, spin, 0.0);
    for side in [-1.0, 1.0] {
        let x = Vector3::new(side * (R - 0.5 * delta), 0.0, 0.0);
        b.add_sphere(
            SphereSpec::at_rest(x, R, m)
                .with_velocity(w.cross(&x))
                .with_angular_velocity(w),
        );
    }
    b.gravity(Vector3::zeros())
        .time_step(dt())
        .rolling_resistance(model)
        .max_impact_velocity(1.0)
        .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
    b.build().unwrap()
}

#[test]
fn relative_spin_variant_leaves_a_rigidly_turning_pair_alone_where_edem_s_form_brakes_it() {
    // LIGGGHTS's form acts on the relative spin ω_i − ω_j = 0; EDEM's form brakes each sphere's
    // own spin by μ_r N ℓ / I per unit time. One step, so that the pair's geometry has not moved.
    let (spin, delta) = (10.0, 1e-6);
    let mut turning: Vec<Vector3<f64>> = Vec::new();
    for model in [
        RollingResistance::RelativeSpin,
        RollingResistance::ExplicitTorque,
    ] {
        let mut world = rigidly_turning_pair(model, spin, delta);
        world.step().unwrap();
        let p = world.particles();
        turning.push(p.angular_velocity[p.slot_of(0).unwrap()]);
        turning.push(p.angular_velocity[p.slot_of(1).unwrap()]);
    }
    // EDEM's form: the spin falls by μ_r N ℓ dt / I (velocity Verlet: one full step of torque),
    // N the Hertz force at the overlap δ, ℓ = R − δ/2.
    let mat = glass();
    let e_star = sandfish::engine::material::effective_young_modulus(&mat, &mat);
    let n = sandfish::engine::contact::hertz::hertz_normal_force(e_star, 0.5 * R, delta);
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let expected = MU_R * n * (R - 0.5 * delta) * dt() / (0.4 * mass * R * R);
    println!(
        "spin change in one step: relative-spin form {:e}, {:e} rad/s; EDEM's form {:e}, {:e} \
         (expected {expected:e})",
        turning[0].y - spin,
        turning[1].y - spin,
        turning[2].y - spin,
        turning[3].y - spin
    );
    // Relative spin: no rolling torque. What changes the spin is the tangential spring of the
    // turning geometry (the centres move on a circle within the step, so the contact point
    // slips by O((ω dt)²) of the radius): measured 1.8e-9 of the spin, 5e-7 of EDEM's braking.
    for w in &turning[..2] {
        assert!((w.y - spin).abs() <= 1e-3 * expected, "{w:?}");
    }
    // The braking makes the contact slip by Δω ℓ, which the tangential damping and spring
    // resist within the step: measured 0.99 × the braking alone, so 2 % is allowed.
    for w in &turning[2..] {
        let drop = spin - w.y;
        assert!(
            (drop / expected - 1.0).abs() < 0.02,
            "{drop:e} vs {expected:e}"
        );
    }
}

#[test]
fn rvd_torque_is_edems_formula_on_the_unit_tangential_spin_sum() {
    // EDEM's RVD, written as the manual does: ω̂_rel = n × v_t/|v_t|, v_t = ½(ω_i + ω_j) × r_ij,
    // τ = −μ_r N R* ω̂_rel, here with r_ij = (R_i + R_j) n for radii 0.3 and 0.7 m.
    let n = Vector3::new(2.0, -1.0, 2.0) / 3.0;
    let (wi, wj) = (Vector3::new(3.0, 1.0, -2.0), Vector3::new(-1.0, 4.0, 0.5));
    let v_t = (wi + wj).cross(&(n * (0.3 + 0.7))) * 0.5;
    let w_rel = n.cross(&v_t) / v_t.norm();
    let (friction_load, arm) = (2.0, 0.3 * 0.7 / (0.3 + 0.7));
    let tau = rvd_rolling_torque(friction_load, arm, wi + wj, n);
    assert!((tau + w_rel * (friction_load * arm)).norm() <= 8.0 * f64::EPSILON);
    // Full magnitude μ_r N R* whatever the twist (the unit vector is taken after the
    // projection, where LIGGGHTS's form projects the unit vector and loses the twist's share).
    assert!((tau.norm() - friction_load * arm).abs() <= 4.0 * f64::EPSILON);
    // Two grains turning against each other as meshed gears, or an exact twist: no torque.
    // (Like every constant directional torque the law is discontinuous where its direction
    // vanishes: a twist about an oblique normal leaves a round-off tangential part, which gets
    // the full magnitude. The World's tests below turn spheres about axes the normal lies on.)
    assert_eq!(rvd_rolling_torque(2.0, 0.5, wi - wi, n), Vector3::zeros());
    let x = Vector3::x();
    assert_eq!(rvd_rolling_torque(2.0, 0.5, x * 5.0, x), Vector3::zeros());
}

#[test]
fn rvd_variant_brakes_a_rigidly_turning_pair_with_the_arm_r_star() {
    // Unlike LIGGGHTS's relative spin, ω_i + ω_j = 2ω here: the RVD brakes both spheres, with
    // the arm R* = R/2 where EDEM's Standard form uses ℓ = R − δ/2.
    let (spin, delta) = (10.0, 1e-6);
    let mut world = rigidly_turning_pair(RollingResistance::Rvd, spin, delta);
    world.step().unwrap();
    let mat = glass();
    let e_star = sandfish::engine::material::effective_young_modulus(&mat, &mat);
    let n = sandfish::engine::contact::hertz::hertz_normal_force(e_star, 0.5 * R, delta);
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let expected = MU_R * n * (0.5 * R) * dt() / (0.4 * mass * R * R);
    let p = world.particles();
    for id in [0, 1] {
        let drop = spin - p.angular_velocity[p.slot_of(id).unwrap()].y;
        // As for EDEM's form above: the braking makes the contact slip by Δω ℓ within the step,
        // which the tangential spring and damping resist (measured 0.99 × there), so 2 %.
        assert!(
            (drop / expected - 1.0).abs() < 0.02,
            "sphere {id}: {drop:e} vs {expected:e}"
        );
    }
}

#[test]
fn rvd_variant_leaves_meshed_gears_alone_where_the_relative_spin_form_brakes_them() {
    // Two spheres at fixed centres turning at ω and −ω about ŷ: their surfaces move together at
    // the contact (no slip), ω_i + ω_j = 0 and ω_i − ω_j = 2ω.
    let (spin, delta) = (10.0, 1e-6);
    let mut drops = Vec::new();
    for model in [RollingResistance::Rvd, RollingResistance::RelativeSpin] {
        let mat = glass();
        let mut b = WorldBuilder::new();
        let m = b.add_material(mat);
        b.set_interaction(m, m, rolling_pair());
        for side in [-1.0, 1.0] {
            let x = Vector3::new(side * (R - 0.5 * delta), 0.0, 0.0);
            b.add_sphere(
                SphereSpec::at_rest(x, R, m).with_angular_velocity(Vector3::new(
                    0.0,
                    side * spin,
                    0.0,
                )),
            );
        }
        b.gravity(Vector3::zeros())
            .time_step(dt())
            .rolling_resistance(model)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
        let mut world = b.build().unwrap();
        world.step().unwrap();
        let p = world.particles();
        let w = p.angular_velocity[p.slot_of(1).unwrap()];
        drops.push(spin - w.y);
    }
    let mat = glass();
    let e_star = sandfish::engine::material::effective_young_modulus(&mat, &mat);
    let n = sandfish::engine::contact::hertz::hertz_normal_force(e_star, 0.5 * R, delta);
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let braking = MU_R * n * (0.5 * R) * dt() / (0.4 * mass * R * R);
    println!(
        "gears, spin drop in one step: RVD {:e}, relative spin {:e} (braking {braking:e})",
        drops[0], drops[1]
    );
    // Without slip there is no tangential force either: the RVD spin changes by round-off
    // (measured: not at all). The relative-spin drop measured 0.99964 × the braking; 2 % as for
    // the rigid pair above.
    assert!(drops[0].abs() <= 1e-9 * braking, "RVD: {:e}", drops[0]);
    assert!(
        (drops[1] / braking - 1.0).abs() < 0.02,
        "relative spin: {:e}",
        drops[1]
    );
}

#[test]
fn per_contact_forms_do_not_resist_a_twist_on_a_wall_where_edem_s_standard_form_does() {
    // A sphere resting on the plane z = 0, spinning about the plane's normal: LIGGGHTS's wall
    // torque, EDEM's RVD and the two springs act on the tangential part of the spin only, EDEM's Standard form
    // (explicit) on the whole spin, braking it by μ_r N ℓ dt/I per step.
    let c = resting();
    let spin = 10.0;
    let braking = MU_R * c.mass * G * c.lever * dt() / c.inertia;
    let mut twist_left = Vec::new();
    for model in [
        RollingResistance::Rvd,
        RollingResistance::RelativeSpin,
        RollingResistance::RvdSpring,
        RollingResistance::RelativeSpinSpring,
        RollingResistance::ExplicitTorque,
    ] {
        let mut world = sphere_on_plane(
            glass(),
            rolling_pair(),
            R,
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, spin),
            dt(),
        );
        world.set_rolling_resistance(model);
        for _ in 0..10 {
            world.step().unwrap();
        }
        twist_left.push(world.particles().angular_velocity[0].z);
    }
    println!(
        "twist after 10 steps: {twist_left:?} (10 steps of braking {:e})",
        10.0 * braking
    );
    // Nothing else resists a twist (the tangential spring sees no slip at the contact point):
    // measured exactly 10 rad/s after the steps for all four per-contact forms.
    for w in &twist_left[..4] {
        assert!((w - spin).abs() <= 1e-9 * braking, "{w}");
    }
    // The sphere starts at its static overlap, so N = mg through the 10 steps: measured drop
    // 1.0000 × 10 steps of braking; 1 % allows for the overlap's small ringing.
    let drop = spin - twist_left[4];
    assert!((drop / (10.0 * braking) - 1.0).abs() < 0.01, "{drop:e}");
}

#[test]
fn rolling_spring_winds_up_on_the_tangential_rate_and_slips_at_its_limit() {
    // M ← rot(M) − k_r Δt s_t, |M| ≤ μ_r N R: k_r Δt = 0.5 N·m/(rad/s), limit 10 N·m, n = ẑ.
    let n = Vector3::z();
    let rate = Vector3::new(1.0, 2.0, 3.0);
    let mut m = Vector3::zeros();
    for step in 1..=4 {
        m = elastic_plastic_rolling_torque(m, rate, n, 0.5, 10.0);
        // Below the limit: the spring's torque is −k_r Δt × (steps) × the tangential rate; the
        // twist part (3 ẑ) never enters. Sums of halves: exact.
        assert_eq!(m, Vector3::new(-0.5, -1.0, 0.0) * step as f64);
    }
    // A pure twist leaves the spring as it is.
    assert_eq!(elastic_plastic_rolling_torque(m, n * 7.0, n, 0.5, 10.0), m);
    // Past the limit: scaled back onto |M| = μ_r N R along the trial torque, like the Coulomb
    // cut of the tangential spring (trial (−10, −20, 0), |trial| = 10√5).
    let slipped = elastic_plastic_rolling_torque(m, rate * 16.0, n, 0.5, 10.0);
    assert!((slipped.norm() - 10.0).abs() <= 4.0 * f64::EPSILON * 10.0);
    assert!((slipped - Vector3::new(-1.0, -2.0, 0.0) * (10.0 / 5f64.sqrt())).norm() <= 1e-14);
    // A stored torque off the current tangent plane (the contact turned) is carried onto it
    // with its length kept, so the spring neither twists nor relaxes by turning.
    let tilted = Vector3::new(3.0, 0.0, 4.0);
    let carried = elastic_plastic_rolling_torque(tilted, Vector3::zeros(), n, 0.5, 10.0);
    assert!((carried - Vector3::new(5.0, 0.0, 0.0)).norm() <= 4.0 * f64::EPSILON * 5.0);
    // No load, no torque.
    assert_eq!(
        elastic_plastic_rolling_torque(m, rate, n, 0.5, 0.0),
        Vector3::zeros()
    );
    // LIGGGHTS's epsd2 as it computes it: the same update on the tangent plane, but a stored
    // torque off it stays where it is (its part along n then twists the pair), and is capped
    // with that part included.
    assert_eq!(
        liggghts_epsd2_rolling_torque(Vector3::zeros(), rate, n, 0.5, 10.0),
        elastic_plastic_rolling_torque(Vector3::zeros(), rate, n, 0.5, 10.0)
    );
    assert_eq!(
        liggghts_epsd2_rolling_torque(tilted, Vector3::zeros(), n, 0.5, 10.0),
        tilted
    );
    let capped = liggghts_epsd2_rolling_torque(tilted * 3.0, Vector3::zeros(), n, 0.5, 10.0);
    assert!((capped - tilted * 2.0).norm() <= 4.0 * f64::EPSILON * 10.0);
}

#[test]
fn spring_forms_hold_a_sphere_on_an_incline_where_the_explicit_rvd_creeps() {
    // The incline of `sphere_rests_below_and_rolls_above_tan_theta_mu_r`, at tan θ = 0.4 μ_r,
    // held by the default constraint through the quasi-static ramp, then switched to a
    // per-contact form. The spring forms wind up to the gravity torque T = ℓ m g sin θ at a
    // rotation T/k_r (k_r = S_t R², the arm R at a wall) and hold; the explicit RVD, like EDEM's
    // explicit Standard torque, chatters and creeps. (At 0.4 μ_r even the undamped overshoot to
    // 2T stays below the limit μ_r N R, so the spring never slips; at 0.98 μ_r it slips while
    // winding up and holds after rolling 12.8 × T/k_r: measured, not asserted.)
    let c = resting();
    let dt = dt();
    let ramp = ramp_steps();
    let tan = 0.4 * MU_R;
    let theta = tan.atan();
    let torque = c.lever * c.mass * G * theta.sin();
    let wound = c.lever * torque / (c.s_t * R * R);
    let long = (0.1 / dt) as u64;
    let mut moved = Vec::new();
    for model in [
        RollingResistance::RvdSpring,
        RollingResistance::RelativeSpinSpring,
        RollingResistance::Rvd,
    ] {
        let mut world = sphere_on_incline(tan, ramp);
        hold(&mut world, ramp);
        world.set_rolling_resistance(model);
        let (first, _, _, _) = hold(&mut world, long / 2);
        let (second, _, _, max_spin) = hold(&mut world, long / 2);
        println!(
            "{model:?}: moved {first:.3e} m in the first 0.05 s, {second:.3e} m in the next, max \
             |ω| {max_spin:.3e} rad/s (wound-up rolling ℓ T/k_r = {wound:.3e} m)"
        );
        moved.push((first, second));
    }
    for &(first, second) in &moved[..2] {
        // The spring starts from zero at the switch, so the sphere rolls until the spring carries
        // T: by ℓ T/k_r (measured 1.001e-9 m for both, the swing damped within the first half by
        // the tangential damping it couples to), then stays: exactly still in the second half.
        // 1 % checks k_r = S_t R² (a factor 2 in the stiffness or the arm fails it).
        assert!((first / wound - 1.0).abs() < 0.01, "{first:e} vs {wound:e}");
        assert!(second.abs() <= 1e-3 * wound, "{second:e}");
    }
    let (first, second) = moved[2];
    // The explicit RVD keeps moving down the slope in both halves (measured 2.8e-8 and
    // 2.6e-8 m, 26 × the spring's whole excursion).
    assert!(
        first > 10.0 * wound && second > 10.0 * wound,
        "{first:e}, {second:e}"
    );
}

#[test]
fn rvd_spring_brakes_a_rigidly_turning_pair_as_the_rvd_once_wound_up_and_the_relative_spring_not() {
    // The rigid pair of `rvd_variant_brakes_a_rigidly_turning_pair_with_the_arm_r_star`. The RVD
    // spring winds up by k_r (2ω) Δt per step (k_r = S_t R*², R* = R/2) to its limit μ_r N R*,
    // after which it is the RVD's constant torque; the relative spin is zero, so LIGGGHTS's
    // epsd2 spring never winds up.
    let (spin, delta) = (10.0, 1e-6);
    let mat = glass();
    let e_star = sandfish::engine::material::effective_young_modulus(&mat, &mat);
    let n = sandfish::engine::contact::hertz::hertz_normal_force(e_star, 0.5 * R, delta);
    let s_t = mindlin_tangential_stiffness(
        effective_shear_modulus(&mat, &mat),
        (0.5 * R * delta).sqrt(),
    );
    let limit = MU_R * n * 0.5 * R;
    let wind_steps = (limit / (s_t * 0.25 * R * R * 2.0 * spin * dt())).ceil() as usize;
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let braking = 10.0 * limit * dt() / (0.4 * mass * R * R);
    let mut drops = Vec::new();
    for model in [
        RollingResistance::RvdSpring,
        RollingResistance::Rvd,
        RollingResistance::RelativeSpinSpring,
    ] {
        let mut world = rigidly_turning_pair(model, spin, delta);
        for _ in 0..2 * wind_steps {
            world.step().unwrap();
        }
        let before = world.particles().angular_velocity[0].y;
        for _ in 0..10 {
            world.step().unwrap();
        }
        drops.push(before - world.particles().angular_velocity[0].y);
    }
    println!(
        "wound up after {wind_steps} steps; spin drop over the next 10 steps: RVD spring {:e}, \
         RVD {:e}, relative spring {:e} (10 steps of braking alone {braking:e})",
        drops[0], drops[1], drops[2]
    );
    // Over these steps the braking makes the contact slip and the tangential spring turns part
    // of it back into spin (both drops ≈ 0.5 × the braking alone), the same for both RVD forms;
    // they differ through the first steps only, while the spring winds up and brakes less, so
    // less slip has built (measured: the spring's drop 3.2 % above the RVD's). 5 % holds that; a
    // wrong limit in the spring's path (e.g. the arm R for R*) would double the drop. The RVD's
    // own arm is checked absolutely by `rvd_variant_brakes_a_rigidly_turning_pair_with_the_arm_r_star`.
    assert!((drops[0] / drops[1] - 1.0).abs() < 0.05, "{drops:?}");
    assert!(drops[0] > 0.1 * braking, "{drops:?}");
    // The relative spin stays zero to the O((ω Δt)²) slip of the turning geometry (measured
    // 2.5e-4 of the braking; 1e-3 as for the relative-spin form above).
    assert!(drops[2].abs() <= 1e-3 * braking, "{:e}", drops[2]);
}

#[test]
fn a_rolling_spring_shortens_the_stable_step_by_its_wall_mode() {
    // Sphere on a wall, u = R θ: det(S_t [[1, −1], [−1, 2]] − ω² diag(m, 0.4 m)) = 0 has the
    // roots λ = ω² m/S_t of 0.4 λ² − 2.4 λ + 1 = 0; the larger, against 3.5 without the spring.
    let lambda = (2.4 + (2.4f64 * 2.4 - 1.6).sqrt()) / 0.8;
    assert!(
        (rolling_spring_frequency_factor() - (lambda / 3.5).sqrt()).abs() <= 4.0 * f64::EPSILON
    );
    // The World refuses, for a spring form only, a step between the two bounds.
    let mat = glass();
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let pair = rolling_pair();
    // The World checks the sphere against itself and against the wall; the pair is stiffer.
    let contacts = [
        ContactParams::between_particles(&mat, &mat, &pair, R, mass, R, mass),
        ContactParams::particle_wall(&mat, &mat, &pair, R, mass),
    ];
    let bound = |spring: bool| {
        contacts
            .iter()
            .map(|p| stable_time_step_for(p, 1.0, spring))
            .fold(f64::INFINITY, f64::min)
    };
    assert_eq!(bound(false), stable_time_step(&contacts[0], 1.0));
    let between = 0.9 * bound(false);
    assert!(between > bound(true));
    for model in [
        RollingResistance::Constraint,
        RollingResistance::Rvd,
        RollingResistance::RvdSpring,
        RollingResistance::RelativeSpinSpring,
    ] {
        let mut b = WorldBuilder::new();
        let m = b.add_material(mat);
        b.set_interaction(m, m, pair);
        b.add_sphere(SphereSpec::at_rest(Vector3::new(0.0, 0.0, R), R, m));
        b.add_wall(Wall::new(
            WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
            m,
        ));
        b.time_step(between)
            .rolling_resistance(model)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
        match (model.is_spring(), b.build()) {
            (false, Ok(_)) => {}
            (true, Err(e)) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("time_step") && msg.contains("rolling spring"),
                    "{msg}"
                );
            }
            (spring, other) => panic!("{model:?} (spring {spring}): {:?}", other.err()),
        }
    }
}
