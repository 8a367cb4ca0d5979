//! Mesh walls against analytic planes and against geometry (docs/geometry.md, "Contact rule").
//!
//! One sphere of the paper's soil (Table 9, 3 mm diameter) against a steel wall, integrated with
//! velocity Verlet (half-step velocities into the force evaluation) by the same loop for every
//! wall type, so any difference in the force history comes from the wall geometry alone. The
//! same walls inside `World`: `tests/mesh_walls_world.rs`.

#[path = "support/mesh_wall_setup.rs"]
mod setup;

use nalgebra::{Unit, Vector3};
use sandfish::engine::contact::{self, CohesionModel, ContactForce, ContactHistory, ContactParams};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::geometry::motion::{Motion, MovingMesh};
use sandfish::engine::geometry::shapes::bin::{BinParams, bin};
use sandfish::engine::geometry::sphere_triangle::sphere_wall_geometry;
use sandfish::engine::geometry::{
    MeshContact, MeshContactScratch, MeshHistory, SphereState, TriangleMesh, sphere_mesh_contacts,
};
use sandfish::engine::material::effective_young_modulus;
use sandfish::engine::walls::{WallMotion, WallShape};
use setup::{DT, RADIUS, flat_grid, mass, soil, steel};

fn params(surface_energy: f64) -> ContactParams {
    let cohesion = if surface_energy > 0.0 {
        CohesionModel::JkrEdem
    } else {
        CohesionModel::None
    };
    let pair = InteractionPair::new(PairFields {
        restitution: 0.355,
        static_friction: 0.7,
        rolling_friction: 0.5,
        surface_energy_j_m2: surface_energy,
        cohesion,
        ..PairFields::default()
    })
    .unwrap();
    ContactParams::particle_wall(&soil(), &steel(), &pair, RADIUS, mass())
}

enum TestWall {
    Plane {
        normal: Vector3<f64>,
        offset: f64,
        velocity: Vector3<f64>,
        history: ContactHistory,
    },
    Mesh {
        moving: Box<MovingMesh>,
        history: MeshHistory,
        scratch: MeshContactScratch,
        contacts: Vec<MeshContact>,
    },
}

impl TestWall {
    fn mesh(mesh: TriangleMesh, motion: Motion) -> TestWall {
        TestWall::Mesh {
            moving: Box::new(MovingMesh::new(mesh, motion, 2.0 * RADIUS, 1e-3).unwrap()),
            history: MeshHistory::default(),
            scratch: MeshContactScratch::default(),
            contacts: Vec::new(),
        }
    }

    /// Total force and torque on the sphere and the number of contacts, at time t.
    fn load(
        &mut self,
        s: &SphereState,
        t: f64,
        p: &ContactParams,
    ) -> (Vector3<f64>, Vector3<f64>, usize) {
        let range = contact::contact_range(p);
        match self {
            TestWall::Plane {
                normal,
                offset,
                velocity,
                history,
            } => {
                let distance = normal.dot(&s.centre) - (*offset + normal.dot(velocity) * t);
                let g = sphere_wall_geometry(s, normal, distance, velocity);
                if g.overlap <= -range {
                    *history = ContactHistory::default();
                    return (Vector3::zeros(), Vector3::zeros(), 0);
                }
                let f = contact::evaluate(&g, p, history, DT);
                if !contact::contact_persists(p, history, g.overlap) {
                    *history = ContactHistory::default();
                }
                (f.force_on_i, f.torque_on_i, 1)
            }
            TestWall::Mesh {
                moving,
                history,
                scratch,
                contacts,
            } => {
                moving.set_time(t).unwrap();
                contacts.clear();
                sphere_mesh_contacts(
                    moving.mesh(),
                    moving.grid(),
                    moving.wall_velocity(),
                    s,
                    range,
                    scratch,
                    contacts,
                );
                let patches: Vec<u32> = contacts.iter().map(|c| c.patch).collect();
                history.begin_step();
                let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
                for c in contacts.iter() {
                    let mut h = history.take(moving.mesh(), 0, c.patch, &patches);
                    let f: ContactForce = contact::evaluate(&c.geometry, p, &mut h, DT);
                    if contact::contact_persists(p, &h, c.geometry.overlap) {
                        history.store(0, c.patch, h);
                    }
                    force += f.force_on_i;
                    torque += f.torque_on_i;
                }
                history.end_step();
                (force, torque, contacts.len())
            }
        }
    }
}

