//! Small snapshot of the tools experiment (docs/tools-in-soil.md), the fast tier's stand-in for
//! `tests/tools_quick.rs` (second tier): the quick preset's bed at packing seed 1, settled, saved
//! and reloaded, and one 40° smooth wedge pushed through it. The engine is deterministic, so
//! the bed and the force come back bit for bit: the snapshot pins the f64 bit patterns beside
//! the rounded values a reader sees. The same bed and run are seed 1 of the quick set's 40°
//! wedge, whose three-seed mean `tests/tools_quick.rs` pins; the bed is also compared with the
//! committed reference bed (`validation/reference/tools_quick/bed_quick_seed1.txt`).

use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::experiments::soil_bin::SettledBed;
use sandfish::study::experiments::soil_bin_pour::settle_bed;
use sandfish::study::experiments::wedge::{WedgeOutputs, run_wedge, smooth_wedge};

#[test]
fn quick_bed_seed1_and_40_degree_wedge_snapshot() {
    let preset = ToolPreset::quick();
    let seed = 1;
    let bed = settle_bed(&preset.bin_for_seed(seed), &mut |_, _| {}).unwrap();
    let text = bed.to_text();
    assert!(
        text == include_str!("../validation/reference/tools_quick/bed_quick_seed1.txt"),
        "the bed equals the committed reference bed bit for bit"
    );
    let reloaded = SettledBed::from_text("bed_quick_seed1.txt", &text).unwrap();
    assert_eq!(reloaded, bed, "the saved bed reloads bit for bit");
    let model = preset.bin.soil_model().unwrap();
    let tool = smooth_wedge(40.0, preset.tool_scale).unwrap();
    let run = run_wedge(
        &preset,
        &reloaded,
        &model,
        &tool,
        seed,
        WedgeOutputs::default(),
        &mut |_, _| {},
    )
    .unwrap();
    assert!(run.resistance.mean > 0.0 && run.resistance.mean.is_finite());
    assert_eq!(run.grains, bed.positions.len() - run.removed_grains);
    let snapshot = format!(
        "bed: {} grains, surface z = {:.3} mm (bits {:016x}), settled in {:.4} s\n\
         wedge 40 deg: R = {:.3} N (bits {:016x}), vertical force {:.3} N (bits {:016x})\n\
         steps {}, grains removed {}\n",
        bed.positions.len(),
        bed.surface_z_m * 1e3,
        bed.surface_z_m.to_bits(),
        bed.settle_time_s,
        run.resistance.mean,
        run.resistance.mean.to_bits(),
        run.vertical_force_n,
        run.vertical_force_n.to_bits(),
        run.steps,
        run.removed_grains,
    );
    insta::assert_snapshot!("quick_bed_seed1_wedge40", snapshot);
}
