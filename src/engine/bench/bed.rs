//! The benchmark beds: Table 9's soil and steel, the 1/2/3 mm size classes drawn by mass
//! fraction, the layered lattice poured into a steel box and settled with reduced friction, and
//! larger beds tiled from it, alternate tiles mirrored. Each world is an engine scenario.

use std::path::Path;

use nalgebra::Vector3;

use super::{
    BASE_PARTICLES, BED_ASPECT, BenchConfig, JKR_SURFACE_ENERGY, SETTLE_FRICTION, SETTLED_SPEED,
    SIZE_CLASSES,
};
use crate::engine::contact::CohesionModel;
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::error::Result;
use crate::engine::material::Material;
use crate::engine::rng::SplitMix64;
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::{
    GeometryEntry, GuardSection, InteractionEntry, MaterialEntry, OutputSection, ParticleEntry,
    RunSection, ScenarioFile, TimeStepSection, WorldSection,
};
use crate::engine::timestep::rayleigh_time_step;
use crate::engine::world::{DEFAULT_MAX_OVERLAP_FRACTION, World};

/// Table 9 soil: G = 20 MPa, ν = 0.4, ρ = 2100 kg/m³.
pub fn table9_soil() -> Material {
    // Constants inside Material::new's valid ranges.
    Material::new(20e6, 0.4, 2100.0).expect("Table 9 soil is valid")
}

/// Table 9 65Mn steel: G = 79 GPa, ν = 0.3, ρ = 7850 kg/m³.
pub fn table9_steel() -> Material {
    Material::new(79e9, 0.3, 7850.0).expect("Table 9 steel is valid")
}

/// Table 9 pairs (particle–particle, particle–steel); `friction` overrides (μ_s, μ_r) of both.
fn pairs(jkr: bool, friction: Option<(f64, f64)>) -> (InteractionPair, InteractionPair) {
    let (gamma, model) = if jkr {
        (JKR_SURFACE_ENERGY, CohesionModel::JkrEdem)
    } else {
        (0.0, CohesionModel::None)
    };
    // Table 9: particle–particle e 0.187, μs 0.54, μr 0.462; particle–steel e 0.355, μs 0.7, μr 0.5.
    let (pp, pw) = friction.map_or(((0.54, 0.462), (0.7, 0.5)), |f| (f, f));
    // The overrides are the constants above, all finite and >= 0.
    let soil = InteractionPair::new(PairFields {
        restitution: 0.187,
        static_friction: pp.0,
        rolling_friction: pp.1,
        surface_energy_j_m2: gamma,
        cohesion: model,
        ..PairFields::default()
    })
    .expect("Table 9 pair");
    let steel = InteractionPair::new(PairFields {
        restitution: 0.355,
        static_friction: pw.0,
        rolling_friction: pw.1,
        surface_energy_j_m2: gamma,
        cohesion: model,
        ..PairFields::default()
    })
    .expect("Table 9 pair");
    (soil, steel)
}

/// A settled bed: sphere centres and radii, and the box footprint (m).
#[derive(Debug, Clone)]
pub(super) struct Bed {
    pub(super) spheres: Vec<(Vector3<f64>, f64)>,
    pub(super) width: f64,
    pub(super) height: f64,
    pub(super) settle_steps: u64,
}

/// Radii drawn from the mass fractions: number fractions ∝ w_k / d_k³.
fn draw_radii(n: usize, rng: &mut SplitMix64) -> Vec<f64> {
    let weights: Vec<f64> = SIZE_CLASSES.iter().map(|(d, w)| w / d.powi(3)).collect();
    let total: f64 = weights.iter().sum();
    (0..n)
        .map(|_| {
            let mut u = rng.next_f64() * total;
            for (k, w) in weights.iter().enumerate() {
                if u < *w {
                    return 0.5 * SIZE_CLASSES[k].0;
                }
                u -= w;
            }
            0.5 * SIZE_CLASSES[2].0
        })
        .collect()
}

/// Places spheres in loose square layers (in-plane spacing 1.5 d, layer spacing 1.04 d), one
/// size class per layer, choosing for each layer the class with the largest remaining share so
/// that the classes interleave; in-plane jitter ±0.2 d and a random offset per layer, so that
/// the spheres fall into each other's hollows instead of standing in columns (with the high
/// rolling friction of Table 9, a simple-cubic stack would stand).
fn layered_lattice(radii: &[f64], width: f64, rng: &mut SplitMix64) -> Vec<(Vector3<f64>, f64)> {
    let mut by_class: Vec<Vec<f64>> = vec![Vec::new(); SIZE_CLASSES.len()];
    for &r in radii {
        let k = SIZE_CLASSES
            .iter()
            .position(|(d, _)| (0.5 * d - r).abs() < 1e-12)
            .unwrap_or(0);
        by_class[k].push(r);
    }
    let totals: Vec<usize> = by_class.iter().map(Vec::len).collect();
    let mut placed = Vec::with_capacity(radii.len());
    let mut z = 0.0;
    while let Some(k) = (0..by_class.len())
        .filter(|&k| !by_class[k].is_empty())
        .max_by(|&a, &b| {
            let share = |k: usize| by_class[k].len() as f64 / totals[k] as f64;
            share(a).total_cmp(&share(b)).then(b.cmp(&a))
        })
    {
        let d = SIZE_CLASSES[k].0;
        let spacing = 1.5 * d;
        let per_row = ((width - 0.5 * d) / spacing).floor().max(1.0) as usize;
        let offset = [rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.5)]
            .map(|o| o * (width - per_row as f64 * spacing));
        for i in 0..per_row * per_row {
            let Some(r) = by_class[k].pop() else { break };
            let jitter = |rng: &mut SplitMix64| rng.uniform(-0.2, 0.2) * d;
            let x = offset[0] + 0.5 * spacing + (i % per_row) as f64 * spacing + jitter(rng);
            let y = offset[1] + 0.5 * spacing + (i / per_row) as f64 * spacing + jitter(rng);
            placed.push((Vector3::new(x, y, z + 0.52 * d), r));
        }
        z += 1.04 * d;
    }
    placed
}

