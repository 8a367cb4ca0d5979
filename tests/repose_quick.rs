//! Second test tier (`cargo test --release -- --ignored`; the fast tier's stand-in is
//! `tests/repose_small.rs`). Snapshot tests of the lifting-cylinder repose test at the `quick`
//! scale (docs/repose.md, "Simulation set-up" and "Results and investigation"): the Table 9 set and
//! the 12 Plackett–Burman runs of Table 5, seed 1, against the values pinned from
//! `validation/reference/repose_quick/runs/` (packing seeds 1, 2, 3).
//!
//! A run is deterministic, so on the machine that pinned the values they come back bit for bit
//! and the insta snapshots (rounded to 0.1° / 0.1 mm so a reader sees them) hold exactly. The
//! tolerance assertions are for another platform or compiler, where a last-bit difference in a
//! libm function (cbrt in the JKR inversion) grows, through the chaotic collapse, into another
//! realization of the same pile — statistically another packing seed. So each tolerance is
//! three pooled seed-to-seed standard deviations, computed below from the pinned seeds.

use sandfish::study::experiments::repose::ReposePreset;
use sandfish::study::repose_design::run_list::{paper_design, table9_run};
use sandfish::study::repose_design::run_record::{RunRecord, run_one};

/// What seeds 1, 2, 3 of a run gave at quick scale.
#[derive(Clone, Copy)]
enum Pinned {
    /// A pile: its angle (degrees) per seed.
    Angle([f64; 3]),
    /// The column stood (no flank to fit): the top of the pile (mm) per seed.
    Column([f64; 3]),
}

/// validation/reference/repose_quick/runs/{id}_seed{1,2,3}.csv (2026-12-14, k = 2.5, 680 spheres; PB run 6
/// seed 3 after the two-sided tube faces, docs/repose.md "Apparatus").
const PINNED: [(&str, Pinned); 13] = [
    ("pb01", Pinned::Column([45.24, 45.28, 46.97])),
    ("pb02", Pinned::Column([46.59, 46.64, 47.42])),
    ("pb03", Pinned::Column([45.85, 45.86, 47.19])),
    ("pb04", Pinned::Column([45.95, 45.44, 47.06])),
    ("pb05", Pinned::Column([43.79, 43.17, 44.18])),
    ("pb06", Pinned::Angle([33.225, 32.843, 31.054])),
    ("pb07", Pinned::Angle([19.894, 17.908, 19.072])),
    ("pb08", Pinned::Angle([12.337, 9.617, 11.353])),
    ("pb09", Pinned::Angle([27.328, 26.769, 26.984])),
    ("pb10", Pinned::Angle([29.127, 31.594, 33.975])),
    ("pb11", Pinned::Column([45.17, 45.20, 46.81])),
    ("pb12", Pinned::Column([46.67, 46.52, 47.36])),
    ("table9", Pinned::Column([46.39, 46.35, 47.31])),
];

fn sample_variance(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
}

/// Pooled seed-to-seed sd √(mean s²) over the pinned runs of one kind.
fn pooled_sd(angles: bool) -> f64 {
    let vars: Vec<f64> = PINNED
        .iter()
        .filter_map(|(_, p)| match (p, angles) {
            (Pinned::Angle(v), true) | (Pinned::Column(v), false) => {
                let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
                (finite.len() >= 2).then(|| sample_variance(&finite))
            }
            _ => None,
        })
        .collect();
    (vars.iter().sum::<f64>() / vars.len() as f64).sqrt()
}

fn pinned(id: &str) -> Pinned {
    PINNED
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, p)| *p)
        .unwrap_or_else(|| panic!("no pinned values for {id}"))
}

/// Runs the design runs `ids` at quick scale, seed 1; checks each against its pins and returns
/// the snapshot text.
fn run_and_check(ids: &[&str]) -> String {
    let mut design = paper_design().unwrap();
    design.push(table9_run());
    let preset = ReposePreset::quick();
    // Pooled over 5 piles and 8 columns × 3 seeds: angle sd ≈ 1.43°, top sd ≈ 0.7 mm.
    let (angle_tol, top_tol) = (3.0 * pooled_sd(true), 3.0 * pooled_sd(false));
    let mut text = String::new();
    for id in ids {
        let run = design.iter().find(|r| r.id == *id).unwrap();
        let record: RunRecord = run_one(run, &preset, 1).unwrap();
        assert_eq!(record.particles, 680, "{id}: the quick fill");
        match pinned(id) {
            Pinned::Angle(seeds) => {
                assert!(
                    record.angle_deg.is_finite(),
                    "{id}: pinned a pile, got none ({})",
                    record.note
                );
                assert!(
                    (record.angle_deg - seeds[0]).abs() <= angle_tol,
                    "{id}: {:.2}° vs pinned {:.2}° ± {angle_tol:.2}°",
                    record.angle_deg,
                    seeds[0]
                );
                text.push_str(&format!("{id}: {:.1} deg\n", record.angle_deg));
            }
            Pinned::Column(seeds) => {
                // The finding this pins: with cohesion (K > 0) or high friction the column
                // stands and there is no flank to measure.
                assert!(
                    !record.angle_deg.is_finite(),
                    "{id}: pinned a standing column, got a pile of {:.2}°",
                    record.angle_deg
                );
                let top_mm = record.pile_height_m * 1e3;
                assert!(
                    (top_mm - seeds[0]).abs() <= top_tol,
                    "{id}: top {top_mm:.2} mm vs pinned {:.2} ± {top_tol:.2} mm",
                    seeds[0]
                );
                text.push_str(&format!("{id}: column stands, top {top_mm:.1} mm\n"));
            }
        }
    }
    text
}

#[test]
#[ignore = "second tier: 13 quick repose runs, about 3 minutes; cargo test --release -- --ignored"]
fn table9_set_at_quick_scale_stands_as_a_column() {
    insta::assert_snapshot!(run_and_check(&["table9"]));
}

#[test]
#[ignore = "second tier: 13 quick repose runs, about 3 minutes; cargo test --release -- --ignored"]
fn plackett_burman_runs_1_to_6_at_quick_scale() {
    insta::assert_snapshot!(run_and_check(&[
        "pb01", "pb02", "pb03", "pb04", "pb05", "pb06"
    ]));
}

#[test]
#[ignore = "second tier: 13 quick repose runs, about 3 minutes; cargo test --release -- --ignored"]
fn plackett_burman_runs_7_to_12_at_quick_scale() {
    insta::assert_snapshot!(run_and_check(&[
        "pb07", "pb08", "pb09", "pb10", "pb11", "pb12"
    ]));
}