/// Velocity Verlet for one sphere; returns (force, torque, contact count) at every step.
fn run(
    wall: &mut TestWall,
    mut s: SphereState,
    gravity: Vector3<f64>,
    steps: usize,
    p: &ContactParams,
) -> Vec<(Vector3<f64>, Vector3<f64>, usize)> {
    let m = mass();
    let inertia = 0.4 * m * RADIUS * RADIUS;
    let mut out = Vec::with_capacity(steps);
    let (mut f, mut tq, _) = wall.load(&s, 0.0, p);
    for k in 1..=steps {
        s.velocity += 0.5 * DT * (f / m + gravity);
        s.omega += 0.5 * DT * tq / inertia;
        s.centre += DT * s.velocity;
        let r = wall.load(&s, k as f64 * DT, p);
        f = r.0;
        tq = r.1;
        s.velocity += 0.5 * DT * (f / m + gravity);
        s.omega += 0.5 * DT * tq / inertia;
        out.push(r);
    }
    out
}

fn sphere(centre: Vector3<f64>, velocity: Vector3<f64>) -> SphereState {
    SphereState {
        centre,
        radius: RADIUS,
        velocity,
        omega: Vector3::zeros(),
    }
}

fn plane_z0() -> TestWall {
    TestWall::Plane {
        normal: Vector3::z(),
        offset: 0.0,
        velocity: Vector3::zeros(),
        history: ContactHistory::default(),
    }
}

fn assert_identical(
    label: &str,
    a: &[(Vector3<f64>, Vector3<f64>, usize)],
    b: &[(Vector3<f64>, Vector3<f64>, usize)],
) {
    assert_eq!(a.len(), b.len());
    let mut touching = 0;
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        // The meshed plane resolves every contact against its patch plane n = ẑ, d = 0 (exact
        // for an axis-aligned mesh) through the same geometry function as the analytic plane:
        // the histories must agree bit for bit, not just to a tolerance.
        assert_eq!(x, y, "{label}: step {k}");
        assert!(
            x.2 <= 1,
            "{label}: step {k}: {} contacts on a flat surface",
            x.2
        );
        touching += x.2;
    }
    assert!(touching > 0, "{label}: the sphere never touched the wall");
}

#[test]
fn bouncing_on_a_shared_vertex_matches_the_plane() {
    // Lands on the vertex (0, 0), shared by 8 triangles (diagonals alternate around it).
    let start = sphere(
        Vector3::new(0.0, 0.0, RADIUS + 2e-4),
        Vector3::new(0.0, 0.0, -0.5),
    );
    let g = Vector3::new(0.0, 0.0, -9.81);
    let p = params(0.0);
    let a = run(&mut plane_z0(), start, g, 4000, &p);
    let b = run(
        &mut TestWall::mesh(flat_grid(0.02, 10), Motion::Fixed),
        start,
        g,
        4000,
        &p,
    );
    assert_identical("bounce", &a, &b);
    // It did bounce: some steps without contact after the first contact.
    let first = a.iter().position(|r| r.2 == 1).unwrap();
    assert!(a[first..].iter().any(|r| r.2 == 0));
}

#[test]
fn resting_on_a_shared_edge_with_jkr_matches_the_plane() {
    // Centre over the edge x = 2 mm between two triangles; JKR (γ = 4 J/m², Table 9) keeps a
    // gap contact alive, so the range logic is exercised too.
    let start = sphere(Vector3::new(2e-3, 1e-3, RADIUS), Vector3::zeros());
    let g = Vector3::new(0.0, 0.0, -9.81);
    let p = params(4.0);
    let a = run(&mut plane_z0(), start, g, 3000, &p);
    let b = run(
        &mut TestWall::mesh(flat_grid(0.02, 10), Motion::Fixed),
        start,
        g,
        3000,
        &p,
    );
    assert_identical("rest", &a, &b);
}

#[test]
fn rolling_across_edges_and_vertices_matches_the_plane() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let p = params(0.0);
    // Three paths: oblique (crosses edges and passes near vertices), along the grid line y = 0
    // (rides on shared edges through vertices) and along a diagonal through vertices.
    for (label, y0, v) in [
        ("oblique", -3e-3, Vector3::new(0.3, 0.1, 0.0)),
        ("grid line", 0.0, Vector3::new(0.3, 0.0, 0.0)),
        ("diagonal", -8e-3, Vector3::new(0.3, 0.3, 0.0)),
    ] {
        let start = sphere(Vector3::new(-8e-3, y0, RADIUS - 1e-6), v);
        let a = run(&mut plane_z0(), start, g, 8000, &p);
        let b = run(
            &mut TestWall::mesh(flat_grid(0.02, 10), Motion::Fixed),
            start,
            g,
            8000,
            &p,
        );
        assert_identical(label, &a, &b);
    }
}

