//! `sandfish repose`: one lifting-cylinder repose simulation (docs/repose.md, "Simulation set-up").

use super::progress::Progress;
use clap::Args;
use sandfish::Result;
use sandfish::engine::io::write_atomically;
use sandfish::study::analysis::repose_angle::pile_csv;
use sandfish::study::experiments::experiment_files::ReposeExperiment;
use sandfish::study::experiments::repose::{
    ReposeFactors, ReposePreset, ReposeRun, TimeStepRule, run_repose_reporting,
};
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
    #[arg(long)]
    set: Option<String>,
    /// Packing seed [default: 1, or the --scenario file's seed].
    #[arg(long)]
    seed: Option<u64>,
    /// Override the preset's coarse-graining factor k.
    #[arg(long)]
    k: Option<f64>,
    /// Override the preset's cylinder radius (mm).
    #[arg(long)]
    radius_mm: Option<f64>,
    /// Override the preset's fill height (mm).
    #[arg(long)]
    fill_mm: Option<f64>,
    /// Override the preset's lift speed (m/s).
    #[arg(long)]
    lift_speed: Option<f64>,
    /// Override the preset's time step as a fraction of the stability bound.
    #[arg(long)]
    dt_fraction: Option<f64>,
    /// Output folder (optional): fill.csv (the settled fill before the lift) and pile.csv (the
    /// final pile), both `x,y,z,radius` in m, pile.vtk, and, when the pile has an angle,
    /// profile.csv and profile.svg.
    #[arg(long)]
    out: Option<PathBuf>,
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
                    sandfish::SandfishError::invalid(
                        "repose.set",
                        text,
                        "table9, centre or 10 numbers",
                    )
                })?;
            let arr: [f64; 10] = values.try_into().map_err(|_| {
                sandfish::SandfishError::invalid("repose.set", text, "exactly 10 numbers A..K")
            })?;
            Ok(ReposeFactors::from_paper_columns(arr))
        }
    }
}

/// Run, print the summary, write the files.
pub fn run(args: ReposeRunArgs) -> Result<()> {
    let base = match &args.scenario {
        Some(path) => ReposeExperiment::from_file(path)?,
        None => ReposeExperiment {
            description: String::new(),
            preset: ReposePreset::by_name(&args.scale)?,
            factors: ReposeFactors::table9(),
            seed: 1,
        },
    };
    let mut preset = base.preset;
    if let Some(k) = args.k {
        preset.coarse_grain_k = k;
    }
    if let Some(r) = args.radius_mm {
        preset.cylinder_radius_m = r * 1e-3;
    }
    if let Some(h) = args.fill_mm {
        preset.fill_height_m = h * 1e-3;
    }
    if let Some(v) = args.lift_speed {
        preset.lift_speed_m_s = v;
    }
    if let Some(f) = args.dt_fraction {
        preset.time_step = TimeStepRule::StabilityFraction(f);
    }
    let factors = match &args.set {
        Some(set) => parse_set(set)?,
        None => base.factors,
    };
    let run = ReposeRun {
        factors,
        preset,
        seed: args.seed.unwrap_or(base.seed),
    };
    let progress = Progress::new("repose");
    let outcome = progress.phased(|report| run_repose_reporting(&run, report))?;
    println!("{}", outcome.summary());
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| sandfish::SandfishError::io(dir, e))?;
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
    let measurement = outcome.measurement.as_ref().map_err(Clone::clone)?;
    println!("{}", measurement.summary_markdown());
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
