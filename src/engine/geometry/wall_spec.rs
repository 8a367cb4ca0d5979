//! A mesh wall as written in a scenario file (TOML), turned into a `World` wall shape and
//! motion. The generated or imported shape is the body frame (where a travelling wave acts);
//! it is placed by `rotate_*` then `translate_m`. Example (every length in metres, angles in degrees):
//!
//! ```toml
//! [[mesh_walls]]
//! shape = "serrated"        # wedge | serrated | sandfish-body | cylinder | bin | stl
//! variant = "e"             # serrated: Figure 11 letter
//! # alpha_deg = 40          # wedge: included angle
//! # file = "tool.stl"       # stl: path (relative to the scenario file), with unit = "mm"
//! translate_m = [0.0, 0.0, 0.05]
//! rotate_axis = [0.0, 0.0, 1.0]
//! rotate_angle_deg = 0.0
//! velocity_m_s = [0.1, 0.0, 0.0]
//! # angular_velocity_rad_s = [0.0, 0.0, 0.0]   # about pivot_m (default: the translation)
//! # [mesh_walls.travelling_wave]              # sandfish body: eq. (1) in the body frame
//! # amplitude_m = 0.03
//! # wavelength_m = 0.12
//! # wave_speed_m_s = 0.3
//! # advance_speed_m_s = 0.0
//! ```

use super::mesh::TriangleMesh;
use super::motion::{Motion, TravellingWave};
use super::shapes::NamedShape;
use super::stl;
use crate::engine::walls::{WallMotion, WallShape};
use crate::{Result, SandfishError};
use nalgebra::{Rotation3, Unit, Vector3};
use serde::Deserialize;
use std::path::Path;

/// Travelling-wave parameters as written in a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TravellingWaveSpec {
    /// Amplitude A (m).
    pub amplitude_m: f64,
    /// Wavelength λ (m).
    pub wavelength_m: f64,
    /// Wave speed v (m/s).
    pub wave_speed_m_s: f64,
    /// Forward speed u of the body along its +x (m/s).
    #[serde(default)]
    pub advance_speed_m_s: f64,
}

/// One mesh wall of a scenario.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshWallSpec {
    /// wedge, serrated, sandfish-body, cylinder, bin or stl.
    pub shape: String,
    /// Included angle of a wedge (degrees).
    pub alpha_deg: Option<f64>,
    /// Figure 11 letter of a serrated wedge.
    pub variant: Option<char>,
    /// STL file (relative paths are taken from the scenario's folder).
    pub file: Option<String>,
    /// Length unit of the STL file (m, cm, mm, um); default mm.
    pub unit: Option<String>,
    /// Rotation applied to the generated shape before the translation: axis…
    #[serde(default = "z_axis")]
    pub rotate_axis: [f64; 3],
    /// …and angle (degrees).
    #[serde(default)]
    pub rotate_angle_deg: f64,
    /// Translation of the shape (m).
    #[serde(default)]
    pub translate_m: [f64; 3],
    /// Constant velocity of the wall (m/s).
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// Constant angular velocity (rad/s) about `pivot_m`.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    /// Rotation and torque reference point (m); default: the translation.
    pub pivot_m: Option<[f64; 3]>,
    /// Body-frame travelling wave (eq. 1), for the sandfish body.
    pub travelling_wave: Option<TravellingWaveSpec>,
}

fn z_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

impl MeshWallSpec {
    /// Parse one spec from TOML text (`name` for messages).
    pub fn from_toml(name: &str, text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| SandfishError::Format {
            path: name.to_string(),
            message: e.to_string(),
        })
    }

    /// The body-frame mesh: the generated or imported shape, before placement.
    pub fn body_mesh(&self, scenario_dir: &Path) -> Result<TriangleMesh> {
        if self.shape == "stl" {
            let file = self.file.as_ref().ok_or_else(|| {
                SandfishError::invalid(
                    "mesh_walls.file",
                    "missing",
                    "an STL path when shape = \"stl\"",
                )
            })?;
            let unit = stl::metres_per_unit(self.unit.as_deref().unwrap_or("mm"))?;
            stl::read_stl(&scenario_dir.join(file), unit)
        } else {
            NamedShape::parse(&self.shape, self.alpha_deg, self.variant)?.generate()
        }
    }

    /// Placement rotation R (about the body origin, applied before the translation).
    pub fn rotation(&self) -> Result<Rotation3<f64>> {
        if self.rotate_angle_deg == 0.0 {
            return Ok(Rotation3::identity());
        }
        let axis = Unit::try_new(Vector3::from(self.rotate_axis), 1e-300).ok_or_else(|| {
            SandfishError::invalid(
                "mesh_walls.rotate_axis",
                format!("{:?}", self.rotate_axis),
                "a non-zero vector",
            )
        })?;
        Ok(Rotation3::from_axis_angle(
            &axis,
            self.rotate_angle_deg.to_radians(),
        ))
    }

    /// The wall shape and its rigid motion.
    pub fn build(&self, scenario_dir: &Path) -> Result<(WallShape, WallMotion)> {
        let deformation = match self.travelling_wave {
            Some(w) => Motion::TravellingWave(TravellingWave {
                amplitude_m: w.amplitude_m,
                wavelength_m: w.wavelength_m,
                wave_speed_m_s: w.wave_speed_m_s,
                advance_speed_m_s: w.advance_speed_m_s,
                ramp_s: 0.0,
            }),
            None => Motion::Fixed,
        };
        let shape = WallShape::mesh_placed(
            self.body_mesh(scenario_dir)?,
            deformation,
            self.rotation()?,
            Vector3::from(self.translate_m),
        )?;
        let motion = WallMotion {
            velocity: Vector3::from(self.velocity_m_s),
            angular_velocity: Vector3::from(self.angular_velocity_rad_s),
            pivot: Vector3::from(self.pivot_m.unwrap_or(self.translate_m)),
        };
        Ok((shape, motion))
    }
}
