//! `sandfish tools`: the tools-in-soil study (wedge sweep, serrated wedges, swinging body) at a
//! chosen preset, written as a report folder (docs/tools-in-soil.md).

use super::checks::{as_flag, in_range, positive, serrated_letters};
use super::plain;
use super::progress::Progress;
use clap::Args;
use sandfish::engine::io::prepare_output_folder;
use sandfish::engine::scenario::runner::prepare_run_folder;
use sandfish::study::experiments::finished_runs::FinishedRuns;
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::report::tools_section::{full_options, render, run_concurrently};
use sandfish::study::report::write_report;
use sandfish::{Result, SandfishError};
use std::path::PathBuf;

/// Arguments of `tools`.
#[derive(Args)]
pub struct ToolsArgs {
    /// Scale preset: quick, reference or paper (the files
    /// src/study/presets/tools_SCALE.toml).
    #[arg(long, alias = "preset", default_value = "quick")]
    scale: String,
    /// A tools experiment file (docs/scenario-format.md, "Experiment files") instead of
    /// --scale.
    #[arg(long, conflicts_with = "scale")]
    scenario: Option<PathBuf>,
    /// Output folder (created if missing; checked before any simulation).
    #[arg(short, long, default_value = "out/tools")]
    out: PathBuf,
    /// Continue the earlier run in --out: what it finished (OUT/runs/) is read back, not
    /// recomputed.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Start afresh in a used --out folder: its run files and OUT/runs/ are removed first.
    #[arg(long)]
    force: bool,
    /// Wedge angles to sweep (degrees, must include 40); default: the preset's 20..90.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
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
    /// Interval between VTK snapshots (s, > 0).
    #[arg(long, default_value_t = 0.01)]
    vtk_interval: f64,
}

/// Wedge angles of `--angles`: each in (0, 90] degrees, 40° among them (the normalisation).
fn sweep_angles(angles: Vec<f64>) -> Result<Vec<f64>> {
    for &a in &angles {
        in_range("--angles", a, "degrees", 0.0, 90.0, true)?;
    }
    if !angles.contains(&40.0) {
        return Err(SandfishError::invalid(
            "--angles",
            format!("{angles:?} degrees"),
            "a list that includes 40 (the reference wedge every result is normalised by)",
        ));
    }
    Ok(angles)
}

/// Run the study and write `report.md` with its files into `--out`. Every flag and both
/// folders are checked before the first simulation.
pub fn run(args: ToolsArgs) -> Result<()> {
    let preset = match &args.scenario {
        Some(path) => ToolPreset::from_file(path)?,
        None => ToolPreset::by_name(&args.scale).map_err(|e| as_flag("--scale", e))?,
    };
    let mut opts = full_options(preset);
    if let Some(a) = args.angles {
        opts.angles_deg = sweep_angles(a)?;
    }
    opts.serrated = serrated_letters("--serrated", &args.serrated)?;
    opts.larger_bin = !args.no_larger_bin;
    if args.no_swing {
        opts.swing_seeds.clear();
    }
    positive("--vtk-interval", args.vtk_interval, "s")?;
    prepare_run_folder("--out", &args.out, args.resume, args.force)?;
    let finished = FinishedRuns::in_folder(&args.out);
    if args.force {
        finished.clear()?;
    }
    if let Some(dir) = &args.vtk_dir {
        prepare_output_folder("--vtk-dir", dir)?;
    }
    opts.vtk = args.vtk_dir.map(|d| (d, args.vtk_interval));
    opts.finished = Some(finished);
    let started = std::time::Instant::now();
    let progress = Progress::new("tools");
    let study = run_concurrently(&opts, &|phase, f| progress.update(phase, f));
    progress.finish();
    let study = study?;
    let section = render(&study)?;
    print!("{}", plain::section(&section.title, &section.markdown));
    write_report(&args.out, &[section])?;
    eprintln!(
        "report written to {} in {:.1} s",
        args.out.join("report.md").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
