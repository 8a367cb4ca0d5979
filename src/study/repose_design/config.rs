//! What a calibration runs: the preset, the packing seeds per run, the runs that get all of
//! them, the readings of the printed tables, and the packings of repeated design points.

use super::reading::DesignReading;
use super::run_list::DesignRun;
use super::runner::RunnerOptions;
use crate::study::experiments::repose::ReposePreset;
use crate::{Result, SandfishError};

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
    /// Whether `run` gets all the packing seeds.
    pub fn includes(&self, run: &DesignRun) -> bool {
        match self {
            SeedSubset::All => true,
            SeedSubset::PlackettBurmanAndTable9 => run.table == "5" || run.table == "9",
            SeedSubset::Table9 => run.table == "9",
            SeedSubset::Listed(ids) => ids.contains(&run.id),
        }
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
    /// Readings of the printed tables, applied in order to every run's factors before it runs
    /// (none, or [`DesignReading::AsPrinted`]: the tables as printed). The result tables show
    /// the factors as read.
    pub readings: Vec<DesignReading>,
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
