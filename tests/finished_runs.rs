//! A tools study started again in the same folder recomputes nothing it finished: settled beds
//! and tool runs are kept in `runs/` by the hash of their inputs and read back bit for bit; a
//! changed input is a new record; a damaged record is recomputed; a run the overlap guard
//! stopped is kept as stopped (`src/study/experiments/finished_runs.rs`).

use std::path::PathBuf;

use sandfish::SandfishError;
use sandfish::study::experiments::finished_runs::FinishedRuns;
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::experiments::soil_bin::SettledBed;
use sandfish::study::experiments::soil_bin_pour::settle_bed;
use sandfish::study::experiments::wedge::{WedgeOutputs, WedgeRun, run_wedge, smooth_wedge};

/// The quick preset in a 100 × 50 mm bin, 30 mm deep, settled for 20–30 ms; 6 ms wedge runs.
fn small_preset() -> ToolPreset {
    let mut p = ToolPreset::by_name("quick").unwrap();
    p.bin.length_m = 0.10;
    p.bin.width_m = 0.05;
    p.bin.bed_height_m = 0.03;
    p.bin.min_settle_s = 0.02;
    p.bin.max_settle_s = 0.03;
    p.duration_s = 0.006;
    p.window_s = (0.002, 0.006);
    p
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sandfish_finished_runs_{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn wedge(
    p: &ToolPreset,
    bed: &SettledBed,
    store: &FinishedRuns,
) -> Result<WedgeRun, SandfishError> {
    let model = p.bin.soil_model().unwrap();
    let tool = smooth_wedge(40.0, p.tool_scale).unwrap();
    let outputs = WedgeOutputs {
        pressure: true,
        finished: Some(store.clone()),
        ..WedgeOutputs::default()
    };
    run_wedge(p, bed, &model, &tool, 1, outputs, &mut |_, _| {})
}

fn bits(run: &WedgeRun) -> Vec<u64> {
    let series = run.series.iter().flat_map(|&(t, f)| [t, f]);
    let pressure = run.triangle_pressure_pa.iter().flatten().copied();
    series.chain(pressure).map(f64::to_bits).collect()
}

fn records(dir: &std::path::Path, prefix: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .collect();
    v.sort();
    v
}

#[test]
fn beds_and_tool_runs_are_read_back_bit_for_bit_and_keyed_by_their_inputs() {
    let dir = fresh_dir("keyed");
    let store = FinishedRuns::in_folder(&dir);
    let p = small_preset();
    let bed = store
        .bed(&p.bin, || settle_bed(&p.bin, &mut |_, _| {}))
        .unwrap();
    // The second request must not settle again.
    let again = store
        .bed(&p.bin, || panic!("a kept bed is settled again"))
        .unwrap();
    assert!(again == bed, "a kept bed differs from the settled one");

    let first = wedge(&p, &bed, &store).unwrap();
    let tool_records = records(&dir, "tool_");
    assert_eq!(tool_records.len(), 1);
    let second = wedge(&p, &bed, &store).unwrap();
    assert_eq!(bits(&first), bits(&second));
    assert_eq!(records(&dir, "tool_").len(), 1, "a kept run was run again");

    // A damaged record is recomputed, to the same bits.
    std::fs::write(&tool_records[0], b"not a record").unwrap();
    assert_eq!(bits(&wedge(&p, &bed, &store).unwrap()), bits(&first));

    // Another duration is another run.
    let longer = ToolPreset {
        duration_s: 0.007,
        window_s: (0.002, 0.007),
        ..p.clone()
    };
    wedge(&longer, &bed, &store).unwrap();
    assert_eq!(records(&dir, "tool_").len(), 2);
}

#[test]
fn a_run_the_guard_stopped_is_kept_as_stopped() {
    let dir = fresh_dir("stopped");
    let store = FinishedRuns::in_folder(&dir);
    let mut p = small_preset();
    let bed = settle_bed(&p.bin, &mut |_, _| {}).unwrap();
    // The bed's own contacts overlap by about 1 % of a radius; a 5 % guard stops the run once
    // the wedge presses grains together.
    p.max_overlap_fraction = 0.05;
    let message = match wedge(&p, &bed, &store) {
        Err(SandfishError::Simulation { message }) => message,
        other => panic!("expected the overlap guard to stop the run, got {other:?}"),
    };
    let record = records(&dir, "tool_");
    assert_eq!(record.len(), 1);
    let modified = std::fs::metadata(&record[0]).unwrap().modified().unwrap();
    match wedge(&p, &bed, &store) {
        Err(SandfishError::Simulation { message: again }) => assert_eq!(again, message),
        other => panic!("expected the kept stop, got {other:?}"),
    }
    assert_eq!(
        std::fs::metadata(&record[0]).unwrap().modified().unwrap(),
        modified
    );
}

/// The quick repose test at Table 9 without cohesion, filled to half the quick height.
fn small_repose_run() -> sandfish::study::experiments::repose::ReposeRun {
    use sandfish::study::experiments::repose::{ReposeFactors, ReposePreset, ReposeRun};
    let mut preset = ReposePreset::quick();
    preset.fill_height_m *= 0.5;
    ReposeRun {
        factors: ReposeFactors::from_paper_columns([
            0.4, 2100.0, 20.0, 0.187, 0.54, 0.462, 0.355, 0.7, 0.5, 0.0,
        ]),
        preset,
        seed: 1,
    }
}

#[test]
fn an_interrupted_repose_run_continues_from_its_last_phase_bit_for_bit() {
    use sandfish::study::experiments::repose::{run_repose, run_repose_kept};
    let run = small_repose_run();
    let whole = run_repose(&run).unwrap();
    let dir = fresh_dir("repose");
    let store = FinishedRuns::in_folder(&dir);
    run_repose_kept(&run, Some(&store), &mut |_, _| {}).unwrap();
    let phases = records(&dir, "phase_");
    assert_eq!(phases.len(), 3, "{phases:?}");
    // Interrupted after the settle phase: only its record is left.
    for p in phases
        .iter()
        .filter(|p| !p.to_string_lossy().contains("settled"))
    {
        std::fs::remove_file(p).unwrap();
    }
    let resumed = run_repose_kept(&run, Some(&store), &mut |_, _| {}).unwrap();
    let pile_bits = |o: &sandfish::study::experiments::repose::ReposeOutcome| {
        o.pile
            .iter()
            .flat_map(|p| [p.position_m.x, p.position_m.y, p.position_m.z, p.radius_m])
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(pile_bits(&resumed), pile_bits(&whole));
    assert_eq!(resumed.steps, whole.steps);
    assert_eq!(resumed.settled_fill, whole.settled_fill);
}

#[test]
fn clear_removes_every_kept_record() {
    let dir = fresh_dir("clear");
    let store = FinishedRuns::in_folder(&dir);
    store.clear().unwrap();
    let p = small_preset();
    store
        .bed(&p.bin, || settle_bed(&p.bin, &mut |_, _| {}))
        .unwrap();
    assert_eq!(records(&dir, "bed_").len(), 1);
    store.clear().unwrap();
    assert!(!dir.join("runs").exists());
}

/// `repose -o DIR` into a used folder is refused unless `--resume` (read back, same pile) or
/// `--force`; the resumed command simulates nothing.
#[test]
fn repose_resumes_in_its_folder_and_refuses_it_otherwise() {
    let dir = fresh_dir("repose_cli");
    let out = dir.to_str().unwrap();
    let args = [
        "repose",
        "--scale",
        "quick",
        "--fill-mm",
        "25",
        "--seed",
        "1",
        "--set",
        "0.4,2100,20,0.187,0.54,0.462,0.355,0.7,0.5,0",
        "-o",
        out,
    ];
    let sandfish = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_sandfish"))
            .args(args)
            .args(extra)
            .output()
            .unwrap()
    };
    assert!(sandfish(&[]).status.success());
    let pile = std::fs::read(dir.join("pile.csv")).unwrap();
    let refused = sandfish(&[]);
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success());
    assert!(
        message.contains("--resume") && message.contains("--force"),
        "{message}"
    );
    let started = std::time::Instant::now();
    let resumed = sandfish(&["--resume"]);
    assert!(resumed.status.success());
    // Reading three phase records back takes well under a second; the run itself takes ~10 s.
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
    assert_eq!(std::fs::read(dir.join("pile.csv")).unwrap(), pile);
}

/// The swing keeps its analysed flank samples and fits, not its raw per-triangle rows.
#[test]
fn a_swing_is_kept_as_its_result_and_read_back_bit_for_bit() {
    use sandfish::study::experiments::swing::{SwingResult, run_swing};
    let dir = fresh_dir("swing");
    let store = FinishedRuns::in_folder(&dir);
    let mut p = small_preset();
    let bed = settle_bed(&p.bin, &mut |_, _| {}).unwrap();
    p.swing_bin = p.bin.clone();
    p.swing_duration_s = 0.004;
    p.swing_analysis_start_s = 0.0;
    p.swing_ramp_s = 0.002;
    let model = p.bin.soil_model().unwrap();
    let swing = || {
        run_swing(
            &p,
            &bed,
            &model,
            (None, Some(store.clone())),
            &mut |_, _| {},
        )
    };
    let bits = |r: &SwingResult| {
        let samples = r.samples.iter().flat_map(|&(t, l, r)| [t, l, r]);
        samples
            .chain([r.left.mean_pa, r.right.amplitude_pa, r.phase_difference_deg])
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    let first = swing().unwrap();
    let kept = records(&dir, "swing_");
    assert_eq!(kept.len(), 1);
    assert!(
        records(&dir, "tool_").is_empty(),
        "the raw swing record was kept"
    );
    // 78 samples and the fits: kilobytes, where the raw rows are megabytes.
    assert!(std::fs::metadata(&kept[0]).unwrap().len() < 100_000);
    assert_eq!(bits(&swing().unwrap()), bits(&first));
}

/// `reproduce -o DIR` into a used folder is refused at once, before any simulation.
#[test]
fn reproduce_refuses_a_used_folder_without_resume_or_force() {
    let dir = fresh_dir("reproduce_cli");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("report.md"), "an earlier report").unwrap();
    let started = std::time::Instant::now();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(["reproduce", "-o", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{message}");
    assert!(
        message.contains("--resume") && message.contains("--force"),
        "{message}"
    );
    assert!(started.elapsed().as_secs_f64() < 2.0);
    assert_eq!(
        std::fs::read_to_string(dir.join("report.md")).unwrap(),
        "an earlier report"
    );
}
