//! Walls: boundaries with a material, a shape (an analytic plane or a triangle mesh,
//! `docs/geometry.md`) and a prescribed rigid motion, which accumulate the force and torque the
//! particles exert on them each step. A mesh may also deform (the sandfish travelling wave).
//!
//! A shape only answers one geometric question — which of its features lie within a gap of a
//! sphere, with what normal and overlap ([`WallShape::sphere_contacts`]) — and how it moves
//! ([`WallShape::advance`]). Adding a shape is a new [`WallShape`] variant plus its arms in those
//! two functions; the contact law, the contact store and the force bookkeeping are shared.

use nalgebra::{Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::engine::error::{Result, SandfishError};
use crate::engine::geometry::{MeshWall, TriangleMesh, motion::Motion};

/// Identifies one feature of a wall (a plane has one; a mesh numbers faces, edges, vertices) so
/// that a contact's tangential history follows the feature it touches.
pub type FeatureKey = u32;

/// Where a wall feature meets a sphere: unit normal from the wall towards the sphere centre and
/// the normal overlap δ (m, positive when interpenetrating, negative for a gap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// Unit normal pointing from the wall to the sphere centre.
    pub normal: Vector3<f64>,
    /// Overlap δ = r − distance from the centre to the feature (m).
    pub overlap: f64,
    /// Velocity of the surface at the contact point on top of the wall's rigid `WallMotion`
    /// (m/s): zero for rigid shapes, the deformation velocity for a travelling-wave mesh.
    pub surface_velocity: Vector3<f64>,
}

/// In-plane rectangle bounding a finite plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlaneBounds {
    /// Unit in-plane axis `u`; the second axis is `normal × u`.
    pub u_axis: Vector3<f64>,
    /// Half extent along `u` (m).
    pub half_u_m: f64,
    /// Half extent along `normal × u` (m).
    pub half_v_m: f64,
}

/// Geometric shape of a wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// A plane through `point` with unit `normal` pointing to the side where particles live.
    /// Unbounded, it is a half-space: spheres on the other side (centre behind the plane) are
    /// pushed out along `normal`. With `bounds` it is a thin two-sided sheet: only spheres whose
    /// centre projects inside the rectangle touch it, a sphere behind it is pushed back along
    /// −`normal` (feature 1; the front is feature 0), and the rectangle's edges are not
    /// modelled (use a mesh where edges matter). The sheet is what a lifting tube's face is: a
    /// grain that flowed out under it and heaped up outside must be held outside, not pulled
    /// through (`docs/repose.md`, "Apparatus").
    Plane {
        point: Vector3<f64>,
        normal: Vector3<f64>,
        bounds: Option<PlaneBounds>,
    },
    /// A triangle mesh (`crate::engine::geometry`): one contact per coplanar patch, edges and corners
    /// as features (`docs/geometry.md`); the feature key is the triangle holding the closest
    /// point, and history passes between triangles of the same or adjacent patches.
    Mesh(Box<MeshWall>),
}

impl WallShape {
    /// An infinite plane; `normal` is normalised, and must not be zero.
    pub fn plane(point: Vector3<f64>, normal: Vector3<f64>) -> Result<Self> {
        Ok(WallShape::Plane {
            point,
            normal: unit(normal, "wall.normal")?,
            bounds: None,
        })
    }

