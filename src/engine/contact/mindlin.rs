//! Mindlin tangential spring with history and Coulomb limit (EDEM's "no-slip" Hertz–Mindlin;
//! derivation: `docs/contact-models.md` §Mindlin, §Coulomb; tests: `tests/contact_laws.rs`).

use nalgebra::Vector3;

/// Mindlin tangential stiffness S_t = 8 G* a (N/m), with a the contact radius (√(R*δ) for Hertz).
pub fn mindlin_tangential_stiffness(g_star: f64, contact_radius: f64) -> f64 {
    8.0 * g_star * contact_radius
}

/// Transport a stored tangential displacement onto the current tangent plane (unit normal `n`):
/// remove its normal component and rescale to the old length, so a rigid rotation of the contact
/// pair rotates the spring without stretching or shrinking it.
pub fn rotate_onto_tangent_plane(displacement: Vector3<f64>, n: Vector3<f64>) -> Vector3<f64> {
    let old_sq = displacement.norm_squared();
    if old_sq == 0.0 {
        return displacement;
    }
    let projected = displacement - n * displacement.dot(&n);
    let new_sq = projected.norm_squared();
    if new_sq == 0.0 {
        // The spring pointed along the new normal (a 90° turn in one step): no direction in the
        // tangent plane is preferred, so the spring is released.
        return Vector3::zeros();
    }
    projected * (old_sq / new_sq).sqrt()
}

/// Result of one tangential update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentialUpdate {
    /// Tangential force on *i* (N), in the tangent plane.
    pub force: Vector3<f64>,
    /// Updated spring displacement to store in the history (m).
    pub displacement: Vector3<f64>,
    /// Whether the Coulomb limit was reached (gross sliding).
    pub sliding: bool,
}

/// One step of the incremental Mindlin spring with EDEM damping and Coulomb limit.
///
/// ξ ← rot(ξ) + v_t dt; trial F_t = −S_t ξ − c_t v_t. If |F_t| > μ_s N the force is scaled to the
/// limit μ_s N and the spring is truncated to the displacement consistent with it,
/// ξ = −(F_t + c_t v_t)/S_t (as LAMMPS `tangential mindlin` does), so the stored spring never
/// exceeds what the friction can hold.
///
/// `tangential_velocity` must already lie in the tangent plane; `coulomb_load` is N ≥ 0.
#[allow(clippy::too_many_arguments)] // the law's inputs, all scalars/vectors used once
pub fn mindlin_tangential_update(
    displacement: Vector3<f64>,
    n: Vector3<f64>,
    tangential_velocity: Vector3<f64>,
    dt: f64,
    stiffness: f64,
    damping_coefficient: f64,
    static_friction: f64,
    coulomb_load: f64,
) -> TangentialUpdate {
    let xi = rotate_onto_tangent_plane(displacement, n) + tangential_velocity * dt;
    let damping = tangential_velocity * damping_coefficient;
    let trial = -(xi * stiffness) - damping;
    let limit = static_friction * coulomb_load.max(0.0);
    let trial_sq = trial.norm_squared();
    if trial_sq <= limit * limit {
        return TangentialUpdate {
            force: trial,
            displacement: xi,
            sliding: false,
        };
    }
    let force = trial * (limit / trial_sq.sqrt());
    let displacement = if stiffness > 0.0 {
        -(force + damping) / stiffness
    } else {
        Vector3::zeros()
    };
    TangentialUpdate {
        force,
        displacement,
        sliding: true,
    }
}
