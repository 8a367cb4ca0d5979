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

mod bed;
mod bed_file;
mod lammps_data;

use std::path::PathBuf;
use std::time::Instant;

use crate::engine::contact::rolling::RollingResistance;
use crate::engine::contact::twisting::TwistingResistance;
use crate::engine::error::{Result, SandfishError};
use bed::{box_world, settle_base_bed, tile_bed, tiling};
pub use bed::{table9_soil, table9_steel};
use bed_file::cached_base_bed;
use lammps_data::write_lammps_data;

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
            let mut world = box_world(&spheres, [lx, ly, 2.0 * base.height], jkr, None, config)?;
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
