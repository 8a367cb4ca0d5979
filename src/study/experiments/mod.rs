//! Experiments: a scenario, its run and its analysis, one file per experiment of the paper.
//!
//! - [`repose`]: the lifting-cylinder angle-of-repose test (§3.2.1, Figures 6–7).
//! - [`repose_rest`]: when the pile is at rest after the lift (the criterion's measures).
//! - [`soil_bin`], [`tool_run`], [`wedge`], [`swing`], [`study`], [`presets`]: a settled soil bin,
//!   a tool or body moving through it (Figures 8, 10, Table 11), and the analysis of what it felt.
//! - [`experiment_files`]: the TOML files of the repose and tools presets (the built-in scales).

pub mod experiment_files;
pub mod presets;
pub mod repose;
pub mod repose_rest;
pub mod soil_bin;
pub mod study;
pub mod swing;
pub mod tool_run;
pub mod wedge;
