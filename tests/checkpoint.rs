//! Checkpoint/restart: a run interrupted and resumed is bit-identical to an uninterrupted one,
//! and a corrupt, truncated or mismatched checkpoint is refused with a clear error
//! (docs/running-long-simulations.md).

use sandfish::engine::record::checkpoint::{self, FORMAT_VERSION, RunProgress};
use sandfish::engine::record::hash::fnv1a_64;
use sandfish::engine::scenario::Scenario;
use sandfish::engine::scenario::runner::{CHECKPOINT_FILE, RunOptions, SERIES_FILE, run_scenario};
use sandfish::engine::world::World;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// A small cohesive bed falling into a box whose side wall slides and whose lid rotates: JKR
/// histories, tangential springs, neighbour rebuilds, slot sorting and moving walls all carry
/// state across the checkpoint.
const BED: &str = r#"
name = "checkpoint_bed"

[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.012, -0.012, -0.002]
domain_max_m = [0.012, 0.012, 0.03]

[time_step]
rayleigh_fraction = 0.3
max_impact_velocity_m_s = 2.0

[run]
steps = 600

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

[[factories]]
material = "soil"
seed = 7
count = 170
velocity_m_s = [0.05, 0.0, -0.3]
region = { kind = "box", min_m = [-0.009, -0.009, 0.0012], max_m = [0.009, 0.009, 0.008] }
size_distribution = { kind = "classes", diameter_m = [0.002, 0.0016], mass_fraction = [0.5, 0.5] }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
motion = { kind = "rotation", angular_velocity_rad_s = [0.0, 0.5, 0.0], pivot_m = [0.0, 0.0, 0.0] }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [-0.01, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
motion = { kind = "translation", velocity_m_s = [0.01, 0.0, 0.0] }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.01, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, -0.01, 0.0]
normal = [0.0, 1.0, 0.0]

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.01, 0.0]
normal = [0.0, -1.0, 0.0]

[output]
series_interval_s = 2.0e-5
checkpoint_interval_s = 2.0e-4
"#;

fn bed() -> Scenario {
    Scenario::from_toml_str(BED).expect("the test bed is a valid scenario")
}

/// Every f64 of the observable state, as bits, with the particle ids and counters.
fn state_bits(world: &World) -> Vec<u64> {
    let p = world.particles();
    let mut bits = vec![world.step_count(), world.time().to_bits()];
    for s in 0..p.len() {
        bits.push(u64::from(p.id[s]));
        for v in [
            p.position[s],
            p.velocity[s],
            p.angular_velocity[s],
            p.force[s],
            p.torque[s],
        ] {
            bits.extend(v.iter().map(|c| c.to_bits()));
        }
    }
    for w in world.walls() {
        bits.extend(w.force.iter().chain(w.torque.iter()).map(|c| c.to_bits()));
    }
    bits.push(world.particle_contact_count() as u64);
    bits.push(world.wall_contact_count() as u64);
    bits.push(world.neighbour_builds());
    bits
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sandfish-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn resumed_world_is_bit_identical_to_uninterrupted() {
    let scenario = bed();
    let n = 600;
    let mut straight = scenario.build_world().unwrap();
    straight.run(n).unwrap();

    let mut first = scenario.build_world().unwrap();
    first.run(n / 2).unwrap();
    let builds_at_checkpoint = first.neighbour_builds();
    let bytes = checkpoint::encode(scenario.hash(), &first, &RunProgress::default()).unwrap();
    drop(first);
    let mut resumed = checkpoint::decode("mem", &bytes, scenario.hash())
        .unwrap()
        .world;
    resumed.run(n - n / 2).unwrap();

    // The second half must exercise what the checkpoint has to carry: rebuilds (list
    // reference positions), contacts in force (histories) and moving walls.
    assert!(resumed.neighbour_builds() > builds_at_checkpoint + 1);
    assert!(resumed.particle_contact_count() > 0);
    assert!(resumed.wall_contact_count() > 0);
    // Same input, same bits: no tolerance.
    assert_eq!(state_bits(&resumed), state_bits(&straight));
    // The test can tell a lossy restore: recomputing the last step's forces instead of
    // restoring them (velocity Verlet's first half-kick reuses them, and they were evaluated
    // with half-step velocities) changes the trajectory.
    let mut lossy = checkpoint::decode("mem", &bytes, scenario.hash())
        .unwrap()
        .world;
    lossy.particles_mut();
    lossy.run(n - n / 2).unwrap();
    assert_ne!(state_bits(&lossy), state_bits(&straight));
    // And the complete state (lists, contact store, free list, wall poses) encodes the same.
    assert_eq!(
        checkpoint::encode(scenario.hash(), &resumed, &RunProgress::default()).unwrap(),
        checkpoint::encode(scenario.hash(), &straight, &RunProgress::default()).unwrap()
    );
}

/// Mesh walls carry their pose, deformation time and per-vertex velocities: a lifting cylinder
/// around a fill and the sandfish body's travelling wave next to it.
const MESHES: &str = r#"
name = "checkpoint_meshes"

[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.2, -0.1, -0.01]
domain_max_m = [0.1, 0.1, 0.1]

[time_step]
rayleigh_fraction = 0.3
max_impact_velocity_m_s = 2.0

[run]
steps = 400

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

[[interactions]]
materials = ["soil", "steel"]
restitution = 0.355
static_friction = 0.7
rolling_friction = 0.5

[[factories]]
material = "soil"
seed = 11
count = 150
velocity_m_s = [0.3, 0.2, -0.2]
region = { kind = "cylinder", base_center_m = [0.0, 0.0, 0.0015], radius_m = 0.0235, height_m = 0.02 }
size_distribution = { kind = "constant", diameter_m = 0.003 }

[[factories]]
material = "soil"
seed = 12
count = 60
velocity_m_s = [0.0, 0.0, -1.5]
region = { kind = "box", min_m = [-0.1, -0.02, 0.02], max_m = [-0.04, 0.02, 0.026] }
size_distribution = { kind = "constant", diameter_m = 0.003 }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[geometry]]
kind = "cylinder"
material = "steel"
motion = { kind = "translation", velocity_m_s = [0.0, 0.0, 0.05] }

