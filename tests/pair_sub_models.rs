//! Contact sub-models per material pair (docs/contact-models.md §Sub-models per pair): a pair
//! that names a rolling form, a twisting law or a JKR friction load uses it, a pair that names
//! none uses the world's, and two pairs in one world can use different forms.
//!
//! The check is bit for bit: two groups of spheres far apart, each with its own material, give
//! in one world with two forms exactly the motion and the contact histories each group gives
//! alone in a world whose single form is that group's. The groups share only the plane under
//! them, which is fixed, so nothing couples them but the bookkeeping the test is about.

use nalgebra::Vector3;
use sandfish::engine::contact::rolling::RollingResistance;
use sandfish::engine::contact::twisting::TwistingResistance;
use sandfish::engine::contact::{
    CohesionModel, ContactHistory, ContactParams, InteractionPair, PairFields,
};
use sandfish::engine::material::Material;
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::timestep::{rayleigh_time_step, stable_time_step_for};
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

const R: f64 = 0.005;
/// Distance between the two groups' centres (m): far beyond any interaction range.
const APART: f64 = 40.0 * R;
const STEPS: u64 = 300;
/// Steps between two comparisons.
const CHUNK: u64 = 10;

fn glass() -> Material {
    Material::new(48e9 / 2.4, 0.20, 2800.0).unwrap()
}

fn dt() -> f64 {
    0.1 * rayleigh_time_step(R, &glass())
}

/// Table 9's soil–soil coefficients with the given sub-models.
fn pair(
    rolling: Option<RollingResistance>,
    twisting: Option<TwistingResistance>,
) -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        rolling_resistance: rolling,
        twisting_resistance: twisting,
        ..PairFields::default()
    })
    .unwrap()
}

/// One group's sub-models: the pairs it names (None: the world's) for its spheres and its wall.
#[derive(Clone, Copy)]
struct Group {
    rolling: Option<RollingResistance>,
    twisting: Option<TwistingResistance>,
    /// x of the group's centre (m).
    x: f64,
}

/// Three spheres on the plane z = 0 around x = `x0`: two side by side, one across their gap, all
/// spinning (so rolling and twisting act at every contact), under gravity.
fn add_group(b: &mut WorldBuilder, material: usize, x0: f64) {
    let spins = [
        Vector3::new(3.0, -8.0, 20.0),
        Vector3::new(-5.0, 6.0, -15.0),
        Vector3::new(7.0, 2.0, 30.0),
    ];
    let centres = [
        Vector3::new(x0 - 0.999 * R, 0.0, 0.9999 * R),
        Vector3::new(x0 + 0.999 * R, 0.0, 0.9999 * R),
        Vector3::new(x0 + 0.2 * R, 0.3 * R, 2.7 * R),
    ];
    for (x, w) in centres.into_iter().zip(spins) {
        b.add_sphere(SphereSpec::at_rest(x, R, material).with_angular_velocity(w));
    }
}

/// A world of the given groups (each its own material, interacting with itself and the plane by
/// its pairs) under the world defaults `defaults`.
fn world(groups: &[Group], defaults: (RollingResistance, TwistingResistance)) -> World {
    let mut b = WorldBuilder::new();
    let wall_material = b.add_material(glass());
    let mut materials = Vec::new();
    for g in groups {
        let m = b.add_material(glass());
        b.set_interaction(m, m, pair(g.rolling, g.twisting));
        b.set_interaction(m, wall_material, pair(g.rolling, g.twisting));
        materials.push(m);
    }
    // The groups never meet, but every pair of materials in use needs properties.
    for (k, &a) in materials.iter().enumerate() {
        for &c in &materials[k + 1..] {
            b.set_interaction(a, c, pair(None, None));
        }
    }
    for (g, &m) in groups.iter().zip(&materials) {
        add_group(&mut b, m, g.x);
    }
    b.add_wall(Wall::new(
        WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
        wall_material,
    ));
    b.gravity(Vector3::new(0.0, 0.0, -9.81))
        .time_step(dt())
        .rolling_resistance(defaults.0)
        .twisting_resistance(defaults.1)
        .max_impact_velocity(1.0)
        .sort_by_cell(false)
        .domain(
            Vector3::new(-4.0 * R, -4.0 * R, -4.0 * R),
            Vector3::new(APART + 4.0 * R, 4.0 * R, 8.0 * R),
        );
    b.build().unwrap()
}

