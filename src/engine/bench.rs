//! `sandfish bench`: cost per particle-step of [`World::step`] on a settled bed of 1, 2 and 3 mm
//! soil spheres (mass fractions 8.65 / 34.09 / 57.26 %, Table 9 parameters) in a steel box, with
//! JKR off and on. Results and analysis: `docs/performance.md`.
//!
//! The bed is built once at [`BASE_PARTICLES`] spheres — size classes in interleaved simple-cubic
//! layers with a small random jitter, poured into a box whose bed comes out about as high as it
//! is wide ([`BED_ASPECT`]), and run with reduced friction ([`SETTLE_FRICTION`]) until the mean
//! speed is below [`SETTLED_SPEED`] — and larger beds tile
//! that settled bed side by side, alternate tiles mirrored (same depth, so the cost per particle
//! is comparable across N), relax briefly, then are timed.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::Vector3;

use crate::engine::contact::CohesionModel;
use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::error::{Result, SandfishError};
use crate::engine::io::write_atomically;
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::rng::SplitMix64;
use crate::engine::timestep::rayleigh_time_step;
use crate::engine::walls::{Wall, WallShape};
use crate::engine::world::{World, WorldBuilder};

/// Spheres in the settled base bed that larger beds tile.
pub const BASE_PARTICLES: usize = 2000;

/// Mean particle speed (m/s) below which the base bed counts as settled.
pub const SETTLED_SPEED: f64 = 0.005;

/// Height of the settled base bed over its width (the box is square in plan).
pub const BED_ASPECT: f64 = 1.0;

/// Sliding and rolling friction (μ_s, μ_r) of both pairs while the base bed settles; Table 9's
/// values are restored before timing (see `docs/performance.md`, "The bed").
pub const SETTLE_FRICTION: (f64, f64) = (0.1, 0.0);

/// Diameters (m) and mass fractions of the paper's size distribution (§2.3).
pub const SIZE_CLASSES: [(f64, f64); 3] = [(0.001, 0.0865), (0.002, 0.3409), (0.003, 0.5726)];

/// Table 9 surface energy used when JKR is on (J/m²).
pub const JKR_SURFACE_ENERGY: f64 = 4.0;

/// Benchmark settings.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    /// Bed sizes to time; each a multiple of [`BASE_PARTICLES`].
    pub particle_counts: Vec<usize>,
    /// Cohesion settings to time: false = JKR off (γ = 0), true = JKR on (γ = 4 J/m²).
    pub jkr: Vec<bool>,
    /// Least steps per timed chunk (more for small beds: at least 2e6 particle-steps).
    pub timed_steps: u64,
    /// Timed chunks per case; the fastest is reported.
    pub chunks: u64,
    /// Untimed steps after tiling, before timing.
    pub relax_steps: u64,
    /// Seed of the lattice jitter.
    pub seed: u64,
    /// Verlet skin as a fraction of the smallest radius (None: the world's default).
    pub skin_fraction: Option<f64>,
    /// Whether particle slots are sorted by cell at each rebuild.
    pub sort_by_cell: bool,
    /// Time exactly `timed_steps` per chunk (no 2e6 particle-step minimum): for instruction
    /// counting under callgrind.
    pub exact_steps: bool,
    /// Settled base-bed cache: read if it exists, else written after settling (CSV of
    /// `x_m,y_m,z_m,radius_m`, one line per sphere, full precision), one file per JKR setting
    /// (`<stem>_jkr_on.csv`, `<stem>_jkr_off.csv`).
    pub base_bed_file: Option<PathBuf>,
    /// Directory to write each case's bed, as timed (after relaxing), as a LAMMPS data file
    /// `bed_<N>_jkr_<on|off>.data` (atom_style sphere, SI units).
    pub export_lammps: Option<PathBuf>,
    /// Rolling-resistance form of the timed beds (the base bed settles with the default).
    pub rolling_resistance: RollingResistance,
    /// Twisting resistance of the timed beds (the base bed settles without).
    pub twisting_resistance: TwistingResistance,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            particle_counts: vec![2_000, 20_000, 200_000],
            jkr: vec![false, true],
            timed_steps: 100,
            chunks: 5,
            relax_steps: 500,
            seed: 1,
            skin_fraction: None,
            sort_by_cell: true,
            exact_steps: false,
            base_bed_file: None,
            export_lammps: None,
            rolling_resistance: RollingResistance::Constraint,
            twisting_resistance: TwistingResistance::None,
        }
    }
}

