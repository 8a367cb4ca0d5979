//! `[[geometry]]`: the walls. Planes and rectangles, the paper's generated tools (wedge,
//! serrated wedge, sandfish body, repose cylinder, soil bin) and STL meshes, each with a
//! placement and a prescribed motion. The bytes of every STL file read go into the scenario
//! hash.

use nalgebra::{Rotation3, Unit, Vector3};
use std::path::{Path, PathBuf};

use super::fields::{at, finite3, strip, v3};
use super::materials::Materials;
use super::schema::{GeometryEntry, MotionEntry, Placement, Vec3};
use crate::engine::geometry::TriangleMesh;
use crate::engine::geometry::motion::{Motion, TravellingWave};
use crate::engine::geometry::shapes::NamedShape;
use crate::engine::geometry::stl::{metres_per_unit, parse_stl};
use crate::engine::walls::{Wall, WallMotion, WallShape};
use crate::{Result, SandfishError};

/// The walls of `entries` in file order; the bytes of the STL files they read are appended to
/// `stl_bytes`. Relative STL paths are taken from `base_dir`.
pub(super) fn walls(
    entries: &[GeometryEntry],
    base_dir: &Path,
    materials: &Materials,
    stl_bytes: &mut Vec<u8>,
) -> Result<Vec<Wall>> {
    let mut walls = Vec::new();
    for (k, g) in entries.iter().enumerate() {
        let path = format!("geometry[{k}]");
        walls.push(wall(&path, g, base_dir, materials, stl_bytes)?);
    }
    Ok(walls)
}

/// The wall of one `[[geometry]]` entry at `path`.
// One short arm per geometry kind (about 85 lines): the kinds read best side by side.
fn wall(
    path: &str,
    g: &GeometryEntry,
    base_dir: &Path,
    materials: &Materials,
    stl_bytes: &mut Vec<u8>,
) -> Result<Wall> {
    let mat = |name: &str| materials.index(&format!("{path}.material"), name);
    let named = |shape: NamedShape| shape.generate().map_err(|e| at(path, e));
    match g {
        GeometryEntry::Plane {
            material,
            point_m,
            normal,
            half_extent_m,
            u_axis,
            motion,
        } => {
            let m = mat(material)?;
            let shape = plane_shape(path, *point_m, *normal, *half_extent_m, *u_axis)?;
            let (rigid, _) = motions(path, motion, false)?;
            Ok(Wall::new(shape, m).with_motion(rigid))
        }
        GeometryEntry::Wedge {
            material,
            alpha_deg,
            placement,
            motion,
        } => {
            let mesh = named(wedge(path, *alpha_deg)?)?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, false))
        }
        GeometryEntry::SerratedWedge {
            material,
            variant,
            placement,
            motion,
        } => {
            let mesh = named(serrated_wedge(path, variant)?)?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, false))
        }
        GeometryEntry::SandfishBody {
            material,
            placement,
            motion,
        } => {
            let mesh = named(NamedShape::SandfishBody)?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, false))
        }
        GeometryEntry::Cylinder {
            material,
            placement,
            motion,
        } => {
            let mesh = named(NamedShape::Cylinder)?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, false))
        }
        GeometryEntry::Bin {
            material,
            placement,
        } => {
            let mesh = named(NamedShape::Bin)?;
            mesh_wall(path, mesh, placement, &None, (mat(material)?, false))
        }
        GeometryEntry::Mesh {
            material,
            vertices_m,
            triangles,
            placement,
            motion,
        } => {
            let vertices = vertices_m.iter().map(|&v| v3(v)).collect();
            let mesh = TriangleMesh::new(path, vertices, triangles.clone())?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, true))
        }
        GeometryEntry::Stl {
            material,
            path: file,
            unit,
            placement,
            motion,
        } => {
            let mesh = stl_mesh(path, base_dir, file, unit, stl_bytes)?;
            mesh_wall(path, mesh, placement, motion, (mat(material)?, false))
        }
    }
}

