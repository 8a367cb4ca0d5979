//! The paper's 46 calibration simulations (Tables 5, 7 and 8) re-run through sandfish's repose
//! test ([`super::repose`]): the design, a concurrent and resumable runner, and the comparison
//! with the paper's angles (RMS difference, mean bias, correlation, seed-to-seed spread, parity
//! plot). Docs: `docs/repose.md`, "Simulation set-up".
//!
//! Runs are independent: [`run_design`] executes them on `jobs` threads (each simulation serial
//! and deterministic, so the results do not depend on the thread count) and writes each finished
//! run atomically to `DIR/runs/<id>_seed<seed>.csv`; a run whose file exists is read back, not
//! recomputed.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::repose::{ReposeFactors, ReposePreset, ReposeRun, run_repose};
use crate::engine::io::write_atomically;
use crate::study::paper::calibration_tables as tables;
use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};
use crate::{Result, SandfishError};

/// One parameter set of the paper's design.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRun {
    /// Stable identifier: `pb01`–`pb12`, `sa1`–`sa5`, `bbd01`–`bbd29`.
    pub id: String,
    /// Which table: `5`, `7` or `8` (or `verify` for a verification run).
    pub table: String,
    /// Run number within the table.
    pub run: u32,
    /// The ten factors.
    pub factors: ReposeFactors,
    /// The paper's simulated angle (degrees), if it has one.
    pub paper_angle_deg: Option<f64>,
}

