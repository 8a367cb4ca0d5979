//! The simulated world: particles, materials, walls, contacts and the clock, and
//! [`World::step`], the only place where neighbour search, contact laws and time integration meet.
//!
//! Build one with [`WorldBuilder`]; read the state through [`World::particles`] and
//! [`World::walls`] between steps (each wall carries the force and torque the particles exerted
//! on it during the last step). Docs: `docs/neighbour-search.md`, `docs/time-integration.md`.
//!
//! The parts, one concept each: `builder` (validation and assembly), `tables` (the material
//! and interaction-pair tables, the time-step and range checks), `stepping` (the step and the
//! neighbour update), `forces` (the particle–particle and particle–wall force passes),
//! `interaction` (one contact's law, twisting and rolling, shared by both passes) and
//! `rolling_resistance` (the per-particle rolling forms).

mod builder;
mod forces;
mod interaction;
mod rolling_resistance;
mod stepping;
mod tables;

pub use builder::WorldBuilder;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::contact::{rolling, twisting};
use crate::engine::contacts::{ActiveContact, NO_CONTACT, PairContacts, WallContacts};
use crate::engine::error::{Result, SandfishError};
use crate::engine::integrator::Integrator;
use crate::engine::material::Material;
use crate::engine::neighbour::{CellGrid, NeighbourList};
use crate::engine::particles::{ParticleId, Particles, PermuteScratch, SphereSpec};
use crate::engine::walls::{FeatureKey, SurfaceContact, Wall};

use rolling_resistance::RollingCapacity;
use tables::MaterialTables;

/// Default largest overlap allowed, as a fraction of the smaller radius, before a step fails.
/// Hertz theory assumes δ ≪ R; at 20 % of the radius the model (and usually the time step) has
/// broken down, so the run stops instead of producing numbers.
pub const DEFAULT_MAX_OVERLAP_FRACTION: f64 = 0.2;

/// Default largest relative impact speed (m/s) for the time-step stability check.
pub const DEFAULT_MAX_IMPACT_VELOCITY: f64 = 10.0;

/// Default Verlet skin as a fraction of the smallest particle radius (see
/// `docs/neighbour-search.md` for the measurement that chose it).
pub const DEFAULT_SKIN_FRACTION: f64 = 0.2;

/// Neighbour-search settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NeighbourSettings {
    /// Verlet skin (m): lists include pairs up to range + skin apart and are rebuilt when a
    /// particle has moved more than skin/2. Zero rebuilds whenever anything moved.
    pub skin_m: f64,
    /// Permute particle slots into cell order at every rebuild (cache locality; ids are kept).
    pub sort_by_cell: bool,
}

/// Buffers reused from step to step.
#[derive(Debug, Clone, Default)]
struct Scratch {
    order: Vec<u32>,
    old_ids: Vec<u32>,
    permute: PermuteScratch,
    surface: Vec<(FeatureKey, SurfaceContact)>,
    /// Per particle slot, the summed rolling capacity Σ μ_r N R of its contacts this step (N·m).
    rolling_capacity: Vec<RollingCapacity>,
    /// Per particle slot, the rolling-resistance torques applied this step (N·m): of the
    /// constraint form, of the explicit form.
    rolling_torque: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Per entry of `wall_contacts.current`, that contact's rolling capacity on the particle.
    wall_rolling_capacity: Vec<RollingCapacity>,
}

/// A DEM world of spheres and walls.
///
/// Serialisable as a whole (`record::checkpoint`): every field that the next step reads is
/// state, including the neighbour lists, their reference positions and the contact store, so a
/// restored world continues bit for bit; only `scratch` (buffers cleared before use) is skipped.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct World {
    particles: Particles,
    tables: MaterialTables,
    walls: Vec<Wall>,
    gravity: Vector3<f64>,
    dt: f64,
    time: f64,
    steps: u64,
    integrator: Integrator,
    /// The rolling form of contacts whose pair names none (`contact::rolling`).
    rolling_resistance: rolling::RollingResistance,
    /// The twisting law of contacts whose pair names none (`contact::twisting`).
    twisting_resistance: twisting::TwistingResistance,
    neighbour: NeighbourSettings,
    max_overlap_fraction: f64,
    max_radius_m: f64,
    particle_range_m: f64,
    wall_range_m: f64,
    grid: CellGrid,
    list: NeighbourList,
    pair_contacts: PairContacts,
    wall_contacts: WallContacts,
    /// Per particle slot, the walls to test each step: rows `wall_rows_start[i]..[i+1]` of
    /// `wall_rows`, ascending; static walls only where within range + skin at the last rebuild.
    wall_rows_start: Vec<u32>,
    wall_rows: Vec<u32>,
    /// Set when walls may have changed (`walls_mut`) or moved too far: forces a rebuild.
    walls_changed: bool,
    /// Per wall, an upper bound on how far any point of its surface has moved since the last
    /// rebuild (m); infinite for walls whose speed has no bound (a rotating infinite plane).
    wall_travel_m: Vec<f64>,
    /// Force and torque on each wall, accumulated during a force pass.
    wall_load: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Whether `particles.force/torque` belong to the current state (velocity Verlet reuses them).
    forces_current: bool,
    #[serde(skip)]
    scratch: Scratch,
}

