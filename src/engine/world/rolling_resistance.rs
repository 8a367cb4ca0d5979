//! The per-particle rolling forms (`contact::rolling`, `docs/contact-models.md` §Rolling): the
//! capacities of a particle's contacts summed per form, and the torque applied once every other
//! torque of the step is known.

use nalgebra::Vector3;

use crate::engine::contact::rolling;

use super::World;

/// Rolling capacity Σ μ_r N R (N·m) of contacts whose form the World applies per particle,
/// split by that form: `constraint` for [`rolling::RollingResistance::Constraint`], `explicit`
/// for [`rolling::RollingResistance::ExplicitTorque`]. The per-contact forms add to neither.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct RollingCapacity {
    pub(super) constraint: f64,
    pub(super) explicit: f64,
}

impl RollingCapacity {
    /// One contact's capacity `capacity` (N·m) under `form`.
    #[inline]
    pub(super) fn of(form: rolling::RollingResistance, capacity: f64) -> Self {
        match form {
            rolling::RollingResistance::Constraint => RollingCapacity {
                constraint: capacity,
                explicit: 0.0,
            },
            rolling::RollingResistance::ExplicitTorque => RollingCapacity {
                constraint: 0.0,
                explicit: capacity,
            },
            _ => RollingCapacity::default(),
        }
    }

    /// Adds `other` form by form.
    #[inline]
    pub(super) fn add(&mut self, other: &RollingCapacity) {
        self.constraint += other.constraint;
        self.explicit += other.explicit;
    }
}

impl World {
    /// Rolling resistance as a per-particle constraint (`contact::rolling`, derivation in
    /// `docs/contact-models.md` §Rolling): with every other torque T of the step known, each
    /// particle with rolling capacity C gets τ = −min(C, I|ω*|/h) ω̂*, ω* = ω + h T/I. The
    /// reaction of each wall contact's share C_k/C of τ is added to that wall's torque, and the
    /// walls' loads are published. `ExplicitTorque` applies −C ω̂ instead. The per-contact forms
    /// (`RelativeSpin`, `Rvd` and the springs) were applied in `particle_contact_forces` and
    /// `wall_contact_forces`, which leave C at zero.
    pub(super) fn apply_rolling_resistance(&mut self, spin_horizon: f64) {
        let p = &mut self.particles;
        let s = &mut self.scratch;
        let wall_contacts = &self.wall_contacts.current;
        for (c, capacity) in wall_contacts.iter().zip(&s.wall_rolling_capacity) {
            s.rolling_capacity[c.particle as usize].add(capacity);
        }
        s.rolling_torque.clear();
        s.rolling_torque
            .resize(p.len(), (Vector3::zeros(), Vector3::zeros()));
        for (i, capacity) in s.rolling_capacity.iter().enumerate() {
            if capacity.explicit > 0.0 {
                let tau =
                    rolling::explicit_rolling_torque(capacity.explicit, p.angular_velocity[i]);
                p.torque[i] += tau;
                s.rolling_torque[i].1 = tau;
            }
            if capacity.constraint > 0.0 {
                let spin = rolling::predicted_spin(
                    p.angular_velocity[i],
                    p.torque[i],
                    p.inv_inertia[i],
                    spin_horizon,
                );
                let tau = rolling::rolling_resistance_torque(
                    capacity.constraint,
                    spin,
                    p.inertia[i],
                    spin_horizon,
                );
                p.torque[i] += tau;
                s.rolling_torque[i].0 = tau;
            }
        }
        for (c, capacity) in wall_contacts.iter().zip(&s.wall_rolling_capacity) {
            let i = c.particle as usize;
            let load = &mut self.wall_load[c.wall as usize].1;
            if capacity.constraint > 0.0 {
                let share = capacity.constraint / s.rolling_capacity[i].constraint;
                *load -= s.rolling_torque[i].0 * share;
            }
            if capacity.explicit > 0.0 {
                let share = capacity.explicit / s.rolling_capacity[i].explicit;
                *load -= s.rolling_torque[i].1 * share;
            }
        }
        for (wall, load) in self.walls.iter_mut().zip(&self.wall_load) {
            wall.force = load.0;
            wall.torque = load.1;
        }
    }
}
