//! Twisting resistance: the torque a contact of finite radius a exerts against a relative spin
//! about its own normal (derivation: `docs/contact-models.md` §Twisting).
//!
//! A point contact's friction cannot resist a twist, and neither do EDEM's RVD, LIGGGHTS's
//! rolling forms or sandfish's per-contact rolling forms, which all act on the tangential part of
//! the spin only. EDEM's Hertz–Mindlin has no twisting model; its Standard rolling form brakes
//! each grain's whole spin, twist included. The model here is Marshall's (2009) spring–dashpot–
//! slider, as LAMMPS `pair_style granular ... twisting marshall` applies it.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which twisting resistance acts at every contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TwistingResistance {
    /// No twisting torque (EDEM's Hertz–Mindlin, LIGGGHTS; sandfish's default).
    #[default]
    None,
    /// [`marshall_twisting_torque`]: a twisting spring ½ S_t a², dashpot ½ c_t a² and slider
    /// ⅔ μ_s N a from the contact's own Mindlin spring and Coulomb limit (Marshall 2009; LAMMPS
    /// `twisting marshall`).
    Marshall,
}

impl TwistingResistance {
    /// True when a twisting torque is computed.
    pub fn is_active(self) -> bool {
        self != Self::None
    }
}

/// What the twisting law needs of one contact this step, all from its normal and tangential laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistingContact {
    /// Contact radius a (m).
    pub contact_radius: f64,
    /// Mindlin tangential stiffness S_t = 8G*a (N/m).
    pub tangential_stiffness: f64,
    /// Tangential damping coefficient c_t (N·s/m).
    pub tangential_damping: f64,
    /// The Coulomb limit μ_s N of the tangential force (N).
    pub sliding_limit: f64,
    /// Time step Δt (s).
    pub dt: f64,
}

/// One step of a twisting spring–dashpot–slider (Marshall 2009, *J. Comput. Phys.* 228, 1541,
/// eqs 30, 32, 34, 44; the formula of LAMMPS `twisting marshall`, not its code): with the
/// contact's twist angle ψ (rad) carried from step to step and the relative twist rate
/// Ω = (ω_i − ω_j)·**n** (rad/s),
///
/// ψ ← ψ + Ω Δt,  M = −k_tw ψ − c_tw Ω,  k_tw = ½ S_t a²,  c_tw = ½ c_t a²,
///
/// and if |M| > M_c = ⅔ a μ_s N the torque is M_c in the direction of the trial M and the angle is
/// truncated to ψ = −(M + c_tw Ω)/k_tw, as the tangential spring is
/// ([`mindlin_tangential_update`](super::mindlin::mindlin_tangential_update)). Returns (M, ψ):
/// the torque on *i* is M **n**, on *j* −M **n**.
#[inline]
pub fn marshall_twisting_torque(
    angle: f64,
    twist_rate: f64,
    contact: &TwistingContact,
) -> (f64, f64) {
    let a2 = contact.contact_radius * contact.contact_radius;
    let stiffness = 0.5 * contact.tangential_stiffness * a2;
    let damping = 0.5 * contact.tangential_damping * a2;
    let limit = 2.0 / 3.0 * contact.contact_radius * contact.sliding_limit.max(0.0);
    let psi = angle + twist_rate * contact.dt;
    let trial = -stiffness * psi - damping * twist_rate;
    if trial.abs() <= limit {
        return (trial, psi);
    }
    let torque = limit.copysign(trial);
    let psi = if stiffness > 0.0 {
        -(torque + damping * twist_rate) / stiffness
    } else {
        0.0
    };
    (torque, psi)
}

/// The relative twist rate Ω = (ω_i − ω_j)·**n** of a contact with unit normal **n**.
#[inline]
pub fn twist_rate(spin_i: Vector3<f64>, spin_j: Vector3<f64>, normal: Vector3<f64>) -> f64 {
    (spin_i - spin_j).dot(&normal)
}
