//! JKR cohesion: EDEM's non-hysteretic "Hertz–Mindlin with JKR" (version 1) and the classical
//! hysteretic JKR of Thornton & Ning (1998). Derivation, inversion and the pull-off discrepancy:
//! `docs/jkr.md`; tests: `tests/analytic_jkr.rs`.
//!
//! Both variants share the JKR relations between contact radius a and overlap δ (EDEM's γ is the
//! energy per surface, so the work of adhesion is W = 2γ):
//!   F(a) = −4√(πγE*) a^{3/2} + 4E*a³/(3R*),   δ(a) = a²/R* − √(4πγa/E*).
//! In the units a_u = (γR*²/E*)^{1/3}, δ_u = a_u²/R* = (γ²R*/E*²)^{1/3}, F_u = πγR*, with
//! x = a/a_u and s = √x, they read F/F_u = −(4/√π) s³ + (4/(3π)) s⁶ and δ/δ_u = s⁴ − 2√π s.

use super::CohesionModel;
use std::f64::consts::PI;

/// JKR normal force F(a) = −4√(πγE*) a^{3/2} + 4E*a³/(3R*) (N), positive in compression.
pub fn jkr_force(contact_radius: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    let a = contact_radius;
    -4.0 * (PI * surface_energy * e_star).sqrt() * a * a.sqrt()
        + 4.0 * e_star * a * a * a / (3.0 * r_star)
}

/// JKR overlap δ(a) = a²/R* − √(4πγa/E*) (m) of contact radius a.
pub fn jkr_overlap(contact_radius: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    let a = contact_radius;
    a * a / r_star - (4.0 * PI * surface_energy * a / e_star).sqrt()
}

/// Magnitude of the JKR pull-off force F_c = 3πγR* (N): the largest tension of the law, reached at
/// a³ = 9πγR*²/(4E*) (the minimum of F(a)); classical JKR's 3/2 πWR* with W = 2γ.
pub fn jkr_pulloff_force(surface_energy: f64, r_star: f64) -> f64 {
    3.0 * PI * surface_energy * r_star
}

/// Zero-load contact radius a₀ = (9πγR*²/E*)^{1/3} (m), where F(a₀) = 0.
pub fn jkr_zero_load_contact_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (9.0 * PI * surface_energy * r_star * r_star / e_star).cbrt()
}

/// EDEM's critical contact radius a_c = [(9πγR*²/(2E*))(3/4 − 1/√2)]^{1/3} (m): the end of the
/// force law, on the branch a < a(δ_min) where F(a_c) = −3/2 πγR*.
pub fn jkr_edem_critical_contact_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (9.0 * PI * surface_energy * r_star * r_star / (2.0 * e_star)
        * (0.75 - std::f64::consts::FRAC_1_SQRT_2))
        .cbrt()
}

/// EDEM's critical overlap δ_c = δ(a_c) < 0 (m): the EDEM law acts for δ ≥ δ_c, on approach and
/// on retreat alike.
pub fn jkr_edem_critical_overlap(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    let a_c = jkr_edem_critical_contact_radius(e_star, r_star, surface_energy);
    jkr_overlap(a_c, e_star, r_star, surface_energy)
}

/// Classical JKR separation overlap δ_min < 0 (m): the most negative overlap of δ(a), reached at
/// a³ = πγR*²/(4E*) = a₀³/36, where F = −5/9 F_c; under displacement control the hysteretic
/// contact breaks there. In units δ_u it is −3(π²/16)^{1/3}.
pub fn jkr_separation_overlap(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    JkrScales::new(e_star, r_star, surface_energy).overlap_unit * SEPARATION_OVERLAP_HAT
}

/// Largest gap (m, ≥ 0) at which a pair still interacts under `cohesion`: −δ_c for the EDEM
/// variant (it attracts from that gap), −δ_min for the hysteretic one (a bonded pair holds until
/// then), zero without cohesion or when γ = 0.
pub fn jkr_critical_gap(
    cohesion: CohesionModel,
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
) -> f64 {
    if surface_energy == 0.0 {
        return 0.0;
    }
    match cohesion {
        CohesionModel::None => 0.0,
        CohesionModel::JkrEdem => -jkr_edem_critical_overlap(e_star, r_star, surface_energy),
        CohesionModel::JkrHysteretic => -jkr_separation_overlap(e_star, r_star, surface_energy),
    }
}

/// δ_min/δ_u = −3(π²/16)^{1/3}: where the resolvent cubic's discriminant vanishes.
const SEPARATION_OVERLAP_HAT: f64 = -2.553_766_441_107_566;

/// Beyond this normalised overlap the adhesive term of δ̂ = s⁴ − 2√π s is below 1e-22 relative.
const LARGE_OVERLAP_HAT: f64 = 1e30;

/// The JKR scales of a pair (see the module docs); precomputed per contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JkrScales {
    /// a_u = (γR*²/E*)^{1/3} (m).
    pub radius_unit: f64,
    /// δ_u = (γ²R*/E*²)^{1/3} (m).
    pub overlap_unit: f64,
    /// F_u = πγR* (N).
    pub force_unit: f64,
}

