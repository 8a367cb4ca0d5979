//! The paper's 46 calibration simulations (Tables 5, 7 and 8) re-run through sandfish's repose
//! test ([`crate::study::experiments::repose`]): the design, a concurrent and resumable runner,
//! the comparison with the paper's angles (RMS difference, mean bias, correlation, seed-to-seed
//! spread, parity plot) and the paper's analysis re-done on sandfish's angles. Docs:
//! `docs/repose.md`, "Simulation set-up".
//!
//! Runs are independent: [`runner::run_design`] executes them on `jobs` threads (each
//! simulation serial and deterministic, so the results do not depend on the thread count) and
//! writes each finished run atomically to `DIR/runs/<id>_seed<seed>.csv`; a run whose file
//! exists is read back, not recomputed.
//!
//! - [`run_list`]: the design's parameter sets (Tables 5, 7, 8 and the Table 9 set).
//! - [`reading`]: readings of the printed tables (exchanged friction columns, scaled K), applied
//!   to the factors before any run.
//! - [`config`], [`tasks`]: what a calibration runs, and its (run, packing seed) tasks in order.
//! - [`run_record`]: one run at one seed and its CSV record.
//! - [`results_folder`]: the records' folder and the guard on the inputs it was computed from.
//! - [`runner`]: the concurrent, resumable execution of the tasks.
//! - [`summary`], [`agreement`], [`verdict`]: seed averages, agreement with the paper's angles,
//!   the verdict against 53 ± 2°.
//! - [`results_table`]: the comparison as CSV, markdown and parity plot.
//! - [`recalibration`], [`recalibration_markdown`]: the paper's PB / steepest-ascent / BBD /
//!   inverse chain on sandfish's angles, and its tables.
//! - [`calibrate`], [`outcome_markdown`]: the whole comparison and its text.

pub mod agreement;
pub mod calibrate;
pub mod config;
pub mod outcome_markdown;
pub mod reading;
pub mod recalibration;
pub mod recalibration_markdown;
pub mod results_folder;
pub mod results_table;
pub mod run_list;
pub mod run_record;
pub mod runner;
pub mod summary;
pub mod tasks;
pub mod verdict;
