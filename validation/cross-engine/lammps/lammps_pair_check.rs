//! Two-sphere cross-checks against LAMMPS (`validation/cross-engine/lammps/README.md`).
//!
//! `cargo run --release --example lammps_pair_check -- impact` prints the head-on impact of two
//! 2 mm Table 9 soil spheres (relative speed 1 m/s, no gravity) through `World::step`, as CSV
//! `time_s,overlap_m,relative_velocity_m_s` each step of dt = 1.709e-7 s.
//! `... -- pulloff` drives `contact::evaluate` (EDEM JKR, γ = 4 J/m²) along a prescribed normal
//! path — from a 6 µm gap to 2 µm overlap and back out to a 6 µm gap at 1 mm/s — and prints
//! `time_s,overlap_m,normal_force_n` (repulsive positive).

use nalgebra::Vector3;
use sandfish::engine::bench::table9_soil;
use sandfish::engine::contact::{
    CohesionModel, ContactGeometry, ContactHistory, ContactParams, evaluate,
};
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::world::WorldBuilder;

const RADIUS_M: f64 = 0.001;
const DT_S: f64 = 1.709e-7;

fn impact() -> sandfish::Result<()> {
    let mut b = WorldBuilder::new();
    let soil = b.add_material(table9_soil());
    b.set_interaction(
        soil,
        soil,
        InteractionPair::new(PairFields {
            restitution: 0.187,
            static_friction: 0.54,
            rolling_friction: 0.462,
            surface_energy_j_m2: 0.0,
            cohesion: CohesionModel::None,
            ..PairFields::default()
        })?,
    );
    // Start 10 µm apart, approaching at 0.5 m/s each.
    for (x, v) in [(-RADIUS_M - 5e-6, 0.5), (RADIUS_M + 5e-6, -0.5)] {
        let mut s = SphereSpec::at_rest(Vector3::new(x, 0.0, 0.0), RADIUS_M, soil);
        s.velocity = Vector3::new(v, 0.0, 0.0);
        b.add_sphere(s);
    }
    b.time_step(DT_S)
        .gravity(Vector3::zeros())
        .domain(Vector3::repeat(-0.01), Vector3::repeat(0.01));
    let mut world = b.build()?;
    println!("time_s,overlap_m,relative_velocity_m_s");
    for _ in 0..1500 {
        world.step()?;
        let p = world.particles();
        let (a, c) = (
            p.slot_of(0).expect("id 0 exists"),
            p.slot_of(1).expect("id 1 exists"),
        );
        let overlap = 2.0 * RADIUS_M - (p.position[c] - p.position[a]).norm();
        let v_rel = p.velocity[c].x - p.velocity[a].x;
        println!("{:e},{:e},{:e}", world.time(), overlap, v_rel);
    }
    Ok(())
}

fn pulloff() -> sandfish::Result<()> {
    let soil = table9_soil();
    let pair = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: 0.54,
        rolling_friction: 0.462,
        surface_energy_j_m2: 4.0,
        cohesion: CohesionModel::JkrEdem,
        ..PairFields::default()
    })?;
    let mass = soil.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * RADIUS_M.powi(3);
    let params =
        ContactParams::between_particles(&soil, &soil, &pair, RADIUS_M, mass, RADIUS_M, mass);
    let mut history = ContactHistory::default();
    let speed = 1e-3;
    let (start, turn, end) = (-6e-6, 2e-6, -6e-6);
    let steps_in = ((turn - start) / (speed * DT_S)).round() as u64;
    let steps_out = ((turn - end) / (speed * DT_S)).round() as u64;
    println!("time_s,overlap_m,normal_force_n");
    for k in 0..=steps_in + steps_out {
        // Particle i at +x moves: towards j (v_n < 0) until the turn, then away.
        let (overlap, v_n) = if k <= steps_in {
            (start + speed * DT_S * k as f64, -speed)
        } else {
            (turn - speed * DT_S * (k - steps_in) as f64, speed)
        };
        let n = Vector3::x();
        let lever = RADIUS_M - 0.5 * overlap;
        let geom = ContactGeometry {
            normal: n,
            overlap,
            relative_velocity: n * v_n,
            branch_i: -n * lever,
            branch_j: n * lever,
        };
        let f = evaluate(&geom, &params, &mut history, DT_S);
        println!("{:e},{:e},{:e}", k as f64 * DT_S, overlap, f.force_on_i.x);
    }
    Ok(())
}

fn main() -> sandfish::Result<()> {
    match std::env::args().nth(1).as_deref() {
        Some("impact") => impact(),
        Some("pulloff") => pulloff(),
        other => Err(sandfish::SandfishError::invalid(
            "case",
            format!("{other:?}"),
            "impact or pulloff",
        )),
    }
}
