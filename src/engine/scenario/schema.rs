//! The scenario file as written: plain serde types mirroring the TOML, every table with
//! `deny_unknown_fields`, so a misspelt key is an error and not a silently ignored setting.
//! Code builds the same values to describe a world without a file. Ranges are checked by
//! [`super::Scenario::new`]; every key, its unit and its allowed range are listed in
//! `docs/scenario-format.md`.

use crate::engine::contact::JkrFrictionLoad;
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use crate::engine::contact::{CohesionModel, InteractionPair};
use crate::engine::material::Material;
use crate::{Result, SandfishError};
use serde::{Deserialize, Serialize};

/// A 3-vector in a scenario file, `[x, y, z]`.
pub type Vec3 = [f64; 3];

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Short name, used in output titles.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Gravity, domain box, integrator.
    pub world: WorldSection,
    /// The time step.
    pub time_step: TimeStepSection,
    /// How long to run.
    pub run: RunSection,
    /// Named materials.
    pub materials: Vec<MaterialEntry>,
    /// Interaction properties of material pairs, by name.
    pub interactions: Vec<InteractionEntry>,
    /// Explicitly placed spheres.
    #[serde(default)]
    pub particles: Vec<ParticleEntry>,
    /// Particle factories (random non-overlapping fills of a region).
    #[serde(default)]
    pub factories: Vec<FactoryEntry>,
    /// Walls: planes, generated tools, STL meshes.
    #[serde(default)]
    pub geometry: Vec<GeometryEntry>,
    /// Optional outflow boundary.
    #[serde(default)]
    pub outflow: Option<OutflowSection>,
    /// Runtime guards.
    #[serde(default)]
    pub guards: GuardSection,
    /// Output files.
    #[serde(default)]
    pub output: OutputSection,
}

impl ScenarioFile {
    /// The scenario as TOML text: [`super::Scenario::parse`] of it gives back an equal
    /// `ScenarioFile` (every f64 is written in Rust's shortest round-trip form), so the same
    /// world and the same hash.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| {
            SandfishError::invalid(
                "scenario",
                e.to_string().trim_end(),
                "a scenario TOML can write",
            )
        })
    }
}

/// `[world]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSection {
    /// Gravitational acceleration (m/s²).
    pub gravity_m_s2: Vec3,
    /// Lower corner of the domain box (m): the cell grid covers it; a particle outside stops the
    /// run (unless removed by the outflow boundary first).
    pub domain_min_m: Vec3,
    /// Upper corner of the domain box (m).
    pub domain_max_m: Vec3,
    /// `velocity_verlet` (default) or `symplectic_euler`.
    #[serde(default)]
    pub integrator: IntegratorName,
    /// `constraint` (default), `explicit_torque`, `relative_spin`, `rvd`, `relative_spin_spring`
    /// or `rvd_spring` (docs/contact-models.md §Rolling).
    #[serde(default)]
    pub rolling_resistance: RollingResistance,
    /// `none` (default) or `marshall` (docs/contact-models.md §Twisting resistance).
    #[serde(default)]
    pub twisting_resistance: TwistingResistance,
    /// Largest particle radius the neighbour grid and interaction ranges are sized for (m);
    /// absent: the largest initial particle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_radius_m: Option<f64>,
    /// Verlet skin of the neighbour list (m); absent: 0.2 × the smallest radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skin_m: Option<f64>,
    /// Whether the particles are re-ordered by grid cell at each neighbour rebuild (memory
    /// locality; the order changes the last bits of sums, so it is part of the trajectory);
    /// absent: true.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sort_by_cell: Option<bool>,
}

/// Integration scheme names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorName {
    /// Velocity Verlet.
    #[default]
    VelocityVerlet,
    /// Symplectic Euler (EDEM's default).
    SymplecticEuler,
}

/// `[time_step]`: exactly one of `seconds` and `rayleigh_fraction`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStepSection {
    /// Absolute step (s).
    #[serde(default)]
    pub seconds: Option<f64>,
    /// Step as a fraction of the Rayleigh time step of the smallest particle.
    #[serde(default)]
    pub rayleigh_fraction: Option<f64>,
    /// Largest relative impact speed (m/s) the stability bound is taken at (default 10).
    #[serde(default)]
    pub max_impact_velocity_m_s: Option<f64>,
}

