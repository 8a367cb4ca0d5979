//! What walls feel: total force and torque per step, and per-triangle normal pressure and shear
//! stress averaged over time windows, written as CSV time series (streamed to a temporary file
//! and renamed into place when finished, so a reader never sees a half-written table).
//!
//! Sign conventions (derivation in `docs/geometry.md`, "Recording"): the force on the wall from a
//! contact is F_w = −F_i (Newton's third law); its torque about the reference point o is
//! (x_c − o) × F_w − τ_roll, where τ_roll is this contact's share of the rolling-resistance
//! torque on the particle (its reaction acts on the wall). Per triangle with outward unit normal n and area
//! A, the time-mean traction t̄ = ⟨ΣF_w⟩/A gives the normal pressure p = −t̄·n (positive when
//! particles push on the face) and the shear stress |t̄ − (t̄·n) n|.

use super::mesh::TriangleMesh;
use crate::engine::contact::ContactForce;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Accumulates one wall's load during a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallLoad {
    /// Total force on the wall (N).
    pub force: Vector3<f64>,
    /// Total torque on the wall about `reference_point` (N·m).
    pub torque: Vector3<f64>,
    /// Point torques are taken about (m).
    pub reference_point: Vector3<f64>,
}

impl WallLoad {
    /// An empty load about `reference_point`.
    pub fn new(reference_point: Vector3<f64>) -> Self {
        WallLoad {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            reference_point,
        }
    }

    /// Reset to zero at the start of a step (the reference point may move with the wall).
    pub fn clear(&mut self, reference_point: Vector3<f64>) {
        *self = WallLoad::new(reference_point);
    }

    /// Add the reaction of one contact. `particle_centre` + `branch_i` is the contact point;
    /// `rolling_on_particle` is the contact's share of the particle's rolling-resistance torque
    /// (the world splits a particle's torque over its contacts in proportion to their rolling
    /// capacities, [`ContactForce::rolling_capacity_on`]).
    pub fn add_contact(
        &mut self,
        particle_centre: &Vector3<f64>,
        branch_i: &Vector3<f64>,
        f: &ContactForce,
        rolling_on_particle: &Vector3<f64>,
    ) {
        let contact_point = particle_centre + branch_i;
        let force_on_wall = -f.force_on_i;
        self.force += force_on_wall;
        self.torque +=
            (contact_point - self.reference_point).cross(&force_on_wall) - rolling_on_particle;
    }
}

/// Streams rows to `<path>` via a temporary file, renamed into place by [`CsvStream::finish`];
/// a stream dropped unfinished (the run stopped with an error) removes its temporary file.
#[derive(Debug)]
pub struct CsvStream {
    path: PathBuf,
    tmp: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    finished: bool,
}

impl CsvStream {
    /// Create the stream and write the header line.
    pub fn create(path: &Path, header: &[&str]) -> Result<Self> {
        let tmp = crate::engine::io::temporary_path(path)?;
        let file = std::fs::File::create(&tmp).map_err(|e| SandfishError::io(&tmp, e))?;
        let mut s = CsvStream {
            path: path.to_path_buf(),
            tmp,
            out: std::io::BufWriter::new(file),
            finished: false,
        };
        s.write_line(&header.join(","))?;
        Ok(s)
    }

    /// Append one row of numbers (shortest round-trip formatting: read back bit-identical).
    pub fn write_row(&mut self, values: &[f64]) -> Result<()> {
        let mut line = String::with_capacity(24 * values.len());
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(&format!("{v:e}"));
        }
        self.write_line(&line)
    }

    fn write_line(&mut self, line: &str) -> Result<()> {
        writeln!(self.out, "{line}").map_err(|e| SandfishError::io(&self.tmp, e))
    }

    /// Flush and rename into place.
    pub fn finish(mut self) -> Result<()> {
        self.out
            .flush()
            .map_err(|e| SandfishError::io(&self.path, e))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| SandfishError::io(&self.path, e))?;
        self.finished = true;
        Ok(())
    }
}

