//! JKR cohesion against its closed forms (docs/jkr.md): the EDEM curve in reduced units, the
//! δ → a inversion, the reduction to Hertz, and the hysteretic variant's jump and break.

use nalgebra::Vector3;
use proptest::prelude::*;
use sandfish::engine::contact::hertz::hertz_normal_force;
use sandfish::engine::contact::jkr::{
    jkr_contact_radius, jkr_critical_gap, jkr_edem_critical_contact_radius,
    jkr_edem_critical_overlap, jkr_force, jkr_overlap, jkr_pulloff_force, jkr_separation_overlap,
    jkr_zero_load_contact_radius,
};
use sandfish::engine::contact::{
    CohesionModel, ContactGeometry, ContactHistory, ContactParams, JkrFrictionLoad,
    contact_persists, contact_range, evaluate,
};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::material::Material;

const PI: f64 = std::f64::consts::PI;
/// Table 9 surface energy (J/m²).
const GAMMA: f64 = 4.0;
/// Particle radius (m): the paper's calibrated 1 mm.
const RADIUS: f64 = 1e-3;

fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).expect("Table 9 soil is valid")
}

fn params(cohesion: CohesionModel, gamma: f64) -> ContactParams {
    let m = soil().density_kg_m3 * 4.0 / 3.0 * PI * RADIUS.powi(3);
    let pair = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        surface_energy_j_m2: gamma,
        cohesion,
        ..PairFields::default()
    })
    .expect("valid pair");
    ContactParams::between_particles(&soil(), &soil(), &pair, RADIUS, m, RADIUS, m)
}

/// Two particles at rest with overlap δ along z.
fn geometry(overlap: f64) -> ContactGeometry {
    let n = Vector3::z();
    ContactGeometry {
        normal: n,
        overlap,
        relative_velocity: Vector3::zeros(),
        branch_i: -n * (RADIUS - overlap / 2.0),
        branch_j: n * (RADIUS - overlap / 2.0),
    }
}

/// Overlap unit (γ²R*/E*²)^{1/3} and force unit πγR* of `p`.
fn units(p: &ContactParams) -> (f64, f64) {
    (
        (p.surface_energy.powi(2) * p.r_star / p.e_star.powi(2)).cbrt(),
        PI * p.surface_energy * p.r_star,
    )
}

/// Static normal force of the EDEM law at reduced overlap δ̂, in units of πγR*.
fn edem_force_hat(p: &ContactParams, overlap_hat: f64) -> f64 {
    let (d_u, f_u) = units(p);
    let mut h = ContactHistory::default();
    evaluate(&geometry(overlap_hat * d_u), p, &mut h, 1e-7).normal_force / f_u
}