/// One timed case.
#[derive(Debug, Clone)]
pub struct BenchResult {
    /// Number of spheres.
    pub particles: usize,
    /// Whether JKR was on.
    pub jkr: bool,
    /// CPU microseconds per particle per step, fastest chunk (wall clock where CPU time is
    /// unavailable).
    pub us_per_particle_step: f64,
    /// Wall-clock microseconds per particle per step (includes time the OS gave to others).
    pub wall_us_per_particle_step: f64,
    /// Particle–particle contacts per particle, 2 C / N (the coordination number).
    pub contacts_per_particle: f64,
    /// Particle–wall contacts per particle.
    pub wall_contacts_per_particle: f64,
    /// Candidate pairs in the Verlet lists per particle.
    pub candidates_per_particle: f64,
    /// Mean steps between neighbour-list rebuilds during the timed run.
    pub steps_per_rebuild: f64,
    /// Time step (s).
    pub time_step: f64,
    /// Steps the base bed took to settle.
    pub settle_steps: u64,
}

/// Table 9 soil: G = 20 MPa, ν = 0.4, ρ = 2100 kg/m³.
pub fn table9_soil() -> Material {
    // Constants inside Material::new's valid ranges.
    Material::new(20e6, 0.4, 2100.0).expect("Table 9 soil is valid")
}

/// Table 9 65Mn steel: G = 79 GPa, ν = 0.3, ρ = 7850 kg/m³.
pub fn table9_steel() -> Material {
    Material::new(79e9, 0.3, 7850.0).expect("Table 9 steel is valid")
}

/// Table 9 pairs (particle–particle, particle–steel); `friction` overrides (μ_s, μ_r) of both.
fn pairs(jkr: bool, friction: Option<(f64, f64)>) -> (InteractionPair, InteractionPair) {
    let (gamma, model) = if jkr {
        (JKR_SURFACE_ENERGY, CohesionModel::JkrEdem)
    } else {
        (0.0, CohesionModel::None)
    };
    // Table 9: particle–particle e 0.187, μs 0.54, μr 0.462; particle–steel e 0.355, μs 0.7, μr 0.5.
    let (pp, pw) = friction.map_or(((0.54, 0.462), (0.7, 0.5)), |f| (f, f));
    // The overrides are the constants above, all finite and >= 0.
    let soil = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: pp.0,
        rolling_friction: pp.1,
        surface_energy_j_m2: gamma,
        cohesion: model,
        ..PairFields::default()
    })
    .expect("Table 9 pair");
    let steel = InteractionPair::new(PairFields {
        restitution: 0.355,
        static_friction: pw.0,
        rolling_friction: pw.1,
        surface_energy_j_m2: gamma,
        cohesion: model,
        ..PairFields::default()
    })
    .expect("Table 9 pair");
    (soil, steel)
}

/// A settled bed: sphere centres and radii, and the box footprint (m).
#[derive(Debug, Clone)]
struct Bed {
    spheres: Vec<(Vector3<f64>, f64)>,
    width: f64,
    height: f64,
    settle_steps: u64,
}

/// Radii drawn from the mass fractions: number fractions ∝ w_k / d_k³.
fn draw_radii(n: usize, rng: &mut SplitMix64) -> Vec<f64> {
    let weights: Vec<f64> = SIZE_CLASSES.iter().map(|(d, w)| w / d.powi(3)).collect();
    let total: f64 = weights.iter().sum();
    (0..n)
        .map(|_| {
            let mut u = rng.next_f64() * total;
            for (k, w) in weights.iter().enumerate() {
                if u < *w {
                    return 0.5 * SIZE_CLASSES[k].0;
                }
                u -= w;
            }
            0.5 * SIZE_CLASSES[2].0
        })
        .collect()
}

