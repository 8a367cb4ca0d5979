//! Bad and borderline input through the built binary: every refusal comes before any simulation
//! (well under 2 s), names the flag or key and the unit the user typed, and leaves no file
//! behind; an interrupted run exits with status 130 after its checkpoint; Ctrl-C stops a fill at
//! once; a used output folder needs --resume or --force (docs/scenario-format.md,
//! docs/running-long-simulations.md).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Longest time a refusal may take: nothing may have been simulated.
const FAST: Duration = Duration::from_secs(2);

fn sandfish(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sandfish"));
    c.args(args);
    c
}

/// Runs `args`, asserts a failure within [`FAST`] and returns stderr.
fn refused(args: &[&str]) -> String {
    refused_in(sandfish(args), args)
}

fn refused_in(mut cmd: Command, args: &[&str]) -> String {
    let started = Instant::now();
    let out = cmd.output().unwrap();
    let elapsed = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(elapsed < FAST, "{args:?} took {elapsed:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

fn succeeds(args: &[&str]) -> Output {
    let out = sandfish(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A fresh, empty scratch folder.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sandfish-inputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir` whose name ends in `.tmp`.
fn temporary_files(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            found.extend(temporary_files(&p));
        } else if p.to_string_lossy().ends_with(".tmp") {
            found.push(p);
        }
    }
    found
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small scenario: `count` 2 mm soil spheres above a soil floor in a 40 mm box, `steps`
/// steps of 5 µs, a VTK snapshot every 10 steps. `extra` is appended to the `[[factories]]`
/// table; `region_min_z` is the region's lower face (m).
fn box_scenario(name: &str, steps: u64, region_min_z: f64, extra: &str) -> String {
    format!(
        r#"name = "{name}"
[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.02, -0.02, -0.002]
domain_max_m = [0.02, 0.02, 0.04]
[time_step]
seconds = 5.0e-6
max_impact_velocity_m_s = 2.0
[run]
steps = {steps}
[[materials]]
name = "soil"
shear_modulus_pa = 20.0e6
poisson_ratio = 0.4
density_kg_m3 = 2100.0
[[interactions]]
materials = ["soil", "soil"]
restitution = 0.187
static_friction = 0.54
rolling_friction = 0.462
[[geometry]]
kind = "plane"
material = "soil"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[output]
vtk_interval_s = 5.0e-5
checkpoint_interval_s = 5.0e-5
[[factories]]
material = "soil"
seed = 3
region = {{ kind = "box", min_m = [-0.018, -0.018, {region_min_z}], max_m = [0.018, 0.018, 0.03] }}
size_distribution = {{ kind = "constant", diameter_m = 2.0e-3 }}
{extra}
"#
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn an_interrupted_run_exits_130_after_writing_its_checkpoint() {
    let dir = scratch("sigint-run");
    let out = dir.join("out");
    let scenario = write(
        &dir,
        "long.toml",
        &box_scenario("long", 10_000_000, 0.001, "count = 200")
            .replace("vtk_interval_s = 5.0e-5\n", ""),
    );
    let mut child = sandfish(&["run", s(&scenario), "--out", s(&out)])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The summary is printed just before stepping starts.
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    assert!(first.starts_with("scenario: long"), "{first}");
    std::thread::sleep(Duration::from_millis(300));
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let mut rest = String::new();
    for line in stdout.lines() {
        rest.push_str(&line.unwrap());
        rest.push('\n');
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{rest}");
    assert!(rest.contains("interrupted: checkpoint written"), "{rest}");
    assert!(out.join("checkpoint.bin").is_file());
    assert!(temporary_files(&dir).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_stops_a_factory_fill_at_once() {
    // A million 1.5 mm spheres: the fill alone takes over 10 s on a 2-core machine.
    let dir = scratch("sigint-fill");
    let big = box_scenario("big", 10, 0.001, "count = 1000000")
        .replace("[-0.02, -0.02, -0.002]", "[-0.11, -0.11, -0.002]")
        .replace("[0.02, 0.02, 0.04]", "[0.11, 0.11, 0.25]")
        .replace("[-0.018, -0.018, 0.001]", "[-0.1, -0.1, 0.001]")
        .replace("max_m = [0.018, 0.018, 0.03]", "max_m = [0.1, 0.1, 0.2]")
        .replace("diameter_m = 2.0e-3", "diameter_m = 1.5e-3");
    let scenario = write(&dir, "big.toml", &big);
    for command in ["run", "check"] {
        let mut cmd = sandfish(&[command, s(&scenario)]);
        cmd.current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        let child = cmd.spawn().unwrap();
        std::thread::sleep(Duration::from_millis(700));
        let pid = child.id().to_string();
        let sent = Instant::now();
        assert!(
            Command::new("kill")
                .args(["-INT", &pid])
                .status()
                .unwrap()
                .success()
        );
        let out = child.wait_with_output().unwrap();
        let waited = sent.elapsed();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{command}: {stderr}");
        assert!(waited < FAST, "{command}: the fill went on for {waited:?}");
        assert!(
            stderr.contains("interrupted during the particle fill"),
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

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
fn check_refuses_a_factory_region_outside_the_walls() {
    let dir = scratch("region");
    // The region's lower face 1.5 mm below the floor plane, inside the domain box.
    let below = write(
        &dir,
        "below.toml",
        &box_scenario("below", 20, -0.0015, "count = 200000"),
    );
    let err = refused(&["check", s(&below)]);
    assert!(
        err.contains("factories[0].region") && err.contains("behind geometry[0]"),
        "{err}"
    );
    // What only the first step shows: an explicit sphere sunk 0.9 of its radius into the floor.
    let sunk = box_scenario("sunk", 20, 0.001, "count = 20").replace(
        "[[factories]]",
        "[[particles]]\nmaterial = \"soil\"\nradius_m = 1.0e-3\nposition_m = [0.0, 0.0, 1.0e-4]\n\n[[factories]]",
    );
    let sunk = write(&dir, "sunk.toml", &sunk.replace("0.001]", "0.005]"));
    let err = refused(&["check", s(&sunk)]);
    assert!(
        err.contains("would stop at its first step") && err.contains("overlap"),
        "{err}"
    );
    let fine = write(
        &dir,
        "fine.toml",
        &box_scenario("fine", 20, 0.001, "count = 20"),
    );
    let out = succeeds(&["check", s(&fine)]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("valid"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_refuses_implausible_magnitudes_unless_the_file_allows_them() {
    let dir = scratch("plausible");
    let base = box_scenario("p", 20, 0.001, "count = 20");
    for (from, to, words) in [
        (
            "count = 20",
            "count = 20\nvelocity_m_s = [0.0, 0.0, -1000.0]",
            vec![
                "factories[0].velocity_m_s",
                "1000 m/s",
                "max_impact_velocity_m_s = 2 m/s",
            ],
        ),
        (
            "[0.0, 0.0, -9.81]",
            "[0.0, 0.0, -1e30]",
            vec![
                "world.gravity_m_s2",
                "1e30 m/s^2",
                "at most 1000",
                "allow_implausible_values",
            ],
        ),
        (
            "static_friction = 0.54",
            "static_friction = 1e300",
            vec!["interactions[0].static_friction", "1e300", "at most 10"],
        ),
        (
            "density_kg_m3 = 2100.0",
            "density_kg_m3 = 2.1e7",
            vec!["materials[0].density_kg_m3", "kg/m^3"],
        ),
    ] {
        let path = write(&dir, "bad.toml", &base.replace(from, to));
        let err = refused(&["check", s(&path)]);
        for w in words {
            assert!(err.contains(w), "{to}: no `{w}` in {err}");
        }
    }
    // The override lifts the plausibility range (a friction coefficient of 20), not the others.
    let allowed = base.replace("static_friction = 0.54", "static_friction = 20.0")
        + "\n[guards]\nallow_implausible_values = true\n";
    let path = write(&dir, "allowed.toml", &allowed);
    succeeds(&["check", s(&path)]);
    let still_fast = allowed.replace("count = 20", "count = 20\nvelocity_m_s = [0.0, 0.0, -5.0]");
    let path = write(&dir, "fast.toml", &still_fast);
    let err = refused(&["check", s(&path)]);
    assert!(err.contains("max_impact_velocity_m_s"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scenario_name_cannot_lead_out_of_the_output_folder() {
    let dir = scratch("escape");
    let cwd = dir.join("a").join("b");
    std::fs::create_dir_all(&cwd).unwrap();
    for name in ["../../../escaped", "sub/dir", "..", "back\\\\slash"] {
        let text = box_scenario(name, 20, 0.001, "count = 20");
        let path = write(&dir, "escape.toml", &text);
        for command in ["run", "check"] {
            let mut cmd = sandfish(&[command, s(&path)]);
            cmd.current_dir(&cwd);
            let err = refused_in(cmd, &[command, name]);
            assert!(err.contains("`name`") && err.contains(".."), "{err}");
        }
    }
    // out/../../../escaped from a/b is the scratch folder's `escaped`.
    assert!(!dir.join("escaped").exists());
    assert!(!cwd.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unreachable_packing_is_refused_by_its_key() {
    let dir = scratch("packing");
    let dense = write(
        &dir,
        "dense.toml",
        &box_scenario("dense", 20, 0.001, "packing_fraction = 0.55"),
    );
    let err = refused(&["check", s(&dense)]);
    assert!(
        err.contains("`factories[0].packing_fraction`: 0.55"),
        "{err}"
    );
    assert!(err.contains("0.45") && err.contains("jams"), "{err}");
    // Below the static limit but above what equal spheres reach: the fill jams (near 0.30 in
    // this box) and the error still names the key, not the factory's internals.
    let jam = write(
        &dir,
        "jam.toml",
        &box_scenario("jam", 20, 0.001, "packing_fraction = 0.42"),
    );
    let err = refused(&["check", s(&jam)]);
    assert!(
        err.contains("`factories[0].packing_fraction`: 0.42"),
        "{err}"
    );
    assert!(
        !err.contains("factory.target") && !err.contains("PackingFraction"),
        "{err}"
    );
    let count = write(
        &dir,
        "count.toml",
        &box_scenario("count", 20, 0.001, "count = 3500"),
    );
    let err = refused(&["check", s(&count)]);
    assert!(err.contains("`factories[0].count`: 3500"), "{err}");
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
fn a_used_output_folder_needs_resume_or_force_and_force_clears_the_old_run() {
    let dir = scratch("force");
    let out = dir.join("out");
    let long = write(
        &dir,
        "long.toml",
        &box_scenario("r", 100, 0.001, "count = 20"),
    );
    let short = write(
        &dir,
        "short.toml",
        &box_scenario("r", 20, 0.001, "count = 20"),
    );
    succeeds(&["run", s(&long), "-o", s(&out)]);
    let stale = out.join("particles_000009.vtk");
    assert!(stale.is_file(), "the long run writes 10 snapshots");
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let err = refused(&["run", s(&short), "-o", s(&out)]);
    assert!(
        err.contains("--out") && err.contains("--resume") && err.contains("--force"),
        "{err}"
    );
    assert!(stale.is_file(), "a refused run removed nothing");
    succeeds(&["run", s(&short), "-o", s(&out), "--force"]);
    let mut vtk: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".vtk"))
        .collect();
    vtk.sort();
    assert_eq!(vtk, ["particles_000000.vtk", "particles_000001.vtk"]);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    // --resume continues in a used folder (here past the end: nothing left to run).
    succeeds(&["run", s(&short), "-o", s(&out), "--resume"]);
    assert!(temporary_files(&dir).is_empty());
    let _ = std::fs::remove_dir_all(&dir);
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