#[test]
fn edem_curve_at_tabulated_points() {
    let p = params(CohesionModel::JkrEdem, GAMMA);
    // Closed-form points of F̂ = −(4/√π)x^{3/2} + (4/(3π))x³, δ̂ = x² − 2√(πx) (docs/jkr.md):
    // x³ = 9π: F = 0 at δ̂ = 3.0936677; x³ = 4π: δ = 0, F = −8/3; x³ = 9π/4: F = −3 at
    // δ̂ = −1.2277229. The inversion is well conditioned there (|dδ̂/dx| ≥ 1), so errors are
    // round-off: 1e-12 in units of πγR*.
    for (d_hat, f_hat) in [
        (3.093_667_726_280_134_6, 0.0),
        (0.0, -8.0 / 3.0),
        (-1.227_722_850_784_289_2, -3.0),
    ] {
        let f = edem_force_hat(&p, d_hat);
        assert!(
            (f - f_hat).abs() < 1e-12,
            "δ̂ = {d_hat}: F̂ = {f}, expected {f_hat}"
        );
    }
    // The minimum over a fine sweep is −3 (no point lower than −3 beyond round-off), reached near
    // δ̂ = −1.2277 (the sweep spacing 1e-3 bounds the location error).
    let (mut f_min, mut d_at_min) = (f64::INFINITY, 0.0);
    for k in 0..10_000 {
        let d_hat = -2.5 + k as f64 * 1e-3;
        let f = edem_force_hat(&p, d_hat);
        if f < f_min {
            (f_min, d_at_min) = (f, d_hat);
        }
    }
    assert!((-3.0 - 1e-12..-3.0 + 1e-5).contains(&f_min), "min {f_min}");
    assert!((d_at_min + 1.227_722_85).abs() < 1e-3);
    // EDEM's δ_c: the law acts down to δ̂_c = −2.5449258 (a_c = [(9π/2)(3/4 − 1/√2)]^{1/3} a_u)
    // and is zero beyond. Just inside, the stable-branch force is −1.8321772836691 πγR*
    // (independent bisection of δ̂(x) = δ̂_c on [x_min_δ, x_min_F], x = 0.99992). The 1e-12
    // offset shifts it by |dF̂/dδ̂|·2.5e-12 ≈ 9.3·2.5e-12 ≈ 2e-11: tolerance 1e-10.
    let (d_u, _) = units(&p);
    let d_c = jkr_edem_critical_overlap(p.e_star, p.r_star, GAMMA);
    assert!((d_c / d_u + 2.544_925_779_418_466).abs() < 1e-12);
    assert!((contact_range(&p) + d_c).abs() == 0.0);
    let at_c = edem_force_hat(&p, d_c / d_u * (1.0 - 1e-12));
    assert!(
        (at_c + 1.832_177_283_669_09).abs() < 1e-10,
        "stable-branch force at δ_c: {at_c}"
    );
    assert_eq!(edem_force_hat(&p, d_c / d_u * (1.0 + 1e-9)), 0.0);
    assert_eq!(edem_force_hat(&p, -10.0), 0.0);
    // On the unstable branch at a_c the law's force is −3/2 πγR*: EDEM's manual's "pull-off".
    let a_c = jkr_edem_critical_contact_radius(p.e_star, p.r_star, GAMMA);
    let (_, f_u) = units(&p);
    assert!((jkr_force(a_c, p.e_star, p.r_star, GAMMA) / f_u + 1.5).abs() < 1e-12);
    // Persistence reaches exactly to δ_c.
    let h = ContactHistory::default();
    assert!(contact_persists(&p, &h, d_c));
    assert!(!contact_persists(&p, &h, d_c * 1.000_001));
}

#[test]
fn zero_load_radius_and_pulloff() {
    let p = params(CohesionModel::JkrEdem, GAMMA);
    let a0 = jkr_zero_load_contact_radius(p.e_star, p.r_star, GAMMA);
    assert!((a0 / (9.0 * PI * GAMMA * p.r_star.powi(2) / p.e_star).cbrt() - 1.0).abs() < 1e-15);
    // F(a₀) = 0 up to cancellation of two terms of size 8πγR*: 1e-13 relative to πγR*.
    let (_, f_u) = units(&p);
    assert!(jkr_force(a0, p.e_star, p.r_star, GAMMA).abs() < 1e-13 * f_u);
    // The overlap of a₀ inverts back to a₀ (well-conditioned point: round-off).
    let d0 = jkr_overlap(a0, p.e_star, p.r_star, GAMMA);
    let a = jkr_contact_radius(d0, p.e_star, p.r_star, GAMMA).expect("stable branch");
    assert!((a / a0 - 1.0).abs() < 1e-13);
    assert!((jkr_pulloff_force(GAMMA, p.r_star) - 3.0 * f_u).abs() < 1e-15 * f_u);
}

