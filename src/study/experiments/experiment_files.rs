//! Experiment files: the TOML files that hold every number of a repose or tools experiment
//! (`docs/scenario-format.md`, "Experiment files"; tests: `tests/experiment_scenarios.rs`). A file
//! says which experiment it describes with its top-level `experiment` key (`"repose"` or
//! `"tools"`; a world scenario for `sandfish run` has none, [`experiment_kind`]). Parsing follows
//! `src/engine/scenario/`: plain serde types with `deny_unknown_fields`, then range checks whose
//! errors name the TOML path, the value and the allowed range.
//!
//! The parts: [`super::file_checks`] (kind, range checks), [`super::repose_file`],
//! [`super::tools_file`], and the embedded built-in files in [`super::presets`]. This module is
//! their one public face.

pub use super::file_checks::{ExperimentKind, experiment_kind};
pub use super::presets::{
    EMBEDDED_EXPERIMENT_FILES, REPOSE_PAPER_TOML, REPOSE_QUICK_TOML, REPOSE_REFERENCE_TOML,
    TOOLS_PAPER_TOML, TOOLS_QUICK_TOML, TOOLS_REFERENCE_TOML,
};
pub use super::repose_file::{MAX_CYLINDER_FACES, MAX_SECTORS, ReposeExperiment};
pub use super::tools_file::{MAX_BLOCKS, MIN_TOOL_SEEDS};
