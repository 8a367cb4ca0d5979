//! `sandfish reproduce`: every experiment of the paper that sandfish reproduces, each beside the
//! paper's numbers, written as `report.md` plus CSV/SVG files into one folder.

use super::{Section, write_report};
use crate::Result;
use std::path::Path;

/// Build every section of the report, in the paper's order.
pub fn sections() -> Result<Vec<Section>> {
    Ok(vec![
        super::soil_section::section()?,
        super::calibration_section::section()?,
        super::repose_section::section()?,
        super::tools_section::section()?,
    ])
}

/// Build the report and write it into `out_dir`; returns the sections written.
pub fn reproduce(out_dir: &Path) -> Result<Vec<Section>> {
    let sections = sections()?;
    write_report(out_dir, &sections)?;
    Ok(sections)
}