#[test]
fn tilted_mesh_plane_matches_the_analytic_plane_to_round_off() {
    // A rotated mesh's patch normal differs from the exact rotated ẑ by round-off (~1e-16), so
    // here the histories agree to round-off amplified by the contact stiffness, not bitwise.
    let axis = Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0));
    let angle = 0.3;
    let mut mesh = flat_grid(0.02, 10);
    mesh.rotate_about(&Vector3::zeros(), &axis, angle);
    let n = nalgebra::Rotation3::from_axis_angle(&axis, angle) * Vector3::z();
    let p = params(0.0);
    let g = -9.81 * n + Vector3::new(0.5, 0.0, 0.0).cross(&n); // gravity pushing into the plane
    let start = sphere(
        n * RADIUS + Vector3::new(-2e-3, 1e-3, 0.0),
        Vector3::new(0.2, -0.1, 0.0) - 0.1 * n,
    );
    let plane = &mut TestWall::Plane {
        normal: n,
        offset: 0.0,
        velocity: Vector3::zeros(),
        history: ContactHistory::default(),
    };
    let a = run(plane, start, g, 3000, &p);
    let b = run(&mut TestWall::mesh(mesh, Motion::Fixed), start, g, 3000, &p);
    let peak = a.iter().map(|r| r.0.norm()).fold(0.0, f64::max);
    assert!(peak > 0.0);
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x.2, y.2, "step {k}: contact count");
        // Normal round-off 1e-16 → overlap error ~ 1e-16·|c| ≈ 1e-18 m against δ ≈ 1e-6 m, grown by
        // 3000 steps of a stable integration: 1e-9 of the peak force is a thousandfold margin.
        assert!(
            (x.0 - y.0).norm() <= 1e-9 * peak,
            "step {k}: {:?} vs {:?}",
            x.0,
            y.0
        );
    }
}

fn hertz(delta: f64) -> f64 {
    let e_star = effective_young_modulus(&soil(), &steel());
    4.0 / 3.0 * e_star * RADIUS.sqrt() * delta.powf(1.5)
}

/// Contacts of a sphere at rest at `centre` with a static mesh.
fn static_contacts(mesh: &TriangleMesh, centre: Vector3<f64>) -> Vec<MeshContact> {
    let moving = MovingMesh::new(mesh.clone(), Motion::Fixed, 2.0 * RADIUS, 1e-3).unwrap();
    let mut out = Vec::new();
    sphere_mesh_contacts(
        moving.mesh(),
        moving.grid(),
        moving.wall_velocity(),
        &sphere(centre, Vector3::zeros()),
        0.0,
        &mut MeshContactScratch::default(),
        &mut out,
    );
    out
}

/// A roof: two faces meeting in the ridge x = 0 (along y), each sloping down at `slope_rad`.
fn roof(slope_rad: f64) -> TriangleMesh {
    let a = 0.01;
    let h = -a * slope_rad.tan();
    let v = vec![
        Vector3::new(-a, -a, h),
        Vector3::new(0.0, -a, 0.0),
        Vector3::new(0.0, a, 0.0),
        Vector3::new(-a, a, h),
        Vector3::new(a, -a, h),
        Vector3::new(a, a, h),
    ];
    TriangleMesh::new("roof", v, vec![[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]]).unwrap()
}

