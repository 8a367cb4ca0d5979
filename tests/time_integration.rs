//! Velocity Verlet against EDEM's default first-order (symplectic) Euler on the impact tests:
//! identical trajectories from a force-free start, and the difference under gravity.
//! Numbers are quoted in `docs/time-integration.md`.

mod common;

use common::{glass, pair, run_impact, soil, sphere_on_plane, steel, two_spheres};
use nalgebra::Vector3;
use sandfish::engine::integrator::Integrator;
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::WorldBuilder;

/// Head-on impacts (no gravity): both schemes give the same impact, to round-off, because
/// Euler's velocities are Verlet's half-step velocities and those agree where the force is zero.
#[test]
fn impacts_agree_without_body_forces() {
    for e in [1.0, 0.355] {
        let run = |integrator| {
            let mut w = two_spheres(glass(), e, 0.01, 20.0, 1e-8, integrator);
            run_impact(&mut w)
        };
        let (v, s) = (
            run(Integrator::VelocityVerlet),
            run(Integrator::SymplecticEuler),
        );
        println!("e {e}: Verlet {v:?}\n       Euler  {s:?}");
        // Round-off of different velocity sums over ~4000 steps: ~1e-12 relative.
        assert!((v.restitution - s.restitution).abs() < 1e-10);
        assert!((v.max_overlap / s.max_overlap - 1.0).abs() < 1e-10);
        assert_eq!(v.duration, s.duration);
        let mut w = sphere_on_plane(
            soil(),
            steel(),
            e,
            0.001,
            1.0,
            1e-8,
            Integrator::VelocityVerlet,
        );
        let mut we = sphere_on_plane(
            soil(),
            steel(),
            e,
            0.001,
            1.0,
            1e-8,
            Integrator::SymplecticEuler,
        );
        let (v, s) = (run_impact(&mut w), run_impact(&mut we));
        assert!((v.restitution - s.restitution).abs() < 1e-10);
    }
}

/// A sphere dropped from rest onto a plane under gravity: the rebound speed measured when the
/// sphere leaves the plane differs between the schemes by O(g dt) — Euler's velocity lags half
/// a step — and the rebound height by O(dt) relative. Measured at the paper's step (10 % of the
/// Rayleigh step) and a ten times smaller one.
#[test]
fn gravity_drop_differs_at_first_order() {
    let r = 0.001;
    let t_r = sandfish::engine::timestep::rayleigh_time_step(r, &soil());
    let drop = |integrator, dt: f64| {
        let mut b = WorldBuilder::new();
        let s = b.add_material(soil());
        let w = b.add_material(steel());
        b.set_interaction(s, w, pair(0.355));
        b.set_interaction(s, s, pair(0.355));
        b.add_sphere(SphereSpec::at_rest(Vector3::new(0.0, 0.0, r + 0.01), r, s));
        b.add_wall(Wall::new(
            WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
            w,
        ));
        b.time_step(dt)
            .integrator(integrator)
            .gravity(Vector3::new(0.0, 0.0, -9.81))
            .max_impact_velocity(1.0);
        let mut world = b.build().unwrap();
        // Fall, bounce, and rise to the top of the first rebound.
        let mut touched = false;
        let mut apex: f64 = 0.0;
        loop {
            world.step().unwrap();
            let p = world.particles();
            let z = p.position[0].z;
            if z < r {
                touched = true;
            }
            if touched && z > r {
                apex = apex.max(z - r);
                if p.velocity[0].z < 0.0 {
                    break;
                }
            }
        }
        apex
    };
    let h0 = 0.01;
    let mut rows = Vec::new();
    for dt in [0.1 * t_r, 0.01 * t_r, 0.001 * t_r] {
        let hv = drop(Integrator::VelocityVerlet, dt) / h0;
        let he = drop(Integrator::SymplecticEuler, dt) / h0;
        println!(
            "dt {dt:.3e}: rebound height / drop height: Verlet {hv:.6}, Euler {he:.6}, \
             e² = {:.6}, difference {:.2e}",
            0.355f64 * 0.355,
            he - hv
        );
        rows.push((hv, he));
    }
    let e2 = 0.355f64 * 0.355;
    let err = |h: f64| (h / e2 - 1.0).abs();
    // Both schemes converge to h₁/h₀ = e² less the momentum gravity removes during the
    // contact: v_out is low by g t_c ≈ 9.81 × 9.4e-5 s = 0.9 mm/s of 0.44 m/s, so h₁ is low by
    // 2 g t_c / v ≈ 0.42 % (measured 0.43 % at the finest step); 0.5 % bounds it.
    assert!(err(rows[2].0) < 0.005 && err(rows[2].1) < 0.005, "{rows:?}");
    // The time-step part, measured against the finest step, shrinks at least threefold per
    // tenfold refinement (first order or better).
    for scheme in [0, 1] {
        let pick = |k: usize| if scheme == 0 { rows[k].0 } else { rows[k].1 };
        let (coarse, fine) = ((pick(0) - pick(2)).abs(), (pick(1) - pick(2)).abs());
        assert!(fine < coarse / 3.0, "{rows:?}");
    }
}