/// Every run of Tables 5, 7 and 8 (46), the factors the tables do not list at Table 4's centre
/// levels, as §3.2.2 states ("the levels of other factors were set at the median value").
pub fn paper_design() -> Result<Vec<DesignRun>> {
    let mut runs = Vec::new();
    for r in tables::table5_plackett_burman()? {
        runs.push(DesignRun {
            id: format!("pb{:02}", r.run),
            table: "5".into(),
            run: r.run,
            factors: ReposeFactors::from_si_columns(r.factor_values()),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    for r in tables::table7_steepest_ascent()? {
        runs.push(DesignRun {
            id: format!("sa{}", r.run),
            table: "7".into(),
            run: r.run,
            factors: ReposeFactors::with_defg(r.d, r.e, r.f, r.g),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    for r in tables::table8_box_behnken()? {
        runs.push(DesignRun {
            id: format!("bbd{:02}", r.run),
            table: "8".into(),
            run: r.run,
            factors: ReposeFactors::with_defg(r.d, r.e, r.f, r.g),
            paper_angle_deg: Some(r.response_deg),
        });
    }
    Ok(runs)
}

/// The Table 9 set as a design run (paper's measured target 53°).
pub fn table9_run() -> DesignRun {
    DesignRun {
        id: "table9".into(),
        table: "9".into(),
        run: 1,
        factors: ReposeFactors::table9(),
        paper_angle_deg: Some(crate::study::calibration::paper_chain::TARGET_REPOSE_DEG),
    }
}

/// The result of one run at one seed, as stored in `DIR/runs/<id>_seed<seed>.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub id: String,
    pub seed: u64,
    pub scale: String,
    pub angle_deg: f64,
    /// Standard error of the mean over sectors (degrees).
    pub angle_se_deg: f64,
    pub sector_sd_deg: f64,
    /// Sector pair 0: the −x (left) and +x (right) flanks (degrees).
    pub left_deg: f64,
    pub right_deg: f64,
    pub pile_height_m: f64,
    pub at_rest: bool,
    pub particles: usize,
    pub time_step_s: f64,
    pub steps: u64,
    pub wall_s: f64,
    pub us_per_particle_step: f64,
    /// Why there is no angle (empty when there is one).
    pub note: String,
}

/// Runs one design point at one seed and returns its record. A run that stops on a runtime
/// guard (overlap, NaN, a fill that does not settle: [`SandfishError::Simulation`] or
/// [`SandfishError::Numerical`]) is a result too: its record has no angle and the reason in
/// `note`, so one failed run does not cost the table. Bad input is still an error.
pub fn run_one(run: &DesignRun, preset: &ReposePreset, seed: u64) -> Result<RunRecord> {
    let outcome = match run_repose(&ReposeRun {
        factors: run.factors,
        preset: preset.clone(),
        seed,
    }) {
        Ok(outcome) => outcome,
        Err(e @ (SandfishError::Simulation { .. } | SandfishError::Numerical { .. })) => {
            let nan = f64::NAN;
            return Ok(RunRecord {
                id: run.id.clone(),
                seed,
                scale: preset.name.to_string(),
                angle_deg: nan,
                angle_se_deg: nan,
                sector_sd_deg: nan,
                left_deg: nan,
                right_deg: nan,
                pile_height_m: nan,
                at_rest: false,
                particles: 0,
                time_step_s: nan,
                steps: 0,
                wall_s: 0.0,
                us_per_particle_step: nan,
                note: e.to_string(),
            });
        }
        Err(e) => return Err(e),
    };
    let (angle, se, sd, left, right, height, note) = match &outcome.measurement {
        Ok(m) => (
            m.mean_angle_deg,
            m.mean_se_deg,
            m.sector_sd_deg,
            m.left_right_deg[0].0,
            m.left_right_deg[0].1,
            m.pile_height_m,
            String::new(),
        ),
        Err(e) => {
            let top = outcome
                .pile
                .iter()
                .map(|p| p.position_m.z + p.radius_m)
                .fold(0.0, f64::max);
            let nan = f64::NAN;
            (nan, nan, nan, nan, nan, top, e.to_string())
        }
    };
    Ok(RunRecord {
        id: run.id.clone(),
        seed,
        scale: preset.name.clone(),
        angle_deg: angle,
        angle_se_deg: se,
        sector_sd_deg: sd,
        left_deg: left,
        right_deg: right,
        pile_height_m: height,
        at_rest: outcome.at_rest,
        particles: outcome.particles,
        time_step_s: outcome.time_step_s,
        steps: outcome.steps,
        wall_s: outcome.wall_s,
        us_per_particle_step: outcome.us_per_particle_step,
        note,
    })
}

/// The inputs the records of `runs/` were computed from: the preset and every design run's
/// factors (Debug text, exact to the last bit of each f64).
fn run_inputs_text(tasks: &[(DesignRun, u64)], preset: &ReposePreset) -> String {
    let mut text = format!("{preset:#?}\n");
    let mut seen = std::collections::BTreeSet::new();
    for (run, _) in tasks {
        if seen.insert(run.id.clone()) {
            text.push_str(&format!("{} {:?}\n", run.id, run.factors));
        }
    }
    text
}

/// Preset fields added after result folders were recorded, at the value that reproduces the
/// earlier runs: a record without the line ran with that value.
const PRESET_LINES_ADDED_WITH_DEFAULTS: [&str; 6] = [
    "    jkr_model: JkrEdem,",
    "    twisting_resistance: None,",
    "    rest_measure: KineticEnergy,",
    "    rest_angle_tolerance_deg: 0.1,",
    "    rest_window_s: 0.05,",
    "    jkr_friction_load: Thornton,",
];

/// Resumption guard: `runs/inputs.txt` records the inputs of the folder's runs. A folder
/// without it gets it; a folder whose runs came from other inputs (another preset file with
/// the same name, another `--surface-energy-factor`) is refused instead of mixed.
fn check_run_inputs(runs: &Path, tasks: &[(DesignRun, u64)], preset: &ReposePreset) -> Result<()> {
    let path = runs.join("inputs.txt");
    let text = run_inputs_text(tasks, preset);
    match std::fs::read_to_string(&path) {
        Ok(existing) => {
            // Every line must be known, except the runs of ids the folder has not seen yet
            // (a later invocation with more `--runs`, a verification at a new solution: its id
            // is the hash of its factors), which are added.
            let known: std::collections::BTreeSet<&str> = existing.lines().collect();
            let known_ids: std::collections::BTreeSet<&str> = existing
                .lines()
                .filter_map(|l| l.split_once(" ReposeFactors").map(|(id, _)| id))
                .collect();
            // A default line is skipped only where the record has no line for its field: a
            // record that names another value for it ran with that value.
            let field = |line: &str| line.split_once(':').map(|(key, _)| key.to_owned());
            let recorded_fields: std::collections::BTreeSet<String> =
                existing.lines().filter_map(field).collect();
            let mut added = String::new();
            for line in text.lines() {
                let added_with_default = PRESET_LINES_ADDED_WITH_DEFAULTS.contains(&line)
                    && field(line).is_some_and(|key| !recorded_fields.contains(&key));
                if known.contains(line) || added_with_default {
                    continue;
                }
                match line.split_once(" ReposeFactors") {
                    Some((id, _)) if !known_ids.contains(id) => {
                        added.push_str(line);
                        added.push('\n');
                    }
                    _ => {
                        return Err(SandfishError::invalid(
                            "calibrate.out",
                            path.display(),
                            "a folder whose runs/inputs.txt matches this preset and these factors \
                             (use a new --out folder for other inputs)",
                        ));
                    }
                }
            }
            if added.is_empty() {
                Ok(())
            } else {
                write_atomically(&path, format!("{existing}{added}").as_bytes())
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            write_atomically(&path, text.as_bytes())
        }
        Err(e) => Err(SandfishError::io(&path, e)),
    }
}

fn record_path(dir: &Path, id: &str, seed: u64) -> PathBuf {
    dir.join("runs").join(format!("{id}_seed{seed}.csv"))
}

fn read_record(path: &Path) -> Result<RunRecord> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| SandfishError::io(path, e))?;
    reader
        .deserialize::<RunRecord>()
        .next()
        .ok_or_else(|| SandfishError::Format {
            path: path.display().to_string(),
            message: "no record".into(),
        })?
        .map_err(|e| SandfishError::Format {
            path: path.display().to_string(),
            message: e.to_string(),
        })
}

fn record_csv(record: &RunRecord) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(record).map_err(|e| SandfishError::Format {
        path: record.id.clone(),
        message: e.to_string(),
    })?;
    let bytes = w.into_inner().map_err(|e| SandfishError::Format {
        path: record.id.clone(),
        message: e.to_string(),
    })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Where [`run_design`] keeps its results, and how it shows progress.
#[derive(Debug, Clone, Default)]
pub struct RunnerOptions {
    /// Folder for `runs/<id>_seed<seed>.csv` (None: keep nothing, compute everything).
    pub out_dir: Option<PathBuf>,
    /// Worker threads (≥ 1).
    pub jobs: usize,
    /// Show an indicatif progress bar with ETA on stderr.
    pub progress: bool,
}

/// Runs every (run, seed) task on `options.jobs` threads; returns the records in task order.
/// Finished tasks found in `out_dir` are read back, not recomputed.
pub fn run_design(
    tasks: &[(DesignRun, u64)],
    preset: &ReposePreset,
    options: &RunnerOptions,
) -> Result<Vec<RunRecord>> {
    if options.jobs == 0 {
        return Err(SandfishError::invalid("calibrate.jobs", 0, ">= 1"));
    }
    if let Some(dir) = &options.out_dir {
        let runs = dir.join("runs");
        std::fs::create_dir_all(&runs).map_err(|e| SandfishError::io(&runs, e))?;
        check_run_inputs(&runs, tasks, preset)?;
    }
    let results: Mutex<Vec<Option<Result<RunRecord>>>> = Mutex::new(vec![None; tasks.len()]);
    let mut pending = Vec::new();
    for (i, (run, seed)) in tasks.iter().enumerate() {
        let done = options
            .out_dir
            .as_ref()
            .map(|d| record_path(d, &run.id, *seed))
            .filter(|p| p.exists());
        match done {
            Some(path) => {
                let record = read_record(&path).and_then(|r| {
                    if r.id != run.id || r.seed != *seed {
                        Err(SandfishError::invalid(
                            "calibrate.out",
                            path.display(),
                            format!(
                                "the record of run {} seed {seed} (found run {} seed {})",
                                run.id, r.id, r.seed
                            ),
                        ))
                    } else if r.scale == preset.name {
                        Ok(r)
                    } else {
                        Err(SandfishError::invalid(
                            "calibrate.out",
                            path.display(),
                            format!("results of scale {} (found {})", preset.name, r.scale),
                        ))
                    }
                });
                results.lock().map_err(poisoned)?[i] = Some(record);
            }
            None => pending.push(i),
        }
    }
    let bar = if options.progress {
        let bar = indicatif::ProgressBar::new(tasks.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_message(format!("repose {} scale", preset.name));
        bar.set_position((tasks.len() - pending.len()) as u64);
        bar.reset_eta();
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..options.jobs.min(pending.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&i) = pending.get(k) else { break };
                    let (run, seed) = &tasks[i];
                    let outcome = run_one(run, preset, *seed).and_then(|record| {
                        if let Some(dir) = &options.out_dir {
                            write_atomically(
                                &record_path(dir, &run.id, *seed),
                                record_csv(&record)?.as_bytes(),
                            )?;
                        }
                        Ok(record)
                    });
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(outcome);
                    }
                    bar.inc(1);
                }
            });
        }
    });
    bar.finish_and_clear();
    let results = results.into_inner().map_err(poisoned)?;
    results
        .into_iter()
        .zip(tasks)
        .map(|(r, (run, seed))| {
            r.unwrap_or_else(|| {
                Err(SandfishError::Simulation {
                    message: format!("run {} seed {seed} was not executed", run.id),
                })
            })
        })
        .collect()
}

fn poisoned<T>(_: std::sync::PoisonError<T>) -> SandfishError {
    SandfishError::Simulation {
        message: "a worker thread panicked".into(),
    }
}

