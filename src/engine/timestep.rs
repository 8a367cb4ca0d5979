//! Time scales of a Hertz–Mindlin contact and the stability bound on the step (derivation:
//! `docs/time-step.md`; tests: `tests/contact_laws.rs`).

use crate::engine::contact::ContactParams;
use crate::engine::contact::hertz::SQRT_FIVE_SIXTHS;
use crate::engine::material::Material;
use crate::{Result, SandfishError};

/// Rayleigh time step T_R = πR√(ρ/G)/(0.1631ν + 0.8766) (s) of a sphere of radius R (m): the time a
/// Rayleigh surface wave takes to cross half the sphere's circumference (EDEM's reference step).
pub fn rayleigh_time_step(radius_m: f64, material: &Material) -> f64 {
    std::f64::consts::PI * radius_m * (material.density_kg_m3 / material.shear_modulus_pa).sqrt()
        / (0.1631 * material.poisson_ratio + 0.8766)
}

/// Maximum overlap of an elastic Hertz impact at approach speed v (m/s):
/// δ_max = (15 m* v²/(16 E* √R*))^{2/5} (m), from energy balance ½m*v² = 8/15 E*√R* δ^{5/2}.
pub fn hertz_max_overlap(params: &ContactParams, impact_velocity: f64) -> f64 {
    (15.0 * params.m_star * impact_velocity * impact_velocity
        / (16.0 * params.e_star * params.sqrt_r_star))
        .powf(0.4)
}

/// Duration of an elastic Hertz impact at approach speed v (m/s):
/// t_c = 2.87 (m*²/(R* E*² v))^{1/5} (s) (Johnson 1985, §11.4; 2.87 ≈ 2·1.4716·(15/16)^{2/5}).
pub fn hertz_contact_duration(params: &ContactParams, impact_velocity: f64) -> f64 {
    2.87 * (params.m_star * params.m_star
        / (params.r_star * params.e_star * params.e_star * impact_velocity))
        .powf(0.2)
}

/// Largest stable step (s) of an explicit central-difference (velocity-Verlet) integration of the
/// contact at its stiffest, the maximum overlap of an impact at `max_impact_velocity` (m/s).
///
/// Each contact mode is a damped oscillator m ẍ + c ẋ + k x = 0, stable for
/// Δt ≤ (2/ω)(√(1 + ζ²) − ζ) with ω² = k/m, ζ = c/(2√(km)). Normal mode: k = S_n = 2E*a,
/// m = m*, ζ = √(5/6)|β|. Tangential mode (solid spheres, contact point sliding and rolling):
/// k = S_t = 8G*a, m = 2m*/7, ζ = √(5/6)|β|√(7/2). The smaller bound is returned.
pub fn stable_time_step(params: &ContactParams, max_impact_velocity: f64) -> f64 {
    stable_time_step_for(params, max_impact_velocity, false)
}

/// How much an elastic–plastic rolling spring k_r = S_t R² (the `*_spring` rolling forms)
/// raises the tangential mode's frequency, at its worst: a sphere on a wall, where the spring
/// couples to the tangential spring through the rotation. With u = R θ (ℓ ≈ R) the mode solves
/// det(S_t [[1, −1], [−1, 2]] − ω² diag(m, 0.4 m)) = 0, ω² = (3 + √6.5) S_t/m against
/// 3.5 S_t/m without the rolling spring: a factor √((3 + √6.5)/3.5) = 1.259 in ω. Between
/// equal spheres the factor is smaller (ω² 7.93 against 7 S_t/m, 1.064), so the wall value
/// bounds both. Derivation: docs/time-step.md.
pub fn rolling_spring_frequency_factor() -> f64 {
    ((3.0 + 6.5f64.sqrt()) / 3.5).sqrt()
}

/// [`stable_time_step`], with the tangential mode's bound divided by
/// [`rolling_spring_frequency_factor`] when the rolling resistance is a spring form.
pub fn stable_time_step_for(
    params: &ContactParams,
    max_impact_velocity: f64,
    rolling_spring: bool,
) -> f64 {
    let a = (params.r_star * hertz_max_overlap(params, max_impact_velocity)).sqrt();
    let bound = |stiffness: f64, mass: f64, zeta: f64| {
        let omega = (stiffness / mass).sqrt();
        2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta)
    };
    let zeta_n = SQRT_FIVE_SIXTHS * params.damping_beta.abs();
    let normal = bound(2.0 * params.e_star * a, params.m_star, zeta_n);
    let tangential = bound(
        8.0 * params.g_star * a,
        2.0 * params.m_star / 7.0,
        zeta_n * 3.5f64.sqrt(),
    );
    let spring = if rolling_spring {
        rolling_spring_frequency_factor()
    } else {
        1.0
    };
    normal.min(tangential / spring)
}

/// Refuse a step `dt` (s) that is not positive or exceeds [`stable_time_step`] for the stiffest
/// contact `params` at `max_impact_velocity` (m/s); the error names `time_step` and the bound.
pub fn check_time_step(dt: f64, params: &ContactParams, max_impact_velocity: f64) -> Result<()> {
    check_time_step_for(dt, params, max_impact_velocity, false)
}

/// [`check_time_step`] against [`stable_time_step_for`] (`rolling_spring`: a spring rolling form
/// is in use).
pub fn check_time_step_for(
    dt: f64,
    params: &ContactParams,
    max_impact_velocity: f64,
    rolling_spring: bool,
) -> Result<()> {
    let bound = stable_time_step_for(params, max_impact_velocity, rolling_spring);
    if dt.is_finite() && dt > 0.0 && dt <= bound {
        return Ok(());
    }
    let spring = if rolling_spring {
        " with a rolling spring"
    } else {
        ""
    };
    Err(SandfishError::invalid(
        "time_step",
        dt,
        format!(
            "0 < time_step <= {bound:.4e} s, the central-difference stability bound of the \
             stiffest contact at {max_impact_velocity} m/s impact{spring} (docs/time-step.md)"
        ),
    ))
}
