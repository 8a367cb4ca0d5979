//! Contact laws, composed from parts as in LAMMPS `pair_style granular` and MercuryDPM species:
//! a normal law (Hertz or JKR), viscous damping, a tangential (Mindlin) spring with Coulomb limit
//! and a rolling-resistance torque. Derivations: `docs/contact-models.md`, `docs/jkr.md`.
//!
//! The law never knows which shapes touch: sphere–sphere, sphere–plane and sphere–triangle all
//! produce a [`ContactGeometry`], and [`evaluate`] turns geometry + pair parameters + history into
//! forces. That is what lets a meshed plane and an analytic plane give identical forces.

pub mod hertz;
pub mod jkr;
pub mod mindlin;
pub mod pair;
pub mod rolling;
pub mod twisting;

pub use pair::{InteractionPair, PairFields};

use crate::engine::material::{
    Material, effective_mass, effective_radius, effective_shear_modulus, effective_young_modulus,
};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which cohesion law acts between a pair.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub enum CohesionModel {
    /// No cohesion: plain Hertz–Mindlin.
    #[default]
    None,
    /// EDEM's "Hertz–Mindlin with JKR" (version 1): non-hysteretic, the same curve on approach
    /// and retreat, attraction from the gap δ_c.
    JkrEdem,
    /// Classical hysteretic JKR (Thornton & Ning 1998; LAMMPS `jkr`): forms at δ = 0 (snap-in to
    /// −8/9 F_c), breaks at the classical separation overlap δ_min < 0 (at −5/9 F_c).
    JkrHysteretic,
}

/// The load N that the Coulomb limit μ_s N and the rolling capacity μ_r N R act with under a JKR
/// law (docs/contact-models.md §Coulomb, "Which normal force N"). Without cohesion both are the
/// elastic Hertz force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JkrFrictionLoad {
    /// N = F_JKR + 2F_c with the law's pull-off F_c = 3πγR* (Thornton & Yin 1991; LAMMPS
    /// `jkr`): ≥ F_c on the stable branch, so a resting cohesive contact keeps friction.
    #[default]
    Thornton,
    /// N = max(F_JKR, 0), the net elastic normal force: the adhesion adds no friction, and a
    /// contact at its zero-load equilibrium or in tension slides and rolls freely.
    Net,
    /// N = 4E*a³/(3R*), the Hertzian (repulsive) term of F_JKR = 4E*a³/(3R*) − √(16πγE*a³):
    /// EDEM's manual has friction depend on "the positive repulsive part of JKR normal force".
    /// 4F_c at zero load, F_c at the classical pull-off radius, above F_JKR + 2F_c in compression.
    Repulsive,
}

/// Kinematics of one contact at the current instant, shape-independent.
///
/// Convention: body *i* is always a particle; body *j* is a particle or a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal pointing from body *j* towards particle *i*.
    pub normal: Vector3<f64>,
    /// Normal overlap δ (m): positive when the bodies interpenetrate, negative for a gap.
    pub overlap: f64,
    /// Velocity of *i* relative to *j* at the contact point (m/s), including the rotational parts
    /// ω_i × (−a_i n) − ω_j × (a_j n) and, for moving walls, the wall's velocity at that point.
    pub relative_velocity: Vector3<f64>,
    /// Vector from the centre of *i* to the contact point (m): the lever arm for torque on *i*.
    pub branch_i: Vector3<f64>,
    /// Vector from the centre of *j* to the contact point (m); zero for walls.
    pub branch_j: Vector3<f64>,
}

