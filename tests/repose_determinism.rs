//! Determinism of the repose test, as the reference output for other engines needs it: the same
//! run and seed give the same bits, and `calibrate`'s records do not depend on how many runs go
//! at once or on whether a finished run is read back instead of recomputed
//! (`experiments::repose`, `repose_design`; docs/repose.md, "Simulation set-up").
//! The runs are a small version of the quick scale (a 30 mm tube filled 30 mm high at solid
//! fraction 0.32, ≈ 120 spheres, 0.1 s of rest at most), so the file takes seconds.

use sandfish::study::experiments::repose::{ReposePreset, ReposeRun, run_repose};
use sandfish::study::repose_design::run_list::{DesignRun, paper_design};
use sandfish::study::repose_design::run_record::RunRecord;
use sandfish::study::repose_design::runner::{RunnerOptions, run_design};

/// The quick scale in a smaller tube (the random fill of so narrow a tube does not reach the
/// quick scale's 0.38), with a short rest phase.
fn small_preset() -> ReposePreset {
    ReposePreset {
        cylinder_radius_m: 0.015,
        fill_height_m: 0.03,
        fill_packing_fraction: 0.32,
        rest_max_s: 0.1,
        ..ReposePreset::quick()
    }
}

fn design_run(id: &str) -> DesignRun {
    paper_design()
        .unwrap()
        .into_iter()
        .find(|r| r.id == id)
        .unwrap()
}

/// Everything a record says about the simulation, to the bit; not its wall-clock fields.
fn physics_bits(r: &RunRecord) -> (String, u64, [u64; 6], bool, usize, u64, u64, String) {
    (
        r.id.clone(),
        r.seed,
        [
            r.angle_deg.to_bits(),
            r.angle_se_deg.to_bits(),
            r.sector_sd_deg.to_bits(),
            r.left_deg.to_bits(),
            r.right_deg.to_bits(),
            r.pile_height_m.to_bits(),
        ],
        r.at_rest,
        r.particles,
        r.time_step_s.to_bits(),
        r.steps,
        r.note.clone(),
    )
}

#[test]
fn the_same_run_and_seed_give_the_same_pile_to_the_bit() {
    let run = |seed| ReposeRun {
        factors: design_run("pb08").factors,
        preset: small_preset(),
        seed,
    };
    let bits = |seed| {
        let outcome = run_repose(&run(seed)).unwrap();
        let pile: Vec<[u64; 4]> = outcome
            .pile
            .iter()
            .map(|p| {
                [
                    p.position_m.x.to_bits(),
                    p.position_m.y.to_bits(),
                    p.position_m.z.to_bits(),
                    p.radius_m.to_bits(),
                ]
            })
            .collect();
        (pile, outcome.steps, outcome.at_rest)
    };
    let first = bits(1);
    assert!(first.0.len() > 50, "{} spheres", first.0.len());
    assert_eq!(first, bits(1));
    // Another packing seed gives another pile, so the equality above is not vacuous.
    assert_ne!(first.0, bits(2).0);
}

#[test]
fn records_do_not_depend_on_jobs_or_on_being_read_back() {
    let tasks: Vec<(DesignRun, u64)> = vec![
        (design_run("pb08"), 1),
        (design_run("pb06"), 1),
        (design_run("pb08"), 2),
    ];
    let preset = small_preset();
    let dir = std::env::temp_dir().join(format!("sandfish_determinism_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let options = |jobs, out_dir: Option<std::path::PathBuf>| RunnerOptions {
        out_dir,
        jobs,
        progress: None,
    };
    let serial = run_design(&tasks, &preset, &options(1, None)).unwrap();
    let parallel = run_design(&tasks, &preset, &options(2, Some(dir.clone()))).unwrap();
    let read_back = run_design(&tasks, &preset, &options(2, Some(dir.clone()))).unwrap();
    let bits = |records: &[RunRecord]| records.iter().map(physics_bits).collect::<Vec<_>>();
    assert_eq!(bits(&serial), bits(&parallel));
    assert_eq!(bits(&parallel), bits(&read_back));
    // Read back, the wall-clock fields are the recorded ones, not a new run's.
    for (ran, read) in parallel.iter().zip(&read_back) {
        assert_eq!(ran.wall_s.to_bits(), read.wall_s.to_bits());
    }
    // Records come back in task order whatever the order the threads finished in.
    let ids: Vec<_> = parallel.iter().map(|r| (r.id.as_str(), r.seed)).collect();
    assert_eq!(ids, [("pb08", 1), ("pb06", 1), ("pb08", 2)]);
    std::fs::remove_dir_all(&dir).unwrap();
}
