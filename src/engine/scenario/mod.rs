//! Scenarios: a description of a run (materials, pairs, particles, geometry, kinematics, time
//! step, run length, outputs), written as TOML or built in code as a [`ScenarioFile`], validated
//! into a [`Scenario`] that builds the [`World`](crate::engine::world::World). Every key, unit
//! and range: `docs/scenario-format.md`; tests: `tests/scenario.rs`.
//!
//! Validation never panics: a file that does not parse, has an unknown or missing key, or a
//! value outside its range is an `Err` naming the field path (`materials[1].poisson_ratio`),
//! the value and the allowed range. The validated scenario has already built its world once,
//! so a time step above the stability bound is refused here, not at the first step.
//!
//! One module per part of the file: [`schema`] (the file as written), `materials`
//! (`[[materials]]`, `[[interactions]]`), `particles` and `factories` (the initial spheres),
//! `walls` (`[[geometry]]`), `timing` (`[time_step]`, `[run]`), `outputs` (`[output]`,
//! `[outflow]`, `[guards]`), `build` (the world), `summary`; [`runner`] runs it.

mod build;
mod factories;
mod fields;
mod materials;
mod outputs;
mod particles;
mod plausibility;
pub mod runner;
pub mod schema;
mod summary;
mod timing;
mod walls;

use nalgebra::Vector3;
use std::path::Path;

use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::record::binary;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::walls::Wall;
use crate::{Result, SandfishError};
use fields::{finite3, v3};
use materials::{MaterialPair, Materials};
use schema::{RunSection, ScenarioFile};

pub(crate) use fields::at;
pub use outputs::OutputSteps;

/// Most steps a run may ask for (≈ 3 years of CPU at 1 µs per step; beyond it a typo is likelier).
pub const MAX_STEPS: u64 = 1_000_000_000_000;

/// A validated scenario, ready to build its world.
#[derive(Debug, Clone)]
pub struct Scenario {
    file: ScenarioFile,
    materials: Vec<Material>,
    pairs: Vec<MaterialPair>,
    spheres: Vec<SphereSpec>,
    walls: Vec<Wall>,
    time_step_s: f64,
    rayleigh_time_step_s: f64,
    steps: u64,
    hash: u64,
}

impl Scenario {
    /// Parses and validates scenario text; relative paths (STL files) are taken from the
    /// current directory.
    pub fn from_toml_str(text: &str) -> Result<Scenario> {
        Self::parse(text, Path::new("."), "scenario")
    }

    /// Reads, parses and validates the scenario file at `path`; relative paths inside it are
    /// taken from its folder.
    pub fn from_file(path: &Path) -> Result<Scenario> {
        let text = std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, base, &path.display().to_string())
    }

    /// Parses `text` into a [`ScenarioFile`] and validates it with [`Scenario::new`];
    /// `base_dir` resolves relative paths, `name` labels errors.
    pub fn parse(text: &str, base_dir: &Path, name: &str) -> Result<Scenario> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| SandfishError::Format {
            path: name.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Self::new(file, base_dir, name)
    }

    /// Validates a scenario built in code (or parsed): the same checks, world, hash, runner,
    /// checkpoints and guards as a file. `base_dir` resolves relative STL paths; `name` labels
    /// errors about the scenario as a whole.
    pub fn new(file: ScenarioFile, base_dir: &Path, name: &str) -> Result<Scenario> {
        let domain = check_name_and_world(&file)?;
        let materials = Materials::from_entries(&file.materials)?;
        let pairs = materials.pairs(&file.interactions)?;
        outputs::check_guards(&file.guards)?;
        let overlap = file.guards.max_initial_overlap_fraction;
        let mut spheres =
            particles::explicit_spheres(&file.particles, &materials, &domain, overlap)?;
        plausibility::check_plausible(&file)?;
        plausibility::check_initial_speeds(&file)?;
        timing::check_max_impact_velocity(&file.time_step)?;
        let mut stl_bytes = Vec::new();
        let walls = walls::walls(&file.geometry, base_dir, &materials, &mut stl_bytes)?;
        let filled =
            factories::factory_spheres(&file.factories, &materials, &domain, &spheres, &walls)?;
        spheres.extend(filled);
        if spheres.is_empty() {
            return Err(SandfishError::invalid(
                "particles",
                0,
                "at least one particle (from [[particles]] or [[factories]])",
            ));
        }
        check_max_radius(file.world.max_radius_m, &spheres)?;
        materials.check_pairs_cover_contacts(&pairs, &spheres, &walls)?;
        let rayleigh_time_step_s = timing::rayleigh_time_step_s(&spheres, &materials.materials);
        let time_step_s = timing::time_step_s(&file.time_step, rayleigh_time_step_s)?;
        let steps = timing::run_steps(&file.run, time_step_s)?;
        outputs::check_output_intervals(&file.output, time_step_s)?;
        outputs::check_outflow(file.outflow.as_ref(), &spheres)?;
        let hash = trajectory_hash(&file, &stl_bytes, name)?;
        let scenario = Scenario {
            file,
            materials: materials.materials,
            pairs,
            spheres,
            walls,
            time_step_s,
            rayleigh_time_step_s,
            steps,
            hash,
        };
        // Building checks what only the world knows, e.g. the time-step stability bound; the
        // first step what a run would die on at once (a particle inside a wall, out of the domain).
        crate::engine::interrupt::check("the scenario set-up")?;
        scenario.check_first_step()?;
        Ok(scenario)
    }

    /// The file as parsed (or built).
    pub fn file(&self) -> &ScenarioFile {
        &self.file
    }

    /// FNV-1a hash of everything but `[run]` (and of referenced STL files' bytes): a checkpoint
    /// is only resumed by a scenario with the same hash.
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// Time step (s).
    pub fn time_step_s(&self) -> f64 {
        self.time_step_s
    }

    /// Rayleigh time step of the smallest particle (s).
    pub fn rayleigh_time_step_s(&self) -> f64 {
        self.rayleigh_time_step_s
    }

    /// Total steps of the run.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The initial spheres (explicit ones first, then each factory's).
    pub fn spheres(&self) -> &[SphereSpec] {
        &self.spheres
    }

    /// The domain box (m).
    pub fn domain(&self) -> (Vector3<f64>, Vector3<f64>) {
        (
            v3(self.file.world.domain_min_m),
            v3(self.file.world.domain_max_m),
        )
    }

    /// Outflow height (m), if any.
    pub fn outflow_z_min_m(&self) -> Option<f64> {
        self.file.outflow.as_ref().map(|o| o.z_min_m)
    }

    /// Output intervals in steps.
    pub fn output_steps(&self) -> OutputSteps {
        OutputSteps::of(&self.file.output, self.time_step_s)
    }
}