    /// A rectangle of half extents `half_u_m` × `half_v_m` centred at `point`, with in-plane
    /// axis `u_axis` (projected onto the plane and normalised).
    pub fn rectangle(
        point: Vector3<f64>,
        normal: Vector3<f64>,
        u_axis: Vector3<f64>,
        half_u_m: f64,
        half_v_m: f64,
    ) -> Result<Self> {
        let normal = unit(normal, "wall.normal")?;
        let u_axis = unit(u_axis - normal * normal.dot(&u_axis), "wall.u_axis")?;
        for (field, v) in [("wall.half_u_m", half_u_m), ("wall.half_v_m", half_v_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SandfishError::invalid(field, v, "finite and > 0"));
            }
        }
        Ok(WallShape::Plane {
            point,
            normal,
            bounds: Some(PlaneBounds {
                u_axis,
                half_u_m,
                half_v_m,
            }),
        })
    }

    /// A triangle-mesh wall whose body-frame vertices deform by `deformation`
    /// ([`Motion::Fixed`] for a rigid tool).
    pub fn mesh(mesh: TriangleMesh, deformation: Motion) -> Result<Self> {
        Ok(WallShape::Mesh(Box::new(MeshWall::new(mesh, deformation)?)))
    }

    /// A mesh wall whose body frame (where `deformation` acts) is `mesh`'s coordinates, placed
    /// at x = R b + T.
    pub fn mesh_placed(
        mesh: TriangleMesh,
        deformation: Motion,
        rotation: Rotation3<f64>,
        translation: Vector3<f64>,
    ) -> Result<Self> {
        Ok(WallShape::Mesh(Box::new(MeshWall::placed(
            mesh,
            deformation,
            rotation,
            translation,
        )?)))
    }

    /// Whether the shape must be advanced every step even when its `WallMotion` is at rest.
    pub fn moves_by_itself(&self) -> bool {
        match self {
            WallShape::Plane { .. } => false,
            WallShape::Mesh(m) => m.moves_by_itself(),
        }
    }

    /// Whether a contact's history on feature `old` may pass to a new contact on feature `new`
    /// of the same particle when `old` ended this step (a sphere rolling across a mesh edge).
    pub fn history_may_pass(&self, old: FeatureKey, new: FeatureKey) -> bool {
        match self {
            WallShape::Plane { .. } => false,
            WallShape::Mesh(m) => m.history_may_pass(old, new),
        }
    }

    /// Start of a force pass (meshes zero their per-triangle forces).
    pub fn begin_force_pass(&mut self) {
        if let WallShape::Mesh(m) = self {
            m.begin_force_pass();
        }
    }

    /// Credit the force a contact on `feature` exerted on the wall (N); meshes keep it per
    /// triangle for pressure recording.
    pub fn record_force(&mut self, feature: FeatureKey, force_on_wall: &Vector3<f64>) {
        if let WallShape::Mesh(m) = self {
            m.record_force(feature, force_on_wall);
        }
    }

    /// Calls `emit(feature, contact)` for every feature within `max_gap_m` of the sphere
    /// (overlap > −`max_gap_m`).
    pub fn sphere_contacts(
        &mut self,
        center: &Vector3<f64>,
        radius: f64,
        max_gap_m: f64,
        emit: &mut impl FnMut(FeatureKey, SurfaceContact),
    ) {
        match self {
            WallShape::Plane {
                point,
                normal,
                bounds,
            } => {
                let offset = center - *point;
                let signed_distance = offset.dot(normal);
                let (key, side_normal, distance) = if bounds.is_some() && signed_distance < 0.0 {
                    (1, -*normal, -signed_distance)
                } else {
                    (0, *normal, signed_distance)
                };
                let overlap = radius - distance;
                if overlap <= -max_gap_m {
                    return;
                }
                if let Some(b) = bounds {
                    let v_axis = normal.cross(&b.u_axis);
                    if offset.dot(&b.u_axis).abs() > b.half_u_m
                        || offset.dot(&v_axis).abs() > b.half_v_m
                    {
                        return;
                    }
                }
                emit(
                    key,
                    SurfaceContact {
                        normal: side_normal,
                        overlap,
                        surface_velocity: Vector3::zeros(),
                    },
                );
            }
            WallShape::Mesh(m) => {
                m.sphere_contacts(center, radius, max_gap_m, &mut |t, normal, overlap, v| {
                    emit(
                        t,
                        SurfaceContact {
                            normal,
                            overlap,
                            surface_velocity: v,
                        },
                    )
                });
            }
        }
    }

    /// An upper bound on the speed of any point of the surface (m/s) under `motion` plus the
    /// shape's own deformation; infinite where there is none (a rotating infinite plane).
    pub fn max_surface_speed(&self, motion: &WallMotion) -> f64 {
        let spin = motion.angular_velocity.norm();
        match self {
            WallShape::Plane { point, bounds, .. } => match (spin == 0.0, bounds) {
                (true, _) => motion.velocity.norm(),
                (false, None) => f64::INFINITY,
                (false, Some(b)) => {
                    let lever = (point - motion.pivot).norm() + b.half_u_m.hypot(b.half_v_m);
                    motion.velocity.norm() + spin * lever
                }
            },
            WallShape::Mesh(m) => m.max_vertex_speed(motion),
        }
    }

    /// Moves the shape rigidly by `motion` over `dt` (rotation about `motion.pivot`, then
    /// translation), as a first-order exact rigid step for constant velocities.
    pub fn advance(&mut self, motion: &WallMotion, dt: f64) {
        let rotation = Rotation3::new(motion.angular_velocity * dt);
        let shift = motion.velocity * dt;
        let moved = |x: &Vector3<f64>| motion.pivot + rotation * (x - motion.pivot) + shift;
        match self {
            WallShape::Plane {
                point,
                normal,
                bounds,
            } => {
                *point = moved(point);
                *normal = rotation * *normal;
                if let Some(b) = bounds {
                    b.u_axis = rotation * b.u_axis;
                }
            }
            WallShape::Mesh(m) => m.advance(&rotation, &motion.pivot, &shift, dt),
        }
    }
}

fn unit(v: Vector3<f64>, field: &str) -> Result<Vector3<f64>> {
    if !v.iter().all(|c| c.is_finite()) {
        return Err(SandfishError::invalid(field, format!("{v:?}"), "finite"));
    }
    Unit::try_new(v, 1e-300)
        .map(|u| u.into_inner())
        .ok_or_else(|| SandfishError::invalid(field, format!("{v:?}"), "non-zero vector"))
}

