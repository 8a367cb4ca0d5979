//! `sandfish` command line: parses arguments and dispatches; all work lives in the library.

mod cli;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use sandfish::Result;
use sandfish::engine::interrupt;
use std::process::ExitCode;

/// sandfish — a serial, deterministic DEM reference for soil calibration and tools in soil.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    /// No progress bar or progress lines on stderr.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reproduce every experiment of the paper at quick scale: writes DIR/report.md with each
    /// result beside the paper's value, plus the CSV and SVG files behind it.
    Reproduce {
        /// Output folder (created if missing; checked before any simulation).
        #[arg(short, long, default_value = "out")]
        out: std::path::PathBuf,
        /// Continue an earlier report in --out: its finished simulations (OUT/runs/,
        /// OUT/repose_runs/runs/) are read back, not run again.
        #[arg(long, conflicts_with = "force")]
        resume: bool,
        /// Start afresh in a used --out folder: the earlier report's files and kept runs are
        /// removed first.
        #[arg(long)]
        force: bool,
    },
    /// Closed-form soil calculators (§3.2.1, eqs 3–4, texture) and the wedge force balance (§4.2).
    #[command(subcommand)]
    Soil(cli::soil::SoilCommand),
    /// Response-surface analysis of a design table (Box–Behnken fit, ANOVA, inverse calibration).
    #[command(subcommand)]
    Rsm(cli::rsm::RsmCommand),
    /// Measure the angle of repose of a pile given as `x,y,z,radius` rows in metres, from any DEM
    /// engine (algorithm: docs/repose.md).
    ReposeAngle(cli::repose::ReposeAngleArgs),
    /// The paper's 46 calibration runs (Tables 5, 7, 8) through sandfish's repose test, beside the
    /// paper's angles, and the paper's analysis re-done on sandfish's angles (resumable).
    Calibrate(cli::calibrate::CalibrateArgs),
    /// One lifting-cylinder repose simulation at a scale preset or a repose experiment file
    /// (--scenario; docs/repose.md).
    Repose(cli::repose_run::ReposeRunArgs),
    /// Time World::step on settled beds of 1/2/3 mm soil spheres (docs/performance.md).
    Bench(cli::bench::BenchArgs),
    /// Generated tools (wedges, serrated wedges, sandfish body, cylinder, bin) as STL files.
    #[command(subcommand)]
    Geometry(cli::geometry::GeometryCommand),
    /// Wedge sweep, serrated wedges and the swinging body in a settled soil bin, at a preset
    /// scale (quick, reference, paper) or a tools experiment file (--scenario;
    /// docs/tools-in-soil.md).
    Tools(cli::tools::ToolsArgs),
    /// Run a scenario file (docs/scenario-format.md); Ctrl-C checkpoints, --resume continues.
    /// An experiment file is refused with the command that runs it.
    Run(cli::run::RunArgs),
    /// Validate a scenario file or an experiment file without running it and print a summary.
    Check(cli::run::CheckArgs),
}

/// Exit status of a process whose output pipe was closed: 128 + SIGPIPE, what a shell reports
/// for a Unix filter killed by the signal.
const CLOSED_STDOUT_STATUS: i32 = 141;

/// `sandfish … | head` closes stdout while sandfish still prints; Rust ignores SIGPIPE, so the
/// next `println!` panics ("failed printing to stdout: Broken pipe"). End quietly instead, as
/// Unix tools do; every other panic keeps the default report. Output files are written
/// atomically (`engine::io::write_atomically`), so a file stopped here is absent, never partial.
fn exit_quietly_on_closed_stdout() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .unwrap_or_default();
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(CLOSED_STDOUT_STATUS);
        }
        default_hook(info);
    }));
}

/// The parsed command line. Every subcommand takes negative numbers as values
/// (`--wet-g -5` reaches the range check instead of being read as a flag).
fn parse_command_line() -> Cli {
    fn allow_negative(cmd: clap::Command) -> clap::Command {
        cmd.allow_negative_numbers(true)
            .mut_subcommands(allow_negative)
    }
    let matches = allow_negative(Cli::command()).get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

fn main() -> ExitCode {
    exit_quietly_on_closed_stdout();
    let cli = parse_command_line();
    cli::progress::set_quiet(cli.quiet);
    let outcome = match cli.command {
        Command::Reproduce { out, resume, force } => run_reproduce(&out, resume, force),
        Command::Soil(cmd) => cli::soil::run(cmd),
        Command::Rsm(cmd) => cli::rsm::run(cmd),
        Command::ReposeAngle(args) => cli::repose::run(args),
        Command::Repose(args) => cli::repose_run::run(args),
        Command::Calibrate(args) => cli::calibrate::run(args),
        Command::Bench(args) => cli::bench::run(args),
        Command::Geometry(cmd) => cli::geometry::run(cmd),
        Command::Tools(args) => cli::tools::run(args),
        Command::Run(args) => cli::run::run(args),
        Command::Check(args) => cli::run::check(args),
    };
    if let Err(e) = &outcome {
        eprintln!("error: {e}");
    }
    if interrupt::requested() {
        // Interrupted (a run has written its checkpoint): 130, as a shell reports for SIGINT.
        ExitCode::from(interrupt::INTERRUPTED_STATUS)
    } else if outcome.is_ok() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn run_reproduce(out: &std::path::Path, resume: bool, force: bool) -> Result<()> {
    sandfish::engine::scenario::runner::prepare_run_folder("--out", out, resume, force)?;
    if force {
        let (repose_runs, finished) = sandfish::study::report::reproduce::kept_runs(out);
        finished.clear()?;
        sandfish::study::experiments::finished_runs::FinishedRuns::in_folder(&repose_runs)
            .clear()?;
    }
    let status = sandfish::study::report::reproduce::Status::default();
    let progress = cli::progress::Progress::new("reproduce");
    let sections = progress.polled(&|| (status.phase(), status.fraction()), || {
        sandfish::study::report::reproduce::reproduce(out, &status)
    })?;
    for section in &sections {
        print!("{}", cli::plain::section(&section.title, &section.markdown));
    }
    println!("report written to {}", out.join("report.md").display());
    Ok(())
}
