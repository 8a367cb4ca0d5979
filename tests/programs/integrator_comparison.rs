//! Velocity Verlet against symplectic Euler on the dynamic verification tests (sliding onset,
//! rolling deceleration, Chung–Ooi tests 1, 3, 4); prints the markdown table of
//! docs/time-integration.md §"Verification tests".
//!
//! Run: `cargo run --release --example integrator_comparison` (about a second).

#[path = "../support/chung_ooi.rs"]
mod chung_ooi;
#[path = "../support/plane.rs"]
mod plane;

use chung_ooi::*;
use nalgebra::Vector3;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::integrator::Integrator;
use sandfish::engine::timestep::rayleigh_time_step;

/// Relative errors of the sliding test: (t_roll, v at the crossing); lever-arm exact references.
fn sliding(integrator: Integrator) -> (f64, f64) {
    let (r, mu, v0) = (0.005, 0.3, 0.5);
    let mat = plane::glass();
    let dt = 0.1 * rayleigh_time_step(r, &mat);
    let pair = InteractionPair::new(PairFields {
        restitution: 0.5,
        static_friction: mu,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap();
    let mass = sphere_mass(&mat, r);
    let lever = r - 0.5 * plane::static_overlap(&mat, r, mass * plane::G);
    let k = 2.5 * (lever / r).powi(2);
    let (t_star, v_star) = (v0 / (mu * plane::G * (1.0 + k)), v0 * k / (1.0 + k));
    let mut w = plane::sphere_on_plane_with(
        integrator,
        mat,
        pair,
        r,
        Vector3::new(v0, 0.0, 0.0),
        Vector3::zeros(),
        dt,
    );
    let mut prev = v0;
    loop {
        w.step().unwrap();
        let (_, v, om) = plane::state(&w);
        let u = v.x - lever * om.y;
        if u <= 0.0 {
            let t = w.time() - dt * u / (u - prev);
            return (t / t_star - 1.0, v.x / v_star - 1.0);
        }
        prev = u;
    }
}

/// Relative error of the rolling deceleration 5/7 μ_r g (lever-arm exact).
fn rolling(integrator: Integrator) -> f64 {
    let (r, mu_r, v0) = (0.005, 0.1, 0.05);
    let mat = plane::glass();
    let dt = 0.1 * rayleigh_time_step(r, &mat);
    let pair = InteractionPair::new(PairFields {
        restitution: 0.5,
        static_friction: 0.5,
        rolling_friction: mu_r,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap();
    let mass = sphere_mass(&mat, r);
    let lever = r - 0.5 * plane::static_overlap(&mat, r, mass * plane::G);
    let a = mu_r * plane::G / (1.0 + 0.4 * (r / lever).powi(2));
    let mut w = plane::sphere_on_plane_with(
        integrator,
        mat,
        pair,
        r,
        Vector3::new(v0, 0.0, 0.0),
        Vector3::new(0.0, v0 / lever, 0.0),
        dt,
    );
    let t_stop = v0 / a;
    w.run((0.2 * t_stop / dt) as u64).unwrap();
    let (v1, t1) = (plane::state(&w).1.x, w.time());
    w.run((0.6 * t_stop / dt) as u64).unwrap();
    let a_meas = (v1 - plane::state(&w).1.x) / (w.time() - t1);
    a_meas / a - 1.0
}

/// The two schemes compared, in table column order.
const SCHEMES: [(&str, Integrator); 2] = [
    ("velocity Verlet", Integrator::VelocityVerlet),
    ("symplectic Euler", Integrator::SymplecticEuler),
];

/// Rows of the table: a test name and one value per scheme.
#[derive(Default)]
struct Rows(Vec<(String, Vec<String>)>);

impl Rows {
    fn push(&mut self, name: &str, values: [f64; 2]) {
        self.0.push((
            name.to_string(),
            values.iter().map(|v| format!("{v:+.2e}")).collect(),
        ));
    }
}

fn main() {
    let mut rows = Rows::default();
    let s = SCHEMES.map(|(_, i)| sliding(i));
    rows.push("sliding: t_roll / t* − 1 (dt = 0.1 T_R)", [s[0].0, s[1].0]);
    rows.push("sliding: v(t_roll) / (5/7 v₀) − 1", [s[0].1, s[1].1]);
    let r = SCHEMES.map(|(_, i)| rolling(i));
    rows.push("rolling: deceleration / (5/7 μ_r g) − 1", r);
    chung_ooi_test1_rows(&mut rows);
    chung_ooi_test3_and_4_rows(&mut rows);

    println!("| test | {} | {} |", SCHEMES[0].0, SCHEMES[1].0);
    println!("|---|---|---|");
    for (name, v) in rows.0 {
        println!("| {name} | {} | {} |", v[0], v[1]);
    }
}

/// Chung–Ooi test 1 (glass, head-on at ±10 m/s, dt = t_c/1000): peak overlap, contact
/// duration and the largest force deviation from Hertz theory.
fn chung_ooi_test1_rows(rows: &mut Rows) {
    let mat = glass();
    let hertz = hertz_two_spheres(&mat, 0.010, 20.0);
    let t1 = SCHEMES.map(|(_, i)| head_on_with(i, mat, 0.010, 10.0, 1.0, hertz.duration / 1000.0));
    rows.push(
        "C–O test 1 glass: δ_max / Hertz − 1 (t_c/1000)",
        [0, 1].map(|k| t1[k].max_overlap / hertz.max_overlap - 1.0),
    );
    rows.push(
        "C–O test 1 glass: t_c / Hertz − 1",
        [0, 1].map(|k| t1[k].duration / hertz.duration - 1.0),
    );
    let curve = |rec: &ImpactRecord| {
        let reference = hertz.force_history(rec.dt, rec.force.len() - 1, 20);
        rec.force
            .iter()
            .zip(&reference)
            .map(|(f, g)| (f - g).abs())
            .fold(0.0, f64::max)
            / hertz.max_force
    };
    rows.push(
        "C–O test 1 glass: max of abs(F − F_Hertz) / F_max",
        [curve(&t1[0]), curve(&t1[1])],
    );
}

/// Chung–Ooi tests 3 and 4 (Al oxide onto a plane at 3.9 m/s): realised restitution at
/// e = 0.01 and 0.5, and the 40° oblique impact against rigid-body theory.
fn chung_ooi_test3_and_4_rows(rows: &mut Rows) {
    let (r3, v3) = (0.0025, 3.9);
    let ox = al_oxide();
    let dt3 = hertz_sphere_plane(&ox, r3, v3).duration / 1000.0;
    for e in [0.01, 0.5] {
        let vals = SCHEMES.map(|(_, i)| {
            onto_plane_with(i, ox, r3, Vector3::new(0.0, 0.0, -v3), e, 0.0, dt3)
                .velocity_after
                .z
                / v3
                / e
                - 1.0
        });
        rows.push(
            &format!("C–O test 3 Al oxide: e_out / e_in − 1 at e = {e}"),
            vals,
        );
    }
    let theta = 40f64.to_radians();
    let outcomes = SCHEMES.map(|(_, i)| {
        let rec = onto_plane_with(
            i,
            ox,
            r3,
            Vector3::new(v3 * theta.sin(), 0.0, -v3 * theta.cos()),
            0.98,
            0.092,
            dt3,
        );
        let e_n = rec.velocity_after.z / (v3 * theta.cos());
        (
            oblique_outcome(&rec, r3, v3, theta),
            rigid_oblique(e_n, 0.092, theta),
        )
    });
    rows.push(
        "C–O test 4, 40°: e_t − rigid",
        outcomes.map(|(o, t)| o.0 - t.0),
    );
    rows.push(
        "C–O test 4, 40°: Rω' / rigid − 1",
        outcomes.map(|(o, t)| o.1 / t.1 - 1.0),
    );
}