/// The load friction and rolling resistance act with (docs/contact-models.md §Coulomb): under
/// `Thornton` N = F_JKR + 2F_c with F_c = 3πγR*, under `Net` N = max(F_JKR, 0), and both are the
/// Hertz force without cohesion. Checked at rest (no damping term) through `sliding_limit` =
/// μ_s N and `rolling_capacity_on(branch_i)` = μ_r N |branch_i|, at the zero-load radius a₀, in compression
/// and in tension.
#[test]
fn friction_load_is_thornton_or_the_net_force() {
    let thornton = params(CohesionModel::JkrEdem, GAMMA);
    let net = thornton.with_jkr_friction_load(JkrFrictionLoad::Net);
    assert_eq!(thornton.jkr_friction_load, JkrFrictionLoad::Thornton);
    let (d_u, f_u) = units(&thornton);
    let f_c = jkr_pulloff_force(GAMMA, thornton.r_star);
    let a0 = jkr_zero_load_contact_radius(thornton.e_star, thornton.r_star, GAMMA);
    let d0 = jkr_overlap(a0, thornton.e_star, thornton.r_star, GAMMA);
    let (mu_s, mu_r) = (thornton.static_friction, thornton.rolling_friction);
    let load = |p: &ContactParams, overlap: f64| {
        let g = geometry(overlap);
        let f = evaluate(&g, p, &mut ContactHistory::default(), 1e-7);
        // The rolling capacity is μ_r times the same load times the arm.
        let arm = g.branch_i.norm();
        assert!(
            (f.rolling_capacity_on(&g.branch_i) - mu_r * f.sliding_limit / mu_s * arm).abs()
                < 1e-15 * f_c * arm
        );
        (f.normal_force, f.sliding_limit / mu_s)
    };
    // Tolerances: N is recovered as μ_s N / μ_s and F + 6F_u is one sum, so a few ulps of F_c;
    // 1e-12 F_c leaves room for the 1e-13 F_u cancellation of F(a₀) (zero_load_radius_and_pulloff).
    // Zero load: Thornton keeps 2F_c; the net force is zero.
    let (f, n) = load(&thornton, d0);
    assert!(f.abs() < 1e-12 * f_u);
    assert!((n - 2.0 * f_c).abs() < 1e-12 * f_c, "{n} vs {}", 2.0 * f_c);
    let (_, n) = load(&net, d0);
    assert!(n.abs() < 1e-12 * f_u);
    // Compression (3 δ₀): N = F + 2F_c against N = F.
    let (f, n_t) = load(&thornton, 3.0 * d0);
    let (f_net, n_n) = load(&net, 3.0 * d0);
    assert!(f > 0.0 && f == f_net);
    assert!((n_t - (f + 2.0 * f_c)).abs() < 1e-12 * f_c);
    // (μ_s N / μ_s: one rounding each way.)
    assert!((n_n / f - 1.0).abs() < 4e-16);
    // Tension (δ = 0, where the EDEM curve is attractive): only Thornton has a load.
    let (f, n_t) = load(&thornton, 0.0);
    let (_, n_n) = load(&net, 0.0);
    assert!(f < 0.0);
    assert!((n_t - (f + 2.0 * f_c)).abs() < 1e-12 * f_c && n_t > f_c);
    assert_eq!(n_n, 0.0);
    // Without cohesion both are the Hertz force.
    let hertz = params(CohesionModel::None, 0.0);
    let delta = 0.3 * d_u;
    let (f_h, n_h) = load(&hertz, delta);
    let (_, n_h_net) = load(&hertz.with_jkr_friction_load(JkrFrictionLoad::Net), delta);
    assert!((n_h / f_h - 1.0).abs() < 4e-16);
    assert_eq!(n_h_net, n_h);
}

