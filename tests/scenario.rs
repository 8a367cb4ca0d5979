//! Scenario files: every shipped scenario validates; each kind of bad input is an `Err` naming
//! the field, the value and the allowed range; random and mutated files never panic; the
//! runtime guards stop a run with a diagnostic (docs/scenario-format.md,
//! docs/running-long-simulations.md).

#[path = "support/mutation.rs"]
mod mutation;

use proptest::prelude::*;
use sandfish::engine::contact::rolling::RollingResistance;
use sandfish::engine::contact::twisting::TwistingResistance;
use sandfish::engine::scenario::Scenario;
use sandfish::engine::scenario::runner::{RunOptions, run_scenario};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// A small valid scenario touching every section; the mutation tests start from it.
const BASE: &str = r#"
name = "base"
description = "two spheres above a plane and a small factory fill"

[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.02, -0.02, -0.001]
domain_max_m = [0.02, 0.02, 0.04]
integrator = "velocity_verlet"

[time_step]
rayleigh_fraction = 0.2
max_impact_velocity_m_s = 3.0

[run]
steps = 20

[[materials]]
name = "soil"
shear_modulus_pa = 20.0e6
poisson_ratio = 0.4
density_kg_m3 = 2100.0

[[materials]]
name = "steel"
shear_modulus_pa = 79.0e9
poisson_ratio = 0.3
density_kg_m3 = 7850.0

[[interactions]]
materials = ["soil", "soil"]
restitution = 0.187
static_friction = 0.54
rolling_friction = 0.462
surface_energy_j_m2 = 4.0
cohesion = "jkr_edem"

[[interactions]]
materials = ["soil", "steel"]
restitution = 0.355
static_friction = 0.7
rolling_friction = 0.5

[[particles]]
material = "soil"
radius_m = 0.001
position_m = [0.0, 0.0, 0.002]
velocity_m_s = [0.0, 0.0, -0.1]

[[particles]]
material = "soil"
radius_m = 0.0015
position_m = [0.005, 0.0, 0.002]
fixed = true

[[factories]]
material = "soil"
seed = 3
count = 10
region = { kind = "box", min_m = [-0.01, -0.01, 0.01], max_m = [0.01, 0.01, 0.02] }
size_distribution = { kind = "constant", diameter_m = 0.002 }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
motion = { kind = "translation", velocity_m_s = [0.0, 0.0, 0.001] }

[outflow]
z_min_m = -0.0005

[guards]
max_overlap_fraction = 0.2

[output]
series_interval_s = 1.0e-4
checkpoint_interval_s = 1.0e-3
"#;

fn err_of(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Ok(_) => panic!("accepted an invalid scenario:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// `BASE` with the first occurrence of `from` replaced by `to` (which must exist).
fn with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test setup: {from:?} not in BASE");
    BASE.replacen(from, to, 1)
}

fn assert_names(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "error {msg:?} does not mention {p:?}");
    }
}

#[test]
fn base_scenario_is_valid_and_runs() {
    let s = Scenario::from_toml_str(BASE).unwrap();
    assert_eq!(s.spheres().len(), 12);
    let summary = s.summary();
    assert_names(
        &summary,
        &["particles: 12", "x Rayleigh", "run length: 20 steps"],
    );
    let mut world = s.build_world().unwrap();
    world.run(s.steps()).unwrap();
    assert_eq!(world.step_count(), 20);
}

#[test]
fn every_shipped_scenario_checks() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 3,
        "scenarios in {}: {files:?}",
        dir.display()
    );
    for f in &files {
        if let Err(e) = Scenario::from_file(f) {
            panic!("{}: {e}", f.display());
        }
    }
    // The CLI's `check` on one of them: exit 0 and the summary.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .arg("check")
        .arg(&files[0])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_names(
        &text,
        &[
            "particles:",
            "time step:",
            "run length:",
            "outputs:",
            "valid",
        ],
    );
}