/// Per-contact parameters, computed once when a contact forms (effective quantities of the
/// material pair and the two radii and masses), as Yade's `Ip2_*` functors do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// Effective radius R* (m); equals the particle radius against a wall.
    pub r_star: f64,
    /// Effective mass m* (kg); equals the particle mass against a wall.
    pub m_star: f64,
    /// Radius of particle *i* (m). (The rolling capacity's lever arm is |`branch_i`|, EDEM's
    /// centre-to-contact-point distance.)
    pub radius_i: f64,
    /// Radius of body *j* (m); `f64::INFINITY` for walls.
    pub radius_j: f64,
    /// Damping ratio β = ln e / √(ln² e + π²) (≤ 0), from the pair's restitution e.
    pub damping_beta: f64,
    /// Coefficient of static friction μ_s.
    pub static_friction: f64,
    /// Coefficient of rolling friction μ_r.
    pub rolling_friction: f64,
    /// Surface energy γ (J/m²).
    pub surface_energy: f64,
    /// Cohesion law of the pair.
    pub cohesion: CohesionModel,
    /// √R* (m^½), precomputed for the Hertz force and contact radius.
    pub sqrt_r_star: f64,
    /// −2√(5/6) β √(2E* m*): the normal damping coefficient is this times √a (a: contact radius).
    pub normal_damping_factor: f64,
    /// −2√(5/6) β √(8G* m*): the tangential damping coefficient is this times √a.
    pub tangential_damping_factor: f64,
    /// JKR radius unit a_u = (γR*²/E*)^{1/3} (m); zero without cohesion (see [`jkr::JkrScales`]).
    pub jkr_radius_unit: f64,
    /// √a_u (m^½), so √a = s √a_u without another square root.
    pub jkr_sqrt_radius_unit: f64,
    /// JKR overlap unit δ_u = (γ²R*/E*²)^{1/3} (m); zero without cohesion.
    pub jkr_overlap_unit: f64,
    /// JKR force unit πγR* (N); zero without cohesion, which selects plain Hertz.
    pub jkr_force_unit: f64,
    /// Overlap below which the normal law gives no force (m): 0 for Hertz, δ_c < 0 for EDEM JKR,
    /// δ_min < 0 for hysteretic JKR (bonded pairs only).
    pub cutoff_overlap: f64,
    /// The load friction and rolling resistance act with under JKR ([`JkrFrictionLoad`]).
    #[serde(default)]
    pub jkr_friction_load: JkrFrictionLoad,
    /// The pair's own rolling-resistance form ([`InteractionPair::rolling_resistance`]);
    /// `None`: the world's ([`ContactParams::rolling_form`]).
    #[serde(default)]
    pub rolling_resistance: Option<rolling::RollingResistance>,
    /// The pair's own twisting law ([`InteractionPair::twisting_resistance`]); `None`: the
    /// world's ([`ContactParams::twisting_law`]).
    #[serde(default)]
    pub twisting_resistance: Option<twisting::TwistingResistance>,
}

impl ContactParams {
    /// Parameters of a particle–particle contact: materials, pair properties, radii (m) and
    /// masses (kg) of the two particles, which must be positive and finite.
    pub fn between_particles(
        mat_i: &Material,
        mat_j: &Material,
        pair: &InteractionPair,
        radius_i: f64,
        mass_i: f64,
        radius_j: f64,
        mass_j: f64,
    ) -> ContactParams {
        Self::build(mat_i, mat_j, pair, radius_i, mass_i, radius_j, mass_j)
    }

    /// Parameters of a particle–wall contact: the wall acts as R → ∞, m → ∞ (so R* = r, m* = m).
    pub fn particle_wall(
        mat_particle: &Material,
        mat_wall: &Material,
        pair: &InteractionPair,
        radius: f64,
        mass: f64,
    ) -> ContactParams {
        Self::build(
            mat_particle,
            mat_wall,
            pair,
            radius,
            mass,
            f64::INFINITY,
            f64::INFINITY,
        )
    }