#[test]
fn sphere_pressed_into_a_convex_edge() {
    let slope = 20f64.to_radians();
    let mesh = roof(slope);
    let p = params(0.0);
    let delta = 2e-5;
    // Directly above the ridge, and tilted by 10° inside the edge's normal cone (±20°): one
    // contact, normal from the ridge point to the centre, Hertz force of the distance to it.
    for tilt_deg in [0.0f64, 10.0, -15.0] {
        let dir = Vector3::new(
            tilt_deg.to_radians().sin(),
            0.0,
            tilt_deg.to_radians().cos(),
        );
        let centre = Vector3::new(0.0, 1e-3, 0.0) + dir * (RADIUS - delta);
        let c = static_contacts(&mesh, centre);
        assert_eq!(c.len(), 1, "tilt {tilt_deg}°: one contact on a convex edge");
        // Normal from geometry: the unit vector from the ridge point to the centre (round-off
        // of one normalisation).
        assert!(
            (c[0].geometry.normal - dir).norm() < 1e-12,
            "tilt {tilt_deg}°: {:?}",
            c[0].geometry.normal
        );
        let f = contact::evaluate(&c[0].geometry, &p, &mut ContactHistory::default(), DT);
        // At rest the force is pure Hertz of the overlap δ (computed from |c − q| with
        // round-off ~1e-19 m against δ = 2e-5 m): relative 1e-9 covers it.
        assert!(
            (f.force_on_i - dir * hertz(delta)).norm() < 1e-9 * hertz(delta),
            "tilt {tilt_deg}°"
        );
    }
    // Beyond the cone (tilt 30° > 20°) the closest point is on the face: face normal, one contact.
    let n_right = Vector3::new(slope.sin(), 0.0, slope.cos());
    let centre = Vector3::new(3e-3, 1e-3, -3e-3 * slope.tan()) + n_right * (RADIUS - delta);
    let c = static_contacts(&mesh, centre);
    assert_eq!(c.len(), 1);
    assert!((c[0].geometry.normal - n_right).norm() < 1e-12);
    assert!((c[0].geometry.overlap - delta).abs() < 1e-15);
}

#[test]
fn sphere_pressed_into_a_concave_corner_and_edge() {
    let bp = BinParams {
        length_m: 0.04,
        width_m: 0.03,
        height_m: 0.02,
    };
    let mesh = bin(&bp).unwrap();
    let p = params(0.0);
    let delta = 2e-5;
    let d = RADIUS - delta;
    // Corner (x = −L/2, y = −W/2, floor): three faces, three contacts along their normals.
    let corner = Vector3::new(-0.5 * bp.length_m + d, -0.5 * bp.width_m + d, d);
    let c = static_contacts(&mesh, corner);
    assert_eq!(
        c.len(),
        3,
        "floor and two walls, no extra edge or vertex contacts"
    );
    let total: Vector3<f64> = c
        .iter()
        .map(|k| contact::evaluate(&k.geometry, &p, &mut ContactHistory::default(), DT).force_on_i)
        .sum();
    // Each face pushes with Hertz(δ) along its inward normal: the sum is Hertz(δ)·(1, 1, 1).
    let expected = Vector3::new(1.0, 1.0, 1.0) * hertz(delta);
    assert!(
        (total - expected).norm() < 1e-9 * hertz(delta),
        "{total:?} vs {expected:?}"
    );
    // Concave edge floor/wall away from the corner: two contacts, force Hertz(δ)·(0, 1, 1).
    let edge = Vector3::new(0.0, -0.5 * bp.width_m + d, d);
    let c = static_contacts(&mesh, edge);
    assert_eq!(c.len(), 2);
    let total: Vector3<f64> = c
        .iter()
        .map(|k| contact::evaluate(&k.geometry, &p, &mut ContactHistory::default(), DT).force_on_i)
        .sum();
    assert!((total - Vector3::new(0.0, 1.0, 1.0) * hertz(delta)).norm() < 1e-9 * hertz(delta));
    // Resting on the floor next to the wall but not touching it: one contact (the concave
    // edge's point is farther than the floor and is eliminated).
    let near = Vector3::new(0.0, -0.5 * bp.width_m + RADIUS + 1e-4, d);
    assert_eq!(static_contacts(&mesh, near).len(), 1);
}

#[test]
fn moving_plane_into_resting_sphere_equals_sphere_into_resting_plane() {
    // Galilean invariance: frame A, the meshed plane moves at V into a sphere at rest; frame
    // B, the sphere moves at −V into the plane at rest. No gravity (it would single out a
    // frame only through the initial state, but keeps the comparison clean).
    let v = Vector3::new(0.15, -0.05, 0.4);
    let p = params(0.0);
    // Not a whole number of steps of approach (0.4 m/s · 5 µs = 2 µm), so that no step lands
    // on δ = 0 exactly, where round-off could decide "touching" differently in the two frames.
    let gap = 1.03e-4 + 0.7e-6;
    let steps = 3000;
    let mut a_wall = TestWall::mesh(flat_grid(0.04, 8), Motion::Translation { velocity: v });
    let a = run(
        &mut a_wall,
        sphere(Vector3::new(0.0, 0.0, RADIUS + gap), Vector3::zeros()),
        Vector3::zeros(),
        steps,
        &p,
    );
    let mut b_wall = TestWall::mesh(flat_grid(0.04, 8), Motion::Fixed);
    let b = run(
        &mut b_wall,
        sphere(Vector3::new(0.0, 0.0, RADIUS + gap), -v),
        Vector3::zeros(),
        steps,
        &p,
    );
    let peak = a.iter().map(|r| r.0.norm()).fold(0.0, f64::max);
    assert!(
        peak > 0.0 && b.iter().any(|r| r.0.x != 0.0),
        "contact with friction happened"
    );
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x.2, y.2, "step {k}");
        // The two frames compute positions as (z₀ − z_wall) differently (a moving wall offset
        // vs a moving centre): round-off ~1e-19 m in δ ≈ 1e-5 m; 1e-9 of the peak is ample
        // and still catches a wall velocity missing from the relative velocity (an O(1) error).
        assert!(
            (x.0 - y.0).norm() <= 1e-9 * peak,
            "step {k}: {:?} vs {:?}",
            x.0,
            y.0
        );
        assert!(
            (x.1 - y.1).norm() <= 1e-9 * peak * RADIUS,
            "step {k}: torque"
        );
    }
}

