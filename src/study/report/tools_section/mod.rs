//! Report section "Tools in soil": the Figure 10 wedge sweep, the Table 11 serrated wedges with
//! their 2³ factorial analysis, the pressure maps and the swinging body (Figure 8), each beside
//! the paper's numbers (`docs/tools-in-soil.md`).
//!
//! - [`cells`]: the cells and CSV text the parts share.
//! - [`beds`]: the preset, the soil model and the settled beds.
//! - [`sweep`]: the wedge-angle sweep (Figure 10).
//! - [`serrated`]: the serrated wedges (Table 11), their factorial and pressure maps.
//! - [`bin_check`]: the 40° wedge in a larger bin.
//! - [`swing`]: the swinging body (Figure 8).

mod beds;
mod bin_check;
mod cells;
mod serrated;
mod sweep;
mod swing;

use super::Section;
use crate::Result;
use crate::study::experiments::presets::ToolPreset;
use crate::study::experiments::study::{StudyOptions, ToolStudy, run_study};
use indicatif::{ProgressBar, ProgressStyle};

/// The full study at `preset` with every angle, all eight serrated wedges, the larger-bin check
/// and the swing at every seed.
pub fn full_options(preset: ToolPreset) -> StudyOptions {
    StudyOptions {
        angles_deg: preset.sweep_angles_deg.clone(),
        serrated: "abcdefgh".chars().collect(),
        larger_bin: true,
        swing_seeds: preset.seeds.clone(),
        vtk: None,
        finished: None,
        preset,
    }
}

/// Run `opts` with a progress bar on stderr.
pub fn run_with_progress(opts: &StudyOptions) -> Result<ToolStudy> {
    let bar = ProgressBar::new(1000);
    if let Ok(style) = ProgressStyle::with_template("tools [{elapsed_precise}] {bar:30} {msg}") {
        bar.set_style(style);
    }
    let study = run_study(opts, &mut |stage, fraction| {
        bar.set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
        if bar.message() != stage {
            bar.set_message(stage.to_string());
        }
    });
    bar.finish_and_clear();
    study
}

/// The section at quick scale (the `reproduce` default).
pub fn section() -> Result<Section> {
    let study = run_with_progress(&full_options(ToolPreset::quick()))?;
    render(&study)
}
/// Markdown, CSV and SVG of a finished study.
pub fn render(study: &ToolStudy) -> Result<Section> {
    let mut md = String::new();
    let mut files = Vec::new();
    beds::preset_and_beds(&mut md, &mut files, study);
    beds::failed_runs(&mut md, study);
    sweep::sweep_table(&mut md, &mut files, study)?;
    sweep::steady_state(&mut md, &mut files, study);
    sweep::sweep_minimum(&mut md, study);
    sweep::sweep_plot(&mut md, &mut files, study)?;
    serrated::serrated_section(&mut md, &mut files, study)?;
    bin_check::larger_bin(&mut md, study);
    if let Some(ens) = &study.swing {
        swing::swing_section(&mut md, &mut files, &study.preset, ens);
    }
    Ok(Section {
        title: "Tools in soil: wedges, serrated wedges, swinging body".into(),
        markdown: md,
        files,
    })
}
