//! The swinging body of the tools study at several packing seeds, concurrently: one thread per
//! seed, each settling its own bed and running the swing serially (docs/tools-in-soil.md §7.4).
//! Every run is deterministic and the results are collected in seed order, so the outcome does
//! not depend on the scheduling.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use super::finished_runs::FinishedRuns;
use super::soil_bin::{SettledBed, SoilBinSpec};
use super::soil_bin_pour::settle_bed;
use super::swing::{SwingEnsemble, SwingResult, run_swing, seed_mean};
use super::tool_preset::ToolPreset;
use super::tool_run::VtkOutput;
use crate::{Result, SandfishError};

/// One seed's swing, or the guard's stop of it (with where the body was in the bed).
type SeedSwing = (u64, std::result::Result<(SwingResult, SettledBed), String>);

/// The text of a panic payload (`panic!` with a literal or a formatted message), else a placeholder.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Which swings run and what they write: the preset, its swing seeds, and VTK snapshots of the
/// first seed's swing (folder, interval in s).
#[derive(Debug, Clone, Copy)]
pub struct SwingSeeds<'a> {
    pub preset: &'a ToolPreset,
    pub seeds: &'a [u64],
    pub vtk: Option<&'a (PathBuf, f64)>,
    pub finished: Option<&'a FinishedRuns>,
}

/// Share of a seed's progress fraction for settling its bed (about its share of the simulated
/// time: a settle of 0.06–0.25 s against the 0.85 s swing in the same grains).
const SETTLE_SHARE: f64 = 0.15;

/// The swing at packing seed `seed` (the `index`-th of the swing seeds: the first writes the
/// VTK snapshots); `fraction` receives its progress as f64 bits.
fn swing_at_seed(
    opts: SwingSeeds,
    index: usize,
    seed: u64,
    fraction: &AtomicU64,
) -> Result<SeedSwing> {
    let preset = opts.preset;
    let spec = SoilBinSpec {
        seed,
        ..preset.swing_bin.clone()
    };
    let swing_model = spec.soil_model()?;
    let mut settle_progress = |t: f64, tmax: f64| {
        fraction.store((SETTLE_SHARE * t / tmax).to_bits(), Ordering::Relaxed);
    };
    let bed = match opts.finished {
        Some(store) => store.bed(&spec, || settle_bed(&spec, &mut settle_progress))?,
        None => settle_bed(&spec, &mut settle_progress)?,
    };
    let vtk = opts
        .vtk
        .filter(|_| index == 0)
        .map(|(dir, interval)| VtkOutput {
            dir: dir.clone(),
            prefix: "swing".into(),
            interval_s: *interval,
        });
    let mut publish = |t: f64, tmax: f64| {
        let f = SETTLE_SHARE + (1.0 - SETTLE_SHARE) * t / tmax;
        fraction.store(f.to_bits(), Ordering::Relaxed);
    };
    let outputs = (vtk, opts.finished.cloned());
    let outcome = match run_swing(preset, &bed, &swing_model, outputs, &mut publish) {
        Ok(run) => Ok((seed, Ok((run, bed)))),
        // Where the body was in this bed: the guard names the pinched pair's centres, this
        // says how deep they are.
        Err(SandfishError::Simulation { message }) => Ok((
            seed,
            Err(format!(
                "bed surface at z = {:.1} mm, body origin at z = {:.1} mm; {message}",
                bed.surface_z_m * 1e3,
                (bed.surface_z_m - preset.body_depth_m) * 1e3
            )),
        )),
        Err(e) => Err(e),
    };
    fraction.store(1f64.to_bits(), Ordering::Relaxed);
    outcome
}

/// The swings at every seed of `opts.seeds`, one thread each, in seed order; this thread
/// reports the mean of their progress fractions until all have finished. A panic in a run is a
/// defect of sandfish, not a stop of the simulation: it becomes an error naming the seed.
fn swings_concurrently(
    opts: SwingSeeds,
    progress: &mut dyn FnMut(&str, f64),
) -> Vec<Result<SeedSwing>> {
    let fractions: Vec<AtomicU64> = opts.seeds.iter().map(|_| AtomicU64::new(0)).collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = opts
            .seeds
            .iter()
            .zip(&fractions)
            .enumerate()
            .map(|(i, (&seed, fraction))| {
                scope.spawn(move || swing_at_seed(opts, i, seed, fraction))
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
        handles
            .into_iter()
            .zip(opts.seeds)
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
    })
}

/// The swing ensemble of the study: the completed runs, the guard's stops, their seed mean.
pub fn swing_ensemble(
    opts: SwingSeeds,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<SwingEnsemble> {
    let mut ensemble = SwingEnsemble {
        runs: Vec::new(),
        failed: Vec::new(),
        mean: None,
    };
    for outcome in swings_concurrently(opts, progress) {
        match outcome? {
            (seed, Ok((run, bed))) => ensemble.runs.push((seed, run, bed)),
            (seed, Err(message)) => ensemble.failed.push((seed, message)),
        }
    }
    let completed: Vec<_> = ensemble.runs.iter().map(|(_, r, _)| r).collect();
    ensemble.mean = seed_mean(&completed);
    Ok(ensemble)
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
