//! The reproduction report: markdown sections with their CSV tables, written to an output folder.
//!
//! Every file is written to a temporary name in the same folder and renamed into place, so an
//! interrupted run never leaves a truncated report or table.

pub mod calibration_section;
pub mod repose_section;
pub mod reproduce;
pub mod soil_section;
pub mod tools_section;

use crate::engine::io::write_atomically;
use crate::{Result, SandfishError};
use std::path::Path;

/// One section of `report.md` and the CSV (or SVG) files that back it.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// Heading of the section (without `#`).
    pub title: String,
    /// Markdown body: tables beside the paper's numbers, differences and one-line verdicts.
    pub markdown: String,
    /// Files to write next to the report: (file name, contents).
    pub files: Vec<(String, String)>,
}

/// Write `report.md` (all sections in order) and every section's files into `out_dir`.
pub fn write_report(out_dir: &Path, sections: &[Section]) -> Result<()> {
    std::fs::create_dir_all(out_dir).map_err(|e| SandfishError::io(out_dir, e))?;
    let mut md = String::from("# sandfish reproduction report\n\n");
    for section in sections {
        md.push_str(&format!(
            "## {}\n\n{}\n\n",
            section.title,
            section.markdown.trim_end()
        ));
        for (name, contents) in &section.files {
            write_atomically(&out_dir.join(name), contents.as_bytes())?;
        }
    }
    write_atomically(&out_dir.join("report.md"), md.as_bytes())
}
