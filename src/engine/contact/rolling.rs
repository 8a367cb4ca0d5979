//! Rolling resistance: EDEM's constant directional torque (CDT, type A in Ai et al. 2011), applied
//! per particle as a static-friction-like constraint so that a particle at rest stays at rest
//! under a torque the contacts can hold (derivation: `docs/contact-models.md` §Rolling; tests:
//! `tests/contact_laws.rs`, `tests/rolling_friction.rs`).
//!
//! The contact law only reports each contact's rolling friction load μ_r N ([`rolling_load`]);
//! the world multiplies it once by the lever arm of the pair's form: for the per-particle forms
//! it sums the capacities μ_r N R of a particle's contacts ([`rolling_capacity`]) and, once
//! every other force and torque of the step is known, applies [`rolling_resistance_torque`] to
//! the particle; the per-contact forms take μ_r N with their own arm ([`RollingContact`]).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// How the World applies the rolling resistance of a particle's contacts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RollingResistance {
    /// [`rolling_resistance_torque`]: the constant directional torque while rolling, a
    /// static-friction-like hold below it (sandfish's default; no creep at rest).
    #[default]
    Constraint,
    /// [`explicit_rolling_torque`]: the constant directional torque opposite to the current
    /// spin, applied explicitly as EDEM's manual states it; at rest it reverses every step and a
    /// grain under a holdable torque creeps (docs/contact-models.md §Rolling). For comparison
    /// with EDEM (docs/repose.md, "Results and investigation").
    ExplicitTorque,
    /// [`relative_spin_rolling_torque`] between particles: each contact's constant directional
    /// torque opposite to the pair's *relative* spin ω_i − ω_j, with the arm R* = R_i R_j/(R_i +
    /// R_j) and without its twist part, as LIGGGHTS 3.8 `rolling_friction cdt` applies it; at a
    /// wall, the same torque with the particle's own spin, the arm R_i − δ/2 (centre to contact
    /// point) and the twist removed.
    /// For comparison with LIGGGHTS (validation/cross-engine/liggghts/, docs/contact-models.md §Rolling).
    RelativeSpin,
    /// [`rvd_rolling_torque`]: EDEM's "RVD" (relative velocity dependent) rolling friction, the
    /// same torque −μ_r N R* ω̂_rel on both particles of a contact, ω̂_rel the unit tangential
    /// part of ω_i + ω_j (of ω_i at a wall, with R* = R_i). For comparison with EDEM's second
    /// rolling model (docs/contact-models.md §Rolling).
    #[serde(rename = "rvd")]
    Rvd,
    /// [`elastic_plastic_rolling_torque`] on the pair's relative spin ω_i − ω_j: a rolling spring
    /// k_r = S_t R*² carried by each contact and capped at μ_r N R*, opposite torques on the two
    /// particles, as LIGGGHTS 3.8 `rolling_friction epsd2` (Ai et al. 2011, model C without its
    /// dashpot); at a wall, the particle's own spin with the arm R_i. Holds a grain at rest
    /// where [`RollingResistance::RelativeSpin`] chatters.
    RelativeSpinSpring,
    /// [`elastic_plastic_rolling_torque`] on the RVD's rate ω_i + ω_j: the same spring and cap
    /// as `RelativeSpinSpring`, the same torque on both particles as [`RollingResistance::Rvd`].
    /// Not a model EDEM documents: sandfish's way of holding the RVD at rest, to tell the RVD's
    /// response from its explicit form's creep (docs/contact-models.md §Rolling).
    RvdSpring,
    /// [`liggghts_epsd2_rolling_torque`]: `RelativeSpinSpring` as LIGGGHTS 3.8's `epsd2`
    /// computes it, the stored torque kept unprojected when the contact turns and the cap
    /// μ_r |F_n| R* on the damped normal force. Only to trace the two engines' difference
    /// (validation/cross-engine/liggghts/); the World passes μ_r |F_n| as the contact's `friction_load`.
    LiggghtsEpsd2,
}

impl RollingResistance {
    /// True for the forms evaluated contact by contact in the force loops (`RelativeSpin`,
    /// `Rvd` and the two springs); false for those the World applies per particle from summed
    /// capacities.
    pub fn is_per_contact(self) -> bool {
        !matches!(self, Self::Constraint | Self::ExplicitTorque)
    }

