//! What every experiment file shares: its kind (the top-level `experiment` key), the error of a
//! text that is not TOML, and the range checks whose errors name the TOML path
//! (`apparatus.lift_speed_m_s`), the value and the allowed range. Never a panic.

use std::path::Path;

use crate::{Result, SandfishError};

/// The experiment an experiment file describes (its `experiment` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExperimentKind {
    /// `experiment = "repose"`: the lifting-cylinder test (`repose_file::ReposeExperiment`).
    Repose,
    /// `experiment = "tools"`: wedges and swinging body in a soil bin (`tool_preset::ToolPreset`).
    Tools,
}

impl ExperimentKind {
    /// The value of the `experiment` key.
    pub fn key(self) -> &'static str {
        match self {
            ExperimentKind::Repose => "repose",
            ExperimentKind::Tools => "tools",
        }
    }

    /// The commands that run a file of this kind.
    pub fn commands(self) -> &'static str {
        match self {
            ExperimentKind::Repose => {
                "`sandfish repose --scenario FILE` (one run) or `sandfish calibrate --scenario FILE` (the 46 design runs)"
            }
            ExperimentKind::Tools => "`sandfish tools --scenario FILE`",
        }
    }
}

pub(super) fn format_error(name: &str, e: impl std::fmt::Display) -> SandfishError {
    SandfishError::Format {
        path: name.to_string(),
        message: e.to_string().trim_end().to_string(),
    }
}

/// The experiment a TOML text describes: `None` for a file without a top-level `experiment`
/// key (a world scenario, `src/engine/scenario/`), an error for a text that is not TOML or names an
/// unknown experiment. `name` labels errors (the file's path).
pub fn experiment_kind(text: &str, name: &str) -> Result<Option<ExperimentKind>> {
    let table: toml::Table = toml::from_str(text).map_err(|e| format_error(name, e))?;
    match table.get("experiment") {
        None => Ok(None),
        Some(toml::Value::String(s)) if s == "repose" => Ok(Some(ExperimentKind::Repose)),
        Some(toml::Value::String(s)) if s == "tools" => Ok(Some(ExperimentKind::Tools)),
        Some(other) => Err(SandfishError::invalid(
            "experiment",
            other,
            "\"repose\" or \"tools\"",
        )),
    }
}

pub(super) fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))
}

// ---------------------------------------------------------------------------------------------
// Range checks: each returns the value or an error naming the TOML path, value and range.

pub(super) fn finite_positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and > 0"))
    }
}

pub(super) fn finite_non_negative(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and >= 0"))
    }
}

/// `lo < v <= hi` (`lo_open`) or `lo <= v <= hi`.
pub(super) fn in_range(field: &str, v: f64, lo: f64, hi: f64, lo_open: bool) -> Result<f64> {
    let ok = v.is_finite() && v <= hi && if lo_open { v > lo } else { v >= lo };
    if ok {
        Ok(v)
    } else {
        let open = if lo_open { "(" } else { "[" };
        Err(SandfishError::invalid(
            field,
            v,
            format!("{open}{lo}, {hi}]"),
        ))
    }
}

pub(super) fn check_experiment_key(found: &str, expected: ExperimentKind) -> Result<()> {
    if found == expected.key() {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            "experiment",
            format!("\"{found}\""),
            format!("\"{}\"", expected.key()),
        ))
    }
}

pub(super) fn check_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    if ok {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            "name",
            format!("\"{name}\""),
            "a non-empty name of letters, digits, '_', '-' and '.' (it labels output files)",
        ))
    }
}