/// Position, velocity and spin of each sphere, by stable id.
fn motion(world: &World) -> Vec<[Vector3<f64>; 3]> {
    let p = world.particles();
    (0..p.len() as u32)
        .map(|id| {
            let s = p.slot_of(id).unwrap();
            [p.position[s], p.velocity[s], p.angular_velocity[s]]
        })
        .collect()
}

/// Each particle–particle contact's (id_i, id_j, history), in pair order.
fn histories(world: &World) -> Vec<(u32, u32, ContactHistory)> {
    let mut out = Vec::new();
    world.for_each_particle_contact(|i, j, c| out.push((i, j, c.history)));
    out
}

fn run(world: &mut World) {
    world.run(STEPS).unwrap();
}

#[test]
fn pairs_on_different_forms_match_single_form_worlds_contact_by_contact() {
    // Group A names the RVD rolling spring and Marshall twisting; group B names nothing and
    // takes the world's defaults, the constraint form and no twisting.
    let a = Group {
        rolling: Some(RollingResistance::RvdSpring),
        twisting: Some(TwistingResistance::Marshall),
        x: 0.0,
    };
    let b = Group {
        rolling: None,
        twisting: None,
        x: APART,
    };
    let defaults = (RollingResistance::Constraint, TwistingResistance::None);
    let mut mixed = world(&[a, b], defaults);
    // Alone, each group in a world whose default is its form and whose pairs name none.
    let alone_a = Group {
        rolling: None,
        twisting: None,
        ..a
    };
    let mut only_a = world(
        &[alone_a],
        (RollingResistance::RvdSpring, TwistingResistance::Marshall),
    );
    let mut only_b = world(&[b], defaults);
    // Checked every CHUNK steps: the side spheres' contact lasts a few hundred steps.
    let mut a_contacts_seen = 0;
    for _ in 0..STEPS / CHUNK {
        for w in [&mut mixed, &mut only_a, &mut only_b] {
            w.run(CHUNK).unwrap();
        }
        let (m, ma, mb) = (motion(&mixed), motion(&only_a), motion(&only_b));
        assert_eq!(m.len(), ma.len() + mb.len());
        assert_eq!(
            m[..3],
            ma[..],
            "group A (spring, Marshall) against its own world"
        );
        assert_eq!(
            m[3..],
            mb[..],
            "group B (world default) against its own world"
        );
        // Contact by contact: group A's spheres are ids 0..3, group B's 3..6 (0..3 alone).
        let h = histories(&mixed);
        let (ha, hb) = (histories(&only_a), histories(&only_b));
        let shifted: Vec<_> = hb.iter().map(|&(i, j, c)| (i + 3, j + 3, c)).collect();
        assert_eq!(h.len(), ha.len() + hb.len());
        assert_eq!(h[..ha.len()], ha[..]);
        assert_eq!(h[ha.len()..], shifted[..]);
        // The forms really differ: A's contacts carry a rolling-spring torque and a twist, B's
        // none.
        assert!(ha.iter().all(|(_, _, c)| c.rolling_torque.norm() > 0.0));
        assert!(ha.iter().all(|(_, _, c)| c.twist_angle != 0.0));
        assert!(
            hb.iter()
                .all(|(_, _, c)| c.rolling_torque == Vector3::zeros() && c.twist_angle == 0.0)
        );
        a_contacts_seen += ha.len();
    }
    assert!(
        a_contacts_seen > 0,
        "group A had no particle contact to compare"
    );
    // ... and so does the motion: group B in group A's world differs.
    let mut b_as_a = world(
        &[Group { x: 0.0, ..b }],
        (RollingResistance::RvdSpring, TwistingResistance::Marshall),
    );
    b_as_a.run(STEPS).unwrap();
    assert_ne!(motion(&b_as_a), motion(&only_b));
}