/// Places spheres in loose square layers (in-plane spacing 1.5 d, layer spacing 1.04 d), one
/// size class per layer, choosing for each layer the class with the largest remaining share so
/// that the classes interleave; in-plane jitter ±0.2 d and a random offset per layer, so that
/// the spheres fall into each other's hollows instead of standing in columns (with the high
/// rolling friction of Table 9, a simple-cubic stack would stand).
fn layered_lattice(radii: &[f64], width: f64, rng: &mut SplitMix64) -> Vec<(Vector3<f64>, f64)> {
    let mut by_class: Vec<Vec<f64>> = vec![Vec::new(); SIZE_CLASSES.len()];
    for &r in radii {
        let k = SIZE_CLASSES
            .iter()
            .position(|(d, _)| (0.5 * d - r).abs() < 1e-12)
            .unwrap_or(0);
        by_class[k].push(r);
    }
    let totals: Vec<usize> = by_class.iter().map(Vec::len).collect();
    let mut placed = Vec::with_capacity(radii.len());
    let mut z = 0.0;
    while let Some(k) = (0..by_class.len())
        .filter(|&k| !by_class[k].is_empty())
        .max_by(|&a, &b| {
            let share = |k: usize| by_class[k].len() as f64 / totals[k] as f64;
            share(a).total_cmp(&share(b)).then(b.cmp(&a))
        })
    {
        let d = SIZE_CLASSES[k].0;
        let spacing = 1.5 * d;
        let per_row = ((width - 0.5 * d) / spacing).floor().max(1.0) as usize;
        let offset = [rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.5)]
            .map(|o| o * (width - per_row as f64 * spacing));
        for i in 0..per_row * per_row {
            let Some(r) = by_class[k].pop() else { break };
            let jitter = |rng: &mut SplitMix64| rng.uniform(-0.2, 0.2) * d;
            let x = offset[0] + 0.5 * spacing + (i % per_row) as f64 * spacing + jitter(rng);
            let y = offset[1] + 0.5 * spacing + (i / per_row) as f64 * spacing + jitter(rng);
            placed.push((Vector3::new(x, y, z + 0.52 * d), r));
        }
        z += 1.04 * d;
    }
    placed
}

/// A world of `spheres` at rest in a steel box of footprint `lx` × `ly` (open top).
fn box_world(
    spheres: &[(Vector3<f64>, f64)],
    lx: f64,
    ly: f64,
    height: f64,
    jkr: bool,
    friction: Option<(f64, f64)>,
    config: &BenchConfig,
) -> Result<World> {
    let mut b = WorldBuilder::new();
    if let Some(f) = config.skin_fraction {
        b.skin(f * 0.5 * SIZE_CLASSES[0].0);
    }
    b.sort_by_cell(config.sort_by_cell);
    let soil = b.add_material(table9_soil());
    let steel = b.add_material(table9_steel());
    let (pp, pw) = pairs(jkr, friction);
    b.set_interaction(soil, soil, pp);
    b.set_interaction(soil, steel, pw);
    for &(x, r) in spheres {
        b.add_sphere(SphereSpec::at_rest(x, r, soil));
    }
    let planes = [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(lx, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, ly, 0.0), -Vector3::y()),
    ];
    for (point, normal) in planes {
        b.add_wall(Wall::new(WallShape::plane(point, normal)?, steel));
    }
    let r_min = 0.5 * SIZE_CLASSES[0].0;
    // The paper's step: 10 % of the Rayleigh step of the smallest sphere.
    let dt = 0.1 * rayleigh_time_step(r_min, &table9_soil());
    let margin = 0.01;
    b.time_step(dt)
        .rolling_resistance(config.rolling_resistance)
        .twisting_resistance(config.twisting_resistance)
        .gravity(Vector3::new(0.0, 0.0, -9.81))
        .max_impact_velocity(2.0)
        .domain(
            Vector3::new(-margin, -margin, -margin),
            Vector3::new(lx + margin, ly + margin, height + margin),
        );
    b.build()
}

/// Mean speed of the particles (m/s).
fn mean_speed(world: &World) -> f64 {
    let p = world.particles();
    p.velocity.iter().map(|v| v.norm()).sum::<f64>() / p.len().max(1) as f64
}

/// Width (m) of the square base box for spheres of `radii`: settled solid fraction ≈ 0.6 and
/// height = [`BED_ASPECT`] × width, so width³ = V_s / (0.6 · aspect).
fn base_width(radii: &[f64]) -> f64 {
    let solid: f64 = radii
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    (solid / (0.6 * BED_ASPECT)).cbrt()
}