/// The third reading, `Repulsive`: N = 4E*a³/(3R*), the Hertzian term of
/// F_JKR = 4E*a³/(3R*) − √(16πγE*a³) (γ the surface energy, work of adhesion 2γ). Closed forms: N = 4F_c at the zero-load radius
/// a₀ = (9πγR*²/E*)^{1/3} (there 4E*a₀³/(3R*) = 12πγR*), N = F_c at the classical pull-off radius
/// a₀/4^{1/3} (where F_JKR = −F_c), and N = F_JKR + √(16πγE*a³) at any a, in compression and in
/// tension. It differs from F + 2F_c everywhere but at the pull-off radius.
#[test]
fn friction_load_is_the_repulsive_hertz_term() {
    let p =
        params(CohesionModel::JkrEdem, GAMMA).with_jkr_friction_load(JkrFrictionLoad::Repulsive);
    let thornton = params(CohesionModel::JkrEdem, GAMMA);
    let f_c = jkr_pulloff_force(GAMMA, p.r_star);
    let a0 = jkr_zero_load_contact_radius(p.e_star, p.r_star, GAMMA);
    let load = |p: &ContactParams, a: f64| {
        let overlap = jkr_overlap(a, p.e_star, p.r_star, GAMMA);
        let f = evaluate(&geometry(overlap), p, &mut ContactHistory::default(), 1e-7);
        (f.normal_force, f.sliding_limit / p.static_friction)
    };
    let adhesive = |a: f64| (16.0 * PI * GAMMA * p.e_star * a.powi(3)).sqrt();
    // Tolerances: a → δ → a round trip through the stable-root inversion (1e-13 relative,
    // zero_load_radius_and_pulloff) enters N as a³: a few 1e-13 of N. A wrong power of s or a
    // missing 4/(3π) moves N by tens of percent.
    let (f, n) = load(&p, a0);
    assert!(f.abs() < 1e-12 * f_c);
    assert!(
        (n / (4.0 * f_c) - 1.0).abs() < 1e-12,
        "{n} vs {}",
        4.0 * f_c
    );
    let a_pull = a0 / 4f64.cbrt();
    let (f, n) = load(&p, a_pull);
    assert!((f / -f_c - 1.0).abs() < 1e-12, "{f} vs {}", -f_c);
    assert!((n / f_c - 1.0).abs() < 1e-12);
    let (_, n_thornton) = load(&thornton, a_pull);
    assert!((n_thornton / n - 1.0).abs() < 1e-12);
    for a in [0.7 * a0, 2.0 * a0, 5.0 * a0] {
        let (f, n) = load(&p, a);
        assert!(
            (n / (f + adhesive(a)) - 1.0).abs() < 1e-12,
            "a/a0 = {}",
            a / a0
        );
        let (_, n_thornton) = load(&thornton, a);
        assert!((n / n_thornton - 1.0).abs() > 1e-3, "a/a0 = {}", a / a0);
    }
}

#[test]
fn quasi_static_displacement_controlled_separation_reaches_3_pi_gamma_r() {
    // Pull the pair apart from δ̂ = 5 to past δ_c in steps of 1e-3 δ_u, as a rigid loading
    // machine would: the largest tension met is F_c = 3πγR*. The spec allows 0.5 %; near the
    // minimum F̂ is quadratic in δ̂ with curvature O(1), so a step h misses it by ≤ h²/8 ≈ 1e-7.
    let p = params(CohesionModel::JkrEdem, GAMMA);
    let (d_u, _) = units(&p);
    let mut h = ContactHistory::default();
    let mut max_tension: f64 = 0.0;
    let mut k = 0;
    loop {
        let overlap = (5.0 - k as f64 * 1e-3) * d_u;
        let f = evaluate(&geometry(overlap), &p, &mut h, 1e-7);
        if !contact_persists(&p, &h, overlap) {
            break;
        }
        max_tension = max_tension.max(-f.normal_force);
        k += 1;
    }
    let f_c = jkr_pulloff_force(GAMMA, p.r_star);
    assert!(
        (max_tension / f_c - 1.0).abs() < 1e-6,
        "{max_tension} vs {f_c}"
    );
    // ... and it broke at EDEM's δ_c (within one step).
    let broke_at = (5.0 - k as f64 * 1e-3) * d_u;
    let d_c = jkr_edem_critical_overlap(p.e_star, p.r_star, GAMMA);
    assert!((broke_at - d_c).abs() <= 1e-3 * d_u);
}

