//! Two-sphere elastic Hertz impact (e = 1) against the closed forms (Johnson 1985, §11.4):
//! δ_max = (15 m* v²/(16 E* √R*))^{2/5}, t_c = 2.87 (m*²/(R* E*² v))^{1/5}, and kinetic energy
//! returned in full. Set-up: Chung & Ooi (2011) test 1, glass spheres R = 10 mm at ±10 m/s.

mod common;

use common::{glass, run_impact, two_spheres};
use sandfish::engine::integrator::Integrator;
use sandfish::engine::material::effective_young_modulus;

const R: f64 = 0.01;
const V: f64 = 20.0; // relative approach speed, ±10 m/s each

/// Closed-form maximum overlap and exact duration coefficient.
struct Hertz {
    max_overlap: f64,
    /// (m*²/(R* E*² v))^{1/5}, the time unit of the duration formula.
    time_unit: f64,
}

fn hertz() -> Hertz {
    let g = glass();
    let e_star = effective_young_modulus(&g, &g);
    let mass = g.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (m_star, r_star) = (0.5 * mass, 0.5 * R);
    Hertz {
        max_overlap: (15.0 * m_star * V * V / (16.0 * e_star * r_star.sqrt())).powf(0.4),
        time_unit: (m_star * m_star / (r_star * e_star * e_star * V)).powf(0.2),
    }
}

/// The exact duration coefficient: t_c = 2 (δ_max/v) ∫₀¹ dx/√(1 − x^{5/2}), with
/// δ_max/v = (15/16)^{2/5} × time unit. Substituting x = 1 − s² removes the end singularity;
/// Simpson on 20 000 intervals is exact to ~1e-10.
fn exact_duration_coefficient() -> f64 {
    let f = |s: f64| {
        let x: f64 = 1.0 - s * s;
        let denom = 1.0 - x.powf(2.5);
        // Near s = 0: 1 − x^{5/2} ≈ (5/2) s², so the integrand 2s/√(…) → 2/√(5/2).
        if s < 1e-12 {
            2.0 / 2.5f64.sqrt()
        } else {
            2.0 * s / denom.sqrt()
        }
    };
    let n = 20_000;
    let h = 1.0 / n as f64;
    let mut sum = f(0.0) + f(1.0);
    for k in 1..n {
        sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    2.0 * (15.0f64 / 16.0).powf(0.4) * sum * h / 3.0
}

#[test]
fn duration_coefficient_is_2_87() {
    let c = exact_duration_coefficient();
    // The textbook 2.87 is this coefficient rounded to three figures.
    assert!((c - 2.87).abs() < 0.005, "coefficient {c}");
}

#[test]
fn elastic_impact_matches_hertz() {
    let h = hertz();
    let tc = exact_duration_coefficient() * h.time_unit;
    // dt = t_c/3500: duration is counted in whole steps (error ≤ dt = 0.03 %), and δ_max is
    // sampled within dt/2 of the peak, where δ is stationary (error ~ (π dt/t_c)²/8 ≈ 1e-7).
    let dt = tc / 3500.0;
    let mut world = two_spheres(glass(), 1.0, R, V, dt, Integrator::VelocityVerlet);
    let impact = run_impact(&mut world);

    let overlap_err = impact.max_overlap / h.max_overlap - 1.0;
    let duration_err = impact.duration / (2.87 * h.time_unit) - 1.0;
    let exact_duration_err = impact.duration / tc - 1.0;
    let energy_err = impact.energy_after / impact.energy_before - 1.0;
    println!(
        "δ_max {:.6e} m (closed form {:.6e}, rel {overlap_err:.2e}); t_c {:.6e} s \
         (2.87 formula rel {duration_err:.2e}, exact coefficient rel {exact_duration_err:.2e}); \
         energy rel {energy_err:.2e}",
        impact.max_overlap, h.max_overlap, impact.duration
    );
    // The specification's tolerance 0.5 %; the time-step errors above are far smaller.
    assert!(overlap_err.abs() < 0.005);
    assert!(duration_err.abs() < 0.005);
    // Against the unrounded coefficient the only error is the step count: 2 dt/t_c = 0.06 %.
    assert!(exact_duration_err.abs() < 2.0 / 3500.0);
    // Velocity Verlet's energy error over the impact is O((dt/t_c)²) (measured below to
    // converge at second order); at t_c/3500 it is far below the 1e-6 required.
    assert!(energy_err.abs() < 1e-6);
}

/// The energy error of velocity Verlet falls at least as dt² (second order), which is what
/// justifies reading the 1e-6 energy tolerance above as a time-step error.
///
/// Symplectic Euler is not tested separately here: from a force-free start it produces the same
/// positions as velocity Verlet (its velocities are Verlet's half-step velocities, which equal
/// the full-step ones wherever the force is zero), so every impact quantity measured before and
/// after contact agrees to round-off; `docs/time-integration.md` shows where they differ.
#[test]
fn energy_error_converges_with_dt() {
    let h = hertz();
    let tc = exact_duration_coefficient() * h.time_unit;
    let energy_error = |steps_per_contact: f64, integrator| {
        let mut world = two_spheres(glass(), 1.0, R, V, tc / steps_per_contact, integrator);
        let impact = run_impact(&mut world);
        (impact.energy_after / impact.energy_before - 1.0).abs()
    };
    let coarse = energy_error(100.0, Integrator::VelocityVerlet);
    let fine = energy_error(400.0, Integrator::VelocityVerlet);
    let observed = (coarse / fine).log(4.0);
    println!(
        "velocity Verlet: error {coarse:.3e} at t_c/100, {fine:.3e} at t_c/400, order {observed:.2}"
    );
    // Entry and exit fall at arbitrary phases within a step, which scatters the error around
    // its asymptotic law; half an order of slack covers that.
    assert!(observed > 1.5, "order {observed}");
    let euler = energy_error(100.0, Integrator::SymplecticEuler);
    // Same trajectory from a force-free start (see above), up to round-off in the velocity sums.
    assert!(
        (euler - coarse).abs() < 1e-12,
        "Euler {euler:e} Verlet {coarse:e}"
    );
}
