//! Chung & Ooi (2011) impact-level benchmark tests 1–4 for DEM codes, with their published inputs,
//! run in the World (analytic verification item 6 of the specification). References are Hertz theory
//! (tests 1–2), the restitution input (test 3) and rigid-body impact theory in gross sliding
//! (test 4), derived in docs/verification.md §Chung–Ooi; figures: `cargo run --release --example
//! chung_ooi_figures`. Inputs are converted to sandfish's G = E/(2(1+ν)); gravity is off, as in
//! the benchmark; for tests 2–4 the plane has the sphere's material.

#[path = "support/chung_ooi.rs"]
mod chung_ooi;

use chung_ooi::*;
use nalgebra::Vector3;

/// Steps per Hertz contact duration. Velocity Verlet's global error is O((dt/t_c)²) ≈ 1e-6 at
/// this resolution (times an O(1) constant); the tolerances below are set from that and from
/// the measured values printed by each test.
const STEPS_PER_CONTACT: f64 = 1000.0;

/// Tests 1 and 2: maximum overlap, maximum force, duration and the whole force–time curve
/// against Hertz theory (the curve from an independent RK4 integration of m*δ'' = −F(δ), 20
/// substeps per step).
fn check_against_hertz(name: &str, rec: &ImpactRecord, hertz: &HertzImpact) {
    let reference = hertz.force_history(rec.dt, rec.force.len() - 1, 20);
    let worst = rec
        .force
        .iter()
        .zip(&reference)
        .map(|(f, g)| (f - g).abs())
        .fold(0.0, f64::max)
        / hertz.max_force;
    let f_max = rec.force.iter().cloned().fold(0.0, f64::max);
    println!(
        "{name}: δ_max {:.6e} vs {:.6e} ({:+.2e}); F_max {:.6e} vs {:.6e} ({:+.2e}); \
         t_c {:.6e} vs {:.6e} ({:+.2e}); max |F − F_Hertz|/F_max {worst:.2e}",
        rec.max_overlap,
        hertz.max_overlap,
        rec.max_overlap / hertz.max_overlap - 1.0,
        f_max,
        hertz.max_force,
        f_max / hertz.max_force - 1.0,
        rec.duration,
        hertz.duration,
        rec.duration / hertz.duration - 1.0
    );
    // The peak is sampled at the steps: an offset of up to dt/2 from the true peak lowers a
    // quadratic maximum by ≤ (π dt/t_c)²/8 ≈ 1.2e-6 relative; Verlet's O(dt²) error is of the
    // same size. 1e-5 is ~8× those and 500× tighter than the specification's 0.5 %.
    assert!(
        (rec.max_overlap / hertz.max_overlap - 1.0).abs() < 1e-5,
        "{name} δ_max"
    );
    // F ∝ δ^{3/2}: 1.5× the overlap error.
    assert!(
        (f_max / hertz.max_force - 1.0).abs() < 1.5e-5,
        "{name} F_max"
    );
    // The end of contact is interpolated linearly between steps; the overlap there is linear in
    // t up to O(t^{5/2}) terms, so the interpolation error is far below dt²/t_c.
    assert!(
        (rec.duration / hertz.duration - 1.0).abs() < 1e-5,
        "{name} t_c"
    );
    // Curve: pointwise, O((dt/t_c)²) ≈ 1e-6 of F_max, with the largest error where F changes
    // fastest; 1e-4 of F_max allows an O(1) constant ~100 and still resolves the line width of
    // any figure.
    assert!(
        worst < 1e-4,
        "{name}: force–time deviates {worst:e} of F_max"
    );
}

#[test]
fn test1_head_on_spheres_glass_and_limestone() {
    let (r, v) = (0.010, 10.0);
    for (name, mat) in [("glass", glass()), ("limestone", limestone())] {
        let hertz = hertz_two_spheres(&mat, r, 2.0 * v);
        let rec = head_on(mat, r, v, 1.0, hertz.duration / STEPS_PER_CONTACT);
        check_against_hertz(&format!("test 1 {name}"), &rec, &hertz);
        // e = 1: the spheres leave with their approach speed (energy: tests/analytic_hertz.rs);
        // Verlet's energy error after an impact at this resolution is ~1e-9 (docs/time-integration.md).
        assert!(
            (rec.velocity_after.x / -v - 1.0).abs() < 1e-6,
            "{name} rebound"
        );
    }
}

