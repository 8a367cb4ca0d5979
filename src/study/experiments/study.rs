//! The whole tools-in-soil study at one preset: beds per seed (settled, saved, reloaded and
//! checked bit-identical), the wedge sweep, the serrated wedges, the larger-bin check and the
//! swinging body, with the seed statistics (`docs/tools-in-soil.md`).

use super::presets::ToolPreset;
use super::soil_bin::{SettledBed, SoilModel};
use super::soil_bin_pour::settle_bed;
use super::swing::{SwingEnsemble, run_swing, seed_mean};
use super::tool_run::VtkOutput;
use super::wedge::{WedgeOutputs, WedgeRun, WedgeTool, run_wedge, serrated_tool, smooth_wedge};
use crate::engine::geometry::shapes::serrated::{
    Arrangement, Density, TailHeight, figure11_variants,
};
use crate::study::analysis::window_stats::{
    FactorialEffect, MeanInterval, blocked_factorial, t_interval,
};
use crate::{Result, SandfishError};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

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

/// The text of a panic payload (`panic!` with a literal or a formatted message), else a placeholder.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Run the study; `progress(stage, fraction)` reports each run's progress.
pub fn run_study(opts: &StudyOptions, progress: &mut dyn FnMut(&str, f64)) -> Result<ToolStudy> {
    let preset = &opts.preset;
    if preset.seeds.len() < 2 {
        return Err(SandfishError::invalid(
            "preset.seeds",
            preset.seeds.len(),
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
    let model = preset.bin.soil_model()?;
    let mut beds = Vec::new();
    let mut bed_files = Vec::new();
    let mut identical = true;
    for &seed in &preset.seeds {
        let stage = format!("settle bed, seed {seed}");
        let bed = settle_bed(&preset.bin_for_seed(seed), &mut |t, tmax| {
            progress(&stage, t / tmax)
        })?;
        let text = bed.to_text();
        let name = format!("bed_{}_seed{seed}.txt", preset.name);
        let reloaded = SettledBed::from_text(&name, &text)?;
        identical &= reloaded == bed;
        bed_files.push((name, text));
        beds.push((seed, reloaded));
    }
    let mut run_tool_all =
        |tool: &WedgeTool, pressure_first: bool, vtk_first: bool| -> Result<SeedRuns> {
            let mut runs = Vec::new();
            let mut failed = Vec::new();
            for (k, (seed, bed)) in beds.iter().enumerate() {
                let stage = format!("wedge {}, seed {seed}", tool.label);
                let vtk = match (&opts.vtk, vtk_first && k == 0) {
                    (Some((dir, interval)), true) => Some(VtkOutput {
                        dir: dir.clone(),
                        prefix: format!("wedge_{}", tool.label.replace('°', "deg")),
                        interval_s: *interval,
                    }),
                    _ => None,
                };
                match run_wedge(
                    preset,
                    bed,
                    &model,
                    tool,
                    *seed,
                    WedgeOutputs {
                        pressure: pressure_first && k == 0,
                        vtk,
                    },
                    &mut |t, tmax| progress(&stage, t / tmax),
                ) {
                    Ok(run) => runs.push(run),
                    // A run stopped by the overlap guard is a result (reported), not the end of
                    // the study; any other error is.
                    Err(SandfishError::Simulation { message }) => failed.push((*seed, message)),
                    Err(e) => return Err(e),
                }
            }
            Ok((runs, failed))
        };
    let mut sweep_runs = Vec::new();
    for &alpha in &opts.angles_deg {
        let tool = smooth_wedge(alpha, preset.tool_scale)?;
        sweep_runs.push(run_tool_all(&tool, alpha == 40.0, alpha == 40.0)?);
    }
    let reference = sweep_runs[opts.angles_deg.iter().position(|&a| a == 40.0).unwrap_or(0)]
        .0
        .clone();
    let mut serrated_runs = Vec::new();
    for (letter, levels) in figure11_variants() {
        if opts.serrated.contains(&letter) {
            let tool = serrated_tool(letter, levels, preset.tool_scale)?;
            serrated_runs.push((letter, levels, run_tool_all(&tool, true, false)?));
        }
    }
    let sweep = opts
        .angles_deg
        .iter()
        .zip(sweep_runs)
        .map(|(a, (runs, failed))| summarise(&format!("{a:.0}"), runs, failed, &reference))
        .collect::<Result<Vec<_>>>()?;
    let incomplete: Vec<String> = serrated_runs
        .iter()
        .flat_map(|(letter, _, (_, failed))| {
            failed
                .iter()
                .map(move |(seed, _)| format!("{letter} seed {seed}"))
        })
        .collect();
    let factorial = if serrated_runs.len() != 8 {
        None
    } else if !incomplete.is_empty() {
        Some(Err(format!(
            "the blocked design needs every wedge at every seed; missing (overlap guard): {}",
            incomplete.join(", ")
        )))
    } else {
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
        Some(Ok(blocked_factorial(&levels, &responses)?))
    };
    let serrated = serrated_runs
        .into_iter()
        .map(|(letter, _, (runs, failed))| summarise(&letter.to_string(), runs, failed, &reference))
        .collect::<Result<Vec<_>>>()?;
    let larger_bin = if opts.larger_bin {
        let f = preset.larger_bin_factor;
        let spec = preset.bin_for_seed(preset.seeds[0]);
        let spec = super::soil_bin::SoilBinSpec {
            length_m: spec.length_m * f,
            width_m: spec.width_m * f,
            ..spec
        };
        let bed = settle_bed(&spec, &mut |t, tmax| {
            progress("settle larger bin", t / tmax)
        })?;
        let tool = smooth_wedge(40.0, preset.tool_scale)?;
        match run_wedge(
            preset,
            &bed,
            &model,
            &tool,
            preset.seeds[0],
            WedgeOutputs::default(),
            &mut |t, tmax| progress("wedge 40° larger bin", t / tmax),
        ) {
            Ok(run) => Some(Ok((run, bed))),
            // Stopped by the overlap guard: reported, the wedge results stand.
            Err(SandfishError::Simulation { message }) => Some(Err(message)),
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let swing = if opts.swing_seeds.is_empty() {
        None
    } else {
        // Independent simulations, one thread each; every run is serial and deterministic, and
        // the results are collected in seed order, so the outcome does not depend on the
        // scheduling. Each thread publishes its progress (fraction of its swing, as f64 bits);
        // this thread reports their mean until all have finished.
        let fractions: Vec<AtomicU64> =
            opts.swing_seeds.iter().map(|_| AtomicU64::new(0)).collect();
        let outcomes: Vec<Result<(u64, std::result::Result<_, String>)>> =
            std::thread::scope(|scope| {
                let handles: Vec<_> = opts
                    .swing_seeds
                    .iter()
                    .zip(&fractions)
                    .enumerate()
                    .map(|(i, (&seed, fraction))| {
                        scope.spawn(move || -> Result<(u64, std::result::Result<_, String>)> {
                            let spec = super::soil_bin::SoilBinSpec {
                                seed,
                                ..preset.swing_bin.clone()
                            };
                            let swing_model = spec.soil_model()?;
                            let bed = settle_bed(&spec, &mut |_, _| {})?;
                            let vtk =
                                opts.vtk.as_ref().filter(|_| i == 0).map(|(dir, interval)| {
                                    VtkOutput {
                                        dir: dir.clone(),
                                        prefix: "swing".into(),
                                        interval_s: *interval,
                                    }
                                });
                            let mut publish = |t: f64, tmax: f64| {
                                fraction.store((t / tmax).to_bits(), Ordering::Relaxed);
                            };
                            let outcome =
                                match run_swing(preset, &bed, &swing_model, vtk, &mut publish) {
                                    Ok(run) => Ok((seed, Ok((run, bed)))),
                                    // Where the body was in this bed: the guard names the
                                    // pinched pair's centres, this says how deep they are.
                                    Err(SandfishError::Simulation { message }) => Ok((
                                        seed,
                                        Err(format!(
                                            "bed surface at z = {:.1} mm, body origin at z = \
                                             {:.1} mm; {message}",
                                            bed.surface_z_m * 1e3,
                                            (bed.surface_z_m - preset.body_depth_m) * 1e3
                                        )),
                                    )),
                                    Err(e) => Err(e),
                                };
                            fraction.store(1f64.to_bits(), Ordering::Relaxed);
                            outcome
                        })
                    })
                    .collect();
                while !handles.iter().all(|h| h.is_finished()) {
                    let done: f64 = fractions
                        .iter()
                        .map(|f| f64::from_bits(f.load(Ordering::Relaxed)))
                        .sum();
                    progress(
                        &format!("swinging body, {} seeds at once", fractions.len()),
                        done / fractions.len() as f64,
                    );
                    std::thread::sleep(std::time::Duration::from_millis(250));
                }
                // A panic in a run is a defect of sandfish, not a stop of the simulation: it
                // becomes an error naming the seed instead of unwinding through this thread.
                handles
                    .into_iter()
                    .zip(&opts.swing_seeds)
                    .map(|(h, seed)| {
                        h.join().unwrap_or_else(|payload| {
                            Err(SandfishError::Numerical {
                                message: format!(
                                    "the swing run at seed {seed} panicked: {}",
                                    panic_message(payload.as_ref())
                                ),
                            })
                        })
                    })
                    .collect()
            });
        let mut ensemble = SwingEnsemble {
            runs: Vec::new(),
            failed: Vec::new(),
            mean: None,
        };
        for outcome in outcomes {
            match outcome? {
                (seed, Ok((run, bed))) => ensemble.runs.push((seed, run, bed)),
                (seed, Err(message)) => ensemble.failed.push((seed, message)),
            }
        }
        let completed: Vec<_> = ensemble.runs.iter().map(|(_, r, _)| r).collect();
        ensemble.mean = seed_mean(&completed);
        Some(ensemble)
    };
    Ok(ToolStudy {
        preset: preset.clone(),
        model,
        beds,
        beds_reload_identical: identical,
        bed_files,
        sweep,
        serrated,
        factorial,
        larger_bin,
        swing,
    })
}

#[cfg(test)]
mod tests {
    use super::panic_message;

    #[test]
    fn panic_message_reads_literal_and_formatted_payloads() {
        let literal = std::thread::spawn(|| panic!("literal")).join().unwrap_err();
        assert_eq!(panic_message(literal.as_ref()), "literal");
        let seed = 4;
        let formatted = std::thread::spawn(move || panic!("seed {seed}"))
            .join()
            .unwrap_err();
        assert_eq!(panic_message(formatted.as_ref()), "seed 4");
        let other = std::thread::spawn(|| std::panic::panic_any(7_u8))
            .join()
            .unwrap_err();
        assert_eq!(panic_message(other.as_ref()), "(no message)");
    }
}