/// sandfish's angle of one design run over its seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub run: DesignRun,
    /// Packing seeds of its records, ascending (with or without an angle).
    pub seeds: Vec<u64>,
    /// Angles per seed (degrees), in seed order.
    pub angles_deg: Vec<f64>,
    /// Mean over seeds (degrees).
    pub mean_deg: f64,
    /// Sample standard deviation over seeds (degrees); None with one seed.
    pub seed_sd_deg: Option<f64>,
    /// Whether every seed's pile met the rest criterion.
    pub at_rest: bool,
    /// Seeds whose pile gave no angle (e.g. the column stood); not in `angles_deg`.
    pub failed_seeds: usize,
    /// Height of the pile's top above the plate per seed, every seed (m): for a standing
    /// column the number that compares scales.
    pub pile_heights_m: Vec<f64>,
}

/// Agreement of sandfish's angles with the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Agreement {
    /// Runs compared.
    pub n: usize,
    /// √(mean (sandfish − paper)²) (degrees).
    pub rms_difference_deg: f64,
    /// mean (sandfish − paper) (degrees).
    pub mean_bias_deg: f64,
    /// Pearson correlation of sandfish's and the paper's angles.
    pub correlation: f64,
    /// Pooled seed-to-seed standard deviation √(mean sᵢ²) over runs with ≥ 2 seeds (degrees).
    pub pooled_seed_sd_deg: Option<f64>,
}

/// Groups records by run (design order) and averages over seeds.
pub fn summarize(design: &[DesignRun], records: &[RunRecord]) -> Vec<RunSummary> {
    design
        .iter()
        .filter_map(|run| {
            let mut mine: Vec<&RunRecord> = records.iter().filter(|r| r.id == run.id).collect();
            if mine.is_empty() {
                return None;
            }
            mine.sort_by_key(|r| r.seed);
            let seeds: Vec<u64> = mine.iter().map(|r| r.seed).collect();
            let failed = mine.iter().filter(|r| !r.angle_deg.is_finite()).count();
            let pile_heights_m: Vec<f64> = mine.iter().map(|r| r.pile_height_m).collect();
            let angles_deg: Vec<f64> = mine
                .iter()
                .map(|r| r.angle_deg)
                .filter(|a| a.is_finite())
                .collect();
            if angles_deg.is_empty() {
                return Some(RunSummary {
                    run: run.clone(),
                    seeds,
                    angles_deg,
                    mean_deg: f64::NAN,
                    seed_sd_deg: None,
                    at_rest: mine.iter().all(|r| r.at_rest),
                    failed_seeds: failed,
                    pile_heights_m,
                });
            }
            let n = angles_deg.len() as f64;
            let mean_deg = angles_deg.iter().sum::<f64>() / n;
            let seed_sd_deg = (angles_deg.len() >= 2).then(|| {
                (angles_deg
                    .iter()
                    .map(|a| (a - mean_deg).powi(2))
                    .sum::<f64>()
                    / (n - 1.0))
                    .sqrt()
            });
            Some(RunSummary {
                run: run.clone(),
                seeds,
                at_rest: mine.iter().all(|r| r.at_rest),
                failed_seeds: failed,
                pile_heights_m,
                angles_deg,
                mean_deg,
                seed_sd_deg,
            })
        })
        .collect()
}

/// RMS difference, bias and correlation over the summaries that have a paper angle.
pub fn agreement(summaries: &[RunSummary]) -> Option<Agreement> {
    let pairs: Vec<(f64, f64)> = summaries
        .iter()
        .filter(|s| s.mean_deg.is_finite())
        .filter_map(|s| s.run.paper_angle_deg.map(|p| (s.mean_deg, p)))
        .collect();
    if pairs.len() < 2 {
        return None;
    }
    let n = pairs.len() as f64;
    let diffs: Vec<f64> = pairs.iter().map(|(s, p)| s - p).collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let bias = diffs.iter().sum::<f64>() / n;
    let (ms, mp) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pairs.iter().map(|(s, p)| (s - ms) * (p - mp)).sum();
    let sxx: f64 = pairs.iter().map(|(s, _)| (s - ms).powi(2)).sum();
    let syy: f64 = pairs.iter().map(|(_, p)| (p - mp).powi(2)).sum();
    let sds: Vec<f64> = summaries.iter().filter_map(|s| s.seed_sd_deg).collect();
    Some(Agreement {
        n: pairs.len(),
        rms_difference_deg: rms,
        mean_bias_deg: bias,
        correlation: if sxx > 0.0 && syy > 0.0 {
            sxy / (sxx * syy).sqrt()
        } else {
            f64::NAN
        },
        pooled_seed_sd_deg: (!sds.is_empty())
            .then(|| (sds.iter().map(|s| s * s).sum::<f64>() / sds.len() as f64).sqrt()),
    })
}

/// Agreement in order when some runs stand as columns (no angle): every compared run with a
/// paper angle, a column ranked above every pile (a free-standing wall is steeper than any
/// slope; the columns tie), Spearman's rank correlation with average ranks for ties (e.g.
/// Hollander & Wolfe, Nonparametric Statistical Methods, §8.5). And the paper's mean angle of
/// the runs that stood and of those that formed piles: if the columns are the paper's steep
/// runs, the first is the larger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankAgreement {
    /// Runs ranked (piles and columns).
    pub n: usize,
    /// Runs that stood as columns.
    pub columns: usize,
    /// Spearman's ρ between the paper's angles and sandfish's (columns at the top rank).
    pub spearman: f64,
    /// The paper's mean angle over the runs that stood in sandfish (degrees; NaN if none).
    pub paper_mean_of_columns_deg: f64,
    /// The paper's mean angle over the runs that formed piles (degrees; NaN if none).
    pub paper_mean_of_piles_deg: f64,
}

/// Average ranks 1..=n (ties share the mean of their ranks).
fn average_ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        for &k in &order[i..=j] {
            ranks[k] = 0.5 * (i + j) as f64 + 1.0;
        }
        i = j + 1;
    }
    ranks
}

