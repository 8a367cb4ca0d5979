//! Coulomb friction of the Mindlin spring against rigid-body mechanics, in the real World
//! (analytic verification item 4 of the specification; derivations in docs/verification.md §Coulomb).
//!
//! 1. A sphere launched sliding without spin on a horizontal plane slips while friction μN
//!    slows the centre and spins the sphere up, until the contact point stops slipping at
//!    t* = v₀/(μg(1 + mℓ²/I)) with v* = v₀/(1 + I/(mℓ²)); ℓ = R − δ/2 is the lever arm the
//!    World uses (centre to contact point), so for δ → 0 these are 2v₀/(7μg) and 5/7 v₀.
//! 2. A sphere with its rotation locked (a "block") on an incline made by tilting gravity
//!    quasi-statically: it sticks at tan θ = 0.98 μ_s and slides at 1.02 μ_s with
//!    a = g(sin θ − μ_s cos θ).

#[path = "support/plane.rs"]
mod plane;

use nalgebra::Vector3;
use plane::{G, glass, sphere_on_plane, state, static_overlap, tilt};
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::mindlin::mindlin_tangential_stiffness;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::effective_shear_modulus;
use sandfish::engine::timestep::rayleigh_time_step;

const R: f64 = 0.005;
const MU: f64 = 0.3;
/// e = 0.5: the tangential spring's oscillations decay within a few periods (ζ ≈ 0.2).
const E: f64 = 0.5;

fn friction_pair() -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: E,
        static_friction: MU,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap()
}

/// Mass, static overlap, lever arm ℓ = R − δ/2 and Mindlin stiffness S_t = 8G*√(Rδ) at rest.
fn resting_contact() -> (f64, f64, f64, f64) {
    let mat = glass();
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let delta = static_overlap(&mat, R, mass * G);
    let s_t = mindlin_tangential_stiffness(effective_shear_modulus(&mat, &mat), (R * delta).sqrt());
    (mass, delta, R - 0.5 * delta, s_t)
}

#[test]
fn sliding_sphere_starts_rolling_at_five_sevenths() {
    let v0 = 0.5;
    let dt = 0.1 * rayleigh_time_step(R, &glass());
    let mut world = sphere_on_plane(
        glass(),
        friction_pair(),
        R,
        Vector3::new(v0, 0.0, 0.0),
        Vector3::zeros(),
        dt,
    );
    let (mass, _delta, lever, s_t) = resting_contact();
    let inertia = 0.4 * mass * R * R;
    let k = mass * lever * lever / inertia; // 5/2 (ℓ/R)²
    let t_star = v0 / (MU * G * (1.0 + k));
    let v_star = v0 * k / (1.0 + k);

    // Slip velocity of the contact point: u = v_x − ℓ ω_y (branch −ℓ ẑ).
    let slip = |w: &sandfish::engine::world::World| {
        let (_, v, om) = state(w);
        v.x - lever * om.y
    };
    let mut u_prev = slip(&world);
    let mut t_roll = f64::NAN;
    let max_steps = (2.0 * t_star / dt) as u64;
    for _ in 0..max_steps {
        world.step().unwrap();
        let u = slip(&world);
        if u <= 0.0 {
            // Linear interpolation of the crossing within the step.
            t_roll = world.time() - dt * u / (u - u_prev);
            break;
        }
        u_prev = u;
    }
    let (_, v_roll, _) = state(&world);
    println!(
        "t_roll {t_roll:.9e} s vs {t_star:.9e} (rel {:+.2e}); v {:.9} vs {v_star:.9} (rel {:+.2e})",
        t_roll / t_star - 1.0,
        v_roll.x,
        v_roll.x / v_star - 1.0
    );
    // While slipping, |F_t| = μ_s N exactly (the Coulomb branch scales the trial force to the
    // limit) and N = mg (the sphere starts at its static overlap, friction is horizontal): the
    // slip decelerates at the rigid-body rate (measured: a_x = −μg to 10 digits). The spring
    // reaches the limit within μN/(S_t v₀) ≈ 1.5e-8 s, under one step. The end of slipping is
    // not sharp: the trial force is S_t ξ + c_t u, and once u falls below (c_t/S_t)·du/dt the
    // damper's share shrinks faster than the spring's grows, so the contact leaves the limit
    // early and the last of the slip relaxes visco-elastically on the time scale
    // τ = c_t/S_t = 2√(5/6)|β|√(m/S_t) (2.0e-5 s here). So |t − t*| ≤ τ + 2 dt (interpolation
    // within a step, half-step velocity lag); measured: +2.0e-6 s (3 steps, 0.1 τ).
    let beta = sandfish::engine::contact::hertz::damping_beta(E);
    let tau = 2.0 * (5.0f64 / 6.0).sqrt() * beta.abs() * (mass / s_t).sqrt();
    assert!((t_roll - t_star).abs() < tau + 2.0 * dt, "t_roll {t_roll}");
    // The centre decelerates at μg until then, so v at the crossing is within μg(τ + 2 dt).
    assert!(
        (v_roll.x - v_star).abs() < MU * G * (tau + 2.0 * dt),
        "v {}",
        v_roll.x
    );

    // After the crossing the spring (holding μN) rings about zero: the centre velocity swings by
    // at most μN/(m ω_t), ω_t = √(S_t/m_t), m_t = m I/(I + mℓ²) the mass the contact point
    // carries. Friction acts at the contact point, so the angular momentum about it,
    // m v ℓ + I ω, is conserved: the mean rolling speed is exactly v* whatever the ringing.
    // Check over 3 t* more: |v − v*| stays inside the ringing amplitude, decaying.
    let m_t = mass * inertia / (inertia + mass * lever * lever);
    let ringing = MU * G / (s_t / m_t).sqrt();
    let mut worst_late: f64 = 0.0;
    let steps_after = (3.0 * t_star / dt) as u64;
    for k in 0..steps_after {
        world.step().unwrap();
        let (_, v, om) = state(&world);
        let dev = (v.x - v_star).abs();
        assert!(
            dev <= ringing * 1.01,
            "step {k}: v {} deviates {dev:e} > ringing bound {ringing:e}",
            v.x
        );
        if k > steps_after / 2 {
            worst_late = worst_late.max(dev.max((lever * om.y - v_star).abs()));
        }
    }
    println!("ringing bound {ringing:.3e} m/s; worst |v − v*| late {worst_late:.3e}");
    // Late in the run (> 2.5 t*, ~ 1000 spring periods of damping ratio ~0.2) the ringing has
    // decayed to round-off; 1e-9 relative leaves room for the drift of an f64 sum over 1e6 steps.
    assert!(worst_late < 1e-9 * v_star, "still ringing: {worst_late:e}");
}

