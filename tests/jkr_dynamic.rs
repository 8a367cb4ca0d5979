//! JKR cohesion in the World, dynamically (analytic verification item 3 of the specification, dynamic parts;
//! the static curve is in tests/analytic_jkr.rs; derivation in docs/jkr.md and
//! docs/verification.md §JKR).
//!
//! 1. EDEM variant: two spheres pulled apart under displacement control (both prescribed, one
//!    moving at constant speed) pass through the largest tension of the law, 3πγR*, and lose all
//!    force beyond δ_c.
//! 2. Hysteretic variant: the loop energy W = −∫_{δ_min}^0 F dδ integrated numerically from the
//!    force law, against `jkr_hysteretic_loop_energy`; undamped head-on impacts below the
//!    critical sticking velocity v_s = √(2W/m*) stay bonded, above it they separate with
//!    v_out = √(v² − v_s²) (energy balance).

use nalgebra::Vector3;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::jkr::{
    jkr_critical_sticking_velocity, jkr_edem_critical_overlap, jkr_force,
    jkr_hysteretic_loop_energy, jkr_overlap, jkr_pulloff_force, jkr_separation_overlap,
};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::{Material, effective_young_modulus};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::world::{World, WorldBuilder};

/// Table 9 soil (G 20 MPa, ν 0.4, ρ 2100 kg/m³), R = 1 mm, γ = 4 J/m² (the paper's values).
const R: f64 = 0.001;
const GAMMA: f64 = 4.0;

fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).unwrap()
}

