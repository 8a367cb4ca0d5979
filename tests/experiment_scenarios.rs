//! Experiment scenario files (src/study/presets/, docs/scenario-format.md,
//! "Experiment files"): the built-in repose and tools presets are the parse of the embedded
//! files, the embedded text is the file on disk, the conversion from Rust constructors kept
//! every value, bad values are errors naming the TOML path and the value, and mutated files
//! never panic.

#[path = "support/mutation.rs"]
mod mutation;

use proptest::prelude::*;
use sandfish::engine::contact::JkrFrictionLoad;
use sandfish::engine::contact::rolling::RollingResistance;
use sandfish::engine::contact::twisting::TwistingResistance;
use sandfish::study::experiments::experiment_files::{
    EMBEDDED_EXPERIMENT_FILES, ExperimentKind, REPOSE_QUICK_TOML, ReposeExperiment,
    TOOLS_QUICK_TOML, experiment_kind,
};
use sandfish::study::experiments::presets::ToolPreset;
use sandfish::study::experiments::repose::{
    ReposeFactors, ReposeJkr, ReposePreset, RestMeasure, TimeStepRule,
};
use sandfish::study::experiments::soil_bin::SoilBinSpec;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// What a file's name says it holds.
fn kind_of(path: &str) -> ExperimentKind {
    if path.contains("/repose_") {
        ExperimentKind::Repose
    } else {
        assert!(path.contains("/tools_"), "{path}");
        ExperimentKind::Tools
    }
}

#[test]
fn every_embedded_file_is_the_file_on_disk_and_parses_to_the_same_preset() {
    for (path, embedded) in EMBEDDED_EXPERIMENT_FILES {
        let on_disk = std::fs::read_to_string(root().join(path)).unwrap();
        assert_eq!(embedded, on_disk, "{path}: embedded text differs from disk");
        let kind = kind_of(path);
        assert_eq!(
            experiment_kind(embedded, path).unwrap(),
            Some(kind),
            "{path}"
        );
        match kind {
            ExperimentKind::Repose => {
                let a = ReposeExperiment::from_toml_str(embedded, path).unwrap();
                let b = ReposeExperiment::from_file(&root().join(path)).unwrap();
                assert_eq!(a, b, "{path}");
                let scale = path.rsplit('_').next().unwrap().trim_end_matches(".toml");
                assert_eq!(a.preset, ReposePreset::by_name(scale).unwrap(), "{path}");
                assert_eq!(a.preset.name, scale);
            }
            ExperimentKind::Tools => {
                let a = ToolPreset::from_toml_str(embedded, path).unwrap();
                let b = ToolPreset::from_file(&root().join(path)).unwrap();
                assert_eq!(a, b, "{path}");
                let scale = path.rsplit('_').next().unwrap().trim_end_matches(".toml");
                assert_eq!(a, ToolPreset::by_name(scale).unwrap(), "{path}");
                assert_eq!(a.name, scale);
            }
        }
    }
}

#[test]
fn every_file_in_the_experiments_folder_is_embedded() {
    let dir = root().join("src/study/presets");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            format!(
                "src/study/presets/{}",
                p.file_name().unwrap().to_string_lossy()
            )
        })
        .collect();
    on_disk.sort();
    let mut embedded: Vec<String> = EMBEDDED_EXPERIMENT_FILES
        .iter()
        .map(|(p, _)| p.to_string())
        .collect();
    embedded.sort();
    assert_eq!(on_disk, embedded);
}

// The numbers below are copied from the Rust constructors the files replaced (commit f9fcfff,
// src/experiments/repose.rs and presets.rs): the conversion changed no value. Changes made
// since, on purpose, are marked where they are (quick repose k 3 → 2.5; the quick tools retune
// and the swing fields).

