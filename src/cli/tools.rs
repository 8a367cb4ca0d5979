//! `sandfish tools`: the tools-in-soil study (wedge sweep, serrated wedges, swinging body) at a
//! chosen preset, written as a report folder (docs/tools-in-soil.md).

use super::progress::Progress;
use clap::Args;
use sandfish::Result;
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::report::tools_section::{full_options, render, run_concurrently};
use sandfish::study::report::write_report;
use std::path::PathBuf;

/// Arguments of `tools`.
#[derive(Args)]
pub struct ToolsArgs {
    /// Scale: quick, reference or paper (the files
    /// src/study/presets/tools_SCALE.toml).
    #[arg(long, default_value = "quick")]
    preset: String,
    /// A tools experiment file (docs/scenario-format.md, "Experiment files") instead of
    /// --preset.
    #[arg(long, conflicts_with = "preset")]
    scenario: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/tools")]
    out: PathBuf,
    /// Wedge angles to sweep (degrees, must include 40); default: the preset's 20..90.
    #[arg(long, value_delimiter = ',')]
    angles: Option<Vec<f64>>,
    /// Serrated wedges to run (letters a–h, e.g. `be`; empty: none).
    #[arg(long, default_value = "abcdefgh")]
    serrated: String,
    /// Skip the larger-bin check.
    #[arg(long)]
    no_larger_bin: bool,
    /// Skip the swinging body.
    #[arg(long)]
    no_swing: bool,
    /// Write VTK snapshots (40° wedge first seed, swing) into this folder.
    #[arg(long)]
    vtk_dir: Option<PathBuf>,
    /// Interval between VTK snapshots (s).
    #[arg(long, default_value_t = 0.01)]
    vtk_interval: f64,
}

/// Run the study and write `report.md` with its files into `--out`.
pub fn run(args: ToolsArgs) -> Result<()> {
    let preset = match &args.scenario {
        Some(path) => ToolPreset::from_file(path)?,
        None => ToolPreset::by_name(&args.preset)?,
    };
    let mut opts = full_options(preset);
    if let Some(a) = args.angles {
        opts.angles_deg = a;
    }
    opts.serrated = args.serrated.chars().collect();
    opts.larger_bin = !args.no_larger_bin;
    if args.no_swing {
        opts.swing_seeds.clear();
    }
    opts.vtk = args.vtk_dir.map(|d| (d, args.vtk_interval));
    let started = std::time::Instant::now();
    let progress = Progress::new("tools");
    let study = run_concurrently(&opts, &|phase, f| progress.update(phase, f));
    progress.finish();
    let study = study?;
    let section = render(&study)?;
    println!("## {}\n\n{}", section.title, section.markdown.trim_end());
    write_report(&args.out, &[section])?;
    eprintln!(
        "report written to {} in {:.1} s",
        args.out.join("report.md").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