    #[allow(clippy::too_many_arguments)] // private: the two public constructors spell it out
    fn build(
        mat_i: &Material,
        mat_j: &Material,
        pair: &InteractionPair,
        radius_i: f64,
        mass_i: f64,
        radius_j: f64,
        mass_j: f64,
    ) -> ContactParams {
        let e_star = effective_young_modulus(mat_i, mat_j);
        let g_star = effective_shear_modulus(mat_i, mat_j);
        let r_star = effective_radius(radius_i, radius_j);
        let m_star = effective_mass(mass_i, mass_j);
        let beta = hertz::damping_beta(pair.restitution);
        let gamma = pair.surface_energy_j_m2;
        // A γ so small that a_u³ = γR*²/E* is subnormal (γ ≲ 1e-294 J/m² for soil) would lose
        // digits in the units; such a law is Hertz to every digit, so it is treated as Hertz.
        let cohesive =
            pair.cohesion != CohesionModel::None && (gamma * r_star * r_star / e_star).is_normal();
        let scales = if cohesive {
            jkr::JkrScales::new(e_star, r_star, gamma)
        } else {
            jkr::JkrScales {
                radius_unit: 0.0,
                overlap_unit: 0.0,
                force_unit: 0.0,
            }
        };
        let cutoff_overlap = if cohesive {
            -jkr::jkr_critical_gap(pair.cohesion, e_star, r_star, gamma)
        } else {
            0.0
        };
        ContactParams {
            e_star,
            g_star,
            r_star,
            m_star,
            radius_i,
            radius_j,
            damping_beta: beta,
            static_friction: pair.static_friction,
            rolling_friction: pair.rolling_friction,
            surface_energy: gamma,
            cohesion: pair.cohesion,
            sqrt_r_star: r_star.sqrt(),
            normal_damping_factor: hertz::damping_coefficient(beta, 2.0 * e_star, m_star),
            tangential_damping_factor: hertz::damping_coefficient(beta, 8.0 * g_star, m_star),
            jkr_radius_unit: scales.radius_unit,
            jkr_sqrt_radius_unit: scales.radius_unit.sqrt(),
            jkr_overlap_unit: scales.overlap_unit,
            jkr_force_unit: scales.force_unit,
            cutoff_overlap,
            jkr_friction_load: pair.jkr_friction_load.unwrap_or_default(),
            rolling_resistance: pair.rolling_resistance,
            twisting_resistance: pair.twisting_resistance,
        }
    }

    /// The rolling form of this contact in a world whose default form is `default`: the pair's
    /// own, or `default` when the pair names none.
    #[inline]
    pub fn rolling_form(&self, default: rolling::RollingResistance) -> rolling::RollingResistance {
        self.rolling_resistance.unwrap_or(default)
    }

    /// The twisting law of this contact in a world whose default law is `default`: the pair's
    /// own, or `default` when the pair names none.
    #[inline]
    pub fn twisting_law(
        &self,
        default: twisting::TwistingResistance,
    ) -> twisting::TwistingResistance {
        self.twisting_resistance.unwrap_or(default)
    }

    /// The same parameters with another JKR friction load ([`JkrFrictionLoad`]).
    pub fn with_jkr_friction_load(self, rule: JkrFrictionLoad) -> ContactParams {
        ContactParams {
            jkr_friction_load: rule,
            ..self
        }
    }
}

/// State carried by a contact from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Accumulated tangential spring displacement (m), kept in the current tangent plane.
    pub tangential_displacement: Vector3<f64>,
    /// Hysteretic JKR only: whether the pair has touched and not yet broken apart.
    pub jkr_bonded: bool,
    /// Rolling-spring forms only: the elastic–plastic rolling torque on *i* (N·m), kept in the
    /// current tangent plane ([`rolling::elastic_plastic_rolling_torque`]).
    pub rolling_torque: Vector3<f64>,
    /// Twisting forms only: the contact's twist angle ψ (rad) about its normal
    /// ([`twisting::marshall_twisting_torque`]).
    pub twist_angle: f64,
}

/// What a contact does to its two bodies this step.
///
/// The rolling-resistance torque is not part of it: it depends on the pair's rolling form, and
/// for the per-particle forms on all of a particle's contacts and torques ([`rolling`]), so a
/// contact only reports the load μ_r N its rolling resistance acts with, and the world applies
/// the torque with the form's lever arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Total contact force on *i* (N); *j* receives the opposite.
    pub force_on_i: Vector3<f64>,
    /// Moment of the contact force on *i* (N·m): branch_i × force (no rolling resistance).
    pub torque_on_i: Vector3<f64>,
    /// Moment of the contact force on *j* (N·m): branch_j × (−force); zero for walls.
    pub torque_on_j: Vector3<f64>,
    /// Signed normal force magnitude (N), positive in compression (for pressures and stresses).
    pub normal_force: f64,
    /// Rolling friction load μ_r N (N), N ≥ 0 the friction load of the normal law: the largest
    /// rolling torque on a body is this times the body's lever arm
    /// ([`ContactForce::rolling_capacity_on`]).
    pub rolling_load: f64,
    /// Mindlin tangential stiffness S_t = 8G*a at this step's contact radius (N/m), for the
    /// rolling spring k_r = S_t R² of the spring forms ([`rolling::RollingContact`]).
    pub tangential_stiffness: f64,
    /// Contact radius a (m), for the twisting law ([`twisting::TwistingContact`]).
    pub contact_radius: f64,
    /// Tangential damping coefficient c_t (N·s/m) at this step's contact radius.
    pub tangential_damping: f64,
    /// Coulomb limit μ_s N of the tangential force (N).
    pub sliding_limit: f64,
}

