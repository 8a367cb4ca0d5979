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
use crate::study::experiments::finished_runs::FinishedRuns;
use crate::study::experiments::presets::ToolPreset;
use crate::study::experiments::study::{StudyOptions, ToolStudy, check_options, run_study};
use crate::study::experiments::swing_study::{SwingSeeds, swing_ensemble};
use crate::{Result, SandfishError};
use std::sync::atomic::{AtomicU64, Ordering};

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

/// CPU of one quick swing seed (its bed and eight periods) in units of one wedge run or bed
/// settle, for the progress fraction: ≈ 125 s against ≈ 1.6 s (docs/runtimes.md).
const SWING_SEED_UNITS: f64 = 75.0;

/// Run `opts`: the wedges on this thread and the swings (each settling its own bed) on theirs,
/// at the same time; the study is what [`run_study`] gives for `opts`, bit for bit.
/// `progress(phase, fraction of the whole)` is called from both.
pub fn run_concurrently(
    opts: &StudyOptions,
    progress: &(dyn Fn(&str, f64) + Sync),
) -> Result<ToolStudy> {
    check_options(opts)?;
    let wedges = StudyOptions {
        swing_seeds: Vec::new(),
        ..opts.clone()
    };
    let seeds = opts.preset.seeds.len();
    let weights = [
        (seeds * (1 + opts.angles_deg.len() + opts.serrated.len())
            + 2 * usize::from(opts.larger_bin)) as f64,
        SWING_SEED_UNITS * opts.swing_seeds.len() as f64,
    ];
    let parts = [AtomicU64::new(0), AtomicU64::new(0)];
    let report = |part: usize, phase: &str, fraction: f64| {
        parts[part].store(fraction.to_bits(), Ordering::Relaxed);
        let done: f64 = (0..2)
            .map(|i| weights[i] * f64::from_bits(parts[i].load(Ordering::Relaxed)))
            .sum();
        progress(phase, done / (weights[0] + weights[1]));
    };
    let (study, swing) = std::thread::scope(|scope| {
        let swing = (!opts.swing_seeds.is_empty()).then(|| {
            scope.spawn(|| {
                let seeds = SwingSeeds {
                    preset: &opts.preset,
                    seeds: &opts.swing_seeds,
                    vtk: opts.vtk.as_ref(),
                    finished: opts.finished.as_ref(),
                };
                swing_ensemble(seeds, &mut |phase, f| report(1, phase, f))
            })
        });
        let study = run_study(&wedges, &mut |phase, f| report(0, phase, f));
        (study, swing.map(|h| h.join()))
    });
    let swing = match swing {
        None => None,
        Some(Ok(ensemble)) => Some(ensemble?),
        Some(Err(_)) => {
            return Err(SandfishError::Numerical {
                message: "the swing thread panicked".into(),
            });
        }
    };
    Ok(ToolStudy { swing, ..study? })
}

/// The section at quick scale (the `reproduce` default).
pub fn section(
    progress: &(dyn Fn(&str, f64) + Sync),
    finished: Option<FinishedRuns>,
) -> Result<Section> {
    let opts = StudyOptions {
        finished,
        ..full_options(ToolPreset::quick())
    };
    let study = run_concurrently(&opts, progress)?;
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
