//! [`WorldBuilder`]: a [`World`] assembled in code, every value validated before the first step.

use nalgebra::Vector3;

use crate::engine::contact::InteractionPair;
use crate::engine::contact::{self, rolling, twisting};
use crate::engine::contacts::{PairContacts, WallContacts};
use crate::engine::error::{Result, SandfishError};
use crate::engine::integrator::Integrator;
use crate::engine::material::Material;
use crate::engine::neighbour::{CellGrid, NeighbourList};
use crate::engine::particles::{ParticleId, Particles, SphereSpec};
use crate::engine::walls::Wall;

use super::tables::MaterialTables;
use super::{
    DEFAULT_MAX_IMPACT_VELOCITY, DEFAULT_MAX_OVERLAP_FRACTION, DEFAULT_SKIN_FRACTION,
    NeighbourSettings, Scratch, World,
};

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
        let pair_table = self.pair_table()?;
        let (dt, f) = self.checked_scalars()?;
        let particles = self.checked_bodies()?;
        let (r_max, skin_m) = self.checked_sizes(&particles)?;
        let tables = MaterialTables {
            materials: self.materials.clone(),
            pairs: pair_table,
            jkr_friction_load: self.jkr_friction_load,
        };
        let used = tables.check_pairs_in_use(&particles, &self.walls)?;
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

    /// The symmetric n × n table of interaction pairs (n materials, at least one), `None` where
    /// no pair was set.
    fn pair_table(&self) -> Result<Vec<Option<InteractionPair>>> {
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
        Ok(pair_table)
    }

    /// The time step and the overlap fraction, validated, with the gravity.
    fn checked_scalars(&self) -> Result<(f64, f64)> {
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
        Ok((dt, f))
    }

    /// The particles, each of a known material, after checking every wall's material.
    fn checked_bodies(&self) -> Result<Particles> {
        let n_mat = self.materials.len();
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
        Ok(particles)
    }

    /// The largest radius (m) the world is sized for and the Verlet skin (m), validated.
    fn checked_sizes(&self, particles: &Particles) -> Result<(f64, f64)> {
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
        Ok((r_max, skin_m))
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
