//! Time integration of translation and rotation of spheres (isotropic inertia, so ω needs no
//! orientation). Derivation and the comparison on the impact tests: `docs/time-integration.md`;
//! tests: `tests/analytic_hertz.rs` (energy, convergence), `tests/restitution.rs`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::particles::Particles;

/// Which scheme advances the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Integrator {
    /// Velocity Verlet (kick–drift–kick): second order, time-reversible for conservative forces.
    /// Velocity-dependent forces (damping, tangential spring) see the half-step velocity.
    #[default]
    VelocityVerlet,
    /// First-order symplectic (semi-implicit) Euler, EDEM's default: v += a dt, then x += v dt.
    SymplecticEuler,
}

/// Adds `fraction·dt` times the accelerations to the velocities and angular velocities:
/// v += f dt F/m, ω += f dt T/I. Fixed particles have zero inverse mass and inertia.
pub fn kick(particles: &mut Particles, fraction: f64, dt: f64) {
    let h = fraction * dt;
    let Particles {
        velocity,
        angular_velocity,
        force,
        torque,
        inv_mass,
        inv_inertia,
        ..
    } = particles;
    for (((v, f), w), (t, (&im, &ii))) in velocity
        .iter_mut()
        .zip(force.iter())
        .zip(angular_velocity.iter_mut())
        .zip(torque.iter().zip(inv_mass.iter().zip(inv_inertia.iter())))
    {
        *v += f * (h * im);
        *w += t * (h * ii);
    }
}

/// Advances positions by dt v and reports whether every new position and velocity is finite.
/// Fixed particles move too, with the constant velocity they were given (zero: they stay put).
pub fn drift(particles: &mut Particles, dt: f64) -> bool {
    let mut finite = true;
    for (x, v) in particles.position.iter_mut().zip(particles.velocity.iter()) {
        *x += v * dt;
        finite &= is_finite(x) & is_finite(v);
    }
    finite
}

fn is_finite(v: &Vector3<f64>) -> bool {
    v.x.is_finite() & v.y.is_finite() & v.z.is_finite()
}
