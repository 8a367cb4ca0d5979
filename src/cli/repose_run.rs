//! `sandfish repose`: one lifting-cylinder repose simulation (docs/repose.md, "Simulation set-up").

use super::checks::{as_flag, in_range, positive};
use super::plain;
use super::progress::Progress;
use clap::Args;
use sandfish::engine::io::write_atomically;
use sandfish::engine::scenario::runner::prepare_run_folder;
use sandfish::study::analysis::repose_angle::{PileParticle, pile_csv};
use sandfish::study::experiments::experiment_files::ReposeExperiment;
use sandfish::study::experiments::finished_runs::FinishedRuns;
use sandfish::study::experiments::repose::{
    ReposeFactors, ReposePreset, ReposeRun, TimeStepRule, run_repose_kept,
};
use sandfish::{Result, SandfishError};
use std::path::PathBuf;

/// Arguments of `repose`.
#[derive(Args)]
pub struct ReposeRunArgs {
    /// Scale preset: quick, reference or paper (the files
    /// src/study/presets/repose_SCALE.toml).
    #[arg(long, default_value = "quick")]
    scale: String,
    /// A repose experiment file (docs/scenario-format.md, "Experiment files") instead of
    /// --scale: its preset, [factors] and seed; --set and --seed still override the last two.
    #[arg(long, conflicts_with_all = ["scale", "k", "radius_mm", "fill_mm", "lift_speed", "dt_fraction"])]
    scenario: Option<PathBuf>,
    /// Parameter set: `table9`, `centre` (Table 4 level 0) or ten comma-separated values
    /// A,B,C,D,E,F,G,H,J,K in the paper's units (C in MPa, K in J/m²) [default: table9, or the
    /// --scenario file's [factors]].
    #[arg(long, allow_hyphen_values = true)]
    set: Option<String>,
    /// Packing seed [default: 1, or the --scenario file's seed].
    #[arg(long)]
    seed: Option<u64>,
    /// Override the preset's coarse-graining factor k (> 0).
    #[arg(long)]
    k: Option<f64>,
    /// Override the preset's cylinder radius (mm, > 0).
    #[arg(long)]
    radius_mm: Option<f64>,
    /// Override the preset's fill height (mm, > 0).
    #[arg(long)]
    fill_mm: Option<f64>,
    /// Override the preset's lift speed (m/s, > 0).
    #[arg(long)]
    lift_speed: Option<f64>,
    /// Override the preset's time step as a fraction of the stability bound, in (0, 1].
    #[arg(long)]
    dt_fraction: Option<f64>,
    /// Output folder (optional; created if missing and checked before the simulation):
    /// fill.csv (the settled fill before the lift) and pile.csv (the final pile), both
    /// `x,y,z,radius` in m, pile.vtk, and, when the pile has an angle, profile.csv and
    /// profile.svg.
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Continue the earlier run in --out: what it finished (OUT/runs/) is read back, not
    /// recomputed.
    #[arg(long, conflicts_with = "force")]
    resume: bool,
    /// Start afresh in a used --out folder: its run files and OUT/runs/ are removed first.
    #[arg(long)]
    force: bool,
}

fn parse_set(text: &str) -> Result<ReposeFactors> {
    match text {
        "table9" => Ok(ReposeFactors::table9()),
        "centre" => Ok(ReposeFactors::table4_centre()),
        _ => {
            let values: Vec<f64> = text
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| {
                    SandfishError::invalid("--set", text, "table9, centre or 10 numbers")
                })?;
            let arr: [f64; 10] = values
                .try_into()
                .map_err(|_| SandfishError::invalid("--set", text, "exactly 10 numbers A..K"))?;
            Ok(ReposeFactors::from_paper_columns(arr))
        }
    }
}

/// The preset of `--scale` or `--scenario` with the overrides applied, each checked in the unit
/// of its flag.
fn preset_with_overrides(args: &ReposeRunArgs, mut preset: ReposePreset) -> Result<ReposePreset> {
    if let Some(k) = args.k {
        preset.coarse_grain_k = positive("--k", k, "(coarse-graining factor)")?;
    }
    if let Some(r) = args.radius_mm {
        preset.cylinder_radius_m = positive("--radius-mm", r, "mm")? * 1e-3;
    }
    if let Some(h) = args.fill_mm {
        preset.fill_height_m = positive("--fill-mm", h, "mm")? * 1e-3;
    }
    if let Some(v) = args.lift_speed {
        preset.lift_speed_m_s = positive("--lift-speed", v, "m/s")?;
    }
    if let Some(f) = args.dt_fraction {
        let f = in_range("--dt-fraction", f, "of the stability bound", 0.0, 1.0, true)?;
        preset.time_step = TimeStepRule::StabilityFraction(f);
    }
    Ok(preset)
}