/// [`RankAgreement`] over `summaries` (None with fewer than 3 runs or no spread).
pub fn rank_agreement(summaries: &[RunSummary]) -> Option<RankAgreement> {
    let runs: Vec<(f64, f64)> = summaries
        .iter()
        .filter_map(|s| {
            s.run.paper_angle_deg.map(|p| {
                let ours = if s.mean_deg.is_finite() {
                    s.mean_deg
                } else {
                    f64::INFINITY
                };
                (p, ours)
            })
        })
        .collect();
    if runs.len() < 3 {
        return None;
    }
    let rp = average_ranks(&runs.iter().map(|r| r.0).collect::<Vec<_>>());
    let rs = average_ranks(&runs.iter().map(|r| r.1).collect::<Vec<_>>());
    let n = runs.len() as f64;
    let m = 0.5 * (n + 1.0);
    let sxy: f64 = rp.iter().zip(&rs).map(|(a, b)| (a - m) * (b - m)).sum();
    let sxx: f64 = rp.iter().map(|a| (a - m).powi(2)).sum();
    let syy: f64 = rs.iter().map(|b| (b - m).powi(2)).sum();
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    let mean = |v: Vec<f64>| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let columns: Vec<f64> = runs
        .iter()
        .filter(|r| r.1.is_infinite())
        .map(|r| r.0)
        .collect();
    let piles: Vec<f64> = runs
        .iter()
        .filter(|r| r.1.is_finite())
        .map(|r| r.0)
        .collect();
    Some(RankAgreement {
        n: runs.len(),
        columns: columns.len(),
        spearman: sxy / (sxx * syy).sqrt(),
        paper_mean_of_columns_deg: mean(columns),
        paper_mean_of_piles_deg: mean(piles),
    })
}

const FACTOR_HEADER: [&str; 10] = [
    "A_poisson",
    "B_density_kg_m3",
    "C_shear_modulus_mpa",
    "D_restitution_pp",
    "E_static_friction_pp",
    "F_rolling_friction_pp",
    "G_restitution_pw",
    "H_static_friction_pw",
    "J_rolling_friction_pw",
    "K_surface_energy_j_m2",
];

/// The comparison table as CSV: run, parameters, paper's angle, sandfish's angle (mean over
/// seeds, per-seed angles, seed sd), difference.
pub fn results_csv(summaries: &[RunSummary]) -> String {
    let mut s = format!(
        "id,table,run,{},paper_angle_deg,sandfish_angle_deg,seed_angles_deg,seed_sd_deg,difference_deg,at_rest,failed_seeds,seed_pile_heights_m\n",
        FACTOR_HEADER.join(",")
    );
    for r in summaries {
        let cols: Vec<String> = r
            .run
            .factors
            .paper_columns()
            .iter()
            .map(|v| format!("{v}"))
            .collect();
        let paper = r.run.paper_angle_deg;
        s.push_str(&format!(
            "{},{},{},{},{},{:.3},{},{},{},{},{},{}\n",
            r.run.id,
            r.run.table,
            r.run.run,
            cols.join(","),
            paper.map_or(String::new(), |p| p.to_string()),
            r.mean_deg,
            r.angles_deg
                .iter()
                .map(|a| format!("{a:.3}"))
                .collect::<Vec<_>>()
                .join(";"),
            r.seed_sd_deg.map_or(String::new(), |v| format!("{v:.3}")),
            paper.map_or(String::new(), |p| format!("{:.3}", r.mean_deg - p)),
            r.at_rest,
            r.failed_seeds,
            r.pile_heights_m
                .iter()
                .map(|h| format!("{h:.5}"))
                .collect::<Vec<_>>()
                .join(";")
        ));
    }
    s
}

/// The comparison table as markdown (factors abbreviated to the letters).
pub fn results_markdown(summaries: &[RunSummary]) -> String {
    let rows: Vec<Vec<String>> = summaries
        .iter()
        .map(|r| {
            let c = r.run.factors.paper_columns();
            let paper = r.run.paper_angle_deg;
            vec![
                r.run.id.clone(),
                c.iter()
                    .map(|v| format!("{v}"))
                    .collect::<Vec<_>>()
                    .join(" / "),
                paper.map_or("–".into(), |p| format!("{p:.2}")),
                format!("{:.2}", r.mean_deg),
                r.seed_sd_deg.map_or("–".into(), |v| format!("{v:.2}")),
                paper.map_or("–".into(), |p| format!("{:+.2}", r.mean_deg - p)),
                if r.failed_seeds > 0 {
                    format!("{} seed(s) without angle", r.failed_seeds)
                } else if r.at_rest {
                    "yes".into()
                } else {
                    "no".into()
                },
                r.pile_heights_m
                    .iter()
                    .map(|h| format!("{:.1}", h * 1e3))
                    .collect::<Vec<_>>()
                    .join(" / "),
            ]
        })
        .collect();
    crate::engine::io::markdown_table(
        &[
            "run",
            "A / B / C (MPa) / D / E / F / G / H / J / K",
            "paper (°)",
            "sandfish (°)",
            "seed sd (°)",
            "difference (°)",
            "at rest",
            "pile top (mm), per seed",
        ],
        &rows,
    )
}

/// Parity plot: sandfish's angle against the paper's, one marker series per table, and y = x.
pub fn parity_plot(summaries: &[RunSummary], scale: &str) -> LinePlot {
    let mut plot = LinePlot::new(
        format!("Repose angle: sandfish ({scale} scale) vs the paper's EDEM runs"),
        "paper's angle (°)",
        "sandfish angle (°)",
    );
    let (lo, hi) = summaries
        .iter()
        .flat_map(|s| [Some(s.mean_deg), s.run.paper_angle_deg])
        .flatten()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() {
        plot = plot.with_series(Series::new(
            "y = x",
            vec![(lo, lo), (hi, hi)],
            SeriesStyle::DashedLine,
        ));
    }
    for (table, label, color) in [
        ("5", "Table 5 (Plackett–Burman)", "#1f77b4"),
        ("7", "Table 7 (steepest ascent)", "#2ca02c"),
        ("8", "Table 8 (Box–Behnken)", "#d62728"),
        ("9", "Table 9 (calibrated)", "#000000"),
    ] {
        let points: Vec<(f64, f64)> = summaries
            .iter()
            .filter(|s| s.run.table == table)
            .filter(|s| s.mean_deg.is_finite())
            .filter_map(|s| s.run.paper_angle_deg.map(|p| (p, s.mean_deg)))
            .collect();
        if !points.is_empty() {
            plot = plot
                .with_series(Series::new(label, points, SeriesStyle::Markers).with_color(color));
        }
    }
    plot
}

/// Which design runs get all the packing seeds (the others run at their first seed only).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SeedSubset {
    /// Every run.
    All,
    /// The 12 Plackett–Burman runs and the Table 9 set.
    PlackettBurmanAndTable9,
    /// The Table 9 set only.
    Table9,
    /// The runs with these ids (`pb01`, `sa3`, `bbd02`, `table9`, ...), e.g. one of Table 8's
    /// five identical centre points, whose replicates differ only by the packing.
    Listed(Vec<String>),
}

impl SeedSubset {
    fn includes(&self, run: &DesignRun) -> bool {
        match self {
            SeedSubset::All => true,
            SeedSubset::PlackettBurmanAndTable9 => run.table == "5" || run.table == "9",
            SeedSubset::Table9 => run.table == "9",
            SeedSubset::Listed(ids) => ids.contains(&run.id),
        }
    }
}

