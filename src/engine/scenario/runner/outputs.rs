//! The VTK snapshots, their time index, the pile file and `summary.md` of a run, each written
//! atomically.
//!
//! Per snapshot, `[output] vtk_format` chooses the files:
//! - `ascii` (default): `particles_NNNNNN.vtk` (centres, radius_m, id, velocity_m_s, force_n)
//!   and `walls_NNNNNN.vtk`, legacy text, indexed by `particles.vtk.series` / `walls.vtk.series`;
//! - `binary`: `particles_NNNNNN.vtu` (the same arrays plus angular_velocity_rad_s and
//!   contact_count) and `walls_NNNNNN.vtu`, XML with raw appended binary, indexed by
//!   `particles.pvd` / `walls.pvd`.
//!
//! Wall files are written only when the scenario has walls; each carries the cell data `wall`
//! (the wall's index, as in `series.csv`).

use std::path::{Path, PathBuf};

use super::RunOutcome;
use crate::Result;
use crate::engine::io::write_atomically;
use crate::engine::record::pile::pile_csv;
use crate::engine::record::pvd::{SeriesEntry, file_series_json, pvd_collection};
use crate::engine::record::vtk::{DataArray, particles_vtk, triangle_mesh_vtk};
use crate::engine::record::vtu::{particles_vtu, triangle_mesh_vtu};
use crate::engine::record::wall_mesh::wall_triangles;
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::VtkFormat;
use crate::engine::world::World;
use nalgebra::Vector3;

/// Name of the pile file written at the end of a run.
pub const PILE_FILE: &str = "pile.csv";

/// The snapshot series of a run: where, in which format, and the frames written so far.
pub(super) struct Snapshots {
    out: PathBuf,
    format: VtkFormat,
    domain: (Vector3<f64>, Vector3<f64>),
    particles: Vec<SeriesEntry>,
    walls: Vec<SeriesEntry>,
}

impl Snapshots {
    /// The series of `scenario` in `out` (with wall files if `has_walls`), holding the first
    /// `written` frames (a resumed run): frame k was written at step (k + 1)·n of the VTK
    /// cadence n, at the time the world's clock reads there (the step added that many times, as
    /// `World::step` does).
    pub(super) fn open(
        out: &Path,
        scenario: &Scenario,
        has_walls: bool,
        written: u64,
    ) -> Snapshots {
        let format = scenario.file().output.vtk_format;
        let mut s = Snapshots {
            out: out.to_path_buf(),
            format,
            domain: scenario.domain(),
            particles: Vec::new(),
            walls: Vec::new(),
        };
        let (Some(n), dt) = (scenario.output_steps().vtk, scenario.time_step_s()) else {
            return s;
        };
        let mut time = 0.0;
        for k in 0..written {
            for _ in 0..n {
                time += dt;
            }
            s.push_entries(k, time, has_walls);
        }
        s
    }

    fn extension(&self) -> &'static str {
        match self.format {
            VtkFormat::Ascii => "vtk",
            VtkFormat::Binary => "vtu",
        }
    }

    fn push_entries(&mut self, index: u64, time_s: f64, walls: bool) {
        let ext = self.extension();
        self.particles.push(SeriesEntry {
            time_s,
            file: format!("particles_{index:06}.{ext}"),
        });
        if walls {
            self.walls.push(SeriesEntry {
                time_s,
                file: format!("walls_{index:06}.{ext}"),
            });
        }
    }

    /// Writes the next frame of `world` (particles, walls) and rewrites the index files.
    pub(super) fn write(&mut self, world: &World) -> Result<()> {
        let index = self.particles.len() as u64;
        let has_walls = !world.walls().is_empty();
        self.push_entries(index, world.time(), has_walls);
        let particles = &self.particles[self.particles.len() - 1].file;
        let (bytes, walls) = match self.format {
            VtkFormat::Ascii => legacy_frame(world, self.domain)?,
            VtkFormat::Binary => binary_frame(world, self.domain)?,
        };
        write_atomically(&self.out.join(particles), &bytes)?;
        if let (Some(w), Some(entry)) = (walls, self.walls.last()) {
            write_atomically(&self.out.join(&entry.file), &w)?;
        }
        self.write_indices(has_walls)
    }

    fn write_indices(&self, walls: bool) -> Result<()> {
        let (suffix, render): (&str, fn(&[SeriesEntry]) -> String) = match self.format {
            VtkFormat::Ascii => ("vtk.series", file_series_json),
            VtkFormat::Binary => ("pvd", pvd_collection),
        };
        let path = self.out.join(format!("particles.{suffix}"));
        write_atomically(&path, render(&self.particles).as_bytes())?;
        if walls {
            let path = self.out.join(format!("walls.{suffix}"));
            write_atomically(&path, render(&self.walls).as_bytes())?;
        }
        Ok(())
    }
}

