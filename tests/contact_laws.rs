//! Pure-function checks of the Hertz–Mindlin parts, the effective quantities and the time step
//! (docs/contact-models.md, docs/time-step.md). Dynamic tests (impacts, sliding) live with World.

use nalgebra::Vector3;
use proptest::prelude::*;
use sandfish::SandfishError;
use sandfish::engine::contact::hertz::{
    damping_beta, damping_coefficient, hertz_normal_force, hertz_normal_stiffness,
};
use sandfish::engine::contact::mindlin::{mindlin_tangential_update, rotate_onto_tangent_plane};
use sandfish::engine::contact::rolling::{
    predicted_spin, rolling_capacity, rolling_load, rolling_resistance_torque,
};
use sandfish::engine::contact::{
    CohesionModel, ContactGeometry, ContactHistory, ContactParams, contact_persists, contact_range,
    evaluate,
};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::{
    Material, effective_mass, effective_radius, effective_shear_modulus, effective_young_modulus,
};
use sandfish::engine::timestep::{
    check_time_step, hertz_contact_duration, hertz_max_overlap, rayleigh_time_step,
    stable_time_step,
};

/// Table 9: sandy loam soil.
fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).expect("Table 9 soil is valid")
}

/// Table 9: 65 Mn steel.
fn steel() -> Material {
    Material::new(7.9e10, 0.3, 7850.0).expect("Table 9 steel is valid")
}

/// Table 9 particle–steel pair without cohesion.
fn soil_steel_pair() -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: 0.355,
        static_friction: 0.7,
        rolling_friction: 0.5,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .expect("valid pair")
}

/// Relative difference, for tolerances stated as round-off multiples.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn sphere_mass(material: &Material, radius: f64) -> f64 {
    material.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// A particle resting on a wall below it (normal +z) with the given overlap and kinematics.
fn wall_geometry(
    radius: f64,
    overlap: f64,
    v: Vector3<f64>,
    omega: Vector3<f64>,
) -> ContactGeometry {
    let n = Vector3::z();
    let branch_i = -n * (radius - overlap);
    ContactGeometry {
        normal: n,
        overlap,
        relative_velocity: v + omega.cross(&branch_i),
        branch_i,
        branch_j: Vector3::zeros(),
    }
}

#[test]
fn effective_quantities_soil_on_steel_match_hand_values() {
    // Hand values (docs/contact-models.md): E_soil = 2·20e6·1.4 = 5.6e7 Pa, E_steel =
    // 2·79e9·1.3 = 2.054e11 Pa; 1/E* = 0.84/5.6e7 + 0.91/2.054e11 → E* = 6.664698190e7 Pa;
    // 1/G* = 4.48/5.6e7 + 4.42/2.054e11 → G* = 1.249663856e7 Pa. Tolerance: a few ulps of the
    // four-operation formulas.
    assert!(rel(soil().young_modulus(), 5.6e7) < 1e-15);
    assert!(rel(steel().young_modulus(), 2.054e11) < 1e-15);
    assert!(
        rel(
            effective_young_modulus(&soil(), &steel()),
            66_646_981.904_078_97
        ) < 1e-14
    );
    assert!(
        rel(
            effective_shear_modulus(&soil(), &steel()),
            12_496_638.562_412_012
        ) < 1e-14
    );
    // Symmetric in the two materials (exactly: addition commutes).
    assert_eq!(
        effective_young_modulus(&soil(), &steel()),
        effective_young_modulus(&steel(), &soil())
    );
    // R* and m*: equal spheres halve; a wall (∞) leaves the particle's value exactly.
    assert!(rel(effective_radius(1e-3, 1e-3), 0.5e-3) < 1e-15);
    assert_eq!(effective_radius(1e-3, f64::INFINITY), 1e-3);
    assert!(rel(effective_radius(1e-3, 2e-3), 2e-3 / 3.0) < 1e-15);
    assert_eq!(effective_mass(2e-6, f64::INFINITY), 2e-6);
}

#[test]
fn contact_params_particle_wall_uses_the_particle_radius_and_mass() {
    let m = sphere_mass(&soil(), 1e-3);
    let p = ContactParams::particle_wall(&soil(), &steel(), &soil_steel_pair(), 1e-3, m);
    assert_eq!(p.r_star, 1e-3);
    assert_eq!(p.m_star, m);
    assert_eq!(p.radius_j, f64::INFINITY);
    assert_eq!(p.damping_beta, damping_beta(0.355));
    assert_eq!(contact_range(&p), 0.0);
}