/// An infinite plane, or with `half_extent_m` and `u_axis` a rectangle.
fn plane_shape(
    path: &str,
    point_m: Vec3,
    normal: Vec3,
    half_extent_m: Option<[f64; 2]>,
    u_axis: Option<Vec3>,
) -> Result<WallShape> {
    finite3(&format!("{path}.point_m"), point_m)?;
    match (half_extent_m, u_axis) {
        (None, None) => WallShape::plane(v3(point_m), v3(normal)),
        (Some([hu, hv]), Some(u)) => WallShape::rectangle(v3(point_m), v3(normal), v3(u), hu, hv),
        _ => {
            return Err(SandfishError::invalid(
                format!("{path}.half_extent_m"),
                "half_extent_m without u_axis or u_axis without half_extent_m",
                "both (a rectangle) or neither (an infinite plane)",
            ));
        }
    }
    // The wall's own field names (`wall.normal`) become the entry's keys (`geometry[0].normal`).
    .map_err(|e| match e {
        SandfishError::InvalidParameter {
            field,
            value,
            allowed,
        } => SandfishError::invalid(
            format!("{path}.{}", field.trim_start_matches("wall.")),
            value,
            allowed,
        ),
        other => other,
    })
}

/// The smooth wedge of included angle `alpha_deg` ∈ [20°, 90°].
fn wedge(path: &str, alpha_deg: f64) -> Result<NamedShape> {
    if !(20.0..=90.0).contains(&alpha_deg) {
        return Err(SandfishError::invalid(
            format!("{path}.alpha_deg"),
            alpha_deg,
            "in [20, 90] degrees",
        ));
    }
    Ok(NamedShape::Wedge { alpha_deg })
}

/// The serrated wedge of Figure 11 variant `a`–`h`.
fn serrated_wedge(path: &str, variant: &str) -> Result<NamedShape> {
    let mut chars = variant.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) if ('a'..='h').contains(&c) => Ok(NamedShape::Serrated { variant: c }),
        _ => Err(SandfishError::invalid(
            format!("{path}.variant"),
            format!("\"{variant}\""),
            "one letter a-h (Figure 11)",
        )),
    }
}

/// The mesh of the STL file `file` (relative to `base_dir`) in `unit`; its bytes are appended
/// to `stl_bytes`.
fn stl_mesh(
    path: &str,
    base_dir: &Path,
    file: &str,
    unit: &str,
    stl_bytes: &mut Vec<u8>,
) -> Result<TriangleMesh> {
    let scale = metres_per_unit(unit).map_err(|e| at(&format!("{path}.unit"), strip(e)))?;
    let full: PathBuf = base_dir.join(file);
    let bytes = std::fs::read(&full).map_err(|e| {
        SandfishError::invalid(
            format!("{path}.path"),
            format!("\"{}\"", full.display()),
            format!("a readable STL file ({e})"),
        )
    })?;
    stl_bytes.extend_from_slice(&bytes);
    parse_stl(&full.display().to_string(), &bytes, scale)
}

/// A mesh wall of `material`: the mesh as generated or read is the body frame, placed in the
/// world at x = R b + T by `placement`. A rigid mesh's vertices are moved to the placement (its
/// rigid motion then starts from R = I, T = 0) unless `keep_body_frame` (the inline `mesh`
/// kind); a deforming mesh keeps the body frame, where its travelling wave acts, so the
/// placement does not change the wave's phase or direction.
fn mesh_wall(
    path: &str,
    mut mesh: TriangleMesh,
    placement: &Placement,
    motion: &Option<MotionEntry>,
    (material, keep_body_frame): (usize, bool),
) -> Result<Wall> {
    let (rotation, translation) = placement_transform(path, placement)?;
    let (rigid, deformation) = motions(path, motion, true)?;
    let shape = if !keep_body_frame && matches!(deformation, Motion::Fixed) {
        mesh.transform(&rotation, &translation);
        WallShape::mesh(mesh, deformation)
    } else {
        WallShape::mesh_placed(mesh, deformation, rotation, translation)
    }
    .map_err(|e| at(path, e))?;
    Ok(Wall::new(shape, material).with_motion(rigid))
}

