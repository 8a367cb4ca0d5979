//! `sandfish calibrate --design paper`: the paper's 46 calibration runs through sandfish's
//! repose test, compared with the paper's angles, and the paper's analysis re-done.

use super::checks::as_flag;
use super::progress::Progress;
use clap::Args;
use sandfish::engine::io::{prepare_output_folder, write_atomically};
use sandfish::study::experiments::experiment_files::ReposeExperiment;
use sandfish::study::experiments::repose::ReposePreset;
use sandfish::study::repose_design::calibrate::{CalibrateOutcome, calibrate};
use sandfish::study::repose_design::config::{CalibrateConfig, ReplicatePackings, SeedSubset};
use sandfish::study::repose_design::reading::DesignReading;
use sandfish::study::repose_design::results_table::{parity_plot, results_csv};
use sandfish::study::repose_design::runner::{RunCounts, RunnerOptions};
use sandfish::study::repose_design::tasks::MAX_SEEDS;
use sandfish::{Result, SandfishError};
use std::path::PathBuf;
use std::sync::Arc;

/// Arguments of `calibrate`.
#[derive(Args)]
pub struct CalibrateArgs {
    /// Design to run: `paper` (Tables 5, 7 and 8, plus the Table 9 set).
    #[arg(long, default_value = "paper")]
    design: String,
    /// Scale preset: quick, reference or paper (the files
    /// src/study/presets/repose_SCALE.toml).
    #[arg(long, default_value = "quick")]
    scale: String,
    /// A repose experiment file (docs/scenario-format.md, "Experiment files") instead of
    /// --scale: its preset (its [factors] and seed are not used: the design gives the sets and
    /// --seeds the seeds). Its `name` labels the results; resuming checks it.
    #[arg(long, conflicts_with = "scale")]
    scenario: Option<PathBuf>,
    /// Packing seeds per run: 1..=N, N ≤ 10 000 (shifted for repeats under --replicate-packings
    /// distinct).
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Runs that get all N seeds (the others run at their first): all, pb (12 PB runs + Table
    /// 9), table9, or a comma list of run ids (e.g. bbd02: replicates of Table 8's centre point).
    #[arg(long, default_value = "pb")]
    seed_subset: String,
    /// Only these runs: a comma list of ids (pb01..pb12, sa1..sa5, bbd01..bbd29, table9);
    /// default all. The paper's analysis needs every run.
    #[arg(long, value_delimiter = ',')]
    runs: Option<Vec<String>>,
    /// Output folder (created if missing, checked before any simulation; runs/ holds one CSV
    /// per finished run; rerunning resumes).
    #[arg(short, long, default_value = "out/calibrate")]
    out: PathBuf,
    /// Simulations run at the same time (each one serial), ≥ 1.
    #[arg(short, long, default_value_t = 2)]
    jobs: usize,
    /// Skip the verification run at the recalibrated 53° solution.
    #[arg(long, conflicts_with = "verify_seeds")]
    no_verify: bool,
    /// Packing seeds 1..=N of the verification run (0: none, N ≤ 10 000) [default: --seeds]. Seeds already
    /// in the folder are read back, so raising N on a finished folder runs only the new seeds.
    #[arg(long)]
    verify_seeds: Option<u64>,
    /// Multiply every run's surface energy K by this (investigation: 0 = no cohesion).
    #[arg(long, default_value_t = 1.0)]
    surface_energy_factor: f64,
    /// Read the friction columns as printed (E, H static; F, J rolling) or exchanged:
    /// swapped-pp (E ↔ F) or swapped-all (E ↔ F, H ↔ J). Investigation of docs/repose.md.
    #[arg(long, default_value = "printed")]
    friction_reading: String,
    /// Packings of repeated design points (Table 8's five centre points): shared (each repeat
    /// at seeds 1..N, identical runs) or distinct (the i-th repeat at seeds i·N+1..i·N+N, its
    /// own packing as in EDEM; only i·N+1 outside --seed-subset: gives the Box–Behnken fit a
    /// pure error).
    #[arg(long, default_value = "shared")]
    replicate_packings: String,
}

/// An error on a `calibrate.NAME` setting named by its flag `--NAME` (hyphenated).
fn config_key_as_flag(e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter {
            field,
            value,
            allowed,
        } if field.starts_with("calibrate.") => SandfishError::InvalidParameter {
            field: format!("--{}", field["calibrate.".len()..].replace('_', "-")),
            value,
            allowed,
        },
        other => other,
    }
}