#[test]
fn hertz_force_and_stiffness() {
    // F = 4/3 E* √(R*δ) δ at E* = 1 GPa, R* = 1 mm, δ = 1 µm: 4/3·1e9·√1e-9·1e-6 = 0.0421637 N.
    assert!(
        rel(
            hertz_normal_force(1e9, 1e-3, 1e-6),
            0.042_163_702_135_578_39
        ) < 1e-14
    );
    assert_eq!(hertz_normal_force(1e9, 1e-3, -1e-6), 0.0);
    // S_n = dF/dδ: central difference with h = 1e-4 δ has truncation error ~ (h/δ)²·(1/8) ≈ 1e-9
    // relative (F ∝ δ^{3/2}), far above round-off ~ ε/(h/δ) ≈ 1e-12.
    let (e, r, d) = (6.66e7, 0.5e-3, 2e-6);
    let h = 1e-4 * d;
    let numeric = (hertz_normal_force(e, r, d + h) - hertz_normal_force(e, r, d - h)) / (2.0 * h);
    assert!(rel(hertz_normal_stiffness(e, r, d), numeric) < 1e-8);
}

#[test]
fn damping_beta_values_and_linear_oscillator_identity() {
    // β = ln e/√(ln²e + π²): hand values; tolerance a few ulps.
    for (e, beta) in [
        (1.0, 0.0),
        (0.187, -0.470_835_396_990_787_9),
        (0.355, -0.313_080_805_829_430_3),
        (0.5, -0.215_453_761_966_246_8),
        (0.01, -0.826_085_054_613_957_2),
    ] {
        assert!((damping_beta(e) - beta).abs() < 1e-15, "e = {e}");
        // β is the damping ratio of the linear oscillator with restitution e: e = exp(πβ/√(1−β²)).
        let b = damping_beta(e);
        assert!(rel((std::f64::consts::PI * b / (1.0 - b * b).sqrt()).exp(), e) < 1e-13);
    }
}

#[test]
fn evaluate_gives_hertz_plus_edem_damping_along_the_normal() {
    let r = 1e-3;
    let m = sphere_mass(&soil(), r);
    let p = ContactParams::particle_wall(&soil(), &steel(), &soil_steel_pair(), r, m);
    let overlap = 5e-6;
    let v_n = -0.3; // approaching the wall
    let geom = wall_geometry(r, overlap, Vector3::new(0.0, 0.0, v_n), Vector3::zeros());
    let mut history = ContactHistory::default();
    let f = evaluate(&geom, &p, &mut history, 1e-6);
    let s_n = hertz_normal_stiffness(p.e_star, p.r_star, overlap);
    let expected = hertz_normal_force(p.e_star, p.r_star, overlap)
        - damping_coefficient(p.damping_beta, s_n, p.m_star) * v_n;
    // The precomputed factors reorder the products: a few ulps.
    assert!(rel(f.normal_force, expected) < 1e-13);
    assert!(rel(f.force_on_i.z, expected) < 1e-13);
    assert_eq!(f.force_on_i.x, 0.0);
    // A purely normal force through the centre exerts no torque.
    assert_eq!(f.torque_on_i, Vector3::zeros());
    assert!(contact_persists(&p, &history, overlap));
    // Separated: no force, history cleared, not persisting.
    let apart = wall_geometry(r, -1e-9, Vector3::zeros(), Vector3::zeros());
    assert_eq!(
        evaluate(&apart, &p, &mut history, 1e-6).force_on_i,
        Vector3::zeros()
    );
    assert!(!contact_persists(&p, &history, -1e-9));
}

proptest! {
    /// Transporting the spring onto a new tangent plane keeps its length and puts it in the plane.
    #[test]
    fn mindlin_rotation_preserves_magnitude_and_lies_in_tangent_plane(
        xi in prop::array::uniform3(-1e-5f64..1e-5),
        n0 in prop::array::uniform3(-1.0f64..1.0),
        tilt in prop::array::uniform3(-0.2f64..0.2),
    ) {
        let n_old = Vector3::from(n0);
        prop_assume!(n_old.norm() > 0.1);
        let n_old = n_old.normalize();
        let xi = Vector3::from(xi);
        let xi = xi - n_old * xi.dot(&n_old); // a stored spring lies in the old tangent plane
        prop_assume!(xi.norm() > 1e-9);
        let n_new = (n_old + Vector3::from(tilt)).normalize();
        let rotated = rotate_onto_tangent_plane(xi, n_new);
        // Round-off of one projection and rescale: ~10 ulps of |ξ|.
        prop_assert!((rotated.norm() - xi.norm()).abs() <= 1e-14 * xi.norm());
        prop_assert!(rotated.dot(&n_new).abs() <= 1e-14 * xi.norm());
    }
}