/// ReposePreset::apparatus(name, k, time_step) of f9fcfff, with `sectors`.
fn repose_expected(name: &str, k: f64, time_step: TimeStepRule, sectors: usize) -> ReposePreset {
    ReposePreset {
        name: name.to_string(),
        coarse_grain_k: k,
        cylinder_radius_m: 0.025,
        fill_height_m: 0.05,
        cylinder_headroom_m: 0.005,
        fill_packing_fraction: 0.38,
        lift_speed_m_s: 0.05,
        cylinder_faces: 24,
        time_step,
        max_impact_velocity_m_s: 1.0,
        settle_rms_speed_m_s: 0.01,
        settle_max_s: 0.6,
        rest_rms_speed_m_s: 0.005,
        rest_measure: RestMeasure::KineticEnergy,
        rest_angle_tolerance_deg: 0.1,
        rest_window_s: 0.05,
        rest_max_s: 0.5,
        check_interval_s: 0.005,
        sectors,
        rolling_resistance: RollingResistance::Constraint,
        twisting_resistance: TwistingResistance::None,
        jkr_model: ReposeJkr::JkrEdem,
        jkr_friction_load: JkrFrictionLoad::Thornton,
    }
}

#[test]
fn repose_presets_keep_the_values_of_the_rust_constructors() {
    // Struct equality compares every field exactly (f64 ==): the TOML literals must parse to
    // the same bits as the Rust literals did.
    assert_eq!(
        ReposePreset::quick(),
        repose_expected("quick", 2.5, TimeStepRule::StabilityFraction(0.4), 4)
    );
    assert_eq!(
        ReposePreset::reference(),
        repose_expected("reference", 1.1, TimeStepRule::StabilityFraction(0.5), 8)
    );
    assert_eq!(
        ReposePreset::paper(),
        repose_expected("paper", 1.0, TimeStepRule::RayleighFraction(0.1), 8)
    );
    // Every file's [factors] is Table 9 as printed and its seed is `sandfish repose`'s old
    // default (1).
    for (path, text) in EMBEDDED_EXPERIMENT_FILES {
        if kind_of(path) == ExperimentKind::Repose {
            let e = ReposeExperiment::from_toml_str(text, path).unwrap();
            assert_eq!(e.factors, ReposeFactors::table9(), "{path}");
            assert_eq!(
                e.factors.paper_columns(),
                [0.4, 2100.0, 20.0, 0.187, 0.54, 0.462, 0.355, 0.7, 0.5, 4.0]
            );
            assert_eq!(e.seed, 1, "{path}");
        }
    }
}

/// presets.rs `bin(...)` of f9fcfff; `seed` 1 there, the first packing seed now (also 1).
fn bin(length_m: f64, width_m: f64, bed_height_m: f64, k: f64, g_pa: f64) -> SoilBinSpec {
    SoilBinSpec {
        length_m,
        width_m,
        bed_height_m,
        coarse_grain_k: k,
        soil_shear_modulus_pa: g_pa,
        surface_energy_j_m2: 4.0,
        time_step_fraction: 0.25,
        seed: 1,
        settled_ke_per_mass_j_kg: 2e-5,
        min_settle_s: 0.06,
        max_settle_s: 0.25,
    }
}

fn sweep() -> Vec<f64> {
    (2..=9).map(|i| f64::from(i) * 10.0).collect()
}