/// A world of `spheres` at rest in a steel box of footprint `lx` × `ly` (open top): the
/// scenario of Table 9's soil and steel, the soil–soil and soil–steel pairs, the spheres as
/// explicit particles (a settled or tiled bed keeps the overlaps of its packing), the box's five
/// planes and the bench's neighbour settings.
pub(super) fn box_world(
    spheres: &[(Vector3<f64>, f64)],
    size_m: [f64; 3],
    jkr: bool,
    friction: Option<(f64, f64)>,
    config: &BenchConfig,
) -> Result<World> {
    let [lx, ly, height] = size_m;
    let (pp, pw) = pairs(jkr, friction);
    let r_min = 0.5 * SIZE_CLASSES[0].0;
    let plane = |point: [f64; 3], normal: [f64; 3]| GeometryEntry::Plane {
        material: "steel".into(),
        point_m: point,
        normal,
        half_extent_m: None,
        u_axis: None,
        motion: None,
    };
    let margin = 0.01;
    let file = ScenarioFile {
        name: "bench_bed".into(),
        description: String::new(),
        world: WorldSection {
            gravity_m_s2: [0.0, 0.0, -9.81],
            domain_min_m: [-margin; 3],
            domain_max_m: [lx + margin, ly + margin, height + margin],
            rolling_resistance: config.rolling_resistance,
            twisting_resistance: config.twisting_resistance,
            skin_m: config.skin_fraction.map(|f| f * r_min),
            sort_by_cell: Some(config.sort_by_cell),
            ..WorldSection::default()
        },
        // The paper's step: 10 % of the Rayleigh step of the smallest sphere.
        time_step: TimeStepSection {
            seconds: Some(0.1 * rayleigh_time_step(r_min, &table9_soil())),
            rayleigh_fraction: None,
            max_impact_velocity_m_s: Some(2.0),
        },
        run: RunSection {
            duration_s: None,
            steps: Some(1),
        },
        materials: vec![
            MaterialEntry::of("soil", &table9_soil()),
            MaterialEntry::of("steel", &table9_steel()),
        ],
        interactions: vec![
            InteractionEntry::of(["soil", "soil"], &pp),
            InteractionEntry::of(["soil", "steel"], &pw),
        ],
        particles: spheres
            .iter()
            .map(|&(x, r)| ParticleEntry {
                material: "soil".into(),
                radius_m: r,
                position_m: [x.x, x.y, x.z],
                velocity_m_s: [0.0; 3],
                angular_velocity_rad_s: [0.0; 3],
                fixed: false,
            })
            .collect(),
        factories: Vec::new(),
        geometry: vec![
            plane([0.0; 3], [0.0, 0.0, 1.0]),
            plane([0.0; 3], [1.0, 0.0, 0.0]),
            plane([lx, 0.0, 0.0], [-1.0, 0.0, 0.0]),
            plane([0.0; 3], [0.0, 1.0, 0.0]),
            plane([0.0, ly, 0.0], [0.0, -1.0, 0.0]),
        ],
        outflow: None,
        guards: GuardSection {
            max_initial_overlap_fraction: DEFAULT_MAX_OVERLAP_FRACTION,
            ..GuardSection::default()
        },
        output: OutputSection::default(),
    };
    Scenario::new(file, Path::new("."), "bench bed")?.build_world()
}

/// Mean speed of the particles (m/s).
fn mean_speed(world: &World) -> f64 {
    let p = world.particles();
    p.velocity.iter().map(|v| v.norm()).sum::<f64>() / p.len().max(1) as f64
}

/// Width (m) of the square base box for spheres of `radii`: settled solid fraction ≈ 0.6 and
/// height = [`BED_ASPECT`] × width, so width³ = V_s / (0.6 · aspect).
fn base_width(radii: &[f64]) -> f64 {
    let solid: f64 = radii
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    (solid / (0.6 * BED_ASPECT)).cbrt()
}

