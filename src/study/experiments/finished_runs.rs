//! The finished simulations of an experiment folder, so that an interrupted `tools`, `repose`
//! (or `reproduce`) started again with the same output folder recomputes nothing it has
//! finished.
//!
//! A protocol's phases are kept too: the [`World`] at the end of a phase, with what the phase
//! measured, so that a run interrupted in a later phase continues from there bit for bit
//! (`engine::record::checkpoint` holds the same state).
//!
//! Each finished simulation is one file in `DIR/runs/`, named by the FNV-1a hash of everything
//! that determines it: a settled bed by its [`SoilBinSpec`] (Debug text, exact to the last bit of
//! each f64), a tool run by its scenario's trajectory hash (bed grains, tool mesh, motion,
//! materials, step) and the recording options of its [`ToolRunSpec`]. A changed input is a new
//! name, never a stale result. A run the overlap guard stopped is kept too, with its message:
//! it would stop again at the same step. Files are written atomically in the exact binary
//! encoding of `engine::record::binary` with its layout fingerprint, so a record of another
//! build's types is recomputed rather than misread.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::soil_bin::{SettledBed, SoilBinSpec};
use super::tool_run::{ToolRunRecord, ToolRunSpec};
use crate::engine::geometry::TriangleMesh;
use crate::engine::io::write_atomically;
use crate::engine::record::binary;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// First bytes of every record file.
const MAGIC: &[u8; 16] = b"sandfish-run-v1\n";

/// The `runs/` folder of an experiment's output folder.
#[derive(Debug, Clone, PartialEq)]
pub struct FinishedRuns {
    dir: PathBuf,
}

/// What a tool run recorded, without the start mesh (which its spec regenerates).
#[derive(Serialize, Deserialize)]
struct ToolRunFields {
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

/// A finished simulation: its result, or the message of the guard that stopped it.
#[derive(Serialize, Deserialize)]
enum Outcome<T> {
    Finished(T),
    Stopped(String),
}

impl FinishedRuns {
    /// The store in `output_dir/runs/` (created when the first record is written).
    pub fn in_folder(output_dir: &Path) -> FinishedRuns {
        FinishedRuns {
            dir: output_dir.join("runs"),
        }
    }

    /// The settled bed of `spec`: read if this folder holds it, else `settle()` and kept.
    pub fn bed(
        &self,
        spec: &SoilBinSpec,
        settle: impl FnOnce() -> Result<SettledBed>,
    ) -> Result<SettledBed> {
        let path = self.path("bed", fnv1a_64(format!("{spec:?}").as_bytes()), "txt");
        if path.exists() {
            return SettledBed::load(&path);
        }
        let bed = settle()?;
        self.create_dir()?;
        bed.save(&path)?;
        Ok(bed)
    }

    /// The tool run of scenario hash `scenario_hash` recorded by `spec`: read if this folder
    /// holds it, else `run()` and kept. `start_mesh` completes a record read back.
    pub fn tool_run(
        &self,
        scenario_hash: u64,
        spec: &ToolRunSpec,
        start_mesh: &TriangleMesh,
        run: impl FnOnce() -> Result<ToolRunRecord>,
    ) -> Result<ToolRunRecord> {
        let recording = format!(
            "{} {:?} {:?} {} {}",
            scenario_hash,
            spec.duration_s,
            spec.window_s,
            spec.triangle_every,
            spec.keep_triangle_rows
        );
        let path = self.path("tool", fnv1a_64(recording.as_bytes()), "bin");
        if let Some(outcome) = read_outcome::<ToolRunFields>(&path)? {
            return match outcome {
                Outcome::Finished(f) => Ok(record_of(f, start_mesh.clone())),
                Outcome::Stopped(message) => Err(SandfishError::Simulation { message }),
            };
        }
        let result = run();
        let outcome = match &result {
            Ok(rec) => Outcome::Finished(fields_of(rec)),
            Err(SandfishError::Simulation { message }) => Outcome::Stopped(message.clone()),
            Err(_) => return result,
        };
        self.write_outcome(&path, &outcome)?;
        result
    }

