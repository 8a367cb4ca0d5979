//! The simulated world: particles, materials, walls, contacts and the clock, and
//! [`World::step`], the only place where neighbour search, contact laws and time integration meet.
//!
//! Build one with [`WorldBuilder`]; read the state through [`World::particles`] and
//! [`World::walls`] between steps (each wall carries the force and torque the particles exerted
//! on it during the last step). Docs: `docs/neighbour-search.md`, `docs/time-integration.md`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::engine::contact::InteractionPair;
use crate::engine::contact::{
    self, ContactGeometry, ContactHistory, ContactParams, rolling, twisting,
};
use crate::engine::contacts::{ActiveContact, NO_CONTACT, PairContacts, WallContact, WallContacts};
use crate::engine::error::{Result, SandfishError};
use crate::engine::integrator::{self, Integrator};
use crate::engine::material::Material;
use crate::engine::neighbour::{CellGrid, NeighbourList};
use crate::engine::particles::{ParticleId, Particles, PermuteScratch, SphereSpec};
use crate::engine::timestep;
use crate::engine::walls::{FeatureKey, SurfaceContact, Wall};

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

/// Assembles a [`World`] in code.
#[derive(Debug, Clone)]
pub struct WorldBuilder {
    materials: Vec<Material>,
    pairs: Vec<(usize, usize, InteractionPair)>,
    spheres: Vec<SphereSpec>,
    walls: Vec<Wall>,
    domain: Option<(Vector3<f64>, Vector3<f64>)>,
    gravity: Vector3<f64>,
    time_step: Option<f64>,
    integrator: Integrator,
    rolling_resistance: rolling::RollingResistance,
    twisting_resistance: twisting::TwistingResistance,
    jkr_friction_load: contact::JkrFrictionLoad,
    skin_m: Option<f64>,
    sort_by_cell: bool,
    max_overlap_fraction: f64,
    max_radius_m: Option<f64>,
    max_impact_velocity: f64,
}

impl Default for WorldBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl WorldBuilder {
    /// An empty world: no gravity, velocity Verlet, default skin, slots sorted by cell.
    pub fn new() -> Self {
        WorldBuilder {
            materials: Vec::new(),
            pairs: Vec::new(),
            spheres: Vec::new(),
            walls: Vec::new(),
            domain: None,
            gravity: Vector3::zeros(),
            time_step: None,
            integrator: Integrator::VelocityVerlet,
            rolling_resistance: rolling::RollingResistance::Constraint,
            twisting_resistance: twisting::TwistingResistance::None,
            jkr_friction_load: contact::JkrFrictionLoad::Thornton,
            skin_m: None,
            sort_by_cell: true,
            max_overlap_fraction: DEFAULT_MAX_OVERLAP_FRACTION,
            max_radius_m: None,
            max_impact_velocity: DEFAULT_MAX_IMPACT_VELOCITY,
        }
    }

    /// Adds a material and returns its index.
    pub fn add_material(&mut self, material: Material) -> usize {
        self.materials.push(material);
        self.materials.len() - 1
    }

    /// Sets the interaction properties between materials `a` and `b` (symmetric).
    pub fn set_interaction(&mut self, a: usize, b: usize, pair: InteractionPair) -> &mut Self {
        self.pairs.push((a, b, pair));
        self
    }

    /// Adds a sphere; its stable id is the number of spheres added before it.
    pub fn add_sphere(&mut self, sphere: SphereSpec) -> ParticleId {
        self.spheres.push(sphere);
        (self.spheres.len() - 1) as ParticleId
    }

    /// Adds a wall and returns its index.
    pub fn add_wall(&mut self, wall: Wall) -> usize {
        self.walls.push(wall);
        self.walls.len() - 1
    }

    /// The box the cell grid covers (particles outside still interact correctly, more slowly).
    /// Without it, the particles' bounding box padded by one cell is used.
    pub fn domain(&mut self, min: Vector3<f64>, max: Vector3<f64>) -> &mut Self {
        self.domain = Some((min, max));
        self
    }

    /// Gravitational acceleration (m/s²).
    pub fn gravity(&mut self, g: Vector3<f64>) -> &mut Self {
        self.gravity = g;
        self
    }

    /// The fixed time step (s), required.
    pub fn time_step(&mut self, dt: f64) -> &mut Self {
        self.time_step = Some(dt);
        self
    }

    /// The rolling-resistance form of every pair that names none of its own
    /// ([`InteractionPair::rolling_resistance`]; default: the constraint form).
    pub fn rolling_resistance(&mut self, model: rolling::RollingResistance) -> &mut Self {
        self.rolling_resistance = model;
        self
    }