#[test]
fn continuity_at_zero_overlap_and_reduction_to_hertz() {
    let p = params(CohesionModel::JkrEdem, GAMMA);
    // The EDEM law is smooth through δ = 0 (no jump on touching): |F̂(±ε) − (−8/3)| ~ ε·dF̂/dδ̂.
    for eps in [1e-9, -1e-9] {
        assert!((edem_force_hat(&p, eps) + 8.0 / 3.0).abs() < 1e-8);
    }
    // γ = 0 is Hertz exactly, bit for bit, for both JKR variants.
    let hertz = params(CohesionModel::None, 0.0);
    for model in [CohesionModel::JkrEdem, CohesionModel::JkrHysteretic] {
        let zero = params(model, 0.0);
        assert_eq!(contact_range(&zero), 0.0);
        for overlap in [-1e-6, 0.0, 1e-7, 3e-6, 2e-5] {
            let mut geom = geometry(overlap);
            geom.relative_velocity = Vector3::new(0.01, -0.02, -0.1);
            let (mut h1, mut h2) = (ContactHistory::default(), ContactHistory::default());
            assert_eq!(
                evaluate(&geom, &zero, &mut h1, 1e-7),
                evaluate(&geom, &hertz, &mut h2, 1e-7)
            );
            assert_eq!(h1.tangential_displacement, h2.tangential_displacement);
        }
    }
    // γ → 0: the JKR force approaches Hertz. At fixed δ the adhesive correction is
    // O(√(γ/(E*√(R*δ)))) relative; at γ = 1e-12 J/m², δ = 1 µm that is ~ 1e-7.
    let overlap = 1e-6;
    let tiny = params(CohesionModel::JkrEdem, 1e-12);
    let mut h = ContactHistory::default();
    let f_jkr = evaluate(&geometry(overlap), &tiny, &mut h, 1e-7).normal_force;
    let f_hertz = hertz_normal_force(tiny.e_star, tiny.r_star, overlap);
    assert!((f_jkr / f_hertz - 1.0).abs() < 1e-6, "{f_jkr} vs {f_hertz}");
}

#[test]
fn inversion_residual_over_the_whole_range() {
    // From just above the classical turning point δ̂_min = −2.5538 (below EDEM's δ̂_c) out to
    // overlaps 10⁸ δ_u (γ → 0 regime): the backward error |δ(a(δ)) − δ| is round-off of the
    // terms a²/R* and √(4πγa/E*), each ≤ max(|δ|, 2√π s δ_u): 1e-13 of that scale.
    let p = params(CohesionModel::JkrEdem, GAMMA);
    let (d_u, _) = units(&p);
    let d_min = jkr_separation_overlap(p.e_star, p.r_star, GAMMA);
    let mut d_hats: Vec<f64> = (0..=2000).map(|k| d_min / d_u + k as f64 * 5e-3).collect();
    d_hats.extend((0..=160).map(|k| 10f64.powf(k as f64 * 0.05)));
    for d_hat in d_hats {
        let overlap = d_hat * d_u;
        let a = jkr_contact_radius(overlap, p.e_star, p.r_star, GAMMA).expect("above δ_min");
        let back = jkr_overlap(a, p.e_star, p.r_star, GAMMA);
        let scale = overlap.abs().max((4.0 * PI * GAMMA * a / p.e_star).sqrt());
        assert!(
            (back - overlap).abs() <= 1e-13 * scale,
            "δ̂ = {d_hat}: {back} vs {overlap}"
        );
    }
    // Far in the Hertz limit (δ̂ = 1e40, where δ̂³ would overflow) the root is δ̂^{1/4} = 1e10.
    assert!((sandfish::engine::contact::jkr::jkr_stable_root(1e40) / 1e10 - 1.0).abs() < 1e-15);
    // A vanishing γ (a_u³ subnormal) falls back to Hertz bit for bit, never NaN.
    let faint = params(CohesionModel::JkrEdem, 1e-300);
    let (mut h1, mut h2) = (ContactHistory::default(), ContactHistory::default());
    assert_eq!(
        evaluate(&geometry(1e-6), &faint, &mut h1, 1e-7),
        evaluate(
            &geometry(1e-6),
            &params(CohesionModel::None, 0.0),
            &mut h2,
            1e-7
        )
    );
    // Below the turning point there is no contact solution.
    assert!(jkr_contact_radius(d_min * 1.001, p.e_star, p.r_star, GAMMA).is_none());
}