[[geometry]]
kind = "sandfish_body"
material = "steel"
placement = { offset_m = [-0.03, 0.0, 0.012] }
motion = { kind = "travelling_wave", amplitude_m = 0.03, wavelength_m = 0.12, wave_speed_m_s = 0.5, advance_speed_m_s = 0.1 }
"#;

#[test]
fn resumed_mesh_walls_are_bit_identical() {
    let scenario = Scenario::from_toml_str(MESHES).unwrap();
    let n = 400;
    let mut straight = scenario.build_world().unwrap();
    straight.run(n).unwrap();
    let mut first = scenario.build_world().unwrap();
    first.run(n / 2).unwrap();
    let bytes = checkpoint::encode(scenario.hash(), &first, &RunProgress::default()).unwrap();
    let mut resumed = checkpoint::decode("mem", &bytes, scenario.hash())
        .unwrap()
        .world;
    // Particles press on both mesh walls during the resumed half (not only on the floor).
    let mut touched = [false; 2];
    for _ in 0..n - n / 2 {
        resumed.step().unwrap();
        for (t, w) in touched.iter_mut().zip(&resumed.walls()[1..]) {
            *t |= w.force.norm() > 0.0;
        }
    }
    assert_eq!(touched, [true, true]);
    assert_eq!(state_bits(&resumed), state_bits(&straight));
    assert_eq!(
        checkpoint::encode(scenario.hash(), &resumed, &RunProgress::default()).unwrap(),
        checkpoint::encode(scenario.hash(), &straight, &RunProgress::default()).unwrap()
    );
}

#[test]
fn interrupted_run_resumes_to_identical_outputs() {
    let scenario = bed();
    let never = AtomicBool::new(false);
    let whole = scratch_dir("whole");
    let options = |dir: &PathBuf, resume: bool, stop: Option<u64>| RunOptions {
        out_dir: dir.clone(),
        resume,
        stop_at_step: stop,
    };
    run_scenario(&scenario, &options(&whole, false, None), &never).unwrap();

    // An interrupt (as Ctrl-C sets it) at the first step, then a stop in the middle, then the rest.
    let parts = scratch_dir("parts");
    let ctrl_c = AtomicBool::new(true);
    let o = run_scenario(&scenario, &options(&parts, false, None), &ctrl_c).unwrap();
    assert!(o.interrupted);
    assert_eq!(o.final_step, 1);
    let o = run_scenario(&scenario, &options(&parts, true, Some(250)), &never).unwrap();
    assert_eq!((o.final_step, o.steps_taken), (250, 249));
    // A crash after the checkpoint: rows beyond it in series.csv are dropped on resume.
    let series = parts.join(SERIES_FILE);
    let mut text = std::fs::read_to_string(&series).unwrap();
    text.push_str("999,garbage\n");
    std::fs::write(&series, text).unwrap();
    let o = run_scenario(&scenario, &options(&parts, true, None), &never).unwrap();
    assert_eq!(o.final_step, scenario.steps());

    for file in [SERIES_FILE, CHECKPOINT_FILE] {
        let a = std::fs::read(whole.join(file)).unwrap();
        let b = std::fs::read(parts.join(file)).unwrap();
        assert!(
            a == b,
            "{file} differs between the straight and the resumed run"
        );
    }
    assert!(!parts.join(format!("{SERIES_FILE}.tmp")).exists());
    let rows = std::fs::read_to_string(whole.join(SERIES_FILE))
        .unwrap()
        .lines()
        .count();
    // 600 steps, a row every 2e-5 s: the interval rounds to a whole number of steps.
    let every = scenario.output_steps().series.unwrap();
    assert_eq!(rows as u64, 1 + scenario.steps() / every);
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&parts);
}

fn valid_bytes(scenario: &Scenario) -> Vec<u8> {
    let mut world = scenario.build_world().unwrap();
    world.run(5).unwrap();
    checkpoint::encode(scenario.hash(), &world, &RunProgress::default()).unwrap()
}

