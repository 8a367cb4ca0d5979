//! Checkpoints: the complete state of a run in one file, so an interrupted run continues bit for
//! bit (`sandfish run --resume`; `docs/running-long-simulations.md`).
//!
//! The state is the whole [`World`] — particles in their current slot order, forces of the last
//! step (velocity Verlet reuses them), the Verlet lists with their reference positions (so the
//! next rebuild happens at the same step), the contact store with every history and its free
//! list, wall poses, motions and mesh deformation time, the clock and the step counter — plus
//! the run's own [`RunProgress`]. Scenario particles are generated before step 0, so no random
//! generator is live during a run and none is stored.
//!
//! File layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `SFCKPT\r\n` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8 | scenario hash ([`crate::engine::scenario::Scenario::hash`]) |
//! | 8 | layout fingerprint: FNV-1a of every `struct.field` name in the payload |
//! | 8 | payload length n |
//! | n | payload: [`crate::engine::record::binary`] encoding of (World, RunProgress) |
//! | 8 | FNV-1a 64 checksum of every preceding byte |
//!
//! Reading checks, in order: magic, length, checksum, version, scenario hash, then decodes and
//! compares the layout fingerprint (a build whose state types gained or lost a field without a
//! version bump is caught there); each failure is an error saying which check failed.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::engine::io::write_atomically;
use crate::engine::record::binary;
use crate::engine::record::hash::fnv1a_64;
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// Bump whenever the encoded types change shape (a field added to World, a new wall kind...).
pub const FORMAT_VERSION: u32 = 4;

const MAGIC: &[u8; 8] = b"SFCKPT\r\n";
const HEADER_LEN: usize = 8 + 4 + 8 + 8 + 8;

/// Progress of a scenario run that is not part of the world: what has been written and removed.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunProgress {
    /// Stable ids of particles removed by the outflow boundary so far, in removal order.
    pub removed_by_outflow: Vec<u32>,
    /// Number of VTK snapshots written so far (the next file's index).
    pub vtk_written: u64,
    /// Bytes of the force-series CSV that belong to the state at this checkpoint.
    pub series_bytes: u64,
}

/// A decoded checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The world at the checkpointed step.
    pub world: World,
    /// The run's progress at that step.
    pub progress: RunProgress,
}

/// Encodes `world` and `progress` for the scenario with hash `scenario_hash`.
pub fn encode(scenario_hash: u64, world: &World, progress: &RunProgress) -> Result<Vec<u8>> {
    let (payload, layout) =
        binary::to_bytes_with_layout(&(world, progress)).map_err(|e| SandfishError::Format {
            path: "checkpoint".into(),
            message: format!("cannot encode the state: {e}"),
        })?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len() + 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&scenario_hash.to_le_bytes());
    out.extend_from_slice(&layout.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a_64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(out)
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(a)
}

/// Decodes a checkpoint written for the scenario with hash `scenario_hash`; `name` labels errors.
pub fn decode(name: &str, bytes: &[u8], scenario_hash: u64) -> Result<Checkpoint> {
    let err = |message: String| SandfishError::Format {
        path: name.to_string(),
        message,
    };
    if bytes.len() < HEADER_LEN + 8 || &bytes[..8] != MAGIC {
        return Err(err(
            "not a sandfish checkpoint (missing SFCKPT header)".into()
        ));
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    let hash = u64_at(bytes, 12);
    let layout = u64_at(bytes, 20);
    let payload_len = u64_at(bytes, 28);
    let expected_len = (HEADER_LEN as u64 + 8).checked_add(payload_len);
    if expected_len != Some(bytes.len() as u64) {
        return Err(err(format!(
            "truncated or padded checkpoint: {} bytes, the header announces a {payload_len}-byte payload",
            bytes.len()
        )));
    }
    let body = &bytes[..bytes.len() - 8];
    let stored = u64_at(bytes, bytes.len() - 8);
    let computed = fnv1a_64(body);
    if stored != computed {
        return Err(err(format!(
            "corrupt checkpoint: checksum {computed:016x} of the contents differs from the stored {stored:016x}"
        )));
    }
    if version != FORMAT_VERSION {
        return Err(err(format!(
            "checkpoint format version {version}, this sandfish reads version {FORMAT_VERSION}"
        )));
    }
    if hash != scenario_hash {
        return Err(err(format!(
            "checkpoint written for a different scenario (hash {hash:016x}, this scenario {scenario_hash:016x}); \
             physics, geometry or outputs changed since it was written"
        )));
    }
    let ((world, progress), read_layout): ((World, RunProgress), u64) =
        binary::from_bytes_with_layout(&body[HEADER_LEN..])
            .map_err(|e| err(format!("undecodable state: {e}")))?;
    if read_layout != layout {
        return Err(err(format!(
            "the state's layout (fields {layout:016x}) differs from this build's ({read_layout:016x}): \
             written by a sandfish whose state types differ under the same format version"
        )));
    }
    Ok(Checkpoint { world, progress })
}

/// Writes a checkpoint to `path` atomically (temporary file, then rename).
pub fn write_checkpoint(
    path: &Path,
    scenario_hash: u64,
    world: &World,
    progress: &RunProgress,
) -> Result<()> {
    let bytes = encode(scenario_hash, world, progress)?;
    write_atomically(path, &bytes)
}

/// Reads and checks the checkpoint at `path` for the scenario with hash `scenario_hash`.
pub fn read_checkpoint(path: &Path, scenario_hash: u64) -> Result<Checkpoint> {
    let bytes = std::fs::read(path).map_err(|e| SandfishError::io(path, e))?;
    decode(&path.display().to_string(), &bytes, scenario_hash)
}
