//! Scenario files: a TOML description of a run (materials, pairs, particles, geometry,
//! kinematics, time step, run length, outputs), validated into a [`Scenario`] that builds the
//! [`World`]. Every key, unit and range: `docs/scenario-format.md`; tests: `tests/scenario.rs`.
//!
//! Validation never panics: a file that does not parse, has an unknown or missing key, or a
//! value outside its range is an `Err` naming the field path (`materials[1].poisson_ratio`),
//! the value and the allowed range. The validated scenario has already built its world once,
//! so a time step above the stability bound is refused here, not at the first step.

pub mod runner;
pub mod schema;

use nalgebra::{Rotation3, Unit, Vector3};
use std::path::{Path, PathBuf};

use crate::engine::contact::CohesionModel;
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::factory::{
    FillSpec, FillTarget, Region, SizeClass, SizeDistribution, fill_region,
};
use crate::engine::geometry::TriangleMesh;
use crate::engine::geometry::motion::{Motion, TravellingWave};
use crate::engine::geometry::shapes::NamedShape;
use crate::engine::geometry::stl::{metres_per_unit, parse_stl};
use crate::engine::integrator::Integrator;
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::record::binary;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::timestep::rayleigh_time_step;
use crate::engine::walls::{Wall, WallMotion, WallShape};
use crate::engine::world::{DEFAULT_MAX_IMPACT_VELOCITY, World, WorldBuilder};
use crate::{Result, SandfishError};
use schema::*;

/// Most steps a run may ask for (≈ 3 years of CPU at 1 µs per step; beyond it a typo is likelier).
pub const MAX_STEPS: u64 = 1_000_000_000_000;

/// A validated scenario, ready to build its world.
#[derive(Debug, Clone)]
pub struct Scenario {
    file: ScenarioFile,
    materials: Vec<Material>,
    pairs: Vec<(usize, usize, InteractionPair)>,
    spheres: Vec<SphereSpec>,
    walls: Vec<Wall>,
    time_step_s: f64,
    rayleigh_time_step_s: f64,
    steps: u64,
    hash: u64,
}

/// Output cadence in steps (`None`: not written).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputSteps {
    /// Rows of `series.csv`.
    pub series: Option<u64>,
    /// VTK snapshots.
    pub vtk: Option<u64>,
    /// Checkpoints.
    pub checkpoint: Option<u64>,
}

fn v3(a: Vec3) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn finite3(field: &str, a: Vec3) -> Result<()> {
    if a.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            field,
            format!("{a:?}"),
            "finite components",
        ))
    }
}

/// Prefixes the field of an `InvalidParameter` error with `path.` (other errors unchanged).
pub(crate) fn at(path: &str, e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter {
            field,
            value,
            allowed,
        } => SandfishError::InvalidParameter {
            field: if field.is_empty() {
                path.to_string()
            } else {
                format!("{path}.{field}")
            },
            value,
            allowed,
        },
        other => other,
    }
}

fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and > 0"))
    }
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

    /// Parses and validates `text`; `base_dir` resolves relative paths, `name` labels errors.
    pub fn parse(text: &str, base_dir: &Path, name: &str) -> Result<Scenario> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| SandfishError::Format {
            path: name.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Self::validate(file, base_dir)
    }

    fn validate(file: ScenarioFile, base_dir: &Path) -> Result<Scenario> {
        if file.name.trim().is_empty() {
            return Err(SandfishError::invalid("name", "\"\"", "a non-empty name"));
        }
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
        let (materials, names) = validate_materials(&file.materials)?;
        let material_index = |path: &str, n: &str| -> Result<usize> {
            names.iter().position(|m| m == n).ok_or_else(|| {
                SandfishError::invalid(
                    path,
                    format!("\"{n}\""),
                    format!("one of the material names {names:?}"),
                )
            })
        };
        let mut pairs = Vec::new();
        for (k, e) in file.interactions.iter().enumerate() {
            let path = format!("interactions[{k}]");
            let a = material_index(&format!("{path}.materials[0]"), &e.materials[0])?;
            let b = material_index(&format!("{path}.materials[1]"), &e.materials[1])?;
            if pairs
                .iter()
                .any(|&(x, y, _)| (x, y) == (a, b) || (x, y) == (b, a))
            {
                return Err(SandfishError::invalid(
                    format!("{path}.materials"),
                    format!("{:?}", e.materials),
                    "each pair of materials at most once",
                ));
            }
            let cohesion = match e.cohesion {
                CohesionName::None => CohesionModel::None,
                CohesionName::JkrEdem => CohesionModel::JkrEdem,
                CohesionName::JkrHysteretic => CohesionModel::JkrHysteretic,
            };
            let pair = InteractionPair::new(PairFields {
                restitution: e.restitution,
                static_friction: e.static_friction,
                rolling_friction: e.rolling_friction,
                surface_energy_j_m2: e.surface_energy_j_m2,
                cohesion,
                ..PairFields::default()
            })
            .map_err(|err| at(&path, err))?;
            pairs.push((a, b, pair));
        }

        let domain = (v3(w.domain_min_m), v3(w.domain_max_m));
        let mut spheres = Vec::new();
        for (k, p) in file.particles.iter().enumerate() {
            let path = format!("particles[{k}]");
            let m = material_index(&format!("{path}.material"), &p.material)?;
            positive(&format!("{path}.radius_m"), p.radius_m)?;
            finite3(&format!("{path}.position_m"), p.position_m)?;
            finite3(&format!("{path}.velocity_m_s"), p.velocity_m_s)?;
            finite3(
                &format!("{path}.angular_velocity_rad_s"),
                p.angular_velocity_rad_s,
            )?;
            let x = v3(p.position_m);
            if !inside(&x, &domain) {
                return Err(SandfishError::invalid(
                    format!("{path}.position_m"),
                    format!("{:?}", p.position_m),
                    "inside the world domain box",
                ));
            }
            let mut s = SphereSpec::at_rest(x, p.radius_m, m)
                .with_velocity(v3(p.velocity_m_s))
                .with_angular_velocity(v3(p.angular_velocity_rad_s));
            s.fixed = p.fixed;
            spheres.push(s);
        }
        check_no_overlaps(&spheres)?;
        let regions = validate_factory_regions(&file.factories, &domain, &spheres)?;
        for (k, (f, region)) in file.factories.iter().zip(regions).enumerate() {
            let path = format!("factories[{k}]");
            let m = material_index(&format!("{path}.material"), &f.material)?;
            spheres.extend(factory_spheres(&path, f, region, m, &materials[m])?);
        }
        if spheres.is_empty() {
            return Err(SandfishError::invalid(
                "particles",
                0,
                "at least one particle (from [[particles]] or [[factories]])",
            ));
        }

        let mut walls = Vec::new();
        let mut stl_bytes = Vec::new();
        for (k, g) in file.geometry.iter().enumerate() {
            let path = format!("geometry[{k}]");
            walls.push(build_wall(
                &path,
                g,
                base_dir,
                &material_index,
                &mut stl_bytes,
            )?);
        }

        // Every pair of materials that can meet needs interaction properties.
        let mut used: Vec<usize> = spheres.iter().map(|s| s.material).collect();
        used.sort_unstable();
        used.dedup();
        let mut meet: Vec<(usize, usize)> = Vec::new();
        for (k, &a) in used.iter().enumerate() {
            meet.extend(used[k..].iter().map(|&b| (a, b)));
            meet.extend(walls.iter().map(|w| (a, w.material)));
        }
        for (a, b) in meet {
            if !pairs
                .iter()
                .any(|&(x, y, _)| (x, y) == (a, b) || (x, y) == (b, a))
            {
                return Err(SandfishError::invalid(
                    "interactions",
                    format!(
                        "no entry for materials [\"{}\", \"{}\"]",
                        names[a], names[b]
                    ),
                    "an [[interactions]] entry for every pair of materials that can touch",
                ));
            }
        }
        if let Some(v) = file.time_step.max_impact_velocity_m_s {
            positive("time_step.max_impact_velocity_m_s", v)?;
        }
        let f = file.guards.max_overlap_fraction;
        if !(f > 0.0 && f <= 1.0) {
            return Err(SandfishError::invalid(
                "guards.max_overlap_fraction",
                f,
                "in (0, 1]",
            ));
        }

        // Rayleigh step of the smallest sphere of each material; the smallest of those.
        let rayleigh = spheres
            .iter()
            .map(|s| rayleigh_time_step(s.radius_m, &materials[s.material]))
            .fold(f64::INFINITY, f64::min);
        let ts = &file.time_step;
        let dt = match (ts.seconds, ts.rayleigh_fraction) {
            (Some(s), None) => positive("time_step.seconds", s)?,
            (None, Some(f)) => {
                if !(f > 0.0 && f <= 1.0) {
                    return Err(SandfishError::invalid(
                        "time_step.rayleigh_fraction",
                        f,
                        "in (0, 1]",
                    ));
                }
                f * rayleigh
            }
            _ => {
                return Err(SandfishError::invalid(
                    "time_step",
                    "both or neither of seconds, rayleigh_fraction",
                    "exactly one of seconds (s) or rayleigh_fraction",
                ));
            }
        };
        let steps = match (file.run.duration_s, file.run.steps) {
            (Some(d), None) => {
                positive("run.duration_s", d)?;
                steps_for("run.duration_s", d, dt)?
            }
            (None, Some(n)) if (1..=MAX_STEPS).contains(&n) => n,
            (None, Some(n)) => {
                return Err(SandfishError::invalid(
                    "run.steps",
                    n,
                    format!("1 ..= {MAX_STEPS}"),
                ));
            }
            _ => {
                return Err(SandfishError::invalid(
                    "run",
                    "both or neither of duration_s, steps",
                    "exactly one of duration_s (s) or steps",
                ));
            }
        };
        let o = &file.output;
        for (field, v) in [
            ("output.series_interval_s", o.series_interval_s),
            ("output.vtk_interval_s", o.vtk_interval_s),
            ("output.checkpoint_interval_s", o.checkpoint_interval_s),
        ] {
            if let Some(v) = v {
                positive(field, v)?;
                steps_for(field, v, dt)?;
            }
        }
        if let Some(out) = &file.outflow {
            if !out.z_min_m.is_finite() {
                return Err(SandfishError::invalid(
                    "outflow.z_min_m",
                    out.z_min_m,
                    "finite",
                ));
            }
            if let Some(k) = spheres.iter().position(|s| s.position.z < out.z_min_m) {
                return Err(SandfishError::invalid(
                    "outflow.z_min_m",
                    out.z_min_m,
                    format!("below every initial particle centre (particle {k} starts below it)"),
                ));
            }
        }

        // Hash everything that determines the trajectory and the outputs, not the run length,
        // so a finished run can be extended with --resume.
        let mut hashed = file.clone();
        hashed.run = RunSection {
            duration_s: None,
            steps: None,
        };
        let bytes = binary::to_bytes(&(&hashed, &stl_bytes))
            .map_err(|e| SandfishError::invalid("scenario", e, "a scenario that can be encoded"))?;
        let scenario = Scenario {
            file,
            materials,
            pairs,
            spheres,
            walls,
            time_step_s: dt,
            rayleigh_time_step_s: rayleigh,
            steps,
            hash: fnv1a_64(&bytes),
        };
        // Building checks what only the world knows: interaction pairs for every material pair
        // that can meet and the time-step stability bound.
        scenario.build_world()?;
        Ok(scenario)
    }

    /// A [`WorldBuilder`] holding the scenario's world.
    pub fn world_builder(&self) -> WorldBuilder {
        let mut b = WorldBuilder::new();
        for m in &self.materials {
            b.add_material(*m);
        }
        for &(x, y, pair) in &self.pairs {
            b.set_interaction(x, y, pair);
        }
        for s in &self.spheres {
            b.add_sphere(*s);
        }
        for wall in &self.walls {
            b.add_wall(wall.clone());
        }
        let w = &self.file.world;
        b.domain(v3(w.domain_min_m), v3(w.domain_max_m))
            .gravity(v3(w.gravity_m_s2))
            .time_step(self.time_step_s)
            .integrator(match w.integrator {
                IntegratorName::VelocityVerlet => Integrator::VelocityVerlet,
                IntegratorName::SymplecticEuler => Integrator::SymplecticEuler,
            })
            .rolling_resistance(w.rolling_resistance)
            .twisting_resistance(w.twisting_resistance)
            .max_overlap_fraction(self.file.guards.max_overlap_fraction)
            .max_impact_velocity(
                self.file
                    .time_step
                    .max_impact_velocity_m_s
                    .unwrap_or(DEFAULT_MAX_IMPACT_VELOCITY),
            );
        b
    }

    /// Builds the world at step 0.
    pub fn build_world(&self) -> Result<World> {
        self.world_builder().build()
    }

    /// The file as parsed.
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
        let dt = self.time_step_s;
        // Validated in `validate`, so `steps_for` cannot fail here; `ok()` keeps it total.
        let to_steps = |v: Option<f64>| v.and_then(|s| steps_for("", s, dt).ok());
        let o = &self.file.output;
        OutputSteps {
            series: to_steps(o.series_interval_s),
            vtk: to_steps(o.vtk_interval_s),
            checkpoint: to_steps(o.checkpoint_interval_s),
        }
    }

    /// Human-readable summary for `sandfish check`.
    pub fn summary(&self) -> String {
        let dt = self.time_step_s;
        let o = self.output_steps();
        let every = |n: Option<u64>| match n {
            Some(n) => format!("every {n} steps ({:.6e} s)", n as f64 * dt),
            None => "off".to_string(),
        };
        let fixed = self.spheres.iter().filter(|s| s.fixed).count();
        let (r_min, r_max) = self
            .spheres
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), s| {
                (a.min(s.radius_m), b.max(s.radius_m))
            });
        let mut s = String::new();
        s.push_str(&format!("scenario: {}\n", self.file.name));
        s.push_str(&format!(
            "particles: {} ({} explicit, {} from factories, {} fixed), radius {:.4e}..{:.4e} m\n",
            self.spheres.len(),
            self.file.particles.len(),
            self.spheres.len() - self.file.particles.len(),
            fixed,
            r_min,
            r_max
        ));
        s.push_str(&format!(
            "materials: {}, interaction pairs: {}, walls: {}\n",
            self.materials.len(),
            self.pairs.len(),
            self.walls.len()
        ));
        s.push_str(&format!(
            "rolling resistance: {:?}, twisting resistance: {:?}\n",
            self.file.world.rolling_resistance, self.file.world.twisting_resistance
        ));
        s.push_str(&format!(
            "time step: {:.6e} s = {:.4} x Rayleigh ({:.6e} s)\n",
            dt,
            dt / self.rayleigh_time_step_s,
            self.rayleigh_time_step_s
        ));
        s.push_str(&format!(
            "run length: {} steps = {:.6e} s\n",
            self.steps,
            self.steps as f64 * dt
        ));
        s.push_str(&format!(
            "outputs: series.csv {}, VTK {}, checkpoint {}\n",
            every(o.series),
            every(o.vtk),
            every(o.checkpoint)
        ));
        s.push_str(&match self.outflow_z_min_m() {
            Some(z) => format!("outflow: particles below z = {z} m are removed and counted\n"),
            None => "outflow: none\n".to_string(),
        });
        s.push_str(&format!(
            "guards: overlap > {} x radius, non-finite state, particle outside the domain\n",
            self.file.guards.max_overlap_fraction
        ));
        s.push_str(&format!("scenario hash: {:016x}\n", self.hash));
        s
    }
}

