//! `series.csv`: one row per series interval (step, time, counts, kinetic energy, each wall's
//! force and torque). Rows stream into `series.csv.tmp`; a complete copy replaces `series.csv`
//! atomically at each checkpoint and at the end, so `series.csv` always ends on a whole row.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::SERIES_FILE;
use crate::engine::io::write_atomically;
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// The force-series CSV being streamed to `series.csv.tmp`.
pub(super) struct Series {
    tmp: PathBuf,
    final_path: PathBuf,
    writer: BufWriter<File>,
    pub(super) bytes: u64,
}

impl Series {
    fn header(world: &World) -> String {
        let mut h = String::from(
            "step,time_s,particles,removed_by_outflow,particle_contacts,wall_contacts,kinetic_energy_j",
        );
        for w in 0..world.walls().len() {
            for c in ["fx_n", "fy_n", "fz_n", "tx_n_m", "ty_n_m", "tz_n_m"] {
                h.push_str(&format!(",wall{w}_{c}"));
            }
        }
        h.push('\n');
        h
    }

    /// Starts `series.csv.tmp` from the first `keep` bytes of `series.csv` (resume) or from the
    /// header (fresh run).
    pub(super) fn open(out: &Path, world: &World, keep: Option<u64>) -> Result<Series> {
        let final_path = out.join(SERIES_FILE);
        let tmp = out.join(format!("{SERIES_FILE}.tmp"));
        let start = match keep {
            Some(n) => {
                let old =
                    std::fs::read(&final_path).map_err(|e| SandfishError::io(&final_path, e))?;
                if (old.len() as u64) < n {
                    return Err(SandfishError::Format {
                        path: final_path.display().to_string(),
                        message: format!(
                            "{} bytes, but the checkpoint recorded {n}: the series does not belong to this checkpoint",
                            old.len()
                        ),
                    });
                }
                old[..n as usize].to_vec()
            }
            None => Self::header(world).into_bytes(),
        };
        let file = File::create(&tmp).map_err(|e| SandfishError::io(&tmp, e))?;
        let mut writer = BufWriter::new(file);
        writer
            .write_all(&start)
            .map_err(|e| SandfishError::io(&tmp, e))?;
        Ok(Series {
            tmp,
            final_path,
            writer,
            bytes: start.len() as u64,
        })
    }

    pub(super) fn row(&mut self, world: &World, removed: usize) -> Result<()> {
        let p = world.particles();
        let mut r = format!(
            "{},{},{},{},{},{},{}",
            world.step_count(),
            world.time(),
            p.len(),
            removed,
            world.particle_contact_count(),
            world.wall_contact_count(),
            p.kinetic_energy()
        );
        for wall in world.walls() {
            for c in wall.force.iter().chain(wall.torque.iter()) {
                r.push_str(&format!(",{c}"));
            }
        }
        r.push('\n');
        self.writer
            .write_all(r.as_bytes())
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        self.bytes += r.len() as u64;
        Ok(())
    }

    /// Makes `series.csv` a complete copy of the rows so far (copy, then rename).
    pub(super) fn publish(&mut self) -> Result<()> {
        self.writer
            .flush()
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        let contents = std::fs::read(&self.tmp).map_err(|e| SandfishError::io(&self.tmp, e))?;
        write_atomically(&self.final_path, &contents)
    }

    /// Final publish; the temporary file is removed.
    pub(super) fn finish(mut self) -> Result<()> {
        self.writer
            .flush()
            .map_err(|e| SandfishError::io(&self.tmp, e))?;
        drop(self.writer);
        std::fs::rename(&self.tmp, &self.final_path)
            .map_err(|e| SandfishError::io(&self.final_path, e))
    }
}