/// `[run]`: exactly one of `duration_s` and `steps`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Simulated time (s); rounded to the nearest whole number of steps (at least one).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Number of steps.
    #[serde(default)]
    pub steps: Option<u64>,
}

/// `[[materials]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialEntry {
    /// Unique name.
    pub name: String,
    /// Shear modulus G (Pa).
    pub shear_modulus_pa: f64,
    /// Poisson ratio ν.
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density_kg_m3: f64,
}

/// Cohesion law names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CohesionName {
    /// Plain Hertz–Mindlin.
    #[default]
    None,
    /// EDEM's Hertz–Mindlin with JKR.
    JkrEdem,
    /// Hysteretic JKR.
    JkrHysteretic,
}

/// `[[interactions]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionEntry {
    /// The two material names (may be equal).
    pub materials: [String; 2],
    /// Coefficient of restitution e.
    pub restitution: f64,
    /// Static friction μ_s.
    pub static_friction: f64,
    /// Rolling friction μ_r.
    pub rolling_friction: f64,
    /// JKR surface energy γ (J/m²), default 0.
    #[serde(default)]
    pub surface_energy_j_m2: f64,
    /// Cohesion law, default `none`.
    #[serde(default)]
    pub cohesion: CohesionName,
    /// This pair's rolling-resistance form; absent: `[world] rolling_resistance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling_resistance: Option<RollingResistance>,
    /// This pair's twisting law; absent: `[world] twisting_resistance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub twisting_resistance: Option<TwistingResistance>,
    /// The load this pair's friction and rolling resistance act with under JKR (`thornton` or
    /// `net`); absent: the world's (`thornton`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jkr_friction_load: Option<JkrFrictionLoad>,
}

/// `[[particles]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleEntry {
    /// Material name.
    pub material: String,
    /// Radius (m).
    pub radius_m: f64,
    /// Centre (m).
    pub position_m: Vec3,
    /// Velocity (m/s), default 0.
    #[serde(default)]
    pub velocity_m_s: Vec3,
    /// Angular velocity (rad/s), default 0.
    #[serde(default)]
    pub angular_velocity_rad_s: Vec3,
    /// Fixed in space (keeps its velocity), default false.
    #[serde(default)]
    pub fixed: bool,
}

/// `[[factories]]`: a random non-overlapping fill (`crate::engine::factory::fill_region`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactoryEntry {
    /// Material name.
    pub material: String,
    /// Seed of the fill's random generator.
    pub seed: u64,
    /// Where the particles go.
    pub region: RegionEntry,
    /// Sizes.
    pub size_distribution: SizeDistributionEntry,
    /// Number of particles (exactly one of count, mass_kg, packing_fraction).
    #[serde(default)]
    pub count: Option<u64>,
    /// Total mass (kg).
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Solid volume fraction of the region.
    #[serde(default)]
    pub packing_fraction: Option<f64>,
    /// Initial velocity of every particle (m/s), default 0.
    #[serde(default)]
    pub velocity_m_s: Vec3,
    /// Trial centres per particle before the fill is refused (default 10 000).
    #[serde(default)]
    pub max_attempts_per_particle: Option<u64>,
}

/// A factory region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RegionEntry {
    /// Axis-aligned box.
    Box {
        /// Lower corner (m).
        min_m: Vec3,
        /// Upper corner (m).
        max_m: Vec3,
    },
    /// Vertical cylinder.
    Cylinder {
        /// Centre of the bottom face (m).
        base_center_m: Vec3,
        /// Radius (m).
        radius_m: f64,
        /// Height (m).
        height_m: f64,
    },
}