#[test]
fn unknown_keys_are_refused() {
    let top = err_of(&format!("colour = \"red\"\n{BASE}"));
    assert_names(&top, &["unknown field", "colour"]);
    let nested = err_of(&with(
        "poisson_ratio = 0.4",
        "poisson_ratio = 0.4\npoison_ratio = 0.4",
    ));
    assert_names(&nested, &["unknown field", "poison_ratio"]);
    let inline = err_of(&with(
        "diameter_m = 0.002 }",
        "diameter_m = 0.002, sigma = 1 }",
    ));
    assert_names(&inline, &["sigma"]);
}

#[test]
fn missing_fields_are_refused() {
    let msg = err_of(&with("density_kg_m3 = 2100.0\n", ""));
    assert_names(&msg, &["missing field", "density_kg_m3"]);
    let msg = err_of(&with("[run]\nsteps = 20\n", ""));
    assert_names(&msg, &["missing field", "run"]);
}

#[test]
fn out_of_range_values_name_field_value_and_range() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "radius_m = 0.001",
            "radius_m = -0.001",
            &["particles[0].radius_m", "-0.001", "> 0"],
        ),
        (
            "radius_m = 0.001",
            "radius_m = 0.0",
            &["particles[0].radius_m", "0", "> 0"],
        ),
        (
            "density_kg_m3 = 2100.0",
            "density_kg_m3 = 0.0",
            &["materials[0].density_kg_m3", "> 0"],
        ),
        (
            "shear_modulus_pa = 79.0e9",
            "shear_modulus_pa = -1.0",
            &["materials[1].shear_modulus_pa", "-1"],
        ),
        (
            "poisson_ratio = 0.4",
            "poisson_ratio = 0.5",
            &["materials[0].poisson_ratio", "0.5", "(-1, 0.5)"],
        ),
        (
            "poisson_ratio = 0.4",
            "poisson_ratio = -1.0",
            &["materials[0].poisson_ratio", "-1", "(-1, 0.5)"],
        ),
        (
            "restitution = 0.187",
            "restitution = 0.0",
            &["interactions[0].restitution", "(0, 1]"],
        ),
        (
            "restitution = 0.187",
            "restitution = 1.5",
            &["interactions[0].restitution", "1.5", "(0, 1]"],
        ),
        (
            "static_friction = 0.54",
            "static_friction = -0.1",
            &["interactions[0].static_friction", "-0.1", ">= 0"],
        ),
        (
            "rolling_friction = 0.5",
            "rolling_friction = -2.0",
            &["interactions[1].rolling_friction", "-2", ">= 0"],
        ),
        (
            "surface_energy_j_m2 = 4.0",
            "surface_energy_j_m2 = -4.0",
            &["interactions[0].surface_energy_j_m2", "-4", ">= 0"],
        ),
        (
            "rayleigh_fraction = 0.2",
            "rayleigh_fraction = 1.5",
            &["time_step.rayleigh_fraction", "1.5", "(0, 1]"],
        ),
        ("steps = 20", "steps = 0", &["run.steps", "0"]),
        (
            "max_overlap_fraction = 0.2",
            "max_overlap_fraction = 2.0",
            &["max_overlap_fraction", "2"],
        ),
        (
            "series_interval_s = 1.0e-4",
            "series_interval_s = -1.0",
            &["output.series_interval_s", "-1", "> 0"],
        ),
        (
            "material = \"steel\"",
            "material = \"stee1\"",
            &["geometry[0].material", "stee1", "soil"],
        ),
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, 0.0]",
            &["geometry[0].normal", "non-zero"],
        ),
        (
            "z_min_m = -0.0005",
            "z_min_m = 0.005",
            &["outflow.z_min_m", "0.005"],
        ),
        (
            "domain_max_m = [0.02, 0.02, 0.04]",
            "domain_max_m = [0.02, -0.03, 0.04]",
            &["world.domain_max_m"],
        ),
    ];
    for (from, to, parts) in cases {
        let msg = err_of(&with(from, to));
        assert_names(&msg, parts);
    }
}