#[test]
fn coulomb_limit_caps_force_and_truncates_spring() {
    let n = Vector3::z();
    let (s_t, mu, load) = (1e4, 0.5, 2.0);
    // Sticking: force is −S_t ξ exactly.
    let stick = mindlin_tangential_update(
        Vector3::new(1e-5, 0.0, 0.0),
        n,
        Vector3::zeros(),
        1e-6,
        s_t,
        0.0,
        mu,
        load,
    );
    assert!(!stick.sliding);
    assert_eq!(stick.force, Vector3::new(-0.1, 0.0, 0.0));
    // Sliding: |F_t| = μN, opposite to the spring, and the stored spring holds exactly μN.
    let v_t = Vector3::new(0.0, 0.2, 0.0);
    let c_t = 0.01;
    let slide = mindlin_tangential_update(
        Vector3::new(1e-3, 0.0, 0.0),
        n,
        v_t,
        1e-6,
        s_t,
        c_t,
        mu,
        load,
    );
    assert!(slide.sliding);
    assert!(rel(slide.force.norm(), mu * load) < 1e-15);
    // Spring consistent with the capped force: −S_t ξ − c_t v_t = F_t (round-off of 3 operations).
    let recon = -slide.displacement * s_t - v_t * c_t;
    assert!((recon - slide.force).norm() < 1e-14 * mu * load);
    // Force lies in the tangent plane.
    assert_eq!(slide.force.z, 0.0);
}

#[test]
fn rolling_constraint_is_cdt_when_rolling_holds_at_rest_and_never_reverses() {
    // Capacity C = μ_r N R = 0.462 · 0.01 N · 1 mm = 4.62e-6 N·m; I = 1e-12 kg·m², h = 1e-6 s, so
    // the stopping torque per unit spin I/h = 1e-6 N·m·s and the spins that C stops in one
    // horizon are |ω*| ≤ C h / I = 4.62 rad/s.
    let (mu_r, load, arm, inertia, h) = (0.462, 0.01, 1e-3, 1e-12, 1e-6);
    let capacity = rolling_capacity(rolling_load(mu_r, load), arm);
    assert!(rel(capacity, 4.62e-6) < 1e-15);
    // A tensile load (JKR never gives one, but the clamp is the contract) has no capacity.
    assert_eq!(rolling_capacity(rolling_load(mu_r, -1.0), arm), 0.0);
    let after = |omega: Vector3<f64>, other: Vector3<f64>| {
        let spin = predicted_spin(omega, other, 1.0 / inertia, h);
        let tau = rolling_resistance_torque(capacity, spin, inertia, h);
        (tau, omega + (other + tau) * (h / inertia))
    };

    // Rolling (|ω*| = 50 rad/s ≫ 4.62): EDEM's CDT, the full C opposite to the spin.
    let (tau, _) = after(Vector3::new(0.0, 50.0, 0.0), Vector3::zeros());
    assert!(rel(tau.y, -capacity) < 1e-15);
    assert_eq!((tau.x, tau.z), (0.0, 0.0));

    // Slow spin, no other torque: stopped at the end of the horizon, not reversed
    // (ω + τh/I = 0 to the round-off of I/h · h/I, a few ulps of |ω|).
    let slow = Vector3::new(1.0, -2.0, 0.5);
    let (tau, spin) = after(slow, Vector3::zeros());
    assert!(tau.norm() < capacity);
    assert!(spin.norm() < 1e-15 * slow.norm(), "spin {spin:?}");

    // At rest under a torque below C (here 0.9 C about a skew axis): held, the rolling torque
    // cancels it and the spin stays zero to round-off (a few ulps of T h / I = 4.2 rad/s).
    let other = Vector3::new(0.3, 0.8, -0.52).normalize() * (0.9 * capacity);
    let (tau, spin) = after(Vector3::zeros(), other);
    assert!((tau + other).norm() < 1e-15 * other.norm());
    assert!(
        spin.norm() < 1e-15 * other.norm() * h / inertia,
        "spin {spin:?}"
    );

    // At rest under a torque above C (1.5 C): it starts to roll, resisted by the full C, so the
    // spin gained is (T − C) h / I along T.
    let other = Vector3::new(0.0, 0.0, 1.5 * capacity);
    let (tau, spin) = after(Vector3::zeros(), other);
    assert!(rel(tau.z, -capacity) < 1e-15);
    assert!(rel(spin.z, 0.5 * capacity * h / inertia) < 1e-14);

    // At rest with no torque: no rolling torque; no capacity: no torque whatever the spin.
    assert_eq!(after(Vector3::zeros(), Vector3::zeros()).0.norm(), 0.0);
    let spinning = Vector3::new(0.0, 0.0, 50.0);
    assert_eq!(
        rolling_resistance_torque(0.0, spinning, inertia, h),
        Vector3::zeros()
    );
}

