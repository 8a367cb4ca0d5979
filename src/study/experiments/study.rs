//! The whole tools-in-soil study at one preset: beds per seed (settled, saved, reloaded and
//! checked bit-identical), the wedge sweep, the serrated wedges, the larger-bin check and the
//! swinging body, with the seed statistics (`docs/tools-in-soil.md`).

use super::finished_runs::FinishedRuns;
use super::presets::ToolPreset;
use super::soil_bin::{SettledBed, SoilBinSpec, SoilModel};
use super::soil_bin_pour::settle_bed;
use super::swing::SwingEnsemble;
use super::swing_study::{SwingSeeds, swing_ensemble};
use super::tool_run::VtkOutput;
use super::wedge::{WedgeOutputs, WedgeRun, WedgeTool, run_wedge, serrated_tool, smooth_wedge};
use crate::engine::geometry::shapes::serrated::{
    Arrangement, Density, SerrationLevels, TailHeight, figure11_variants,
};
use crate::study::analysis::window_stats::{
    FactorialEffect, MeanInterval, blocked_factorial, t_interval,
};
use crate::{Result, SandfishError};
use std::path::PathBuf;

/// What to run.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    pub preset: ToolPreset,
    /// Sweep angles (must contain 40°, the normalisation).
    pub angles_deg: Vec<f64>,
    /// Serrated wedges to run (letters a–h).
    pub serrated: Vec<char>,
    pub larger_bin: bool,
    /// Packing seeds of the swing runs (empty: no swing); the full study runs it at every
    /// preset seed, concurrently, each run serial (docs/tools-in-soil.md §7.4).
    pub swing_seeds: Vec<u64>,
    /// VTK snapshots of the 40° wedge, first seed, and of the swing, into this folder.
    pub vtk: Option<(PathBuf, f64)>,
    /// Where finished beds and runs are kept, so that a study started again recomputes only
    /// what it had not finished.
    pub finished: Option<FinishedRuns>,
}

/// Statistics of one tool across seeds.
#[derive(Debug, Clone)]
pub struct ToolSummary {
    pub label: String,
    /// Per seed, in seed order.
    pub runs: Vec<WedgeRun>,
    /// Resistance mean over seeds, 95 % t-interval.
    pub resistance: MeanInterval,
    /// Per-seed ratio to the reference tool (40° smooth), 95 % t-interval.
    pub normalised: MeanInterval,
    /// Per-seed drag reduction 100 (R_ref − R)/R_ref (%), 95 % t-interval.
    pub drag_reduction_percent: MeanInterval,
    /// Seeds whose run stopped (the world's overlap guard), with the error; they are left out
    /// of the statistics (ratios pair a tool with the reference of the same seed).
    pub failed: Vec<(u64, String)>,
}

/// Everything the report needs.
#[derive(Debug, Clone)]
pub struct ToolStudy {
    pub preset: ToolPreset,
    pub model: SoilModel,
    pub beds: Vec<(u64, SettledBed)>,
    /// Whether every reloaded bed equalled the saved one bit for bit.
    pub beds_reload_identical: bool,
    /// Bed files (name, text) as saved.
    pub bed_files: Vec<(String, String)>,
    pub sweep: Vec<ToolSummary>,
    pub serrated: Vec<ToolSummary>,
    /// 2³ factorial effects on the resistance (A arrangement, B density, C tail height); None
    /// if not all eight serrated wedges were asked for, Err(why) if a seed's run is missing.
    pub factorial: Option<std::result::Result<Vec<FactorialEffect>, String>>,
    /// 40° wedge, first seed, in the larger bin, or the guard error that stopped it.
    pub larger_bin: Option<std::result::Result<(WedgeRun, SettledBed), String>>,
    /// The swing at `swing_seeds` (a guard stop is kept per seed, so that the other results
    /// survive) and their seed mean.
    pub swing: Option<SwingEnsemble>,
}

