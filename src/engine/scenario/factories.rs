//! `[[factories]]`: random non-overlapping fills of a box or vertical cylinder
//! ([`crate::engine::factory::fill_region`]). Each region lies inside the domain, apart from the
//! other regions and from the explicit particles; a fill that cannot fit is refused before it is
//! tried.

use nalgebra::Vector3;

use super::fields::{at, finite3, inside, positive, v3};
use super::materials::Materials;
use super::schema::{FactoryEntry, RegionEntry, SizeDistributionEntry};
use crate::engine::factory::{
    FillSpec, FillTarget, Region, SizeClass, SizeDistribution, fill_region, sphere_volume_m3,
};
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::walls::{Wall, WallShape};
use crate::{Result, SandfishError};

/// Largest number of particles one factory may generate.
const MAX_FACTORY_PARTICLES: f64 = 1e8;

/// Largest solid volume a fill may ask for, as a fraction of its region: the densest packing of
/// equal spheres, π/(3√2) = 0.7405 (Kepler's conjecture, proved by Hales 2005), rounded down.
const DENSEST_PACKING: f64 = 0.74;

/// Largest `packing_fraction` a random sequential fill is asked for. The fill jams below it:
/// measured with 10 000 trials per particle in a 38 × 38 × 39 mm box, equal 2 mm spheres reach
/// 0.30 (0.307 at jamming) and the 1/2/3 mm sandy loam 0.40 (jamming near 0.38–0.385 when more is
/// asked); the random-sequential-addition limit of equal spheres in an unbounded region is
/// 0.384. Denser beds are made by letting a loose fill settle under gravity
/// (`docs/scenario-format.md`, "Factories").
pub const MAX_FILL_PACKING_FRACTION: f64 = 0.45;

/// The spheres of every factory, in file order; `explicit` are the `[[particles]]` spheres
/// the regions must keep clear of, `walls` the walls whose infinite planes they must lie inside.
/// Every region is checked before the first fill starts.
pub(super) fn factory_spheres(
    factories: &[FactoryEntry],
    materials: &Materials,
    domain: &(Vector3<f64>, Vector3<f64>),
    explicit: &[SphereSpec],
    walls: &[Wall],
) -> Result<Vec<SphereSpec>> {
    let regions = validate_regions(factories, domain, explicit)?;
    for (k, region) in regions.iter().enumerate() {
        check_inside_planes(&format!("factories[{k}].region"), region, walls)?;
    }
    let mut spheres = Vec::new();
    for (k, (f, region)) in factories.iter().zip(regions).enumerate() {
        let path = format!("factories[{k}]");
        let m = materials.index(&format!("{path}.material"), &f.material)?;
        spheres.extend(fill(&path, f, region, m, &materials.materials[m])?);
    }
    Ok(spheres)
}

/// One factory's fill of `region` with particles of material `material_index`.
fn fill(
    path: &str,
    f: &FactoryEntry,
    region: Region,
    material_index: usize,
    material: &Material,
) -> Result<Vec<SphereSpec>> {
    finite3(&format!("{path}.velocity_m_s"), f.velocity_m_s)?;
    let dpath = format!("{path}.size_distribution");
    let distribution = size_distribution(&dpath, &f.size_distribution)?;
    let target = fill_target(path, f, material)?;
    check_fill_request(path, &distribution, &region, target)?;
    let attempts = f.max_attempts_per_particle.unwrap_or(10_000);
    if !(1..=1_000_000).contains(&attempts) {
        return Err(SandfishError::invalid(
            format!("{path}.max_attempts_per_particle"),
            attempts,
            "1 ..= 1000000",
        ));
    }
    let packing = fill_region(&FillSpec {
        distribution,
        region,
        target,
        seed: f.seed,
        max_attempts_per_particle: attempts as usize,
    })
    .map_err(|e| in_user_keys(path, f, e))?;
    let v = v3(f.velocity_m_s);
    Ok(packing
        .sphere_specs(material_index)
        .into_iter()
        .map(|s| s.with_velocity(v))
        .collect())
}