#[test]
fn test2_sphere_onto_plane_al_and_mg_alloys() {
    let (r, v) = (0.1, 0.2);
    for (name, mat) in [("Al alloy", al_alloy()), ("Mg alloy", mg_alloy())] {
        let hertz = hertz_sphere_plane(&mat, r, v);
        let rec = onto_plane(
            mat,
            r,
            Vector3::new(0.0, 0.0, -v),
            1.0,
            0.0,
            hertz.duration / STEPS_PER_CONTACT,
        );
        check_against_hertz(&format!("test 2 {name}"), &rec, &hertz);
        assert!(
            (rec.velocity_after.z / v - 1.0).abs() < 1e-6,
            "{name} rebound"
        );
    }
}

/// Test 3 inputs in the test (a fuller sweep is in the figures example). e = 0 is refused by
/// validation (β = ln e/√(ln²e + π²) needs ln e): the smallest input is 0.01.
const TEST3_RESTITUTIONS: [f64; 5] = [0.01, 0.2, 0.5, 0.8, 1.0];

#[test]
fn test3_restitution_al_oxide_and_cast_iron() {
    let (r, v) = (0.0025, 3.9);
    for (name, mat) in [("Al oxide", al_oxide()), ("cast iron", cast_iron())] {
        let hertz = hertz_sphere_plane(&mat, r, v);
        for e in TEST3_RESTITUTIONS {
            let run = |steps: f64| {
                let rec = onto_plane(
                    mat,
                    r,
                    Vector3::new(0.0, 0.0, -v),
                    e,
                    0.0,
                    hertz.duration / steps,
                );
                rec.velocity_after.z / v
            };
            let (coarse, fine) = (run(STEPS_PER_CONTACT), run(2.0 * STEPS_PER_CONTACT));
            // The damping force sees the half-step velocity: the error in e is first order in
            // dt (measured −1.10 %, −0.56 %, −0.28 % at e = 0.01 with 1000, 2000, 4000 steps per
            // elastic t_c — the damped contact lasts 2.6 t_c there). So the Richardson
            // extrapolation 2 e(dt/2) − e(dt) removes it, leaving the model's own error.
            let extrapolated = 2.0 * fine - coarse;
            println!(
                "test 3 {name}: e_in {e}: e_out {coarse:.6} (dt), {fine:.6} (dt/2), \
                 extrapolated {extrapolated:.6} (rel {:+.2e})",
                extrapolated / e - 1.0
            );
            // First order: halving dt halves the error (to within the O(dt²) remainder, i.e.
            // 10 % of the error at these resolutions), wherever the first-order term dominates;
            // for e ≥ 0.5 its coefficient is small (errors ≤ 2e-5 relative, sign-changing near
            // e = 0.8), so the check applies where the error exceeds 1e-4 of e.
            let (err_c, err_f) = (coarse - e, fine - e);
            assert!(
                err_c.abs() < 1e-4 * e || (err_c / err_f - 2.0).abs() < 0.2,
                "{name} e {e}: not first order ({err_c:e}, {err_f:e})"
            );
            // The extrapolated e: the specification asks 1 %; the O(dt²) remainder is ~1e-4 of e (the
            // e = 0.01 series above); 1e-3 is 10× that.
            assert!(
                (extrapolated / e - 1.0).abs() < 1e-3,
                "{name} e {e}: {extrapolated}"
            );
        }
    }
}

const SPEED: f64 = 3.9;
const R4: f64 = 0.0025;
const E4: f64 = 0.98;
const MU4: f64 = 0.092;

fn oblique(theta_deg: f64) -> ((f64, f64, f64), f64) {
    let theta = theta_deg.to_radians();
    let mat = al_oxide();
    let dt = hertz_sphere_plane(&mat, R4, SPEED).duration / STEPS_PER_CONTACT;
    let rec = onto_plane(
        mat,
        R4,
        Vector3::new(SPEED * theta.sin(), 0.0, -SPEED * theta.cos()),
        E4,
        MU4,
        dt,
    );
    let e_n = rec.velocity_after.z / (SPEED * theta.cos());
    (oblique_outcome(&rec, R4, SPEED, theta), e_n)
}

