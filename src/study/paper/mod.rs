//! Typed loader for the tables of the paper, transcribed in `paper_data/` (see its README for
//! where each file comes from). The CSV files are embedded in the binary with `include_str!`, so
//! `sandfish reproduce` works from any directory; code and tests read the tables, never retype them.

pub mod calibration_tables;
pub mod soil_tables;
pub mod tool_tables;

use crate::{Result, SandfishError};
use serde::de::DeserializeOwned;

/// Parse an embedded CSV table (`name` is its file name in `paper_data/`, used in error messages)
/// into typed rows. Lines starting with `#` are comments.
pub fn parse_table<T: DeserializeOwned>(name: &str, text: &str) -> Result<Vec<T>> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    reader
        .deserialize()
        .enumerate()
        .map(|(row, record)| {
            record.map_err(|e| SandfishError::Format {
                path: format!("paper_data/{name}"),
                message: format!("data row {}: {e}", row + 1),
            })
        })
        .collect()
}