/// A fill error with the factory's internal field names replaced by the keys of the file: the
/// target (`factories[k].packing_fraction`, `.count` or `.mass_kg`) with the value as written,
/// and a size class by its `size_distribution` entry.
fn in_user_keys(path: &str, f: &FactoryEntry, e: SandfishError) -> SandfishError {
    let SandfishError::InvalidParameter {
        field,
        value,
        allowed,
    } = e
    else {
        return at(path, e);
    };
    let (key, value) = if field == "factory.target" {
        match (f.count, f.mass_kg, f.packing_fraction) {
            (Some(n), _, _) => ("count".to_string(), n.to_string()),
            (_, Some(m), _) => ("mass_kg".to_string(), format!("{m} kg")),
            (_, _, Some(phi)) => ("packing_fraction".to_string(), phi.to_string()),
            _ => ("region".to_string(), value),
        }
    } else if let Some(class) = field.strip_prefix("factory.size_classes") {
        let class = class.trim_end_matches(".diameter_m");
        (format!("size_distribution.diameter_m{class}"), value)
    } else {
        (field.trim_start_matches("factory.").to_string(), value)
    };
    SandfishError::invalid(format!("{path}.{key}"), value, allowed)
}

/// The size distribution of the entry at `dpath`.
fn size_distribution(dpath: &str, entry: &SizeDistributionEntry) -> Result<SizeDistribution> {
    let distribution = match entry {
        SizeDistributionEntry::Constant { diameter_m } => {
            positive(&format!("{dpath}.diameter_m"), *diameter_m)?;
            SizeDistribution::new(vec![SizeClass {
                diameter_m: *diameter_m,
                mass_fraction: 1.0,
            }])
        }
        SizeDistributionEntry::Classes {
            diameter_m,
            mass_fraction,
            scale,
        } => {
            positive(&format!("{dpath}.scale"), *scale)?;
            if diameter_m.len() != mass_fraction.len() {
                return Err(SandfishError::invalid(
                    format!("{dpath}.mass_fraction"),
                    format!(
                        "{} values for {} diameters",
                        mass_fraction.len(),
                        diameter_m.len()
                    ),
                    "one mass fraction per diameter",
                ));
            }
            let pairs: Vec<(f64, f64)> = diameter_m
                .iter()
                .cloned()
                .zip(mass_fraction.iter().cloned())
                .collect();
            SizeDistribution::from_pairs(&pairs).and_then(|d| d.with_diameters_scaled(*scale))
        }
    };
    distribution.map_err(|e| at(dpath, e))
}

/// What the fill aims at: exactly one of `count`, `mass_kg`, `packing_fraction`.
fn fill_target(path: &str, f: &FactoryEntry, material: &Material) -> Result<FillTarget> {
    match (f.count, f.mass_kg, f.packing_fraction) {
        (Some(n), None, None) if (1..=100_000_000).contains(&n) => {
            Ok(FillTarget::Count(n as usize))
        }
        (Some(n), None, None) => Err(SandfishError::invalid(
            format!("{path}.count"),
            n,
            "1 ..= 100000000",
        )),
        (None, Some(m), None) => Ok(FillTarget::Mass {
            total_kg: positive(&format!("{path}.mass_kg"), m)?,
            density_kg_m3: material.density_kg_m3,
        }),
        (None, None, Some(phi)) if phi > 0.0 && phi <= MAX_FILL_PACKING_FRACTION => {
            Ok(FillTarget::PackingFraction(phi))
        }
        (None, None, Some(phi)) => Err(SandfishError::invalid(
            format!("{path}.packing_fraction"),
            phi,
            format!(
                "in (0, {MAX_FILL_PACKING_FRACTION}]: a random fill jams near 0.30 (equal spheres) \
                 to 0.40 (the 1/2/3 mm sandy loam); fill looser and let the bed settle under gravity"
            ),
        )),
        _ => Err(SandfishError::invalid(
            path,
            "several or none of count, mass_kg, packing_fraction",
            "exactly one of count, mass_kg or packing_fraction",
        )),
    }
}

