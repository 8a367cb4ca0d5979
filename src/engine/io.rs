//! File output every layer uses: atomic writes (a temporary name in the same folder, then a
//! rename, so an interrupted run never leaves a truncated file) and markdown tables.

use crate::{Result, SandfishError};
use std::path::Path;

/// The hidden temporary name (`.NAME.tmp`, same folder) a file is written under before it is
/// renamed into place.
pub fn temporary_path(path: &Path) -> Result<std::path::PathBuf> {
    let file_name = path
        .file_name()
        .ok_or_else(|| SandfishError::io(path, "not a file path"))?
        .to_string_lossy()
        .into_owned();
    Ok(path.with_file_name(format!(".{file_name}.tmp")))
}

/// Write `contents` to `path` atomically: a temporary file in the same folder, then a rename.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = temporary_path(path)?;
    std::fs::write(&tmp, contents).map_err(|e| SandfishError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| SandfishError::io(path, e))
}

/// Render a markdown table from a header and rows of already formatted cells.
pub fn markdown_table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for row in rows {
        s.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    s
}
