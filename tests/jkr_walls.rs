//! A cohesive sphere meets an analytic plane and a triangle-mesh plate of the same steel: the
//! two walls must give the same JKR attraction, pull-off, damping and rebound (both JKR laws),
//! since a mesh face is a plane to a sphere over its interior (docs/jkr.md; the wall contact
//! path of `engine::world::interaction`). A wall law that skipped the attraction, the damping
//! or the hysteretic bond for one wall kind fails here.

#[path = "support/table9_materials.rs"]
mod table9_materials;
use table9_materials::SOIL_AND_STEEL;

use sandfish::engine::scenario::Scenario;
use sandfish::engine::world::World;

/// A 2 mm soil sphere released 5 µm above the wall at 0.2 m/s towards it, no gravity.
fn world(cohesion: &str, wall: &str) -> World {
    let text = format!(
        r#"
name = "jkr_wall"

[world]
gravity_m_s2 = [0.0, 0.0, 0.0]
domain_min_m = [-0.02, -0.02, -0.01]
domain_max_m = [0.02, 0.02, 0.02]

[time_step]
rayleigh_fraction = 0.05
max_impact_velocity_m_s = 1.0

[run]
steps = 1

{SOIL_AND_STEEL}

[[interactions]]
materials = ["soil", "soil"]
restitution = 0.5
static_friction = 0.5
rolling_friction = 0.1

[[interactions]]
materials = ["soil", "steel"]
restitution = 0.5
static_friction = 0.5
rolling_friction = 0.1
surface_energy_j_m2 = 0.5
cohesion = "{cohesion}"

[[particles]]
material = "soil"
radius_m = 0.002
position_m = [0.001, 0.0005, 0.002005]
velocity_m_s = [0.0, 0.0, -0.2]

{wall}
"#
    );
    Scenario::from_toml_str(&text)
        .unwrap()
        .build_world()
        .unwrap()
}

const PLANE: &str = r#"
[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;

/// A 20 mm square of two triangles at z = 0, facing +z; the sphere meets the inside of a face.
const PLATE: &str = r#"
[[geometry]]
kind = "mesh"
material = "steel"
vertices_m = [[-0.01, -0.01, 0.0], [0.01, -0.01, 0.0], [0.01, 0.01, 0.0], [-0.01, 0.01, 0.0]]
triangles = [[0, 1, 2], [0, 2, 3]]
"#;

/// The normal force on the wall each step and the sphere's final height and speed, over the
/// approach, the cohesive contact, the pull-off and the flight away.
struct Trace {
    force_z: Vec<f64>,
    final_z: f64,
    final_vz: f64,
}

fn trace(cohesion: &str, wall: &str) -> Trace {
    let mut w = world(cohesion, wall);
    let mut force_z = Vec::new();
    // The gap closes in 25 µs; the contact lasts about 0.1 ms; 1 ms covers both and the flight.
    let steps = (1e-3 / w.time_step()).ceil() as u64;
    for _ in 0..steps {
        w.step().unwrap();
        force_z.push(w.walls()[0].force.z);
    }
    let p = w.particles();
    Trace {
        force_z,
        final_z: p.position[0].z,
        final_vz: p.velocity[0].z,
    }
}

#[test]
fn plane_and_mesh_walls_give_the_same_jkr_contact() {
    for cohesion in ["jkr_edem", "jkr_hysteretic"] {
        let (plane, mesh) = (trace(cohesion, PLANE), trace(cohesion, PLATE));
        let largest = plane.force_z.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        // The sphere bounced: it pressed on the wall (the wall force points −z) and was pulled
        // (+z) before it left.
        let pressed = plane.force_z.iter().cloned().fold(f64::INFINITY, f64::min);
        let pulled = plane
            .force_z
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            pressed < 0.0 && pulled > 0.0,
            "{cohesion}: {pressed} {pulled}"
        );
        assert!(plane.final_vz > 0.0, "{cohesion}: the sphere stuck");
        // Tolerance: the mesh computes the same gap as the plane through the closest point of a
        // face, a few roundings of coordinates of order 1 cm (≈ 1e-18 m against overlaps of
        // 1e-6 m), so forces agree to ~1e-12 of their peak; a missing attraction, damping term or
        // bond moves them by tens of percent.
        for (k, (a, b)) in plane.force_z.iter().zip(&mesh.force_z).enumerate() {
            assert!(
                (a - b).abs() <= 1e-9 * largest,
                "{cohesion}: step {k}: plane {a} N, mesh {b} N"
            );
        }
        assert!(
            (plane.final_vz / mesh.final_vz - 1.0).abs() < 1e-9,
            "{cohesion}"
        );
        assert!((plane.final_z - mesh.final_z).abs() < 1e-12, "{cohesion}");
    }
}