#[test]
fn tool_presets_keep_the_values_of_the_rust_constructors() {
    // quick: the constructor's values as retuned by commit 654aaaf (bin 140 × 70 mm at G = 20
    // MPa, 0.035 s runs, six seeds; docs/tools-in-soil.md §3).
    assert_eq!(
        ToolPreset::quick(),
        ToolPreset {
            name: "quick".into(),
            tool_scale: 0.2,
            bin: bin(0.14, 0.07, 0.04, 3.0, 20e6),
            tool_depth_m: 0.018,
            start_clearance_m: 0.006,
            max_overlap_fraction: 0.3,
            speed_m_s: 0.5,
            duration_s: 0.035,
            window_s: (0.01, 0.035),
            blocks: 8,
            seeds: vec![1, 2, 3, 4, 5, 6],
            sweep_angles_deg: sweep(),
            larger_bin_factor: 1.4,
            body_scale: 0.4,
            // Swing bin 150 mm wide: in a 90 mm bin force chains to the side walls stop two
            // seeds of three (docs/tools-in-soil.md §7.4); 350 mm long for 0.85 s (eight
            // periods), from the power calculation of §7.5.
            swing_bin: bin(0.35, 0.15, 0.03, 3.0, 20e6),
            body_depth_m: 0.008,
            wave_speed_m_s: 0.48,
            swing_duration_s: 0.85,
            swing_analysis_start_s: 0.05,
            swing_slip: 0.5,
            swing_ramp_s: 0.05,
            swing_amplitude_wavelength_ratio: 0.25,
        }
    );
    assert_eq!(
        ToolPreset::reference(),
        ToolPreset {
            name: "reference".into(),
            tool_scale: 0.3,
            // Bin 230 × 105 mm, 0.15 s runs, 50 % overlap guard: runs in a 100 mm bin stop on
            // the guard (docs/tools-in-soil.md §3).
            bin: bin(0.23, 0.105, 0.055, 3.0, 20e6),
            tool_depth_m: 0.026,
            start_clearance_m: 0.008,
            max_overlap_fraction: 0.5,
            speed_m_s: 0.3,
            duration_s: 0.15,
            window_s: (0.075, 0.15),
            blocks: 10,
            seeds: vec![1, 2, 3],
            sweep_angles_deg: sweep(),
            larger_bin_factor: 1.4,
            body_scale: 0.6,
            // Swing: the quick rules scaled by the body (0.6/0.4) (§7.5); a 230 × 70 mm bin
            // stops on the overlap guard at 0.078 s.
            swing_bin: bin(0.48, 0.17, 0.045, 3.0, 20e6),
            body_depth_m: 0.012,
            wave_speed_m_s: 0.36,
            swing_duration_s: 1.7,
            swing_analysis_start_s: 0.1,
            swing_slip: 0.5,
            swing_ramp_s: 0.1,
            swing_amplitude_wavelength_ratio: 0.25,
        }
    );
    assert_eq!(
        ToolPreset::paper(),
        ToolPreset {
            name: "paper".into(),
            tool_scale: 1.0,
            bin: bin(0.4, 0.2, 0.15, 1.0, 20e6),
            tool_depth_m: 0.075,
            start_clearance_m: 0.03,
            max_overlap_fraction: 0.2,
            speed_m_s: 0.2,
            duration_s: 0.4,
            window_s: (0.1, 0.3),
            blocks: 10,
            seeds: vec![1, 2, 3],
            sweep_angles_deg: sweep(),
            larger_bin_factor: 1.25,
            body_scale: 1.0,
            swing_bin: bin(0.43, 0.12, 0.05, 1.0, 20e6),
            body_depth_m: 0.025,
            wave_speed_m_s: 0.6,
            swing_duration_s: 0.6,
            swing_analysis_start_s: 0.2,
            swing_slip: 0.5,
            swing_ramp_s: 0.1,
            swing_amplitude_wavelength_ratio: 0.25,
        }
    );
}

/// `text` with the value of `key` in table `section` ("" = top level) replaced by `value`.
fn set(text: &str, section: &str, key: &str, value: &str) -> String {
    let mut current = String::new();
    let mut done = false;
    let out: Vec<String> = text
        .lines()
        .map(|line| {
            let t = line.trim();
            if t.starts_with('[') {
                current = t.trim_matches(|c| c == '[' || c == ']').to_string();
            } else if !done && current == section && t.starts_with(&format!("{key} =")) {
                done = true;
                return format!("{key} = {value}");
            }
            line.to_string()
        })
        .collect();
    assert!(done, "no {section}.{key}");
    out.join("\n")
}

/// The error of `text` contains every needle (field path, value, range).
fn assert_error(result: Result<(), String>, needles: &[&str]) {
    let msg = result.expect_err("expected an error");
    for n in needles {
        assert!(msg.contains(n), "`{n}` missing from: {msg}");
    }
}