fn summarise(
    label: &str,
    runs: Vec<WedgeRun>,
    failed: Vec<(u64, String)>,
    reference: &[WedgeRun],
) -> Result<ToolSummary> {
    let r: Vec<f64> = runs.iter().map(|r| r.resistance.mean).collect();
    let ratio: Vec<f64> = runs
        .iter()
        .filter_map(|a| {
            reference
                .iter()
                .find(|b| b.seed == a.seed)
                .map(|b| a.resistance.mean / b.resistance.mean)
        })
        .collect();
    let dr: Vec<f64> = ratio.iter().map(|q| 100.0 * (1.0 - q)).collect();
    Ok(ToolSummary {
        label: label.to_string(),
        resistance: interval_over_seeds(&r)?,
        normalised: interval_over_seeds(&ratio)?,
        drag_reduction_percent: interval_over_seeds(&dr)?,
        runs,
        failed,
    })
}

/// The 95 % t-interval over the seeds that completed; with fewer than two (runs stopped by the
/// overlap guard) the mean of what there is and NaN for the spread, so that one tool's failed
/// seeds do not end the study (the report shows NaN and lists the failures).
fn interval_over_seeds(values: &[f64]) -> Result<MeanInterval> {
    if values.len() >= 2 {
        return t_interval(values, 0.95);
    }
    Ok(MeanInterval {
        mean: values.first().copied().unwrap_or(f64::NAN),
        half_width: f64::NAN,
        sd: f64::NAN,
        n: values.len(),
    })
}

/// Runs of one tool over the seeds, and the seeds whose run stopped on a simulation error.
type SeedRuns = (Vec<WedgeRun>, Vec<(u64, String)>);

/// The study's options asked for what the statistics need: two seeds and the 40° reference.
pub fn check_options(opts: &StudyOptions) -> Result<()> {
    if opts.preset.seeds.len() < 2 {
        return Err(SandfishError::invalid(
            "preset.seeds",
            opts.preset.seeds.len(),
            "at least 2 seeds",
        ));
    }
    if !opts.angles_deg.contains(&40.0) {
        return Err(SandfishError::invalid(
            "study.angles_deg",
            format!("{:?}", opts.angles_deg),
            "a list containing 40 (the normalisation)",
        ));
    }
    Ok(())
}

/// The settled beds of every preset seed, each saved to text and reloaded.
struct Beds {
    /// (seed, reloaded bed), in seed order.
    beds: Vec<(u64, SettledBed)>,
    /// Bed files (name, text) as saved.
    files: Vec<(String, String)>,
    /// Whether every reloaded bed equalled the saved one bit for bit.
    reload_identical: bool,
}