#[test]
fn evaluate_reports_rolling_capacity_not_torque() {
    let r = 1e-3;
    let m = sphere_mass(&soil(), r);
    let overlap = 2e-6;
    let load = |p: &ContactParams| hertz_normal_force(p.e_star, p.r_star, overlap);
    // Particle on a wall, spinning about x with the contact point sliding.
    let p = ContactParams::particle_wall(&soil(), &steel(), &soil_steel_pair(), r, m);
    let geom = wall_geometry(r, overlap, Vector3::zeros(), Vector3::new(100.0, 0.0, 0.0));
    let f = evaluate(&geom, &p, &mut ContactHistory::default(), 1e-7);
    // The torque is the moment of the contact force alone (the rolling torque is the world's).
    assert_eq!(f.torque_on_i, geom.branch_i.cross(&f.force_on_i));
    assert_eq!(f.torque_on_j, Vector3::zeros());
    // Capacity μ_r N |b_i| (lever r − δ in `wall_geometry`); round-off of three products.
    assert!(
        rel(
            f.rolling_capacity_on(&geom.branch_i),
            0.5 * load(&p) * (r - overlap)
        ) < 1e-14
    );
    assert_eq!(f.rolling_capacity_on(&geom.branch_j), 0.0);

    // Two particles (radii r and 2r): each gets μ_r N times its own centre–contact distance.
    let pair = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap();
    let p = ContactParams::between_particles(&soil(), &soil(), &pair, r, m, 2.0 * r, 8.0 * m);
    let n = Vector3::z();
    let geom = ContactGeometry {
        normal: n,
        overlap,
        relative_velocity: Vector3::zeros(),
        branch_i: -n * (r - overlap / 2.0),
        branch_j: n * (2.0 * r - overlap / 2.0),
    };
    let f = evaluate(&geom, &p, &mut ContactHistory::default(), 1e-7);
    assert!(
        rel(
            f.rolling_capacity_on(&geom.branch_i),
            0.462 * load(&p) * (r - overlap / 2.0)
        ) < 1e-14
    );
    assert!(
        rel(
            f.rolling_capacity_on(&geom.branch_j),
            0.462 * load(&p) * (2.0 * r - overlap / 2.0)
        ) < 1e-14
    );
}

#[test]
fn bad_materials_and_pairs_name_the_field() {
    let field_of = |e: SandfishError| match e {
        SandfishError::InvalidParameter { field, .. } => field,
        other => panic!("unexpected error {other:?}"),
    };
    assert_eq!(
        field_of(Material::new(0.0, 0.3, 1.0).unwrap_err()),
        "shear_modulus_pa"
    );
    assert_eq!(
        field_of(Material::new(f64::NAN, 0.3, 1.0).unwrap_err()),
        "shear_modulus_pa"
    );
    assert_eq!(
        field_of(Material::new(1e6, 0.5, 1.0).unwrap_err()),
        "poisson_ratio"
    );
    assert_eq!(
        field_of(Material::new(1e6, -1.0, 1.0).unwrap_err()),
        "poisson_ratio"
    );
    assert_eq!(
        field_of(Material::new(1e6, 0.3, -2.0).unwrap_err()),
        "density_kg_m3"
    );
    let pair = |e, mu, mr, g| {
        InteractionPair::new(PairFields {
            restitution: e,
            static_friction: mu,
            rolling_friction: mr,
            surface_energy_j_m2: g,
            cohesion: CohesionModel::JkrEdem,
            ..PairFields::default()
        })
    };
    assert_eq!(
        field_of(pair(0.0, 0.5, 0.1, 1.0).unwrap_err()),
        "restitution"
    );
    assert_eq!(
        field_of(pair(1.1, 0.5, 0.1, 1.0).unwrap_err()),
        "restitution"
    );
    assert_eq!(
        field_of(pair(0.5, -0.1, 0.1, 1.0).unwrap_err()),
        "static_friction"
    );
    assert_eq!(
        field_of(pair(0.5, 0.5, -0.1, 1.0).unwrap_err()),
        "rolling_friction"
    );
    assert_eq!(
        field_of(pair(0.5, 0.5, 0.1, -1.0).unwrap_err()),
        "surface_energy_j_m2"
    );
    assert!(pair(1.0, 0.0, 0.0, 0.0).is_ok());
}