    /// True for the elastic–plastic rolling springs, whose stiffness k_r = S_t R² shortens the
    /// stable step ([`crate::engine::timestep::rolling_spring_frequency_factor`]).
    pub fn is_spring(self) -> bool {
        matches!(
            self,
            Self::RelativeSpinSpring | Self::RvdSpring | Self::LiggghtsEpsd2
        )
    }

    /// The torques (on *i*, on *j*) of a per-contact form on the two particles of a contact whose
    /// spins are ω_i, ω_j; `stored` is the contact's rolling-spring torque on *i*, updated by the
    /// spring forms and left alone by the others. Zero for the per-particle forms, which the
    /// World applies from summed capacities.
    pub fn pair_torques(
        self,
        contact: &RollingContact,
        spin_i: Vector3<f64>,
        spin_j: Vector3<f64>,
        stored: &mut Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let c = contact;
        let limit = c.friction_load * c.arm;
        let spring_step = c.tangential_stiffness * c.arm * c.arm * c.dt;
        match self {
            Self::Constraint | Self::ExplicitTorque => (Vector3::zeros(), Vector3::zeros()),
            Self::RelativeSpin => {
                let tau =
                    relative_spin_rolling_torque(c.friction_load, c.arm, spin_i - spin_j, c.normal);
                (tau, -tau)
            }
            Self::Rvd => {
                let tau = rvd_rolling_torque(c.friction_load, c.arm, spin_i + spin_j, c.normal);
                (tau, tau)
            }
            Self::RelativeSpinSpring => {
                *stored = elastic_plastic_rolling_torque(
                    *stored,
                    spin_i - spin_j,
                    c.normal,
                    spring_step,
                    limit,
                );
                (*stored, -*stored)
            }
            Self::LiggghtsEpsd2 => {
                *stored = liggghts_epsd2_rolling_torque(
                    *stored,
                    spin_i - spin_j,
                    c.normal,
                    spring_step,
                    limit,
                );
                (*stored, -*stored)
            }
            Self::RvdSpring => {
                *stored = elastic_plastic_rolling_torque(
                    *stored,
                    spin_i + spin_j,
                    c.normal,
                    spring_step,
                    limit,
                );
                (*stored, *stored)
            }
        }
    }

    /// The torque of a per-contact form on a particle spinning at ω_i against a wall, which does
    /// not spin: the pair torque on *i* with ω_j = 0. `contact.arm` must be
    /// [`RollingResistance::wall_arm`].
    pub fn wall_torque(
        self,
        contact: &RollingContact,
        spin_i: Vector3<f64>,
        stored: &mut Vector3<f64>,
    ) -> Vector3<f64> {
        self.pair_torques(contact, spin_i, Vector3::zeros(), stored)
            .0
    }

    /// The load μ_r N (N) the form's cap uses: `reported`, the contact law's
    /// [`ContactForce::rolling_load`](super::ContactForce::rolling_load), for every form but
    /// [`RollingResistance::LiggghtsEpsd2`], which takes
    /// μ_r |F_n| with the damped normal force `normal_force`, as LIGGGHTS does.
    pub fn friction_load(self, reported: f64, rolling_friction: f64, normal_force: f64) -> f64 {
        if self == Self::LiggghtsEpsd2 {
            rolling_friction * normal_force.abs()
        } else {
            reported
        }
    }

    /// The arm of a per-contact form at a wall, from the particle's `radius` R_i and `lever`
    /// R_i − δ/2 (centre to contact point): the lever for LIGGGHTS's `cdt` (`RelativeSpin`), R_i
    /// for EDEM's RVD (R* → R_i) and for the springs (LIGGGHTS's `epsd2`).
    pub fn wall_arm(self, radius: f64, lever: f64) -> f64 {
        if self == Self::RelativeSpin {
            lever
        } else {
            radius
        }
    }
}

/// What a per-contact rolling form needs of one contact this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingContact {
    /// μ_r N (N): the rolling friction times the load the friction acts with.
    pub friction_load: f64,
    /// The arm R (m): R* between particles, [`RollingResistance::wall_arm`] at a wall.
    pub arm: f64,
    /// Mindlin tangential stiffness S_t = 8G*a (N/m) at this step's contact radius; the rolling
    /// spring is k_r = S_t R².
    pub tangential_stiffness: f64,
    /// Unit contact normal **n**.
    pub normal: Vector3<f64>,
    /// Time step Δt (s).
    pub dt: f64,
}