fn refusal(bytes: &[u8], hash: u64) -> String {
    match checkpoint::decode("ckpt", bytes, hash) {
        Ok(_) => panic!("a damaged checkpoint was accepted"),
        Err(e) => e.to_string(),
    }
}

/// Rewrites the trailing checksum so that only the deliberate change is wrong.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = fnv1a_64(&bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn corrupt_checkpoint_is_refused() {
    let scenario = bed();
    let mut bytes = valid_bytes(&scenario);
    let k = bytes.len() / 2;
    bytes[k] ^= 0x10;
    let msg = refusal(&bytes, scenario.hash());
    assert!(msg.contains("corrupt") && msg.contains("checksum"), "{msg}");
}

#[test]
fn truncated_checkpoint_is_refused() {
    let scenario = bed();
    let bytes = valid_bytes(&scenario);
    for keep in [0, 7, 40, bytes.len() / 3, bytes.len() - 1] {
        let msg = refusal(&bytes[..keep], scenario.hash());
        assert!(
            msg.contains("truncated") || msg.contains("not a sandfish checkpoint"),
            "{keep} bytes: {msg}"
        );
    }
}

#[test]
fn other_version_is_refused() {
    let scenario = bed();
    let mut bytes = valid_bytes(&scenario);
    bytes[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    reseal(&mut bytes);
    let msg = refusal(&bytes, scenario.hash());
    assert!(msg.contains("version"), "{msg}");
}

#[test]
fn other_scenario_is_refused() {
    let scenario = bed();
    let bytes = valid_bytes(&scenario);
    let changed = Scenario::from_toml_str(&BED.replace("seed = 7", "seed = 8")).unwrap();
    assert_ne!(changed.hash(), scenario.hash());
    let msg = refusal(&bytes, changed.hash());
    assert!(msg.contains("different scenario"), "{msg}");
    // The run length is not part of the hash: a finished run can be extended.
    let longer = Scenario::from_toml_str(&BED.replace("steps = 600", "steps = 900")).unwrap();
    assert_eq!(longer.hash(), scenario.hash());
}

#[test]
fn other_layout_is_refused() {
    // A build whose state types changed without a version bump: same bytes, another layout
    // fingerprint in the header (bytes 20..28).
    let scenario = bed();
    let mut bytes = valid_bytes(&scenario);
    bytes[20] ^= 1;
    reseal(&mut bytes);
    let msg = refusal(&bytes, scenario.hash());
    assert!(msg.contains("layout"), "{msg}");
}

#[test]
fn not_a_checkpoint_is_refused() {
    let msg = refusal(b"name = \"a scenario, not a checkpoint\"\n...........", 0);
    assert!(msg.contains("not a sandfish checkpoint"), "{msg}");
}

#[test]
fn resume_without_checkpoint_is_an_error() {
    let dir = scratch_dir("nockpt");
    let options = RunOptions {
        out_dir: dir.clone(),
        resume: true,
        stop_at_step: None,
    };
    let err = run_scenario(&bed(), &options, &AtomicBool::new(false)).unwrap_err();
    assert!(err.to_string().contains(CHECKPOINT_FILE), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn removing_particles_keeps_the_other_contacts_exactly() {
    let scenario = bed();
    let mut world = scenario.build_world().unwrap();
    world.run(600).unwrap();
    let contacts = |w: &World| {
        let mut v = Vec::new();
        w.for_each_particle_contact(|i, j, c| {
            let t = c.history.tangential_displacement;
            v.push((
                i,
                j,
                [t.x.to_bits(), t.y.to_bits(), t.z.to_bits()],
                c.history.jkr_bonded,
            ));
        });
        v.sort();
        v
    };
    let before = contacts(&world);
    // Remove the particle with the most contacts: the hardest case for the contact store.
    let mut degree = std::collections::BTreeMap::new();
    for &(i, j, _, _) in &before {
        *degree.entry(i).or_insert(0) += 1;
        *degree.entry(j).or_insert(0) += 1;
    }
    let (&victim, &n_victim) = degree.iter().max_by_key(|&(id, d)| (*d, *id)).unwrap();
    assert!(
        n_victim >= 2,
        "max contacts per particle {n_victim} of {}",
        before.len()
    );
    let removed = world.remove_particles(|p, s| p.id[s] == victim);
    assert_eq!(removed, vec![victim]);
    assert_eq!(world.particles().slot_of(victim), None);
    let expected: Vec<_> = before
        .iter()
        .filter(|&&(i, j, _, _)| i != victim && j != victim)
        .cloned()
        .collect();
    assert_eq!(contacts(&world), expected);
    world.run(10).unwrap();
    // Ids are never reused: the next particle gets the number of particles ever added.
    let n_ever = scenario.spheres().len() as u32;
    let spec = sandfish::engine::particles::SphereSpec::at_rest(
        nalgebra::Vector3::new(0.0, 0.0, 0.02),
        0.0008,
        0,
    );
    assert_eq!(world.add_sphere(&spec).unwrap(), n_ever);
    world.run(10).unwrap();
}