impl World {
    /// The particles (slots may be permuted between steps; use `id`/`slot_of` for identity).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Mutable access to the particle state, e.g. to set velocities; forces are recomputed
    /// before the next step. Do not change radii or masses here.
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.forces_current = false;
        &mut self.particles
    }

    /// Adds a sphere during the run (e.g. insertion); its radius must not exceed the world's
    /// `max_radius`. Returns its stable id.
    pub fn add_sphere(&mut self, sphere: &SphereSpec) -> Result<ParticleId> {
        if sphere.radius_m > self.max_radius_m {
            return Err(SandfishError::invalid(
                "particles.radius_m",
                sphere.radius_m,
                format!("<= the world's max_radius {} m", self.max_radius_m),
            ));
        }
        let material = self.tables.materials.get(sphere.material).ok_or_else(|| {
            SandfishError::invalid(
                "particles.material",
                sphere.material,
                format!("a material index below {}", self.tables.materials.len()),
            )
        })?;
        let m = sphere.material;
        for other in 0..self.tables.materials.len() {
            let used = self
                .particles
                .material
                .iter()
                .any(|&pm| pm as usize == other);
            if used || other == m {
                self.tables.pair(m, other)?;
            }
        }
        for wall in &self.walls {
            self.tables.pair(m, wall.material)?;
        }
        let id = self.particles.push(sphere, material.density_kg_m3)?;
        self.forces_current = false;
        Ok(id)
    }

    /// Removes every particle for which `remove(particles, slot)` is true (e.g. an outflow
    /// boundary) and returns their stable ids in ascending order. Contacts of the remaining
    /// particles keep their histories; ids are never reused. Forces are recomputed before the
    /// next step, without the removed particles.
    pub fn remove_particles(
        &mut self,
        mut remove: impl FnMut(&Particles, usize) -> bool,
    ) -> Vec<ParticleId> {
        let keep: Vec<bool> = (0..self.particles.len())
            .map(|s| !remove(&self.particles, s))
            .collect();
        let mut removed: Vec<ParticleId> = (0..keep.len())
            .filter(|&s| !keep[s])
            .map(|s| self.particles.id[s])
            .collect();
        if removed.is_empty() {
            return removed;
        }
        removed.sort_unstable();
        self.pair_contacts
            .begin_rebuild(&self.list, &self.particles);
        let old_ids = self.particles.id.clone();
        self.particles.retain(&keep);
        self.wall_contacts
            .current
            .retain(|c| keep[c.particle as usize]);
        self.wall_contacts
            .remap_particles(&self.particles, &old_ids);
        self.finish_neighbour_rebuild();
        self.forces_current = false;
        removed
    }

    /// The walls, with the force and torque the particles exerted on each in the last step.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Mutable walls (to change a prescribed motion between steps).
    pub fn walls_mut(&mut self) -> &mut [Wall] {
        self.forces_current = false;
        self.walls_changed = true;
        &mut self.walls
    }

    /// The materials, by index.
    pub fn materials(&self) -> &[Material] {
        &self.tables.materials
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// The fixed time step (s).
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// The largest particle radius the grid and interaction ranges are sized for (m).
    pub fn max_radius(&self) -> f64 {
        self.max_radius_m
    }

    /// Gravitational acceleration (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Changes the gravitational acceleration (m/s²) from the next step on, e.g. to tilt an
    /// "incline" quasi-statically by turning gravity instead of the plane (a plane rotated about
    /// any point slides under a sphere whose rotation is locked). Non-finite components are refused.
    pub fn set_gravity(&mut self, g: Vector3<f64>) -> Result<()> {
        if !g.iter().all(|c| c.is_finite()) {
            return Err(SandfishError::invalid(
                "world.gravity",
                format!("{g:?}"),
                "finite",
            ));
        }
        self.gravity = g;
        self.forces_current = false;
        Ok(())
    }

    /// The integration scheme.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The rolling form of contacts whose pair names none of its own.
    pub fn rolling_resistance(&self) -> rolling::RollingResistance {
        self.rolling_resistance
    }

    /// The twisting law of contacts whose pair names none of its own.
    pub fn twisting_resistance(&self) -> twisting::TwistingResistance {
        self.twisting_resistance
    }

    /// Switches the twisting law of contacts whose pair names none of its own from the next
    /// step on. A change of law sets those contacts' twist angles to zero, so a law switched on
    /// starts unwound. (The twisting spring does not shorten the stable step: docs/time-step.md.)
    pub fn set_twisting_resistance(&mut self, model: twisting::TwistingResistance) {
        if model != self.twisting_resistance {
            let pair_contacts = self.pair_contacts.active.iter_mut();
            let wall_contacts = self
                .wall_contacts
                .current
                .iter_mut()
                .map(|c| &mut c.contact);
            for c in pair_contacts.chain(wall_contacts) {
                if c.params.twisting_resistance.is_none() {
                    c.history.twist_angle = 0.0;
                }
            }
        }
        self.twisting_resistance = model;
    }

    /// Switches the rolling form of contacts whose pair names none of its own from the next
    /// step on.
    ///
    /// The step is not re-checked: [`WorldBuilder::build`] checks it for the forms it builds with,
    /// and a spring form needs a step 1/1.259 of the others' bound
    /// ([`crate::engine::timestep::rolling_spring_frequency_factor`]).
    pub fn set_rolling_resistance(&mut self, model: rolling::RollingResistance) {
        self.rolling_resistance = model;
    }

    /// Neighbour-search settings in use.
    pub fn neighbour_settings(&self) -> NeighbourSettings {
        self.neighbour
    }

    /// Number of neighbour-list builds so far.
    pub fn neighbour_builds(&self) -> u64 {
        self.list.builds
    }

    /// Number of candidate pairs in the neighbour lists.
    pub fn candidate_pairs(&self) -> usize {
        self.list.len()
    }

    /// Number of particle–particle contacts in force (within interaction range).
    pub fn particle_contact_count(&self) -> usize {
        self.pair_contacts.count()
    }

    /// Number of particle–wall contacts in force.
    pub fn wall_contact_count(&self) -> usize {
        self.wall_contacts.current.len()
    }

    /// Per particle slot, the number of contacts in force on it: particle–particle contacts
    /// (counted on both partners) plus particle–wall contacts. Read-only bookkeeping for output.
    pub fn contact_counts(&self) -> Vec<u32> {
        let mut counts = vec![0u32; self.particles.len()];
        for i in 0..self.list.start.len().saturating_sub(1) {
            for k in self.list.start[i] as usize..self.list.start[i + 1] as usize {
                if self.pair_contacts.slot[k] != NO_CONTACT {
                    counts[i] += 1;
                    counts[self.list.partner[k] as usize] += 1;
                }
            }
        }
        for c in &self.wall_contacts.current {
            counts[c.particle as usize] += 1;
        }
        counts
    }

    /// Largest particle–particle interaction range (m): the JKR δ_c of the largest spheres, 0
    /// without cohesion.
    pub fn interaction_range(&self) -> f64 {
        self.particle_range_m
    }

    /// Calls `visit(id_i, id_j, contact)` for each particle–particle contact in force, in the
    /// deterministic pair order (`id_i < id_j`; the contact's normal points from j to i).
    pub fn for_each_particle_contact(
        &self,
        mut visit: impl FnMut(ParticleId, ParticleId, &ActiveContact),
    ) {
        let p = &self.particles;
        for i in 0..self.list.start.len().saturating_sub(1) {
            for k in self.list.start[i] as usize..self.list.start[i + 1] as usize {
                let c = self.pair_contacts.slot[k];
                if c != NO_CONTACT {
                    let j = self.list.partner[k] as usize;
                    visit(p.id[i], p.id[j], &self.pair_contacts.active[c as usize]);
                }
            }
        }
    }
}
