//! One tool in one settled bed (`docs/tools-in-soil.md` §2): the tool mesh is placed at its
//! start position in a copy of the bed, the grains it overlaps or encloses are removed (the
//! cavity closing and the tool's impulsive start are the start-up transient the stable window
//! excludes), then it moves at constant velocity (rigid tools) or by its own deformation (the
//! travelling wave) while the force on it and, optionally, its per-triangle forces are recorded
//! every step.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use super::finished_runs::FinishedRuns;
use super::soil_bin::{SettledBed, SoilModel};
use super::soil_bin_pour::{arr, bin_file};
use crate::engine::geometry::TriangleMesh;
use crate::engine::geometry::mesh_wall::MeshWall;
use crate::engine::geometry::motion::Motion;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::record::vtk::{DataArray, particles_vtk, triangle_mesh_vtk, write_vtk};
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::{
    GeometryEntry, GuardSection, MotionEntry, ParticleEntry, Placement,
};
use crate::engine::walls::WallShape;
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// How a tool moves and what is recorded.
#[derive(Debug, Clone)]
pub struct ToolRunSpec {
    /// Translation of the tool frame's origin to its start position (m).
    pub start_offset_m: Vector3<f64>,
    /// Constant rigid velocity (m/s); zero for a tool that only deforms.
    pub velocity_m_s: Vector3<f64>,
    /// Deformation in the tool frame ([`Motion::Fixed`] for rigid tools).
    pub deformation: Motion,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Largest overlap, as a fraction of the smaller radius, before the run stops.
    pub max_overlap_fraction: f64,
    /// Stable window [start, end] (s) over which per-triangle forces are averaged.
    pub window_s: (f64, f64),
    /// Sample per-triangle forces every `triangle_every` steps inside the window (0: never);
    /// their sum is always kept, each sampled row only with `keep_triangle_rows`.
    pub triangle_every: u64,
    pub keep_triangle_rows: bool,
    /// Write VTK snapshots (particles, tool mesh with pressure) every `interval_s` into `dir`.
    pub vtk: Option<VtkOutput>,
    /// Keep the finished run here, and read it back instead of running it again.
    pub finished: Option<FinishedRuns>,
}

/// VTK snapshot output of a run.
#[derive(Debug, Clone)]
pub struct VtkOutput {
    pub dir: PathBuf,
    pub prefix: String,
    pub interval_s: f64,
}

/// What one run recorded.
#[derive(Debug, Clone)]
pub struct ToolRunRecord {
    /// Time after each step (s).
    pub time_s: Vec<f64>,
    /// Force the soil exerts on the tool (N), each step.
    pub force_n: Vec<Vector3<f64>>,
    /// Sum over the sampled steps of each triangle's force on the tool (N), and the number of
    /// sampled steps.
    pub triangle_force_sum: Vec<Vector3<f64>>,
    pub triangle_samples: u64,
    /// Sampled rows of per-triangle forces (N), if kept.
    pub triangle_forces: Vec<Vec<Vector3<f64>>>,
    /// Time of each row of `triangle_forces` (s).
    pub triangle_times_s: Vec<f64>,
    /// Tool mesh in its start placement (tool frame + offset).
    pub start_mesh: TriangleMesh,
    /// Grains removed at the start (overlapping or inside the tool).
    pub removed_grains: usize,
    /// Grains in the run.
    pub grains: usize,
    pub steps: u64,
    pub time_step_s: f64,
}