fn mass() -> f64 {
    2100.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

/// Two spheres along x touching with overlap `overlap`; velocities ±v/2 (or sphere 1 prescribed
/// at +v with sphere 0 fixed when `prescribed`).
fn pair_world(cohesion: CohesionModel, overlap: f64, v: f64, prescribed: bool, dt: f64) -> World {
    let mut b = WorldBuilder::new();
    let m = b.add_material(soil());
    b.set_interaction(
        m,
        m,
        InteractionPair::new(PairFields {
            restitution: 1.0,
            static_friction: 0.0,
            rolling_friction: 0.0,
            surface_energy_j_m2: GAMMA,
            cohesion,
            ..PairFields::default()
        })
        .unwrap(),
    );
    let half = R - 0.5 * overlap;
    let (s0, s1) =
        if prescribed {
            (
                SphereSpec::at_rest(Vector3::new(-half, 0.0, 0.0), R, m).fixed(),
                SphereSpec::at_rest(Vector3::new(half, 0.0, 0.0), R, m)
                    .with_velocity(Vector3::new(v, 0.0, 0.0))
                    .fixed(),
            )
        } else {
            (
                SphereSpec::at_rest(Vector3::new(-half, 0.0, 0.0), R, m)
                    .with_velocity(Vector3::new(0.5 * v, 0.0, 0.0)),
                SphereSpec::at_rest(Vector3::new(half, 0.0, 0.0), R, m)
                    .with_velocity(Vector3::new(-0.5 * v, 0.0, 0.0)),
            )
        };
    b.add_sphere(s0);
    b.add_sphere(s1);
    b.time_step(dt)
        .max_impact_velocity(v.abs().max(0.01))
        .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
    b.build().unwrap()
}

fn overlap(w: &World) -> f64 {
    let p = w.particles();
    let (a, c) = (p.slot_of(0).unwrap(), p.slot_of(1).unwrap());
    p.radius[a] + p.radius[c] - (p.position[a] - p.position[c]).norm()
}

fn e_star() -> f64 {
    effective_young_modulus(&soil(), &soil())
}

#[test]
fn edem_jkr_displacement_controlled_separation_reaches_three_pi_gamma_r() {
    let r_star = 0.5 * R;
    let f_c = jkr_pulloff_force(GAMMA, r_star);
    let delta_c = jkr_edem_critical_overlap(e_star(), r_star, GAMMA);
    let delta_u = (GAMMA * GAMMA * r_star / (e_star() * e_star())).powf(1.0 / 3.0);
    // From δ = 3 δ_u (near zero load) to 1.1 δ_c in 20 000 steps: Δδ = 3e-4 δ_u per step.
    // Both spheres prescribed and e = 1 (no damping): the force is the law's at each δ.
    let (start, end) = (3.0 * delta_u, 1.1 * delta_c);
    let steps = 20_000u64;
    let dt = 1e-6;
    let v = (start - end) / (steps as f64 * dt);
    let mut world = pair_world(CohesionModel::JkrEdem, start, v, true, dt);
    let mut min_force = f64::INFINITY;
    let mut last_force_in_range = f64::NAN;
    let mut force_beyond: f64 = 0.0;
    for _ in 0..steps {
        world.step().unwrap();
        let p = world.particles();
        // Force on sphere 0 along +x (towards sphere 1): positive = attraction = tension.
        let tension = p.force[p.slot_of(0).unwrap()].x;
        let d = overlap(&world);
        if d >= delta_c {
            min_force = min_force.min(-tension);
            last_force_in_range = -tension;
        } else {
            force_beyond = force_beyond.max(tension.abs());
        }
    }
    println!(
        "largest tension {:.9e} N vs 3πγR* {f_c:.9e} (rel {:+.2e}); force at δ_c⁺ {:.4} F_c; \
         beyond δ_c {force_beyond:e} N, contacts {}",
        -min_force,
        -min_force / f_c - 1.0,
        last_force_in_range / f_c,
        world.particle_contact_count()
    );
    // Sampling the minimum with Δδ = 3e-4 δ_u: F(δ) ≈ F_min + ½F''(δ−δ_m)², F'' ~ F_c/δ_u², so
    // the sampled minimum is within ~1e-8 F_c; the rest is round-off. The specification asks 0.5 %; 1e-6
    // is what the sampling and the closed-form inversion allow.
    assert!(
        (-min_force / f_c - 1.0).abs() < 1e-6,
        "tension {}",
        -min_force
    );
    // Beyond δ_c the EDEM law gives no force, and the pair stops being a contact.
    assert_eq!(force_beyond, 0.0);
    assert_eq!(world.particle_contact_count(), 0);
}

/// W = −∫_{δ_min}^{0} F dδ along the stable branch, by composite Simpson in the contact radius:
/// δ(a) and F(a) are explicit, dδ = δ'(a) da, from a_s (δ_min, a³ = πγR*²/(4E*)) to a_t (δ = 0,
/// a³ = 4πγR*²/E*).
fn loop_energy_numerical(e_star: f64, r_star: f64, gamma: f64) -> f64 {
    let a_s = (std::f64::consts::PI * gamma * r_star * r_star / (4.0 * e_star)).cbrt();
    let a_t = (4.0 * std::f64::consts::PI * gamma * r_star * r_star / e_star).cbrt();
    let d_delta = |a: f64| {
        2.0 * a / r_star - 0.5 * (4.0 * std::f64::consts::PI * gamma / (e_star * a)).sqrt()
    };
    let integrand = |a: f64| -jkr_force(a, e_star, r_star, gamma) * d_delta(a);
    let n = 20_000;
    let h = (a_t - a_s) / n as f64;
    let mut sum = integrand(a_s) + integrand(a_t);
    for k in 1..n {
        sum += integrand(a_s + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    // Sanity: the end points are where the closed forms say.
    debug_assert!(jkr_overlap(a_t, e_star, r_star, gamma).abs() < 1e-12 * r_star);
    sum * h / 3.0
}

#[test]
fn hysteretic_loop_energy_and_sticking_velocity() {
    let r_star = 0.5 * R;
    let m_star = 0.5 * mass();
    let w_lib = jkr_hysteretic_loop_energy(e_star(), r_star, GAMMA);
    let w_num = loop_energy_numerical(e_star(), r_star, GAMMA);
    let f_u = std::f64::consts::PI * GAMMA * r_star;
    let delta_u = (GAMMA * GAMMA * r_star / (e_star() * e_star())).powf(1.0 / 3.0);
    let v_s = jkr_critical_sticking_velocity(e_star(), r_star, GAMMA, m_star);
    let f_c = 3.0 * f_u;
    let prefactor =
        v_s / (f_c.powi(5) / (e_star().powi(2) * r_star * m_star.powi(3))).powf(1.0 / 6.0);
    println!(
        "loop energy: library {w_lib:.9e} J, Simpson {w_num:.9e} J (rel {:+.2e}) = {:.5} πγR* δ_u; \
         v_s {v_s:.6} m/s = {prefactor:.5} (F_c⁵/(E*²R*m*³))^(1/6)",
        w_num / w_lib - 1.0,
        w_num / (f_u * delta_u)
    );
    // Simpson with 20 000 intervals on a smooth integrand (the a^{-1/2} term is bounded on
    // [a_s, a_t], a_s > 0): error ~h⁴, far below 1e-9.
    assert!((w_num / w_lib - 1.0).abs() < 1e-9, "loop energy");
    // The documented prefactor (src/contact/jkr.rs) to its printed 5 digits.
    assert!((prefactor - 1.0348).abs() < 5e-5, "prefactor {prefactor}");

    // Head-on impacts, undamped (e = 1), starting at touch (δ = 0, where the bond forms).
    let delta_min = jkr_separation_overlap(e_star(), r_star, GAMMA);
    for ratio in [0.9, 1.1] {
        let v = ratio * v_s;
        // 2000 steps per δ_u/v; the contact spans ~6 δ_u of approach and retreat.
        let dt = delta_u / v / 2000.0;
        let mut world = pair_world(CohesionModel::JkrHysteretic, 0.0, v, false, dt);
        let steps = 200_000u64; // ~100 δ_u/v: many oscillations if stuck
        let mut separated_at = None;
        for k in 0..steps {
            world.step().unwrap();
            if overlap(&world) < delta_min && world.particle_contact_count() == 0 {
                separated_at = Some(k);
                break;
            }
        }
        let p = world.particles();
        let v_rel = p.velocity[p.slot_of(1).unwrap()].x - p.velocity[p.slot_of(0).unwrap()].x;
        println!("v/v_s = {ratio}: separated at step {separated_at:?}, relative speed {v_rel:.6}");
        if ratio < 1.0 {
            // 19 % short of the loop energy: must stay bonded (a dt error in the energy of
            // ~1e-6 at 2000 steps per δ_u/v cannot make that up).
            assert!(
                separated_at.is_none(),
                "stuck pair separated at v = {ratio} v_s"
            );
        } else {
            // Separates carrying the surplus: ½m*v_out² = ½m*v² − W.
            let v_out = (v * v - v_s * v_s).sqrt();
            assert!(
                separated_at.is_some(),
                "pair did not separate at v = {ratio} v_s"
            );
            // The break is detected at the first step past δ_min, up to v dt late, while the
            // force is ~−5/9 F_c: an energy error ≤ 5/9 F_c v_out dt, so a relative speed error
            // ≤ that over m* v_out² (half the energy's relative error, doubled for safety);
            // plus 1e-6 for Verlet's energy error. Measured: 1.1e-4 against a bound of 1.4e-3.
            let tol = 5.0 / 9.0 * f_c * v_out * dt / (m_star * v_out * v_out) + 1e-6;
            assert!(
                (v_rel / v_out - 1.0).abs() < tol,
                "v_out {v_rel} vs {v_out} ± {tol:e}"
            );
        }
    }
}
