//! Helpers of the command-line input tests: run the built binary, assert a fast refusal, make
//! scratch folders and small scenario files, find leftover temporary files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Longest time a refusal may take: nothing may have been simulated.
pub const FAST: Duration = Duration::from_secs(2);

pub fn sandfish(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sandfish"));
    c.args(args);
    c
}

/// Runs `args`, asserts a failure within [`FAST`] and returns stderr.
pub fn refused(args: &[&str]) -> String {
    refused_in(sandfish(args), args)
}

pub fn refused_in(mut cmd: Command, args: &[&str]) -> String {
    let started = Instant::now();
    let out = cmd.output().unwrap();
    let elapsed = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(elapsed < FAST, "{args:?} took {elapsed:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

pub fn succeeds(args: &[&str]) -> Output {
    let out = sandfish(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A fresh, empty scratch folder.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sandfish-inputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir` whose name ends in `.tmp`.
pub fn temporary_files(dir: &Path) -> Vec<PathBuf> {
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

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small scenario: `count` 2 mm soil spheres above a soil floor in a 40 mm box, `steps`
/// steps of 5 µs, a VTK snapshot every 10 steps. `extra` is appended to the `[[factories]]`
/// table; `region_min_z` is the region's lower face (m).
pub fn box_scenario(name: &str, steps: u64, region_min_z: f64, extra: &str) -> String {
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

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