proptest! {
    /// a → δ → a on the stable branch, x = a/a_u from 1 (just past the turning point x = 0.9226,
    /// where the inverse's condition number |δ/(x dδ/dx)| is ≤ 15) to 10⁶.
    /// Forward error ≤ condition number × round-off: 1e-11 relative.
    #[test]
    fn inversion_round_trip(log_x in 0.0f64..6.0) {
        let p = params(CohesionModel::JkrEdem, GAMMA);
        let a_u = (GAMMA * p.r_star.powi(2) / p.e_star).cbrt();
        let a = 10f64.powf(log_x) * a_u;
        let overlap = jkr_overlap(a, p.e_star, p.r_star, GAMMA);
        let back = jkr_contact_radius(overlap, p.e_star, p.r_star, GAMMA).expect("stable branch");
        prop_assert!((back / a - 1.0).abs() < 1e-11, "x = {}: {} vs {}", a / a_u, back, a);
    }
}

#[test]
fn hysteretic_jump_on_touching_and_break_at_five_ninths() {
    let p = params(CohesionModel::JkrHysteretic, GAMMA);
    let (d_u, f_u) = units(&p);
    let f_c = jkr_pulloff_force(GAMMA, p.r_star);
    let mut h = ContactHistory::default();
    // Approach through a gap: no force until touching.
    for d_hat in [-2.0, -1.0, -1e-9] {
        let f = evaluate(&geometry(d_hat * d_u), &p, &mut h, 1e-7);
        assert_eq!(f.normal_force, 0.0);
        assert!(!h.jkr_bonded && !contact_persists(&p, &h, d_hat * d_u));
    }
    // Touching: the force jumps to −8/9 F_c (round-off at a well-conditioned point).
    let f = evaluate(&geometry(0.0), &p, &mut h, 1e-7);
    assert!(h.jkr_bonded);
    assert!((f.normal_force / f_c + 8.0 / 9.0).abs() < 1e-12);
    // Retreat past δ = 0: still bonded, the gap survives (range reaches δ_min).
    let d_min = jkr_separation_overlap(p.e_star, p.r_star, GAMMA);
    assert!((d_min / d_u + 2.553_766_441_107_566).abs() < 1e-12);
    assert!((contact_range(&p) + d_min).abs() == 0.0);
    assert!(
        (jkr_critical_gap(CohesionModel::JkrHysteretic, p.e_star, p.r_star, GAMMA) + d_min).abs()
            == 0.0
    );
    let f = evaluate(&geometry(-d_u), &p, &mut h, 1e-7);
    assert!(h.jkr_bonded && f.normal_force < 0.0);
    // Just inside the break point the tension is −5/9 F_c. The inverse has a square-root
    // singularity at the turning point, so at 1e-8 relative inside δ_min the force differs from
    // −5/9 F_c by |dF̂/dx|·√(2Δδ̂/δ̂''(x)) ≈ 2.2·1.3e-4 ≈ 3e-4 πγR*: tolerance 1e-3 πγR*.
    let f = evaluate(&geometry(d_min * (1.0 - 1e-8)), &p, &mut h, 1e-7);
    assert!(
        (f.normal_force / f_u + 5.0 / 3.0).abs() < 1e-3,
        "{}",
        f.normal_force / f_u
    );
    assert!((f.normal_force / f_c + 5.0 / 9.0).abs() < 1e-3 / 3.0);
    // Beyond it the bond breaks: zero force, history cleared; re-approaching at a gap stays free.
    let f = evaluate(&geometry(d_min * (1.0 + 1e-6)), &p, &mut h, 1e-7);
    assert_eq!(f.normal_force, 0.0);
    assert!(!h.jkr_bonded && !contact_persists(&p, &h, d_min * (1.0 + 1e-6)));
    let f = evaluate(&geometry(-d_u), &p, &mut h, 1e-7);
    assert_eq!(f.normal_force, 0.0);
}