/// Rotation R (about the origin, by `angle_deg` about `axis`, identity without) and translation
/// T = `offset_m` of a placement.
fn placement_transform(path: &str, p: &Placement) -> Result<(Rotation3<f64>, Vector3<f64>)> {
    finite3(&format!("{path}.placement.offset_m"), p.offset_m)?;
    let rotation = match (p.axis, p.angle_deg) {
        (Some(axis), Some(angle)) => {
            finite3(&format!("{path}.placement.axis"), axis)?;
            if !angle.is_finite() {
                return Err(SandfishError::invalid(
                    format!("{path}.placement.angle_deg"),
                    angle,
                    "finite",
                ));
            }
            let axis = Unit::try_new(v3(axis), 1e-300).ok_or_else(|| {
                SandfishError::invalid(
                    format!("{path}.placement.axis"),
                    format!("{axis:?}"),
                    "a non-zero vector",
                )
            })?;
            Rotation3::from_axis_angle(&axis, angle.to_radians())
        }
        (None, None) => Rotation3::identity(),
        _ => {
            return Err(SandfishError::invalid(
                format!("{path}.placement"),
                "axis without angle_deg or angle_deg without axis",
                "both axis and angle_deg, or neither",
            ));
        }
    };
    Ok((rotation, v3(p.offset_m)))
}

/// Rigid motion of a wall and the body-frame deformation of a mesh (`mesh`: whether the wall
/// is one; a plane cannot deform).
fn motions(path: &str, m: &Option<MotionEntry>, mesh: bool) -> Result<(WallMotion, Motion)> {
    let mpath = format!("{path}.motion");
    let rest = WallMotion::at_rest();
    Ok(match m {
        None => (rest, Motion::Fixed),
        Some(MotionEntry::Translation { velocity_m_s }) => {
            finite3(&format!("{mpath}.velocity_m_s"), *velocity_m_s)?;
            let velocity = v3(*velocity_m_s);
            (WallMotion { velocity, ..rest }, Motion::Fixed)
        }
        Some(MotionEntry::Rotation {
            angular_velocity_rad_s,
            pivot_m,
            velocity_m_s,
        }) => {
            finite3(
                &format!("{mpath}.angular_velocity_rad_s"),
                *angular_velocity_rad_s,
            )?;
            finite3(&format!("{mpath}.pivot_m"), *pivot_m)?;
            finite3(&format!("{mpath}.velocity_m_s"), *velocity_m_s)?;
            let rigid = WallMotion {
                velocity: v3(*velocity_m_s),
                angular_velocity: v3(*angular_velocity_rad_s),
                pivot: v3(*pivot_m),
            };
            (rigid, Motion::Fixed)
        }
        Some(MotionEntry::TravellingWave {
            amplitude_m,
            wavelength_m,
            wave_speed_m_s,
            advance_speed_m_s,
            ramp_s,
        }) => {
            if !mesh {
                return Err(SandfishError::invalid(
                    format!("{mpath}.kind"),
                    "travelling_wave",
                    "translation or rotation for a plane (travelling_wave deforms mesh shapes)",
                ));
            }
            if !(ramp_s.is_finite() && *ramp_s >= 0.0) {
                return Err(SandfishError::invalid(
                    format!("{mpath}.ramp_s"),
                    ramp_s,
                    "finite and >= 0 s",
                ));
            }
            let motion = Motion::TravellingWave(TravellingWave {
                amplitude_m: *amplitude_m,
                wavelength_m: *wavelength_m,
                wave_speed_m_s: *wave_speed_m_s,
                advance_speed_m_s: *advance_speed_m_s,
                ramp_s: *ramp_s,
            });
            motion.validate().map_err(|e| at(path, e))?;
            (rest, motion)
        }
    })
}
