//! `sandfish repose-angle` end to end: a synthetic 53° cone written as a pile file is measured
//! by the binary, and bad files give an error naming the file and the line.

use sandfish::study::analysis::repose_angle::{pile_csv, synthetic_cone_pile};
use std::path::PathBuf;
use std::process::Command;

/// Runs the binary with `args`, asserts that it succeeded (showing both streams if not) and
/// returns its stdout.
fn sandfish_ok(args: &[&std::ffi::OsStr]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(args)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// A fresh scratch folder per test (tests run in parallel), removed by the test at its end.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sandfish-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn measures_a_pile_file_and_writes_plot_and_profile() {
    let dir = scratch_dir("repose-cli-measure");
    let scratch = |name: &str| dir.join(name);
    let pile = synthetic_cone_pile(53.0, 0.03, (0.0, 0.0), 21).unwrap();
    let path = scratch("cone53.csv");
    std::fs::write(&path, pile_csv(&pile)).unwrap();
    let (svg, profile, vtk) = (
        scratch("cone53.svg"),
        scratch("cone53_profile.csv"),
        scratch("cone53.vtk"),
    );
    let stdout = sandfish_ok(&[
        "repose-angle".as_ref(),
        path.as_os_str(),
        "--svg".as_ref(),
        svg.as_os_str(),
        "--profile".as_ref(),
        profile.as_os_str(),
        "--vtk".as_ref(),
        vtk.as_os_str(),
    ]);
    // The printed headline "Angle of repose: 52.xx°": within 1° of the cone, as the library
    // test on the same kind of cone requires.
    let angle: f64 = headline(&stdout)
        .trim_end_matches('°')
        .parse()
        .expect("headline angle");
    assert!((angle - 53.0).abs() < 1.0, "{stdout}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(
        std::fs::read_to_string(&profile)
            .unwrap()
            .starts_with("sector,azimuth_deg")
    );
    let snapshot = std::fs::read_to_string(&vtk).unwrap();
    assert!(snapshot.contains(&format!("POINTS {} double", pile.len())));

    // A given axis and 12 sectors: the table lists sectors 0..=11.
    let stdout = sandfish_ok(&[
        "repose-angle".as_ref(),
        path.as_os_str(),
        "--axis".as_ref(),
        "0,0".as_ref(),
        "--sectors".as_ref(),
        "12".as_ref(),
    ]);
    // Plain text on the terminal: the sector table as aligned columns, no markdown marks.
    assert!(stdout.lines().any(|l| l.starts_with("11 ")), "{stdout}");
    assert!(!stdout.contains('|') && !stdout.contains("**"), "{stdout}");
    let bad_axis = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("repose-angle")
        .arg(&path)
        .args(["--axis", "0"])
        .output()
        .unwrap();
    assert!(!bad_axis.status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_files_name_file_and_line() {
    let dir = scratch_dir("repose-cli-bad");
    let scratch = |name: &str| dir.join(name);
    let path = scratch("bad.csv");
    std::fs::write(&path, "x,y,z,radius\n0,0,0.001,0.001\n0,0,zz,0.001\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(["repose-angle"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv") && err.contains("line 3"), "{err}");

    let missing = scratch("does-not-exist.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("repose-angle")
        .arg(&missing)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("does-not-exist.csv"));

    let empty = scratch("empty.csv");
    std::fs::write(&empty, "").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("repose-angle")
        .arg(&empty)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("empty.csv: no particles"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn floor_z_measures_a_pile_on_a_raised_floor_as_on_the_plate() {
    let dir = scratch_dir("repose-cli-floor");
    let pile = synthetic_cone_pile(35.0, 0.03, (0.0, 0.0), 21).unwrap();
    let on_plate = dir.join("cone35.csv");
    std::fs::write(&on_plate, pile_csv(&pile)).unwrap();
    // The same cone 0.25 m up: the shift rounds each z once, far below the printed 0.01°.
    let raised: Vec<_> = pile
        .iter()
        .map(|&p| {
            let mut q = p;
            q.position_m.z += 0.25;
            q
        })
        .collect();
    let up = dir.join("cone35_raised.csv");
    std::fs::write(&up, pile_csv(&raised)).unwrap();
    let plate = headline(&sandfish_ok(&[
        "repose-angle".as_ref(),
        on_plate.as_os_str(),
    ]));
    let floor = headline(&sandfish_ok(&[
        "repose-angle".as_ref(),
        up.as_os_str(),
        "--floor-z".as_ref(),
        "0.25".as_ref(),
    ]));
    assert_eq!(plate, floor);
    // Without the flag the raised cone is measured from z = 0 and gives another result (or
    // none), so the flag is what the equality above rests on.
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("repose-angle")
        .arg(&up)
        .output()
        .unwrap();
    assert!(!out.status.success() || headline(&String::from_utf8_lossy(&out.stdout)) != plate);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `x,y,z,radius` rows of a pile file (header skipped).
fn read_rows(path: &std::path::Path) -> Vec<[f64; 4]> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

/// The headline angle "Angle of repose: xx.xx°" as printed.
fn headline(stdout: &str) -> String {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("Angle of repose: "))
        .and_then(|l| l.split_whitespace().next())
        .expect("headline angle")
        .to_string()
}

#[test]
fn repose_out_writes_the_fill_and_the_pile_that_repose_angle_measures_alike() {
    // A cohesionless, low-friction set (PB run 8's friction with K = 0, Table 8's centre
    // otherwise): a quick-scale run of ≈ 16 s that forms a low pile.
    let dir = scratch_dir("repose-cli-out");
    let stdout = sandfish_ok(&[
        "repose".as_ref(),
        "--scale".as_ref(),
        "quick".as_ref(),
        "--seed".as_ref(),
        "1".as_ref(),
        "--set".as_ref(),
        "0.4,2100,20,0.105,0.2,0.1,0.3,0.7,0.3,0".as_ref(),
        "--out".as_ref(),
        dir.as_os_str(),
    ]);
    let fill = read_rows(&dir.join("fill.csv"));
    let pile = read_rows(&dir.join("pile.csv"));
    assert_eq!(fill.len(), pile.len());
    assert!(
        stdout.contains(&format!("{} spheres", fill.len())),
        "{stdout}"
    );
    // The settled fill is inside the closed tube (a 24-sided prism of apothem 25 mm, faces
    // facing azimuth 2πi/24) and on the plate, up to the contact overlaps (µm at these loads;
    // 0.1 mm allowed).
    for [x, y, z, r] in &fill {
        let outermost = (0..24)
            .map(|i| {
                let phi = 2.0 * std::f64::consts::PI * i as f64 / 24.0;
                x * phi.cos() + y * phi.sin()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(outermost + r <= 0.025 + 1e-4, "{x},{y},{r}");
        assert!(z - r >= -1e-4, "{z},{r}");
    }
    // The pile has flowed out of the tube's footprint.
    assert!(
        pile.iter()
            .any(|[x, y, _, _]| (x * x + y * y).sqrt() > 0.03)
    );
    // pile.csv holds the measured pile to the bit: repose-angle on it with the same axis and
    // sectors prints the same headline angle as the run.
    let pile_path = dir.join("pile.csv");
    let again = sandfish_ok(&[
        "repose-angle".as_ref(),
        pile_path.as_os_str(),
        "--axis".as_ref(),
        "0,0".as_ref(),
        "--sectors".as_ref(),
        "4".as_ref(),
    ]);
    assert_eq!(headline(&again), headline(&stdout));
    for file in ["pile.vtk", "profile.csv", "profile.svg"] {
        assert!(dir.join(file).exists(), "{file}");
    }
    // The VTK snapshot holds each sphere's radius, velocity and angular velocity, one row per
    // sphere of pile.csv.
    let vtk = std::fs::read_to_string(dir.join("pile.vtk")).unwrap();
    for array in [
        "SCALARS radius_m double 1",
        "VECTORS velocity_m_s double",
        "VECTORS angular_velocity_rad_s double",
    ] {
        assert!(vtk.contains(array), "{array}");
    }
    let after_spin = vtk
        .split("VECTORS angular_velocity_rad_s double\n")
        .nth(1)
        .unwrap();
    assert_eq!(after_spin.lines().count(), pile.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    // `sandfish repose-angle PILE | head -0`: the reader is gone before sandfish prints. The
    // pipe's read end is closed before the spawn, so the first write fails whatever the timing
    // (closing it after the spawn raced with a child that finished first, under load).
    // Exit status 141 (128 + SIGPIPE) and no panic report.
    let dir = scratch_dir("repose-cli-pipe");
    let path = dir.join("cone.csv");
    let pile = synthetic_cone_pile(35.0, 0.03, (0.0, 0.0), 3).unwrap();
    std::fs::write(&path, pile_csv(&pile)).unwrap();
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let child = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("repose-angle")
        .arg(&path)
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}
