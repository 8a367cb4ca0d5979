//! The wedge–soil force balance of §4.2, eqs (6)–(10) (docs/wedge-theory.md). All quantities are
//! closed-form; tolerances are f64 round-off of a few trigonometric evaluations (~1e-15 relative),
//! taken as 1e-12 (relative to forces of order 1 N), unless stated.

use sandfish::study::theory::wedge_balance::*;

const ROUND_OFF: f64 = 1e-12;

fn balance(alpha_deg: f64, phi_deg: f64, g: f64, tau: f64, s: f64) -> WedgeForceBalance {
    wedge_force_balance(&WedgeSoilInputs::from_degrees(
        alpha_deg, phi_deg, g, tau, s,
    ))
    .unwrap()
}

#[test]
fn hand_worked_case_alpha_30_phi_30() {
    // α = 30°, φ = 30° (μ = tan 30° = 0.577350), G = 2 N, τ = 1000 Pa, s = 1e-3 m² (τ s = 1 N).
    // β = 90 − 30 − 30 = 30°.  F = G sin β + τ s = 2·0.5 + 1 = 2 N.
    // F_N = F cos φ = 2·0.866025 = 1.732051 N;  F_f = F sin φ = 1 N  (= μ F_N = 0.577350·1.732051).
    // F_1 = F_N (sin α, cos α) + F_f (cos α, −sin α)
    //     = 1.732051·(0.5, 0.866025) + 1·(0.866025, −0.5) = (1.732051, 1.0) N, |F_1| = 2 N at 30°.
    // Slip-surface reaction G cos β = 1.732051 N.
    // W/h = G + τ s / sin β + F_f / sin α = 2 + 1/0.5 + 1/0.5 = 6 N.
    let b = balance(30.0, 30.0, 2.0, 1000.0, 1e-3);
    let sqrt3 = 3f64.sqrt();
    assert!((b.slip_angle_rad - 30f64.to_radians()).abs() < ROUND_OFF);
    assert!((b.lifting_force_n - 2.0).abs() < ROUND_OFF);
    assert!((b.normal_force_n - sqrt3).abs() < ROUND_OFF);
    assert!((b.friction_force_n - 1.0).abs() < ROUND_OFF);
    assert!((b.horizontal_force_n() - sqrt3).abs() < ROUND_OFF);
    assert!((b.vertical_force_n() - 1.0).abs() < ROUND_OFF);
    assert!((b.slip_surface_reaction_n - sqrt3).abs() < ROUND_OFF);
    assert!((b.lifting_work_per_height_n - 6.0).abs() < ROUND_OFF);
}

#[test]
fn eq9_angles_sum_to_90_and_beta_falls_as_alpha_grows() {
    let phi = 0.7f64.atan(); // Table 9 particle–steel static friction 0.7 → φ = 34.99°
    let mut previous = f64::INFINITY;
    for alpha_deg in [5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 55.0] {
        let alpha = f64::to_radians(alpha_deg);
        let beta = slip_angle_rad(alpha, phi).unwrap();
        assert!((alpha + beta + phi - std::f64::consts::FRAC_PI_2).abs() < ROUND_OFF);
        assert!(beta < previous, "β must decrease with α");
        previous = beta;
    }
    // α + φ ≥ 90°: no sliding solution.
    assert!(slip_angle_rad(56f64.to_radians(), phi).is_err());
    assert!(slip_angle_rad(60f64.to_radians(), 30f64.to_radians()).is_err());
}

#[test]
fn eqs_7_8_friction_is_tan_phi_times_normal_and_vanishes_without_friction() {
    for (alpha, phi) in [(20.0, 10.0), (40.0, 35.0), (70.0, 15.0), (10.0, 60.0)] {
        let b = balance(alpha, phi, 1.5, 300.0, 2e-3);
        let ratio = b.friction_force_n / b.normal_force_n;
        assert!(
            (ratio - f64::tan(phi.to_radians())).abs() < ROUND_OFF,
            "α {alpha} φ {phi}"
        );
        // Eq. 6 as a vector sum of two perpendicular parts: |F_1|² = F_N² + F_f² = F².
        let r = b.resultant_on_soil_n;
        assert!((r[0].hypot(r[1]) - b.lifting_force_n).abs() < ROUND_OFF);
        assert!((b.normal_force_n.hypot(b.friction_force_n) - b.lifting_force_n).abs() < ROUND_OFF);
        // F_1 (built from face geometry) points along β (eq. 9), an independent check.
        assert!((r[1].atan2(r[0]) - b.slip_angle_rad).abs() < ROUND_OFF);
    }
    let frictionless = balance(45.0, 0.0, 1.0, 100.0, 1e-3);
    assert_eq!(frictionless.friction_force_n, 0.0);
    // φ = 0: F_1 is the face normal, at β = 90° − α above horizontal.
    assert!((frictionless.slip_angle_rad - 45f64.to_radians()).abs() < ROUND_OFF);
}

