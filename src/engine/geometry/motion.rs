//! Prescribed kinematics of mesh walls as analytic functions of time: positions *and* velocities
//! (the time derivatives, not finite differences), so the wall velocity entering every contact
//! is exact. Derivations: `docs/geometry.md`, "Prescribed motion".

use super::mesh::TriangleMesh;
use super::mesh_contact::WallVelocity;
use super::triangle_grid::TriangleGrid;
use crate::{Result, SandfishError};
use nalgebra::{Rotation3, Unit, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The sandfish travelling wave of eq. (1), y = A sin(2π/λ (x + v t)), applied to a body built
/// along the x axis with its centreline at y = A sin(2π x/λ) at t = 0 (eq. 2): every vertex with
/// reference position (x₀, y₀, z₀) moves to
/// x = x₀ + u t, y = y₀ + A [sin(k (x₀ + v t)) − sin(k x₀)], z = z₀, with k = 2π/λ,
/// so each cross-section (x₀ = const) follows the centreline laterally. With u = v the body
/// advances along its own fixed path y = A sin(k x) (no lateral slip), the serpentine motion
/// eq. (1) describes; with u = 0 it swings in place; 0 < u < v is swimming with lateral slip
/// s = 1 − u/v.
///
/// Smooth start: with a ramp time T_r > 0 the lateral displacement is multiplied by
/// r(t) = ½ (1 − cos(π t/T_r)) for t < T_r (1 afterwards), so the body starts at rest in the
/// shape of eq. (2) and reaches the full wave after T_r with continuous velocity:
/// y = y₀ + r(t) A [sin(k (x₀ + v t)) − sin(k x₀)],
/// ∂y/∂t = r'(t) A [sin(k (x₀ + v t)) − sin(k x₀)] + r(t) A k v cos(k (x₀ + v t)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TravellingWave {
    /// Amplitude A (m).
    pub amplitude_m: f64,
    /// Wavelength λ (m).
    pub wavelength_m: f64,
    /// Wave speed v of eq. (1) (m/s).
    pub wave_speed_m_s: f64,
    /// Forward speed u of the whole body along +x (m/s).
    pub advance_speed_m_s: f64,
    /// Ramp-in time T_r of the lateral displacement (s); 0: the full wave from t = 0.
    pub ramp_s: f64,
}

impl TravellingWave {
    /// Wavenumber k = 2π/λ (rad/m).
    pub fn wavenumber(&self) -> f64 {
        2.0 * PI / self.wavelength_m
    }

    /// Lateral centreline position y(x₀, t) = A sin(k (x₀ + v t)) of eq. (1) (m).
    pub fn centreline_y(&self, x0: f64, t: f64) -> f64 {
        self.amplitude_m * (self.wavenumber() * (x0 + self.wave_speed_m_s * t)).sin()
    }

    /// ∂y/∂t = A k v cos(k (x₀ + v t)) (m/s).
    pub fn centreline_vy(&self, x0: f64, t: f64) -> f64 {
        let k = self.wavenumber();
        self.amplitude_m * k * self.wave_speed_m_s * (k * (x0 + self.wave_speed_m_s * t)).cos()
    }

    /// Ramp factor r(t) = ½ (1 − cos(π t/T_r)) for 0 ≤ t < T_r, 1 afterwards, and dr/dt.
    pub fn ramp(&self, t: f64) -> (f64, f64) {
        if self.ramp_s > 0.0 && t < self.ramp_s {
            let a = PI * t.max(0.0) / self.ramp_s;
            (0.5 * (1.0 - a.cos()), 0.5 * PI / self.ramp_s * a.sin())
        } else {
            (1.0, 0.0)
        }
    }

    /// Lateral displacement of the section x₀ from its t = 0 position (m).
    pub fn lateral_displacement(&self, x0: f64, t: f64) -> f64 {
        self.ramp(t).0 * (self.centreline_y(x0, t) - self.centreline_y(x0, 0.0))
    }

    /// Lateral velocity of the section x₀ (m/s), the analytic d/dt of
    /// [`TravellingWave::lateral_displacement`].
    pub fn lateral_velocity(&self, x0: f64, t: f64) -> f64 {
        let (r, dr) = self.ramp(t);
        dr * (self.centreline_y(x0, t) - self.centreline_y(x0, 0.0)) + r * self.centreline_vy(x0, t)
    }
}

/// How a wall moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// At rest.
    Fixed,
    /// x(t) = x₀ + v t.
    Translation {
        /// Velocity (m/s).
        velocity: Vector3<f64>,
    },
    /// Rotation about the axis through `origin` along `axis` at `omega_rad_s`:
    /// x(t) = o + R(ω t)(x₀ − o), v = ω â × (x − o).
    Rotation {
        /// A point on the axis (m).
        origin: Vector3<f64>,
        /// Axis direction.
        axis: Unit<Vector3<f64>>,
        /// Angular speed (rad/s), right-handed about `axis`.
        omega_rad_s: f64,
    },
    /// The sandfish body wave of eq. (1).
    TravellingWave(TravellingWave),
}