impl Drop for CsvStream {
    fn drop(&mut self) {
        if !self.finished {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Column names of the wall force/torque time series.
pub const WALL_LOAD_HEADER: [&str; 7] = [
    "time_s",
    "force_x_n",
    "force_y_n",
    "force_z_n",
    "torque_x_n_m",
    "torque_y_n_m",
    "torque_z_n_m",
];

/// Writes one wall's force and torque every step.
#[derive(Debug)]
pub struct WallLoadSeries {
    stream: CsvStream,
}

impl WallLoadSeries {
    /// Open `path` for the series.
    pub fn create(path: &Path) -> Result<Self> {
        Ok(WallLoadSeries {
            stream: CsvStream::create(path, &WALL_LOAD_HEADER)?,
        })
    }
    /// Append the load at `time_s`.
    pub fn record(&mut self, time_s: f64, load: &WallLoad) -> Result<()> {
        let (f, t) = (load.force, load.torque);
        self.stream
            .write_row(&[time_s, f.x, f.y, f.z, t.x, t.y, t.z])
    }
    /// Finish the file.
    pub fn finish(self) -> Result<()> {
        self.stream.finish()
    }
}

/// Column names of the per-triangle pressure table (one row per triangle per window).
pub const TRIANGLE_STRESS_HEADER: [&str; 11] = [
    "window_start_s",
    "window_end_s",
    "triangle",
    "centroid_x_m",
    "centroid_y_m",
    "centroid_z_m",
    "normal_x",
    "normal_y",
    "normal_z",
    "normal_pressure_pa",
    "shear_stress_pa",
];

/// Per-triangle traction accumulated over a time window of whole steps.
#[derive(Debug, Clone)]
pub struct TriangleStress {
    force_sum: Vec<Vector3<f64>>,
    steps: u64,
    window_start_s: f64,
}

/// Time-mean normal pressure and shear stress of one triangle over a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleStressMean {
    /// Normal pressure p = −t̄·n (Pa), positive in compression.
    pub normal_pressure_pa: f64,
    /// Shear stress |t̄ − (t̄·n)n| (Pa).
    pub shear_stress_pa: f64,
}

impl TriangleStress {
    /// Accumulator for a mesh of `triangle_count` faces, window starting at `start_s`.
    pub fn new(triangle_count: usize, start_s: f64) -> Self {
        TriangleStress {
            force_sum: vec![Vector3::zeros(); triangle_count],
            steps: 0,
            window_start_s: start_s,
        }
    }
    /// Add a contact's force on the wall (N) to `triangle` this step.
    pub fn add(&mut self, triangle: u32, force_on_wall: &Vector3<f64>) {
        self.force_sum[triangle as usize] += force_on_wall;
    }
    /// Add a whole step's per-triangle forces on the wall (N), e.g.
    /// [`crate::engine::geometry::MeshWall::triangle_forces`], and close the step.
    pub fn add_step(&mut self, triangle_forces: &[Vector3<f64>]) {
        for (sum, f) in self.force_sum.iter_mut().zip(triangle_forces) {
            *sum += f;
        }
        self.steps += 1;
    }
    /// Close one step (each step counts once, with or without contacts).
    pub fn end_step(&mut self) {
        self.steps += 1;
    }
    /// Mean pressure and shear of every triangle over the window so far.
    pub fn means(&self, mesh: &TriangleMesh) -> Vec<TriangleStressMean> {
        let steps = self.steps.max(1) as f64;
        (0..self.force_sum.len())
            .map(|t| {
                let traction = self.force_sum[t] / (steps * mesh.triangle_area(t));
                let n = mesh.normal(t);
                let tn = traction.dot(&n);
                TriangleStressMean {
                    normal_pressure_pa: -tn,
                    shear_stress_pa: (traction - tn * n).norm(),
                }
            })
            .collect()
    }
    /// Write the window's rows to `out` and start a new window at `end_s`.
    pub fn flush_window(
        &mut self,
        mesh: &TriangleMesh,
        end_s: f64,
        out: &mut CsvStream,
    ) -> Result<()> {
        for (t, m) in self.means(mesh).iter().enumerate() {
            let [a, b, c] = mesh.triangle_vertices(t);
            let centroid = (a + b + c) / 3.0;
            let n = mesh.normal(t);
            out.write_row(&[
                self.window_start_s,
                end_s,
                t as f64,
                centroid.x,
                centroid.y,
                centroid.z,
                n.x,
                n.y,
                n.z,
                m.normal_pressure_pa,
                m.shear_stress_pa,
            ])?;
        }
        self.force_sum
            .iter_mut()
            .for_each(|f| *f = Vector3::zeros());
        self.steps = 0;
        self.window_start_s = end_s;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_load_reaction_and_torque() {
        let f = ContactForce {
            force_on_i: Vector3::new(1.0, 0.0, 10.0),
            torque_on_i: Vector3::new(0.0, -1e-3, 0.0),
            torque_on_j: Vector3::zeros(),
            normal_force: 10.0,
            rolling_load: 0.3,
            ..ContactForce::ZERO
        };
        let rolling = Vector3::new(0.0, 0.0, 2e-4);
        let centre = Vector3::new(0.5, 0.0, 1e-3);
        let branch = Vector3::new(0.0, 0.0, -1e-3);
        // branch × F = (0,0,−1e-3) × (1,0,10) = (0, −1e-3, 0); rolling torque (0,0,2e-4).
        let mut load = WallLoad::new(Vector3::zeros());
        load.add_contact(&centre, &branch, &f, &rolling);
        assert_eq!(load.force, Vector3::new(-1.0, 0.0, -10.0));
        // (x_c − o) × F_w = (0.5,0,0) × (−1,0,−10) = (0, 5, 0); minus rolling (0,0,2e-4).
        let expected = Vector3::new(0.0, 5.0, -2e-4);
        assert!((load.torque - expected).norm() < 1e-15);
    }
}

/// Records one `World` wall between steps: force and torque every step to `<stem>_load.csv`,
/// and for a mesh wall the per-triangle pressure and shear averaged over windows of
/// `window_s` to `<stem>_stress.csv`.
#[derive(Debug)]
pub struct WallRecorder {
    series: WallLoadSeries,
    stress: Option<(TriangleStress, CsvStream)>,
    window_s: f64,
    window_end_s: f64,
}

impl WallRecorder {
    /// Open the files in `dir` for `wall`, starting at `time_s`.
    pub fn create(
        dir: &Path,
        stem: &str,
        wall: &crate::engine::walls::Wall,
        time_s: f64,
        window_s: f64,
    ) -> Result<Self> {
        if !(window_s.is_finite() && window_s > 0.0) {
            return Err(SandfishError::invalid(
                "recording.window_s",
                window_s,
                "a positive duration in seconds",
            ));
        }
        let series = WallLoadSeries::create(&dir.join(format!("{stem}_load.csv")))?;
        let stress = match &wall.shape {
            crate::engine::walls::WallShape::Mesh(m) => Some((
                TriangleStress::new(m.mesh().triangles().len(), time_s),
                CsvStream::create(
                    &dir.join(format!("{stem}_stress.csv")),
                    &TRIANGLE_STRESS_HEADER,
                )?,
            )),
            crate::engine::walls::WallShape::Plane { .. } => None,
        };
        Ok(WallRecorder {
            series,
            stress,
            window_s,
            window_end_s: time_s + window_s,
        })
    }

    /// Record the wall's state after a step ending at `time_s`.
    pub fn observe(&mut self, time_s: f64, wall: &crate::engine::walls::Wall) -> Result<()> {
        let mut load = WallLoad::new(wall.motion.pivot);
        load.force = wall.force;
        load.torque = wall.torque;
        self.series.record(time_s, &load)?;
        if let (Some((stress, out)), crate::engine::walls::WallShape::Mesh(m)) =
            (self.stress.as_mut(), &wall.shape)
        {
            stress.add_step(m.triangle_forces());
            // Half a step of slack against round-off in the accumulated time.
            if time_s >= self.window_end_s - 1e-12 * self.window_s.max(time_s) {
                stress.flush_window(m.mesh(), time_s, out)?;
                self.window_end_s += self.window_s;
            }
        }
        Ok(())
    }

    /// Close both files (rename into place). A partial last window is dropped.
    pub fn finish(self) -> Result<()> {
        self.series.finish()?;
        if let Some((_, out)) = self.stress {
            out.finish()?;
        }
        Ok(())
    }
}
