//! Mesh walls against analytic planes and against geometry (docs/geometry.md, "Contact rule").
//!
//! One sphere of the paper's soil (Table 9, 3 mm diameter) against a steel wall, integrated with
//! velocity Verlet (half-step velocities into the force evaluation) by the same loop for every
//! wall type, so any difference in the force history comes from the wall geometry alone.

use nalgebra::{Unit, Vector3};
use sandfish::engine::contact::{self, CohesionModel, ContactForce, ContactHistory, ContactParams};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::geometry::motion::{Motion, MovingMesh};
use sandfish::engine::geometry::shapes::bin::{BinParams, bin};
use sandfish::engine::geometry::sphere_triangle::sphere_wall_geometry;
use sandfish::engine::geometry::{
    MeshContact, MeshContactScratch, MeshHistory, SphereState, TriangleMesh, sphere_mesh_contacts,
};
use sandfish::engine::material::{Material, effective_young_modulus};

const RADIUS: f64 = 1.5e-3;
const DT: f64 = 5e-6; // ≈ 10 % of the Rayleigh time 5.1e-5 s of a 1.5 mm soil particle

fn soil() -> Material {
    Material::new(20e6, 0.4, 2100.0).unwrap()
}
fn steel() -> Material {
    Material::new(7.9e10, 0.3, 7850.0).unwrap()
}
fn mass() -> f64 {
    2100.0 * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3)
}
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