#[test]
fn materials_deserialise_from_toml_with_validation() {
    let m: Material =
        toml::from_str("shear_modulus_pa = 2e7\npoisson_ratio = 0.4\ndensity_kg_m3 = 2100.0")
            .expect("valid TOML material");
    assert_eq!(m, soil());
    let bad = toml::from_str::<Material>(
        "shear_modulus_pa = 2e7\npoisson_ratio = 0.6\ndensity_kg_m3 = 2100.0",
    );
    let msg = bad.unwrap_err().to_string();
    assert!(msg.contains("poisson_ratio"), "{msg}");
    let p: InteractionPair = toml::from_str(
        "restitution = 0.187\nstatic_friction = 0.54\nrolling_friction = 0.462\nsurface_energy_j_m2 = 4.0\ncohesion = \"JkrEdem\"",
    )
    .expect("valid TOML pair");
    assert_eq!(p.cohesion, CohesionModel::JkrEdem);
}

#[test]
fn rayleigh_step_for_the_papers_particles() {
    // T_R = πR√(ρ/G)/(0.1631ν + 0.8766), Table 9 soil. The specification's ≈1.7 µs at 10 % is the
    // smallest particle (1 mm diameter, R = 0.5 mm): 17.09 µs; the calibrated "radius 1 mm"
    // gives 34.18 µs (docs/time-step.md). Tolerance: a few ulps.
    assert!(
        rel(
            rayleigh_time_step(0.5e-3, &soil()),
            1.708_981_634_249_712_2e-5
        ) < 1e-14
    );
    assert!(
        rel(
            rayleigh_time_step(1e-3, &soil()),
            3.417_963_268_499_424_5e-5
        ) < 1e-14
    );
}

#[test]
fn hertz_time_scales_and_stability_bound() {
    let r = 0.5e-3;
    let m = sphere_mass(&soil(), r);
    let pair = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        surface_energy_j_m2: 4.0,
        cohesion: CohesionModel::JkrEdem,
        ..PairFields::default()
    })
    .unwrap();
    let p = ContactParams::between_particles(&soil(), &soil(), &pair, r, m, r, m);
    let v = 1.0;
    // Energy balance at δ_max: ½ m* v² = 8/15 E* √R* δ_max^{5/2} (round-off of powf: 1e-14).
    let d = hertz_max_overlap(&p, v);
    let work = 8.0 / 15.0 * p.e_star * p.sqrt_r_star * d.powf(2.5);
    assert!(rel(work, 0.5 * p.m_star * v * v) < 1e-13);
    // t_c = 2.87 (m*²/(R*E*²v))^{1/5} = 2.87·δ_max/(v·(15/16)^{2/5})·...: check its v^{-1/5} scaling.
    let ratio = hertz_contact_duration(&p, 1.0) / hertz_contact_duration(&p, 32.0);
    assert!(rel(ratio, 2.0) < 1e-14);
    // The paper's step (10 % Rayleigh of the smallest particle) passes; 2× the bound fails,
    // naming `time_step`.
    let dt_paper = 0.1 * rayleigh_time_step(r, &soil());
    assert!(check_time_step(dt_paper, &p, 10.0).is_ok());
    let bound = stable_time_step(&p, 10.0);
    assert!(dt_paper < bound);
    match check_time_step(2.0 * bound, &p, 10.0) {
        Err(SandfishError::InvalidParameter { field, .. }) => assert_eq!(field, "time_step"),
        other => panic!("expected time_step error, got {other:?}"),
    }
    assert!(check_time_step(0.0, &p, 10.0).is_err());
    assert!(check_time_step(f64::NAN, &p, 10.0).is_err());
}

