//! Structure-of-arrays set of spherical particles.
//!
//! Each array is indexed by the particle's current *slot*; the world may permute slots (sorting
//! particles by grid cell for cache locality, see `docs/neighbour-search.md`), but every particle
//! keeps its stable `id` (its insertion order), which is what output and contact keys use.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::error::{Result, SandfishError};

/// Index of a particle's current slot in the arrays of [`Particles`].
pub type Slot = usize;

/// Stable particle identifier: the insertion order, unchanged by slot permutations.
pub type ParticleId = u32;

/// `slot_of_id` entry of a removed particle.
pub const REMOVED: u32 = u32::MAX;

/// Initial state of one sphere, for [`Particles::push`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereSpec {
    /// Centre position (m).
    pub position: Vector3<f64>,
    /// Translational velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Radius (m).
    pub radius_m: f64,
    /// Index into the world's material list; the density comes from it.
    pub material: usize,
    /// A fixed particle feels no force: it keeps the velocity it was given (zero: it stays put).
    pub fixed: bool,
}

impl SphereSpec {
    /// A sphere at rest at `position`.
    pub fn at_rest(position: Vector3<f64>, radius_m: f64, material: usize) -> Self {
        SphereSpec {
            position,
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            radius_m,
            material,
            fixed: false,
        }
    }

    /// The same sphere with translational velocity `velocity` (m/s).
    pub fn with_velocity(mut self, velocity: Vector3<f64>) -> Self {
        self.velocity = velocity;
        self
    }

    /// The same sphere with angular velocity `omega` (rad/s).
    pub fn with_angular_velocity(mut self, omega: Vector3<f64>) -> Self {
        self.angular_velocity = omega;
        self
    }

    /// The same sphere, fixed in space.
    pub fn fixed(mut self) -> Self {
        self.fixed = true;
        self
    }
}

/// Particle state as parallel arrays (one entry per slot).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Particles {
    /// Centre positions (m).
    pub position: Vec<Vector3<f64>>,
    /// Translational velocities (m/s).
    pub velocity: Vec<Vector3<f64>>,
    /// Angular velocities (rad/s).
    pub angular_velocity: Vec<Vector3<f64>>,
    /// Total force of the current step (N), including gravity.
    pub force: Vec<Vector3<f64>>,
    /// Total torque of the current step (N·m).
    pub torque: Vec<Vector3<f64>>,
    /// Radii (m).
    pub radius: Vec<f64>,
    /// Masses m = ρ 4/3 π r³ (kg).
    pub mass: Vec<f64>,
    /// Inverse masses 1/m (1/kg); zero for fixed particles, so the integrator leaves them alone.
    pub inv_mass: Vec<f64>,
    /// Moments of inertia of a solid sphere, I = 2/5 m r² (kg·m²).
    pub inertia: Vec<f64>,
    /// Inverse moments of inertia (1/(kg·m²)); zero for fixed particles.
    pub inv_inertia: Vec<f64>,
    /// Material index of each particle.
    pub material: Vec<u32>,
    /// Stable id of the particle in each slot.
    pub id: Vec<ParticleId>,
    /// Whether the particle is fixed (moves with constant velocity whatever the forces).
    pub fixed: Vec<bool>,
    /// Slot of each stable id: `slot_of_id[id[s]] == s`.
    pub slot_of_id: Vec<u32>,
}

impl Particles {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends a sphere of density `density_kg_m3` and returns its stable id.
    pub fn push(&mut self, spec: &SphereSpec, density_kg_m3: f64) -> Result<ParticleId> {
        let n = self.len();
        let field = |name: &str| format!("particles[{n}].{name}");
        if !(spec.radius_m.is_finite() && spec.radius_m > 0.0) {
            return Err(SandfishError::invalid(
                field("radius_m"),
                spec.radius_m,
                "finite and > 0",
            ));
        }
        if !(density_kg_m3.is_finite() && density_kg_m3 > 0.0) {
            return Err(SandfishError::invalid(
                field("density_kg_m3"),
                density_kg_m3,
                "finite and > 0",
            ));
        }
        for (name, v) in [
            ("position", spec.position),
            ("velocity", spec.velocity),
            ("angular_velocity", spec.angular_velocity),
        ] {
            if !v.iter().all(|c| c.is_finite()) {
                return Err(SandfishError::invalid(
                    field(name),
                    format!("{v:?}"),
                    "finite",
                ));
            }
        }
        // Ids are never reused: after removals the next id is the number ever added.
        let issued = self.slot_of_id.len();
        let id = ParticleId::try_from(issued).map_err(|_| {
            SandfishError::invalid("particles.len", issued, "fewer than 2^32 particles")
        })?;
        let r = spec.radius_m;
        let mass = density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        let inertia = 0.4 * mass * r * r;
        self.position.push(spec.position);
        self.velocity.push(spec.velocity);
        self.angular_velocity.push(spec.angular_velocity);
        self.force.push(Vector3::zeros());
        self.torque.push(Vector3::zeros());
        self.radius.push(r);
        self.mass.push(mass);
        self.inv_mass
            .push(if spec.fixed { 0.0 } else { 1.0 / mass });
        self.inertia.push(inertia);
        self.inv_inertia
            .push(if spec.fixed { 0.0 } else { 1.0 / inertia });
        self.material.push(spec.material as u32);
        self.id.push(id);
        self.fixed.push(spec.fixed);
        self.slot_of_id.push(n as u32);
        Ok(id)
    }