    /// The twisting law of every pair that names none of its own
    /// ([`InteractionPair::twisting_resistance`]; default: none, as EDEM).
    pub fn twisting_resistance(&mut self, model: twisting::TwistingResistance) -> &mut Self {
        self.twisting_resistance = model;
        self
    }

    /// The load friction and rolling resistance act with under JKR, for every pair that names
    /// none of its own ([`InteractionPair::jkr_friction_load`]; default: F_JKR + 2F_c,
    /// [`contact::JkrFrictionLoad`]).
    pub fn jkr_friction_load(&mut self, rule: contact::JkrFrictionLoad) -> &mut Self {
        self.jkr_friction_load = rule;
        self
    }

    /// The integration scheme.
    pub fn integrator(&mut self, integrator: Integrator) -> &mut Self {
        self.integrator = integrator;
        self
    }

    /// Verlet skin (m); default [`DEFAULT_SKIN_FRACTION`] × smallest radius.
    pub fn skin(&mut self, skin_m: f64) -> &mut Self {
        self.skin_m = Some(skin_m);
        self
    }

    /// Whether particle slots are sorted by cell at each rebuild (default true).
    pub fn sort_by_cell(&mut self, on: bool) -> &mut Self {
        self.sort_by_cell = on;
        self
    }

    /// Largest overlap allowed as a fraction of the smaller radius (default 0.2).
    pub fn max_overlap_fraction(&mut self, fraction: f64) -> &mut Self {
        self.max_overlap_fraction = fraction;
        self
    }

    /// Largest radius of spheres that [`World::add_sphere`] may insert later (m); the grid and
    /// interaction ranges are sized for it. Default: the largest sphere given to the builder.
    pub fn max_radius(&mut self, radius_m: f64) -> &mut Self {
        self.max_radius_m = Some(radius_m);
        self
    }

    /// Largest relative impact speed (m/s) the time step must resolve (default
    /// [`DEFAULT_MAX_IMPACT_VELOCITY`]): the stability bound is taken at the overlap of an
    /// impact at this speed.
    pub fn max_impact_velocity(&mut self, v_m_s: f64) -> &mut Self {
        self.max_impact_velocity = v_m_s;
        self
    }

