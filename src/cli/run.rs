//! `sandfish run SCENARIO.toml` and `sandfish check SCENARIO.toml` (docs/scenario-format.md,
//! docs/running-long-simulations.md).

use super::progress::Progress;
use clap::Args;
use sandfish::engine::scenario::Scenario;
use sandfish::engine::scenario::runner::{CHECKPOINT_FILE, RunOptions, run_scenario_reporting};
use sandfish::study::experiments::experiment_files::{
    ExperimentKind, ReposeExperiment, experiment_kind,
};
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::{Result, SandfishError};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Arguments of `sandfish run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Output folder (default: out/NAME, NAME from the scenario).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue from the checkpoint in the output folder.
    #[arg(long)]
    pub resume: bool,
    /// Stop (with a checkpoint) after this step instead of the scenario's last one.
    #[arg(long)]
    pub until_step: Option<u64>,
}

/// Arguments of `sandfish check`.
#[derive(Args)]
pub struct CheckArgs {
    /// Scenario file (TOML): a world scenario, or an experiment file (`experiment = "repose"`
    /// or `"tools"`, docs/scenario-format.md, "Experiment files").
    pub scenario: PathBuf,
}

/// The experiment a file describes (its top-level `experiment` key), `None` for a world scenario.
fn file_kind(path: &Path) -> Result<Option<ExperimentKind>> {
    let text = std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))?;
    experiment_kind(&text, &path.display().to_string())
}

/// How to run an experiment file, with its path in place of FILE.
fn commands_for(kind: ExperimentKind, path: &Path) -> String {
    kind.commands().replace("FILE", &path.display().to_string())
}

/// Validate a world scenario or an experiment file and print its summary.
pub fn check(args: CheckArgs) -> Result<()> {
    let path = &args.scenario;
    match file_kind(path)? {
        None => {
            let scenario = Scenario::from_file(path)?;
            print!("{}", scenario.summary());
            println!("{}: valid", path.display());
        }
        Some(kind) => {
            let summary = match kind {
                ExperimentKind::Repose => ReposeExperiment::from_file(path)?.summary(),
                ExperimentKind::Tools => ToolPreset::from_file(path)?.summary(),
            };
            print!("{summary}");
            println!(
                "{}: valid {} experiment file; run it with {}",
                path.display(),
                kind.key(),
                commands_for(kind, path)
            );
        }
    }
    Ok(())
}

/// Run a scenario; Ctrl-C writes a checkpoint and stops (resume with --resume). An experiment
/// file is refused with the command that runs it (it has no world of its own to step).
pub fn run(args: RunArgs) -> Result<()> {
    if let Some(kind) = file_kind(&args.scenario)? {
        return Err(SandfishError::invalid(
            "experiment",
            format!("\"{}\" in {}", kind.key(), args.scenario.display()),
            format!(
                "no `experiment` key in a world scenario for `sandfish run`; run this {} \
                 experiment file with {}",
                kind.key(),
                commands_for(kind, &args.scenario)
            ),
        ));
    }
    let scenario = Scenario::from_file(&args.scenario)?;
    let out_dir = args
        .out
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.file().name));
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&interrupt);
    ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)).map_err(|e| {
        SandfishError::Simulation {
            message: format!("cannot install the Ctrl-C handler: {e}"),
        }
    })?;
    print!("{}", scenario.summary());
    let options = RunOptions {
        out_dir: out_dir.clone(),
        resume: args.resume,
        stop_at_step: args.until_step,
    };
    let progress = Progress::new("run");
    let outcome = progress.phased(|report| {
        report("build and fill", 0.0);
        run_scenario_reporting(&scenario, &options, &interrupt, &mut |step, last| {
            report("step", step as f64 / last.max(1) as f64)
        })
    })?;
    println!(
        "step {} of {} (t = {} s), {} steps this run, {} particles removed by outflow",
        outcome.final_step,
        scenario.steps(),
        outcome.time_s,
        outcome.steps_taken,
        outcome.removed_by_outflow.len()
    );
    if outcome.interrupted {
        println!(
            "interrupted: checkpoint written to {}; continue with `sandfish run {} --out {} --resume`",
            out_dir.join(CHECKPOINT_FILE).display(),
            args.scenario.display(),
            out_dir.display()
        );
    }
    println!("outputs in {}", out_dir.display());
    Ok(())
}