/// Pours and settles the base bed with [`SETTLE_FRICTION`], so that it packs densely (a
/// frictional pour with Table 9's high rolling friction arches and stays loose).
fn settle_base_bed(jkr: bool, seed: u64) -> Result<Bed> {
    let mut rng = SplitMix64::new(seed);
    let radii = draw_radii(BASE_PARTICLES, &mut rng);
    let width = base_width(&radii);
    let spheres = layered_lattice(&radii, width, &mut rng);
    let top = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    let mut world = box_world(
        &spheres,
        width,
        width,
        top,
        jkr,
        Some(SETTLE_FRICTION),
        &BenchConfig::default(),
    )?;
    let max_steps = 200_000;
    while world.step_count() < max_steps {
        world.run(1000)?;
        if mean_speed(&world) < SETTLED_SPEED {
            break;
        }
    }
    let p = world.particles();
    let spheres: Vec<(Vector3<f64>, f64)> = (0..p.len() as u32)
        .map(|id| {
            let s = p.slot_of(id).expect("every id has a slot");
            (p.position[s], p.radius[s])
        })
        .collect();
    let height = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    Ok(Bed {
        spheres,
        width,
        height,
        settle_steps: world.step_count(),
    })
}

/// The settled base bed from `<stem>_jkr_<on|off>.csv` if present, else settled and written there.
fn cached_base_bed(stem: &Path, jkr: bool, seed: u64) -> Result<Bed> {
    let path = PathBuf::from(format!(
        "{}_jkr_{}.csv",
        stem.display(),
        if jkr { "on" } else { "off" }
    ));
    match std::fs::read_to_string(&path) {
        Ok(text) => bed_from_csv(&text, &path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let bed = settle_base_bed(jkr, seed)?;
            write_atomically(&path, bed_to_csv(&bed).as_bytes())?;
            Ok(bed)
        }
        Err(e) => Err(SandfishError::io(&path, e)),
    }
}

/// The base-bed cache format: `# width_m <w>`, a header, then `x_m,y_m,z_m,radius_m` rows.
fn bed_to_csv(bed: &Bed) -> String {
    let mut csv = format!("# width_m {}\nx_m,y_m,z_m,radius_m\n", bed.width);
    for (x, r) in &bed.spheres {
        // `{}` prints the shortest representation that reads back to the same f64.
        let _ = writeln!(csv, "{},{},{},{}", x.x, x.y, x.z, r);
    }
    csv
}

/// Parses [`bed_to_csv`]'s format; `path` names the file in errors.
fn bed_from_csv(text: &str, path: &Path) -> Result<Bed> {
    let mut lines = text.lines();
    let width: f64 = lines
        .next()
        .and_then(|l| l.strip_prefix("# width_m "))
        .and_then(|w| w.parse().ok())
        .ok_or_else(|| format_error(path, 1, "expected '# width_m <value>'"))?;
    let mut spheres = Vec::new();
    for (line_no, line) in lines.skip(1).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(str::parse::<f64>)
            .collect::<std::result::Result<_, _>>()
            .map_err(|e: std::num::ParseFloatError| {
                format_error(path, line_no + 3, &e.to_string())
            })?;
        if v.len() != 4 {
            return Err(format_error(path, line_no + 3, "expected 4 fields"));
        }
        spheres.push((Vector3::new(v[0], v[1], v[2]), v[3]));
    }
    let height = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    Ok(Bed {
        width,
        spheres,
        height,
        settle_steps: 0,
    })
}

fn format_error(path: &Path, line: usize, message: &str) -> SandfishError {
    SandfishError::Format {
        path: path.display().to_string(),
        message: format!("line {line}: {message}"),
    }
}