#[test]
fn eq10_equilibrium_along_and_across_the_slip_direction() {
    let (g, tau, s) = (2.5, 800.0, 1.5e-3);
    let b = balance(25.0, 20.0, g, tau, s);
    let beta = b.slip_angle_rad;
    let d = [beta.cos(), beta.sin()]; // slip direction
    let nrm = [-beta.sin(), beta.cos()]; // normal to the slip surface (upward)
    let f1 = b.resultant_on_soil_n;
    let weight = [0.0, -g];
    let shear = [-tau * s * d[0], -tau * s * d[1]]; // opposes the slip
    let reaction = [
        b.slip_surface_reaction_n * nrm[0],
        b.slip_surface_reaction_n * nrm[1],
    ];
    for k in 0..2 {
        // F + G + τ s + (soil reaction) = 0, the full vector equilibrium.
        let sum = f1[k] + weight[k] + shear[k] + reaction[k];
        assert!(sum.abs() < ROUND_OFF, "component {k}: {sum}");
    }
}

#[test]
fn power_balance_with_the_velocity_triangle() {
    // Wedge power F_1·v_m equals lift + inter-particle shear power (F v_s) plus face friction power
    // (F_f v_e): an energy identity independent of how the forces were assembled.
    let v_m = 0.3; // m/s, the sandfish's top speed quoted in §2.1.1
    for (alpha, phi) in [(20.0, 35.0), (40.0, 35.0), (50.0, 10.0), (80.0, 5.0)] {
        let b = balance(alpha, phi, 1.0, 500.0, 1e-3);
        let (v_s, v_e) =
            slip_velocities(f64::to_radians(alpha), f64::to_radians(phi), v_m).unwrap();
        // Velocity triangle: v_s (cos β, sin β) = (v_m, 0) + v_e (−cos α, sin α).
        let (a, beta) = (f64::to_radians(alpha), b.slip_angle_rad);
        assert!((v_s * beta.cos() - (v_m - v_e * a.cos())).abs() < ROUND_OFF);
        assert!((v_s * beta.sin() - v_e * a.sin()).abs() < ROUND_OFF);
        let wedge_power = b.horizontal_force_n() * v_m;
        let dissipated = b.lifting_force_n * v_s + b.friction_force_n * v_e;
        assert!((wedge_power - dissipated).abs() < ROUND_OFF, "α {alpha}");
        // Work per lift height = G + τ s / sin β + F_f / sin α (energy bookkeeping per unit rise).
        let per_height = 1.0 + 0.5 / beta.sin() + b.friction_force_n / a.sin();
        assert!((b.lifting_work_per_height_n - per_height).abs() < 1e-10 * per_height);
    }
}

#[test]
fn resistance_curve_flags_the_bulldozing_regime() {
    let alphas = [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0];
    let phi_deg = 0.7f64.atan().to_degrees();
    let curve = resistance_curve(&alphas, phi_deg, 1.0, 1000.0, 1e-3).unwrap();
    assert_eq!(curve.len(), 8);
    for p in &curve {
        // α + φ < 90° ⇔ α < 55.01°.
        assert_eq!(
            p.balance.is_some(),
            p.wedge_angle_deg < 55.0,
            "α {}",
            p.wedge_angle_deg
        );
    }
    // With inter-particle shear (τ s = G) the lifting work has an interior minimum in α: it rises
    // towards small α (long face, friction path F_f/sin α) and towards α + φ → 90° (τ s / sin β).
    let w: Vec<f64> = curve[..4]
        .iter()
        .map(|p| p.balance.unwrap().lifting_work_per_height_n)
        .collect();
    assert!(w[1] < w[0] && w[1] < w[2] && w[2] < w[3], "{w:?}");
    // Invalid inputs are errors, not flags.
    assert!(resistance_curve(&alphas, phi_deg, -1.0, 1000.0, 1e-3).is_err());
    assert!(resistance_curve(&[0.0], phi_deg, 1.0, 1000.0, 1e-3).is_err());
    assert!(resistance_curve(&[95.0], 0.0, 1.0, 1000.0, 1e-3).is_err());
}

#[test]
fn invalid_inputs_name_their_field() {
    use sandfish::SandfishError::InvalidParameter;
    let err = wedge_force_balance(&WedgeSoilInputs::from_degrees(30.0, 30.0, 1.0, -5.0, 1e-3));
    assert!(matches!(err, Err(InvalidParameter { field, .. }) if field == "shear_stress_pa"));
    let err = wedge_force_balance(&WedgeSoilInputs::from_degrees(30.0, 90.0, 1.0, 5.0, 1e-3));
    assert!(matches!(err, Err(InvalidParameter { field, .. }) if field == "friction_angle_rad"));
    assert!(friction_angle_rad(-0.1).is_err());
    assert!((friction_angle_rad(1.0).unwrap() - std::f64::consts::FRAC_PI_4).abs() < ROUND_OFF);
}