#[test]
fn the_world_default_applies_to_pairs_that_name_none_and_only_to_them() {
    let defaults = (RollingResistance::Constraint, TwistingResistance::None);
    let spring = (RollingResistance::RvdSpring, TwistingResistance::Marshall);
    let own = Group {
        rolling: Some(spring.0),
        twisting: Some(spring.1),
        x: 0.0,
    };
    let none = Group {
        rolling: None,
        twisting: None,
        x: 0.0,
    };
    // The pair's own forms, the same forms as the world's defaults, and the defaults switched
    // before the first step: one motion.
    let mut by_pair = world(&[own], defaults);
    let mut by_world = world(&[none], spring);
    let mut switched = world(&[none], defaults);
    switched.set_rolling_resistance(spring.0);
    switched.set_twisting_resistance(spring.1);
    // A pair with its own forms ignores the world's, however it is switched.
    let mut own_ignores = world(&[own], defaults);
    own_ignores.set_rolling_resistance(RollingResistance::ExplicitTorque);
    own_ignores.set_twisting_resistance(TwistingResistance::None);
    for w in [&mut by_pair, &mut by_world, &mut switched, &mut own_ignores] {
        run(w);
    }
    let reference = motion(&by_world);
    assert_eq!(motion(&by_pair), reference);
    assert_eq!(motion(&switched), reference);
    assert_eq!(motion(&own_ignores), reference);
    assert_eq!(histories(&by_pair), histories(&by_world));
    // The default itself matters: the same pairs under the constraint default move otherwise.
    let mut constraint = world(&[none], defaults);
    run(&mut constraint);
    assert_ne!(motion(&constraint), reference);
}

#[test]
fn the_time_step_is_checked_per_pair_for_a_rolling_spring() {
    // A step between the bounds without and with a rolling spring: refused when any pair in use
    // names a spring form, accepted when none does, whatever the world's default.
    let mat = glass();
    let mass = mat.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let soil = pair(None, None);
    let contacts = [
        ContactParams::between_particles(&mat, &mat, &soil, R, mass, R, mass),
        ContactParams::particle_wall(&mat, &mat, &soil, R, mass),
    ];
    let bound = |spring: bool| {
        contacts
            .iter()
            .map(|p| stable_time_step_for(p, 1.0, spring))
            .fold(f64::INFINITY, f64::min)
    };
    let between = 0.9 * bound(false);
    assert!(between > bound(true));
    let build = |rolling: Option<RollingResistance>, default: RollingResistance| {
        let mut b = WorldBuilder::new();
        let m = b.add_material(mat);
        b.set_interaction(m, m, pair(rolling, None));
        b.add_sphere(SphereSpec::at_rest(Vector3::new(0.0, 0.0, R), R, m));
        b.add_wall(Wall::new(
            WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
            m,
        ));
        b.time_step(between)
            .rolling_resistance(default)
            .max_impact_velocity(1.0)
            .domain(Vector3::repeat(-4.0 * R), Vector3::repeat(4.0 * R));
        b.build().map(|_| ()).map_err(|e| e.to_string())
    };
    let spring = RollingResistance::RelativeSpinSpring;
    let constraint = RollingResistance::Constraint;
    assert!(build(None, constraint).is_ok());
    assert!(build(Some(constraint), spring).is_ok());
    for refused in [build(Some(spring), constraint), build(None, spring)] {
        let msg = refused.unwrap_err();
        assert!(msg.contains("rolling spring"), "{msg}");
    }
}

#[test]
fn pair_fields_name_the_sub_models_and_default_to_the_worlds() {
    let plain = pair(None, None);
    assert_eq!(plain.rolling_resistance, None);
    assert_eq!(plain.twisting_resistance, None);
    assert_eq!(plain.jkr_friction_load, None);
    assert_eq!(plain.cohesion, CohesionModel::None);
    assert_eq!(
        plain.rolling_form(RollingResistance::Rvd),
        RollingResistance::Rvd
    );
    let own = pair(Some(RollingResistance::RelativeSpin), None);
    assert_eq!(
        own.rolling_form(RollingResistance::Rvd),
        RollingResistance::RelativeSpin
    );
    // The fields are validated by name, whatever the sub-models.
    let err = InteractionPair::new(PairFields {
        restitution: 0.5,
        static_friction: -1.0,
        rolling_resistance: Some(RollingResistance::Rvd),
        ..PairFields::default()
    })
    .unwrap_err();
    assert!(err.to_string().contains("static_friction"), "{err}");
}