/// Prescribed rigid motion of a wall: translation velocity and angular velocity about `pivot`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallMotion {
    /// Translational velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s) about `pivot`.
    pub angular_velocity: Vector3<f64>,
    /// Point the rotation is about, carried along by the translation (m); also the point the
    /// wall's accumulated torque is taken about.
    pub pivot: Vector3<f64>,
}

impl WallMotion {
    /// A wall at rest, torques taken about the origin.
    pub fn at_rest() -> Self {
        WallMotion {
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            pivot: Vector3::zeros(),
        }
    }

    /// Velocity of the wall's material point at `x` (m/s): v + ω × (x − pivot).
    pub fn velocity_at(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.angular_velocity.cross(&(x - self.pivot))
    }

    /// Whether the wall moves at all.
    pub fn is_moving(&self) -> bool {
        self.velocity != Vector3::zeros() || self.angular_velocity != Vector3::zeros()
    }
}

/// A rigid wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Shape and current placement.
    pub shape: WallShape,
    /// Index into the world's material list.
    pub material: usize,
    /// Prescribed motion.
    pub motion: WallMotion,
    /// Force the particles exerted on the wall during the last step (N).
    pub force: Vector3<f64>,
    /// Torque about `motion.pivot` the particles exerted on the wall during the last step (N·m).
    pub torque: Vector3<f64>,
}

impl Wall {
    /// A wall at rest.
    pub fn new(shape: WallShape, material: usize) -> Self {
        Wall {
            shape,
            material,
            motion: WallMotion::at_rest(),
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
        }
    }

    /// The same wall with prescribed motion `motion`.
    pub fn with_motion(mut self, motion: WallMotion) -> Self {
        self.motion = motion;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_overlap_and_gap_cutoff() {
        let mut wall = WallShape::plane(Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0)).unwrap();
        let mut got = Vec::new();
        wall.sphere_contacts(&Vector3::new(1.0, 2.0, 0.9), 1.0, 0.0, &mut |f, c| {
            got.push((f, c))
        });
        assert_eq!(got.len(), 1);
        // Round-off only: 1 − 0.9 in binary.
        assert!((got[0].1.overlap - 0.1).abs() < 1e-15);
        assert_eq!(got[0].1.normal, Vector3::z());
        got.clear();
        wall.sphere_contacts(&Vector3::new(0.0, 0.0, 1.05), 1.0, 0.04, &mut |f, c| {
            got.push((f, c))
        });
        assert!(got.is_empty(), "gap 0.05 beyond range 0.04");
    }

    #[test]
    fn rectangle_bounds() {
        let mut wall =
            WallShape::rectangle(Vector3::zeros(), Vector3::z(), Vector3::x(), 1.0, 0.5).unwrap();
        let mut n = 0;
        wall.sphere_contacts(&Vector3::new(0.9, 0.4, 0.5), 1.0, 0.0, &mut |_, _| n += 1);
        wall.sphere_contacts(&Vector3::new(0.9, 0.6, 0.5), 1.0, 0.0, &mut |_, _| n += 1);
        assert_eq!(n, 1);
    }

    #[test]
    fn rectangle_is_two_sided_and_plane_is_a_half_space() {
        // A unit sphere with its centre 0.25 behind the z = 0 sheet: pushed back along −z with
        // overlap 1 − 0.25 (feature 1), not pulled through with 1 + 0.25.
        let behind = Vector3::new(0.1, 0.1, -0.25);
        let mut sheet =
            WallShape::rectangle(Vector3::zeros(), Vector3::z(), Vector3::x(), 1.0, 0.5).unwrap();
        let mut got = Vec::new();
        sheet.sphere_contacts(&behind, 1.0, 0.0, &mut |k, c| got.push((k, c)));
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0, 1);
        assert_eq!(got[0].1.normal, -Vector3::z());
        assert_eq!(got[0].1.overlap, 0.75);
        // The unbounded plane is a half-space: the same sphere is pushed out along +z.
        let mut floor = WallShape::plane(Vector3::zeros(), Vector3::z()).unwrap();
        let mut got = Vec::new();
        floor.sphere_contacts(&behind, 1.0, 0.0, &mut |k, c| got.push((k, c)));
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0, 0);
        assert_eq!(got[0].1.normal, Vector3::z());
        assert_eq!(got[0].1.overlap, 1.25);
    }

    #[test]
    fn rotating_plane_moves_rigidly() {
        let mut wall = WallShape::plane(Vector3::new(1.0, 0.0, 0.0), Vector3::x()).unwrap();
        let motion = WallMotion {
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            pivot: Vector3::zeros(),
        };
        wall.advance(&motion, 1.0);
        let WallShape::Plane { point, normal, .. } = wall else {
            panic!("a plane stays a plane");
        };
        // A quarter turn about z maps x to y; round-off of cos(π/2) ~ 1e-16.
        assert!((point - Vector3::y()).norm() < 1e-15);
        assert!((normal - Vector3::y()).norm() < 1e-15);
    }
}
