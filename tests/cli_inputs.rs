//! Bad and borderline command-line input through the built binary: every refusal comes before
//! any simulation (well under 2 s), names the flag and the unit the user typed, and leaves no
//! file behind; failed writes name the user's path; one spelling per idea; the repose command
//! says once that a column stood (docs/scenario-format.md, README "Other commands").

#[path = "support/cli.rs"]
mod cli;

use cli::{box_scenario, refused, s, sandfish, scratch, succeeds, temporary_files, write};
use std::path::{Path, PathBuf};

#[test]
fn output_folders_that_are_files_or_devices_are_refused_before_any_work() {
    let dir = scratch("out-is-file");
    let afile = write(&dir, "afile", "keep me");
    let scenario = write(&dir, "s.toml", &box_scenario("s", 20, 0.001, "count = 20"));
    for args in [
        vec!["repose", "--out", "/dev/null"],
        vec!["tools", "--out", s(&afile)],
        vec!["reproduce", "--out", s(&afile)],
        vec!["calibrate", "-o", s(&afile)],
        vec!["run", s(&scenario), "--out", s(&afile)],
        vec!["tools", "--vtk-dir", s(&afile), "--out", s(&dir.join("t"))],
    ] {
        let err = refused(&args);
        assert!(err.contains("--out") || err.contains("--vtk-dir"), "{err}");
        assert!(err.contains("not a folder"), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&afile).unwrap(), "keep me");
    // A folder that cannot be written: read-only for a user; /proc, where no file can be
    // created, when the tests run as root (root writes into read-only folders).
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).unwrap();
    set_mode(&locked, 0o555);
    let unwritable = if std::fs::write(locked.join("probe"), "").is_ok() {
        PathBuf::from("/proc")
    } else {
        locked.clone()
    };
    let err = refused(&["tools", "--out", s(&unwritable)]);
    assert!(
        err.contains("--out") && err.contains("can be written"),
        "{err}"
    );
    set_mode(&locked, 0o755);
    assert!(temporary_files(&dir).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

fn set_mode(p: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode)).unwrap();
}

