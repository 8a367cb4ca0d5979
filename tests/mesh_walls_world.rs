//! Mesh walls inside `World`: mesh walls are `WallShape::Mesh`, integrated with everything
//! else (particle–particle contacts, JKR, rolling friction, wall motion, wall loads), against
//! analytic planes and the physics they must reproduce (docs/geometry.md, "Contact rule").

#[path = "support/mesh_wall_setup.rs"]
mod setup;

use nalgebra::Vector3;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::geometry::motion::Motion;
use sandfish::engine::geometry::recording::{
    CsvStream, TRIANGLE_STRESS_HEADER, TriangleStress, WallLoad, WallLoadSeries, WallRecorder,
};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallMotion, WallShape};
use sandfish::engine::world::{World, WorldBuilder};
use setup::{DT, RADIUS, flat_grid, mass, soil, steel};

/// A small heap of 12 spheres (0.5–1.5 mm) falling onto a floor with friction, rolling friction
/// A builder with Table 9's soil and steel and their particle–particle and particle–steel pairs
/// (surface energy `gamma` J/m² and `cohesion` on both), returning the two material indices.
fn table9_soil_and_steel(gamma: f64, cohesion: CohesionModel) -> (WorldBuilder, usize, usize) {
    let mut b = WorldBuilder::new();
    let s = b.add_material(soil());
    let w = b.add_material(steel());
    let pair = |restitution, static_friction, rolling_friction| {
        InteractionPair::new(PairFields {
            restitution,
            static_friction,
            rolling_friction,
            surface_energy_j_m2: gamma,
            cohesion,
            ..PairFields::default()
        })
        .unwrap()
    };
    b.set_interaction(s, s, pair(0.187, 0.54, 0.462));
    b.set_interaction(s, w, pair(0.355, 0.7, 0.5));
    (b, s, w)
}

/// and JKR (Table 9 particle–particle and particle–steel pairs).
fn heap_world(floor: WallShape, floor_motion: WallMotion) -> World {
    let (mut b, s, w) = table9_soil_and_steel(4.0, CohesionModel::JkrEdem);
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
        let (mut b, s, w) = table9_soil_and_steel(0.0, CohesionModel::None);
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

/// One sphere settled for 0.1 s on a 10 × 10 meshed floor (no cohesion).
fn sphere_settled_on_meshed_floor() -> World {
    let (mut b, s, w) = table9_soil_and_steel(0.0, CohesionModel::None);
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
    world
}

#[test]
fn world_triangle_pressures_add_up_to_the_weight_and_are_written() {
    // One sphere settles on a meshed floor: the per-triangle forces sum to the wall force,
    // and over a window at rest the pressure × area sums to the weight m g.
    let mut world = sphere_settled_on_meshed_floor();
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
    let n_tri = m.mesh().triangles().len();
    assert_wall_recorder_writes_windows(&mut world, &dir, n_tri);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The same tables through [`WallRecorder`]: 100 steps in windows of 25 steps → 4 windows of
/// `n_tri` rows, and one load row per step.
fn assert_wall_recorder_writes_windows(world: &mut World, dir: &std::path::Path, n_tri: usize) {
    let mut rec =
        WallRecorder::create(dir, "rec", &world.walls()[0], world.time(), 25.0 * DT).unwrap();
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
}

#[test]
fn world_deformation_velocity_enters_the_contact() {
    // A floor that moves by its own body-frame deformation (here a uniform translation, the
    // simplest deformation) must act exactly like the same floor moved by the wall's rigid
    // WallMotion: the surface velocity reported by the mesh replaces the rigid velocity.
    let v = Vector3::new(0.2, 0.0, 0.25);
    let build = |shape: WallShape, motion: WallMotion| {
        let (mut b, s, w) = table9_soil_and_steel(0.0, CohesionModel::None);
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
    let (mut b, s, w) = table9_soil_and_steel(0.0, CohesionModel::None);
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