    /// Locks the rotation of the particle in `slot`: zero inverse inertia and zero angular
    /// velocity, so torques never spin it (a block-like sphere that can only slide; used by the
    /// Coulomb onset test, `tests/coulomb_sliding.rs`). The lock follows the particle through slot
    /// permutations like every other per-particle array.
    pub fn lock_rotation(&mut self, slot: Slot) {
        self.inv_inertia[slot] = 0.0;
        self.angular_velocity[slot] = Vector3::zeros();
    }

    /// Current slot of the particle with stable id `id`, if it exists (not removed).
    pub fn slot_of(&self, id: ParticleId) -> Option<Slot> {
        self.slot_of_id
            .get(id as usize)
            .filter(|&&s| s != REMOVED)
            .map(|&s| s as usize)
    }

    /// Keeps the particles whose slot has `keep[slot]` true, in their slot order; removed ids
    /// map to [`REMOVED`] in `slot_of_id` and are never reused.
    pub(crate) fn retain(&mut self, keep: &[bool]) {
        debug_assert_eq!(keep.len(), self.len());
        fn filter<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
            let mut k = keep.iter();
            // `keep` has one entry per element, so `next` never runs out.
            v.retain(|_| *k.next().unwrap_or(&true));
        }
        for (slot, &kept) in keep.iter().enumerate() {
            if !kept {
                self.slot_of_id[self.id[slot] as usize] = REMOVED;
            }
        }
        filter(&mut self.position, keep);
        filter(&mut self.velocity, keep);
        filter(&mut self.angular_velocity, keep);
        filter(&mut self.force, keep);
        filter(&mut self.torque, keep);
        filter(&mut self.radius, keep);
        filter(&mut self.mass, keep);
        filter(&mut self.inv_mass, keep);
        filter(&mut self.inertia, keep);
        filter(&mut self.inv_inertia, keep);
        filter(&mut self.material, keep);
        filter(&mut self.id, keep);
        filter(&mut self.fixed, keep);
        for (slot, &id) in self.id.iter().enumerate() {
            self.slot_of_id[id as usize] = slot as u32;
        }
    }

    /// Total kinetic energy, translational plus rotational (J).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|s| {
                0.5 * self.mass[s] * self.velocity[s].norm_squared()
                    + 0.5 * self.inertia[s] * self.angular_velocity[s].norm_squared()
            })
            .sum()
    }

    /// Translational kinetic energy ½ Σ m|v|² (J), without the spins.
    pub fn translational_kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|s| 0.5 * self.mass[s] * self.velocity[s].norm_squared())
            .sum()
    }

    /// Total linear momentum (kg·m/s).
    pub fn linear_momentum(&self) -> Vector3<f64> {
        (0..self.len()).fold(Vector3::zeros(), |p, s| p + self.mass[s] * self.velocity[s])
    }

    /// Moves the particle in slot `order[k]` to slot `k`, for every array, keeping stable ids.
    /// `order` must be a permutation of `0..len`; `scratch` buffers are reused between calls.
    pub(crate) fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        debug_assert_eq!(order.len(), self.len());
        gather(&mut self.position, order, &mut scratch.vectors);
        gather(&mut self.velocity, order, &mut scratch.vectors);
        gather(&mut self.angular_velocity, order, &mut scratch.vectors);
        gather(&mut self.force, order, &mut scratch.vectors);
        gather(&mut self.torque, order, &mut scratch.vectors);
        gather(&mut self.radius, order, &mut scratch.scalars);
        gather(&mut self.mass, order, &mut scratch.scalars);
        gather(&mut self.inv_mass, order, &mut scratch.scalars);
        gather(&mut self.inertia, order, &mut scratch.scalars);
        gather(&mut self.inv_inertia, order, &mut scratch.scalars);
        gather(&mut self.material, order, &mut scratch.indices);
        gather(&mut self.id, order, &mut scratch.indices);
        gather(&mut self.fixed, order, &mut scratch.flags);
        for (slot, &id) in self.id.iter().enumerate() {
            self.slot_of_id[id as usize] = slot as u32;
        }
    }
}

/// Reusable buffers for [`Particles::permute`].
#[derive(Debug, Clone, Default)]
pub(crate) struct PermuteScratch {
    vectors: Vec<Vector3<f64>>,
    scalars: Vec<f64>,
    indices: Vec<u32>,
    flags: Vec<bool>,
}

/// `values[k] = old_values[order[k]]`, through a reused scratch buffer.
fn gather<T: Copy>(values: &mut Vec<T>, order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&s| values[s as usize]));
    std::mem::swap(values, scratch);
}
