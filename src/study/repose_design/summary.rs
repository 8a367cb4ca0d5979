//! sandfish's angle of each design run over its packing seeds.

use super::run_list::DesignRun;
use super::run_record::RunRecord;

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

/// A summary of one seed at `ours` degrees for a run whose paper angle is `paper` (NaN: the
/// column stood), for the tests of the modules that read summaries.
#[cfg(test)]
pub(super) fn one_seed_summary(paper: f64, ours: f64) -> RunSummary {
    use crate::study::experiments::repose::ReposeFactors;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_without_an_angle_keeps_its_seeds_rest_flags() {
        // A column that stands still is at rest; results.csv must not call it moving.
        let run = one_seed_summary(53.0, f64::NAN).run;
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
}
