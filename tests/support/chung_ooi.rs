//! Chung & Ooi (2011) impact benchmarks run in the World, and their analytic references.
//! Shared by `tests/chung_ooi.rs`, `tests/programs/chung_ooi_figures.rs` and
//! `tests/programs/integrator_comparison.rs` (included with `#[path]`).
//! Derivations: docs/verification.md §Chung–Ooi.
#![allow(dead_code)] // the test and the example use different subsets

use nalgebra::Vector3;
use sandfish::engine::contact::CohesionModel;
use sandfish::engine::contact::{InteractionPair, PairFields};
use sandfish::engine::integrator::Integrator;
use sandfish::engine::material::{Material, effective_young_modulus};
use sandfish::engine::particles::SphereSpec;
use sandfish::engine::walls::{Wall, WallShape};
use sandfish::engine::world::{World, WorldBuilder};

/// A benchmark material from its Young's modulus (Pa), Poisson ratio and density (kg/m³);
/// sandfish takes the shear modulus G = E/(2(1+ν)).
pub fn material(young_pa: f64, poisson: f64, density: f64) -> Material {
    Material::new(young_pa / (2.0 * (1.0 + poisson)), poisson, density).unwrap()
}

/// Test 1: glass (E 48 GPa, ν 0.20, ρ 2800) and limestone (E 20 GPa, ν 0.25, ρ 2500).
pub fn glass() -> Material {
    material(48e9, 0.20, 2800.0)
}
pub fn limestone() -> Material {
    material(20e9, 0.25, 2500.0)
}
/// Test 2: Al alloy (E 70 GPa, ν 0.30, ρ 2699) and Mg alloy (E 40 GPa, ν 0.35, ρ 1800).
pub fn al_alloy() -> Material {
    material(70e9, 0.30, 2699.0)
}
pub fn mg_alloy() -> Material {
    material(40e9, 0.35, 1800.0)
}
/// Tests 3–4: Al oxide (E 380 GPa, ν 0.23, ρ 4000) and cast iron (E 100 GPa, ν 0.25, ρ 7000).
pub fn al_oxide() -> Material {
    material(380e9, 0.23, 4000.0)
}
pub fn cast_iron() -> Material {
    material(100e9, 0.25, 7000.0)
}

pub fn sphere_mass(m: &Material, r: f64) -> f64 {
    m.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
}

/// Elastic Hertz impact at approach speed v: δ_max = (15 m* v²/(16 E* √R*))^{2/5},
/// F_max = 4/3 E* √R* δ_max^{3/2}, t_c = 2 (δ_max/v) ∫₀¹ dx/√(1 − x^{5/2}) = 2.943275 δ_max/v.
#[derive(Debug, Clone, Copy)]
pub struct HertzImpact {
    pub e_star: f64,
    pub r_star: f64,
    pub m_star: f64,
    pub v: f64,
    pub max_overlap: f64,
    pub max_force: f64,
    pub duration: f64,
}

/// 2 ∫₀¹ dx/√(1 − x^{5/2}) = (4/5) B(2/5, 1/2) = (4/5) Γ(2/5)Γ(1/2)/Γ(9/10) (substituting
/// y = x^{5/2}); Johnson (1985) §11.4 rounds it as 2.87·(16/15)^{2/5} = 2.94.
pub const HERTZ_DURATION_FACTOR: f64 = 2.943_275_184_324_705;

impl HertzImpact {
    pub fn new(e_star: f64, r_star: f64, m_star: f64, v: f64) -> Self {
        let max_overlap = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
        HertzImpact {
            e_star,
            r_star,
            m_star,
            v,
            max_overlap,
            max_force: 4.0 / 3.0 * e_star * r_star.sqrt() * max_overlap.powf(1.5),
            duration: HERTZ_DURATION_FACTOR * max_overlap / v,
        }
    }