proptest! {
    /// For any valid pair and kinematics the law is finite, its tangential part lies in the tangent
    /// plane within the Coulomb bound, and the stored spring lies in the tangent plane.
    #[test]
    fn evaluate_is_finite_and_respects_coulomb(
        model in 0usize..3,
        overlap_rel in -0.01f64..0.05,
        v in prop::array::uniform3(-2.0f64..2.0),
        xi in prop::array::uniform3(-1e-4f64..1e-4),
        e in 0.01f64..1.0,
        gamma in 0.0f64..10.0,
    ) {
        let cohesion = [CohesionModel::None, CohesionModel::JkrEdem, CohesionModel::JkrHysteretic][model];
        let r = 1e-3;
        let m = sphere_mass(&soil(), r);
        let pair = InteractionPair::new(PairFields { restitution: e, static_friction: 0.54, rolling_friction: 0.462, surface_energy_j_m2: gamma, cohesion, ..PairFields::default() }).unwrap();
        let p = ContactParams::between_particles(&soil(), &soil(), &pair, r, m, 2.0 * r, 8.0 * m);
        let overlap = overlap_rel * r;
        let n = Vector3::new(0.3, -0.4, 0.866_025_403_784_438_6).normalize();
        let geom = ContactGeometry {
            normal: n,
            overlap,
            relative_velocity: Vector3::from(v),
            branch_i: -n * (r - overlap / 2.0),
            branch_j: n * (2.0 * r - overlap / 2.0),
        };
        let xi = Vector3::from(xi);
        let mut h = ContactHistory { tangential_displacement: xi - n * xi.dot(&n), jkr_bonded: true, ..Default::default() };
        let f = evaluate(&geom, &p, &mut h, 1.7e-6);
        prop_assert!(f.force_on_i.iter().chain(f.torque_on_i.iter()).chain(f.torque_on_j.iter()).all(|c| c.is_finite()));
        prop_assert!(f.rolling_capacity_on(&geom.branch_i).is_finite() && f.rolling_capacity_on(&geom.branch_i) >= 0.0);
        prop_assert!(f.rolling_capacity_on(&geom.branch_j).is_finite() && f.rolling_capacity_on(&geom.branch_j) >= 0.0);
        let f_t = f.force_on_i - n * f.force_on_i.dot(&n);
        // Normal force reported = normal component of the force (round-off of one dot product).
        prop_assert!((f.force_on_i.dot(&n) - f.normal_force).abs() <= 1e-12 * f.force_on_i.norm().max(1e-300));
        // |F_t| ≤ μ_s N with N ≤ the elastic Hertz/JKR load; 1e-12 relative for the rescaling.
        let bound = 0.54 * hertz_normal_force(p.e_star, p.r_star, overlap.max(0.0)).max(0.0)
            + 0.54 * 6.0 * std::f64::consts::PI * gamma * p.r_star + 1e-300;
        prop_assert!(f_t.norm() <= bound * (1.0 + 1e-12));
        prop_assert!(h.tangential_displacement.dot(&n).abs() <= 1e-12 * h.tangential_displacement.norm().max(1e-300));
    }
}

/// Restitution realised by the normal law alone (Hertz + EDEM damping) in a head-on impact,
/// integrated with RK4 at 1e5 steps per contact duration.
fn realised_restitution(e: f64) -> f64 {
    let r = 1e-3;
    let m = sphere_mass(&soil(), r);
    let pair = InteractionPair::new(PairFields {
        restitution: e,
        static_friction: 0.0,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap();
    let p = ContactParams::between_particles(&soil(), &soil(), &pair, r, m, r, m);
    let v0 = 1.0;
    let dt = hertz_contact_duration(&p, v0) / 1e5;
    // State (δ, δ̇); δ̈ = −F_n/m* with F_n from `evaluate` at relative normal velocity −δ̇.
    let accel = |overlap: f64, rate: f64| {
        let n = Vector3::z();
        let geom = ContactGeometry {
            normal: n,
            overlap,
            relative_velocity: -n * rate,
            branch_i: -n * r,
            branch_j: n * r,
        };
        let mut h = ContactHistory::default();
        -evaluate(&geom, &p, &mut h, dt).normal_force / p.m_star
    };
    let (mut x, mut v) = (0.0, v0);
    loop {
        let (k1x, k1v) = (v, accel(x, v));
        let (k2x, k2v) = (
            v + 0.5 * dt * k1v,
            accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v),
        );
        let (k3x, k3v) = (
            v + 0.5 * dt * k2v,
            accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v),
        );
        let (k4x, k4v) = (v + dt * k3v, accel(x + dt * k3x, v + dt * k3v));
        let xn = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let vn = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if xn <= 0.0 {
            // Separation inside this step: interpolate the velocity at δ = 0.
            let f = x / (x - xn);
            return -(v + f * (vn - v)) / v0;
        }
        (x, v) = (xn, vn);
    }
}