#[test]
fn tangential_history_carries_over_a_convex_edge() {
    // A sphere dragged quasi-statically at constant overlap over a 3° ridge: face → edge →
    // face. The tangential spring grows monotonically (below the Coulomb limit); losing the
    // history at a patch change would drop the tangential force to zero.
    let slope = 3f64.to_radians();
    let mesh = roof(slope);
    let p = params(0.0);
    let moving = MovingMesh::new(mesh, Motion::Fixed, 2.0 * RADIUS, 1e-3).unwrap();
    let (delta, speed) = (2e-5, 1e-3);
    let d = RADIUS - delta;
    let n_l = Vector3::new(-slope.sin(), 0.0, slope.cos());
    let n_r = Vector3::new(slope.sin(), 0.0, slope.cos());
    let t_l = Vector3::new(slope.cos(), 0.0, slope.sin());
    let t_r = Vector3::new(slope.cos(), 0.0, -slope.sin());
    let run_len = 2e-4;
    let arc = d * 2.0 * slope;
    let total = 2.0 * run_len + arc;
    let steps = 400;
    let ds = total / steps as f64;
    let mut history = MeshHistory::default();
    let mut scratch = MeshContactScratch::default();
    let mut out = Vec::new();
    let mut last_ft = 0.0;
    let mut patches_seen = Vec::new();
    for k in 0..=steps {
        let s = k as f64 * ds;
        let (centre, dir) = if s < run_len {
            (-t_l * (run_len - s) + n_l * d, t_l)
        } else if s < run_len + arc {
            let phi = -slope + (s - run_len) / d;
            (
                Vector3::new(phi.sin(), 0.0, phi.cos()) * d,
                Vector3::new(phi.cos(), 0.0, -phi.sin()),
            )
        } else {
            (t_r * (s - run_len - arc) + n_r * d, t_r)
        };
        let sp = SphereState {
            centre,
            radius: RADIUS,
            velocity: dir * speed,
            omega: Vector3::zeros(),
        };
        out.clear();
        sphere_mesh_contacts(
            moving.mesh(),
            moving.grid(),
            moving.wall_velocity(),
            &sp,
            0.0,
            &mut scratch,
            &mut out,
        );
        assert_eq!(out.len(), 1, "step {k}: one contact throughout");
        let patches = [out[0].patch];
        history.begin_step();
        let mut h = history.take(moving.mesh(), 0, out[0].patch, &patches);
        let f = contact::evaluate(&out[0].geometry, &p, &mut h, ds / speed);
        history.store(0, out[0].patch, h);
        history.end_step();
        if !patches_seen.contains(&out[0].patch) {
            patches_seen.push(out[0].patch);
        }
        let ft = (f.force_on_i - out[0].geometry.normal * f.normal_force).norm();
        // The spring grows by k_t·ds per step; re-projection onto a normal turned by at most
        // ds/d = 1.3e-3 rad shrinks it by (1 − cos) ~ 1e-6: it never decreases by more than that.
        assert!(
            ft >= last_ft * (1.0 - 1e-5),
            "step {k}: tangential force fell from {last_ft} to {ft}"
        );
        last_ft = ft;
    }
    assert!(
        patches_seen.len() == 2,
        "crossed from one patch to the other: {patches_seen:?}"
    );
    assert!(last_ft > 0.0);
}