    /// Hertz force–time history F(t_k), t_k = k dt, k = 0..n, by RK4 on m* δ'' = −4/3 E*√R* δ^{3/2}
    /// with `sub` substeps per dt (an integration independent of the World's).
    pub fn force_history(&self, dt: f64, n: usize, sub: usize) -> Vec<f64> {
        let k = 4.0 / 3.0 * self.e_star * self.r_star.sqrt() / self.m_star;
        let acc = |d: f64| if d > 0.0 { -k * d.powf(1.5) } else { 0.0 };
        let h = dt / sub as f64;
        let (mut d, mut v) = (0.0f64, self.v);
        let mut out = Vec::with_capacity(n + 1);
        let force = |d: f64| self.m_star * -acc(d);
        out.push(force(d));
        for _ in 0..n {
            for _ in 0..sub {
                let (k1x, k1v) = (v, acc(d));
                let (k2x, k2v) = (v + 0.5 * h * k1v, acc(d + 0.5 * h * k1x));
                let (k3x, k3v) = (v + 0.5 * h * k2v, acc(d + 0.5 * h * k2x));
                let (k4x, k4v) = (v + h * k3v, acc(d + h * k3x));
                d += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
            out.push(force(d));
        }
        out
    }
}

/// What a World impact gave: force history on particle 0 (N, magnitude along the normal, one
/// value per step from first touch), largest overlap, contact duration (zero crossing of the
/// overlap interpolated within the last step), velocities after separation.
#[derive(Debug, Clone)]
pub struct ImpactRecord {
    pub dt: f64,
    pub force: Vec<f64>,
    pub max_overlap: f64,
    pub duration: f64,
    pub velocity_after: Vector3<f64>,
    pub angular_velocity_after: Vector3<f64>,
}

fn pair(e: f64, mu: f64) -> InteractionPair {
    InteractionPair::new(PairFields {
        restitution: e,
        static_friction: mu,
        rolling_friction: 0.0,
        surface_energy_j_m2: 0.0,
        cohesion: CohesionModel::None,
        ..PairFields::default()
    })
    .unwrap()
}

/// Runs from first touch (overlap exactly 0 at t = 0) to separation. `overlap` and `normal_force`
/// read the World; particle 0 is the one reported.
fn record(
    world: &mut World,
    overlap: impl Fn(&World) -> f64,
    normal_force: impl Fn(&World) -> f64,
) -> ImpactRecord {
    let dt = world.time_step();
    let mut force = vec![0.0];
    let mut max_overlap: f64 = 0.0;
    let mut prev = 0.0;
    let mut duration = f64::NAN;
    for _ in 0..10_000_000u64 {
        world.step().unwrap();
        let d = overlap(world);
        if d <= 0.0 && world.step_count() > 1 {
            duration = world.time() - dt * d / (d - prev);
            force.push(0.0);
            break;
        }
        force.push(normal_force(world));
        max_overlap = max_overlap.max(d);
        prev = d;
    }
    let p = world.particles();
    let s = p.slot_of(0).unwrap();
    ImpactRecord {
        dt,
        force,
        max_overlap,
        duration,
        velocity_after: p.velocity[s],
        angular_velocity_after: p.angular_velocity[s],
    }
}

/// Two identical spheres of radius r head-on along x, each at speed v (relative 2v), touching
/// at t = 0; restitution e, frictionless.
pub fn head_on(material: Material, r: f64, v: f64, e: f64, dt: f64) -> ImpactRecord {
    head_on_with(Integrator::VelocityVerlet, material, r, v, e, dt)
}

/// [`head_on`] with a chosen integrator.
pub fn head_on_with(
    integrator: Integrator,
    material: Material,
    r: f64,
    v: f64,
    e: f64,
    dt: f64,
) -> ImpactRecord {
    let mut b = WorldBuilder::new();
    let m = b.add_material(material);
    b.set_interaction(m, m, pair(e, 0.0));
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(-r, 0.0, 0.0), r, m)
            .with_velocity(Vector3::new(v, 0.0, 0.0)),
    );
    b.add_sphere(
        SphereSpec::at_rest(Vector3::new(r, 0.0, 0.0), r, m)
            .with_velocity(Vector3::new(-v, 0.0, 0.0)),
    );
    b.time_step(dt)
        .integrator(integrator)
        .max_impact_velocity(2.0 * v)
        .domain(Vector3::repeat(-4.0 * r), Vector3::repeat(4.0 * r));
    let mut world = b.build().unwrap();
    let overlap = |w: &World| {
        let p = w.particles();
        let (a, c) = (p.slot_of(0).unwrap(), p.slot_of(1).unwrap());
        p.radius[a] + p.radius[c] - (p.position[a] - p.position[c]).norm()
    };
    let force = |w: &World| {
        let p = w.particles();
        -p.force[p.slot_of(0).unwrap()].x
    };
    record(&mut world, overlap, force)
}