    /// Validates everything and builds the world.
    pub fn build(&self) -> Result<World> {
        let n_mat = self.materials.len();
        if n_mat == 0 {
            return Err(SandfishError::invalid(
                "world.materials",
                0,
                "at least one material",
            ));
        }
        let mut pair_table: Vec<Option<InteractionPair>> = vec![None; n_mat * n_mat];
        for &(a, b, pair) in &self.pairs {
            for m in [a, b] {
                if m >= n_mat {
                    return Err(SandfishError::invalid(
                        "world.interactions.material",
                        m,
                        format!("a material index below {n_mat}"),
                    ));
                }
            }
            pair_table[a * n_mat + b] = Some(pair);
            pair_table[b * n_mat + a] = Some(pair);
        }
        let dt = self
            .time_step
            .ok_or_else(|| SandfishError::invalid("world.time_step", "none", "a time step (s)"))?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SandfishError::invalid(
                "world.time_step",
                dt,
                "finite and > 0",
            ));
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(SandfishError::invalid(
                "world.gravity",
                format!("{:?}", self.gravity),
                "finite",
            ));
        }
        let f = self.max_overlap_fraction;
        if !(f > 0.0 && f <= 1.0) {
            return Err(SandfishError::invalid(
                "world.max_overlap_fraction",
                f,
                "in (0, 1]",
            ));
        }

        let mut particles = Particles::new();
        for (k, s) in self.spheres.iter().enumerate() {
            let material = self.materials.get(s.material).ok_or_else(|| {
                SandfishError::invalid(
                    format!("particles[{k}].material"),
                    s.material,
                    format!("a material index below {n_mat}"),
                )
            })?;
            particles.push(s, material.density_kg_m3)?;
        }
        for (w, wall) in self.walls.iter().enumerate() {
            if wall.material >= n_mat {
                return Err(SandfishError::invalid(
                    format!("walls[{w}].material"),
                    wall.material,
                    format!("a material index below {n_mat}"),
                ));
            }
        }
        let r_max = self
            .max_radius_m
            .unwrap_or_else(|| particles.radius.iter().cloned().fold(0.0, f64::max));
        let r_min = particles.radius.iter().cloned().fold(r_max, f64::min);
        if !(r_max.is_finite() && r_max > 0.0) {
            return Err(SandfishError::invalid(
                "world.max_radius",
                r_max,
                "finite and > 0 (add a sphere or set max_radius)",
            ));
        }
        let skin_m = self.skin_m.unwrap_or(DEFAULT_SKIN_FRACTION * r_min);
        if !(skin_m.is_finite() && skin_m >= 0.0) {
            return Err(SandfishError::invalid(
                "world.skin_m",
                skin_m,
                "finite and >= 0",
            ));
        }

        let tables = MaterialTables {
            materials: self.materials.clone(),
            pairs: pair_table,
            jkr_friction_load: self.jkr_friction_load,
        };
        // Every material pair that can meet must have interaction properties.
        let used: Vec<bool> = (0..n_mat)
            .map(|m| particles.material.iter().any(|&pm| pm as usize == m))
            .collect();
        for a in (0..n_mat).filter(|&a| used[a]) {
            for b in (0..n_mat).filter(|&b| used[b]) {
                tables.pair(a, b)?;
            }
            for wall in &self.walls {
                tables.pair(a, wall.material)?;
            }
        }
        let (particle_range, wall_range) = tables.largest_ranges(r_max, &used, &self.walls)?;
        let v = self.max_impact_velocity;
        if !(v.is_finite() && v > 0.0) {
            return Err(SandfishError::invalid(
                "world.max_impact_velocity",
                v,
                "finite and > 0",
            ));
        }
        tables.check_time_step(dt, v, self.rolling_resistance, &particles, &self.walls)?;

        let cutoff = particle_range + skin_m;
        let (lo, hi) = match self.domain {
            Some(d) => d,
            None => bounding_box(&particles.position, 2.0 * r_max + cutoff),
        };
        let grid = CellGrid::new(lo, hi, 2.0 * r_max + cutoff)?;

        Ok(World {
            particles,
            tables,
            walls: self.walls.clone(),
            gravity: self.gravity,
            dt,
            time: 0.0,
            steps: 0,
            integrator: self.integrator,
            rolling_resistance: self.rolling_resistance,
            twisting_resistance: self.twisting_resistance,
            neighbour: NeighbourSettings {
                skin_m,
                sort_by_cell: self.sort_by_cell,
            },
            max_overlap_fraction: f,
            max_radius_m: r_max,
            particle_range_m: particle_range,
            wall_range_m: wall_range,
            grid,
            list: NeighbourList::new(),
            pair_contacts: PairContacts::new(),
            wall_contacts: WallContacts::default(),
            wall_rows_start: Vec::new(),
            wall_rows: Vec::new(),
            walls_changed: true,
            wall_travel_m: vec![0.0; self.walls.len()],
            wall_load: vec![(Vector3::zeros(), Vector3::zeros()); self.walls.len()],
            forces_current: false,
            scratch: Scratch::default(),
        })
    }
}

/// Axis-aligned bounding box of `points` padded by `pad` on every side.
fn bounding_box(points: &[Vector3<f64>], pad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for x in points {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    if points.is_empty() {
        lo = Vector3::zeros();
        hi = Vector3::zeros();
    }
    (lo - Vector3::repeat(pad), hi + Vector3::repeat(pad))
}

/// Materials and the symmetric per-material-pair interaction table.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct MaterialTables {
    materials: Vec<Material>,
    pairs: Vec<Option<InteractionPair>>,
    /// The JKR friction load of every contact ([`contact::JkrFrictionLoad`]).
    jkr_friction_load: contact::JkrFrictionLoad,
}

impl MaterialTables {
    fn pair(&self, a: usize, b: usize) -> Result<&InteractionPair> {
        self.pairs[a * self.materials.len() + b]
            .as_ref()
            .ok_or_else(|| {
                SandfishError::invalid(
                    format!("world.interactions[{a}][{b}]"),
                    "missing",
                    "interaction properties for every pair of materials that can meet",
                )
            })
    }

    /// Parameters of a new particle–particle contact.
    fn particle_params(&self, p: &Particles, i: usize, j: usize) -> ContactParams {
        let (mi, mj) = (p.material[i] as usize, p.material[j] as usize);
        // Validated in `WorldBuilder::build` for every material pair in use.
        let pair = self.pairs[mi * self.materials.len() + mj]
            .as_ref()
            .expect("interaction table checked at build");
        ContactParams::between_particles(
            &self.materials[mi],
            &self.materials[mj],
            pair,
            p.radius[i],
            p.mass[i],
            p.radius[j],
            p.mass[j],
        )
        .with_jkr_friction_load(pair.jkr_friction_load.unwrap_or(self.jkr_friction_load))
    }

    /// Parameters of a new particle–wall contact.
    fn wall_params(&self, p: &Particles, i: usize, wall_material: usize) -> ContactParams {
        let mi = p.material[i] as usize;
        let pair = self.pairs[mi * self.materials.len() + wall_material]
            .as_ref()
            .expect("interaction table checked at build");
        ContactParams::particle_wall(
            &self.materials[mi],
            &self.materials[wall_material],
            pair,
            p.radius[i],
            p.mass[i],
        )
        .with_jkr_friction_load(pair.jkr_friction_load.unwrap_or(self.jkr_friction_load))
    }