/// A scenario with one soil sphere far from the walls and the `[[geometry]]` entries `geometry`
/// (soil and steel, the pairs between them).
fn scenario_with_walls(geometry: &str) -> String {
    format!(
        r#"
name = "mesh_walls"
[world]
gravity_m_s2 = [0.0, 0.0, 0.0]
domain_min_m = [-0.2, -0.2, -0.2]
domain_max_m = [0.2, 0.2, 0.2]
[time_step]
rayleigh_fraction = 0.1
max_impact_velocity_m_s = 2.0
[run]
steps = 1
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
[[particles]]
material = "soil"
radius_m = 0.01
position_m = [0.15, 0.15, 0.15]
{geometry}"#
    )
}

#[test]
fn scenario_mesh_walls_from_toml_including_an_stl_file() {
    use sandfish::engine::geometry::shapes::NamedShape;
    use sandfish::engine::geometry::stl::{StlFormat, write_stl};
    use sandfish::engine::scenario::Scenario;
    let dir = std::env::temp_dir().join(format!("sandfish_mesh_walls_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let walls = |geometry: &str| -> sandfish::Result<Vec<sandfish::engine::walls::Wall>> {
        let text = scenario_with_walls(geometry);
        let scenario = Scenario::parse(&text, &dir, "scenario.toml")?;
        Ok(scenario.build_world()?.walls().to_vec())
    };
    // A CAD-like export in mm of a 30° wedge, imported back as a wall; the rotation about a
    // pivot at the placement with zero angular velocity is a translation with that pivot.
    let wedge30 = NamedShape::Wedge { alpha_deg: 30.0 }.generate().unwrap();
    write_stl(&dir.join("wedge30.stl"), &wedge30, StlFormat::Binary, 1e-3).unwrap();
    let stl = walls(
        r#"
[[geometry]]
kind = "stl"
material = "steel"
path = "wedge30.stl"
unit = "mm"
placement = { offset_m = [0.0, 0.0, 0.05] }
motion = { kind = "rotation", angular_velocity_rad_s = [0.0, 0.0, 0.0], pivot_m = [0.0, 0.0, 0.05], velocity_m_s = [0.1, 0.0, 0.0] }
"#,
    )
    .unwrap();
    let WallShape::Mesh(m) = &stl[0].shape else {
        panic!("mesh")
    };
    assert_eq!(m.mesh().triangles().len(), wedge30.triangles().len());
    let (lo, hi) = m.mesh().bounding_box();
    // f32 coordinates in mm: ~1e-9 m.
    assert!((hi.x - 0.0).abs() < 1e-8 && (0.5 * (lo.z + hi.z) - 0.05).abs() < 1e-8);
    assert_eq!(stl[0].motion.velocity, Vector3::new(0.1, 0.0, 0.0));
    assert_eq!(stl[0].motion.pivot, Vector3::new(0.0, 0.0, 0.05));
    // The body with its wave, placed 5 cm up: the wave acts in body coordinates.
    let placed = walls(
        r#"
[[geometry]]
kind = "sandfish_body"
material = "steel"
placement = { offset_m = [0.01, 0.0, 0.05] }
motion = { kind = "travelling_wave", amplitude_m = 0.03, wavelength_m = 0.12, wave_speed_m_s = 0.3, advance_speed_m_s = 0.0 }
"#,
    )
    .unwrap();
    let mut body = placed[0].shape.clone();
    let reference = NamedShape::SandfishBody.generate().unwrap();
    body.advance(&WallMotion::at_rest(), 0.05);
    let WallShape::Mesh(m) = &body else {
        panic!("mesh")
    };
    let k = 2.0 * std::f64::consts::PI / 0.12;
    for (b, x) in reference.vertices().iter().zip(m.mesh().vertices()) {
        let dy = 0.03 * ((k * (b.x + 0.3 * 0.05)).sin() - (k * b.x).sin());
        // Placement adds exact offsets; round-off of the sines ~1e-17 m.
        assert!((x - (b + Vector3::new(0.01, dy, 0.05))).norm() < 1e-15);
    }
    let no_file = "[[geometry]]\nkind = \"stl\"\nmaterial = \"steel\"\nunit = \"mm\"\n";
    let bad = walls(no_file);
    assert!(
        bad.unwrap_err()
            .to_string()
            .contains("missing field `path`")
    );
    let unknown = walls(
        "[[geometry]]\nkind = \"wedge\"\nmaterial = \"steel\"\nalpha_deg = 40.0\nalpha = 3\n",
    );
    assert!(unknown.unwrap_err().to_string().contains("scenario.toml"));
    std::fs::remove_dir_all(&dir).unwrap();
}
