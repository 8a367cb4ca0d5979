//! One design run at one packing seed through the repose test, and its record: the CSV row kept
//! in `DIR/runs/<id>_seed<seed>.csv`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::run_list::DesignRun;
use crate::study::experiments::repose::{ReposePreset, ReposeRun, run_repose};
use crate::{Result, SandfishError};

/// The result of one run at one seed, as stored in `DIR/runs/<id>_seed<seed>.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub id: String,
    pub seed: u64,
    pub scale: String,
    pub angle_deg: f64,
    /// Standard error of the mean over sectors (degrees).
    pub angle_se_deg: f64,
    pub sector_sd_deg: f64,
    /// Sector pair 0: the −x (left) and +x (right) flanks (degrees).
    pub left_deg: f64,
    pub right_deg: f64,
    pub pile_height_m: f64,
    pub at_rest: bool,
    pub particles: usize,
    pub time_step_s: f64,
    pub steps: u64,
    pub wall_s: f64,
    pub us_per_particle_step: f64,
    /// Why there is no angle (empty when there is one).
    pub note: String,
}

/// Runs one design point at one seed and returns its record. A run that stops on a runtime
/// guard (overlap, NaN, a fill that does not settle: [`SandfishError::Simulation`] or
/// [`SandfishError::Numerical`]) is a result too: its record has no angle and the reason in
/// `note`, so one failed run does not cost the table. Bad input is still an error.
pub fn run_one(run: &DesignRun, preset: &ReposePreset, seed: u64) -> Result<RunRecord> {
    let outcome = match run_repose(&ReposeRun {
        factors: run.factors,
        preset: preset.clone(),
        seed,
    }) {
        Ok(outcome) => outcome,
        Err(e @ (SandfishError::Simulation { .. } | SandfishError::Numerical { .. })) => {
            let nan = f64::NAN;
            return Ok(RunRecord {
                id: run.id.clone(),
                seed,
                scale: preset.name.to_string(),
                angle_deg: nan,
                angle_se_deg: nan,
                sector_sd_deg: nan,
                left_deg: nan,
                right_deg: nan,
                pile_height_m: nan,
                at_rest: false,
                particles: 0,
                time_step_s: nan,
                steps: 0,
                wall_s: 0.0,
                us_per_particle_step: nan,
                note: e.to_string(),
            });
        }
        Err(e) => return Err(e),
    };
    let (angle, se, sd, left, right, height, note) = match &outcome.measurement {
        Ok(m) => (
            m.mean_angle_deg,
            m.mean_se_deg,
            m.sector_sd_deg,
            m.left_right_deg[0].0,
            m.left_right_deg[0].1,
            m.pile_height_m,
            String::new(),
        ),
        Err(e) => {
            let top = outcome
                .pile
                .iter()
                .map(|p| p.position_m.z + p.radius_m)
                .fold(0.0, f64::max);
            let nan = f64::NAN;
            (nan, nan, nan, nan, nan, top, e.to_string())
        }
    };
    Ok(RunRecord {
        id: run.id.clone(),
        seed,
        scale: preset.name.clone(),
        angle_deg: angle,
        angle_se_deg: se,
        sector_sd_deg: sd,
        left_deg: left,
        right_deg: right,
        pile_height_m: height,
        at_rest: outcome.at_rest,
        particles: outcome.particles,
        time_step_s: outcome.time_step_s,
        steps: outcome.steps,
        wall_s: outcome.wall_s,
        us_per_particle_step: outcome.us_per_particle_step,
        note,
    })
}

/// The record in the CSV file `path`.
pub(super) fn read_record(path: &Path) -> Result<RunRecord> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| SandfishError::io(path, e))?;
    reader
        .deserialize::<RunRecord>()
        .next()
        .ok_or_else(|| SandfishError::Format {
            path: path.display().to_string(),
            message: "no record".into(),
        })?
        .map_err(|e| SandfishError::Format {
            path: path.display().to_string(),
            message: e.to_string(),
        })
}

/// `record` as a CSV file: header and one row.
pub(super) fn record_csv(record: &RunRecord) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(record).map_err(|e| SandfishError::Format {
        path: record.id.clone(),
        message: e.to_string(),
    })?;
    let bytes = w.into_inner().map_err(|e| SandfishError::Format {
        path: record.id.clone(),
        message: e.to_string(),
    })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