/// Run, print the summary, write the files. Flags and the output folder are checked first.
pub fn run(args: ReposeRunArgs) -> Result<()> {
    let base = match &args.scenario {
        Some(path) => ReposeExperiment::from_file(path)?,
        None => ReposeExperiment {
            description: String::new(),
            preset: ReposePreset::by_name(&args.scale).map_err(|e| as_flag("--scale", e))?,
            factors: ReposeFactors::table9(),
            seed: 1,
        },
    };
    let preset = preset_with_overrides(&args, base.preset)?;
    let factors = match &args.set {
        Some(set) => parse_set(set)?,
        None => base.factors,
    };
    // With --out, each finished phase is kept in OUT/runs/: the same command with --resume
    // continues an interrupted run from its last finished phase.
    let finished = match &args.out {
        Some(dir) => {
            prepare_run_folder("--out", dir, args.resume, args.force)?;
            let store = FinishedRuns::in_folder(dir);
            if args.force {
                store.clear()?;
            }
            Some(store)
        }
        None => None,
    };
    let fill_height_m = preset.fill_height_m;
    let run = ReposeRun {
        factors,
        preset,
        seed: args.seed.unwrap_or(base.seed),
    };
    let progress = Progress::new("repose");
    let outcome = progress.phased(|report| run_repose_kept(&run, finished.as_ref(), report))?;
    println!("{}", outcome.summary());
    if let Some(dir) = &args.out {
        write_atomically(
            &dir.join("fill.csv"),
            pile_csv(&outcome.settled_fill).as_bytes(),
        )?;
        write_atomically(&dir.join("pile.csv"), pile_csv(&outcome.pile).as_bytes())?;
        write_atomically(
            &dir.join("pile.vtk"),
            outcome.pile_vtk("sandfish repose pile")?.as_bytes(),
        )?;
    }
    let Ok(measurement) = &outcome.measurement else {
        // The summary above gave the reason once; say what the pile looks like. A column that
        // stood is a result (exit 0); a collapsed pile without an angle is a failure.
        return match no_angle_note(&outcome.pile, fill_height_m) {
            (true, note) => {
                println!("{note}");
                Ok(())
            }
            (false, note) => Err(SandfishError::Numerical { message: note }),
        };
    };
    print!("{}", plain::to_plain(&measurement.summary_markdown()));
    if let Some(dir) = &args.out {
        write_atomically(
            &dir.join("profile.csv"),
            measurement.profile_csv().as_bytes(),
        )?;
        write_atomically(
            &dir.join("profile.svg"),
            measurement.profile_plot().to_svg().as_bytes(),
        )?;
        println!("wrote {}", dir.display());
    }
    Ok(())
}

/// Fraction of the fill height above which a pile without an angle is a column that stood.
const STANDING_FRACTION: f64 = 0.8;

/// What a pile without a measurable angle is: a column that stood after the lift (its top still
/// near the fill height; typical of strong cohesion, docs/investigations/repose-paper-model.md)
/// or a pile too low or too sparse for the fit (`false`).
fn no_angle_note(pile: &[PileParticle], fill_height_m: f64) -> (bool, String) {
    let top_m = pile
        .iter()
        .map(|p| p.position_m.z + p.radius_m)
        .fold(0.0, f64::max);
    let stood = top_m >= STANDING_FRACTION * fill_height_m;
    let note = if stood {
        format!(
            "the column stood: after the lift its top is {:.1} mm high, against a fill of {:.1} mm, \
             so there is no slope to measure: this set forms a standing column, not a pile",
            top_m * 1e3,
            fill_height_m * 1e3
        )
    } else {
        format!(
            "the pile collapsed to {:.1} mm (fill {:.1} mm) but its surface gives no angle \
             (see the reason above)",
            top_m * 1e3,
            fill_height_m * 1e3
        )
    };
    (stood, note)
}
