//! File output every layer uses: atomic writes (a temporary name in the same folder, then a
//! rename, so an interrupted run never leaves a truncated file), the check that an output
//! folder can be written, and markdown tables.

use crate::{Result, SandfishError};
use std::path::{Path, PathBuf};

/// The hidden temporary name (`.NAME.tmp`, same folder) a file is written under before it is
/// renamed into place. A path without a file name (`.`, `..`, `/`) is refused.
pub fn temporary_path(path: &Path) -> Result<PathBuf> {
    let file_name = match path.file_name() {
        Some(name) if !path.as_os_str().to_string_lossy().ends_with('/') => name,
        _ => {
            return Err(SandfishError::io(
                path,
                "not a file path (it names a folder)",
            ));
        }
    };
    Ok(path.with_file_name(format!(".{}.tmp", file_name.to_string_lossy())))
}

/// Write `contents` to `path` atomically: a temporary file in the same folder, then a rename.
/// A path that names a folder is refused before anything is written; on any failure the
/// temporary file is removed and the error names `path`, the file the caller asked for.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    if path.is_dir() {
        return Err(SandfishError::io(
            path,
            "is a folder; give the path of a file to write",
        ));
    }
    let tmp = temporary_path(path)?;
    let written = std::fs::write(&tmp, contents).and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        // The temporary file may not exist (the folder is missing or read-only): nothing to do.
        let _ = std::fs::remove_file(&tmp);
        SandfishError::io(path, format!("cannot write the file: {e}"))
    })
}

/// Makes sure `dir` is a folder sandfish can write into, before any work: creates it (and its
/// parents) if missing, refuses a path that is a file or a device, and probes that a file can be
/// created in it. `flag` names the option or key the folder came from (`--out`).
pub fn prepare_output_folder(flag: &str, dir: &Path) -> Result<()> {
    let refuse = |why: String| SandfishError::invalid(flag, dir.display(), why);
    if dir.exists() && !dir.is_dir() {
        return Err(refuse(
            "an output folder, but this path exists and is not a folder".into(),
        ));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| refuse(format!("a folder that can be created: {e}")))?;
    let probe = dir.join(format!(".sandfish-write-probe-{}.tmp", std::process::id()));
    std::fs::write(&probe, b"")
        .map_err(|e| refuse(format!("a folder that can be written: {e}")))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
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