#[test]
fn enumerated_values_intervals_and_speeds_are_checked_first() {
    let dir = scratch("flags");
    let out = dir.join("never");
    let o = s(&out);
    for (args, words) in [
        (
            vec!["tools", "-o", o, "--serrated", "xyz"],
            vec!["--serrated", "'x'", "a–h"],
        ),
        (
            vec!["tools", "-o", o, "--serrated", "abz"],
            vec!["--serrated", "'z'"],
        ),
        (
            vec!["tools", "-o", o, "--vtk-interval", "0"],
            vec!["--vtk-interval", "0 s", "> 0"],
        ),
        (
            vec!["tools", "-o", o, "--angles", "20,30"],
            vec!["--angles", "40"],
        ),
        (
            vec!["tools", "-o", o, "--angles", "-20,40"],
            vec!["--angles", "-20 degrees"],
        ),
        (
            vec!["tools", "-o", o, "--angles", "40,95"],
            vec!["--angles", "95 degrees"],
        ),
        (
            vec!["tools", "-o", o, "--scale", "huge"],
            vec!["--scale", "quick, reference or paper"],
        ),
        (
            vec!["repose", "-o", o, "--lift-speed=-1"],
            vec!["--lift-speed", "-1 m/s"],
        ),
        (
            vec!["repose", "-o", o, "--fill-mm", "0"],
            vec!["--fill-mm", "0 mm"],
        ),
        (
            vec!["repose", "-o", o, "--dt-fraction", "2"],
            vec!["--dt-fraction", "(0, 1]"],
        ),
        (
            vec!["repose", "-o", o, "--set", "1,2"],
            vec!["--set", "10 numbers"],
        ),
        (
            vec!["calibrate", "-o", o, "-j", "0"],
            vec!["--jobs", "at least 1"],
        ),
        (vec!["calibrate", "-o", o, "--seeds", "0"], vec!["--seeds"]),
        (
            vec!["calibrate", "-o", o, "--friction-reading", "x"],
            vec!["--friction-reading"],
        ),
        (
            vec!["bench", "--rolling", "spin"],
            vec!["--rolling", "relative-spin"],
        ),
    ] {
        let err = refused(&args);
        for w in words {
            assert!(err.contains(w), "{args:?}: no `{w}` in {err}");
        }
    }
    assert!(!out.exists(), "a refused command created its output folder");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn soil_errors_speak_the_flags_and_their_units() {
    for (args, words, not) in [
        (
            vec!["soil", "moisture", "--wet-g", "10", "--dry-g", "0"],
            vec!["--dry-g", "0 g"],
            "dry_mass_kg",
        ),
        (
            vec!["soil", "moisture", "--wet-g", "-5", "--dry-g", "3"],
            vec!["--wet-g", "-5 g", "> 0 g"],
            "unexpected argument",
        ),
        (
            vec!["soil", "wedge", "--alpha-deg", "100", "--phi-deg", "30"],
            vec!["--alpha-deg", "100 degrees", "(0, 90] degrees"],
            "wedge_angle_rad",
        ),
        (
            vec!["soil", "wedge", "--alpha-deg", "40", "--phi-deg", "-3"],
            vec!["--phi-deg", "-3 degrees"],
            "friction_angle_rad",
        ),
        (
            vec![
                "soil",
                "density",
                "--mass-kg",
                "-0.1",
                "--volume-m3",
                "9.8e-5",
            ],
            vec!["--mass-kg", "-0.1 kg"],
            "unexpected argument",
        ),
    ] {
        let err = refused(&args);
        for w in words {
            assert!(err.contains(w), "{args:?}: no `{w}` in {err}");
        }
        assert!(!err.contains(not), "{err}");
    }
}

#[test]
fn failed_writes_name_the_users_path_and_leave_no_temporary_file() {
    let dir = scratch("writes");
    let folder = dir.join("adir");
    std::fs::create_dir(&folder).unwrap();
    let pile = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "validation/investigations/repose_quick_rvd_spring_steady_angle_rest/bbd27_rerun/steady_angle_pile.csv",
    );
    let missing = dir.join("missing").join("x.stl");
    let shape = [
        "geometry",
        "export",
        "--shape",
        "wedge",
        "--alpha-deg",
        "40",
    ];
    for (extra, named) in [
        (vec!["--out", s(&folder)], s(&folder)),
        (vec!["-o", s(&missing)], s(&missing)),
        (vec!["-o", "/proc/x.stl"], "/proc/x.stl"),
    ] {
        let args: Vec<&str> = shape.iter().copied().chain(extra).collect();
        let err = refused(&args);
        assert!(err.contains(&format!("error: {named}:")), "{err}");
        assert!(!err.contains(".tmp"), "{err}");
    }
    let out = sandfish(&["repose-angle", s(&pile), "--svg", s(&folder)])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains(s(&folder)) && !err.contains(".tmp"), "{err}");
    assert!(temporary_files(&dir).is_empty());
    assert!(!Path::new("/proc/.x.stl.tmp").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_flag_spelling_per_idea() {
    for command in [
        &["reproduce"][..],
        &["tools"],
        &["calibrate"],
        &["repose"],
        &["run"],
        &["geometry", "export"],
    ] {
        let args: Vec<&str> = command.iter().copied().chain(["--help"]).collect();
        let help = String::from_utf8_lossy(&succeeds(&args).stdout).into_owned();
        assert!(help.contains("-o, --out <"), "{command:?}: {help}");
    }
    let help = String::from_utf8_lossy(&succeeds(&["calibrate", "--help"]).stdout).into_owned();
    assert!(
        help.contains("-j, --jobs <") && help.contains("--scale <"),
        "{help}"
    );
    let help = String::from_utf8_lossy(&succeeds(&["tools", "--help"]).stdout).into_owned();
    assert!(
        help.contains("--scale <") && help.contains("[default: out/tools]"),
        "{help}"
    );
    let help = String::from_utf8_lossy(&succeeds(&["calibrate", "--help"]).stdout).into_owned();
    assert!(help.contains("[default: out/calibrate]"), "{help}");
    // The older spelling of --scale is still read.
    let err = refused(&["tools", "--preset", "quick", "--serrated", "q"]);
    assert!(err.contains("--serrated"), "{err}");
}

#[test]
fn repose_with_the_default_set_says_once_that_the_column_stood() {
    // Table 9 with the paper's K = 4 J/m² at quick scale: the column stands after the lift
    // (docs/investigations/repose-paper-model.md); about 20 s of simulation.
    let out = sandfish(&["repose", "--scale", "quick"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}{stderr}");
    let all = format!("{stdout}{stderr}");
    assert_eq!(all.matches("no angle").count(), 1, "{all}");
    assert_eq!(all.matches("cannot measure").count(), 1, "{all}");
    assert!(stdout.contains("the column stood"), "{stdout}");
}

#[test]
fn negative_numbers_are_values() {
    // A pile axis left of the origin: `--axis -0.001,0` is a value, not a flag.
    let pile = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "validation/investigations/repose_quick_rvd_spring_steady_angle_rest/bbd27_rerun/steady_angle_pile.csv",
    );
    let out = succeeds(&[
        "repose-angle",
        s(&pile),
        "--axis",
        "-0.001,0",
        "--sectors",
        "4",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("axis (-1.00, 0.00) mm"), "{stdout}");
    let out = succeeds(&[
        "repose-angle",
        s(&pile),
        "--floor-z",
        "-0.001",
        "--sectors",
        "4",
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("Angle of repose: "));
}