impl JkrScales {
    /// Scales of a pair with effective modulus E*, radius R* and surface energy γ > 0.
    pub fn new(e_star: f64, r_star: f64, surface_energy: f64) -> Self {
        let radius_unit = (surface_energy * r_star * r_star / e_star).cbrt();
        JkrScales {
            radius_unit,
            overlap_unit: radius_unit * radius_unit / r_star,
            force_unit: PI * surface_energy * r_star,
        }
    }
}

/// Stable-branch root s = √(a/a_u) of δ̂ = s⁴ − 2√π s for a normalised overlap δ̂ = δ/δ_u ≥ δ̂_min.
///
/// Closed form (Ferrari): with m the positive root of the resolvent cubic m³ + δ̂ m − π/2 = 0 and
/// w = √(2m), the largest real root is s = (w + √(4√π/w − w²))/2. The cubic has one real root for
/// δ̂ ≥ δ̂_min (discriminant D = π²/16 + δ̂³/27 ≥ 0), m = u − v with u = ∛(π/4 + √D), v = δ̂/(3u);
/// for δ̂ ≥ 0 it is evaluated as m = (π/2)/(u² + uv + v²), free of the cancellation u ≈ v at large
/// overlap; above δ̂ = 10³⁰ the Hertz root s = δ̂^{1/4} is exact to round-off and used instead.
/// Below δ̂_min there is no contact solution; the arguments are clamped so the result is
/// the turning point s = w/2, never NaN.
pub fn jkr_stable_root(overlap_hat: f64) -> f64 {
    let q = overlap_hat;
    if q > LARGE_OVERLAP_HAT {
        // Hertz limit: s⁴ = δ̂ + 2√π s, and 2√π s/δ̂ < 1e-22 here, far below round-off; this
        // also keeps δ̂³ from overflowing.
        return q.sqrt().sqrt();
    }
    let disc = (PI * PI / 16.0 + q * q * q / 27.0).max(0.0);
    let u = (PI / 4.0 + disc.sqrt()).cbrt();
    let v = q / (3.0 * u);
    let m = if q >= 0.0 {
        (PI / 2.0) / (u * u + u * v + v * v)
    } else {
        u - v
    };
    let w = (2.0 * m).sqrt();
    let inner = (4.0 * PI.sqrt() / w - w * w).max(0.0);
    0.5 * (w + inner.sqrt())
}

/// JKR contact radius a (m) on the stable branch for overlap δ, or `None` below the separation
/// overlap δ_min where no contact solution exists.
pub fn jkr_contact_radius(
    overlap: f64,
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
) -> Option<f64> {
    let scales = JkrScales::new(e_star, r_star, surface_energy);
    let q = overlap / scales.overlap_unit;
    if q < SEPARATION_OVERLAP_HAT {
        return None;
    }
    let s = jkr_stable_root(q);
    Some(s * s * scales.radius_unit)
}

/// Normalised JKR force F/F_u = −(4/√π) s³ + (4/(3π)) s⁶ at s = √(a/a_u).
pub fn jkr_force_hat(root: f64) -> f64 {
    let s3 = root * root * root;
    s3 * (4.0 / (3.0 * PI) * s3 - 4.0 / PI.sqrt())
}

/// Hysteretic JKR state transition (Thornton & Ning 1998): an unbonded pair bonds when it touches
/// (δ ≥ 0, jumping onto the stable branch at F = −8/9 F_c); a bonded pair breaks below the
/// separation overlap δ_min (F = −5/9 F_c). Returns the new bonded state.
pub fn jkr_hysteretic_bonded(was_bonded: bool, overlap: f64, separation_overlap: f64) -> bool {
    if was_bonded {
        overlap >= separation_overlap
    } else {
        overlap >= 0.0
    }
}

/// Energy (J) lost in one hysteretic JKR loop: the work of the tension along the stable branch
/// from touching (δ = 0) to the break at δ_min, which the snap-in on approach does not return,
/// W = −∫_{δ_min}^{0} F dδ = F_u δ_u [I(x_s) − I(x_t)] with I(x) = 2x² − 8x^{7/2}/(3√π) + 8x⁵/(15π),
/// x_t³ = 4π (touching), x_s³ = π/4 (break); W ≈ 7.16717 πγR* δ_u.
pub fn jkr_hysteretic_loop_energy(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    let antiderivative = |x: f64| {
        2.0 * x * x - 8.0 / (3.0 * PI.sqrt()) * x.powf(3.5) + 8.0 / (15.0 * PI) * x.powi(5)
    };
    let touching = (4.0 * PI).cbrt();
    let breaking = (PI / 4.0).cbrt();
    let scales = JkrScales::new(e_star, r_star, surface_energy);
    scales.force_unit * scales.overlap_unit * (antiderivative(breaking) - antiderivative(touching))
}

/// Critical sticking velocity (m/s) of an undamped head-on hysteretic JKR impact: pairs approaching
/// slower than v_s = √(2W/m*) (W from [`jkr_hysteretic_loop_energy`]) cannot pay the loop energy
/// and stay bonded. In terms of F_c = 3πγR*: v_s = 1.0348 (F_c⁵/(E*²R*m*³))^{1/6}.
pub fn jkr_critical_sticking_velocity(
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
    m_star: f64,
) -> f64 {
    (2.0 * jkr_hysteretic_loop_energy(e_star, r_star, surface_energy) / m_star).sqrt()
}
