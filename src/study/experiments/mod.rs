//! Experiments: a scenario, its run and its analysis, one file per experiment of the paper.
//!
//! - [`repose`]: the lifting-cylinder angle-of-repose test (§3.2.1, Figures 6–7).
//! - [`repose_rest`]: when the pile is at rest after the lift (the criterion's measures).
//! - [`soil_bin`], [`tool_run`], [`wedge`], [`swing`], [`study`], [`presets`]: a settled soil bin,
//!   a tool or body moving through it (Figures 8, 10, Table 11), and the analysis of what it felt.
//! - [`experiment_files`]: the experiment files (TOML) of the repose and tools experiments:
//!   [`file_checks`], [`repose_file`], [`tools_file`]; the built-in scales in [`presets`],
//!   the tool scale's type in [`tool_preset`].

pub mod experiment_files;
pub mod file_checks;
pub mod finished_runs;
pub mod presets;
pub mod protocol;
pub mod repose;
pub mod repose_file;
pub mod repose_params;
pub mod repose_phases;
pub mod repose_rest;
pub mod repose_scenario;
pub mod soil_bin;
pub mod soil_bin_pour;
pub mod study;
pub mod swing;
pub mod swing_study;
pub mod tool_preset;
pub mod tool_run;
pub mod tools_file;
pub mod wedge;