/// Refuses counts and factors outside their ranges, in the flags' terms, before any work.
fn check_counts(args: &CalibrateArgs) -> Result<()> {
    if args.design != "paper" {
        return Err(SandfishError::invalid("--design", &args.design, "paper"));
    }
    if args.jobs == 0 {
        return Err(SandfishError::invalid("--jobs", 0, "at least 1"));
    }
    for (flag, n) in [
        ("--seeds", Some(args.seeds)),
        ("--verify-seeds", args.verify_seeds),
    ] {
        match n {
            Some(n) if n > MAX_SEEDS || (n == 0 && flag == "--seeds") => {
                let low = if flag == "--seeds" { 1 } else { 0 };
                return Err(SandfishError::invalid(
                    flag,
                    n,
                    format!("{low} ..= {MAX_SEEDS} packing seeds"),
                ));
            }
            _ => {}
        }
    }
    let f = args.surface_energy_factor;
    if !(f.is_finite() && f >= 0.0) {
        return Err(SandfishError::invalid(
            "--surface-energy-factor",
            f,
            "finite and >= 0 (a multiplier of K)",
        ));
    }
    Ok(())
}

/// Run, write results.csv, parity.svg, summary.md; print the summary.
pub fn run(args: CalibrateArgs) -> Result<()> {
    check_counts(&args)?;
    let seed_subset = match args.seed_subset.as_str() {
        "all" => SeedSubset::All,
        "pb" => SeedSubset::PlackettBurmanAndTable9,
        "table9" => SeedSubset::Table9,
        list => SeedSubset::Listed(list.split(',').map(|id| id.trim().to_string()).collect()),
    };
    let readings = vec![
        DesignReading::SurfaceEnergyScaled(args.surface_energy_factor),
        DesignReading::friction_from_name(&args.friction_reading)
            .map_err(|e| as_flag("--friction-reading", e))?,
    ];
    let replicate_packings = ReplicatePackings::from_name(&args.replicate_packings)
        .map_err(|e| as_flag("--replicate-packings", e))?;
    let (preset, source) = match &args.scenario {
        Some(path) => (
            ReposeExperiment::from_file(path)?.preset,
            format!("--scenario {}", path.display()),
        ),
        None => (
            ReposePreset::by_name(&args.scale).map_err(|e| as_flag("--scale", e))?,
            format!("--scale {}", args.scale),
        ),
    };
    prepare_output_folder("--out", &args.out)?;
    let started = std::time::Instant::now();
    let counts = Arc::new(RunCounts::default());
    let config = CalibrateConfig {
        preset: preset.clone(),
        seeds: args.seeds,
        seed_subset,
        only_runs: args.runs.clone(),
        runner: RunnerOptions {
            out_dir: Some(args.out.clone()),
            jobs: args.jobs,
            progress: Some(Arc::clone(&counts)),
        },
        verify_seeds: if args.no_verify {
            0
        } else {
            args.verify_seeds.unwrap_or(args.seeds)
        },
        readings,
        replicate_packings,
    };
    let status = || {
        let (done, total) = counts.get();
        (
            format!("{done}/{total} runs"),
            done as f64 / total.max(1) as f64,
        )
    };
    let progress = Progress::new("calibrate");
    let outcome = progress
        .polled(&status, || calibrate(&config))
        .map_err(config_key_as_flag)?;
    let md = summary_markdown(
        &args,
        &source,
        &preset,
        &outcome,
        started.elapsed().as_secs_f64(),
    );
    write_atomically(
        &args.out.join("results.csv"),
        results_csv(&outcome.summaries).as_bytes(),
    )?;
    write_atomically(
        &args.out.join("parity.svg"),
        parity_plot(&outcome.summaries, &preset.name)
            .to_svg()
            .as_bytes(),
    )?;
    write_atomically(&args.out.join("summary.md"), md.as_bytes())?;
    print!("{}", super::plain::to_plain(&md));
    Ok(())
}

/// `summary.md`: the command line that made it, the run count and wall times, and the outcome's
/// markdown.
fn summary_markdown(
    args: &CalibrateArgs,
    source: &str,
    preset: &ReposePreset,
    outcome: &CalibrateOutcome,
    elapsed_s: f64,
) -> String {
    format!(
        "# sandfish calibrate --design paper {source} (preset `{}`) --seeds {} --seed-subset {}{}{} --jobs {} \
         --surface-energy-factor {} --friction-reading {} --replicate-packings {}\n\n\
         Runs: {} simulations, {:.0} s of wall time summed over their own clocks (recorded in \
         {}/runs, kept when a finished run is read back); wall time of this invocation: {:.0} s \
         (finished runs are not recomputed).\n\n{}",
        preset.name,
        args.seeds,
        args.seed_subset,
        args.runs
            .as_ref()
            .map_or(String::new(), |ids| format!(" --runs {}", ids.join(","))),
        match (args.no_verify, args.verify_seeds) {
            (true, _) => " --no-verify".to_string(),
            (false, Some(n)) => format!(" --verify-seeds {n}"),
            (false, None) => String::new(),
        },
        args.jobs,
        args.surface_energy_factor,
        args.friction_reading,
        args.replicate_packings,
        outcome.records.len(),
        outcome.records.iter().map(|r| r.wall_s).sum::<f64>(),
        args.out.display(),
        elapsed_s,
        outcome.markdown(preset)
    )
}
