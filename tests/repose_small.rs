//! Small snapshot of the repose experiment (docs/repose.md), the fast tier's stand-in for
//! `tests/repose_quick.rs` (second tier): Plackett–Burman run 6 (Table 5), the quick scale's
//! shortest run that forms a pile, at packing seed 1. A run is deterministic, so the snapshot
//! pins the f64 bit patterns of the angle and the pile height beside the rounded values; the
//! angle also stays inside the band `tests/repose_quick.rs` allows around the committed
//! reference (`validation/reference/repose_quick/runs/pb06_seed1.csv`: 33.225°).

use sandfish::study::experiments::repose::ReposePreset;
use sandfish::study::repose_design::run_list::paper_design;
use sandfish::study::repose_design::run_record::run_one;

#[test]
fn plackett_burman_run_6_seed1_at_quick_scale_snapshot() {
    let design = paper_design().unwrap();
    let run = design.iter().find(|r| r.id == "pb06").unwrap();
    let record = run_one(run, &ReposePreset::quick(), 1).unwrap();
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
