//! One contact over one step, the same for particle–particle and particle–wall contacts: the
//! contact law, the pair's twisting law and its rolling form (`docs/contact-models.md`).

use nalgebra::Vector3;

use crate::engine::contact::{self, ContactGeometry, rolling, twisting};
use crate::engine::contacts::ActiveContact;

use super::rolling_resistance::RollingCapacity;

/// The sub-models of contacts whose pair names none of its own.
#[derive(Debug, Clone, Copy)]
pub(super) struct SubModelDefaults {
    pub(super) rolling: rolling::RollingResistance,
    pub(super) twisting: twisting::TwistingResistance,
}

/// The two bodies of a contact as the resistance torques see them.
#[derive(Debug, Clone, Copy)]
pub(super) struct Bodies {
    /// Spin ω_i of particle *i* (rad/s).
    pub(super) spin_i: Vector3<f64>,
    /// Spin of body *j* (rad/s): particle *j*'s, or the wall's angular velocity.
    pub(super) spin_j: Vector3<f64>,
    /// Radius of particle *i* (m).
    pub(super) radius_i: f64,
    /// Radius of body *j* (m); `f64::INFINITY` for a wall.
    pub(super) radius_j: f64,
}

/// What one contact does to its two bodies in one step: the contact law's force and moments,
/// and the torques and capacities of the pair's twisting law and rolling form.
pub(super) struct Interaction {
    /// The contact law's answer.
    pub(super) law: contact::ContactForce,
    /// Twisting torque on *i* (N·m); *j* receives the opposite.
    pub(super) twisting_on_i: Option<Vector3<f64>>,
    /// Per-contact rolling torques (on *i*, on *j*) (N·m); at a wall, *j*'s is the reaction.
    pub(super) rolling: Option<(Vector3<f64>, Vector3<f64>)>,
    /// Rolling capacity on *i* of a per-particle form ([`RollingCapacity`]).
    pub(super) capacity_i: RollingCapacity,
    /// Rolling capacity on *j* of a per-particle form; zero for a wall.
    pub(super) capacity_j: RollingCapacity,
}

impl Interaction {
    /// Adds the twisting and then the per-contact rolling torques to the torque accumulators
    /// of *i* and *j*, after the caller added the contact law's moments.
    #[inline]
    pub(super) fn add_resistance_torques(
        &self,
        torque_i: &mut Vector3<f64>,
        torque_j: &mut Vector3<f64>,
    ) {
        if let Some(tau) = self.twisting_on_i {
            *torque_i += tau;
            *torque_j -= tau;
        }
        if let Some((tau_i, tau_j)) = self.rolling {
            *torque_i += tau_i;
            *torque_j += tau_j;
        }
    }
}

/// One contact over one step, particle–particle or particle–wall: the contact law
/// ([`contact::evaluate`]), the pair's twisting law ([`twisting_torque`]) and its rolling form,
/// either applied here contact by contact ([`rolling::RollingResistance::pair_torques`], arm R*
/// between particles, [`rolling::RollingResistance::wall_arm`] at a wall) or reported as the
/// capacity μ_r N |branch| a per-particle form applies later. The law's μ_r N is multiplied by
/// an arm once, here.
#[inline]
pub(super) fn interact(
    geom: &ContactGeometry,
    contact: &mut ActiveContact,
    bodies: &Bodies,
    defaults: &SubModelDefaults,
    dt: f64,
) -> Interaction {
    let law = contact::evaluate(geom, &contact.params, &mut contact.history, dt);
    let params = &contact.params;
    let history = &mut contact.history;
    let form = params.rolling_form(defaults.rolling);
    let twisting_on_i = params.twisting_law(defaults.twisting).is_active().then(|| {
        twisting_torque(
            &law,
            bodies.spin_i,
            bodies.spin_j,
            geom.normal,
            dt,
            &mut history.twist_angle,
        )
    });
    let at_wall = !bodies.radius_j.is_finite();
    let mut x = Interaction {
        law,
        twisting_on_i,
        rolling: None,
        capacity_i: RollingCapacity::default(),
        capacity_j: RollingCapacity::default(),
    };
    if !form.is_per_contact() {
        x.capacity_i = RollingCapacity::of(form, law.rolling_capacity_on(&geom.branch_i));
        if !at_wall {
            x.capacity_j = RollingCapacity::of(form, law.rolling_capacity_on(&geom.branch_j));
        }
    } else if law.rolling_load > 0.0 {
        let (ri, rj) = (bodies.radius_i, bodies.radius_j);
        let arm = if at_wall {
            form.wall_arm(ri, geom.branch_i.norm())
        } else {
            ri * rj / (ri + rj)
        };
        // The per-contact forms take μ_r N as (μ_r N |b_i|)/|b_i|, the capacity divided by its
        // arm: that quotient differs from μ_r N in the last bit for about 8.5 % of contacts
        // (85 345 of 10⁶ random inputs), and the committed tables of these forms
        // (validation/investigations/*rvd*, *relative_spin*) were produced with it. Using
        // `law.rolling_load` here is a re-pin of those tables, not a refactor.
        let branch_arm = geom.branch_i.norm();
        let rolling = rolling::RollingContact {
            friction_load: form.friction_load(
                law.rolling_capacity_on(&geom.branch_i) / branch_arm,
                params.rolling_friction,
                law.normal_force,
            ),
            arm,
            tangential_stiffness: law.tangential_stiffness,
            normal: geom.normal,
            dt,
        };
        x.rolling = Some(if at_wall {
            let tau = form.wall_torque(&rolling, bodies.spin_i, &mut history.rolling_torque);
            (tau, -tau)
        } else {
            form.pair_torques(
                &rolling,
                bodies.spin_i,
                bodies.spin_j,
                &mut history.rolling_torque,
            )
        });
    }
    x
}

/// The Marshall twisting torque on *i* (N·m) of a contact that reports `force`, between bodies
/// spinning at `spin_i` and `spin_j`, about the unit `normal` **n**; updates the contact's twist
/// angle (reset when the pair does not interact).
#[inline]
fn twisting_torque(
    force: &contact::ContactForce,
    spin_i: Vector3<f64>,
    spin_j: Vector3<f64>,
    normal: Vector3<f64>,
    dt: f64,
    twist_angle: &mut f64,
) -> Vector3<f64> {
    if force.contact_radius <= 0.0 {
        *twist_angle = 0.0;
        return Vector3::zeros();
    }
    let law = twisting::TwistingContact {
        contact_radius: force.contact_radius,
        tangential_stiffness: force.tangential_stiffness,
        tangential_damping: force.tangential_damping,
        sliding_limit: force.sliding_limit,
        dt,
    };
    let rate = twisting::twist_rate(spin_i, spin_j, normal);
    let (torque, angle) = twisting::marshall_twisting_torque(*twist_angle, rate, &law);
    *twist_angle = angle;
    normal * torque
}