    /// The world at the end of phase `phase` of the run keyed `key`, with the phase's data, if
    /// this folder holds it.
    pub fn phase<T: for<'de> Deserialize<'de>>(
        &self,
        key: u64,
        phase: &str,
    ) -> Result<Option<(World, T)>> {
        let path = self.path(&format!("phase_{phase}"), key, "bin");
        Ok(match read_outcome::<(World, T)>(&path)? {
            Some(Outcome::Finished(state)) => Some(state),
            _ => None,
        })
    }

    /// Keeps the world at the end of phase `phase` of the run keyed `key`, with `data`.
    pub fn keep_phase<T: Serialize>(
        &self,
        key: u64,
        phase: &str,
        world: &World,
        data: &T,
    ) -> Result<()> {
        let path = self.path(&format!("phase_{phase}"), key, "bin");
        self.write_outcome(&path, &Outcome::<(&World, &T)>::Finished((world, data)))
    }

    fn path(&self, kind: &str, key: u64, ext: &str) -> PathBuf {
        self.dir.join(format!("{kind}_{key:016x}.{ext}"))
    }

    fn create_dir(&self) -> Result<()> {
        std::fs::create_dir_all(&self.dir).map_err(|e| SandfishError::io(&self.dir, e))
    }

    fn write_outcome<T: Serialize>(&self, path: &Path, outcome: &Outcome<T>) -> Result<()> {
        let (body, layout) = binary::to_bytes_with_layout(outcome)
            .map_err(|e| SandfishError::invalid("finished run", e, "an encodable record"))?;
        let mut bytes = MAGIC.to_vec();
        bytes.extend_from_slice(&layout.to_le_bytes());
        bytes.extend_from_slice(&body);
        self.create_dir()?;
        write_atomically(path, &bytes)
    }
}

/// The outcome stored at `path`; `None` if there is none, or it was written by a build whose
/// record types differ (it is then recomputed and overwritten).
fn read_outcome<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<Option<Outcome<T>>> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(SandfishError::io(path, e)),
    };
    let Some(rest) = bytes.strip_prefix(MAGIC.as_slice()) else {
        return Ok(None);
    };
    if rest.len() < 8 {
        return Ok(None);
    }
    let (layout, body) = rest.split_at(8);
    let layout = u64::from_le_bytes(layout.try_into().expect("8 bytes"));
    Ok(match binary::from_bytes_with_layout::<Outcome<T>>(body) {
        Ok((outcome, read_layout)) if read_layout == layout => Some(outcome),
        _ => None,
    })
}

fn fields_of(rec: &ToolRunRecord) -> ToolRunFields {
    ToolRunFields {
        time_s: rec.time_s.clone(),
        force_n: rec.force_n.clone(),
        triangle_force_sum: rec.triangle_force_sum.clone(),
        triangle_samples: rec.triangle_samples,
        triangle_forces: rec.triangle_forces.clone(),
        triangle_times_s: rec.triangle_times_s.clone(),
        removed_grains: rec.removed_grains,
        grains: rec.grains,
        steps: rec.steps,
        time_step_s: rec.time_step_s,
    }
}

fn record_of(f: ToolRunFields, start_mesh: TriangleMesh) -> ToolRunRecord {
    ToolRunRecord {
        time_s: f.time_s,
        force_n: f.force_n,
        triangle_force_sum: f.triangle_force_sum,
        triangle_samples: f.triangle_samples,
        triangle_forces: f.triangle_forces,
        triangle_times_s: f.triangle_times_s,
        start_mesh,
        removed_grains: f.removed_grains,
        grains: f.grains,
        steps: f.steps,
        time_step_s: f.time_step_s,
    }
}