/// Rolling friction load of one contact (N): μ_r N, with `load` the normal force N the friction
/// acts with, clamped at 0.
#[inline]
pub fn rolling_load(rolling_friction: f64, load: f64) -> f64 {
    rolling_friction * load.max(0.0)
}

/// Rolling capacity of one contact on one body (N·m): μ_r N R, the magnitude of EDEM's constant
/// directional torque −μ_r N R ω̂ while the body rolls. `rolling_load` is μ_r N
/// ([`rolling_load`]), `lever_arm` the distance R from the body's centre to the contact point.
#[inline]
pub fn rolling_capacity(rolling_load: f64, lever_arm: f64) -> f64 {
    rolling_load * lever_arm
}

/// The spin the integrator will give a body if no rolling torque acts:
/// ω* = ω + h T_other / I, where `horizon` h is the time over which the torque computed now
/// changes the spin ω it was computed from (Δt for velocity Verlet — the torque enters the
/// closing half kick of this step and the opening half kick of the next — and for symplectic
/// Euler; Δt/2 for the first Verlet half kick of a run). `inv_inertia` is 1/I (0 if fixed).
#[inline]
pub fn predicted_spin(
    omega: Vector3<f64>,
    other_torque: Vector3<f64>,
    inv_inertia: f64,
    horizon: f64,
) -> Vector3<f64> {
    omega + other_torque * (horizon * inv_inertia)
}

/// Rolling-resistance torque on one body whose contacts have total rolling capacity
/// C = Σ_k μ_r N_k R_k and whose spin would be ω* ([`predicted_spin`]) without it:
///
/// τ = −min(C, I|ω*|/h) ω*/|ω*|.
///
/// When the body rolls (I|ω*|/h > C) this is EDEM's CDT, the full torque C opposite to the spin.
/// Otherwise it is the torque −I ω*/h that brings the spin to exactly zero at the end of the
/// horizon h: like static friction, rolling resistance then holds the body against any torque
/// up to C, never reverses the spin, and a body at rest under no torque feels none (ω* = 0).
#[inline]
pub fn rolling_resistance_torque(
    capacity: f64,
    predicted_spin: Vector3<f64>,
    inertia: f64,
    horizon: f64,
) -> Vector3<f64> {
    let stopping = inertia / horizon;
    let spin = predicted_spin.norm();
    if capacity >= stopping * spin {
        -predicted_spin * stopping
    } else {
        -predicted_spin * (capacity / spin)
    }
}

/// EDEM's constant directional torque applied explicitly: τ = −C ω/|ω| with the body's current
/// spin ω, and zero for a body that does not spin (EDEM 2018 Theory Reference Guide, rolling
/// friction "type A"; Ai et al. 2011, model A).
#[inline]
pub fn explicit_rolling_torque(capacity: f64, spin: Vector3<f64>) -> Vector3<f64> {
    let norm = spin.norm();
    if norm > 0.0 {
        -spin * (capacity / norm)
    } else {
        Vector3::zeros()
    }
}

/// LIGGGHTS's pairwise constant directional torque (LIGGGHTS-PUBLIC 3.8,
/// `rolling_model_cdt.h`; the formula, not the code): on particle *i* of a contact with normal
/// **n**, load N and rolling friction μ_r,
///
/// τ_i = −μ_r N R* (ŵ − (ŵ·**n**) **n**),  ŵ = (ω_i − ω_j)/|ω_i − ω_j|,  τ_j = −τ_i,
///
/// zero when the pair does not spin relative to each other. `friction_load` is μ_r N (N·m/m),
/// `arm` R* = R_i R_j/(R_i + R_j). Unlike EDEM's form ([`explicit_rolling_torque`]) a pair
/// rotating rigidly together feels none, and the arm between equal spheres is R/2, not R.
#[inline]
pub fn relative_spin_rolling_torque(
    friction_load: f64,
    arm: f64,
    relative_spin: Vector3<f64>,
    normal: Vector3<f64>,
) -> Vector3<f64> {
    let norm = relative_spin.norm();
    if norm > 0.0 {
        let w = relative_spin / norm;
        -(w - normal * w.dot(&normal)) * (friction_load * arm)
    } else {
        Vector3::zeros()
    }
}

