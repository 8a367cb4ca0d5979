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
//! materials, step) and the recording options of its tool-run spec. A changed input is a new
//! name, never a stale result. A run the overlap guard stopped is kept too, with its message:
//! it would stop again at the same step. Files are written atomically in the exact binary
//! encoding of `engine::record::binary` with its layout fingerprint, so a record of another
//! build's types is recomputed rather than misread.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::soil_bin::{SettledBed, SoilBinSpec};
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

    /// Removes every kept record (`--force`: start afresh in a used folder).
    pub fn clear(&self) -> Result<()> {
        match std::fs::remove_dir_all(&self.dir) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(SandfishError::io(&self.dir, e))
            }
            _ => Ok(()),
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

    /// The finished simulation of kind `kind` keyed `key` (the hash of everything that
    /// determines it): read if this folder holds it, else `run()` and kept. A stop by a
    /// runtime guard ([`SandfishError::Simulation`]) is kept and returned as that stop.
    pub fn simulation<T: Serialize + for<'de> Deserialize<'de>>(
        &self,
        kind: &str,
        key: u64,
        run: impl FnOnce() -> Result<T>,
    ) -> Result<T> {
        let path = self.path(kind, key, "bin");
        if let Some(outcome) = read_outcome::<T>(&path)? {
            return match outcome {
                Outcome::Finished(value) => Ok(value),
                Outcome::Stopped(message) => Err(SandfishError::Simulation { message }),
            };
        }
        let result = run();
        match &result {
            Ok(value) => self.write_outcome(&path, &Outcome::Finished(value))?,
            Err(SandfishError::Simulation { message }) => {
                self.write_outcome(&path, &Outcome::<T>::Stopped(message.clone()))?
            }
            Err(_) => {}
        }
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