impl ContactForce {
    /// No force and no torque: the pair does not interact.
    pub const ZERO: ContactForce = ContactForce {
        force_on_i: Vector3::new(0.0, 0.0, 0.0),
        torque_on_i: Vector3::new(0.0, 0.0, 0.0),
        torque_on_j: Vector3::new(0.0, 0.0, 0.0),
        normal_force: 0.0,
        rolling_load: 0.0,
        tangential_stiffness: 0.0,
        contact_radius: 0.0,
        tangential_damping: 0.0,
        sliding_limit: 0.0,
    };

    /// Rolling capacity of this contact on the body whose centre-to-contact vector is `branch`
    /// (N·m): μ_r N |branch| ([`rolling::rolling_capacity`]), the largest rolling torque it can
    /// exert on that body (exerted in full while the body rolls); zero on a wall (`branch` = 0).
    #[inline]
    pub fn rolling_capacity_on(&self, branch: &Vector3<f64>) -> f64 {
        rolling::rolling_capacity(self.rolling_load, branch.norm())
    }
}

/// The normal law's answer at one overlap: elastic force, contact radius and the load that
/// friction and rolling resistance act with.
#[derive(Debug, Clone, Copy, PartialEq)]
struct NormalState {
    /// Elastic normal force (N), positive in compression (Hertz, or JKR including adhesion).
    elastic_force: f64,
    /// Contact radius a (m).
    contact_radius: f64,
    /// √a (m^½), for the damping coefficients.
    sqrt_contact_radius: f64,
    /// Load N for the Coulomb limit and the rolling torque (N, ≥ 0): the Hertz force, or under
    /// JKR F_JKR + 2F_c, max(F_JKR, 0) or 4E*a³/(3R*) ([`JkrFrictionLoad`];
    /// `docs/contact-models.md` §Coulomb).
    friction_load: f64,
}

/// Hertz state at overlap δ > 0: a = √R* √δ, F = 4/3 E* a δ.
#[inline]
fn hertz_state(params: &ContactParams, overlap: f64) -> NormalState {
    let contact_radius = params.sqrt_r_star * overlap.sqrt();
    let elastic_force = 4.0 / 3.0 * params.e_star * contact_radius * overlap;
    NormalState {
        elastic_force,
        contact_radius,
        sqrt_contact_radius: contact_radius.sqrt(),
        friction_load: elastic_force,
    }
}

/// JKR state on the stable branch at overlap δ (the caller has checked δ against the cutoff).
#[inline]
fn jkr_state(params: &ContactParams, overlap: f64) -> NormalState {
    let root = jkr::jkr_stable_root(overlap / params.jkr_overlap_unit);
    let elastic_force = params.jkr_force_unit * jkr::jkr_force_hat(root);
    NormalState {
        elastic_force,
        contact_radius: root * root * params.jkr_radius_unit,
        sqrt_contact_radius: root * params.jkr_sqrt_radius_unit,
        friction_load: match params.jkr_friction_load {
            // F + 2F_c with F_c = 3πγR* = 3 F_u; ≥ F_c > 0 on the stable branch.
            JkrFrictionLoad::Thornton => elastic_force + 6.0 * params.jkr_force_unit,
            JkrFrictionLoad::Net => elastic_force.max(0.0),
            // 4E*a³/(3R*) = F_u (4/(3π)) s⁶ at s = √(a/a_u).
            JkrFrictionLoad::Repulsive => {
                let s3 = root * root * root;
                params.jkr_force_unit * (4.0 / (3.0 * std::f64::consts::PI)) * s3 * s3
            }
        },
    }
}