/// A size distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SizeDistributionEntry {
    /// One size.
    Constant {
        /// Diameter (m).
        diameter_m: f64,
    },
    /// Discrete classes by mass fraction.
    Classes {
        /// Class diameters (m).
        diameter_m: Vec<f64>,
        /// Mass fraction of each class (sum 1).
        mass_fraction: Vec<f64>,
        /// Diameter scale factor (coarse graining): every diameter times this, default 1.
        #[serde(default = "one")]
        scale: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// `[[geometry]]`: a wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GeometryEntry {
    /// A plane (or, with `half_extent_m`, a rectangle).
    Plane {
        /// Material name.
        material: String,
        /// A point on the plane (m).
        point_m: Vec3,
        /// Normal towards the particles (normalised).
        normal: Vec3,
        /// Rectangle half extents along `u_axis` and `normal × u_axis` (m); infinite without.
        #[serde(default)]
        half_extent_m: Option<[f64; 2]>,
        /// In-plane axis of the rectangle (required with `half_extent_m`).
        #[serde(default)]
        u_axis: Option<Vec3>,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// Two-sided smooth wedge of included angle `alpha_deg` (20–90).
    Wedge {
        /// Material name.
        material: String,
        /// Included angle (degrees).
        alpha_deg: f64,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// Serrated 40° wedge, Figure 11 variant `a`–`h`.
    SerratedWedge {
        /// Material name.
        material: String,
        /// Figure 11 letter.
        variant: String,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// The sandfish body of eq. (2).
    SandfishBody {
        /// Material name.
        material: String,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// The repose-test cylinder.
    Cylinder {
        /// Material name.
        material: String,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion (e.g. lifting).
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// The soil bin.
    Bin {
        /// Material name.
        material: String,
        /// Placement.
        #[serde(default)]
        placement: Placement,
    },
    /// A triangle mesh given by its vertices and faces. Its coordinates are the body frame for
    /// any motion: the placement stays the wall's transform (vertices at R b + T), as for a
    /// deforming mesh.
    Mesh {
        /// Material name.
        material: String,
        /// Vertices (m).
        vertices_m: Vec<Vec3>,
        /// Faces: three vertex indices each, counter-clockwise seen from outside.
        triangles: Vec<[u32; 3]>,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
    /// A triangle mesh from an STL file (ASCII or binary).
    Stl {
        /// Material name.
        material: String,
        /// Path, relative to the scenario file.
        path: String,
        /// Unit of the file's coordinates: `m`, `cm`, `mm` or `um`.
        unit: String,
        /// Placement.
        #[serde(default)]
        placement: Placement,
        /// Prescribed motion.
        #[serde(default)]
        motion: Option<MotionEntry>,
    },
}

/// Rigid placement of a generated or loaded mesh: rotation about the origin, then translation.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// Translation (m), default 0.
    #[serde(default)]
    pub offset_m: Vec3,
    /// Rotation axis (with `angle_deg`).
    #[serde(default)]
    pub axis: Option<Vec3>,
    /// Rotation angle (degrees) about `axis` through the origin.
    #[serde(default)]
    pub angle_deg: Option<f64>,
}

/// Kinematics of a wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MotionEntry {
    /// Constant translation.
    Translation {
        /// Velocity (m/s).
        velocity_m_s: Vec3,
    },
    /// Constant rotation about a pivot, optionally while translating.
    Rotation {
        /// Angular velocity (rad/s).
        angular_velocity_rad_s: Vec3,
        /// Pivot (m); torque on the wall is reported about it.
        pivot_m: Vec3,
        /// Translation of the pivot (m/s), default 0.
        #[serde(default)]
        velocity_m_s: Vec3,
    },
    /// The sandfish body wave of eq. (1) (mesh shapes only): lateral centreline
    /// y = A sin(k x − ω t), advancing along x.
    TravellingWave {
        /// Amplitude A (m).
        amplitude_m: f64,
        /// Wavelength λ (m).
        wavelength_m: f64,
        /// Wave speed c (m/s).
        wave_speed_m_s: f64,
        /// Forward speed of the body (m/s).
        advance_speed_m_s: f64,
        /// Ramp-in time of the amplitude (s), default 0 (impulsive start).
        #[serde(default, skip_serializing_if = "is_zero")]
        ramp_s: f64,
    },
}

fn is_false(x: &bool) -> bool {
    !*x
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// `[outflow]`: particles whose centre falls below `z_min_m` are removed and counted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutflowSection {
    /// Height below which particles leave the simulation (m).
    pub z_min_m: f64,
}

/// `[guards]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSection {
    /// Largest overlap as a fraction of the smaller radius before the run stops (0, 1].
    #[serde(default = "default_overlap")]
    pub max_overlap_fraction: f64,
    /// Largest overlap of two explicit `[[particles]]` at the start, as a fraction of the
    /// smaller radius, in [0, max_overlap_fraction]; default 0 (they may only touch). A
    /// settled bed carries the overlaps of its packing.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub max_initial_overlap_fraction: f64,
    /// Accept values outside the plausibility ranges (`docs/scenario-format.md`, "Plausibility
    /// ranges"); the hard limits (finite, positive, stable step) still apply.
    #[serde(default, skip_serializing_if = "is_false")]
    pub allow_implausible_values: bool,
}

fn default_overlap() -> f64 {
    crate::engine::world::DEFAULT_MAX_OVERLAP_FRACTION
}

impl Default for GuardSection {
    fn default() -> Self {
        GuardSection {
            max_overlap_fraction: default_overlap(),
            max_initial_overlap_fraction: 0.0,
            allow_implausible_values: false,
        }
    }
}

/// `[output]`: intervals in simulated seconds, rounded to whole steps (at least one).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Interval of the `series.csv` rows (wall forces and torques, kinetic energy, counts).
    #[serde(default)]
    pub series_interval_s: Option<f64>,
    /// Interval of the `particles_NNNNNN.vtk` snapshots.
    #[serde(default)]
    pub vtk_interval_s: Option<f64>,
    /// Interval of `checkpoint.bin`.
    #[serde(default)]
    pub checkpoint_interval_s: Option<f64>,
    /// Encoding of the VTK snapshots: `ascii` (legacy `.vtk`, default) or `binary` (XML `.vtu`).
    /// Left out of the encoding when `ascii`, so the scenario hash of a file that does not name
    /// it stays what it was before the key existed (its checkpoints still resume).
    #[serde(default, skip_serializing_if = "VtkFormat::is_ascii")]
    pub vtk_format: VtkFormat,
}

/// `[output] vtk_format`: how the particle and wall snapshots are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VtkFormat {
    /// Legacy VTK text (`particles_NNNNNN.vtk`, `walls_NNNNNN.vtk`) indexed by `.vtk.series`.
    #[default]
    Ascii,
    /// VTK XML UnstructuredGrid with raw appended binary (`particles_NNNNNN.vtu`, `walls_NNNNNN.vtu`)
    /// indexed by `.pvd` collections, with angular velocity and contact counts per particle.
    Binary,
}

impl VtkFormat {
    fn is_ascii(&self) -> bool {
        *self == VtkFormat::Ascii
    }
}

impl MaterialEntry {
    /// The `[[materials]]` entry of `material`, named `name`.
    pub fn of(name: &str, material: &Material) -> MaterialEntry {
        MaterialEntry {
            name: name.to_string(),
            shear_modulus_pa: material.shear_modulus_pa,
            poisson_ratio: material.poisson_ratio,
            density_kg_m3: material.density_kg_m3,
        }
    }
}

impl InteractionEntry {
    /// The `[[interactions]]` entry of `pair` between the materials named `materials`.
    pub fn of(materials: [&str; 2], pair: &InteractionPair) -> InteractionEntry {
        InteractionEntry {
            materials: materials.map(String::from),
            restitution: pair.restitution,
            static_friction: pair.static_friction,
            rolling_friction: pair.rolling_friction,
            surface_energy_j_m2: pair.surface_energy_j_m2,
            cohesion: match pair.cohesion {
                CohesionModel::None => CohesionName::None,
                CohesionModel::JkrEdem => CohesionName::JkrEdem,
                CohesionModel::JkrHysteretic => CohesionName::JkrHysteretic,
            },
            rolling_resistance: pair.rolling_resistance,
            twisting_resistance: pair.twisting_resistance,
            jkr_friction_load: pair.jkr_friction_load,
        }
    }
}
