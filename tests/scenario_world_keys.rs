//! The scenario keys that let an experiment hand the engine a settled bed and a tool built in
//! code: `world.max_radius_m`, `world.skin_m`, `world.sort_by_cell`,
//! `guards.max_initial_overlap_fraction`, the inline `mesh` geometry and a travelling wave's
//! `ramp_s` (docs/scenario-format.md). Each is honoured, and each bad value is refused by its key.

#[path = "support/table9_materials.rs"]
mod table9_materials;
use table9_materials::SOIL_AND_STEEL;

use sandfish::SandfishError;
use sandfish::engine::scenario::Scenario;
use sandfish::engine::walls::WallShape;

/// Two soil spheres side by side above a steel floor; `extra_world`, `extra` and
/// `second_x_m` vary it.
fn scenario(extra_world: &str, extra: &str, second_x_m: f64) -> String {
    format!(
        r#"
name = "keys"

[world]
gravity_m_s2 = [0.0, 0.0, -9.81]
domain_min_m = [-0.02, -0.02, -0.001]
domain_max_m = [0.02, 0.02, 0.04]
{extra_world}

[time_step]
rayleigh_fraction = 0.2

[run]
steps = 20

{SOIL_AND_STEEL}

[[interactions]]
materials = ["soil", "soil"]
restitution = 0.3
static_friction = 0.5
rolling_friction = 0.1

[[interactions]]
materials = ["soil", "steel"]
restitution = 0.3
static_friction = 0.5
rolling_friction = 0.1

[[particles]]
material = "soil"
radius_m = 0.002
position_m = [0.0, 0.0, 0.01]

[[particles]]
material = "soil"
radius_m = 0.002
position_m = [{second_x_m}, 0.0, 0.01]

[[geometry]]
kind = "plane"
material = "steel"
point_m = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
{extra}
"#
    )
}

/// The field an `InvalidParameter` error names.
fn refused_field(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Err(SandfishError::InvalidParameter { field, .. }) => field,
        other => panic!("expected a refusal by key, got {other:?}"),
    }
}

#[test]
fn max_radius_sizes_the_grid_and_may_not_be_below_a_particle() {
    let sized = Scenario::from_toml_str(&scenario("max_radius_m = 0.005", "", 0.005)).unwrap();
    let world = sized.build_world().unwrap();
    assert_eq!(world.max_radius(), 0.005);
    let default = Scenario::from_toml_str(&scenario("", "", 0.005)).unwrap();
    assert_eq!(default.build_world().unwrap().max_radius(), 0.002);
    let small = scenario("max_radius_m = 0.001", "", 0.005);
    assert_eq!(refused_field(&small), "world.max_radius_m");
}

#[test]
fn skin_and_cell_sorting_are_taken_and_a_negative_skin_is_refused() {
    // Without sorting, the slots stay in file order even after a rebuild.
    let text = scenario("skin_m = 0.0\nsort_by_cell = false", "", 0.005);
    let mut world = Scenario::from_toml_str(&text)
        .unwrap()
        .build_world()
        .unwrap();
    world.run(20).unwrap();
    assert_eq!(world.particles().id, vec![0, 1]);
    let negative = scenario("skin_m = -1e-3", "", 0.005);
    assert_eq!(refused_field(&negative), "world.skin_m");
}

#[test]
fn explicit_particles_may_overlap_only_as_far_as_the_guard_allows() {
    // Centres 3.9 mm apart: an overlap of 0.1 mm, 5 % of the 2 mm radius.
    let touching = scenario("", "", 0.0039);
    assert_eq!(refused_field(&touching), "particles[1].position_m");
    let allowed = scenario("", "[guards]\nmax_initial_overlap_fraction = 0.06", 0.0039);
    Scenario::from_toml_str(&allowed).unwrap();
    let too_little = scenario("", "[guards]\nmax_initial_overlap_fraction = 0.04", 0.0039);
    assert_eq!(refused_field(&too_little), "particles[1].position_m");
    let above_guard = scenario(
        "",
        "[guards]\nmax_overlap_fraction = 0.1\nmax_initial_overlap_fraction = 0.2",
        0.0039,
    );
    assert_eq!(
        refused_field(&above_guard),
        "guards.max_initial_overlap_fraction"
    );
}

/// A square plate of two triangles, 20 mm wide, at z = 0 in its own frame.
const PLATE: &str = r#"
[[geometry]]
kind = "mesh"
material = "steel"
vertices_m = [[-0.01, -0.01, 0.0], [0.01, -0.01, 0.0], [0.01, 0.01, 0.0], [-0.01, 0.01, 0.0]]
triangles = [[0, 1, 2], [0, 2, 3]]
"#;

#[test]
fn an_inline_mesh_is_placed_and_moves_from_its_body_frame() {
    let text = format!(
        "{PLATE}placement = {{ offset_m = [0.0, 0.0, 0.005] }}\n\
         motion = {{ kind = \"translation\", velocity_m_s = [0.0, 0.0, 1.0] }}\n"
    );
    let mut world = Scenario::from_toml_str(&scenario("", &text, 0.005))
        .unwrap()
        .build_world()
        .unwrap();
    let z = |w: &sandfish::engine::world::World| match &w.walls()[1].shape {
        WallShape::Mesh(m) => m.mesh().vertices()[0].z,
        _ => panic!("a mesh wall"),
    };
    assert_eq!(z(&world), 0.005);
    world.run(10).unwrap();
    let expected = 0.005 + 10.0 * world.time_step();
    // Ten steps of v dt added to the placement: ten roundings of a sum near 5 mm.
    assert!((z(&world) - expected).abs() < 1e-17, "{}", z(&world));
    let broken = PLATE.replace("[0, 2, 3]", "[0, 2, 7]");
    assert!(Scenario::from_toml_str(&scenario("", &broken, 0.005)).is_err());
}

#[test]
fn a_wave_ramp_is_taken_and_a_negative_ramp_is_refused() {
    let wave = |ramp: f64| {
        format!(
            "{PLATE}motion = {{ kind = \"travelling_wave\", amplitude_m = 0.001, \
             wavelength_m = 0.02, wave_speed_m_s = 0.1, advance_speed_m_s = 0.0, \
             ramp_s = {ramp} }}\n"
        )
    };
    Scenario::from_toml_str(&scenario("", &wave(0.01), 0.005)).unwrap();
    assert_eq!(
        refused_field(&scenario("", &wave(-0.01), 0.005)),
        "geometry[1].motion.ramp_s"
    );
}