#[test]
fn missing_interaction_pair_is_named() {
    let msg = err_of(&with(
        "materials = [\"soil\", \"steel\"]",
        "materials = [\"steel\", \"steel\"]",
    ));
    assert_names(&msg, &["interactions", "[\"soil\", \"steel\"]"]);
}

#[test]
fn time_step_above_the_stability_bound_is_refused() {
    // The Rayleigh step of a 1 mm soil sphere is ~1.7e-5 s; 1e-3 s is far above the bound.
    let msg = err_of(&with("rayleigh_fraction = 0.2", "seconds = 1.0e-3"));
    assert_names(&msg, &["time_step", "0.001", "stability bound"]);
    let msg = err_of(&with(
        "rayleigh_fraction = 0.2",
        "seconds = 1.0e-3\nrayleigh_fraction = 0.2",
    ));
    assert_names(&msg, &["time_step", "exactly one"]);
}

#[test]
fn rolling_and_twisting_forms_reach_the_world_and_bad_names_are_refused() {
    let chosen = with(
        "integrator = \"velocity_verlet\"",
        "integrator = \"velocity_verlet\"\nrolling_resistance = \"rvd_spring\"\n\
         twisting_resistance = \"marshall\"",
    );
    let s = Scenario::from_toml_str(&chosen).unwrap();
    assert_names(&s.summary(), &["RvdSpring", "Marshall"]);
    let world = s.build_world().unwrap();
    assert_eq!(world.rolling_resistance(), RollingResistance::RvdSpring);
    assert_eq!(world.twisting_resistance(), TwistingResistance::Marshall);
    // Absent: the defaults, EDEM's constant torque as a constraint and no twisting.
    let base = Scenario::from_toml_str(BASE)
        .unwrap()
        .build_world()
        .unwrap();
    assert_eq!(base.rolling_resistance(), RollingResistance::Constraint);
    assert_eq!(base.twisting_resistance(), TwistingResistance::None);
    for (key, bad) in [
        ("rolling_resistance", "spin"),
        ("twisting_resistance", "lubkin"),
    ] {
        let msg = err_of(&with(
            "integrator = \"velocity_verlet\"",
            &format!("integrator = \"velocity_verlet\"\n{key} = \"{bad}\""),
        ));
        assert_names(&msg, &[key, bad]);
    }
}

#[test]
fn a_rolling_spring_is_refused_a_step_that_only_the_other_forms_allow() {
    // The spring's wall mode shortens the stable step by 1.259 (docs/time-step.md): a step at
    // 0.9 of the spring-free bound passes the constraint form and is refused with the spring.
    let bound = stability_bound_of(&err_of(&with(
        "rayleigh_fraction = 0.2",
        "seconds = 1.0e-3",
    )));
    let step = format!("seconds = {:e}", 0.9 * bound);
    assert!(Scenario::from_toml_str(&with("rayleigh_fraction = 0.2", &step)).is_ok());
    let spring = with("rayleigh_fraction = 0.2", &step).replacen(
        "integrator = \"velocity_verlet\"",
        "integrator = \"velocity_verlet\"\nrolling_resistance = \"relative_spin_spring\"",
        1,
    );
    assert_names(&err_of(&spring), &["time_step", "stability bound"]);
}

/// The bound (s) an over-long step's error message states: "0 < time_step <= B s, ...".
fn stability_bound_of(msg: &str) -> f64 {
    let after = msg.split("time_step <= ").nth(1).expect(msg);
    after.split_whitespace().next().unwrap().parse().expect(msg)
}