/// Refuses a scenario `name` that is empty or not a single folder name (a separator, `..`): the
/// default output folder of a run is `out/NAME`.
pub fn check_name(name: &str) -> Result<()> {
    if name.trim().is_empty() {
        return Err(SandfishError::invalid("name", "\"\"", "a non-empty name"));
    }
    if name.contains(NAME_FORBIDDEN) || name.contains("..") || name == "." {
        return Err(SandfishError::invalid(
            "name",
            format!("\"{name}\""),
            "a name without `/`, `\\`, `:` or `..`: it names the output folder out/NAME",
        ));
    }
    Ok(())
}

/// Characters a scenario `name` may not hold: it names the default output folder `out/NAME`.
const NAME_FORBIDDEN: [char; 3] = ['/', '\\', ':'];

/// Refuses a bad name ([`check_name`]) and a `[world]` with non-finite vectors or an empty domain box;
/// returns the box.
fn check_name_and_world(file: &ScenarioFile) -> Result<(Vector3<f64>, Vector3<f64>)> {
    check_name(&file.name)?;
    let w = &file.world;
    finite3("world.gravity_m_s2", w.gravity_m_s2)?;
    finite3("world.domain_min_m", w.domain_min_m)?;
    finite3("world.domain_max_m", w.domain_max_m)?;
    if (0..3).any(|k| w.domain_max_m[k] <= w.domain_min_m[k]) {
        return Err(SandfishError::invalid(
            "world.domain_max_m",
            format!("{:?} (min {:?})", w.domain_max_m, w.domain_min_m),
            "greater than world.domain_min_m on every axis",
        ));
    }
    Ok((v3(w.domain_min_m), v3(w.domain_max_m)))
}

/// Refuses a `world.max_radius_m` that is not finite or is below an initial particle's radius.
fn check_max_radius(max_radius_m: Option<f64>, spheres: &[SphereSpec]) -> Result<()> {
    let Some(r) = max_radius_m else {
        return Ok(());
    };
    let largest = spheres.iter().map(|s| s.radius_m).fold(0.0, f64::max);
    if r.is_finite() && r >= largest {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            "world.max_radius_m",
            r,
            format!("finite and at least the largest initial radius, {largest} m"),
        ))
    }
}

/// FNV-1a of the binary encoding of everything that determines the trajectory and the outputs
/// (the file without `[run]`, so a finished run can be extended with --resume, and the STL
/// bytes).
fn trajectory_hash(file: &ScenarioFile, stl_bytes: &[u8], name: &str) -> Result<u64> {
    let mut hashed = file.clone();
    hashed.run = RunSection::default();
    let bytes = binary::to_bytes(&(&hashed, stl_bytes))
        .map_err(|e| SandfishError::invalid(name, e, "a scenario that can be encoded"))?;
    Ok(fnv1a_64(&bytes))
}