/// The design's run ids in task order (Tables 5, 7, 8, then `table9`): what `--runs` and a
/// listed seed subset accept.
pub fn design_run_ids() -> Result<Vec<String>> {
    let mut ids: Vec<String> = paper_design()?.into_iter().map(|r| r.id).collect();
    ids.push(table9_run().id);
    Ok(ids)
}

/// Checks that every id names a design run; the error names the first one that does not.
pub fn check_run_ids(field: &str, ids: &[String]) -> Result<()> {
    let known = design_run_ids()?;
    match ids.iter().find(|id| !known.contains(id)) {
        Some(bad) => Err(SandfishError::invalid(
            field,
            bad,
            "run ids of Tables 5, 7, 8 (pb01..pb12, sa1..sa5, bbd01..bbd29) or table9",
        )),
        None => Ok(()),
    }
}

/// What `sandfish calibrate --design paper` does.
#[derive(Debug, Clone)]
pub struct CalibrateConfig {
    pub preset: ReposePreset,
    /// Packing seeds per run: 1..=seeds (a repeat under [`ReplicatePackings::Distinct`]:
    /// shifted, see there).
    pub seeds: u64,
    /// Runs that get all `seeds` seeds; the others run at their first seed only.
    pub seed_subset: SeedSubset,
    /// Only these design runs (ids as in the table; None: all 46 and the Table 9 set). The
    /// agreement is then over the runs made; the paper's analysis needs all of them.
    pub only_runs: Option<Vec<String>>,
    pub runner: RunnerOptions,
    /// Packing seeds 1..=verify_seeds of the verification run at the inverse-calibration
    /// solution; 0: no verification.
    pub verify_seeds: u64,
    /// Every run's surface energy K × this (1: the paper's values). An investigation switch
    /// (docs/repose.md, "Results and investigation"): 0 runs the 46 sets without cohesion, to
    /// separate the frictional response from the JKR one. The tables show the scaled K.
    pub surface_energy_factor: f64,
    /// Which of the paper's columns are read as static and which as rolling friction
    /// (investigation; the default is the tables as printed).
    pub friction_reading: FrictionReading,
    /// Whether repeated design points (Table 8's five centre points) share their packings or
    /// each get their own.
    pub replicate_packings: ReplicatePackings,
}

/// The packing seeds of repeated design points. Table 8 repeats its centre point five times
/// (runs 2, 12, 16, 20, 29); in EDEM the repeats differ by their random packing (48.54–53.52°),
/// and that spread is the pure error of the Box–Behnken fit's lack-of-fit test
/// (`calibration::anova::pure_error`). sandfish is deterministic, so identical inputs at the
/// same seed are identical runs and give no pure error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplicatePackings {
    /// Every run uses packing seeds 1..=n (the committed tables): repeats are identical.
    Shared,
    /// The i-th repeat of a set within its table (i = 0, 1, ...; design order) uses packing
    /// seeds i·n + 1 ..= i·n + n (only i·n + 1 if it is not in the seed subset), so each repeat
    /// is its own random packing, as in EDEM.
    Distinct,
}

impl ReplicatePackings {
    /// `shared` or `distinct`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "shared" => Ok(Self::Shared),
            "distinct" => Ok(Self::Distinct),
            other => Err(SandfishError::invalid(
                "calibrate.replicate_packings",
                other,
                "shared or distinct",
            )),
        }
    }
}

/// For each run of `design`, how many earlier runs of the same table have bitwise-equal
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

/// How the design's friction columns are read (docs/repose.md, "Results and investigation",
/// finding 4). The paper prints E = particle–particle static friction (0.2–1.2) and F = rolling
/// friction (0.1–0.7), H and J the same for particle–steel; its own responses behave as if the
/// labels were the other way round, which these readings test. Not a correction of the data:
/// the tables stay as printed and the reading is named in every output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionReading {
    /// E and H static, F and J rolling friction, as printed.
    AsPrinted,
    /// E and F exchanged (particle–particle); H and J as printed.
    SwappedParticleParticle,
    /// E ↔ F and H ↔ J exchanged.
    SwappedBoth,
}

impl FrictionReading {
    /// `printed`, `swapped-pp` or `swapped-all`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "printed" => Ok(Self::AsPrinted),
            "swapped-pp" => Ok(Self::SwappedParticleParticle),
            "swapped-all" => Ok(Self::SwappedBoth),
            other => Err(SandfishError::invalid(
                "calibrate.friction_reading",
                other,
                "printed, swapped-pp or swapped-all",
            )),
        }
    }

    /// The factors as this reading interprets them.
    pub fn apply(self, mut f: ReposeFactors) -> ReposeFactors {
        if self != Self::AsPrinted {
            std::mem::swap(&mut f.static_friction_pp, &mut f.rolling_friction_pp);
        }
        if self == Self::SwappedBoth {
            std::mem::swap(&mut f.static_friction_pw, &mut f.rolling_friction_pw);
        }
        f
    }
}

/// Everything the 46-run comparison produced.
#[derive(Debug, Clone)]
pub struct CalibrateOutcome {
    pub summaries: Vec<RunSummary>,
    /// Agreement over the 46 runs of Tables 5, 7, 8.
    pub agreement: Option<Agreement>,
    /// Agreement in order with the standing columns ranked on top.
    pub rank_agreement: Option<RankAgreement>,
    /// The Table 9 set (seed-averaged).
    pub table9: Option<RunSummary>,
    /// The paper's analysis on sandfish's angles (None if some run gave no angle).
    pub recalibration: std::result::Result<super::repose_recalibration::Recalibration, String>,
    /// The verification run at the recalibrated 53° solution.
    pub verification: Option<RunSummary>,
    /// Records of every task (including the verification), task order.
    pub records: Vec<RunRecord>,
}

/// One simulation of a calibration table: a design run at a packing seed.
pub type DesignTask = (DesignRun, u64);

/// Most packing seeds per run (`--seeds`, `--verify-seeds`): at a minute or more per
/// simulation, 10 000 seeds are already weeks of CPU; a larger count is a typing error, refused
/// before any task list is built (instead of an allocation failure).
pub const MAX_SEEDS: u64 = 10_000;