#[test]
fn test4_oblique_gross_sliding_matches_rigid_body_theory() {
    // Gross sliding throughout needs tan θ ≥ 7/2 μ(1+e) = 0.638, θ ≥ 32.5°.
    let mut last = (f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for theta_deg in [40.0, 60.0, 80.0] {
        let (sim, e_n) = oblique(theta_deg);
        // Rigid-body theory with the normal restitution the run realised (within 1e-3 of 0.98,
        // test 3), so that only the tangential physics is compared.
        let rigid = rigid_oblique(e_n, MU4, f64::to_radians(theta_deg));
        println!(
            "test 4 θ {theta_deg}°: e_t {:.6} vs {:.6}; Rω/V {:.6} vs {:.6}; rebound {:.4}° vs {:.4}°",
            sim.0,
            rigid.0,
            sim.1,
            rigid.1,
            sim.2.to_degrees(),
            rigid.2.to_degrees()
        );
        // In gross sliding F_t = μ N_elastic at every step; the damping part of N integrates to
        // zero over a loop (its coefficient depends on δ alone: ∫c(δ) dδ = 0), so the tangential
        // impulse is exactly μ(1+e)m v_n up to the O(dt²) quadrature of the force. The torque's
        // lever arm is R − δ/2, not R: ω' is low by the force-weighted mean of δ/(2R), at most
        // δ_max/(2R) = 2.2e-3 at normal incidence. Tolerances: 1e-4 on e_t (no lever-arm
        // effect), 2.5e-3 relative on ω', and the rebound angle's tangent with the same
        // absolute error carried through atan (e·v_n in the denominator).
        assert!(
            (sim.0 - rigid.0).abs() < 1e-4,
            "θ {theta_deg}: e_t {}",
            sim.0
        );
        assert!(
            (sim.1 / rigid.1 - 1.0).abs() < 2.5e-3,
            "θ {theta_deg}: ω {}",
            sim.1
        );
        let tan_err = (sim.2.tan() - rigid.2.tan()).abs();
        let tan_bound = 2.5e-3 * rigid.1 / (E4 * f64::to_radians(theta_deg).cos()) + 1e-4;
        assert!(tan_err < tan_bound, "θ {theta_deg}: rebound {}", sim.2);
        // Monotonic trends of the theory: e_t rises, ω falls (∝ cos θ), rebound angle rises.
        assert!(
            sim.0 > last.0 && sim.1 < last.1 && sim.2 > last.2,
            "θ {theta_deg}: trend"
        );
        last = sim;
    }
}

#[test]
fn test4_oblique_below_gross_sliding_shows_mindlin_compliance() {
    // Below the limit rigid-body theory (no tangential compliance) has the sphere leave rolling:
    // e_t = 5/7, Rω'/V = 5/7 sin θ, rebound angle 0. Maw, Barber & Fawcett (1976): the tangential
    // compliance stores energy that is returned, reversing the contact point's tangential
    // velocity at small incidence — a negative rebound angle, and, since the impulse relations
    // v_t' = v_t − J/m, Rω' = 5/2 J/m hold for any J, e_t below 5/7 and Rω' above 5/7 v_t.
    // Those signs are what is tested, in the partial-slip range 15°–25° (ψ = tan θ/(μ(1+e))
    // = 1.5–2.6, below the gross-sliding 3.5) where Maw's theory puts the negative minimum of
    // the rebound angle. Their size depends on the stick–slip history, which sandfish's
    // incremental spring approximates. Below ~8° the World's no-slip spring completes nearly a
    // full tangential period within the contact (u'/u₀ ≈ +0.9; the no-slip limit is checked
    // against an independent integration in the next test), so the rebound angle there is
    // positive: the incremental Mindlin spring without micro-slip differs from Maw et al. there.
    for theta_deg in [15.0, 20.0, 25.0] {
        let (sim, _) = oblique(theta_deg);
        let vt = f64::to_radians(theta_deg).sin();
        println!(
            "test 4 θ {theta_deg}°: e_t {:.5} (rigid 5/7 = 0.71429); Rω/V {:.5} (rigid {:.5}); \
             rebound {:.3}° (rigid 0)",
            sim.0,
            sim.1,
            5.0 / 7.0 * vt,
            sim.2.to_degrees()
        );
        assert!(sim.2 < 0.0, "θ {theta_deg}: rebound angle {}", sim.2);
        assert!(sim.0 < 5.0 / 7.0, "θ {theta_deg}: e_t {}", sim.0);
        assert!(sim.1 > 5.0 / 7.0 * vt, "θ {theta_deg}: ω {}", sim.1);
    }
}

/// No-slip limit of test 4's set-up (μ huge, e = 1, θ = 2°): the World's incremental Mindlin
/// spring coupled to the sphere's rotation, against an independent RK4 integration of the same
/// equations: m δ'' = −4/3 E*√R δ^{3/2}; ξ' = u = v_t − ℓω; m v_t' = F_t; I ω' = −ℓ F_t;
/// F_t = −8G*√(Rδ) ξ; ℓ = R − δ/2. It is what makes the rebound angle positive below ~8°
/// (docs/verification.md): the tangential oscillation completes most of a period in the contact.
#[test]
fn test4_no_slip_limit_matches_independent_integration() {
    use sandfish::engine::material::{effective_shear_modulus, effective_young_modulus};
    let theta = 2f64.to_radians();
    let mat = al_oxide();
    let hertz = hertz_sphere_plane(&mat, R4, SPEED);
    let dt = hertz.duration / STEPS_PER_CONTACT;
    let (vn0, vt0) = (SPEED * theta.cos(), SPEED * theta.sin());
    let rec = onto_plane(mat, R4, Vector3::new(vt0, 0.0, -vn0), 1.0, 1e6, dt);
    let u_world = rec.velocity_after.x - R4 * rec.angular_velocity_after.y;

    let (e_s, g_s) = (
        effective_young_modulus(&mat, &mat),
        effective_shear_modulus(&mat, &mat),
    );
    let m = sphere_mass(&mat, R4);
    let inertia = 0.4 * m * R4 * R4;
    // State y = [δ, δ', ξ, v_t, ω].
    let rhs = |y: [f64; 5]| -> [f64; 5] {
        let d = y[0].max(0.0);
        let lever = R4 - 0.5 * d;
        let f_n = 4.0 / 3.0 * e_s * R4.sqrt() * d.powf(1.5);
        let f_t = -8.0 * g_s * (R4 * d).sqrt() * y[2];
        [
            y[1],
            -f_n / m,
            y[3] - lever * y[4],
            f_t / m,
            -lever * f_t / inertia,
        ]
    };
    let h = dt / 20.0;
    let mut y = [0.0, vn0, 0.0, vt0, 0.0];
    loop {
        let add = |a: [f64; 5], b: [f64; 5], s: f64| std::array::from_fn(|i| a[i] + s * b[i]);
        let k1 = rhs(y);
        let k2 = rhs(add(y, k1, 0.5 * h));
        let k3 = rhs(add(y, k2, 0.5 * h));
        let k4 = rhs(add(y, k3, h));
        let next: [f64; 5] =
            std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if next[0] < 0.0 {
            break;
        }
        y = next;
    }
    let u_ref = y[3] - R4 * y[4];
    println!(
        "no-slip limit θ 2°: u'/u₀ World {:.6}, reference {:.6}; Rω'/V World {:.6}, reference {:.6}",
        u_world / vt0,
        u_ref / vt0,
        R4 * rec.angular_velocity_after.y / SPEED,
        R4 * y[4] / SPEED
    );
    // The reference stops within one RK4 substep (dt/20) of separation, where F_t → 0 as
    // δ^{1/2}; with e = 1 there is no velocity-dependent force, so the World is second order in
    // dt: O((dt/t_c)²) ≈ 1e-6 of u₀ times an O(1) constant. Measured 6e-6; 1e-4 allows a
    // constant ~100 and still detects any error in the spring–rotation coupling (a lever arm R
    // instead of R − δ/2 alone shifts u' by ~1e-3 of u₀).
    assert!(
        (u_world - u_ref).abs() < 1e-4 * vt0,
        "u' {u_world} vs {u_ref}"
    );
    assert!(
        (rec.angular_velocity_after.y - y[4]).abs() < 1e-4 * vt0 / R4,
        "ω' {} vs {}",
        rec.angular_velocity_after.y,
        y[4]
    );
    // And the sign the docs rely on: the contact point leaves moving forward.
    assert!(u_world > 0.5 * vt0);
}