/// Solid angle (sr) of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983):
/// tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
fn solid_angle(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> f64 {
    let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
    let num = a.dot(&b.cross(&c));
    let den = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
    2.0 * num.atan2(den)
}

/// Whether `x` lies inside the closed, outward-oriented `mesh` (winding number > ½).
pub fn inside_closed_mesh(mesh: &TriangleMesh, x: &Vector3<f64>) -> bool {
    let total: f64 = (0..mesh.triangles().len())
        .map(|t| {
            let [a, b, c] = mesh.triangle_vertices(t);
            solid_angle(a - x, b - x, c - x)
        })
        .sum();
    total > 2.0 * std::f64::consts::PI
}

fn check_window(spec: &ToolRunSpec) -> Result<()> {
    if !(spec.duration_s > 0.0
        && spec.window_s.0 < spec.window_s.1
        && spec.window_s.1 <= spec.duration_s + 1e-12)
    {
        return Err(SandfishError::invalid(
            "tool_run.window_s",
            format!("{:?} in a run of {} s", spec.window_s, spec.duration_s),
            "0 ≤ start < end ≤ duration",
        ));
    }
    Ok(())
}

/// The tool wall in its start placement, built in the tool frame then translated without
/// advancing its deformation clock (dt = 0), so a travelling wave keeps the phase of eq. (2) at
/// t = 0.
fn start_wall(tool: &TriangleMesh, spec: &ToolRunSpec) -> Result<MeshWall> {
    let mut mesh_wall = MeshWall::new(tool.clone(), spec.deformation)?;
    mesh_wall.advance(
        &Rotation3::identity(),
        &Vector3::zeros(),
        &spec.start_offset_m,
        0.0,
    );
    Ok(mesh_wall)
}

/// Which grains of `bed` stay: those the tool at its start neither overlaps nor encloses.
fn grains_kept(bed: &SettledBed, mesh_wall: &MeshWall) -> Vec<bool> {
    let start_mesh = mesh_wall.mesh();
    let mut probe = WallShape::Mesh(Box::new(mesh_wall.clone()));
    let (lo, hi) = start_mesh.bounding_box();
    let mut keep = vec![true; bed.positions.len()];
    for (i, (c, &r)) in bed.positions.iter().zip(&bed.radii_m).enumerate() {
        let near = (0..3).all(|a| c[a] > lo[a] - r && c[a] < hi[a] + r);
        if !near {
            continue;
        }
        let mut touches = false;
        probe.sphere_contacts(c, r, 0.0, &mut |_, s| touches |= s.overlap > 0.0);
        if touches || inside_closed_mesh(start_mesh, c) {
            keep[i] = false;
        }
    }
    keep
}

/// The scenario of a tool run: the bin's soil, steel, pairs, step and five planes
/// ([`bin_file`]), the kept grains of `bed` in bed order as explicit particles (with the
/// overlaps of their packing), and the tool mesh in its tool frame, placed at the spec's start
/// and moving at its velocity or by its deformation. The tool is the last wall.
fn tool_scenario(
    bed: &SettledBed,
    model: &SoilModel,
    spec: &ToolRunSpec,
    tool: &TriangleMesh,
    keep: &[bool],
    top_m: f64,
) -> Result<Scenario> {
    let mut file = bin_file(model, [bed.length_m, bed.width_m, top_m]);
    file.name = "tool_run".into();
    file.run.steps = Some((spec.duration_s / model.time_step_s).round().max(1.0) as u64);
    file.guards = GuardSection {
        max_overlap_fraction: spec.max_overlap_fraction,
        max_initial_overlap_fraction: spec.max_overlap_fraction,
        ..GuardSection::default()
    };
    file.particles = (0..bed.positions.len())
        .filter(|&i| keep[i])
        .map(|i| ParticleEntry {
            material: "soil".into(),
            radius_m: bed.radii_m[i],
            position_m: arr(bed.positions[i]),
            velocity_m_s: arr(bed.velocities[i]),
            angular_velocity_rad_s: arr(bed.angular_velocities[i]),
            fixed: false,
        })
        .collect();
    file.geometry.push(GeometryEntry::Mesh {
        material: "steel".into(),
        vertices_m: tool.vertices().iter().map(|&v| arr(v)).collect(),
        triangles: tool.triangles().to_vec(),
        placement: Placement {
            offset_m: arr(spec.start_offset_m),
            ..Placement::default()
        },
        motion: Some(tool_motion(spec)?),
    });
    Scenario::new(file, Path::new("."), "tool run scenario")
}

/// The tool's motion: its travelling wave, or for a rigid tool a translation at the spec's
/// velocity with the torque taken about its start position.
fn tool_motion(spec: &ToolRunSpec) -> Result<MotionEntry> {
    Ok(match spec.deformation {
        Motion::TravellingWave(w) => MotionEntry::TravellingWave {
            amplitude_m: w.amplitude_m,
            wavelength_m: w.wavelength_m,
            wave_speed_m_s: w.wave_speed_m_s,
            advance_speed_m_s: w.advance_speed_m_s,
            ramp_s: w.ramp_s,
        },
        Motion::Fixed => MotionEntry::Rotation {
            angular_velocity_rad_s: [0.0; 3],
            pivot_m: arr(spec.start_offset_m),
            velocity_m_s: arr(spec.velocity_m_s),
        },
        other => {
            return Err(SandfishError::invalid(
                "tool_run.deformation",
                format!("{other:?}"),
                "none (a rigid tool) or a travelling wave",
            ));
        }
    })
}

/// Records the force on the tool after step `step` (at time `t`) and, inside the window every
/// `triangle_every` steps, its per-triangle forces.
fn record_step(
    rec: &mut ToolRunRecord,
    world: &World,
    tool_wall: usize,
    spec: &ToolRunSpec,
    step: u64,
) {
    let t = world.time();
    let dt = rec.time_step_s;
    let wall = &world.walls()[tool_wall];
    rec.time_s.push(t);
    rec.force_n.push(wall.force);
    let in_window = t > spec.window_s.0 - 0.5 * dt && t <= spec.window_s.1 + 0.5 * dt;
    if spec.triangle_every > 0
        && step.is_multiple_of(spec.triangle_every)
        && in_window
        && let WallShape::Mesh(m) = &wall.shape
    {
        for (sum, f) in rec.triangle_force_sum.iter_mut().zip(m.triangle_forces()) {
            *sum += f;
        }
        rec.triangle_samples += 1;
        rec.triangle_times_s.push(t);
        if spec.keep_triangle_rows {
            rec.triangle_forces.push(m.triangle_forces().to_vec());
        }
    }
}

/// Run `tool` (in its tool frame) through `bed`; `progress(t, duration)` is called every 1 %.
pub fn run_tool(
    bed: &SettledBed,
    model: &SoilModel,
    tool: &TriangleMesh,
    spec: &ToolRunSpec,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<ToolRunRecord> {
    check_window(spec)?;
    let mesh_wall = start_wall(tool, spec)?;
    let start_mesh = mesh_wall.mesh().clone();
    let keep = grains_kept(bed, &mesh_wall);
    let top = bed.surface_z_m.max(start_mesh.bounding_box().1.z) + 0.02;
    let scenario = tool_scenario(bed, model, spec, tool, &keep, top)?;
    let removed_grains = keep.iter().filter(|k| !**k).count();
    let mut run = || {
        record_run(
            &scenario,
            spec,
            start_mesh.clone(),
            removed_grains,
            progress,
        )
    };
    let Some(store) = &spec.finished else {
        return run();
    };
    let recording = format!(
        "{:016x} {:?} {:?} {} {}",
        scenario.hash(),
        spec.duration_s,
        spec.window_s,
        spec.triangle_every,
        spec.keep_triangle_rows
    );
    let key = fnv1a_64(recording.as_bytes());
    store
        .simulation("tool", key, || run().map(RecordedFields::of))
        .map(|fields| fields.with_start_mesh(start_mesh.clone()))
}

/// What a tool run recorded, without the start mesh (which its spec regenerates): the part a
/// [`FinishedRuns`] folder keeps.
#[derive(Serialize, Deserialize)]
struct RecordedFields {
    time_s: Vec<f64>,
    force_n: Vec<Vector3<f64>>,
    triangle_force_sum: Vec<Vector3<f64>>,
    triangle_samples: u64,
    triangle_forces: Vec<Vec<Vector3<f64>>>,
    triangle_times_s: Vec<f64>,
    removed_grains: usize,
    grains: usize,
    steps: u64,
    time_step_s: f64,
}

impl RecordedFields {
    fn of(rec: ToolRunRecord) -> RecordedFields {
        RecordedFields {
            time_s: rec.time_s,
            force_n: rec.force_n,
            triangle_force_sum: rec.triangle_force_sum,
            triangle_samples: rec.triangle_samples,
            triangle_forces: rec.triangle_forces,
            triangle_times_s: rec.triangle_times_s,
            removed_grains: rec.removed_grains,
            grains: rec.grains,
            steps: rec.steps,
            time_step_s: rec.time_step_s,
        }
    }

    fn with_start_mesh(self, start_mesh: TriangleMesh) -> ToolRunRecord {
        ToolRunRecord {
            time_s: self.time_s,
            force_n: self.force_n,
            triangle_force_sum: self.triangle_force_sum,
            triangle_samples: self.triangle_samples,
            triangle_forces: self.triangle_forces,
            triangle_times_s: self.triangle_times_s,
            start_mesh,
            removed_grains: self.removed_grains,
            grains: self.grains,
            steps: self.steps,
            time_step_s: self.time_step_s,
        }
    }
}

/// Steps the tool run's world to the end of the spec's duration, recording the force on the
/// tool (the last wall) every step.
fn record_run(
    scenario: &Scenario,
    spec: &ToolRunSpec,
    start_mesh: TriangleMesh,
    removed_grains: usize,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<ToolRunRecord> {
    let mut world = scenario.build_world()?;
    let tool_wall = world.walls().len() - 1;
    let dt = world.time_step();
    let steps = (spec.duration_s / dt).round() as u64;
    let report_every = (steps / 100).max(1);
    let vtk_every = spec
        .vtk
        .as_ref()
        .map(|v| ((v.interval_s / dt).round() as u64).max(1));
    let mut rec = ToolRunRecord {
        time_s: Vec::with_capacity(steps as usize),
        force_n: Vec::with_capacity(steps as usize),
        triangle_force_sum: vec![Vector3::zeros(); start_mesh.triangles().len()],
        triangle_samples: 0,
        triangle_forces: Vec::new(),
        triangle_times_s: Vec::new(),
        start_mesh,
        removed_grains,
        grains: world.particles().len(),
        steps,
        time_step_s: dt,
    };
    for step in 1..=steps {
        world.step()?;
        record_step(&mut rec, &world, tool_wall, spec, step);
        if let (Some(v), Some(every)) = (&spec.vtk, vtk_every)
            && (step % every == 0 || step == 1)
        {
            write_snapshot(&world, tool_wall, v, step)?;
        }
        if step % report_every == 0 {
            progress(world.time(), spec.duration_s);
        }
    }
    Ok(rec)
}

/// Particles (velocity, force, radius) and the tool mesh with its per-triangle pressure.
fn write_snapshot(world: &World, tool_wall: usize, out: &VtkOutput, step: u64) -> Result<()> {
    std::fs::create_dir_all(&out.dir).map_err(|e| SandfishError::io(&out.dir, e))?;
    let p = world.particles();
    let title = format!("{} t = {:.6} s", out.prefix, world.time());
    let parts = particles_vtk(
        &title,
        &p.position,
        &p.radius,
        &[
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
        ],
    )?;
    write_vtk(
        &out.dir
            .join(format!("{}_particles_{step:07}.vtk", out.prefix)),
        &parts,
    )?;
    if let WallShape::Mesh(m) = &world.walls()[tool_wall].shape {
        let mesh = m.mesh();
        let pressure: Vec<f64> = (0..mesh.triangles().len())
            .map(|t| -m.triangle_forces()[t].dot(&mesh.normal(t)) / mesh.triangle_area(t))
            .collect();
        let tris: Vec<[usize; 3]> = mesh
            .triangles()
            .iter()
            .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
            .collect();
        let text = triangle_mesh_vtk(
            &title,
            mesh.vertices(),
            &tris,
            &[DataArray::Scalars("pressure_pa", &pressure)],
        )?;
        write_vtk(
            &out.dir.join(format!("{}_tool_{step:07}.vtk", out.prefix)),
            &text,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::geometry::shapes::wedge::{WedgeParams, wedge};

    #[test]
    fn winding_number_tells_inside_from_outside() {
        let w = wedge(&WedgeParams::with_angle_deg(40.0)).unwrap().mesh;
        // The tip is at x = 0 and the faces run back to −x; the wedge's centre line is z = 0.
        assert!(inside_closed_mesh(&w, &Vector3::new(-0.05, 0.0, 0.0)));
        assert!(!inside_closed_mesh(&w, &Vector3::new(0.01, 0.0, 0.0)));
        assert!(!inside_closed_mesh(&w, &Vector3::new(-0.05, 0.0, 0.05)));
    }
}