/// Refuses a fill that cannot fit before trying it: a solid volume above the densest packing
/// of the region (φ = 0.74) or more than [`MAX_FACTORY_PARTICLES`] particles.
fn check_fill_request(
    path: &str,
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> Result<()> {
    let (particles, solid_m3) = particles_and_solid_volume(distribution, region, target);
    let capacity = DENSEST_PACKING * region.volume_m3();
    // NaN (e.g. 0/0 volumes) must be refused too, hence `is_nan() ||`.
    if solid_m3.is_nan() || solid_m3 > capacity {
        return Err(SandfishError::invalid(
            path,
            format!("solid volume {solid_m3:.4e} m^3"),
            format!("at most 0.74 x the region volume = {capacity:.4e} m^3"),
        ));
    }
    if particles.is_nan() || particles > MAX_FACTORY_PARTICLES {
        return Err(SandfishError::invalid(
            path,
            format!("{particles:.4e} particles"),
            format!("at most {MAX_FACTORY_PARTICLES:e} particles per factory"),
        ));
    }
    Ok(())
}

/// Expected number of particles and solid volume (m³) of a fill: N = Σ count, or for a solid
/// volume V_s (mass/ρ, or φ × region volume) N = V_s Σ_i w_i / v_i over classes of mass
/// fraction w_i and sphere volume v_i.
fn particles_and_solid_volume(
    distribution: &SizeDistribution,
    region: &Region,
    target: FillTarget,
) -> (f64, f64) {
    let classes = distribution.classes();
    let volumes: Vec<f64> = classes
        .iter()
        .map(|c| sphere_volume_m3(c.diameter_m))
        .collect();
    let per_volume = || -> f64 {
        classes
            .iter()
            .zip(&volumes)
            .map(|(c, v)| c.mass_fraction / v)
            .sum()
    };
    match target {
        FillTarget::Count(n) => {
            let mean: f64 = distribution
                .number_fractions()
                .iter()
                .zip(&volumes)
                .map(|(p, v)| p * v)
                .sum();
            (n as f64, n as f64 * mean)
        }
        FillTarget::Mass {
            total_kg,
            density_kg_m3,
        } => {
            let solid = total_kg / density_kg_m3;
            (solid * per_volume(), solid)
        }
        FillTarget::PackingFraction(phi) => {
            let solid = phi * region.volume_m3();
            (solid * per_volume(), solid)
        }
    }
}

/// The fill region of an entry.
fn region_of(e: &RegionEntry) -> Region {
    match *e {
        RegionEntry::Box { min_m, max_m } => Region::Box {
            min_m: v3(min_m),
            max_m: v3(max_m),
        },
        RegionEntry::Cylinder {
            base_center_m,
            radius_m,
            height_m,
        } => Region::Cylinder {
            base_center_m: v3(base_center_m),
            radius_m,
            height_m,
        },
    }
}

/// Each factory region: non-empty, inside the domain, disjoint from the other regions and from
/// the explicit particles.
fn validate_regions(
    factories: &[FactoryEntry],
    domain: &(Vector3<f64>, Vector3<f64>),
    explicit: &[SphereSpec],
) -> Result<Vec<Region>> {
    let mut regions: Vec<Region> = Vec::new();
    for (k, f) in factories.iter().enumerate() {
        let path = format!("factories[{k}].region");
        let region = region_of(&f.region);
        region.validate().map_err(|e| match e {
            SandfishError::InvalidParameter { value, allowed, .. } => SandfishError::invalid(
                path.clone(),
                value,
                format!("a non-empty region: {allowed}"),
            ),
            other => other,
        })?;
        let (lo, hi) = region.bounding_box();
        if !(inside(&lo, domain) && inside(&hi, domain)) {
            return Err(SandfishError::invalid(
                path,
                format!("bounding box {:?}..{:?}", lo.as_slice(), hi.as_slice()),
                "inside the world domain box",
            ));
        }
        for (j, other) in regions.iter().enumerate() {
            let (olo, ohi) = other.bounding_box();
            if (0..3).all(|a| lo[a] < ohi[a] && olo[a] < hi[a]) && regions_intersect(&region, other)
            {
                return Err(SandfishError::invalid(
                    path,
                    format!("overlaps factories[{j}].region"),
                    "disjoint factory regions",
                ));
            }
        }
        if let Some(p) = explicit
            .iter()
            .position(|s| sphere_touches_region(&s.position, s.radius_m, &region))
        {
            return Err(SandfishError::invalid(
                path,
                format!("contains particles[{p}]"),
                "a region free of explicit particles",
            ));
        }
        regions.push(region);
    }
    Ok(regions)
}

/// Whether two regions share volume (boxes exactly; a cylinder by its bounding box in z and its
/// disc in x–y).
fn regions_intersect(a: &Region, b: &Region) -> bool {
    let (alo, ahi) = a.bounding_box();
    let (blo, bhi) = b.bounding_box();
    if !(alo.z < bhi.z && blo.z < ahi.z) {
        return false;
    }
    let disc_box = |c: &Vector3<f64>, r: f64, lo: &Vector3<f64>, hi: &Vector3<f64>| {
        let dx = (lo.x - c.x).max(0.0).max(c.x - hi.x);
        let dy = (lo.y - c.y).max(0.0).max(c.y - hi.y);
        dx * dx + dy * dy < r * r
    };
    match (a, b) {
        (Region::Box { .. }, Region::Box { .. }) => {
            (0..2).all(|k| alo[k] < bhi[k] && blo[k] < ahi[k])
        }
        (
            Region::Cylinder {
                base_center_m: c,
                radius_m: r,
                ..
            },
            Region::Box { .. },
        ) => disc_box(c, *r, &blo, &bhi),
        (
            Region::Box { .. },
            Region::Cylinder {
                base_center_m: c,
                radius_m: r,
                ..
            },
        ) => disc_box(c, *r, &alo, &ahi),
        (
            Region::Cylinder {
                base_center_m: c1,
                radius_m: r1,
                ..
            },
            Region::Cylinder {
                base_center_m: c2,
                radius_m: r2,
                ..
            },
        ) => (c1.xy() - c2.xy()).norm() < r1 + r2,
    }
}

/// Whether a sphere reaches into the region's bounding box (conservative for cylinders).
fn sphere_touches_region(x: &Vector3<f64>, r: f64, region: &Region) -> bool {
    let (lo, hi) = region.bounding_box();
    (0..3).all(|k| x[k] + r > lo[k] && x[k] - r < hi[k])
}

/// Refuses a region that reaches behind an infinite plane wall (a `plane` without
/// `half_extent_m`) at its initial placement: particles placed there would start inside the
/// wall and stop the run at its first step. Bounded planes and meshes are left to the first-step
/// check of the world (`Scenario::new`).
fn check_inside_planes(path: &str, region: &Region, walls: &[Wall]) -> Result<()> {
    for (j, wall) in walls.iter().enumerate() {
        let WallShape::Plane {
            point,
            normal,
            bounds: None,
        } = &wall.shape
        else {
            continue;
        };
        let depth = -lowest_height_above(region, point, normal);
        let (lo, hi) = region.bounding_box();
        let tolerance = 1e-9 * (hi - lo).norm();
        if depth > tolerance {
            return Err(SandfishError::invalid(
                path,
                format!(
                    "reaches {depth:.4e} m behind geometry[{j}] (the plane through {:?} m with normal {:?})",
                    point.as_slice(),
                    normal.as_slice()
                ),
                "a region on the inner side of every plane wall (inside the walls)",
            ));
        }
    }
    Ok(())
}

/// The smallest signed distance (m) of a point of `region` from the plane through `point` with
/// unit `normal` (negative: behind it).
fn lowest_height_above(region: &Region, point: &Vector3<f64>, normal: &Vector3<f64>) -> f64 {
    match *region {
        Region::Box { min_m, max_m } => (0..8)
            .map(|c| {
                let corner = Vector3::new(
                    if c & 1 == 0 { min_m.x } else { max_m.x },
                    if c & 2 == 0 { min_m.y } else { max_m.y },
                    if c & 4 == 0 { min_m.z } else { max_m.z },
                );
                (corner - point).dot(normal)
            })
            .fold(f64::INFINITY, f64::min),
        Region::Cylinder {
            base_center_m,
            radius_m,
            height_m,
        } => {
            (base_center_m - point).dot(normal) + (height_m * normal.z).min(0.0)
                - radius_m * normal.xy().norm()
        }
    }
}