/// EDEM's RVD rolling friction (Altair EDEM, Creator physics, "RVD Rolling Friction"; a 3-D form
/// of Ai et al. 2011's type A): on both particles of a contact with normal **n**, load N and
/// rolling friction μ_r,
///
/// τ_i = τ_j = −μ_r N R* ω̂_rel,  ω̂_rel = **n** × **v**_t/|**v**_t|,  **v**_t = ½(ω_i + ω_j) × **r**_ij,
///
/// with **r**_ij the centre-to-centre vector, so ω̂_rel is the unit tangential part of
/// **s** = ω_i + ω_j (the direction of the spin-driven slip at the contact turned back into an
/// axis), and zero when that part vanishes. At a geometry **v**_t = R_i ω_i × **n**: pass
/// **s** = ω_i and R* = R_i. `friction_load` is μ_r N (N), `arm` R*. Unlike
/// [`relative_spin_rolling_torque`] a pair turning together is braked, like EDEM's Standard form;
/// unlike that form two grains turning against each other as meshed gears (ω_j = −ω_i) feel none.
#[inline]
pub fn rvd_rolling_torque(
    friction_load: f64,
    arm: f64,
    spin_sum: Vector3<f64>,
    normal: Vector3<f64>,
) -> Vector3<f64> {
    let tangential = spin_sum - normal * spin_sum.dot(&normal);
    let norm = tangential.norm();
    if norm > 0.0 {
        -tangential * (friction_load * arm / norm)
    } else {
        Vector3::zeros()
    }
}

/// One step of an elastic–plastic rolling spring (Ai et al. 2011, *Powder Technol.* 206, 269,
/// model C without its dashpot; the formula of LIGGGHTS-PUBLIC 3.8 `rolling_model_epsd2.h`, not
/// its code): the torque M on *i* that the contact carries from step to step,
///
/// M ← rot(M) − k_r Δt (**s** − (**s**·**n**)**n**),  then |M| ≤ μ_r N R (scaled back onto the limit),
///
/// with `rate` **s** the spin the spring resists, `spring_step` k_r Δt = S_t R² Δt and `limit`
/// μ_r N R. rot() transports M onto the current tangent plane keeping its length
/// ([`mindlin::rotate_onto_tangent_plane`](super::mindlin::rotate_onto_tangent_plane)), so the
/// spring never twists; LIGGGHTS keeps the stored torque unprojected. Below the limit the spring
/// holds a grain at a rotation M/k_r; at the limit it is the constant directional torque.
#[inline]
pub fn elastic_plastic_rolling_torque(
    stored: Vector3<f64>,
    rate: Vector3<f64>,
    normal: Vector3<f64>,
    spring_step: f64,
    limit: f64,
) -> Vector3<f64> {
    let carried = super::mindlin::rotate_onto_tangent_plane(stored, normal);
    liggghts_epsd2_rolling_torque(carried, rate, normal, spring_step, limit)
}

/// The rolling spring as LIGGGHTS-PUBLIC 3.8 `rolling_model_epsd2.h` computes it (the formula, not
/// the code): M ← M − k_r Δt (**s** − (**s**·**n**)**n**), |M| ≤ `limit` (≥ 0; scaled back onto
/// it), with the stored M *not* carried onto the current tangent plane, so a contact that turns
/// keeps a part of M along the new normal, which then acts as a twisting torque.
/// [`elastic_plastic_rolling_torque`] projects it first and then takes this same step.
#[inline]
pub fn liggghts_epsd2_rolling_torque(
    stored: Vector3<f64>,
    rate: Vector3<f64>,
    normal: Vector3<f64>,
    spring_step: f64,
    limit: f64,
) -> Vector3<f64> {
    let tangential_rate = rate - normal * rate.dot(&normal);
    let trial = stored - tangential_rate * spring_step;
    let limit = limit.max(0.0);
    let trial_sq = trial.norm_squared();
    if trial_sq <= limit * limit {
        trial
    } else {
        trial * (limit / trial_sq.sqrt())
    }
}
