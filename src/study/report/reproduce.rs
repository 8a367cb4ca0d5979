//! `sandfish reproduce`: every experiment of the paper that sandfish reproduces, each beside the
//! paper's numbers, written as `report.md` plus CSV/SVG files into one folder.
//!
//! The two simulated sections are independent and run at the same time: the repose table on its
//! two worker threads, the tools study on this thread with its swings on theirs. Every
//! simulation is serial and deterministic and the sections are assembled in the paper's order,
//! so the report does not depend on the scheduling.

use super::{Section, write_report};
use crate::study::experiments::finished_runs::FinishedRuns;
use crate::study::repose_design::runner::RunCounts;
use crate::{Result, SandfishError};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Share of the report's CPU in the repose table (the rest: the tools study), for the progress
/// fraction: ≈ 930 s against ≈ 920 s (docs/runtimes.md).
const REPOSE_SHARE: f64 = 0.5;

/// The live state of a reproduction, for a progress display on another thread: the repose
/// table's run counts and the tools study's phase and fraction.
#[derive(Debug, Default)]
pub struct Status {
    pub repose: Arc<RunCounts>,
    tools_fraction: AtomicU64,
    tools_phase: Mutex<String>,
}

impl Status {
    fn set_tools(&self, phase: &str, fraction: f64) {
        self.tools_fraction
            .store(fraction.to_bits(), Ordering::Relaxed);
        if let Ok(mut p) = self.tools_phase.lock() {
            p.clear();
            p.push_str(phase);
        }
    }

    fn repose_fraction(&self) -> f64 {
        match self.repose.get() {
            (_, 0) => 0.0,
            (done, total) => done as f64 / total as f64,
        }
    }

    /// Fraction of the whole reproduction done (0–1).
    pub fn fraction(&self) -> f64 {
        let tools = f64::from_bits(self.tools_fraction.load(Ordering::Relaxed));
        REPOSE_SHARE * self.repose_fraction() + (1.0 - REPOSE_SHARE) * tools
    }

    /// What runs now: `repose D/N runs, tools PHASE`.
    pub fn phase(&self) -> String {
        let (done, total) = self.repose.get();
        let tools = self
            .tools_phase
            .lock()
            .map(|p| p.clone())
            .unwrap_or_default();
        format!("repose {done}/{total} runs, tools {tools}")
    }
}

/// Where a report folder keeps its finished simulations: the repose table's records (as
/// `calibrate` keeps them) and the tools study's beds and runs.
pub fn kept_runs(out_dir: &Path) -> (PathBuf, FinishedRuns) {
    (
        out_dir.join("repose_runs"),
        FinishedRuns::in_folder(out_dir),
    )
}

/// Build every section of the report, in the paper's order; `status` follows the simulations.
/// With `out_dir`, finished simulations are kept there ([`kept_runs`]) and read back by a
/// second start instead of being run again.
pub fn sections(status: &Status, out_dir: Option<&Path>) -> Result<Vec<Section>> {
    let (repose_runs, finished) = match out_dir.map(kept_runs) {
        Some((r, f)) => (Some(r), Some(f)),
        None => (None, None),
    };
    let soil = super::soil_section::section()?;
    let calibration = super::calibration_section::section()?;
    let (repose, tools) = std::thread::scope(|scope| {
        let repose = scope.spawn(|| {
            super::repose_section::section(Some(Arc::clone(&status.repose)), repose_runs)
        });
        let tools = super::tools_section::section(&|phase, f| status.set_tools(phase, f), finished);
        (repose.join(), tools)
    });
    let repose = repose.map_err(|_| SandfishError::Numerical {
        message: "the repose section's thread panicked".into(),
    })??;
    Ok(vec![soil, calibration, repose, tools?])
}

/// Build the report and write it into `out_dir`; returns the sections written.
pub fn reproduce(out_dir: &Path, status: &Status) -> Result<Vec<Section>> {
    let sections = sections(status, Some(out_dir))?;
    write_report(out_dir, &sections)?;
    Ok(sections)
}
