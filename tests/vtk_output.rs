//! ParaView output of `sandfish run` (docs/paraview.md): binary `.vtu` snapshots with a `.pvd`
//! time index, wall meshes at their current placement, angular velocity and contact counts per
//! particle; the default legacy files keep their layout; the pile file and the snapshots are
//! read back by `repose-angle`. The XML is checked structurally: header attributes, the
//! appended blocks' byte counts and offsets, and every value against the world's state.

use nalgebra::Vector3;
use sandfish::engine::record::vtk::{DataArray, particles_vtk};
use sandfish::engine::record::vtk_read::read_particle_points;
use sandfish::engine::record::vtu::particles_vtu;
use sandfish::engine::scenario::Scenario;
use sandfish::engine::scenario::runner::{PILE_FILE, RunOptions, run_scenario};
use sandfish::engine::world::World;
use sandfish::study::analysis::repose_angle::{parse_pile_csv, pile_csv, synthetic_cone_pile};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;

/// Spheres falling into the repose cylinder (a mesh, lifted at 0.5 m/s) on a floor plane:
/// 200 steps, a snapshot every 50.
const TUBE: &str = r#"
name = "vtk_tube"

[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.04, -0.04, -0.01]
domain_max_m = [0.04, 0.04, 0.12]

[time_step]
seconds = 1.0e-5

[run]
steps = 200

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
seed = 3
count = 120
velocity_m_s = [0.0, 0.0, -1.5]
region = { kind = "cylinder", base_center_m = [0.0, 0.0, 0.0015], radius_m = 0.02, height_m = 0.012 }
size_distribution = { kind = "constant", diameter_m = 0.003 }

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[geometry]]
kind = "cylinder"
material = "steel"
motion = { kind = "translation", velocity_m_s = [0.0, 0.0, 0.5] }

[output]
vtk_interval_s = 5.0e-4
"#;

fn scenario(format: Option<&str>) -> Scenario {
    let text = match format {
        Some(f) => TUBE.replace("[output]\n", &format!("[output]\nvtk_format = \"{f}\"\n")),
        None => TUBE.to_string(),
    };
    Scenario::from_toml_str(&text).expect("the tube is a valid scenario")
}

fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sandfish-vtk-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run(s: &Scenario, dir: &Path, stop: Option<u64>, resume: bool) {
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        resume,
        stop_at_step: stop,
    };
    run_scenario(s, &options, &AtomicBool::new(false)).expect("the tube runs");
}

/// The world of `s` after `steps` steps (the run is deterministic, so this is the run's state).
fn world_after(s: &Scenario, steps: u64) -> World {
    let mut w = s.build_world().unwrap();
    w.run(steps).unwrap();
    w
}

/// A parsed `.vtu`: the XML head and, by array name, (type, components, values as bits).
struct Vtu {
    head: String,
    arrays: Vec<(String, String, usize, Vec<u64>)>,
}

impl Vtu {
    /// Parses the head and follows each array's offset into the raw appended block, checking
    /// that each block's UInt64 byte count matches and that the blocks tile the data exactly.
    fn parse(bytes: &[u8]) -> Vtu {
        let marker = b"<AppendedData encoding=\"raw\">\n_";
        let at = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .expect("raw appended data");
        let head = String::from_utf8(bytes[..at].to_vec()).unwrap();
        let data = &bytes[at + marker.len()..];
        let tail = b"\n</AppendedData>\n</VTKFile>\n";
        assert!(bytes.ends_with(tail));
        let data = &data[..data.len() - tail.len()];
        assert!(head.starts_with(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
             byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        ));
        let attr = |tag: &str, name: &str| -> String {
            let key = format!(" {name}=\"");
            let s = tag.find(&key).unwrap() + key.len();
            tag[s..s + tag[s..].find('"').unwrap()].to_string()
        };
        let mut arrays = Vec::new();
        let mut expected_offset = 0;
        for tag in head.split("<DataArray").skip(1) {
            let offset: usize = attr(tag, "offset").parse().unwrap();
            assert_eq!(offset, expected_offset, "blocks follow each other");
            assert_eq!(attr(tag, "format"), "appended");
            let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
            let body = &data[offset + 8..offset + 8 + len];
            expected_offset = offset + 8 + len;
            let values = if attr(tag, "type") == "UInt8" {
                body.iter().map(|&b| u64::from(b)).collect()
            } else {
                body.chunks_exact(8)
                    .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
                    .collect()
            };
            arrays.push((
                attr(tag, "Name"),
                attr(tag, "type"),
                attr(tag, "NumberOfComponents").parse().unwrap(),
                values,
            ));
        }
        assert_eq!(
            expected_offset,
            data.len(),
            "no bytes beyond the last block"
        );
        Vtu { head, arrays }
    }