fn repose_err(text: &str) -> Result<(), String> {
    ReposeExperiment::from_toml_str(text, "test.toml")
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn tools_err(text: &str) -> Result<(), String> {
    ToolPreset::from_toml_str(text, "test.toml")
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn bad_repose_values_name_the_field_the_value_and_the_range() {
    let q = REPOSE_QUICK_TOML;
    let cases: &[(&str, &str, &str, &[&str])] = &[
        (
            "grains",
            "coarse_grain_k",
            "-3.0",
            &["grains.coarse_grain_k", "-3", ">= 1"],
        ),
        (
            "grains",
            "coarse_grain_k",
            "0.5",
            &["grains.coarse_grain_k", "0.5"],
        ),
        (
            "grains",
            "fill_packing_fraction",
            "0.6",
            &["grains.fill_packing_fraction", "0.6", "(0, 0.4]"],
        ),
        (
            "apparatus",
            "lift_speed_m_s",
            "0.0",
            &["apparatus.lift_speed_m_s", "0", "> 0"],
        ),
        (
            "apparatus",
            "lift_speed_m_s",
            "-0.05",
            &["apparatus.lift_speed_m_s", "-0.05"],
        ),
        (
            "apparatus",
            "lift_speed_m_s",
            "nan",
            &["apparatus.lift_speed_m_s", "NaN"],
        ),
        (
            "apparatus",
            "cylinder_faces",
            "6",
            &["apparatus.cylinder_faces", "6", "8 to"],
        ),
        (
            "apparatus",
            "cylinder_radius_m",
            "0.0",
            &["apparatus.cylinder_radius_m", "0"],
        ),
        (
            "apparatus",
            "cylinder_headroom_m",
            "-0.001",
            &["apparatus.cylinder_headroom_m", "-0.001"],
        ),
        (
            "factors",
            "shear_modulus_pa",
            "-20.0e6",
            &["factors.shear_modulus_pa", "-20000000"],
        ),
        (
            "factors",
            "poisson_ratio",
            "0.7",
            &["factors.poisson_ratio", "0.7", "(-1, 0.5]"],
        ),
        (
            "factors",
            "restitution_pp",
            "1.5",
            &["factors.restitution_pp", "1.5", "(0, 1]"],
        ),
        (
            "factors",
            "restitution_pw",
            "0.0",
            &["factors.restitution_pw", "0"],
        ),
        (
            "factors",
            "static_friction_pw",
            "-0.1",
            &["factors.static_friction_pw", "-0.1"],
        ),
        (
            "factors",
            "surface_energy_j_m2",
            "-4.0",
            &["factors.surface_energy_j_m2", "-4"],
        ),
        (
            "time_step",
            "stability_fraction",
            "1.5",
            &["time_step.stability_fraction", "1.5"],
        ),
        (
            "time_step",
            "max_impact_velocity_m_s",
            "0.0",
            &["time_step.max_impact_velocity_m_s"],
        ),
        (
            "criteria",
            "settle_max_s",
            "0.01",
            &["criteria.settle_max_s", "0.01", "> 0.05"],
        ),
        (
            "criteria",
            "rest_rms_speed_m_s",
            "-1.0",
            &["criteria.rest_rms_speed_m_s", "-1"],
        ),
        (
            "criteria",
            "check_interval_s",
            "2.0",
            &["criteria.check_interval_s", "2", "(0, 0.5]"],
        ),
        (
            "measurement",
            "sectors",
            "3",
            &["measurement.sectors", "3", "even"],
        ),
        (
            "",
            "experiment",
            "\"tools\"",
            &["experiment", "\"tools\"", "\"repose\""],
        ),
        ("", "name", "\"a b\"", &["name", "\"a b\""]),
    ];
    for (section, key, value, needles) in cases {
        assert_error(repose_err(&set(q, section, key, value)), needles);
    }
    // Both time-step rules at once, or neither.
    let both = q.replace(
        "stability_fraction = 0.4",
        "stability_fraction = 0.4\nrayleigh_fraction = 0.1",
    );
    assert_error(repose_err(&both), &["time_step", "exactly one"]);
    let neither = q.replace("stability_fraction = 0.4", "");
    assert_error(repose_err(&neither), &["time_step", "exactly one"]);
    // Unknown and missing keys are serde errors naming the key and the file.
    let unknown = q.replace(
        "lift_speed_m_s = 0.05",
        "lift_speed_m_s = 0.05\nlift_sped = 1.0",
    );
    assert_error(repose_err(&unknown), &["test.toml", "lift_sped"]);
    let missing = q.replace("lift_speed_m_s = 0.05", "");
    assert_error(repose_err(&missing), &["test.toml", "lift_speed_m_s"]);
    // A tools file is not a repose file.
    assert_error(repose_err(TOOLS_QUICK_TOML), &["test.toml"]);
}

#[test]
fn bad_tools_values_name_the_field_the_value_and_the_range() {
    let q = TOOLS_QUICK_TOML;
    let cases: &[(&str, &str, &str, &[&str])] = &[
        ("", "seeds", "[1, 2]", &["seeds", "[1, 2]", "at least 3"]),
        (
            "",
            "seeds",
            "[1, 2, 1]",
            &["seeds", "[1, 2, 1]", "distinct"],
        ),
        (
            "",
            "max_overlap_fraction",
            "1.5",
            &["max_overlap_fraction", "1.5", "(0, 1)"],
        ),
        (
            "soil_bin",
            "coarse_grain_k",
            "-3.0",
            &["soil_bin.coarse_grain_k", "-3"],
        ),
        (
            "soil_bin",
            "length_m",
            "0.0",
            &["soil_bin.length_m", "0", "> 0"],
        ),
        (
            "soil_bin",
            "soil_shear_modulus_pa",
            "-6e6",
            &["soil_bin.soil_shear_modulus_pa", "-6000000"],
        ),
        (
            "soil_bin",
            "surface_energy_j_m2",
            "-4.0",
            &["soil_bin.surface_energy_j_m2", "-4"],
        ),
        (
            "soil_bin",
            "time_step_fraction",
            "2.0",
            &["soil_bin.time_step_fraction", "2", "(0, 1]"],
        ),
        (
            "soil_bin",
            "max_settle_s",
            "0.01",
            &["soil_bin.max_settle_s", "0.01", "min_settle_s"],
        ),
        (
            "swing.soil_bin",
            "coarse_grain_k",
            "0.0",
            &["swing.soil_bin.coarse_grain_k", "0"],
        ),
        (
            "swing.soil_bin",
            "width_m",
            "-0.05",
            &["swing.soil_bin.width_m", "-0.05"],
        ),
        (
            "wedges",
            "window_s",
            "[0.015, 0.2]",
            &["wedges.window_s", "[0.015, 0.2]", "duration_s = 0.035"],
        ),
        (
            "wedges",
            "window_s",
            "[0.04, 0.02]",
            &["wedges.window_s", "start < end"],
        ),
        (
            "wedges",
            "window_s",
            "[-0.01, 0.02]",
            &["wedges.window_s", "-0.01"],
        ),
        (
            "wedges",
            "speed_m_s",
            "0.0",
            &["wedges.speed_m_s", "0", "> 0"],
        ),
        (
            "wedges",
            "tool_depth_m",
            "0.5",
            &["wedges.tool_depth_m", "0.5", "soil_bin.bed_height_m"],
        ),
        ("wedges", "blocks", "2", &["wedges.blocks", "2", "3 to"]),
        (
            "wedges",
            "sweep_angles_deg",
            "[20.0, 30.0, 50.0]",
            &["wedges.sweep_angles_deg", "including 40"],
        ),
        (
            "wedges",
            "sweep_angles_deg",
            "[10.0, 40.0]",
            &["wedges.sweep_angles_deg[0]", "10", "[20, 90]"],
        ),
        (
            "wedges",
            "larger_bin_factor",
            "0.5",
            &["wedges.larger_bin_factor", "0.5", ">= 1"],
        ),
        (
            "swing",
            "body_depth_m",
            "0.1",
            &["swing.body_depth_m", "0.1", "swing.soil_bin.bed_height_m"],
        ),
        (
            "swing",
            "analysis_start_s",
            "1.0",
            &["swing.analysis_start_s", "1", "swing.duration_s"],
        ),
        (
            "swing",
            "wave_speed_m_s",
            "-0.48",
            &["swing.wave_speed_m_s", "-0.48"],
        ),
        ("swing", "slip", "1.5", &["swing.slip", "1.5", "[0, 1]"]),
        (
            "swing",
            "ramp_s",
            "0.2",
            &["swing.ramp_s", "0.2", "swing.analysis_start_s"],
        ),
        (
            "swing",
            "amplitude_wavelength_ratio",
            "0.7",
            &["swing.amplitude_wavelength_ratio", "0.7", "(0, 0.5]"],
        ),
        (
            "",
            "experiment",
            "\"repose\"",
            &["experiment", "\"repose\"", "\"tools\""],
        ),
    ];
    for (section, key, value, needles) in cases {
        assert_error(tools_err(&set(q, section, key, value)), needles);
    }
    let unknown = set(q, "wedges", "blocks", "8\nblock_count = 8");
    assert_error(tools_err(&unknown), &["test.toml", "block_count"]);
    assert_error(tools_err(REPOSE_QUICK_TOML), &["test.toml"]);
}

#[test]
fn experiment_kind_tells_experiment_files_from_world_scenarios() {
    let world =
        std::fs::read_to_string(root().join("validation/scenarios/sphere_on_plane.toml")).unwrap();
    assert_eq!(experiment_kind(&world, "w").unwrap(), None);
    let bad = set(REPOSE_QUICK_TOML, "", "experiment", "\"wedge\"");
    assert_error(
        experiment_kind(&bad, "b")
            .map(|_| ())
            .map_err(|e| e.to_string()),
        &["experiment", "\"wedge\"", "\"repose\" or \"tools\""],
    );
    let not_toml = "experiment = ";
    assert_error(
        experiment_kind(not_toml, "x.toml")
            .map(|_| ())
            .map_err(|e| e.to_string()),
        &["x.toml"],
    );
}

fn sandfish(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn cli_checks_experiment_files_and_run_names_the_command() {
    let repose = root().join("src/study/presets/repose_quick.toml");
    let tools = root().join("src/study/presets/tools_quick.toml");
    let out = sandfish(&["check", repose.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("valid repose experiment file"), "{stdout}");
    assert!(stdout.contains("sandfish repose --scenario"), "{stdout}");

    let out = sandfish(&["check", tools.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("sandfish tools --scenario"));

    // `run` refuses an experiment file and names the command that runs it.
    let out = sandfish(&["run", tools.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("sandfish tools --scenario"), "{stderr}");

    // A bad file: `check` and `repose --scenario` fail before any simulation, naming the field.
    let dir = std::env::temp_dir().join(format!("sandfish_expfiles_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad_repose.toml");
    std::fs::write(
        &bad,
        set(REPOSE_QUICK_TOML, "apparatus", "cylinder_faces", "6"),
    )
    .unwrap();
    for args in [
        vec!["check", bad.to_str().unwrap()],
        vec!["repose", "--scenario", bad.to_str().unwrap()],
        vec![
            "calibrate",
            "--scenario",
            bad.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
    ] {
        let out = sandfish(&args);
        assert!(!out.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("apparatus.cylinder_faces"),
            "{args:?}: {stderr}"
        );
    }
    let bad_tools = dir.join("bad_tools.toml");
    std::fs::write(&bad_tools, set(TOOLS_QUICK_TOML, "", "seeds", "[1, 2]")).unwrap();
    let out = sandfish(&["tools", "--scenario", bad_tools.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least 3"));
    // --scenario replaces --scale: both at once is a usage error.
    let out = sandfish(&[
        "repose",
        "--scenario",
        repose.to_str().unwrap(),
        "--scale",
        "paper",
    ]);
    assert!(!out.status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Replacement values a mutation writes over a value.
const NASTY: &[&str] = &[
    "-1",
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "\"text\"",
    "[]",
    "99999999999999999999",
    "0.5",
    "1",
    "true",
    "[1]",
    "{}",
    "8",
];

/// Mutates one line of `text`: delete it, overwrite its value, add an unknown key or duplicate it.
fn mutate(text: &str, line: usize, op: usize, pick: usize) -> String {
    mutation::mutate_line(text, NASTY, line, op, pick)
}

/// Every parser on `text`: an `Err` with a message or a valid preset, never a panic.
fn never_panics(text: &str) {
    match experiment_kind(text, "m.toml") {
        Ok(_) => {}
        Err(e) => assert!(!e.to_string().trim().is_empty()),
    }
    match ReposeExperiment::from_toml_str(text, "m.toml") {
        Ok(e) => {
            let _ = e.summary();
            let _ = e.run();
        }
        Err(e) => assert!(!e.to_string().trim().is_empty()),
    }
    match ToolPreset::from_toml_str(text, "m.toml") {
        Ok(p) => {
            let _ = p.summary();
            let _ = p.bin_for_seed(7);
        }
        Err(e) => assert!(!e.to_string().trim().is_empty()),
    }
}

proptest! {
    // Parsing is microseconds; 256 cases per file cover deletions, bad values, unknown keys and
    // duplicates of most lines.
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn mutated_experiment_files_never_panic(
        file in 0usize..6, line in 0usize..200, op in 0usize..4, pick in 0usize..64,
    ) {
        never_panics(&mutate(EMBEDDED_EXPERIMENT_FILES[file].1, line, op, pick));
    }

    #[test]
    fn doubly_mutated_experiment_files_never_panic(
        file in 0usize..6, a in 0usize..200, b in 0usize..200, pa in 0usize..64, pb in 0usize..64,
    ) {
        let once = mutate(EMBEDDED_EXPERIMENT_FILES[file].1, a, 1, pa);
        never_panics(&mutate(&once, b, 1, pb));
    }
}

#[test]
fn every_value_of_every_experiment_file_mutated_never_panics() {
    // Exhaustive over lines and nasty values (deterministic complement to the proptests).
    for (_, text) in EMBEDDED_EXPERIMENT_FILES {
        for line in 0..text.lines().count() {
            for pick in 0..NASTY.len() {
                never_panics(&mutate(text, line, 1, pick));
            }
            never_panics(&mutate(text, line, 0, 0));
        }
    }
}

#[test]
fn repose_files_choose_the_jkr_law() {
    let with = |value: &str| {
        set(
            REPOSE_QUICK_TOML,
            "grains",
            "rolling_resistance",
            &format!("\"constraint\"\njkr_model = {value}"),
        )
    };
    let hysteretic = ReposeExperiment::from_toml_str(&with("\"jkr_hysteretic\""), "t").unwrap();
    assert_eq!(hysteretic.preset.jkr_model, ReposeJkr::JkrHysteretic);
    // Absent: EDEM's law, the paper's.
    let quick = ReposeExperiment::from_toml_str(REPOSE_QUICK_TOML, "t").unwrap();
    assert_eq!(quick.preset.jkr_model, ReposeJkr::JkrEdem);
    assert_error(repose_err(&with("\"dmt\"")), &["jkr_model", "dmt"]);
}

#[test]
fn repose_files_choose_the_jkr_friction_load() {
    let with = |value: &str| {
        set(
            REPOSE_QUICK_TOML,
            "grains",
            "rolling_resistance",
            &format!("\"constraint\"\njkr_friction_load = {value}"),
        )
    };
    let net = ReposeExperiment::from_toml_str(&with("\"net\""), "t").unwrap();
    assert_eq!(net.preset.jkr_friction_load, JkrFrictionLoad::Net);
    assert!(net.summary().contains("JKR friction load Net"));
    // Absent: F_JKR + 2F_c, the load of every recorded run without the key.
    let quick = ReposeExperiment::from_toml_str(REPOSE_QUICK_TOML, "t").unwrap();
    assert_eq!(quick.preset.jkr_friction_load, JkrFrictionLoad::Thornton);
    let repulsive = ReposeExperiment::from_toml_str(&with("\"repulsive\""), "t").unwrap();
    assert_eq!(
        repulsive.preset.jkr_friction_load,
        JkrFrictionLoad::Repulsive
    );
    assert_error(
        repose_err(&with("\"hertzian\"")),
        &["jkr_friction_load", "hertzian"],
    );
}

#[test]
fn repose_files_choose_the_twisting_resistance() {
    let with = |value: &str| {
        set(
            REPOSE_QUICK_TOML,
            "grains",
            "rolling_resistance",
            &format!("\"constraint\"\ntwisting_resistance = {value}"),
        )
    };
    let marshall = ReposeExperiment::from_toml_str(&with("\"marshall\""), "t").unwrap();
    assert_eq!(
        marshall.preset.twisting_resistance,
        TwistingResistance::Marshall
    );
    // Absent: none, as EDEM's Hertz–Mindlin.
    let quick = ReposeExperiment::from_toml_str(REPOSE_QUICK_TOML, "t").unwrap();
    assert_eq!(quick.preset.twisting_resistance, TwistingResistance::None);
    assert_error(
        repose_err(&with("\"mindlin\"")),
        &["twisting_resistance", "mindlin"],
    );
}

#[test]
fn repose_files_choose_the_rest_measure() {
    let with = |value: &str| {
        set(
            REPOSE_QUICK_TOML,
            "criteria",
            "rest_rms_speed_m_s",
            &format!("0.005\nrest_measure = {value}"),
        )
    };
    let translational = ReposeExperiment::from_toml_str(&with("\"translational\""), "t").unwrap();
    assert_eq!(
        translational.preset.rest_measure,
        RestMeasure::Translational
    );
    assert!(
        translational
            .summary()
            .contains("rest (translational) < 0.005 m/s")
    );
    let fastest = ReposeExperiment::from_toml_str(&with("\"fastest_grain\""), "t").unwrap();
    assert_eq!(fastest.preset.rest_measure, RestMeasure::FastestGrain);
    let steady = ReposeExperiment::from_toml_str(&with("\"steady_angle\""), "t").unwrap();
    assert_eq!(steady.preset.rest_measure, RestMeasure::SteadyAngle);
    // Absent tolerance and window: 0.1° over 0.05 s.
    assert_eq!(
        (
            steady.preset.rest_angle_tolerance_deg,
            steady.preset.rest_window_s
        ),
        (0.1, 0.05)
    );
    assert!(steady.summary().contains(
        "rest: each sector's angle steady within 0.1° and the top within 0.1 smallest radius \
         over 0.05 s, and rms translational speed < 0.005 m/s"
    ));
    let steady_with = |key_value: &str| {
        set(
            REPOSE_QUICK_TOML,
            "criteria",
            "rest_rms_speed_m_s",
            &format!("0.005\nrest_measure = \"steady_angle\"\n{key_value}"),
        )
    };
    // A window shorter than one check interval (0.005 s), or one that cannot fit after the
    // lift: the first check is 0.005 s into the 0.5 s rest phase, so at most 0.495 s.
    assert_error(
        repose_err(&steady_with("rest_window_s = 0.001")),
        &["rest_window_s", "0.001"],
    );
    assert_error(
        repose_err(&steady_with("rest_window_s = 0.5")),
        &["rest_window_s", "0.5", "0.495"],
    );
    let longest = ReposeExperiment::from_toml_str(&steady_with("rest_window_s = 0.495"), "t");
    assert_eq!(longest.unwrap().preset.rest_window_s, 0.495);
    // The window's keys bind only the steady angle: a speed measure with checks every 0.1 s
    // (longer than the default 0.05 s window) is valid.
    let sparse = set(REPOSE_QUICK_TOML, "criteria", "check_interval_s", "0.1");
    assert_eq!(
        ReposeExperiment::from_toml_str(&sparse, "t")
            .unwrap()
            .preset
            .check_interval_s,
        0.1
    );
    assert_error(
        repose_err(&steady_with("rest_angle_tolerance_deg = -0.1")),
        &["rest_angle_tolerance_deg", "-0.1"],
    );
    // Absent: translational and rotational energy, the measure of every recorded run without
    // the key.
    let quick = ReposeExperiment::from_toml_str(REPOSE_QUICK_TOML, "t").unwrap();
    assert_eq!(quick.preset.rest_measure, RestMeasure::KineticEnergy);
    assert_error(
        repose_err(&with("\"potential\"")),
        &["rest_measure", "potential"],
    );
}

#[test]
fn repose_files_choose_the_rolling_resistance_form() {
    let with = |value: &str| set(REPOSE_QUICK_TOML, "grains", "rolling_resistance", value);
    for (value, model) in [
        ("\"constraint\"", RollingResistance::Constraint),
        ("\"explicit_torque\"", RollingResistance::ExplicitTorque),
        ("\"relative_spin\"", RollingResistance::RelativeSpin),
        ("\"rvd\"", RollingResistance::Rvd),
        (
            "\"relative_spin_spring\"",
            RollingResistance::RelativeSpinSpring,
        ),
        ("\"rvd_spring\"", RollingResistance::RvdSpring),
        ("\"liggghts_epsd2\"", RollingResistance::LiggghtsEpsd2),
    ] {
        let file = ReposeExperiment::from_toml_str(&with(value), "t").unwrap();
        assert_eq!(file.preset.rolling_resistance, model, "{value}");
    }
    // The committed LIGGGHTS comparison runs its table with LIGGGHTS's form.
    let path = root()
        .join("validation/investigations/repose_quick_relative_spin_no_cohesion/repose_quick_relative_spin.toml");
    let file = ReposeExperiment::from_file(&path).unwrap();
    assert_eq!(
        file.preset.rolling_resistance,
        RollingResistance::RelativeSpin
    );
    assert_error(
        repose_err(&with("\"spin\"")),
        &["rolling_resistance", "spin"],
    );
}
