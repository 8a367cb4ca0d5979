//! Bad and borderline scenario input through `sandfish check` and `sandfish run`: refusals before
//! any fill name the key, an interrupted run exits with status 130 after its checkpoint, Ctrl-C
//! stops a fill at once, a used output folder needs --resume or --force, and a run or stream
//! stopped by an error leaves no temporary file (docs/scenario-format.md,
//! docs/running-long-simulations.md).

#[path = "support/cli.rs"]
mod cli;

use cli::{
    FAST, box_scenario, refused, refused_in, s, sandfish, scratch, succeeds, temporary_files, write,
};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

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
    assert_eq!(
        vtk,
        [
            "particles_000000.vtk",
            "particles_000001.vtk",
            "walls_000000.vtk",
            "walls_000001.vtk"
        ]
    );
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
fn a_run_that_cannot_write_an_output_stops_and_leaves_no_temporary_file() {
    let dir = scratch("blocked");
    let out = dir.join("out");
    // A folder where the second snapshot should go: writing it fails after 20 steps.
    std::fs::create_dir_all(out.join("particles_000001.vtk")).unwrap();
    let scenario = write(
        &dir,
        "s.toml",
        &box_scenario("s", 100, 0.001, "count = 20")
            .replace("[output]", "[output]\nseries_interval_s = 5.0e-6"),
    );
    let err = refused(&["run", s(&scenario), "-o", s(&out), "--force"]);
    assert!(
        err.contains("particles_000001.vtk") && err.contains("is a folder"),
        "{err}"
    );
    assert!(
        temporary_files(&dir).is_empty(),
        "{:?}",
        temporary_files(&dir)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unfinished_csv_stream_removes_its_temporary_file() {
    use sandfish::engine::geometry::recording::{CsvStream, WALL_LOAD_HEADER};
    let dir = scratch("csv-stream");
    let path = dir.join("loads.csv");
    let mut stream = CsvStream::create(&path, &WALL_LOAD_HEADER).unwrap();
    stream.write_row(&[0.0; 7]).unwrap();
    assert_eq!(
        temporary_files(&dir).len(),
        1,
        "rows stream into a temporary file"
    );
    drop(stream);
    assert!(temporary_files(&dir).is_empty() && !path.exists());
    let mut stream = CsvStream::create(&path, &WALL_LOAD_HEADER).unwrap();
    stream.write_row(&[1.0; 7]).unwrap();
    stream.finish().unwrap();
    assert!(temporary_files(&dir).is_empty() && path.is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