/// Undamped head-on hysteretic impact at approach speed `v_in`, integrated with velocity Verlet
/// (one law evaluation per step, so the bond state advances once per step) at `steps_per_tc`
/// steps per Hertz contact duration. Returns the separation speed, or `None` if the pair is
/// still bonded after 20 contact durations.
fn hysteretic_rebound(p: &ContactParams, v_in: f64, steps_per_tc: f64) -> Option<f64> {
    let dt = sandfish::engine::timestep::hertz_contact_duration(p, v_in) / steps_per_tc;
    let mut h = ContactHistory::default();
    let force = |overlap: f64, rate: f64, h: &mut ContactHistory| {
        let mut g = geometry(overlap);
        g.relative_velocity = -Vector3::z() * rate;
        evaluate(&g, p, h, dt).normal_force
    };
    // Start just before touching; state (δ, δ̇), δ̈ = −F/m*.
    let (mut x, mut v) = (-1e-12, v_in);
    let mut a = -force(x, v, &mut h) / p.m_star;
    let mut touched = false;
    for _ in 0..(20.0 * steps_per_tc) as usize {
        let v_half = v + 0.5 * dt * a;
        x += dt * v_half;
        a = -force(x, v_half, &mut h) / p.m_star;
        v = v_half + 0.5 * dt * a;
        touched |= h.jkr_bonded;
        if touched && !h.jkr_bonded {
            return Some(-v);
        }
    }
    None
}

#[test]
fn hysteretic_sticking_boundary_matches_the_loop_energy() {
    use sandfish::engine::contact::jkr::{
        jkr_critical_sticking_velocity, jkr_hysteretic_loop_energy,
    };
    // Elastic (e = 1) so the only loss is the JKR loop.
    let m = soil().density_kg_m3 * 4.0 / 3.0 * PI * RADIUS.powi(3);
    let pair = InteractionPair::new(PairFields {
        restitution: 1.0,
        static_friction: 0.0,
        rolling_friction: 0.0,
        surface_energy_j_m2: GAMMA,
        cohesion: CohesionModel::JkrHysteretic,
        ..PairFields::default()
    })
    .unwrap();
    let p = ContactParams::between_particles(&soil(), &soil(), &pair, RADIUS, m, RADIUS, m);
    let (d_u, f_u) = units(&p);
    // Loop energy: closed form vs its reduced value 7.1671668 (midpoint quadrature with 1e5
    // panels while writing); round-off only.
    let w = jkr_hysteretic_loop_energy(p.e_star, p.r_star, GAMMA);
    assert!((w / (f_u * d_u) - 7.167_166_840_447_7).abs() < 1e-9);
    let v_s = jkr_critical_sticking_velocity(p.e_star, p.r_star, GAMMA, p.m_star);
    // Below v_s the pair stays bonded; above it, it separates with ½v_out² = ½v_in² − W/m*.
    // The bracket ±0.5 % is tight: at 1.005 v_s the pair leaves at only 0.1 v_s. Velocity
    // Verlet conserves energy on the smooth branch to O(dt²); the force jumps at touching and at
    // the break cost O(dt), which dominates: the v_out error at 1.2 v_s was 2.6e-3, 3.3e-4 and
    // 2.1e-5 at 1e3, 1e4 and 1e5 steps per contact while writing: tolerance 2e-4 at 1e5.
    assert!(hysteretic_rebound(&p, 0.995 * v_s, 1e5).is_none());
    let slow = hysteretic_rebound(&p, 1.005 * v_s, 1e5).expect("pair above v_s separates");
    // Near the boundary an energy error ε·v_s² in v² becomes ε·v_s²/(2v_out²) = 50ε relative in
    // v_out; with ε ≈ 5e-5 (the 1.2 v_s run) that is ~3e-3: tolerance 2e-2.
    assert!((slow / ((1.005f64.powi(2) - 1.0).sqrt() * v_s) - 1.0).abs() < 2e-2);
    let v_in = 1.2 * v_s;
    let v_out = hysteretic_rebound(&p, v_in, 1e5).expect("fast pair separates");
    let expected = (v_in * v_in - v_s * v_s).sqrt();
    assert!(
        (v_out / expected - 1.0).abs() < 2e-4,
        "{v_out} vs {expected}"
    );
}
