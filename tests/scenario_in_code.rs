//! Scenarios built in code: a `ScenarioFile` given to `Scenario::new` is validated exactly like
//! the file it describes, and a scenario written out with `to_toml_string` reads back to the
//! same file, hash and run (docs/scenario-format.md, "Scenarios built in code").

use sandfish::engine::record::checkpoint::{self, RunProgress};
use sandfish::engine::scenario::Scenario;
use sandfish::engine::scenario::schema::{
    CohesionName, GuardSection, InteractionEntry, MaterialEntry, OutputSection, ParticleEntry,
    RunSection, ScenarioFile, TimeStepSection, WorldSection,
};
use sandfish::engine::world::World;
use std::path::Path;

/// `validation/scenarios/hertz_two_spheres.toml` written as Rust values.
fn hertz_two_spheres_in_code() -> ScenarioFile {
    let sphere = |x: f64, v: f64| ParticleEntry {
        material: "steel".into(),
        radius_m: 0.01,
        position_m: [x, 0.0, 0.0],
        velocity_m_s: [v, 0.0, 0.0],
        angular_velocity_rad_s: [0.0; 3],
        fixed: false,
    };
    ScenarioFile {
        name: "hertz_two_spheres".into(),
        description: "Two 10 mm steel spheres meet head-on at 1 m/s relative speed, e = 1 (no \
                      damping)."
            .into(),
        world: WorldSection {
            gravity_m_s2: [0.0; 3],
            domain_min_m: [-0.05; 3],
            domain_max_m: [0.05; 3],
            ..WorldSection::default()
        },
        time_step: TimeStepSection {
            rayleigh_fraction: Some(0.1),
            ..TimeStepSection::default()
        },
        run: RunSection {
            duration_s: Some(2.0e-4),
            steps: None,
        },
        materials: vec![MaterialEntry {
            name: "steel".into(),
            shear_modulus_pa: 79.0e9,
            poisson_ratio: 0.3,
            density_kg_m3: 7850.0,
        }],
        interactions: vec![InteractionEntry {
            materials: ["steel".into(), "steel".into()],
            restitution: 1.0,
            static_friction: 0.0,
            rolling_friction: 0.0,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionName::None,
            rolling_resistance: None,
            twisting_resistance: None,
            jkr_friction_load: None,
        }],
        particles: vec![sphere(-0.01001, 0.5), sphere(0.01001, -0.5)],
        factories: Vec::new(),
        geometry: Vec::new(),
        outflow: None,
        guards: GuardSection::default(),
        output: OutputSection {
            series_interval_s: Some(2.0e-6),
            ..OutputSection::default()
        },
    }
}

#[test]
fn a_scenario_built_in_code_validates_like_its_file() {
    let from_file =
        Scenario::from_file(Path::new("validation/scenarios/hertz_two_spheres.toml")).unwrap();
    let in_code = Scenario::new(hertz_two_spheres_in_code(), Path::new("."), "in code").unwrap();
    assert_eq!(in_code.file(), from_file.file());
    assert_eq!(in_code.hash(), from_file.hash());
    assert_eq!(in_code.summary(), from_file.summary());
    let mut bad = hertz_two_spheres_in_code();
    bad.materials[0].poisson_ratio = 0.5;
    let from_code = Scenario::new(bad.clone(), Path::new("."), "in code")
        .unwrap_err()
        .to_string();
    let from_text = Scenario::from_toml_str(&bad.to_toml_string().unwrap())
        .unwrap_err()
        .to_string();
    assert_eq!(from_code, from_text);
    assert!(
        from_code.contains("`materials[0].poisson_ratio`: 0.5"),
        "{from_code}"
    );
}

#[test]
fn a_scenario_written_as_toml_reads_back_to_the_same_run() {
    let path = Path::new("validation/scenarios/settled_soil_box.toml");
    let original = Scenario::from_file(path).unwrap();
    let text = original.file().to_toml_string().unwrap();
    let again = Scenario::parse(&text, path.parent().unwrap(), "written").unwrap();
    assert_eq!(again.file(), original.file());
    assert_eq!(again.hash(), original.hash());
    let mut a = original.build_world().unwrap();
    let mut b = again.build_world().unwrap();
    a.run(200).unwrap();
    b.run(200).unwrap();
    assert_eq!(a.step_count(), 200);
    // The encoded state holds every f64 of the world bit for bit.
    let state =
        |w: &World| checkpoint::encode(original.hash(), w, &RunProgress::default()).unwrap();
    assert!(state(&a) == state(&b), "the first 200 steps differ");
}

#[test]
fn every_shipped_scenario_written_as_toml_reads_back_equal() {
    let dir = Path::new("validation/scenarios");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "{files:?}");
    for path in files {
        let original = Scenario::from_file(&path).unwrap();
        let text = original.file().to_toml_string().unwrap();
        let again = Scenario::parse(&text, dir, "written").unwrap();
        assert_eq!(again.file(), original.file(), "{}", path.display());
        assert_eq!(again.hash(), original.hash(), "{}", path.display());
    }
}