#[test]
fn empty_and_overlapping_regions_are_refused() {
    let empty = err_of(&with(
        "max_m = [0.01, 0.01, 0.02]",
        "max_m = [0.01, 0.01, 0.01]",
    ));
    assert_names(&empty, &["factories[0].region", "non-empty"]);
    let second = r#"
[[factories]]
material = "soil"
seed = 4
count = 5
region = { kind = "cylinder", base_center_m = [0.0, 0.0, 0.015], radius_m = 0.005, height_m = 0.01 }
size_distribution = { kind = "constant", diameter_m = 0.002 }
"#;
    let overlap = err_of(&with("[[geometry]]", &format!("{second}\n[[geometry]]")));
    assert_names(
        &overlap,
        &["factories[1].region", "overlaps factories[0].region"],
    );
    let explicit = err_of(&with(
        "position_m = [0.005, 0.0, 0.002]",
        "position_m = [0.0013, 0.0, 0.002]",
    ));
    assert_names(
        &explicit,
        &["particles[1].position_m", "overlap", "particles[0]"],
    );
    let inside = err_of(&with(
        "position_m = [0.005, 0.0, 0.002]",
        "position_m = [0.005, 0.0, 0.015]",
    ));
    assert_names(&inside, &["factories[0].region", "particles[1]"]);
    let too_full = err_of(&with("count = 10", "count = 100000"));
    assert_names(&too_full, &["factories[0]", "0.74"]);
}

fn stl_scenario(dir: &Path, stl: &str) -> String {
    let geometry = format!(
        "[[geometry]]\nkind = \"stl\"\nmaterial = \"steel\"\npath = \"{stl}\"\nunit = \"mm\"\n\n[[geometry]]"
    );
    let text = with("[[geometry]]", &geometry);
    std::fs::write(dir.join("s.toml"), &text).unwrap();
    text
}