/// Steps in `interval_s` at step `dt`: rounded to nearest, at least 1, at most [`MAX_STEPS`].
fn steps_for(field: &str, interval_s: f64, dt: f64) -> Result<u64> {
    let n = (interval_s / dt).round().max(1.0);
    if n > MAX_STEPS as f64 {
        return Err(SandfishError::invalid(
            field,
            interval_s,
            format!("at most {MAX_STEPS} time steps of {dt:e} s"),
        ));
    }
    Ok(n as u64)
}

fn inside(x: &Vector3<f64>, (lo, hi): &(Vector3<f64>, Vector3<f64>)) -> bool {
    (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
}

fn validate_materials(entries: &[MaterialEntry]) -> Result<(Vec<Material>, Vec<String>)> {
    if entries.is_empty() {
        return Err(SandfishError::invalid(
            "materials",
            0,
            "at least one [[materials]] table",
        ));
    }
    let mut materials = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (k, m) in entries.iter().enumerate() {
        let path = format!("materials[{k}]");
        if m.name.trim().is_empty() || names.contains(&m.name) {
            return Err(SandfishError::invalid(
                format!("{path}.name"),
                format!("\"{}\"", m.name),
                "a non-empty name used by no other material",
            ));
        }
        let mat = Material::new(m.shear_modulus_pa, m.poisson_ratio, m.density_kg_m3)
            .map_err(|e| at(&path, e))?;
        materials.push(mat);
        names.push(m.name.clone());
    }
    Ok((materials, names))
}

/// Refuses explicit spheres that interpenetrate (sorted sweep along x: O(n log n) for sparse
/// sets).
fn check_no_overlaps(spheres: &[SphereSpec]) -> Result<()> {
    let mut order: Vec<usize> = (0..spheres.len()).collect();
    order.sort_by(|&a, &b| {
        (spheres[a].position.x - spheres[a].radius_m)
            .total_cmp(&(spheres[b].position.x - spheres[b].radius_m))
    });
    let r_max = spheres.iter().map(|s| s.radius_m).fold(0.0, f64::max);
    for (k, &a) in order.iter().enumerate() {
        let sa = &spheres[a];
        for &b in &order[k + 1..] {
            let sb = &spheres[b];
            if sb.position.x - sb.radius_m > sa.position.x + sa.radius_m + r_max {
                break;
            }
            let gap = (sa.position - sb.position).norm() - sa.radius_m - sb.radius_m;
            if gap < 0.0 {
                let (i, j) = (a.min(b), a.max(b));
                return Err(SandfishError::invalid(
                    format!("particles[{j}].position_m"),
                    format!("overlap {:.3e} m with particles[{i}]", -gap),
                    "explicit particles that do not interpenetrate",
                ));
            }
        }
    }
    Ok(())
}

fn region_of(e: &RegionEntry) -> Region {
    match *e {
        RegionEntry::Box { min_m, max_m } => Region::Box {
            min_m: v3(min_m),
            max_m: v3(max_m),
        },
        RegionEntry::Cylinder {
            base_center_m,
            radius_m,
            height_m,
        } => Region::Cylinder {
            base_center_m: v3(base_center_m),
            radius_m,
            height_m,
        },
    }
}

/// Each factory region: non-empty, inside the domain, disjoint from the other regions and from
/// the explicit particles.
fn validate_factory_regions(
    factories: &[FactoryEntry],
    domain: &(Vector3<f64>, Vector3<f64>),
    explicit: &[SphereSpec],
) -> Result<Vec<Region>> {
    let mut regions: Vec<Region> = Vec::new();
    for (k, f) in factories.iter().enumerate() {
        let path = format!("factories[{k}].region");
        let region = region_of(&f.region);
        region.validate().map_err(|e| match e {
            SandfishError::InvalidParameter { value, allowed, .. } => SandfishError::invalid(
                path.clone(),
                value,
                format!("a non-empty region: {allowed}"),
            ),
            other => other,
        })?;
        let (lo, hi) = region.bounding_box();
        if !(inside(&lo, domain) && inside(&hi, domain)) {
            return Err(SandfishError::invalid(
                path,
                format!("bounding box {:?}..{:?}", lo.as_slice(), hi.as_slice()),
                "inside the world domain box",
            ));
        }
        for (j, other) in regions.iter().enumerate() {
            let (olo, ohi) = other.bounding_box();
            if (0..3).all(|a| lo[a] < ohi[a] && olo[a] < hi[a]) && regions_intersect(&region, other)
            {
                return Err(SandfishError::invalid(
                    path,
                    format!("overlaps factories[{j}].region"),
                    "disjoint factory regions",
                ));
            }
        }
        if let Some(p) = explicit
            .iter()
            .position(|s| sphere_touches_region(&s.position, s.radius_m, &region))
        {
            return Err(SandfishError::invalid(
                path,
                format!("contains particles[{p}]"),
                "a region free of explicit particles",
            ));
        }
        regions.push(region);
    }
    Ok(regions)
}

/// Whether two regions share volume (boxes exactly; a cylinder by its bounding box in z and its
/// disc in x–y).
fn regions_intersect(a: &Region, b: &Region) -> bool {
    let (alo, ahi) = a.bounding_box();
    let (blo, bhi) = b.bounding_box();
    if !(alo.z < bhi.z && blo.z < ahi.z) {
        return false;
    }
    let disc_box = |c: &Vector3<f64>, r: f64, lo: &Vector3<f64>, hi: &Vector3<f64>| {
        let dx = (lo.x - c.x).max(0.0).max(c.x - hi.x);
        let dy = (lo.y - c.y).max(0.0).max(c.y - hi.y);
        dx * dx + dy * dy < r * r
    };
    match (a, b) {
        (Region::Box { .. }, Region::Box { .. }) => {
            (0..2).all(|k| alo[k] < bhi[k] && blo[k] < ahi[k])
        }
        (
            Region::Cylinder {
                base_center_m: c,
                radius_m: r,
                ..
            },
            Region::Box { .. },
        ) => disc_box(c, *r, &blo, &bhi),
        (
            Region::Box { .. },
            Region::Cylinder {
                base_center_m: c,
                radius_m: r,
                ..
            },
        ) => disc_box(c, *r, &alo, &ahi),
        (
            Region::Cylinder {
                base_center_m: c1,
                radius_m: r1,
                ..
            },
            Region::Cylinder {
                base_center_m: c2,
                radius_m: r2,
                ..
            },
        ) => (c1.xy() - c2.xy()).norm() < r1 + r2,
    }
}

/// Whether a sphere reaches into the region's bounding box (conservative for cylinders).
fn sphere_touches_region(x: &Vector3<f64>, r: f64, region: &Region) -> bool {
    let (lo, hi) = region.bounding_box();
    (0..3).all(|k| x[k] + r > lo[k] && x[k] - r < hi[k])
}

fn factory_spheres(
    path: &str,
    f: &FactoryEntry,
    region: Region,
    material_index: usize,
    material: &Material,
) -> Result<Vec<SphereSpec>> {
    finite3(&format!("{path}.velocity_m_s"), f.velocity_m_s)?;
    let dpath = format!("{path}.size_distribution");
    let distribution = match &f.size_distribution {
        SizeDistributionEntry::Constant { diameter_m } => {
            positive(&format!("{dpath}.diameter_m"), *diameter_m)?;
            SizeDistribution::new(vec![SizeClass {
                diameter_m: *diameter_m,
                mass_fraction: 1.0,
            }])
        }
        SizeDistributionEntry::Classes {
            diameter_m,
            mass_fraction,
            scale,
        } => {
            positive(&format!("{dpath}.scale"), *scale)?;
            if diameter_m.len() != mass_fraction.len() {
                return Err(SandfishError::invalid(
                    format!("{dpath}.mass_fraction"),
                    format!(
                        "{} values for {} diameters",
                        mass_fraction.len(),
                        diameter_m.len()
                    ),
                    "one mass fraction per diameter",
                ));
            }
            let pairs: Vec<(f64, f64)> = diameter_m
                .iter()
                .cloned()
                .zip(mass_fraction.iter().cloned())
                .collect();
            SizeDistribution::from_pairs(&pairs).and_then(|d| d.with_diameters_scaled(*scale))
        }
    }
    .map_err(|e| at(&dpath, e))?;
    let target = match (f.count, f.mass_kg, f.packing_fraction) {
        (Some(n), None, None) if (1..=100_000_000).contains(&n) => FillTarget::Count(n as usize),
        (Some(n), None, None) => {
            return Err(SandfishError::invalid(
                format!("{path}.count"),
                n,
                "1 ..= 100000000",
            ));
        }
        (None, Some(m), None) => FillTarget::Mass {
            total_kg: positive(&format!("{path}.mass_kg"), m)?,
            density_kg_m3: material.density_kg_m3,
        },
        (None, None, Some(phi)) => {
            if !(phi > 0.0 && phi < 0.74) {
                return Err(SandfishError::invalid(
                    format!("{path}.packing_fraction"),
                    phi,
                    "in (0, 0.74) (0.74: densest sphere packing)",
                ));
            }
            FillTarget::PackingFraction(phi)
        }
        _ => {
            return Err(SandfishError::invalid(
                path,
                "several or none of count, mass_kg, packing_fraction",
                "exactly one of count, mass_kg or packing_fraction",
            ));
        }
    };
    check_fill_request(path, &distribution, &region, target)?;
    let attempts = f.max_attempts_per_particle.unwrap_or(10_000);
    if !(1..=1_000_000).contains(&attempts) {
        return Err(SandfishError::invalid(
            format!("{path}.max_attempts_per_particle"),
            attempts,
            "1 ..= 1000000",
        ));
    }
    let packing = fill_region(&FillSpec {
        distribution,
        region,
        target,
        seed: f.seed,
        max_attempts_per_particle: attempts as usize,
    })
    .map_err(|e| at(path, e))?;
    let v = v3(f.velocity_m_s);
    Ok(packing
        .sphere_specs(material_index)
        .into_iter()
        .map(|s| s.with_velocity(v))
        .collect())
}

/// Largest number of particles one factory may generate.
const MAX_FACTORY_PARTICLES: f64 = 1e8;

/// Refuses a fill that cannot fit before trying it: a solid volume above the densest packing
/// of the region (φ = 0.74) or more than [`MAX_FACTORY_PARTICLES`] particles.
fn check_fill_request(
    path: &str,
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> Result<()> {
    let classes = distribution.classes();
    let volumes: Vec<f64> = classes
        .iter()
        .map(|c| crate::engine::factory::sphere_volume_m3(c.diameter_m))
        .collect();
    let (particles, solid_m3) = match target {
        FillTarget::Count(n) => {
            let mean: f64 = distribution
                .number_fractions()
                .iter()
                .zip(&volumes)
                .map(|(p, v)| p * v)
                .sum();
            (n as f64, n as f64 * mean)
        }
        FillTarget::Mass {
            total_kg,
            density_kg_m3,
        } => {
            let solid = total_kg / density_kg_m3;
            let per_volume: f64 = classes
                .iter()
                .zip(&volumes)
                .map(|(c, v)| c.mass_fraction / v)
                .sum();
            (solid * per_volume, solid)
        }
        FillTarget::PackingFraction(phi) => {
            let solid = phi * region.volume_m3();
            let per_volume: f64 = classes
                .iter()
                .zip(&volumes)
                .map(|(c, v)| c.mass_fraction / v)
                .sum();
            (solid * per_volume, solid)
        }
    };
    let capacity = 0.74 * region.volume_m3();
    // NaN (e.g. 0/0 volumes) must be refused too, hence `is_nan() ||`.
    if solid_m3.is_nan() || solid_m3 > capacity {
        return Err(SandfishError::invalid(
            path,
            format!("solid volume {solid_m3:.4e} m^3"),
            format!("at most 0.74 x the region volume = {capacity:.4e} m^3"),
        ));
    }
    if particles.is_nan() || particles > MAX_FACTORY_PARTICLES {
        return Err(SandfishError::invalid(
            path,
            format!("{particles:.4e} particles"),
            format!("at most {MAX_FACTORY_PARTICLES:e} particles per factory"),
        ));
    }
    Ok(())
}

fn placed(path: &str, mut mesh: TriangleMesh, p: &Placement) -> Result<TriangleMesh> {
    finite3(&format!("{path}.placement.offset_m"), p.offset_m)?;
    match (p.axis, p.angle_deg) {
        (Some(axis), Some(angle)) => {
            finite3(&format!("{path}.placement.axis"), axis)?;
            if !angle.is_finite() {
                return Err(SandfishError::invalid(
                    format!("{path}.placement.angle_deg"),
                    angle,
                    "finite",
                ));
            }
            let axis = Unit::try_new(v3(axis), 1e-300).ok_or_else(|| {
                SandfishError::invalid(
                    format!("{path}.placement.axis"),
                    format!("{axis:?}"),
                    "a non-zero vector",
                )
            })?;
            mesh.transform(
                &Rotation3::from_axis_angle(&axis, angle.to_radians()),
                &v3(p.offset_m),
            );
        }
        (None, None) => mesh.translate(&v3(p.offset_m)),
        _ => {
            return Err(SandfishError::invalid(
                format!("{path}.placement"),
                "axis without angle_deg or angle_deg without axis",
                "both axis and angle_deg, or neither",
            ));
        }
    }
    Ok(mesh)
}

/// Rigid motion of a wall and the body-frame deformation of a mesh.
fn motions(path: &str, m: &Option<MotionEntry>, mesh: bool) -> Result<(WallMotion, Motion)> {
    let mpath = format!("{path}.motion");
    let rest = WallMotion::at_rest();
    Ok(match m {
        None => (rest, Motion::Fixed),
        Some(MotionEntry::Translation { velocity_m_s }) => {
            finite3(&format!("{mpath}.velocity_m_s"), *velocity_m_s)?;
            (
                WallMotion {
                    velocity: v3(*velocity_m_s),
                    ..rest
                },
                Motion::Fixed,
            )
        }
        Some(MotionEntry::Rotation {
            angular_velocity_rad_s,
            pivot_m,
            velocity_m_s,
        }) => {
            finite3(
                &format!("{mpath}.angular_velocity_rad_s"),
                *angular_velocity_rad_s,
            )?;
            finite3(&format!("{mpath}.pivot_m"), *pivot_m)?;
            finite3(&format!("{mpath}.velocity_m_s"), *velocity_m_s)?;
            (
                WallMotion {
                    velocity: v3(*velocity_m_s),
                    angular_velocity: v3(*angular_velocity_rad_s),
                    pivot: v3(*pivot_m),
                },
                Motion::Fixed,
            )
        }
        Some(MotionEntry::TravellingWave {
            amplitude_m,
            wavelength_m,
            wave_speed_m_s,
            advance_speed_m_s,
        }) => {
            if !mesh {
                return Err(SandfishError::invalid(
                    format!("{mpath}.kind"),
                    "travelling_wave",
                    "translation or rotation for a plane (travelling_wave deforms mesh shapes)",
                ));
            }
            let motion = Motion::TravellingWave(TravellingWave {
                amplitude_m: *amplitude_m,
                wavelength_m: *wavelength_m,
                wave_speed_m_s: *wave_speed_m_s,
                advance_speed_m_s: *advance_speed_m_s,
                ramp_s: 0.0,
            });
            motion.validate().map_err(|e| at(path, e))?;
            (rest, motion)
        }
    })
}

fn build_wall(
    path: &str,
    g: &GeometryEntry,
    base_dir: &Path,
    material_index: &dyn Fn(&str, &str) -> Result<usize>,
    stl_bytes: &mut Vec<u8>,
) -> Result<Wall> {
    let mat = |name: &str| material_index(&format!("{path}.material"), name);
    let mesh_wall = |mesh: TriangleMesh,
                     placement: &Placement,
                     motion: &Option<MotionEntry>,
                     material: usize|
     -> Result<Wall> {
        let mesh = placed(path, mesh, placement)?;
        let (rigid, deformation) = motions(path, motion, true)?;
        let shape = WallShape::mesh(mesh, deformation).map_err(|e| at(path, e))?;
        Ok(Wall::new(shape, material).with_motion(rigid))
    };
    let named = |shape: NamedShape| shape.generate().map_err(|e| at(path, e));
    match g {
        GeometryEntry::Plane {
            material,
            point_m,
            normal,
            half_extent_m,
            u_axis,
            motion,
        } => {
            let m = mat(material)?;
            finite3(&format!("{path}.point_m"), *point_m)?;
            let shape = match (half_extent_m, u_axis) {
                (None, None) => WallShape::plane(v3(*point_m), v3(*normal)),
                (Some([hu, hv]), Some(u)) => {
                    WallShape::rectangle(v3(*point_m), v3(*normal), v3(*u), *hu, *hv)
                }
                _ => {
                    return Err(SandfishError::invalid(
                        format!("{path}.half_extent_m"),
                        "half_extent_m without u_axis or u_axis without half_extent_m",
                        "both (a rectangle) or neither (an infinite plane)",
                    ));
                }
            }
            .map_err(|e| match e {
                SandfishError::InvalidParameter {
                    field,
                    value,
                    allowed,
                } => SandfishError::invalid(
                    format!("{path}.{}", field.trim_start_matches("wall.")),
                    value,
                    allowed,
                ),
                other => other,
            })?;
            let (rigid, _) = motions(path, motion, false)?;
            Ok(Wall::new(shape, m).with_motion(rigid))
        }
        GeometryEntry::Wedge {
            material,
            alpha_deg,
            placement,
            motion,
        } => {
            if !(*alpha_deg >= 20.0 && *alpha_deg <= 90.0) {
                return Err(SandfishError::invalid(
                    format!("{path}.alpha_deg"),
                    alpha_deg,
                    "in [20, 90] degrees",
                ));
            }
            let mesh = named(NamedShape::Wedge {
                alpha_deg: *alpha_deg,
            })?;
            mesh_wall(mesh, placement, motion, mat(material)?)
        }
        GeometryEntry::SerratedWedge {
            material,
            variant,
            placement,
            motion,
        } => {
            let mut chars = variant.chars();
            let letter = match (chars.next(), chars.next()) {
                (Some(c), None) if ('a'..='h').contains(&c) => c,
                _ => {
                    return Err(SandfishError::invalid(
                        format!("{path}.variant"),
                        format!("\"{variant}\""),
                        "one letter a-h (Figure 11)",
                    ));
                }
            };
            let mesh = named(NamedShape::Serrated { variant: letter })?;
            mesh_wall(mesh, placement, motion, mat(material)?)
        }
        GeometryEntry::SandfishBody {
            material,
            placement,
            motion,
        } => mesh_wall(
            named(NamedShape::SandfishBody)?,
            placement,
            motion,
            mat(material)?,
        ),
        GeometryEntry::Cylinder {
            material,
            placement,
            motion,
        } => mesh_wall(
            named(NamedShape::Cylinder)?,
            placement,
            motion,
            mat(material)?,
        ),
        GeometryEntry::Bin {
            material,
            placement,
        } => mesh_wall(named(NamedShape::Bin)?, placement, &None, mat(material)?),
        GeometryEntry::Stl {
            material,
            path: file,
            unit,
            placement,
            motion,
        } => {
            let scale = metres_per_unit(unit).map_err(|e| at(&format!("{path}.unit"), strip(e)))?;
            let full: PathBuf = base_dir.join(file);
            let bytes = std::fs::read(&full).map_err(|e| {
                SandfishError::invalid(
                    format!("{path}.path"),
                    format!("\"{}\"", full.display()),
                    format!("a readable STL file ({e})"),
                )
            })?;
            stl_bytes.extend_from_slice(&bytes);
            let mesh = parse_stl(&full.display().to_string(), &bytes, scale)?;
            mesh_wall(mesh, placement, motion, mat(material)?)
        }
    }
}

/// Drops the field of an `InvalidParameter` so [`at`] can put the scenario path in its place.
fn strip(e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter { value, allowed, .. } => SandfishError::InvalidParameter {
            field: String::new(),
            value,
            allowed,
        },
        other => other,
    }
}