/// The design runs `config` selects (K already × `surface_energy_factor`) and the (run, seed)
/// tasks in execution order: the Table 9 set at every seed first (the headline number), then
/// the first seed of every other run, then the other seeds of the subset, so that an
/// interrupted table keeps the most useful part.
pub fn design_tasks(config: &CalibrateConfig) -> Result<(Vec<DesignRun>, Vec<DesignTask>)> {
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
    let k_factor = config.surface_energy_factor;
    if !(k_factor.is_finite() && k_factor >= 0.0) {
        return Err(SandfishError::invalid(
            "calibrate.surface_energy_factor",
            k_factor,
            "finite and >= 0",
        ));
    }
    if let Some(ids) = &config.only_runs {
        check_run_ids("calibrate.runs", ids)?;
    }
    if let SeedSubset::Listed(ids) = &config.seed_subset {
        check_run_ids("calibrate.seed_subset", ids)?;
    }
    let mut design = paper_design()?;
    design.push(table9_run());
    // Repeats are counted over the whole design, so a run's packing seeds do not depend on
    // which other runs `--runs` selects (a folder resumed with other runs stays consistent).
    let repeats: std::collections::BTreeMap<String, u64> = design
        .iter()
        .map(|run| run.id.clone())
        .zip(repeat_indices(&design))
        .collect();
    if let Some(ids) = &config.only_runs {
        design.retain(|run| ids.contains(&run.id));
    }
    for run in &mut design {
        run.factors.surface_energy_j_m2 *= k_factor;
        run.factors = config.friction_reading.apply(run.factors);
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
    // The packing seed of a run's seed s: s, or with distinct repeats i·n + s.
    let offsets: Vec<u64> = match config.replicate_packings {
        ReplicatePackings::Shared => vec![0; others.len()],
        ReplicatePackings::Distinct => others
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
            .collect::<Result<_>>()?,
    };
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

/// Runs the 46 runs (+ Table 9, + verification) and analyses them.
pub fn calibrate(config: &CalibrateConfig) -> Result<CalibrateOutcome> {
    let (design, tasks) = design_tasks(config)?;
    let k_factor = config.surface_energy_factor;
    let mut records = run_design(&tasks, &config.preset, &config.runner)?;
    let summaries = summarize(&design, &records);
    let compared: Vec<RunSummary> = summaries
        .iter()
        .filter(|s| s.run.table != "9")
        .cloned()
        .collect();
    let recalibration =
        super::repose_recalibration::recalibrate(&summaries).map_err(|e| e.to_string());
    let mut verification = None;
    if config.verify_seeds > 0
        && let Ok(rc) = &recalibration
        && let Some(mut factors) = rc.verification_factors()
    {
        factors.surface_energy_j_m2 *= k_factor;
        let factors = config.friction_reading.apply(factors);
        let run = DesignRun {
            id: verification_id(&factors),
            table: "verify".into(),
            run: 1,
            factors,
            paper_angle_deg: Some(crate::study::calibration::paper_chain::TARGET_REPOSE_DEG),
        };
        let vtasks: Vec<(DesignRun, u64)> = (1..=config.verify_seeds)
            .map(|s| (run.clone(), s))
            .collect();
        let vrecords = run_design(&vtasks, &config.preset, &config.runner)?;
        verification = summarize(std::slice::from_ref(&run), &vrecords)
            .into_iter()
            .next();
        records.extend(vrecords);
    }
    Ok(CalibrateOutcome {
        agreement: agreement(&compared),
        rank_agreement: rank_agreement(&compared),
        table9: summaries.iter().find(|s| s.run.table == "9").cloned(),
        summaries,
        recalibration,
        verification,
        records,
    })
}

/// The id (and record file name) of the verification run at `factors`: `verify-` and the
/// FNV-1a hash of the factors' exact Debug text. A folder resumed with more runs or other
/// replicate packings may reach another 53° solution; its verification is then a new run, never
/// the record of the old solution read back under the same name.
pub fn verification_id(factors: &ReposeFactors) -> String {
    let text = format!("{factors:?}");
    format!(
        "verify-{:016x}",
        crate::engine::record::hash::fnv1a_64(text.as_bytes())
    )
}

/// The Table 9 line of a summary: the mean angle and its difference to the measured 53°, the
/// seeds that gave no angle, and the column tops where no seed did.
fn table9_sentence(t: &RunSummary) -> String {
    let target = crate::study::calibration::paper_chain::TARGET_REPOSE_DEG;
    let failed = if t.failed_seeds > 0 {
        format!("; {} seed(s) without angle", t.failed_seeds)
    } else {
        String::new()
    };
    if t.angles_deg.is_empty() {
        return format!(
            "Table 9 set: no angle at any seed (the column stands; tops {}), measured {target}°: not comparable (target: within 2°).\n\n",
            column_tops(&t.pile_heights_m)
        );
    }
    let seeds: Vec<String> = t.angles_deg.iter().map(|a| format!("{a:.2}°")).collect();
    format!(
        "Table 9 set: sandfish {:.2}° (seeds: {}{failed}), measured {target}°: difference {:+.2}° (target: within 2°; {}).\n\n",
        t.mean_deg,
        seeds.join(", "),
        t.mean_deg - target,
        target_verdict(&t.angles_deg)
    )
}

/// Column tops per seed in mm, e.g. `45.4 mm, 45.9 mm`.
fn column_tops(pile_heights_m: &[f64]) -> String {
    pile_heights_m
        .iter()
        .map(|h| format!("{:.1} mm", h * 1e3))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Half width of the repose target: within 2° of the measured 53°.
pub const TARGET_TOLERANCE_DEG: f64 = 2.0;

/// Whether the mean angle over packing seeds is within [`TARGET_TOLERANCE_DEG`] of 53°, judged
/// by the 95 % Student-t interval of the mean (`analysis::window_stats::t_interval`): within when
/// the whole interval is inside 53 ± 2°, outside when none of it is, otherwise not resolved by
/// the seeds run. With one seed there is no interval, and no verdict.
pub fn target_verdict(angles_deg: &[f64]) -> String {
    let target = crate::study::calibration::paper_chain::TARGET_REPOSE_DEG;
    let (lo, hi) = (target - TARGET_TOLERANCE_DEG, target + TARGET_TOLERANCE_DEG);
    let Ok(ci) = crate::study::analysis::window_stats::t_interval(angles_deg, 0.95) else {
        return format!(
            "{} seed(s) with an angle: no interval, no verdict",
            angles_deg.len()
        );
    };
    let (a, b) = (ci.mean - ci.half_width, ci.mean + ci.half_width);
    let verdict = if a >= lo && b <= hi {
        "within the target"
    } else if b < lo || a > hi {
        "outside the target"
    } else {
        "not resolved by these seeds"
    };
    format!(
        "sd {:.2}° over {} seeds, 95 % interval of the mean {a:.2}–{b:.2}°: {verdict}",
        ci.sd, ci.n
    )
}

impl CalibrateOutcome {
    /// Markdown: agreement, the table, the Table 9 set, the re-done analysis, the verification.
    pub fn markdown(&self, preset: &ReposePreset) -> String {
        let mut md = String::new();
        if let Some(a) = &self.agreement {
            md.push_str(&format!(
                "Over the paper's {} runs ({} scale): RMS difference **{:.2}°**, mean bias {:+.2}°, \
                 correlation r = **{:.3}**; pooled seed-to-seed sd {}. Targets (reference scale): RMS ≤ 4°, r ≥ 0.9.\n\n",
                a.n,
                preset.name,
                a.rms_difference_deg,
                a.mean_bias_deg,
                a.correlation,
                a.pooled_seed_sd_deg
                    .map_or("– (one seed)".to_string(), |s| format!("{s:.2}°"))
            ));
        }
        if let Some(r) = &self.rank_agreement {
            if r.columns == 0 {
                md.push_str(&format!(
                    "Every run formed a pile: Spearman ρ = **{:.3}** over {} runs.\n\n",
                    r.spearman, r.n
                ));
            } else {
                md.push_str(&format!(
                    "In order, with the {} standing column(s) ranked above every pile: Spearman ρ = **{:.3}** \
                     over {} runs; the paper's mean angle of the runs that stood {:.2}°, of the runs that \
                     formed piles {:.2}°.\n\n",
                    r.columns,
                    r.spearman,
                    r.n,
                    r.paper_mean_of_columns_deg,
                    r.paper_mean_of_piles_deg
                ));
            }
        }
        if let Some(t) = &self.table9 {
            md.push_str(&table9_sentence(t));
        }
        md.push_str(&results_markdown(&self.summaries));
        md.push('\n');
        match &self.recalibration {
            Ok(rc) => match rc.markdown() {
                Ok(text) => md.push_str(&text),
                Err(e) => md.push_str(&format!("Analysis table failed: {e}\n")),
            },
            Err(e) => md.push_str(&format!(
                "The paper's analysis could not be re-done on sandfish's angles: {e}\n"
            )),
        }
        match &self.verification {
            Some(v) if v.angles_deg.is_empty() => md.push_str(&format!(
                "\nVerification run at the best 53° solution (other factors at the centre levels; run `{}`): no angle at any seed (the column stands; tops {}).\n",
                v.run.id,
                column_tops(&v.pile_heights_m)
            )),
            Some(v) => md.push_str(&format!(
                "\nVerification run at the best 53° solution (other factors at the centre levels; run `{}`): {:.2}° (seeds: {}{}), {:+.2}° from 53° ({}).\n",
                v.run.id,
                v.mean_deg,
                v.angles_deg
                    .iter()
                    .map(|a| format!("{a:.2}°"))
                    .collect::<Vec<_>>()
                    .join(", "),
                if v.failed_seeds > 0 {
                    format!("; {} seed(s) without angle", v.failed_seeds)
                } else {
                    String::new()
                },
                v.mean_deg - crate::study::calibration::paper_chain::TARGET_REPOSE_DEG,
                target_verdict(&v.angles_deg)
            )),
            None if self.recalibration.is_err() => md.push_str(
                "\nNo verification run: the analysis above did not run, so there is no 53° solution.\n",
            ),
            None => md.push_str("\nNo verification run (no 53° solution inside the Box–Behnken cube, or not requested).\n"),
        }
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(paper: f64, ours: f64) -> RunSummary {
        RunSummary {
            run: DesignRun {
                id: "x".into(),
                table: "5".into(),
                run: 1,
                factors: ReposeFactors::table9(),
                paper_angle_deg: Some(paper),
            },
            seeds: vec![1],
            angles_deg: vec![ours].into_iter().filter(|a| a.is_finite()).collect(),
            mean_deg: ours,
            seed_sd_deg: None,
            at_rest: true,
            failed_seeds: usize::from(!ours.is_finite()),
            pile_heights_m: vec![0.02],
        }
    }

    #[test]
    fn a_run_without_an_angle_keeps_its_seeds_rest_flags() {
        // A column that stands still is at rest; results.csv must not call it moving.
        let run = summary(53.0, f64::NAN).run;
        let record = |seed: u64, at_rest: bool| RunRecord {
            id: "x".into(),
            seed,
            scale: "quick".into(),
            angle_deg: f64::NAN,
            angle_se_deg: f64::NAN,
            sector_sd_deg: f64::NAN,
            left_deg: f64::NAN,
            right_deg: f64::NAN,
            pile_height_m: 0.04,
            at_rest,
            particles: 680,
            time_step_s: 1e-6,
            steps: 1,
            wall_s: 0.0,
            us_per_particle_step: 0.1,
            note: "numerical failure: cannot measure an angle of repose".into(),
        };
        let design = std::slice::from_ref(&run);
        let standing = summarize(design, &[record(1, true), record(2, true)]);
        assert!(standing[0].at_rest && standing[0].mean_deg.is_nan());
        let moving = summarize(design, &[record(1, true), record(2, false)]);
        assert!(!moving[0].at_rest);
    }

    #[test]
    fn table9_sentence_names_standing_columns_instead_of_nan() {
        let column = summary(53.0, f64::NAN);
        let text = table9_sentence(&column);
        assert!(text.contains("no angle at any seed"), "{text}");
        assert!(text.contains("tops 20.0 mm"), "{text}");
        assert!(!text.contains("NaN"), "{text}");
        let pile = summary(53.0, 51.5);
        let text = table9_sentence(&pile);
        assert!(text.contains("sandfish 51.50°"), "{text}");
        assert!(text.contains("difference -1.50°"), "{text}");
    }

    #[test]
    fn rank_agreement_puts_columns_on_top_and_averages_ties() {
        // Paper 20, 30, 40, 50; sandfish 25, 10, column, column. Ranks: paper 1 2 3 4, sandfish
        // 2 1 3.5 3.5: ρ = Σ(a−2.5)(b−2.5)/√(Σ(a−2.5)² Σ(b−2.5)²) = 3.5/√(5 · 4.5) = 0.7379.
        let s = [
            summary(20.0, 25.0),
            summary(30.0, 10.0),
            summary(40.0, f64::NAN),
            summary(50.0, f64::NAN),
        ];
        let r = rank_agreement(&s).unwrap();
        assert_eq!((r.n, r.columns), (4, 2));
        assert!(
            (r.spearman - 3.5 / (5.0f64 * 4.5).sqrt()).abs() < 1e-12,
            "{r:?}"
        );
        assert_eq!(r.paper_mean_of_columns_deg, 45.0);
        assert_eq!(r.paper_mean_of_piles_deg, 25.0);
        assert_eq!(average_ranks(&[3.0, 1.0, 3.0]), vec![2.5, 1.0, 2.5]);
    }

    #[test]
    fn a_folder_accepts_new_runs_but_refuses_changed_ones() {
        let dir = std::env::temp_dir().join(format!("sandfish_guard_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let preset = ReposePreset::quick();
        let design = paper_design().unwrap();
        let task = |id: &str| {
            let run = design.iter().find(|r| r.id == id).unwrap().clone();
            (run, 1)
        };
        // First `--runs pb01`, then `--runs pb01,pb02`: pb02 is added to the record.
        check_run_inputs(&dir, &[task("pb01")], &preset).unwrap();
        check_run_inputs(&dir, &[task("pb01"), task("pb02")], &preset).unwrap();
        let text = std::fs::read_to_string(dir.join("inputs.txt")).unwrap();
        assert!(text.contains("\npb02 ReposeFactors"), "{text}");
        // A record from before `jkr_model` existed ran EDEM's law: still accepted.
        let older = text.replace(PRESET_LINES_ADDED_WITH_DEFAULTS[0], "");
        assert_ne!(older, text);
        std::fs::write(dir.join("inputs.txt"), &older).unwrap();
        check_run_inputs(&dir, &[task("pb01")], &preset).unwrap();
        let hysteretic = ReposePreset {
            jkr_model: super::super::repose::ReposeJkr::JkrHysteretic,
            ..preset.clone()
        };
        assert!(check_run_inputs(&dir, &[task("pb01")], &hysteretic).is_err());
        // A record that ran the steady-angle criterion is not resumed under the default one,
        // although the default line alone would be accepted for a record without the field.
        let steady_record = text.replace(
            "    rest_measure: KineticEnergy,",
            "    rest_measure: SteadyAngle,",
        );
        assert_ne!(steady_record, text);
        std::fs::write(dir.join("inputs.txt"), &steady_record).unwrap();
        assert!(check_run_inputs(&dir, &[task("pb01")], &preset).is_err());
        std::fs::write(dir.join("inputs.txt"), &older).unwrap();
        // pb02 with other factors (e.g. another --surface-energy-factor) is refused.
        let (mut changed, seed) = task("pb02");
        changed.factors.surface_energy_j_m2 = 1.0;
        let err = check_run_inputs(&dir, &[(changed, seed)], &preset).unwrap_err();
        assert!(err.to_string().contains("calibrate.out"), "{err}");
        // Verifications at two solutions are two runs with two ids, both recorded.
        let verify = |e: f64| {
            let (mut run, seed) = task("bbd02");
            run.factors.static_friction_pp = e;
            run.id = verification_id(&run.factors);
            run.table = "verify".into();
            (run, seed)
        };
        let (first, second) = (verify(0.58), verify(0.59));
        assert_ne!(first.0.id, second.0.id);
        check_run_inputs(&dir, std::slice::from_ref(&first), &preset).unwrap();
        check_run_inputs(&dir, std::slice::from_ref(&second), &preset).unwrap();
        let text = std::fs::read_to_string(dir.join("inputs.txt")).unwrap();
        assert!(
            text.contains(&first.0.id) && text.contains(&second.0.id),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_record_read_back_must_be_the_tasks_own() {
        // A record renamed by hand (e.g. an old verify_seed1.csv under a new name) still says
        // which run and seed it is; it is refused, not silently dropped from the summary.
        let dir = std::env::temp_dir().join(format!("sandfish_record_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let preset = ReposePreset::quick();
        let run = paper_design().unwrap().remove(0);
        let record = RunRecord {
            id: "verify".into(),
            seed: 1,
            scale: preset.name.clone(),
            angle_deg: 30.0,
            angle_se_deg: 0.1,
            sector_sd_deg: 0.2,
            left_deg: 30.0,
            right_deg: 30.0,
            pile_height_m: 0.02,
            at_rest: true,
            particles: 680,
            time_step_s: 5e-6,
            steps: 1,
            wall_s: 1.0,
            us_per_particle_step: 0.1,
            note: String::new(),
        };
        std::fs::create_dir_all(dir.join("runs")).unwrap();
        let path = record_path(&dir, &run.id, 1);
        std::fs::write(&path, record_csv(&record).unwrap()).unwrap();
        let options = RunnerOptions {
            out_dir: Some(dir.clone()),
            jobs: 1,
            progress: false,
        };
        let err = run_design(&[(run.clone(), 1)], &preset, &options).unwrap_err();
        assert!(err.to_string().contains("found run verify seed 1"), "{err}");
        // The same record under its own id is read back as it is.
        let own = RunRecord {
            id: run.id.clone(),
            ..record
        };
        std::fs::write(&path, record_csv(&own).unwrap()).unwrap();
        let back = run_design(&[(run, 1)], &preset, &options).unwrap();
        assert_eq!(back, vec![own]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn verification_line_names_a_standing_column_and_gives_the_verdict_for_a_pile() {
        let outcome = |v: RunSummary| CalibrateOutcome {
            summaries: vec![],
            agreement: None,
            rank_agreement: None,
            table9: None,
            recalibration: Err("not run".into()),
            verification: Some(v),
            records: vec![],
        };
        let md = outcome(summary(53.0, f64::NAN)).markdown(&ReposePreset::quick());
        assert!(
            md.contains("no angle at any seed (the column stands; tops 20.0 mm)"),
            "{md}"
        );
        assert!(!md.contains("NaN"), "{md}");
        let mut pile = summary(53.0, 55.0);
        pile.angles_deg = vec![54.0, 55.0, 56.0];
        let md = outcome(pile).markdown(&ReposePreset::quick());
        assert!(
            md.contains("55.00° (seeds: 54.00°, 55.00°, 56.00°), +2.00° from 53°"),
            "{md}"
        );
        assert!(md.contains("not resolved by these seeds"), "{md}");
    }

    #[test]
    fn target_verdict_judges_the_95_percent_interval_against_53_plus_minus_2() {
        // 52.5 and 53.5, five times each: mean 53, sd 0.5·√(10/9) = 0.527, t(0.975, 9) = 2.262,
        // half width 2.262 · 0.527/√10 = 0.377: inside 51–55.
        let tight: Vec<f64> = [52.5, 53.5].repeat(5);
        assert!(
            target_verdict(&tight).ends_with("within the target"),
            "{}",
            target_verdict(&tight)
        );
        // Mean 58, same spread: the whole interval above 55.
        let high: Vec<f64> = tight.iter().map(|a| a + 5.0).collect();
        assert!(target_verdict(&high).ends_with("outside the target"));
        // Session 6's verification (53.63, 55.46, 57.46): mean 55.52, sd 1.92, half width
        // 4.303 · 1.92/√3 = 4.76: the interval 50.8–60.3° straddles 55.
        let three = [53.63, 55.46, 57.46];
        let v = target_verdict(&three);
        assert!(v.ends_with("not resolved by these seeds"), "{v}");
        assert!(v.contains("50.76–60.28°"), "{v}");
        assert!(target_verdict(&[53.0]).contains("no verdict"));
        assert!(target_verdict(&[]).starts_with("0 seed(s) with an angle"));
    }

    #[test]
    fn verification_id_is_the_fnv_hash_of_the_exact_factors() {
        // Pinned, so that the record name of a verification is the same on every machine; the
        // value is FNV-1a of the text after `table9 ` on the table9 line of
        // validation/reference/repose_quick/runs/inputs.txt (the factors' Debug text), computed
        // independently in Python.
        let table9 = table9_run().factors;
        assert_eq!(verification_id(&table9), "verify-a58f1b8075addd94");
        let mut nudged = table9;
        nudged.static_friction_pp = f64::from_bits(table9.static_friction_pp.to_bits() + 1);
        assert_ne!(verification_id(&nudged), verification_id(&table9));
    }
}