#[test]
fn unreadable_and_degenerate_stl_are_refused() {
    let dir = std::env::temp_dir().join(format!("sandfish-stl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    stl_scenario(&dir, "missing.stl");
    let msg = Scenario::from_file(&dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    assert_names(&msg, &["geometry[0].path", "missing.stl", "readable STL"]);

    let facet = |a: &str, b: &str, c: &str| {
        format!(
            "facet normal 0 0 1\nouter loop\nvertex {a}\nvertex {b}\nvertex {c}\nendloop\nendfacet\n"
        )
    };
    let flat = format!(
        "solid t\n{}{}endsolid t\n",
        facet("0 0 30", "10 0 30", "0 10 30"),
        facet("0 0 30", "10 0 30", "20 0 30")
    );
    std::fs::write(dir.join("flat.stl"), flat).unwrap();
    stl_scenario(&dir, "flat.stl");
    let msg = Scenario::from_file(&dir.join("s.toml"))
        .unwrap_err()
        .to_string();
    assert_names(&msg, &["flat.stl", "degenerate"]);

    let good = format!(
        "solid t\n{}endsolid t\n",
        facet("-5 -5 30", "5 -5 30", "0 5 30")
    );
    std::fs::write(dir.join("good.stl"), good).unwrap();
    stl_scenario(&dir, "good.stl");
    let s = Scenario::from_file(&dir.join("s.toml")).unwrap();
    assert_eq!(s.build_world().unwrap().walls().len(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn travelling_wave_needs_a_mesh() {
    let msg = err_of(&with(
        "motion = { kind = \"translation\", velocity_m_s = [0.0, 0.0, 0.001] }",
        "motion = { kind = \"travelling_wave\", amplitude_m = 0.01, wavelength_m = 0.1, wave_speed_m_s = 0.1, advance_speed_m_s = 0.0 }",
    ));
    assert_names(&msg, &["geometry[0].motion.kind", "travelling_wave"]);
}

fn run_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sandfish-guard-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_to_end(
    text: &str,
    name: &str,
) -> sandfish::Result<sandfish::engine::scenario::runner::RunOutcome> {
    let s = Scenario::from_toml_str(text).unwrap();
    let dir = run_dir(name);
    let options = RunOptions {
        out_dir: dir.clone(),
        resume: false,
        stop_at_step: None,
    };
    let r = run_scenario(&s, &options, &AtomicBool::new(false));
    let _ = std::fs::remove_dir_all(&dir);
    r
}

#[test]
fn outflow_removes_and_counts_particles() {
    // No floor: the two free spheres fall through z_min; the fixed one and the factory's
    // spheres (still falling from 10 mm) stay. 0.0 -> -0.0005 m needs ~10 ms from rest.
    let text = with(
        "[[geometry]]\nkind = \"plane\"\nmaterial = \"steel\"\npoint_m = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmotion = { kind = \"translation\", velocity_m_s = [0.0, 0.0, 0.001] }\n",
        "",
    )
    .replace("velocity_m_s = [0.0, 0.0, -0.1]", "velocity_m_s = [0.0, 0.0, -1.0]")
    .replace("steps = 20", "steps = 400");
    let o = run_to_end(&text, "outflow").unwrap();
    // Particle 0 starts at z = 2 mm moving down at 1 m/s: it crosses z_min within 400 steps
    // (400 x 3.4e-6 s = 1.4 ms, fall > 1.4 mm but < 2.5 mm); the fixed particle 1 never moves.
    assert_eq!(o.removed_by_outflow, vec![0]);
    assert_eq!(o.final_step, 400);
}

#[test]
fn particle_leaving_the_domain_stops_the_run() {
    let text = with(
        "velocity_m_s = [0.0, 0.0, -0.1]",
        "velocity_m_s = [0.0, 2.5, 0.0]",
    )
    .replace("steps = 20", "steps = 5000");
    let msg = run_to_end(&text, "domain").unwrap_err().to_string();
    assert_names(&msg, &["particle 0 left the domain at step", "domain"]);
}

#[test]
fn runaway_overlap_stops_with_particle_step_and_overlap() {
    // Declaring 0.01 m/s as the largest impact speed loosens the stability bound to ~Rayleigh;
    // a floor driven up at 20 m/s with a step of 0.99 Rayleigh (3.4e-5 s) moves 0.68 mm per
    // step, so particle 0 goes from a 1 mm gap to a 0.32 mm gap at step 1 and a 0.36 mm
    // overlap (> 20 % of its 1 mm radius) at step 2 (the fixed sphere is lifted out of reach).
    // A particle started at 20 m/s instead is refused when the scenario is read: initial
    // speeds may not exceed the declared impact speed.
    let loose = with(
        "max_impact_velocity_m_s = 3.0",
        "max_impact_velocity_m_s = 0.01",
    )
    .replace("rayleigh_fraction = 0.2", "rayleigh_fraction = 0.99");
    let thrown = loose.replace(
        "velocity_m_s = [0.0, 0.0, -0.1]",
        "velocity_m_s = [0.0, 0.0, -20.0]",
    );
    assert_names(
        &err_of(&thrown),
        &[
            "particles[0].velocity_m_s",
            "speed 20 m/s",
            "max_impact_velocity_m_s = 0.01",
        ],
    );
    let text = loose
        .replace(
            "velocity_m_s = [0.0, 0.0, -0.1]",
            "velocity_m_s = [0.0, 0.0, 0.0]",
        )
        .replace(
            "position_m = [0.005, 0.0, 0.002]",
            "position_m = [0.005, 0.0, 0.004]",
        )
        .replace(
            "velocity_m_s = [0.0, 0.0, 0.001] }",
            "velocity_m_s = [0.0, 0.0, 20.0] }",
        )
        .replace("steps = 20", "steps = 400");
    let msg = run_to_end(&text, "overlap").unwrap_err().to_string();
    assert_names(
        &msg,
        &[
            "overlap",
            "particle 0",
            "wall 0",
            "at step",
            "of the radius",
            "limit",
            "centre (",
        ],
    );
}

#[test]
fn non_finite_state_stops_with_the_particle() {
    let s = Scenario::from_toml_str(BASE).unwrap();
    let mut world = s.build_world().unwrap();
    world.run(2).unwrap();
    world.particles_mut().velocity[3].x = f64::NAN;
    let id = world.particles().id[3];
    let msg = world.step().unwrap_err().to_string();
    assert_names(&msg, &[&format!("particle {id}"), "non-finite", "step 3"]);
}

/// Replacement values a mutation writes over a number.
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
];

/// Mutates one line of BASE: delete it, overwrite its value, add an unknown key or duplicate it.
fn mutate(line: usize, op: usize, pick: usize) -> String {
    mutation::mutate_line(BASE, NASTY, line, op, pick)
}

fn never_panics(text: &str) {
    match Scenario::from_toml_str(text) {
        Ok(s) => {
            // A valid result must build and take a step without panicking either.
            let mut world = s.build_world().expect("a validated scenario builds");
            let _ = world.step();
        }
        Err(e) => assert!(!e.to_string().trim().is_empty()),
    }
}

proptest! {
    // Few cases: each one validates (and possibly builds) a whole scenario.
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn mutated_scenarios_never_panic(line in 0usize..200, op in 0usize..4, pick in 0usize..64) {
        never_panics(&mutate(line, op, pick));
    }

    #[test]
    fn doubly_mutated_scenarios_never_panic(a in 0usize..200, b in 0usize..200, pick in 0usize..64) {
        let once = mutate(a, 1, pick);
        let lines: Vec<&str> = once.lines().collect();
        let k = b % lines.len();
        let twice: String = lines.iter().enumerate()
            .filter(|&(i, _)| i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n");
        never_panics(&twice);
    }

    #[test]
    fn random_text_never_panics(text in "[a-z_=\\[\\]{}\"., 0-9\n-]{0,300}") {
        never_panics(&text);
    }
}

#[test]
fn every_value_of_base_mutated_never_panics() {
    // Exhaustive over lines and nasty values (deterministic complement to the proptests).
    for line in 0..BASE.lines().count() {
        for pick in 0..NASTY.len() {
            never_panics(&mutate(line, 1, pick));
        }
    }
}

/// Positions after `steps` steps of `text`, in stable-id order.
fn positions_after(text: &str, steps: u64) -> Vec<[f64; 3]> {
    let s = Scenario::from_toml_str(text).unwrap();
    let mut world = s.build_world().unwrap();
    world.run(steps).unwrap();
    let p = world.particles();
    let mut rows: Vec<(u64, [f64; 3])> = (0..p.len())
        .map(|k| {
            (
                p.id[k] as u64,
                [p.position[k].x, p.position[k].y, p.position[k].z],
            )
        })
        .collect();
    rows.sort_by_key(|r| r.0);
    rows.into_iter().map(|r| r.1).collect()
}

/// `[[interactions]]` entries choose their own rolling form: naming the form on every pair is
/// bit-identical to naming it once in `[world]`, and differs from the world's default
/// (`constraint`) once the grains have touched; a misspelt form is refused naming the key.
#[test]
fn interactions_choose_their_own_sub_models() {
    let steps = 60_000;
    let per_pair = BASE.replace(
        "rolling_friction = 0.462\n",
        "rolling_friction = 0.462\nrolling_resistance = \"rvd\"\n",
    );
    let per_pair = per_pair.replace(
        "rolling_friction = 0.5\n",
        "rolling_friction = 0.5\nrolling_resistance = \"rvd\"\n",
    );
    let world_wide = with(
        "integrator = \"velocity_verlet\"",
        "integrator = \"velocity_verlet\"\nrolling_resistance = \"rvd\"",
    );
    let by_pair = positions_after(&per_pair, steps);
    assert_eq!(by_pair, positions_after(&world_wide, steps));
    assert_ne!(by_pair, positions_after(BASE, steps));
    let msg = err_of(&BASE.replace(
        "rolling_friction = 0.5\n",
        "rolling_friction = 0.5\nrolling_resistance = \"rvdd\"\n",
    ));
    assert_names(&msg, &["rolling_resistance"]);
}