/// Legacy text of a frame: particles (positions, radii, ids, velocities, forces) and, with
/// walls, their triangles.
fn legacy_frame(
    world: &World,
    domain: (Vector3<f64>, Vector3<f64>),
) -> Result<(Vec<u8>, Option<Vec<u8>>)> {
    let p = world.particles();
    let ids: Vec<f64> = p.id.iter().map(|&i| f64::from(i)).collect();
    let when = format!("step {} t = {} s", world.step_count(), world.time());
    let text = particles_vtk(
        &format!("sandfish {when}"),
        &p.position,
        &p.radius,
        &[
            DataArray::Scalars("id", &ids),
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
        ],
    )?;
    let walls = if world.walls().is_empty() {
        None
    } else {
        let t = wall_triangles(world.walls(), domain);
        let mesh = triangle_mesh_vtk(
            &format!("sandfish walls {when}"),
            &t.vertices,
            &t.triangles,
            &[DataArray::Scalars("wall", &t.wall)],
        )?;
        Some(mesh.into_bytes())
    };
    Ok((text.into_bytes(), walls))
}

/// Binary XML of a frame: the legacy arrays plus angular velocities and contact counts.
fn binary_frame(
    world: &World,
    domain: (Vector3<f64>, Vector3<f64>),
) -> Result<(Vec<u8>, Option<Vec<u8>>)> {
    let p = world.particles();
    let ids: Vec<f64> = p.id.iter().map(|&i| f64::from(i)).collect();
    let contacts: Vec<f64> = world.contact_counts().into_iter().map(f64::from).collect();
    let particles = particles_vtu(
        world.time(),
        &p.position,
        &p.radius,
        &[
            DataArray::Scalars("id", &ids),
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
            DataArray::Vectors("angular_velocity_rad_s", &p.angular_velocity),
            DataArray::Scalars("contact_count", &contacts),
        ],
    )?;
    let walls = if world.walls().is_empty() {
        None
    } else {
        let t = wall_triangles(world.walls(), domain);
        Some(triangle_mesh_vtu(
            world.time(),
            &t.vertices,
            &t.triangles,
            &[DataArray::Scalars("wall", &t.wall)],
        )?)
    };
    Ok((particles, walls))
}

/// Writes `pile.csv`: the particles' centres and radii, the file `sandfish repose-angle` reads.
pub(super) fn write_pile(out: &Path, world: &World) -> Result<()> {
    let p = world.particles();
    write_atomically(
        &out.join(PILE_FILE),
        pile_csv(&p.position, &p.radius).as_bytes(),
    )
}

/// Writes `summary.md`: the scenario summary, how far the run got and why it stopped.
pub(super) fn write_summary(
    out: &Path,
    scenario: &Scenario,
    outcome: &RunOutcome,
    stop: &str,
) -> Result<()> {
    let text = format!(
        "# Run of scenario `{}`\n\n{}\n- final step: {} (t = {} s)\n- steps in this invocation: {}\n\
         - particles removed by the outflow boundary: {}\n- stopped: {stop}\n",
        scenario.file().name,
        scenario
            .summary()
            .lines()
            .map(|l| format!("- {l}\n"))
            .collect::<String>(),
        outcome.final_step,
        outcome.time_s,
        outcome.steps_taken,
        outcome.removed_by_outflow.len(),
    );
    write_atomically(&out.join("summary.md"), text.as_bytes())
}