/// A rotation-locked sphere on an incline tilted from 0 to θ over `ramp` steps, then held for
/// `hold` steps. Returns (down-slope displacement during the hold, velocity gained in it).
fn block_on_incline(tan_theta: f64, ramp: u64, hold: u64) -> (f64, f64, f64) {
    let dt = 0.1 * rayleigh_time_step(R, &glass());
    let mut world = sphere_on_plane(
        glass(),
        friction_pair(),
        R,
        Vector3::zeros(),
        Vector3::zeros(),
        dt,
    );
    let slot = world.particles().slot_of(0).unwrap();
    world.particles_mut().lock_rotation(slot);
    tilt(&mut world, 0.0, tan_theta.atan(), ramp);
    let (x0, v0, _) = state(&world);
    world.run(hold).unwrap();
    let (x1, v1, w1) = state(&world);
    assert_eq!(w1, Vector3::zeros(), "rotation lock leaked");
    (x1.x - x0.x, v1.x - v0.x, hold as f64 * dt)
}

#[test]
fn locked_sphere_sticks_below_and_slides_above_friction_angle() {
    let (mass, _delta, _lever, s_t) = resting_contact();
    // Tangential period with the rotation locked (the contact carries the whole mass).
    let period = 2.0 * std::f64::consts::PI * (mass / s_t).sqrt();
    let dt = 0.1 * rayleigh_time_step(R, &glass());
    // Ramp over ~60 spring periods: the spring lags the load by ~ (c_t/S_t)·(rate of load), a
    // relative overshoot of order ζ·T_t/T_ramp ≈ 0.2/60/(2π) ≈ 5e-4, and the start of the
    // ramp excites ringing of relative amplitude ~ T_t/T_ramp/(2π) ≈ 3e-3, damped long before the
    // end. The normal force does not ring (the tilt changes N = mg cos θ by 4 % over the ramp, as
    // slowly). So the tangential load stays within ~0.5 % of m g sin θ and ±2 % brackets the
    // Coulomb limit tan θ = μ_s with room to spare; 1 % would still be safe, 0.1 % would not.
    let ramp = (60.0 * period / dt) as u64;
    let hold = (30.0 * period / dt) as u64;

    let (creep, dv, _) = block_on_incline(0.98 * MU, ramp, hold);
    // Sticking: during the hold only the elastic spring may give, by less than the static
    // deflection F/S_t = m g sin θ / S_t (already reached by the end of the ramp).
    let theta = (0.98 * MU).atan();
    let deflection = mass * G * theta.sin() / s_t;
    println!(
        "tan θ = 0.98 μ: creep {creep:.3e} m (static deflection {deflection:.3e}), Δv {dv:.3e}"
    );
    assert!(creep.abs() < deflection, "stuck block crept {creep:e} m");

    let (slide, dv, t) = block_on_incline(1.02 * MU, ramp, hold);
    let theta = (1.02 * MU).atan();
    let a = G * (theta.sin() - MU * theta.cos());
    println!(
        "tan θ = 1.02 μ: slid {slide:.3e} m, a {:.5} vs {a:.5} m/s² (rel {:+.2e})",
        dv / t,
        dv / t / a - 1.0
    );
    // Sliding: far beyond the elastic deflection, with the Coulomb acceleration. The load
    // exceeded μN only in the last ~2 % of the ramp, and then the block sits at the limit force
    // exactly, so the acceleration over the hold is the rigid-body one up to the normal-force
    // ringing and the step (< 1e-3 relative, far under the 2 % margin itself).
    assert!(
        slide > 100.0 * deflection,
        "block did not slide: {slide:e} m"
    );
    // Measured: +4.9e-5.
    assert!((dv / t / a - 1.0).abs() < 1e-3, "acceleration {}", dv / t);
}