/// Pours and settles the base bed with [`SETTLE_FRICTION`], so that it packs densely (a
/// frictional pour with Table 9's high rolling friction arches and stays loose).
pub(super) fn settle_base_bed(jkr: bool, seed: u64) -> Result<Bed> {
    let mut rng = SplitMix64::new(seed);
    let radii = draw_radii(BASE_PARTICLES, &mut rng);
    let width = base_width(&radii);
    let spheres = layered_lattice(&radii, width, &mut rng);
    let top = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    let mut world = box_world(
        &spheres,
        [width, width, top],
        jkr,
        Some(SETTLE_FRICTION),
        &BenchConfig::default(),
    )?;
    let max_steps = 200_000;
    while world.step_count() < max_steps {
        world.run(1000)?;
        if mean_speed(&world) < SETTLED_SPEED {
            break;
        }
    }
    let p = world.particles();
    let spheres: Vec<(Vector3<f64>, f64)> = (0..p.len() as u32)
        .map(|id| {
            let s = p.slot_of(id).expect("every id has a slot");
            (p.position[s], p.radius[s])
        })
        .collect();
    let height = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    Ok(Bed {
        spheres,
        width,
        height,
        settle_steps: world.step_count(),
    })
}

/// Tiles per side for `tiles` copies: nx the largest divisor of `tiles` not above √tiles.
pub(super) fn tiling(tiles: usize) -> (usize, usize) {
    let ny = (1..=tiles)
        .filter(|d| tiles.is_multiple_of(*d) && d * d <= tiles)
        .max()
        .unwrap_or(1);
    (tiles / ny, ny)
}

/// `nx` × `ny` copies of the base bed side by side. Odd tiles are mirrored (x → w − x,
/// y → w − y), so that a sphere that leaned on a side wall of the base box meets its own mirror
/// image across the tile boundary: with R* = r/2, E*_pp and overlap 2δ that pair contact carries
/// the same normal force as the wall contact did (E*_pw ≈ 2 E*_pp), and the interface keeps the
/// settled bed's force balance instead of opening and loosening (unmirrored tiles lost a third
/// of the contacts at 200 000: 2C/N 2.7 against 4.3).
pub(super) fn tile_bed(base: &Bed, nx: usize, ny: usize) -> Vec<(Vector3<f64>, f64)> {
    let w = base.width;
    let fold = |c: f64, t: usize| {
        let local = if t % 2 == 1 { w - c } else { c };
        local + t as f64 * w
    };
    let mut spheres = Vec::with_capacity(base.spheres.len() * nx * ny);
    for tx in 0..nx {
        for ty in 0..ny {
            spheres.extend(
                base.spheres
                    .iter()
                    .map(|&(x, r)| (Vector3::new(fold(x.x, tx), fold(x.y, ty), x.z), r)),
            );
        }
    }
    spheres
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    #[test]
    fn tilings() {
        assert_eq!(tiling(1), (1, 1));
        assert_eq!(tiling(10), (5, 2));
        assert_eq!(tiling(100), (10, 10));
    }

    pub(in crate::engine::bench) fn two_sphere_bed() -> Bed {
        Bed {
            // One sphere leaning on the x = w wall (overlap 1 µm), one inside.
            spheres: vec![
                (Vector3::new(0.01 - 0.001 + 1e-6, 0.004, 0.001), 0.001),
                (Vector3::new(0.003, 0.002, 0.0005), 0.0005),
            ],
            width: 0.01,
            height: 0.002,
            settle_steps: 0,
        }
    }

    #[test]
    fn mirrored_tiles_turn_wall_contacts_into_pair_contacts() {
        let base = two_sphere_bed();
        let tiles = tile_bed(&base, 2, 1);
        assert_eq!(tiles.len(), 4);
        // The wall-leaning sphere and its mirror image face each other across x = w with twice
        // the wall overlap, at the same y and z (mirroring is exact up to one rounding of w − x).
        let (a, b) = (tiles[0].0, tiles[2].0);
        let overlap = 2.0 * 0.001 - (b - a).norm();
        assert!((overlap - 2e-6).abs() < 1e-15, "overlap {overlap}");
        assert_eq!((a.y, a.z), (b.y, b.z));
        // Every sphere stays inside the tiled box, up to the 1 µm it leaned into the wall.
        for (x, r) in &tiles {
            assert!(x.x - r >= -1e-6 && x.x + r <= 0.02 + 1e-6, "{x:?}");
        }
    }

    #[test]
    fn radii_follow_mass_fractions() {
        let mut rng = SplitMix64::new(5);
        let radii = draw_radii(200_000, &mut rng);
        let total: f64 = radii.iter().map(|r| r.powi(3)).sum();
        for (d, w) in SIZE_CLASSES {
            let share: f64 = radii
                .iter()
                .filter(|&&r| (r - 0.5 * d).abs() < 1e-12)
                .map(|r| r.powi(3))
                .sum::<f64>()
                / total;
            // Sampling error of a mass share from 2e5 draws dominated by the rare large
            // spheres (~28 000): relative ~1/√28000 ≈ 0.6 %, so 3 % of w is > 4σ.
            assert!(
                (share / w - 1.0).abs() < 0.03,
                "d {d}: share {share} vs {w}"
            );
        }
    }
}