    /// Refuses a step above the stability bound of the stiffest contact that can occur: for
    /// every material pair in use, between the smallest spheres of each material and between
    /// those and every wall (the bound scales with the radius, so the smallest is stiffest),
    /// shortened for the pairs whose rolling form (their own, or `default_form`) is a spring
    /// ([`timestep::stable_time_step_for`]).
    fn check_time_step(
        &self,
        dt: f64,
        max_impact_velocity: f64,
        default_form: rolling::RollingResistance,
        particles: &Particles,
        walls: &[Wall],
    ) -> Result<()> {
        let n = self.materials.len();
        let mut smallest: Vec<Option<(f64, f64)>> = vec![None; n];
        for s in 0..particles.len() {
            let m = particles.material[s] as usize;
            let r = particles.radius[s];
            if smallest[m].is_none_or(|(r0, _)| r < r0) {
                smallest[m] = Some((r, particles.mass[s]));
            }
        }
        for (a, &sa) in smallest.iter().enumerate() {
            let Some((ra, ma)) = sa else {
                continue;
            };
            for (b, &sb) in smallest.iter().enumerate() {
                let Some((rb, mb)) = sb else {
                    continue;
                };
                let pair = self.pair(a, b)?;
                let params = ContactParams::between_particles(
                    &self.materials[a],
                    &self.materials[b],
                    pair,
                    ra,
                    ma,
                    rb,
                    mb,
                );
                let spring = pair.rolling_form(default_form).is_spring();
                timestep::check_time_step_for(dt, &params, max_impact_velocity, spring)?;
            }
            for w in walls {
                let pair = self.pair(a, w.material)?;
                let params = ContactParams::particle_wall(
                    &self.materials[a],
                    &self.materials[w.material],
                    pair,
                    ra,
                    ma,
                );
                let spring = pair.rolling_form(default_form).is_spring();
                timestep::check_time_step_for(dt, &params, max_impact_velocity, spring)?;
            }
        }
        Ok(())
    }

    /// Largest interaction ranges (particle–particle, particle–wall) for spheres up to `r_max`.
    /// JKR's δ_c grows with R* (as R*^{1/3}), so the largest radius bounds it.
    fn largest_ranges(&self, r_max: f64, used: &[bool], walls: &[Wall]) -> Result<(f64, f64)> {
        let mass = 1.0; // δ_c does not depend on mass; any positive value.
        let mut particle: f64 = 0.0;
        let mut wall: f64 = 0.0;
        let n = self.materials.len();
        for a in (0..n).filter(|&a| used[a]) {
            for b in (0..n).filter(|&b| used[b]) {
                let params = ContactParams::between_particles(
                    &self.materials[a],
                    &self.materials[b],
                    self.pair(a, b)?,
                    r_max,
                    mass,
                    r_max,
                    mass,
                );
                particle = particle.max(contact::contact_range(&params));
            }
            for w in walls {
                let params = ContactParams::particle_wall(
                    &self.materials[a],
                    &self.materials[w.material],
                    self.pair(a, w.material)?,
                    r_max,
                    mass,
                );
                wall = wall.max(contact::contact_range(&params));
            }
        }
        Ok((particle, wall))
    }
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

/// Rolling capacity Σ μ_r N R (N·m) of contacts whose form the World applies per particle,
/// split by that form: `constraint` for [`rolling::RollingResistance::Constraint`], `explicit`
/// for [`rolling::RollingResistance::ExplicitTorque`]. The per-contact forms add to neither.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct RollingCapacity {
    constraint: f64,
    explicit: f64,
}