impl Motion {
    /// Check the parameters (finite, positive wavelength).
    pub fn validate(&self) -> Result<()> {
        let finite = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(SandfishError::invalid(field, v, "a finite number"))
            }
        };
        match self {
            Motion::Fixed => Ok(()),
            Motion::Translation { velocity } => velocity
                .iter()
                .try_for_each(|&c| finite("motion.velocity_m_s", c)),
            Motion::Rotation {
                origin,
                omega_rad_s,
                ..
            } => {
                finite("motion.omega_rad_s", *omega_rad_s)?;
                origin
                    .iter()
                    .try_for_each(|&c| finite("motion.origin_m", c))
            }
            Motion::TravellingWave(w) => {
                finite("motion.amplitude_m", w.amplitude_m)?;
                finite("motion.wave_speed_m_s", w.wave_speed_m_s)?;
                finite("motion.advance_speed_m_s", w.advance_speed_m_s)?;
                if !(w.ramp_s.is_finite() && w.ramp_s >= 0.0) {
                    return Err(SandfishError::invalid(
                        "motion.ramp_s",
                        w.ramp_s,
                        "a finite time >= 0 in seconds",
                    ));
                }
                if !(w.wavelength_m.is_finite() && w.wavelength_m > 0.0) {
                    return Err(SandfishError::invalid(
                        "motion.wavelength_m",
                        w.wavelength_m,
                        "a positive length in metres",
                    ));
                }
                Ok(())
            }
        }
    }

    /// Whether the motion keeps the mesh's shape (patches unchanged).
    pub fn is_rigid(&self) -> bool {
        !matches!(self, Motion::TravellingWave(_))
    }

    /// Position at time `t` of the vertex whose reference (t = 0) position is `x0`.
    pub fn position(&self, x0: &Vector3<f64>, t: f64) -> Vector3<f64> {
        match self {
            Motion::Fixed => *x0,
            Motion::Translation { velocity } => x0 + velocity * t,
            Motion::Rotation {
                origin,
                axis,
                omega_rad_s,
            } => origin + Rotation3::from_axis_angle(axis, omega_rad_s * t) * (x0 - origin),
            Motion::TravellingWave(w) => Vector3::new(
                x0.x + w.advance_speed_m_s * t,
                x0.y + w.lateral_displacement(x0.x, t),
                x0.z,
            ),
        }
    }

    /// Velocity at time `t` of the vertex whose reference position is `x0` (analytic d/dt).
    pub fn velocity(&self, x0: &Vector3<f64>, t: f64) -> Vector3<f64> {
        match self {
            Motion::Fixed => Vector3::zeros(),
            Motion::Translation { velocity } => *velocity,
            Motion::Rotation {
                axis, omega_rad_s, ..
            } => (axis.into_inner() * *omega_rad_s).cross(&(self.position(x0, t) - self.origin())),
            Motion::TravellingWave(w) => {
                Vector3::new(w.advance_speed_m_s, w.lateral_velocity(x0.x, t), 0.0)
            }
        }
    }

    fn origin(&self) -> Vector3<f64> {
        match self {
            Motion::Rotation { origin, .. } => *origin,
            _ => Vector3::zeros(),
        }
    }
}

/// A mesh wall with its motion, its reference (t = 0) vertices, its triangle grid and the
/// wall-velocity field for contacts. [`MovingMesh::set_time`] evaluates the motion at t.
#[derive(Debug, Clone)]
pub struct MovingMesh {
    reference: Vec<Vector3<f64>>,
    mesh: TriangleMesh,
    motion: Motion,
    grid: TriangleGrid,
    velocity: WallVelocity,
    positions: Vec<Vector3<f64>>,
    time_s: f64,
}

impl MovingMesh {
    /// Wrap `mesh` (its current vertices are the t = 0 reference) with `motion`. `reach` and
    /// `skin` as in [`TriangleGrid::build`].
    pub fn new(mesh: TriangleMesh, motion: Motion, reach: f64, skin: f64) -> Result<Self> {
        motion.validate()?;
        let grid = TriangleGrid::build(&mesh, reach, skin)?;
        let reference = mesh.vertices().to_vec();
        let mut m = MovingMesh {
            positions: reference.clone(),
            reference,
            mesh,
            motion,
            grid,
            velocity: WallVelocity::at_rest(),
            time_s: 0.0,
        };
        m.set_time(0.0)?;
        Ok(m)
    }