#[test]
fn edem_damping_realises_the_input_restitution() {
    // With S_n = 2E*a and c = −2√(5/6)β√(S_n m*), the Hertz impact's restitution equals the input
    // e (docs/contact-models.md §Damping). RK4 with the law's δ^{1/4} and δ^{3/2} kinks at δ = 0
    // converges at ~dt^{1.5}: an independent integration gave errors 4e-7 at 3e4 and 1e-8 at
    // 3e5 steps per contact, so at 1e5 steps the error is ~5e-8; tolerance 1e-6.
    for e in [0.01, 0.187, 0.355, 0.5, 0.9, 1.0] {
        let realised = realised_restitution(e);
        assert!((realised - e).abs() < 1e-6, "e = {e}: realised {realised}");
    }
}

proptest! {
    /// Frame invariance: rotating every input vector (geometry and stored spring) rotates every
    /// output vector. Tolerance: round-off of the rotation and of the law, 1e-12 of each norm.
    #[test]
    fn evaluate_is_frame_invariant(
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in -3.1f64..3.1,
        overlap_rel in 0.0001f64..0.03,
        v in prop::array::uniform3(-1.0f64..1.0),
        xi in prop::array::uniform3(-1e-5f64..1e-5),
    ) {
        let axis = Vector3::from(axis);
        prop_assume!(axis.norm() > 0.1);
        let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let r = 1e-3;
        let m = sphere_mass(&soil(), r);
        let pair = InteractionPair::new(PairFields { restitution: 0.187, static_friction: 0.54, rolling_friction: 0.462, surface_energy_j_m2: 4.0, cohesion: CohesionModel::JkrEdem, ..PairFields::default() }).unwrap();
        let p = ContactParams::between_particles(&soil(), &soil(), &pair, r, m, r, m);
        let n = Vector3::new(0.2, 0.5, -0.8).normalize();
        let overlap = overlap_rel * r;
        let geom = ContactGeometry {
            normal: n,
            overlap,
            relative_velocity: Vector3::from(v),
            branch_i: -n * (r - overlap / 2.0),
            branch_j: n * (r - overlap / 2.0),
        };
        let xi = Vector3::from(xi);
        let xi = xi - n * xi.dot(&n);
        let turned = ContactGeometry {
            normal: rot * geom.normal,
            overlap,
            relative_velocity: rot * geom.relative_velocity,
            branch_i: rot * geom.branch_i,
            branch_j: rot * geom.branch_j,
        };
        let mut h1 = ContactHistory { tangential_displacement: xi, jkr_bonded: false, ..Default::default() };
        let mut h2 = ContactHistory { tangential_displacement: rot * xi, jkr_bonded: false, ..Default::default() };
        let f1 = evaluate(&geom, &p, &mut h1, 1.7e-6);
        let f2 = evaluate(&turned, &p, &mut h2, 1.7e-6);
        let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() <= 1e-12 * a.norm().max(b.norm()) + 1e-300;
        prop_assert!(close(rot * f1.force_on_i, f2.force_on_i));
        prop_assert!(close(rot * f1.torque_on_i, f2.torque_on_i));
        prop_assert!(close(rot * f1.torque_on_j, f2.torque_on_j));
        // Capacities are scalars: unchanged by the rotation to the same round-off.
        prop_assert!((f1.rolling_capacity_on(&geom.branch_i) - f2.rolling_capacity_on(&turned.branch_i)).abs() <= 1e-12 * f1.rolling_capacity_on(&geom.branch_i));
        prop_assert!((f1.rolling_capacity_on(&geom.branch_j) - f2.rolling_capacity_on(&turned.branch_j)).abs() <= 1e-12 * f1.rolling_capacity_on(&geom.branch_j));
        prop_assert!(close(rot * h1.tangential_displacement, h2.tangential_displacement));
    }
}