/// Writes the world's spheres as a LAMMPS data file (atom_style sphere, units si): box
/// [−1 cm, l + 1 cm] laterally and [−1 cm, height + 1 cm] vertically, one atom type, ids 1..N in
/// sandfish id order, with velocities and angular velocities.
fn write_lammps_data(path: &Path, world: &World, lx: f64, ly: f64, height: f64) -> Result<()> {
    let p = world.particles();
    let margin = 0.01;
    let mut s = String::new();
    let _ = writeln!(s, "sandfish bench bed ({} spheres)\n", p.len());
    let _ = writeln!(s, "{} atoms\n1 atom types\n", p.len());
    let _ = writeln!(s, "{} {} xlo xhi", -margin, lx + margin);
    let _ = writeln!(s, "{} {} ylo yhi", -margin, ly + margin);
    let _ = writeln!(s, "{} {} zlo zhi\n", -margin, height + margin);
    let _ = writeln!(s, "Atoms # sphere\n");
    let slots: Vec<usize> = (0..p.len() as u32)
        .map(|id| p.slot_of(id).expect("every id has a slot"))
        .collect();
    for (id, &k) in slots.iter().enumerate() {
        let (x, r) = (p.position[k], p.radius[k]);
        let density = p.mass[k] / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
        let _ = writeln!(
            s,
            "{} 1 {} {} {} {} {}",
            id + 1,
            2.0 * r,
            density,
            x.x,
            x.y,
            x.z
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (id, &k) in slots.iter().enumerate() {
        let (v, w) = (p.velocity[k], p.angular_velocity[k]);
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {}",
            id + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    write_atomically(path, s.as_bytes())
}

/// Tiles per side for `tiles` copies: nx the largest divisor of `tiles` not above √tiles.
fn tiling(tiles: usize) -> (usize, usize) {
    let ny = (1..=tiles)
        .filter(|d| tiles.is_multiple_of(*d) && d * d <= tiles)
        .max()
        .unwrap_or(1);
    (tiles / ny, ny)
}

/// `nx` × `ny` copies of the base bed side by side. Odd tiles are mirrored (x → w − x,
/// y → w − y), so that a sphere that leaned on a side wall of the base box meets its own mirror
/// image across the tile boundary: with R* = r/2, E*_pp and overlap 2δ that pair contact carries
/// the same normal force as the wall contact did (E*_pw ≈ 2 E*_pp), and the interface keeps the
/// settled bed's force balance instead of opening and loosening (unmirrored tiles lost a third
/// of the contacts at 200 000: 2C/N 2.7 against 4.3).
fn tile_bed(base: &Bed, nx: usize, ny: usize) -> Vec<(Vector3<f64>, f64)> {
    let w = base.width;
    let fold = |c: f64, t: usize| {
        let local = if t % 2 == 1 { w - c } else { c };
        local + t as f64 * w
    };
    let mut spheres = Vec::with_capacity(base.spheres.len() * nx * ny);
    for tx in 0..nx {
        for ty in 0..ny {
            spheres.extend(
                base.spheres
                    .iter()
                    .map(|&(x, r)| (Vector3::new(fold(x.x, tx), fold(x.y, ty), x.z), r)),
            );
        }
    }
    spheres
}

/// Runs the benchmark; `report` receives each result as soon as it is measured.
pub fn run_bench(
    config: &BenchConfig,
    mut report: impl FnMut(&BenchResult),
) -> Result<Vec<BenchResult>> {
    for &n in &config.particle_counts {
        if n == 0 || !n.is_multiple_of(BASE_PARTICLES) {
            return Err(SandfishError::invalid(
                "bench.particles",
                n,
                format!("a positive multiple of {BASE_PARTICLES}"),
            ));
        }
    }
    let mut results = Vec::new();
    for &jkr in &config.jkr {
        let base = match &config.base_bed_file {
            Some(stem) => cached_base_bed(stem, jkr, config.seed)?,
            None => settle_base_bed(jkr, config.seed)?,
        };
        for &n in &config.particle_counts {
            let (nx, ny) = tiling(n / BASE_PARTICLES);
            let spheres = tile_bed(&base, nx, ny);
            let (lx, ly) = (nx as f64 * base.width, ny as f64 * base.width);
            let mut world = box_world(&spheres, lx, ly, 2.0 * base.height, jkr, None, config)?;
            world.run(config.relax_steps)?;
            if let Some(dir) = &config.export_lammps {
                let name = format!("bed_{n}_jkr_{}.data", if jkr { "on" } else { "off" });
                write_lammps_data(&dir.join(name), &world, lx, ly, 2.0 * base.height)?;
            }
            let builds = world.neighbour_builds();
            // Timed in chunks of ≥ 2e6 particle-steps (≈ 0.3 s, many 10 ms CPU ticks); the
            // fastest chunk is reported, the others having shared the machine with more load.
            let chunk = if config.exact_steps {
                config.timed_steps
            } else {
                config.timed_steps.max(2_000_000 / n as u64)
            };
            let (mut best_cpu, mut best_wall) = (f64::INFINITY, f64::INFINITY);
            for _ in 0..config.chunks.max(1) {
                let (wall0, cpu0) = (Instant::now(), process_cpu_seconds());
                world.run(chunk)?;
                let wall_s = wall0.elapsed().as_secs_f64();
                // CPU time when the OS reports it: on a shared machine wall time includes
                // waiting for the processor.
                let cpu_s = match (cpu0, process_cpu_seconds()) {
                    (Some(a), Some(b)) if b > a => b - a,
                    _ => wall_s,
                };
                best_cpu = best_cpu.min(cpu_s);
                best_wall = best_wall.min(wall_s);
            }
            let timed = chunk * config.chunks.max(1);
            let rebuilds = (world.neighbour_builds() - builds).max(1);
            let nf = n as f64;
            let result = BenchResult {
                particles: n,
                jkr,
                us_per_particle_step: best_cpu * 1e6 / (nf * chunk as f64),
                wall_us_per_particle_step: best_wall * 1e6 / (nf * chunk as f64),
                contacts_per_particle: 2.0 * world.particle_contact_count() as f64 / nf,
                wall_contacts_per_particle: world.wall_contact_count() as f64 / nf,
                candidates_per_particle: world.candidate_pairs() as f64 / nf,
                steps_per_rebuild: timed as f64 / rebuilds as f64,
                time_step: world.time_step(),
                settle_steps: base.settle_steps,
            };
            report(&result);
            results.push(result);
        }
    }
    Ok(results)
}

/// CPU time of this process (s), user + system, from `/proc/self/stat` (Linux; 10 ms ticks,
/// so timed runs should last seconds). `None` elsewhere.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    // USER_HZ is 100 on every Linux configuration in use.
    Some((utime + stime) / 100.0)
}

/// The specification's targets (µs per particle-step): JKR on ≤ 0.35, off ≤ 0.2.
pub fn target_us(jkr: bool) -> f64 {
    if jkr { 0.35 } else { 0.2 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilings() {
        assert_eq!(tiling(1), (1, 1));
        assert_eq!(tiling(10), (5, 2));
        assert_eq!(tiling(100), (10, 10));
    }

    fn two_sphere_bed() -> Bed {
        Bed {
            // One sphere leaning on the x = w wall (overlap 1 µm), one inside.
            spheres: vec![
                (Vector3::new(0.01 - 0.001 + 1e-6, 0.004, 0.001), 0.001),
                (Vector3::new(0.003, 0.002, 0.0005), 0.0005),
            ],
            width: 0.01,
            height: 0.002,
            settle_steps: 0,
        }
    }

    #[test]
    fn mirrored_tiles_turn_wall_contacts_into_pair_contacts() {
        let base = two_sphere_bed();
        let tiles = tile_bed(&base, 2, 1);
        assert_eq!(tiles.len(), 4);
        // The wall-leaning sphere and its mirror image face each other across x = w with twice
        // the wall overlap, at the same y and z (mirroring is exact up to one rounding of w − x).
        let (a, b) = (tiles[0].0, tiles[2].0);
        let overlap = 2.0 * 0.001 - (b - a).norm();
        assert!((overlap - 2e-6).abs() < 1e-15, "overlap {overlap}");
        assert_eq!((a.y, a.z), (b.y, b.z));
        // Every sphere stays inside the tiled box, up to the 1 µm it leaned into the wall.
        for (x, r) in &tiles {
            assert!(x.x - r >= -1e-6 && x.x + r <= 0.02 + 1e-6, "{x:?}");
        }
    }

    #[test]
    fn base_bed_cache_round_trips_bit_exactly() {
        let bed = two_sphere_bed();
        let back = bed_from_csv(&bed_to_csv(&bed), Path::new("t.csv")).unwrap();
        assert_eq!(back.spheres, bed.spheres);
        assert_eq!(back.width.to_bits(), bed.width.to_bits());
        let bad = bed_from_csv(
            "# width_m 0.01\nx_m,y_m,z_m,radius_m\n1,2,x,4\n",
            Path::new("t.csv"),
        );
        assert!(matches!(bad, Err(SandfishError::Format { .. })));
    }

    #[test]
    fn radii_follow_mass_fractions() {
        let mut rng = SplitMix64::new(5);
        let radii = draw_radii(200_000, &mut rng);
        let total: f64 = radii.iter().map(|r| r.powi(3)).sum();
        for (d, w) in SIZE_CLASSES {
            let share: f64 = radii
                .iter()
                .filter(|&&r| (r - 0.5 * d).abs() < 1e-12)
                .map(|r| r.powi(3))
                .sum::<f64>()
                / total;
            // Sampling error of a mass share from 2e5 draws dominated by the rare large
            // spheres (~28 000): relative ~1/√28000 ≈ 0.6 %, so 3 % of w is > 4σ.
            assert!(
                (share / w - 1.0).abs() < 0.03,
                "d {d}: share {share} vs {w}"
            );
        }
    }
}