    fn array(&self, name: &str) -> (&str, usize, &[u64]) {
        let a = self
            .arrays
            .iter()
            .find(|a| a.0 == name)
            .unwrap_or_else(|| panic!("array {name}"));
        (&a.1, a.2, &a.3)
    }

    fn f64s(&self, name: &str, components: usize) -> Vec<u64> {
        let (ty, c, v) = self.array(name);
        assert_eq!((ty, c), ("Float64", components), "{name}");
        v.to_vec()
    }
}

fn bits3(v: &[Vector3<f64>]) -> Vec<u64> {
    v.iter()
        .flat_map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect()
}

fn bits(v: impl IntoIterator<Item = f64>) -> Vec<u64> {
    v.into_iter().map(f64::to_bits).collect()
}

/// (time, file) of each `DataSet` of a `.pvd`.
fn pvd_entries(text: &str) -> Vec<(f64, String)> {
    text.lines()
        .filter(|l| l.starts_with("<DataSet "))
        .map(|l| {
            let t = l.split("timestep=\"").nth(1).unwrap().split('"').next();
            let f = l.split("file=\"").nth(1).unwrap().split('"').next();
            (t.unwrap().parse().unwrap(), f.unwrap().to_string())
        })
        .collect()
}

#[test]
fn binary_snapshots_hold_the_state_with_times_walls_spins_and_contacts() {
    let s = scenario(Some("binary"));
    let dir = scratch_dir("binary");
    run(&s, &dir, None, false);
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
    let entries = pvd_entries(&pvd);
    assert_eq!(entries.len(), 4, "{pvd}");
    for (k, (time, file)) in entries.iter().enumerate() {
        let world = world_after(&s, 50 * (k as u64 + 1));
        assert_eq!(time.to_bits(), world.time().to_bits(), "frame {k}");
        assert_eq!(file, &format!("particles_{k:06}.vtu"));
        let vtu = Vtu::parse(&std::fs::read(dir.join(file)).unwrap());
        let p = world.particles();
        let n = p.len();
        assert!(vtu.head.contains(&format!(
            "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
        )));
        let (ty, _, types) = vtu.array("types");
        assert_eq!(ty, "UInt8");
        assert_eq!(types, vec![1; n], "vertex cells");
        assert_eq!(vtu.f64s("TimeValue", 1), [time.to_bits()]);
        assert_eq!(vtu.f64s("Points", 3), bits3(&p.position));
        assert_eq!(vtu.f64s("radius_m", 1), bits(p.radius.iter().copied()));
        assert_eq!(vtu.f64s("velocity_m_s", 3), bits3(&p.velocity));
        assert_eq!(vtu.f64s("force_n", 3), bits3(&p.force));
        assert_eq!(
            vtu.f64s("angular_velocity_rad_s", 3),
            bits3(&p.angular_velocity)
        );
        let counts = world.contact_counts();
        assert_eq!(
            vtu.f64s("contact_count", 1),
            bits(counts.iter().map(|&c| f64::from(c)))
        );
        let total: u32 = counts.iter().sum();
        assert_eq!(
            total as usize,
            2 * world.particle_contact_count() + world.wall_contact_count()
        );
        if k == 3 {
            assert!(world.particle_contact_count() > 0 && world.wall_contact_count() > 0);
        }
        let (ty, _, offsets) = vtu.array("offsets");
        assert_eq!(ty, "Int64");
        assert_eq!(offsets.last().copied(), Some(n as u64));
        // The walls' file of the same frame: the floor's square (2 triangles), then the
        // cylinder's triangles where the lifted tube stands now.
        let walls = Vtu::parse(&std::fs::read(dir.join(format!("walls_{k:06}.vtu"))).unwrap());
        let sandfish::engine::walls::WallShape::Mesh(tube) = &world.walls()[1].shape else {
            panic!("the cylinder is a mesh");
        };
        let points = walls.f64s("Points", 3);
        assert_eq!(points[12..], bits3(tube.mesh().vertices()));
        let (_, _, types) = walls.array("types");
        assert!(types.iter().all(|&t| t == 5), "triangle cells");
        let wall = walls.f64s("wall", 1);
        assert_eq!(wall.len(), 2 + tube.mesh().triangles().len());
        assert_eq!(wall[..3], bits([0.0, 0.0, 1.0]));
    }
    // The tube moved up by v·t between the first and last frame.
    let first = Vtu::parse(&std::fs::read(dir.join("walls_000000.vtu")).unwrap());
    let last = Vtu::parse(&std::fs::read(dir.join("walls_000003.vtu")).unwrap());
    let dz =
        f64::from_bits(last.f64s("Points", 3)[14]) - f64::from_bits(first.f64s("Points", 3)[14]);
    assert!((dz - 0.5 * 150.0 * 1.0e-5).abs() < 1e-12, "{dz}");
    let walls_pvd = std::fs::read_to_string(dir.join("walls.pvd")).unwrap();
    let wall_times: Vec<f64> = pvd_entries(&walls_pvd).iter().map(|e| e.0).collect();
    let times: Vec<f64> = entries.iter().map(|e| e.0).collect();
    assert_eq!(wall_times, times);
    assert!(!dir.join("particles_000000.vtk").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn default_snapshots_are_the_legacy_files_with_a_time_index() {
    let s = scenario(None);
    let dir = scratch_dir("ascii");
    run(&s, &dir, None, false);
    let world = world_after(&s, 100);
    let p = world.particles();
    let ids: Vec<f64> = p.id.iter().map(|&i| f64::from(i)).collect();
    // Byte for byte the legacy layout: title, radius_m, id, velocity_m_s, force_n.
    let expected = particles_vtk(
        &format!("sandfish step 100 t = {} s", world.time()),
        &p.position,
        &p.radius,
        &[
            DataArray::Scalars("id", &ids),
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
        ],
    )
    .unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("particles_000001.vtk")).unwrap(),
        expected
    );
    let series = std::fs::read_to_string(dir.join("particles.vtk.series")).unwrap();
    assert!(series.starts_with("{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n"));
    assert!(series.contains(&format!(
        "{{ \"name\": \"particles_000001.vtk\", \"time\": {} }}",
        world.time()
    )));
    let walls = std::fs::read_to_string(dir.join("walls_000001.vtk")).unwrap();
    assert!(walls.contains("\nPOLYGONS ") && walls.contains("SCALARS wall double 1"));
    assert!(dir.join("walls.vtk.series").exists());
    assert!(!dir.join("particles.pvd").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resumed_run_writes_the_same_snapshots_and_index() {
    let s = scenario(Some("binary"));
    let (straight, staged) = (scratch_dir("straight"), scratch_dir("staged"));
    run(&s, &straight, None, false);
    run(&s, &staged, Some(120), false);
    run(&s, &staged, None, true);
    for file in [
        "particles.pvd",
        "walls.pvd",
        "particles_000003.vtu",
        "walls_000003.vtu",
        PILE_FILE,
    ] {
        assert_eq!(
            std::fs::read(straight.join(file)).unwrap(),
            std::fs::read(staged.join(file)).unwrap(),
            "{file}"
        );
    }
    std::fs::remove_dir_all(&straight).unwrap();
    std::fs::remove_dir_all(&staged).unwrap();
}

#[test]
fn misspelt_vtk_format_is_refused_by_key() {
    let text = TUBE.replace("[output]\n", "[output]\nvtk_format = \"bin\"\n");
    let msg = Scenario::from_toml_str(&text).unwrap_err().to_string();
    assert!(msg.contains("vtk_format"), "{msg}");
    assert!(msg.contains("ascii") && msg.contains("binary"), "{msg}");
}

#[test]
fn the_pile_file_holds_the_final_particles() {
    let s = scenario(None);
    let dir = scratch_dir("pile");
    run(&s, &dir, None, false);
    let text = std::fs::read_to_string(dir.join(PILE_FILE)).unwrap();
    let pile = parse_pile_csv("pile.csv", &text).unwrap();
    let world = world_after(&s, 200);
    let p = world.particles();
    let read: Vec<Vector3<f64>> = pile.iter().map(|q| q.position_m).collect();
    assert_eq!(bits3(&read), bits3(&p.position));
    let radii: Vec<f64> = pile.iter().map(|q| q.radius_m).collect();
    assert_eq!(radii, p.radius);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `repose-angle` measures a pile CSV, a legacy `.vtk` and a binary `.vtu` of the same spheres
/// and prints the same result for each; snapshots without radii are refused by name.
#[test]
fn repose_angle_reads_pile_csv_and_both_snapshot_formats() {
    let dir = scratch_dir("repose");
    std::fs::create_dir_all(&dir).unwrap();
    let pile = synthetic_cone_pile(40.0, 0.03, (0.0, 0.0), 5).unwrap();
    let pos: Vec<Vector3<f64>> = pile.iter().map(|p| p.position_m).collect();
    let radii: Vec<f64> = pile.iter().map(|p| p.radius_m).collect();
    let spin = vec![Vector3::new(1.0, 2.0, 3.0); pos.len()];
    let files = [
        ("pile.csv", pile_csv(&pile).into_bytes()),
        (
            "pile.vtk",
            particles_vtk("t", &pos, &radii, &[DataArray::Vectors("w", &spin)])
                .unwrap()
                .into_bytes(),
        ),
        (
            "pile.vtu",
            particles_vtu(0.5, &pos, &radii, &[DataArray::Vectors("w", &spin)]).unwrap(),
        ),
    ];
    let mut outputs = Vec::new();
    for (name, bytes) in &files {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
            .args(["repose-angle".as_ref(), path.as_os_str()])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{name}: {stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // Everything after the first line (which names the file) must agree.
        outputs.push(stdout.lines().skip(1).collect::<Vec<_>>().join("\n"));
        let back = read_particle_points(&path);
        if name.ends_with(".csv") {
            assert!(back.is_err(), "a CSV is not a snapshot");
        } else {
            let back = back.unwrap();
            assert_eq!(bits3(&back.positions), bits3(&pos), "{name}");
            assert_eq!(back.radii_m, radii, "{name}");
        }
    }
    assert!(outputs[0].contains("°"), "{}", outputs[0]);
    assert_eq!(outputs[0], outputs[1]);
    assert_eq!(outputs[0], outputs[2]);
    let no_radius = dir.join("bare.vtk");
    std::fs::write(
        &no_radius,
        particles_vtk("t", &pos, &radii, &[])
            .unwrap()
            .replace("radius_m", "r"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(["repose-angle".as_ref(), no_radius.as_os_str()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("bare.vtk") && stderr.contains("radius_m"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scenario that does not name `vtk_format` keeps the hash it had before the key existed
/// (0x80cf35901e6b923b, computed by the binary without the key), so its checkpoints resume;
/// naming the default gives the same hash, naming `binary` another.
#[test]
fn the_default_format_leaves_the_scenario_hash_unchanged() {
    assert_eq!(scenario(None).hash(), 0x80cf_3590_1e6b_923b);
    assert_eq!(scenario(Some("ascii")).hash(), scenario(None).hash());
    assert_ne!(scenario(Some("binary")).hash(), scenario(None).hash());
}

/// `sandfish run` on a scenario whose spheres are a fixed 40° cone writes a `pile.csv` and
/// snapshots that `sandfish repose-angle` measures exactly as the cone's own pile file.
#[test]
fn repose_angle_measures_what_run_writes() {
    let dir = scratch_dir("run-pile");
    std::fs::create_dir_all(&dir).unwrap();
    let pile = synthetic_cone_pile(40.0, 0.03, (0.0, 0.0), 9).unwrap();
    let mut toml = String::from(
        "name = \"cone\"\n[world]\ngravity_m_s2 = [0.0, 0.0, 0.0]\n\
         domain_min_m = [-0.05, -0.05, -0.01]\ndomain_max_m = [0.05, 0.05, 0.05]\n\
         [time_step]\nseconds = 1.0e-6\n[run]\nsteps = 10\n\
         [[materials]]\nname = \"soil\"\nshear_modulus_pa = 20.0e6\npoisson_ratio = 0.4\n\
         density_kg_m3 = 2100.0\n[[interactions]]\nmaterials = [\"soil\", \"soil\"]\n\
         restitution = 0.2\nstatic_friction = 0.5\nrolling_friction = 0.1\n\
         [output]\nvtk_interval_s = 5.0e-6\n",
    );
    for p in &pile {
        let x = p.position_m;
        toml.push_str(&format!(
            "[[particles]]\nmaterial = \"soil\"\nradius_m = {:e}\nposition_m = [{:e}, {:e}, {:e}]\nfixed = true\n",
            p.radius_m, x.x, x.y, x.z
        ));
    }
    let scenario = dir.join("cone.toml");
    std::fs::write(&scenario, toml).unwrap();
    let csv = dir.join("cone.csv");
    std::fs::write(&csv, pile_csv(&pile)).unwrap();
    let sandfish = |args: &[&std::ffi::OsStr]| {
        let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
            .args(args)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(
            out.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&out.stderr)
        );
        stdout.lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    let out = dir.join("out");
    sandfish(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    let expected = sandfish(&["repose-angle".as_ref(), csv.as_os_str()]);
    assert!(expected.contains("Angle of repose"), "{expected}");
    for file in [PILE_FILE, "particles_000001.vtk"] {
        let path = out.join(file);
        assert_eq!(
            sandfish(&["repose-angle".as_ref(), path.as_os_str()]),
            expected,
            "{file}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
