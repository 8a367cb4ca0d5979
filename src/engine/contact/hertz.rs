//! Hertz normal force and EDEM's viscous damping (derivation: `docs/contact-models.md` §Hertz,
//! §Damping; tests: `tests/contact_laws.rs`).

/// √(5/6), the factor of EDEM's damping law F^d = −2√(5/6) β √(S m*) v.
pub const SQRT_FIVE_SIXTHS: f64 = 0.912_870_929_175_276_9;

/// Hertz normal force F_n = 4/3 E* √R* δ^{3/2} (N) for overlap δ > 0, zero otherwise.
pub fn hertz_normal_force(e_star: f64, r_star: f64, overlap: f64) -> f64 {
    if overlap <= 0.0 {
        return 0.0;
    }
    4.0 / 3.0 * e_star * (r_star * overlap).sqrt() * overlap
}

/// Hertz contact radius a = √(R* δ) (m) for overlap δ > 0, zero otherwise.
pub fn hertz_contact_radius(r_star: f64, overlap: f64) -> f64 {
    if overlap <= 0.0 {
        return 0.0;
    }
    (r_star * overlap).sqrt()
}

/// Hertz normal (tangent) stiffness S_n = dF_n/dδ = 2E*a = 2E*√(R* δ) (N/m).
pub fn hertz_normal_stiffness(e_star: f64, r_star: f64, overlap: f64) -> f64 {
    2.0 * e_star * hertz_contact_radius(r_star, overlap)
}

/// EDEM's damping ratio β = ln e / √(ln² e + π²) for restitution e ∈ (0, 1]; β ∈ (−1, 0].
pub fn damping_beta(restitution: f64) -> f64 {
    let ln_e = restitution.ln();
    ln_e / (ln_e * ln_e + std::f64::consts::PI * std::f64::consts::PI).sqrt()
}

/// Viscous coefficient c = −2√(5/6) β √(S m*) ≥ 0 (N·s/m) of EDEM's damping law for a spring of
/// stiffness S; the damping force on *i* is −c v with v the relative velocity component.
pub fn damping_coefficient(beta: f64, stiffness: f64, m_star: f64) -> f64 {
    -2.0 * SQRT_FIVE_SIXTHS * beta * (stiffness * m_star).sqrt()
}

/// EDEM normal damping force on *i* along n (N): F_n^d = −c v_n with c from [`damping_coefficient`]
/// and v_n = (v_i − v_j)·n (positive when separating), so it opposes approach and separation.
pub fn normal_damping_force(beta: f64, normal_stiffness: f64, m_star: f64, v_n: f64) -> f64 {
    -damping_coefficient(beta, normal_stiffness, m_star) * v_n
}
