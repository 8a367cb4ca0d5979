//! A calibration's tasks: the design runs it selects, read as its readings say, and the
//! (run, packing seed) pairs in execution order.

use std::collections::BTreeMap;

use super::config::{CalibrateConfig, ReplicatePackings, SeedSubset};
use super::reading::{DesignReading, read_factors};
use super::run_list::{DesignRun, check_run_ids, paper_design, table9_run};
use crate::{Result, SandfishError};

/// One simulation of a calibration table: a design run at a packing seed.
pub type DesignTask = (DesignRun, u64);

/// Most packing seeds per run (`--seeds`, `--verify-seeds`): at a minute or more per
/// simulation, 10 000 seeds are already weeks of CPU; a larger count is a typing error, refused
/// before any task list is built (instead of an allocation failure).
pub const MAX_SEEDS: u64 = 10_000;

/// The design runs `config` selects (their factors as its readings read them) and the
/// (run, seed) tasks in execution order: the Table 9 set at every seed first (the headline
/// number), then the first seed of every other run, then the other seeds of the subset, so that
/// an interrupted table keeps the most useful part.
pub fn design_tasks(config: &CalibrateConfig) -> Result<(Vec<DesignRun>, Vec<DesignTask>)> {
    check_config(config)?;
    let mut design = paper_design()?;
    design.push(table9_run());
    // Repeats are counted over the whole design as printed, so a run's packing seeds do not
    // depend on which other runs `--runs` selects (a folder resumed with other runs stays
    // consistent).
    let repeats: BTreeMap<String, u64> = design
        .iter()
        .map(|run| run.id.clone())
        .zip(repeat_indices(&design))
        .collect();
    if let Some(ids) = &config.only_runs {
        design.retain(|run| ids.contains(&run.id));
    }
    for run in &mut design {
        run.factors = read_factors(&config.readings, run.factors);
    }
    let (table9, others): (Vec<DesignRun>, Vec<DesignRun>) =
        design.iter().cloned().partition(|run| run.table == "9");
    let mut tasks: Vec<DesignTask> = Vec::new();
    for run in &table9 {
        let seeds = if config.seed_subset.includes(run) {
            config.seeds
        } else {
            1
        };
        tasks.extend((1..=seeds).map(|seed| (run.clone(), seed)));
    }
    let offsets = seed_offsets(config, &others, &repeats)?;
    tasks.extend(
        others
            .iter()
            .zip(&offsets)
            .map(|(run, offset)| (run.clone(), offset + 1)),
    );
    for seed in 2..=config.seeds {
        tasks.extend(
            others
                .iter()
                .zip(&offsets)
                .filter(|(run, _)| config.seed_subset.includes(run))
                .map(|(run, offset)| (run.clone(), offset + seed)),
        );
    }
    Ok((design, tasks))
}

/// Refuses seed counts outside 1 ..= [`MAX_SEEDS`] (0 allowed for the verification), readings
/// without physical factors and run ids the design does not have, before any task is built.
fn check_config(config: &CalibrateConfig) -> Result<()> {
    if !(1..=MAX_SEEDS).contains(&config.seeds) {
        return Err(SandfishError::invalid(
            "calibrate.seeds",
            config.seeds,
            format!("1 ..= {MAX_SEEDS}"),
        ));
    }
    if config.verify_seeds > MAX_SEEDS {
        return Err(SandfishError::invalid(
            "calibrate.verify_seeds",
            config.verify_seeds,
            format!("0 ..= {MAX_SEEDS}"),
        ));
    }
    config.readings.iter().try_for_each(DesignReading::check)?;
    if let Some(ids) = &config.only_runs {
        check_run_ids("calibrate.runs", ids)?;
    }
    if let SeedSubset::Listed(ids) = &config.seed_subset {
        check_run_ids("calibrate.seed_subset", ids)?;
    }
    Ok(())
}

/// The offset of each run's packing seeds: its seed s runs at packing seed offset + s, the
/// offset 0, or with distinct repeats i·n for the i-th repeat (`repeats`) at n seeds.
fn seed_offsets(
    config: &CalibrateConfig,
    runs: &[DesignRun],
    repeats: &BTreeMap<String, u64>,
) -> Result<Vec<u64>> {
    match config.replicate_packings {
        ReplicatePackings::Shared => Ok(vec![0; runs.len()]),
        ReplicatePackings::Distinct => runs
            .iter()
            .map(|run| {
                repeats[&run.id]
                    .checked_mul(config.seeds)
                    .filter(|o| o.checked_add(config.seeds).is_some())
                    .ok_or_else(|| {
                        SandfishError::invalid(
                            "calibrate.seeds",
                            config.seeds,
                            "small enough that every repeat's seeds fit in 64 bits",
                        )
                    })
            })
            .collect(),
    }
}

/// For each run of `design`, how many runs before it in the same table have bitwise-equal
/// factors: 0 for a set's first occurrence, 1 for its first repeat, ...
fn repeat_indices(design: &[DesignRun]) -> Vec<u64> {
    design
        .iter()
        .enumerate()
        .map(|(i, run)| {
            design[..i]
                .iter()
                .filter(|r| r.table == run.table && r.factors == run.factors)
                .count() as u64
        })
        .collect()
}
