//! Small snapshot of the repose experiment (docs/repose.md), the fast tier's stand-in for
//! `tests/repose_quick.rs` (second tier): Plackett–Burman run 6 (Table 5), the quick scale's
//! shortest run that forms a pile, at packing seed 1. A run is deterministic, so the snapshot
//! pins the f64 bit patterns of the angle and the pile height beside the rounded values; the
//! angle also stays inside the band `tests/repose_quick.rs` allows around the committed
//! reference (`validation/reference/repose_quick/runs/pb06_seed1.csv`: 33.225°). The run goes
//! through the table runner beside a repeat of its set, which the runner simulates only once.

use sandfish::study::experiments::repose::ReposePreset;
use sandfish::study::repose_design::run_list::{DesignRun, paper_design};
use sandfish::study::repose_design::run_record::RunRecord;
use sandfish::study::repose_design::runner::{RunCounts, RunnerOptions, run_design};
use std::sync::Arc;

#[test]
fn plackett_burman_run_6_seed1_at_quick_scale_snapshot() {
    let design = paper_design().unwrap();
    let run = design.iter().find(|r| r.id == "pb06").unwrap();
    // The same set under another id, as Table 8 repeats its centre point: simulated once.
    let repeat = DesignRun {
        id: "pb06_repeat".into(),
        ..run.clone()
    };
    let counts = Arc::new(RunCounts::default());
    let options = RunnerOptions {
        out_dir: None,
        jobs: 2,
        progress: Some(Arc::clone(&counts)),
    };
    let tasks = [(run.clone(), 1), (repeat, 1)];
    let records = run_design(&tasks, &ReposePreset::quick(), &options).unwrap();
    let record = records[0].clone();
    // The same wall-clock time to the nanosecond: one simulation, not two.
    assert!(record.wall_s > 0.0);
    assert_eq!(
        records[1],
        RunRecord {
            id: "pb06_repeat".into(),
            ..record.clone()
        }
    );
    assert_eq!(counts.get(), (2, 2), "both runs counted as finished");
    assert_eq!(record.particles, 680, "the quick fill");
    assert!(record.at_rest, "the pile comes to rest ({})", record.note);
    // Three pooled seed-to-seed sds of the quick piles (≈ 1.43°, tests/repose_quick.rs).
    assert!(
        (record.angle_deg - 33.225).abs() < 4.3,
        "angle {}° ({})",
        record.angle_deg,
        record.note
    );
    let snapshot = format!(
        "pb06 seed 1: angle {:.3} deg (bits {:016x}), left {:.3}, right {:.3}, sector sd {:.3}\n\
         pile height {:.3} mm (bits {:016x}), {} steps\n",
        record.angle_deg,
        record.angle_deg.to_bits(),
        record.left_deg,
        record.right_deg,
        record.sector_sd_deg,
        record.pile_height_m * 1e3,
        record.pile_height_m.to_bits(),
        record.steps,
    );
    insta::assert_snapshot!("pb06_seed1_quick", snapshot);
}