/// A sphere of radius r touching the plane z = 0 (same material) at t = 0 with velocity
/// `velocity`, no spin, no gravity; restitution e, sliding friction μ.
pub fn onto_plane(
    material: Material,
    r: f64,
    velocity: Vector3<f64>,
    e: f64,
    mu: f64,
    dt: f64,
) -> ImpactRecord {
    onto_plane_with(Integrator::VelocityVerlet, material, r, velocity, e, mu, dt)
}

/// [`onto_plane`] with a chosen integrator.
pub fn onto_plane_with(
    integrator: Integrator,
    material: Material,
    r: f64,
    velocity: Vector3<f64>,
    e: f64,
    mu: f64,
    dt: f64,
) -> ImpactRecord {
    let mut b = WorldBuilder::new();
    let m = b.add_material(material);
    b.set_interaction(m, m, pair(e, mu));
    b.add_sphere(SphereSpec::at_rest(Vector3::new(0.0, 0.0, r), r, m).with_velocity(velocity));
    b.add_wall(Wall::new(
        WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap(),
        m,
    ));
    b.time_step(dt)
        .integrator(integrator)
        .max_impact_velocity(velocity.norm())
        .domain(Vector3::repeat(-4.0 * r), Vector3::repeat(4.0 * r));
    let mut world = b.build().unwrap();
    let overlap = |w: &World| {
        let p = w.particles();
        let s = p.slot_of(0).unwrap();
        p.radius[s] - p.position[s].z
    };
    let force = |w: &World| {
        let p = w.particles();
        p.force[p.slot_of(0).unwrap()].z
    };
    record(&mut world, overlap, force)
}

/// Reference Hertz impact of two spheres of radius r and one material at relative speed v.
pub fn hertz_two_spheres(material: &Material, r: f64, v: f64) -> HertzImpact {
    let m = sphere_mass(material, r);
    HertzImpact::new(
        effective_young_modulus(material, material),
        0.5 * r,
        0.5 * m,
        v,
    )
}

/// Reference Hertz impact of a sphere on a plane of the same material at speed v.
pub fn hertz_sphere_plane(material: &Material, r: f64, v: f64) -> HertzImpact {
    HertzImpact::new(
        effective_young_modulus(material, material),
        r,
        sphere_mass(material, r),
        v,
    )
}

/// Rigid-body oblique impact of a solid sphere (I = 2/5 mR²) on a plane with normal restitution
/// e and Coulomb friction μ, incidence θ from the normal, speed V, no initial spin.
/// Returns (tangential restitution v_t'/v_t, R ω' / V, contact-point rebound angle (rad)).
/// Gross sliding (tan θ ≥ 7/2 μ(1+e)): Δv_t = −μ(1+e) v_n, R Δω = 5/2 μ(1+e) v_n;
/// otherwise sliding stops and the sphere leaves rolling: v_t' = R ω' = 5/7 v_t.
pub fn rigid_oblique(e: f64, mu: f64, theta: f64) -> (f64, f64, f64) {
    let (vn, vt) = (theta.cos(), theta.sin());
    let jt = mu * (1.0 + e) * vn; // tangential impulse per unit mass if sliding throughout
    if vt >= 3.5 * jt {
        let vt_after = vt - jt;
        let spin = 2.5 * jt;
        (vt_after / vt, spin, ((vt_after - spin) / (e * vn)).atan())
    } else {
        (5.0 / 7.0, 5.0 / 7.0 * vt, 0.0)
    }
}

/// (tangential restitution, R ω'/V, contact-point rebound angle) of a World impact at incidence
/// θ (sphere moving +x, falling −z): v_t' = v_x', ω' = ω_y', u' = v_x' − R ω_y', angle atan(u'/v_z').
pub fn oblique_outcome(rec: &ImpactRecord, r: f64, speed: f64, theta: f64) -> (f64, f64, f64) {
    let v = rec.velocity_after;
    let w = rec.angular_velocity_after;
    let vt_in = speed * theta.sin();
    let u = v.x - r * w.y;
    (v.x / vt_in, r * w.y / speed, (u / v.z).atan())
}
