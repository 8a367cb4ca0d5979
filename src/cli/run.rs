//! `sandfish run SCENARIO.toml` and `sandfish check SCENARIO.toml` (docs/scenario-format.md,
//! docs/running-long-simulations.md).

use super::progress::Progress;
use clap::Args;
use sandfish::engine::interrupt;
use sandfish::engine::scenario::runner::{
    CHECKPOINT_FILE, RunOptions, prepare_run_folder, run_scenario_reporting,
};
use sandfish::engine::scenario::schema::ScenarioFile;
use sandfish::engine::scenario::{Scenario, check_name};
use sandfish::study::experiments::experiment_files::{
    ExperimentKind, ReposeExperiment, experiment_kind,
};
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::{Result, SandfishError};
use std::path::{Path, PathBuf};

/// Arguments of `sandfish run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Output folder (default: out/NAME, NAME from the scenario). It must be empty or new unless
    /// --resume or --force is given.
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Continue from the checkpoint in the output folder.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Start afresh in a folder that holds an earlier run: its files (.csv, .vtk, .vtp, .vtu,
    /// .pvd, .bin, .md, .tmp) are removed first.
    #[arg(long)]
    pub force: bool,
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

/// The `name` of a scenario file, checked as a folder name, read without validating the rest
/// (validation, with its fills, comes after the output folder is known to be usable).
fn scenario_name(path: &Path) -> Result<String> {
    let text = std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))?;
    let file: ScenarioFile = toml::from_str(&text).map_err(|e| SandfishError::Format {
        path: path.display().to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    check_name(&file.name)?;
    Ok(file.name)
}

/// How to run an experiment file, with its path in place of FILE.
fn commands_for(kind: ExperimentKind, path: &Path) -> String {
    kind.commands().replace("FILE", &path.display().to_string())
}

/// Validate a world scenario or an experiment file and print its summary. A world scenario is
/// validated as `run` validates it: its fills are made, its world is built and its first step
/// taken, so what `run` would stop on at once is reported here. Ctrl-C stops a long fill.
pub fn check(args: CheckArgs) -> Result<()> {
    interrupt::install_handler()?;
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

/// Run a scenario; Ctrl-C writes a checkpoint and stops (resume with --resume; exit status 130).
/// Ctrl-C during the fills and the world's set-up stops them at once. An experiment file is
/// refused with the command that runs it (it has no world of its own to step).
pub fn run(args: RunArgs) -> Result<()> {
    interrupt::install_handler()?;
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
    // The folder is checked before the fills: a folder that cannot take the run fails at once.
    let out_dir = match &args.out {
        Some(dir) => dir.clone(),
        None => PathBuf::from("out").join(scenario_name(&args.scenario)?),
    };
    prepare_run_folder("--out", &out_dir, args.resume, args.force)?;
    let scenario = Scenario::from_file(&args.scenario)?;
    print!("{}", scenario.summary());
    let options = RunOptions {
        out_dir: out_dir.clone(),
        resume: args.resume,
        stop_at_step: args.until_step,
    };
    let progress = Progress::new("run");
    let outcome = progress.phased(|report| {
        report("build and fill", 0.0);
        run_scenario_reporting(&scenario, &options, interrupt::flag(), &mut |step, last| {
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