impl RollingCapacity {
    /// One contact's capacity `capacity` (N·m) under `form`.
    #[inline]
    fn of(form: rolling::RollingResistance, capacity: f64) -> Self {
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
    fn add(&mut self, other: &RollingCapacity) {
        self.constraint += other.constraint;
        self.explicit += other.explicit;
    }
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
    /// Advances the world by one time step.
    ///
    /// Velocity Verlet: half kick, drift, move walls, neighbours, forces, half kick.
    /// Symplectic Euler: neighbours, forces, kick, drift, move walls.
    pub fn step(&mut self) -> Result<()> {
        match self.integrator {
            Integrator::VelocityVerlet => {
                if !self.forces_current {
                    self.update_neighbours();
                    // These torques only enter the opening half kick.
                    self.compute_forces(0.5 * self.dt)?;
                }
                integrator::kick(&mut self.particles, 0.5, self.dt);
                self.drift()?;
                self.move_walls();
                self.update_neighbours();
                // Closing half kick now, opening half kick of the next step: a full Δt.
                self.compute_forces(self.dt)?;
                integrator::kick(&mut self.particles, 0.5, self.dt);
                self.forces_current = true;
            }
            Integrator::SymplecticEuler => {
                self.update_neighbours();
                self.compute_forces(self.dt)?;
                integrator::kick(&mut self.particles, 1.0, self.dt);
                self.drift()?;
                self.move_walls();
            }
        }
        self.time += self.dt;
        self.steps += 1;
        Ok(())
    }

    /// Runs `n` steps, stopping at the first error.
    pub fn run(&mut self, n: u64) -> Result<()> {
        (0..n).try_for_each(|_| self.step())
    }

    /// Moves every particle by dt v; a non-finite result stops the run naming the particle.
    fn drift(&mut self) -> Result<()> {
        if integrator::drift(&mut self.particles, self.dt) {
            return Ok(());
        }
        let p = &self.particles;
        let bad = (0..p.len())
            .find(|&s| !(p.position[s].iter().chain(p.velocity[s].iter())).all(|c| c.is_finite()))
            .unwrap_or(0);
        Err(SandfishError::Simulation {
            message: format!(
                "particle {} has a non-finite position or velocity at step {} (t = {} s): \
                 position {:?}, velocity {:?}",
                p.id[bad],
                self.steps + 1,
                self.time + self.dt,
                p.position[bad],
                p.velocity[bad]
            ),
        })
    }

    /// Moves walls along their prescribed motion, and requests a rebuild once any wall may have
    /// moved more than skin/2 since the last one (so, with particles also moving at most skin/2,
    /// a wall feature left out of a particle's wall row stays beyond the interaction range).
    fn move_walls(&mut self) {
        let half_skin = 0.5 * self.neighbour.skin_m;
        for (wall, travel) in self.walls.iter_mut().zip(&mut self.wall_travel_m) {
            if wall.motion.is_moving() || wall.shape.moves_by_itself() {
                *travel += wall.shape.max_surface_speed(&wall.motion) * self.dt;
                wall.shape.advance(&wall.motion, self.dt);
                wall.motion.pivot += wall.motion.velocity * self.dt;
                if *travel > half_skin {
                    self.walls_changed = true;
                }
            }
        }
    }

    /// Rebuilds the grid and candidate lists if any particle moved more than skin/2, carrying
    /// every contact over (and sorting slots by cell, if enabled).
    fn update_neighbours(&mut self) {
        if !self.walls_changed
            && !self
                .list
                .needs_rebuild(&self.particles.position, self.neighbour.skin_m)
        {
            return;
        }
        self.pair_contacts
            .begin_rebuild(&self.list, &self.particles);
        self.finish_neighbour_rebuild();
    }

    /// Second half of a rebuild, after the contact store recorded its contacts by stable id:
    /// bin, sort slots, rebuild the candidate lists and wall rows, re-attach the contacts.
    fn finish_neighbour_rebuild(&mut self) {
        self.grid.bin(&self.particles.position);
        if self.neighbour.sort_by_cell {
            self.sort_particles_by_cell();
        }
        let max_gap = self.particle_range_m + self.neighbour.skin_m;
        self.list.build(&self.grid, &self.particles, max_gap);
        self.pair_contacts
            .finish_rebuild(&self.list, &self.particles);
        self.build_wall_rows();
        self.walls_changed = false;
    }

    /// Lists, per particle, the walls it may touch before the next rebuild: each wall with a
    /// feature within range + skin (particles and walls each move at most skin/2 between
    /// rebuilds, `move_walls`, so a wall left out stays beyond its range), and every wall whose
    /// speed has no bound.
    fn build_wall_rows(&mut self) {
        let reach = self.wall_range_m + self.neighbour.skin_m;
        let p = &self.particles;
        self.wall_rows_start.clear();
        self.wall_rows.clear();
        self.wall_rows_start.push(0);
        for (travel, wall) in self.wall_travel_m.iter_mut().zip(&self.walls) {
            let unbounded = (wall.motion.is_moving() || wall.shape.moves_by_itself())
                && wall.shape.max_surface_speed(&wall.motion).is_infinite();
            *travel = if unbounded { f64::INFINITY } else { 0.0 };
        }
        for i in 0..p.len() {
            for (w, wall) in self.walls.iter_mut().enumerate() {
                let mut near = self.wall_travel_m[w].is_infinite();
                if !near {
                    wall.shape
                        .sphere_contacts(&p.position[i], p.radius[i], reach, &mut |_, _| {
                            near = true
                        });
                }
                if near {
                    self.wall_rows.push(w as u32);
                }
            }
            self.wall_rows_start.push(self.wall_rows.len() as u32);
        }
    }

    /// Permutes particle slots into the grid's Morton cell order and re-bins the grid for the
    /// new slots.
    fn sort_particles_by_cell(&mut self) {
        let s = &mut self.scratch;
        self.grid.locality_order(&mut s.order);
        s.old_ids.clear();
        s.old_ids.extend_from_slice(&self.particles.id);
        self.particles.permute(&s.order, &mut s.permute);
        self.wall_contacts
            .remap_particles(&self.particles, &s.old_ids);
        self.grid.bin(&self.particles.position);
    }

    /// Gravity plus all contact forces on particles and walls, then rolling resistance; the
    /// torques will change the spins they were computed from over `spin_horizon` (s).
    fn compute_forces(&mut self, spin_horizon: f64) -> Result<()> {
        self.apply_gravity();
        self.particle_contact_forces()?;
        self.wall_contact_forces()?;
        self.apply_rolling_resistance(spin_horizon);
        Ok(())
    }

    /// The sub-models of contacts whose pair names none of its own.
    fn sub_model_defaults(&self) -> SubModelDefaults {
        SubModelDefaults {
            rolling: self.rolling_resistance,
            twisting: self.twisting_resistance,
        }
    }

    /// Resets forces to m g, torques and rolling capacities to zero.
    fn apply_gravity(&mut self) {
        let p = &mut self.particles;
        for ((f, t), &m) in p.force.iter_mut().zip(p.torque.iter_mut()).zip(&p.mass) {
            *f = self.gravity * m;
            *t = Vector3::zeros();
        }
        self.scratch.rolling_capacity.clear();
        self.scratch
            .rolling_capacity
            .resize(p.len(), RollingCapacity::default());
    }

    /// Rolling resistance as a per-particle constraint (`contact::rolling`, derivation in
    /// `docs/contact-models.md` §Rolling): with every other torque T of the step known, each
    /// particle with rolling capacity C gets τ = −min(C, I|ω*|/h) ω̂*, ω* = ω + h T/I. The
    /// reaction of each wall contact's share C_k/C of τ is added to that wall's torque, and the
    /// walls' loads are published. `ExplicitTorque` applies −C ω̂ instead. The per-contact forms
    /// (`RelativeSpin`, `Rvd` and the springs) were applied in `particle_contact_forces` and
    /// `wall_contact_forces`, which leave C at zero.
    fn apply_rolling_resistance(&mut self, spin_horizon: f64) {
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

    /// Evaluates every particle pair in the candidate lists, opening contacts that came within
    /// range and closing those that left it.
    fn particle_contact_forces(&mut self) -> Result<()> {
        let dt = self.dt;
        let max_range = self.particle_range_m;
        let overlap_limit = self.max_overlap_fraction;
        let tables = &self.tables;
        let list = &self.list;
        let defaults = self.sub_model_defaults();
        let store = &mut self.pair_contacts;
        let capacity = &mut self.scratch.rolling_capacity;
        let p = &mut self.particles;
        for i in 0..p.len() {
            let (xi, vi, wi, ri) = (
                p.position[i],
                p.velocity[i],
                p.angular_velocity[i],
                p.radius[i],
            );
            let mut force_i = Vector3::zeros();
            let mut torque_i = Vector3::zeros();
            let mut rolling_i = RollingCapacity::default();
            for k in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.partner[k] as usize;
                let d = xi - p.position[j];
                let c = store.slot[k];
                let range = if c == NO_CONTACT {
                    max_range
                } else {
                    store.active[c as usize].range_m
                };
                let reach = ri + p.radius[j] + range;
                let dist2 = d.norm_squared();
                if dist2 > reach * reach {
                    if c != NO_CONTACT {
                        store.close(k);
                    }
                    continue;
                }
                let dist = dist2.sqrt();
                let overlap = ri + p.radius[j] - dist;
                if overlap > overlap_limit * ri.min(p.radius[j]) {
                    let xj = p.position[j];
                    return Err(overlap_error(
                        overlap,
                        ri.min(p.radius[j]),
                        overlap_limit,
                        (p.id[i], &xi, ri),
                        &format!(
                            "particle {} (centre ({:e}, {:e}, {:e}) m, radius {:e} m)",
                            p.id[j], xj.x, xj.y, xj.z, p.radius[j]
                        ),
                        self.steps,
                    ));
                }
                if c == NO_CONTACT {
                    let params = tables.particle_params(p, i, j);
                    let range_m = contact::contact_range(&params);
                    if overlap < -range_m {
                        continue;
                    }
                    let history = ContactHistory::default();
                    store.open(
                        k,
                        ActiveContact {
                            params,
                            history,
                            range_m,
                        },
                    );
                }
                let n = d / dist;
                let branch_i = n * -(ri - 0.5 * overlap);
                let branch_j = n * (p.radius[j] - 0.5 * overlap);
                let (vj, wj) = (p.velocity[j], p.angular_velocity[j]);
                let geom = ContactGeometry {
                    normal: n,
                    overlap,
                    relative_velocity: vi + wi.cross(&branch_i) - vj - wj.cross(&branch_j),
                    branch_i,
                    branch_j,
                };
                let contact = &mut store.active[store.slot[k] as usize];
                let bodies = Bodies {
                    spin_i: wi,
                    spin_j: wj,
                    radius_i: ri,
                    radius_j: p.radius[j],
                };
                let x = interact(&geom, contact, &bodies, &defaults, dt);
                force_i += x.law.force_on_i;
                torque_i += x.law.torque_on_i;
                p.force[j] -= x.law.force_on_i;
                p.torque[j] += x.law.torque_on_j;
                x.add_resistance_torques(&mut torque_i, &mut p.torque[j]);
                rolling_i.add(&x.capacity_i);
                capacity[j].add(&x.capacity_j);
            }
            p.force[i] += force_i;
            p.torque[i] += torque_i;
            capacity[i].add(&rolling_i);
        }
        Ok(())
    }

    /// Evaluates every particle–wall contact, merging this step's contacts with the last
    /// step's by (particle, wall, feature) so that histories carry over.
    fn wall_contact_forces(&mut self) -> Result<()> {
        for load in &mut self.wall_load {
            *load = (Vector3::zeros(), Vector3::zeros());
        }
        self.scratch.wall_rolling_capacity.clear();
        if self.walls.is_empty() {
            return Ok(());
        }
        let dt = self.dt;
        let max_range = self.wall_range_m;
        let overlap_limit = self.max_overlap_fraction;
        let defaults = self.sub_model_defaults();
        for wall in &mut self.walls {
            wall.shape.begin_force_pass();
        }
        self.wall_contacts.begin_step();
        let WallContacts { current, previous } = &mut self.wall_contacts;
        let Scratch {
            surface,
            wall_rolling_capacity,
            ..
        } = &mut self.scratch;
        let p = &mut self.particles;
        let mut cursor = 0;
        for i in 0..p.len() {
            let (xi, ri) = (p.position[i], p.radius[i]);
            let row = self.wall_rows_start[i] as usize..self.wall_rows_start[i + 1] as usize;
            for &w in &self.wall_rows[row] {
                let (w, wall) = (w as usize, &mut self.walls[w as usize]);
                surface.clear();
                wall.shape
                    .sphere_contacts(&xi, ri, max_range, &mut |f, s| surface.push((f, s)));
                surface.sort_unstable_by_key(|&(f, _)| f);
                for &(feature, s) in surface.iter() {
                    let key = (i as u32, w as u32, feature);
                    while cursor < previous.len() && previous[cursor].key() < key {
                        cursor += 1;
                    }
                    let inherited = if cursor < previous.len() && previous[cursor].key() == key {
                        Some(previous[cursor].contact)
                    } else {
                        inherited_wall_contact(
                            previous,
                            i as u32,
                            w as u32,
                            feature,
                            surface,
                            &wall.shape,
                        )
                    };
                    let mut contact = if let Some(c) = inherited {
                        c
                    } else {
                        let params = self.tables.wall_params(p, i, wall.material);
                        let range_m = contact::contact_range(&params);
                        let history = ContactHistory::default();
                        ActiveContact {
                            params,
                            history,
                            range_m,
                        }
                    };
                    if s.overlap < -contact.range_m {
                        continue;
                    }
                    if s.overlap > overlap_limit * ri {
                        return Err(overlap_error(
                            s.overlap,
                            ri,
                            overlap_limit,
                            (p.id[i], &xi, ri),
                            &format!("wall {w}"),
                            self.steps,
                        ));
                    }
                    let n = s.normal;
                    let branch_i = n * -(ri - 0.5 * s.overlap);
                    let point = xi + branch_i;
                    let wi = p.angular_velocity[i];
                    let geom = ContactGeometry {
                        normal: n,
                        overlap: s.overlap,
                        relative_velocity: p.velocity[i] + wi.cross(&branch_i)
                            - wall.motion.velocity_at(&point)
                            - s.surface_velocity,
                        branch_i,
                        branch_j: Vector3::zeros(),
                    };
                    let bodies = Bodies {
                        spin_i: wi,
                        spin_j: wall.motion.angular_velocity,
                        radius_i: ri,
                        radius_j: f64::INFINITY,
                    };
                    let x = interact(&geom, &mut contact, &bodies, &defaults, dt);
                    p.force[i] += x.law.force_on_i;
                    p.torque[i] += x.law.torque_on_i;
                    wall.shape.record_force(feature, &-x.law.force_on_i);
                    let load = &mut self.wall_load[w];
                    load.0 -= x.law.force_on_i;
                    load.1 -= (point - wall.motion.pivot).cross(&x.law.force_on_i);
                    x.add_resistance_torques(&mut p.torque[i], &mut load.1);
                    wall_rolling_capacity.push(x.capacity_i);
                    current.push(WallContact {
                        particle: i as u32,
                        wall: w as u32,
                        feature,
                        contact,
                    });
                }
            }
        }
        Ok(())
    }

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

/// The sub-models of contacts whose pair names none of its own.
#[derive(Debug, Clone, Copy)]
struct SubModelDefaults {
    rolling: rolling::RollingResistance,
    twisting: twisting::TwistingResistance,
}

/// The two bodies of a contact as the resistance torques see them.
#[derive(Debug, Clone, Copy)]
struct Bodies {
    /// Spin ω_i of particle *i* (rad/s).
    spin_i: Vector3<f64>,
    /// Spin of body *j* (rad/s): particle *j*'s, or the wall's angular velocity.
    spin_j: Vector3<f64>,
    /// Radius of particle *i* (m).
    radius_i: f64,
    /// Radius of body *j* (m); `f64::INFINITY` for a wall.
    radius_j: f64,
}

/// What one contact does to its two bodies in one step: the contact law's force and moments,
/// and the torques and capacities of the pair's twisting law and rolling form.
struct Interaction {
    /// The contact law's answer.
    law: contact::ContactForce,
    /// Twisting torque on *i* (N·m); *j* receives the opposite.
    twisting_on_i: Option<Vector3<f64>>,
    /// Per-contact rolling torques (on *i*, on *j*) (N·m); at a wall, *j*'s is the reaction.
    rolling: Option<(Vector3<f64>, Vector3<f64>)>,
    /// Rolling capacity on *i* of a per-particle form ([`RollingCapacity`]).
    capacity_i: RollingCapacity,
    /// Rolling capacity on *j* of a per-particle form; zero for a wall.
    capacity_j: RollingCapacity,
}

impl Interaction {
    /// Adds the twisting and then the per-contact rolling torques to the torque accumulators
    /// of *i* and *j*, after the caller added the contact law's moments.
    #[inline]
    fn add_resistance_torques(&self, torque_i: &mut Vector3<f64>, torque_j: &mut Vector3<f64>) {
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
fn interact(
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
        let rolling = rolling::RollingContact {
            friction_load: form.friction_load(
                law.rolling_load,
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

/// History for a new wall contact of particle slot `i` on `feature` of wall `w` that had no
/// contact on that feature last step: the contact of the same particle and wall on another
/// feature that ended this step (not in this step's `surface`) and whose history the shape lets
/// pass to `feature` (a sphere rolling from one mesh triangle or patch to its neighbour).
fn inherited_wall_contact(
    previous: &[WallContact],
    i: u32,
    w: u32,
    feature: FeatureKey,
    surface: &[(FeatureKey, SurfaceContact)],
    shape: &crate::engine::walls::WallShape,
) -> Option<ActiveContact> {
    let start = previous.partition_point(|c| (c.particle, c.wall) < (i, w));
    previous[start..]
        .iter()
        .take_while(|c| (c.particle, c.wall) == (i, w))
        .find(|c| {
            surface.iter().all(|&(f, _)| f != c.feature)
                && shape.history_may_pass(c.feature, feature)
        })
        .map(|c| c.contact)
}

/// The overlap guard's error: the overlap, its fraction of the radius it is limited by, the
/// step, and where: each particle's id, centre and radius (and the wall's index), so that a
/// reader can find the pinch in the run's VTK output.
fn overlap_error(
    overlap: f64,
    limit_radius: f64,
    limit_fraction: f64,
    particle: (u32, &Vector3<f64>, f64),
    other: &str,
    steps: u64,
) -> SandfishError {
    let (id, x, r) = particle;
    SandfishError::Simulation {
        message: format!(
            "overlap {overlap:e} m ({:.3} of the radius {limit_radius:e} m; limit {limit_fraction}) \
             between particle {id} (centre ({:e}, {:e}, {:e}) m, radius {r:e} m) and {other} at \
             step {}: the contact is outside the model's range (time step too large, velocities \
             too high, or a grain pinched by a prescribed motion)",
            overlap / limit_radius,
            x.x,
            x.y,
            x.z,
            steps + 1
        ),
    }
}