/// A square of side `side` centred on the origin in z = 0, split into n × n cells of two
/// triangles (diagonals alternating, so vertices are shared by 4 or 8 triangles).
fn flat_grid(side: f64, n: usize) -> TriangleMesh {
    let mut v = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            v.push(Vector3::new(
                side * (i as f64 / n as f64 - 0.5),
                side * (j as f64 / n as f64 - 0.5),
                0.0,
            ));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut t = Vec::new();
    for j in 0..n {
        for i in 0..n {
            if (i + j) % 2 == 0 {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                t.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
                t.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    TriangleMesh::new("flat_grid", v, t).unwrap()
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

// ---------------------------------------------------------------------------------------------
// The same checks through `World`: mesh walls are `WallShape::Mesh`, integrated with everything
// else (particle–particle contacts, JKR, rolling friction, wall motion, wall loads).

use sandfish::engine::geometry::recording::{
    CsvStream, TRIANGLE_STRESS_HEADER, TriangleStress, WallLoad, WallLoadSeries, WallRecorder,
};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallMotion, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

/// A small heap of 12 spheres (0.5–1.5 mm) falling onto a floor with friction, rolling friction
/// and JKR (Table 9 particle–particle and particle–steel pairs).
fn heap_world(floor: WallShape, floor_motion: WallMotion) -> World {
    let mut b = WorldBuilder::new();
    let s = b.add_material(soil());
    let w = b.add_material(steel());
    b.set_interaction(
        s,
        s,
        InteractionPair::new(PairFields {
            restitution: 0.187,
            static_friction: 0.54,
            rolling_friction: 0.462,
            surface_energy_j_m2: 4.0,
            cohesion: CohesionModel::JkrEdem,
            ..PairFields::default()
        })
        .unwrap(),
    );
    b.set_interaction(
        s,
        w,
        InteractionPair::new(PairFields {
            restitution: 0.355,
            static_friction: 0.7,
            rolling_friction: 0.5,
            surface_energy_j_m2: 4.0,
            cohesion: CohesionModel::JkrEdem,
            ..PairFields::default()
        })
        .unwrap(),
    );
    for k in 0..12 {
        let r = [0.5e-3, 1.0e-3, 1.5e-3][k % 3];
        let x = -6e-3 + 4e-3 * (k % 4) as f64 + 3e-4 * k as f64;
        let y = -4e-3 + 4e-3 * (k / 4) as f64;
        let z = r + 1e-4 + 3.2e-3 * (k % 2) as f64;
        b.add_sphere(
            SphereSpec::at_rest(Vector3::new(x, y, z), r, s)
                .with_velocity(Vector3::new(0.05, -0.02, -0.1)),
        );
    }
    b.add_wall(Wall::new(floor, w).with_motion(floor_motion));
    b.gravity(Vector3::new(0.0, 0.0, -9.81))
        .time_step(2e-6)
        .max_impact_velocity(1.0)
        .domain(
            Vector3::new(-0.02, -0.02, -0.005),
            Vector3::new(0.02, 0.02, 0.02),
        );
    b.build().unwrap()
}

#[test]
fn world_heap_on_meshed_floor_matches_plane_floor_bit_for_bit() {
    let mut a = heap_world(
        WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
        WallMotion::at_rest(),
    );
    let mut b = heap_world(
        WallShape::mesh(flat_grid(0.04, 16), Motion::Fixed).unwrap(),
        WallMotion::at_rest(),
    );
    let mut touched = false;
    for step in 0..4000 {
        a.step().unwrap();
        b.step().unwrap();
        // Same contact law, same geometry (patch plane n = ẑ, d = 0 exactly), same order of
        // evaluation: the worlds must stay identical to the last bit.
        assert_eq!(
            a.walls()[0].force,
            b.walls()[0].force,
            "step {step}: wall force"
        );
        assert_eq!(
            a.walls()[0].torque,
            b.walls()[0].torque,
            "step {step}: wall torque"
        );
        assert_eq!(
            a.wall_contact_count(),
            b.wall_contact_count(),
            "step {step}"
        );
        touched |= a.wall_contact_count() > 0;
    }
    assert!(touched);
    assert_eq!(a.particles().position, b.particles().position);
    assert_eq!(
        a.particles().angular_velocity,
        b.particles().angular_velocity
    );
}

#[test]
fn world_moving_mesh_is_galilean_invariant() {
    galilean_pair_from_gap(1.0337e-4, 2000);
}

#[test]
fn world_moving_mesh_from_afar_is_found_by_the_travel_rebuild() {
    // The floor starts 3 mm (≫ range + skin = 0.1 mm) below the sphere: neither wall row holds
    // it at the first rebuild, so the contact is only found because a wall that has travelled
    // skin/2 triggers a rebuild (`World::move_walls`). 3 mm at 0.3 m/s take 2000 steps; the
    // contact lasts about 200. The extra half step (0.75 µm) keeps the first contact step away
    // from δ ≈ 0, where the damping force ∝ δ^¼ would turn the frames' different round-off in
    // δ (~1e-18 m) into a large relative force difference.
    galilean_pair_from_gap(3.0e-3 + 0.75e-6, 2600);
}

/// Frame A: floor mesh moving at V into one sphere at rest (no gravity), starting `gap` apart.
/// Frame B: the sphere moves at −V onto the floor at rest. Forces agree to round-off (positions
/// are computed as differences of different numbers in the two frames).
fn galilean_pair_from_gap(gap: f64, steps: usize) {
    let v = Vector3::new(0.1, 0.05, 0.3);
    let build = |floor_motion: WallMotion, sphere_v: Vector3<f64>| {
        let mut b = WorldBuilder::new();
        let s = b.add_material(soil());
        let w = b.add_material(steel());
        b.set_interaction(
            s,
            s,
            InteractionPair::new(PairFields {
                restitution: 0.187,
                static_friction: 0.54,
                rolling_friction: 0.462,
                surface_energy_j_m2: 0.0,
                cohesion: CohesionModel::None,
                ..PairFields::default()
            })
            .unwrap(),
        );
        b.set_interaction(
            s,
            w,
            InteractionPair::new(PairFields {
                restitution: 0.355,
                static_friction: 0.7,
                rolling_friction: 0.5,
                surface_energy_j_m2: 0.0,
                cohesion: CohesionModel::None,
                ..PairFields::default()
            })
            .unwrap(),
        );
        b.add_sphere(
            SphereSpec::at_rest(Vector3::new(0.0, 0.0, RADIUS + gap), RADIUS, s)
                .with_velocity(sphere_v),
        );
        b.add_wall(
            Wall::new(
                WallShape::mesh(flat_grid(0.04, 8), Motion::Fixed).unwrap(),
                w,
            )
            .with_motion(floor_motion),
        );
        b.time_step(DT)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-0.03), Vector3::repeat(0.03));
        b.build().unwrap()
    };
    let mut a = build(
        WallMotion {
            velocity: v,
            angular_velocity: Vector3::zeros(),
            pivot: Vector3::zeros(),
        },
        Vector3::zeros(),
    );
    let mut b = build(WallMotion::at_rest(), -v);
    let mut peak: f64 = 0.0;
    let mut forces = Vec::new();
    for _ in 0..steps {
        a.step().unwrap();
        b.step().unwrap();
        peak = peak.max(a.walls()[0].force.norm());
        forces.push((
            a.walls()[0].force,
            b.walls()[0].force,
            a.wall_contact_count(),
            b.wall_contact_count(),
        ));
    }
    assert!(peak > 0.0);
    assert!(forces.iter().any(|f| f.0.x != 0.0), "friction acted");
    for (k, (fa, fb, na, nb)) in forces.iter().enumerate() {
        assert_eq!(na, nb, "step {k}");
        // Round-off in δ ~1e-19 m against δ ~1e-5 m; a missing wall velocity would be O(1).
        assert!(
            (fa - fb).norm() <= 1e-9 * peak,
            "step {k}: {fa:?} vs {fb:?}"
        );
    }
}

#[test]
fn world_triangle_pressures_add_up_to_the_weight_and_are_written() {
    // One sphere settles on a meshed floor: the per-triangle forces sum to the wall force,
    // and over a window at rest the pressure × area sums to the weight m g.
    let mut b = WorldBuilder::new();
    let s = b.add_material(soil());
    let w = b.add_material(steel());
    b.set_interaction(
        s,
        s,
        InteractionPair::new(PairFields {
            restitution: 0.187,
            static_friction: 0.54,
            rolling_friction: 0.462,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
        .unwrap(),
    );
    b.set_interaction(
        s,
        w,
        InteractionPair::new(PairFields {
            restitution: 0.355,
            static_friction: 0.7,
            rolling_friction: 0.5,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
        .unwrap(),
    );
    b.add_sphere(SphereSpec::at_rest(
        Vector3::new(1.3e-3, 0.7e-3, RADIUS),
        RADIUS,
        s,
    ));
    b.add_wall(Wall::new(
        WallShape::mesh(flat_grid(0.02, 10), Motion::Fixed).unwrap(),
        w,
    ));
    b.gravity(Vector3::new(0.0, 0.0, -9.81))
        .time_step(DT)
        .max_impact_velocity(1.0)
        .domain(Vector3::repeat(-0.02), Vector3::repeat(0.02));
    let mut world = b.build().unwrap();
    world.run(20_000).unwrap(); // 0.1 s: the e = 0.355 contact has long settled
    let dir = std::env::temp_dir().join(format!("sandfish_mesh_walls_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut series = WallLoadSeries::create(&dir.join("floor_load.csv")).unwrap();
    let WallShape::Mesh(mesh_wall) = &world.walls()[0].shape else {
        panic!("mesh wall")
    };
    let mut stress = TriangleStress::new(mesh_wall.mesh().triangles().len(), world.time());
    for _ in 0..200 {
        world.step().unwrap();
        let wall = &world.walls()[0];
        let WallShape::Mesh(m) = &wall.shape else {
            panic!("mesh wall")
        };
        let sum: Vector3<f64> = m.triangle_forces().iter().sum();
        // One contact, credited to one triangle: the sum is the wall force to the last bit
        // up to the additions of zeros.
        assert!((sum - wall.force).norm() <= 1e-15 * wall.force.norm());
        stress.add_step(m.triangle_forces());
        let mut load = WallLoad::new(Vector3::zeros());
        load.force = wall.force;
        load.torque = wall.torque;
        series.record(world.time(), &load).unwrap();
    }
    series.finish().unwrap();
    let WallShape::Mesh(m) = &world.walls()[0].shape else {
        panic!("mesh wall")
    };
    let means = stress.means(m.mesh());
    let supported: f64 = means
        .iter()
        .enumerate()
        .map(|(t, p)| p.normal_pressure_pa * m.mesh().triangle_area(t))
        .sum();
    let weight = mass() * 9.81;
    // At rest the contact carries the weight; residual vibration of the settled contact after
    // 0.1 s of damping at e = 0.355 (decay time ~1e-5 s) is far below 1e-6 of it.
    assert!(
        (supported - weight).abs() < 1e-6 * weight,
        "{supported} vs {weight}"
    );
    let loaded = means.iter().filter(|p| p.normal_pressure_pa > 0.0).count();
    assert_eq!(loaded, 1, "one triangle carries the sphere");
    let mut out =
        CsvStream::create(&dir.join("floor_stress.csv"), &TRIANGLE_STRESS_HEADER).unwrap();
    stress
        .flush_window(m.mesh(), world.time(), &mut out)
        .unwrap();
    out.finish().unwrap();
    let table = std::fs::read_to_string(dir.join("floor_stress.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + m.mesh().triangles().len());
    assert!(table.starts_with("window_start_s,window_end_s,triangle"));
    let series_text = std::fs::read_to_string(dir.join("floor_load.csv")).unwrap();
    assert_eq!(series_text.lines().count(), 201);
    // The same through WallRecorder: 100 steps in windows of 25 steps → 4 windows.
    let n_tri = m.mesh().triangles().len();
    let mut rec =
        WallRecorder::create(&dir, "rec", &world.walls()[0], world.time(), 25.0 * DT).unwrap();
    for _ in 0..100 {
        world.step().unwrap();
        rec.observe(world.time(), &world.walls()[0]).unwrap();
    }
    rec.finish().unwrap();
    let stress_rows = std::fs::read_to_string(dir.join("rec_stress.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(stress_rows, 1 + 4 * n_tri);
    assert_eq!(
        std::fs::read_to_string(dir.join("rec_load.csv"))
            .unwrap()
            .lines()
            .count(),
        101
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn world_deformation_velocity_enters_the_contact() {
    // A floor that moves by its own body-frame deformation (here a uniform translation, the
    // simplest deformation) must act exactly like the same floor moved by the wall's rigid
    // WallMotion: the surface velocity reported by the mesh replaces the rigid velocity.
    let v = Vector3::new(0.2, 0.0, 0.25);
    let build = |shape: WallShape, motion: WallMotion| {
        let mut b = WorldBuilder::new();
        let s = b.add_material(soil());
        let w = b.add_material(steel());
        b.set_interaction(
            s,
            s,
            InteractionPair::new(PairFields {
                restitution: 0.187,
                static_friction: 0.54,
                rolling_friction: 0.462,
                surface_energy_j_m2: 0.0,
                cohesion: CohesionModel::None,
                ..PairFields::default()
            })
            .unwrap(),
        );
        b.set_interaction(
            s,
            w,
            InteractionPair::new(PairFields {
                restitution: 0.355,
                static_friction: 0.7,
                rolling_friction: 0.5,
                surface_energy_j_m2: 0.0,
                cohesion: CohesionModel::None,
                ..PairFields::default()
            })
            .unwrap(),
        );
        b.add_sphere(SphereSpec::at_rest(
            Vector3::new(0.0, 0.0, RADIUS + 1.0337e-4),
            RADIUS,
            s,
        ));
        b.add_wall(Wall::new(shape, w).with_motion(motion));
        b.time_step(DT)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-0.03), Vector3::repeat(0.03));
        b.build().unwrap()
    };
    let mut a = build(
        WallShape::mesh(flat_grid(0.04, 8), Motion::Translation { velocity: v }).unwrap(),
        WallMotion::at_rest(),
    );
    let mut b = build(
        WallShape::mesh(flat_grid(0.04, 8), Motion::Fixed).unwrap(),
        WallMotion {
            velocity: v,
            angular_velocity: Vector3::zeros(),
            pivot: Vector3::zeros(),
        },
    );
    let mut peak: f64 = 0.0;
    let mut pairs = Vec::new();
    for _ in 0..1500 {
        a.step().unwrap();
        b.step().unwrap();
        peak = peak.max(a.walls()[0].force.norm());
        pairs.push((a.walls()[0].force, b.walls()[0].force));
    }
    assert!(
        peak > 0.0 && pairs.iter().any(|p| p.0.x != 0.0),
        "contact with friction happened"
    );
    for (k, (fa, fb)) in pairs.iter().enumerate() {
        // Positions x₀ + v t (deformation) vs accumulated steps (rigid advance): round-off
        // ~1e-19 m in δ ~1e-5 m; a missing surface velocity would change the friction by O(1).
        assert!(
            (fa - fb).norm() <= 1e-9 * peak,
            "step {k}: {fa:?} vs {fb:?}"
        );
    }
}

#[test]
fn world_swinging_sandfish_cheek_kicks_a_grain() {
    use sandfish::engine::geometry::motion::TravellingWave;
    use sandfish::engine::geometry::shapes::sandfish_body::{SandfishBodyParams, sandfish_body};
    // Eq. (1) at x₀ = −λ, t = 0: the right cheek moves towards +y at A k v = 0.47 m/s; there
    // the centreline slope is A k = 1.57, so the cheek's normal is n ∝ (−1.57, 1, 0) and it
    // approaches a grain placed 1 µm off it along n at v_n = 0.47 n_y. The grain leaves along n
    // faster than that (restitution e = 0.355 against a moving wall: ≈ (1 + e) v_n).
    let p = SandfishBodyParams::default();
    let body = sandfish_body(&p).unwrap().mesh;
    let wave = TravellingWave {
        amplitude_m: p.amplitude_m,
        wavelength_m: p.wavelength_m,
        wave_speed_m_s: 0.3,
        advance_speed_m_s: 0.0,
        ramp_s: 0.0,
    };
    let v_wall = wave.centreline_vy(-p.wavelength_m, 0.0);
    assert!((v_wall - 0.03 * 52.3599 * 0.3).abs() < 1e-4);
    let mut b = WorldBuilder::new();
    let s = b.add_material(soil());
    let w = b.add_material(steel());
    b.set_interaction(
        s,
        s,
        InteractionPair::new(PairFields {
            restitution: 0.187,
            static_friction: 0.54,
            rolling_friction: 0.462,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
        .unwrap(),
    );
    b.set_interaction(
        s,
        w,
        InteractionPair::new(PairFields {
            restitution: 0.355,
            static_friction: 0.7,
            rolling_friction: 0.5,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })
        .unwrap(),
    );
    let x0 = -p.wavelength_m;
    let cheek_y = p.centreline_y(x0) + 0.5 * p.width_m;
    let slope = p.amplitude_m * 2.0 * std::f64::consts::PI / p.wavelength_m
        * (2.0 * std::f64::consts::PI * x0 / p.wavelength_m).cos();
    let n = Vector3::new(-slope, 1.0, 0.0).normalize();
    let v_n = v_wall * n.y;
    b.add_sphere(SphereSpec::at_rest(
        Vector3::new(x0, cheek_y, 0.0) + n * (RADIUS + 1e-6),
        RADIUS,
        s,
    ));
    b.add_wall(Wall::new(
        WallShape::mesh(body, Motion::TravellingWave(wave)).unwrap(),
        w,
    ));
    b.time_step(DT).max_impact_velocity(2.0).domain(
        Vector3::new(-0.2, -0.06, -0.02),
        Vector3::new(0.02, 0.06, 0.02),
    );
    let mut world = b.build().unwrap();
    let mut touched = false;
    for _ in 0..600 {
        world.step().unwrap();
        touched |= world.wall_contact_count() > 0;
    }
    assert!(touched);
    let vn = world.particles().velocity[0].dot(&n);
    // Between the cheek's normal speed and (1 + e) = 1.355 times it, with margin for the
    // chord facets (the cheek normal varies by ~0.02 rad along a facet) and friction.
    assert!(vn > v_n && vn < 1.45 * v_n, "grain v_n = {vn}, cheek {v_n}");
}

#[test]
fn scenario_mesh_walls_from_toml_including_an_stl_file() {
    use sandfish::engine::geometry::stl::{StlFormat, write_stl};
    use sandfish::engine::geometry::wall_spec::MeshWallSpec;
    let dir = std::env::temp_dir().join(format!("sandfish_wall_spec_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A CAD-like export in mm of a 30° wedge, imported back as a wall.
    let wedge30 = sandfish::engine::geometry::shapes::NamedShape::Wedge { alpha_deg: 30.0 }
        .generate()
        .unwrap();
    write_stl(&dir.join("wedge30.stl"), &wedge30, StlFormat::Binary, 1e-3).unwrap();
    let stl_spec = MeshWallSpec::from_toml(
        "scenario.toml",
        r#"
shape = "stl"
file = "wedge30.stl"
unit = "mm"
translate_m = [0.0, 0.0, 0.05]
velocity_m_s = [0.1, 0.0, 0.0]
"#,
    )
    .unwrap();
    let (shape, motion) = stl_spec.build(&dir).unwrap();
    let WallShape::Mesh(m) = &shape else {
        panic!("mesh")
    };
    assert_eq!(m.mesh().triangles().len(), wedge30.triangles().len());
    let (lo, hi) = m.mesh().bounding_box();
    // f32 coordinates in mm: ~1e-9 m.
    assert!((hi.x - 0.0).abs() < 1e-8 && (0.5 * (lo.z + hi.z) - 0.05).abs() < 1e-8);
    assert_eq!(motion.velocity, Vector3::new(0.1, 0.0, 0.0));
    assert_eq!(motion.pivot, Vector3::new(0.0, 0.0, 0.05));
    // The body with its wave, placed 5 cm up: the wave acts in body coordinates.
    let body_spec = MeshWallSpec::from_toml(
        "scenario.toml",
        r#"
shape = "sandfish-body"
translate_m = [0.01, 0.0, 0.05]
[travelling_wave]
amplitude_m = 0.03
wavelength_m = 0.12
wave_speed_m_s = 0.3
"#,
    )
    .unwrap();
    let (mut body, _) = body_spec.build(&dir).unwrap();
    let reference = body_spec.body_mesh(&dir).unwrap();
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
    let bad = MeshWallSpec::from_toml("scenario.toml", "shape = \"stl\"\n")
        .unwrap()
        .build(&dir);
    assert!(bad.unwrap_err().to_string().contains("mesh_walls.file"));
    let unknown = MeshWallSpec::from_toml("scenario.toml", "shape = \"wedge\"\nalpha = 3\n");
    assert!(unknown.unwrap_err().to_string().contains("scenario.toml"));
    std::fs::remove_dir_all(&dir).unwrap();
}