/// The normal law at overlap δ, updating the hysteretic bond; `None` when the pair does not interact.
#[inline]
fn normal_state(
    params: &ContactParams,
    history: &mut ContactHistory,
    overlap: f64,
) -> Option<NormalState> {
    if params.jkr_force_unit == 0.0 {
        // No cohesion, or a JKR law with γ = 0: exactly Hertz.
        return (overlap > 0.0).then(|| hertz_state(params, overlap));
    }
    match params.cohesion {
        CohesionModel::JkrHysteretic => {
            history.jkr_bonded =
                jkr::jkr_hysteretic_bonded(history.jkr_bonded, overlap, params.cutoff_overlap);
            history.jkr_bonded.then(|| jkr_state(params, overlap))
        }
        _ => (overlap >= params.cutoff_overlap).then(|| jkr_state(params, overlap)),
    }
}

/// Evaluate the contact law for one pair over one step of length `dt` (s).
///
/// Composition (EDEM Hertz–Mindlin [with JKR]): normal elastic force (Hertz or JKR) plus viscous
/// damping −c_n v_n with c_n = −2√(5/6)β√(S_n m*), S_n = 2E*a; Mindlin tangential spring with
/// S_t = 8G*a, damping −c_t v_t and Coulomb limit μ_s N; rolling friction load μ_r N (the
/// torque itself is applied by the world with the rolling form's arm, [`rolling`]). `history`
/// is updated in place (spring displacement, JKR bond); when the pair stops interacting it is
/// reset to the default and the force is [`ContactForce::ZERO`].
#[inline]
pub fn evaluate(
    geom: &ContactGeometry,
    params: &ContactParams,
    history: &mut ContactHistory,
    dt: f64,
) -> ContactForce {
    let Some(state) = normal_state(params, history, geom.overlap) else {
        *history = ContactHistory::default();
        return ContactForce::ZERO;
    };
    let n = geom.normal;
    let v = geom.relative_velocity;
    let v_n = v.dot(&n);
    let v_t = v - n * v_n;

    let normal_force =
        state.elastic_force - params.normal_damping_factor * state.sqrt_contact_radius * v_n;

    let tangential_stiffness =
        mindlin::mindlin_tangential_stiffness(params.g_star, state.contact_radius);
    let tangential_damping = params.tangential_damping_factor * state.sqrt_contact_radius;
    let tangential = mindlin::mindlin_tangential_update(
        history.tangential_displacement,
        n,
        v_t,
        dt,
        tangential_stiffness,
        tangential_damping,
        params.static_friction,
        state.friction_load,
    );
    history.tangential_displacement = tangential.displacement;

    let force_on_i = n * normal_force + tangential.force;
    ContactForce {
        force_on_i,
        torque_on_i: geom.branch_i.cross(&force_on_i),
        torque_on_j: geom.branch_j.cross(&(-force_on_i)),
        normal_force,
        rolling_load: rolling::rolling_load(params.rolling_friction, state.friction_load),
        tangential_stiffness,
        contact_radius: state.contact_radius,
        tangential_damping,
        sliding_limit: params.static_friction * state.friction_load.max(0.0),
    }
}

/// Largest gap (m, ≥ 0) at which a pair with these parameters interacts: what neighbour search
/// and contact persistence must reach. −δ_c for EDEM JKR, −δ_min for hysteretic JKR, 0 otherwise.
pub fn contact_range(params: &ContactParams) -> f64 {
    -params.cutoff_overlap
}

/// Whether a contact's history must be kept after [`evaluate`] at this overlap: Hertz while
/// δ > 0, EDEM JKR while δ ≥ δ_c, hysteretic JKR while bonded (a bonded pair at a gap must survive
/// neighbour-list rebuilds).
pub fn contact_persists(params: &ContactParams, history: &ContactHistory, overlap: f64) -> bool {
    if params.jkr_force_unit == 0.0 {
        return overlap > 0.0;
    }
    match params.cohesion {
        CohesionModel::JkrHysteretic => history.jkr_bonded,
        _ => overlap >= params.cutoff_overlap,
    }
}