/// The settled bed of `spec`, from `finished` if it holds it.
fn settled(
    finished: Option<&FinishedRuns>,
    spec: &SoilBinSpec,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SettledBed> {
    match finished {
        Some(store) => store.bed(spec, || settle_bed(spec, progress)),
        None => settle_bed(spec, progress),
    }
}

fn settle_beds(
    preset: &ToolPreset,
    finished: Option<&FinishedRuns>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Beds> {
    let mut out = Beds {
        beds: Vec::new(),
        files: Vec::new(),
        reload_identical: true,
    };
    for &seed in &preset.seeds {
        let stage = format!("settle bed, seed {seed}");
        let bed = settled(finished, &preset.bin_for_seed(seed), &mut |t, tmax| {
            progress(&stage, t / tmax)
        })?;
        let text = bed.to_text();
        let name = format!("bed_{}_seed{seed}.txt", preset.name);
        let reloaded = SettledBed::from_text(&name, &text)?;
        out.reload_identical &= reloaded == bed;
        out.files.push((name, text));
        out.beds.push((seed, reloaded));
    }
    Ok(out)
}

/// What a tool's runs over the seeds record beyond the force: the pressure map and the VTK
/// snapshots, each of the first seed only.
#[derive(Debug, Clone, Copy)]
struct FirstSeedOutputs {
    pressure: bool,
    vtk: bool,
}

/// One tool in every bed. A run stopped by the overlap guard is a result (reported), not the
/// end of the study; any other error is.
fn run_tool_over_seeds(
    opts: &StudyOptions,
    beds: &[(u64, SettledBed)],
    model: &SoilModel,
    tool: &WedgeTool,
    first: FirstSeedOutputs,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<SeedRuns> {
    let mut runs = Vec::new();
    let mut failed = Vec::new();
    for (k, (seed, bed)) in beds.iter().enumerate() {
        let stage = format!("wedge {}, seed {seed}", tool.label);
        let vtk = match (&opts.vtk, first.vtk && k == 0) {
            (Some((dir, interval)), true) => Some(VtkOutput {
                dir: dir.clone(),
                prefix: format!("wedge_{}", tool.label.replace('°', "deg")),
                interval_s: *interval,
            }),
            _ => None,
        };
        let outputs = WedgeOutputs {
            pressure: first.pressure && k == 0,
            vtk,
            finished: opts.finished.clone(),
        };
        let mut report = |t: f64, tmax: f64| progress(&stage, t / tmax);
        match run_wedge(&opts.preset, bed, model, tool, *seed, outputs, &mut report) {
            Ok(run) => runs.push(run),
            Err(SandfishError::Simulation { message }) => failed.push((*seed, message)),
            Err(e) => return Err(e),
        }
    }
    Ok((runs, failed))
}

/// The serrated wedges' runs: (Figure 11 letter, levels, runs over the seeds).
type SerratedRuns = Vec<(char, SerrationLevels, SeedRuns)>;

/// The 2³ blocked factorial of the eight serrated wedges (`None` unless all eight ran; an error
/// text if a seed's run is missing).
fn factorial_effects(
    serrated_runs: &SerratedRuns,
) -> Result<Option<std::result::Result<Vec<FactorialEffect>, String>>> {
    if serrated_runs.len() != 8 {
        return Ok(None);
    }
    let incomplete: Vec<String> = serrated_runs
        .iter()
        .flat_map(|(letter, _, (_, failed))| {
            failed
                .iter()
                .map(move |(seed, _)| format!("{letter} seed {seed}"))
        })
        .collect();
    if !incomplete.is_empty() {
        return Ok(Some(Err(format!(
            "the blocked design needs every wedge at every seed; missing (overlap guard): {}",
            incomplete.join(", ")
        ))));
    }
    let sign = |b: bool| if b { 1i8 } else { -1 };
    let levels: Vec<Vec<i8>> = serrated_runs
        .iter()
        .map(|(_, l, _)| {
            vec![
                sign(l.arrangement == Arrangement::Staggered),
                sign(l.density == Density::Dense),
                sign(l.tail == TailHeight::High),
            ]
        })
        .collect();
    let responses: Vec<Vec<f64>> = serrated_runs
        .iter()
        .map(|(_, _, (runs, _))| runs.iter().map(|r| r.resistance.mean).collect())
        .collect();
    Ok(Some(Ok(blocked_factorial(&levels, &responses)?)))
}

/// The 40° wedge at the first seed in the bin × `larger_bin_factor`; a run stopped by the
/// overlap guard is reported, the wedge results stand.
fn larger_bin_run(
    preset: &ToolPreset,
    model: &SoilModel,
    finished: Option<&FinishedRuns>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<std::result::Result<(WedgeRun, SettledBed), String>> {
    let f = preset.larger_bin_factor;
    let spec = preset.bin_for_seed(preset.seeds[0]);
    let spec = SoilBinSpec {
        length_m: spec.length_m * f,
        width_m: spec.width_m * f,
        ..spec
    };
    let bed = settled(finished, &spec, &mut |t, tmax| {
        progress("settle larger bin", t / tmax)
    })?;
    let tool = smooth_wedge(40.0, preset.tool_scale)?;
    match run_wedge(
        preset,
        &bed,
        model,
        &tool,
        preset.seeds[0],
        WedgeOutputs {
            finished: finished.cloned(),
            ..WedgeOutputs::default()
        },
        &mut |t, tmax| progress("wedge 40° larger bin", t / tmax),
    ) {
        Ok(run) => Ok(Ok((run, bed))),
        Err(SandfishError::Simulation { message }) => Ok(Err(message)),
        Err(e) => Err(e),
    }
}

/// The study's progress as one fraction: every bed settle and tool run counts one unit, the
/// concurrent swings one per seed; a new stage closes the run before it.
struct StudyProgress<'a> {
    report: &'a mut dyn FnMut(&str, f64),
    units: f64,
    done: f64,
    stage: String,
    weight: f64,
}

impl StudyProgress<'_> {
    /// `fraction` of the run `stage`, which weighs `weight` units.
    fn run(&mut self, stage: &str, fraction: f64, weight: f64) {
        if stage != self.stage {
            self.done += if self.stage.is_empty() {
                0.0
            } else {
                self.weight
            };
            self.stage = stage.to_string();
            self.weight = weight;
        }
        let overall = (self.done + weight * fraction.clamp(0.0, 1.0)) / self.units;
        (self.report)(stage, overall.min(1.0));
    }
}

/// Run the study; `progress(stage, fraction)` receives the current run and the fraction of the
/// whole study done ([`StudyProgress`]).
pub fn run_study(opts: &StudyOptions, progress: &mut dyn FnMut(&str, f64)) -> Result<ToolStudy> {
    check_options(opts)?;
    let seeds = opts.preset.seeds.len();
    let tools = opts.angles_deg.len() + opts.serrated.len();
    let mut tally = StudyProgress {
        report: progress,
        units: (seeds * (1 + tools) + 2 * usize::from(opts.larger_bin) + opts.swing_seeds.len())
            .max(1) as f64,
        done: 0.0,
        stage: String::new(),
        weight: 1.0,
    };
    let progress = &mut |stage: &str, f: f64| tally.run(stage, f, 1.0);
    let preset = &opts.preset;
    let model = preset.bin.soil_model()?;
    let beds = settle_beds(preset, opts.finished.as_ref(), progress)?;
    let mut sweep_runs = Vec::new();
    for &alpha in &opts.angles_deg {
        let tool = smooth_wedge(alpha, preset.tool_scale)?;
        let first = FirstSeedOutputs {
            pressure: alpha == 40.0,
            vtk: alpha == 40.0,
        };
        sweep_runs.push(run_tool_over_seeds(
            opts, &beds.beds, &model, &tool, first, progress,
        )?);
    }
    let reference = sweep_runs[opts.angles_deg.iter().position(|&a| a == 40.0).unwrap_or(0)]
        .0
        .clone();
    let mut serrated_runs = Vec::new();
    for (letter, levels) in figure11_variants() {
        if opts.serrated.contains(&letter) {
            let tool = serrated_tool(letter, levels, preset.tool_scale)?;
            let first = FirstSeedOutputs {
                pressure: true,
                vtk: false,
            };
            let runs = run_tool_over_seeds(opts, &beds.beds, &model, &tool, first, progress)?;
            serrated_runs.push((letter, levels, runs));
        }
    }
    let sweep = opts
        .angles_deg
        .iter()
        .zip(sweep_runs)
        .map(|(a, (runs, failed))| summarise(&format!("{a:.0}"), runs, failed, &reference))
        .collect::<Result<Vec<_>>>()?;
    let factorial = factorial_effects(&serrated_runs)?;
    let serrated = serrated_runs
        .into_iter()
        .map(|(letter, _, (runs, failed))| summarise(&letter.to_string(), runs, failed, &reference))
        .collect::<Result<Vec<_>>>()?;
    let larger_bin = match opts.larger_bin {
        true => Some(larger_bin_run(
            preset,
            &model,
            opts.finished.as_ref(),
            progress,
        )?),
        false => None,
    };
    let swing = match opts.swing_seeds.is_empty() {
        true => None,
        false => Some(swing_ensemble(
            SwingSeeds {
                preset,
                seeds: &opts.swing_seeds,
                vtk: opts.vtk.as_ref(),
                finished: opts.finished.as_ref(),
            },
            &mut |stage: &str, f: f64| tally.run(stage, f, opts.swing_seeds.len() as f64),
        )?),
    };
    Ok(ToolStudy {
        preset: preset.clone(),
        model,
        beds: beds.beds,
        beds_reload_identical: beds.reload_identical,
        bed_files: beds.files,
        sweep,
        serrated,
        factorial,
        larger_bin,
        swing,
    })
}