    /// Move the mesh to its configuration at time `t` (s): vertices, normals, patch planes,
    /// wall velocity; re-bins the grid when a vertex has moved more than the skin.
    pub fn set_time(&mut self, t: f64) -> Result<()> {
        self.time_s = t;
        for (p, x0) in self.positions.iter_mut().zip(&self.reference) {
            *p = self.motion.position(x0, t);
        }
        if self.motion.is_rigid() {
            self.mesh.set_vertices_rigid(&self.positions)?;
        } else {
            self.mesh.set_vertices(&self.positions)?;
        }
        self.velocity = match self.motion {
            Motion::Fixed => WallVelocity::at_rest(),
            Motion::Translation { velocity } => WallVelocity::Rigid {
                linear: velocity,
                angular: Vector3::zeros(),
                origin: Vector3::zeros(),
            },
            Motion::Rotation {
                origin,
                axis,
                omega_rad_s,
            } => WallVelocity::Rigid {
                linear: Vector3::zeros(),
                angular: axis.into_inner() * omega_rad_s,
                origin,
            },
            Motion::TravellingWave(_) => {
                let mut v = match std::mem::replace(&mut self.velocity, WallVelocity::at_rest()) {
                    WallVelocity::PerVertex(v) => v,
                    WallVelocity::Rigid { .. } => Vec::with_capacity(self.reference.len()),
                };
                v.clear();
                v.extend(self.reference.iter().map(|x0| self.motion.velocity(x0, t)));
                WallVelocity::PerVertex(v)
            }
        };
        self.grid.update(&self.mesh);
        Ok(())
    }

    /// The mesh in its current configuration.
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }
    /// The triangle grid (valid for the current configuration).
    pub fn grid(&self) -> &TriangleGrid {
        &self.grid
    }
    /// The wall velocity field at the current time.
    pub fn wall_velocity(&self) -> &WallVelocity {
        &self.velocity
    }
    /// The prescribed motion.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }
    /// Reference (t = 0) vertex positions.
    pub fn reference_vertices(&self) -> &[Vector3<f64>] {
        &self.reference
    }
    /// Time of the current configuration (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramped_wave_starts_at_rest_and_joins_the_full_wave() {
        let full = TravellingWave {
            amplitude_m: 0.012,
            wavelength_m: 0.048,
            wave_speed_m_s: 0.48,
            advance_speed_m_s: 0.24,
            ramp_s: 0.0,
        };
        let ramped = Motion::TravellingWave(TravellingWave {
            ramp_s: 0.05,
            ..full
        });
        let full = Motion::TravellingWave(full);
        let x0 = Vector3::new(-0.031, 0.004, -0.002);
        // At t = 0 the section is at rest laterally (r = r' = 0) and only advances at u.
        assert_eq!(ramped.position(&x0, 0.0), x0);
        assert_eq!(ramped.velocity(&x0, 0.0), Vector3::new(0.24, 0.0, 0.0));
        // From T_r on, r = 1 and r' = 0: exactly the unramped wave.
        for &t in &[0.05, 0.0731, 0.2] {
            assert_eq!(ramped.position(&x0, t), full.position(&x0, t));
            assert_eq!(ramped.velocity(&x0, t), full.velocity(&x0, t));
        }
    }

    #[test]
    fn analytic_velocities_match_central_differences() {
        let wave = Motion::TravellingWave(TravellingWave {
            amplitude_m: 0.03,
            wavelength_m: 0.12,
            wave_speed_m_s: 0.3,
            advance_speed_m_s: 0.3,
            ramp_s: 0.0,
        });
        let ramped = Motion::TravellingWave(TravellingWave {
            amplitude_m: 0.03,
            wavelength_m: 0.12,
            wave_speed_m_s: 0.3,
            advance_speed_m_s: 0.15,
            ramp_s: 0.4,
        });
        let rot = Motion::Rotation {
            origin: Vector3::new(0.1, 0.0, 0.0),
            axis: Unit::new_normalize(Vector3::new(0.0, 1.0, 1.0)),
            omega_rad_s: 2.0,
        };
        let x0 = Vector3::new(0.037, -0.01, 0.02);
        for m in [wave, ramped, rot] {
            for &t in &[0.0, 0.05, 0.311, 0.5] {
                let h = 1e-6;
                let fd = (m.position(&x0, t + h) - m.position(&x0, t - h)) / (2.0 * h);
                // Central difference error ~ h² |x'''|/6 ≈ 1e-12·(A k³ v³ ≈ 1e2) ≪ 1e-8;
                // round-off ~ 1e-17/1e-6 = 1e-11.
                assert!((fd - m.velocity(&x0, t)).norm() < 1e-8, "{m:?} t={t}");
            }
        }
    }
}
