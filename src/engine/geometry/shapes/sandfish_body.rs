//! The sandfish body: a rectangular section (flat cheeks, flat back and belly) swept along the
//! centreline y = A sin(2π x/λ) of eq. (2) (eq. (1) at t = 0), A = 30 mm, λ = 120 mm, with a
//! wedge head of included angle α = 27° between upper and lower jaws at the front.
//!
//! Construction (sketch in `docs/geometry.md`): the tip edge lies at x = 0 across the body
//! (width w), the body extends to the tail at x = −ℓ (ℓ = λ/0.7 = 171 mm, the paper's
//! λ = 0.7 body lengths) and travels towards +x. Each cross-section x = const is the rectangle
//! |y − y_c(x)| ≤ w/2, |z| ≤ h(x)/2, with h = h₀ behind the head and h(x) = h₀ (−x)/ℓ_h in the
//! head, ℓ_h = h₀ / (2 tan(α/2)), so the jaws meet at ±α/2. Sections are lateral translates of
//! each other, which is exactly how [`crate::engine::geometry::motion::TravellingWave`] moves them.

use super::MeshBuilder;
use crate::engine::geometry::mesh::TriangleMesh;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Parameters of the swept body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SandfishBodyParams {
    /// Amplitude A of eq. (2) (m).
    pub amplitude_m: f64,
    /// Wavelength λ of eq. (2) (m).
    pub wavelength_m: f64,
    /// Body length ℓ from tail to tip (m).
    pub body_length_m: f64,
    /// Lateral width w (m).
    pub width_m: f64,
    /// Height h₀ behind the head (m).
    pub height_m: f64,
    /// Included angle of the head wedge between the jaws (rad).
    pub head_angle_rad: f64,
    /// Spacing of the cross-sections along x (m).
    pub section_spacing_m: f64,
}

impl Default for SandfishBodyParams {
    /// The paper's values: A = 30 mm, λ = 120 mm, α = 27°; body length λ/0.7; a 16 mm × 12 mm
    /// section (an adult sandfish trunk); sections every 2 mm (λ/60).
    fn default() -> Self {
        SandfishBodyParams {
            amplitude_m: 0.030,
            wavelength_m: 0.120,
            body_length_m: 0.120 / 0.7,
            width_m: 0.016,
            height_m: 0.012,
            head_angle_rad: 27f64.to_radians(),
            section_spacing_m: 0.002,
        }
    }
}

impl SandfishBodyParams {
    /// Length of the head wedge ℓ_h = h₀ / (2 tan(α/2)) (m).
    pub fn head_length_m(&self) -> f64 {
        0.5 * self.height_m / (0.5 * self.head_angle_rad).tan()
    }

    /// Centreline y_c(x) = A sin(2π x/λ) (m), eq. (2).
    pub fn centreline_y(&self, x: f64) -> f64 {
        self.amplitude_m * (2.0 * PI * x / self.wavelength_m).sin()
    }

    /// Section height h(x) (m).
    pub fn height_at(&self, x: f64) -> f64 {
        let lh = self.head_length_m();
        if x <= -lh {
            self.height_m
        } else {
            self.height_m * (-x / lh).max(0.0)
        }
    }

    /// Check positivity and that the head fits in the body.
    pub fn validate(&self) -> Result<()> {
        for (field, v) in [
            ("sandfish_body.wavelength_m", self.wavelength_m),
            ("sandfish_body.body_length_m", self.body_length_m),
            ("sandfish_body.width_m", self.width_m),
            ("sandfish_body.height_m", self.height_m),
            ("sandfish_body.section_spacing_m", self.section_spacing_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SandfishError::invalid(
                    field,
                    v,
                    "a positive length in metres",
                ));
            }
        }
        let deg = self.head_angle_rad.to_degrees();
        if !(deg > 0.0 && deg < 180.0) {
            return Err(SandfishError::invalid(
                "sandfish_body.head_angle_deg",
                deg,
                "between 0° and 180°",
            ));
        }
        if !self.amplitude_m.is_finite() {
            return Err(SandfishError::invalid(
                "sandfish_body.amplitude_m",
                self.amplitude_m,
                "a finite length",
            ));
        }
        if self.head_length_m() >= self.body_length_m {
            return Err(SandfishError::invalid(
                "sandfish_body.body_length_m",
                self.body_length_m,
                format!("longer than the head ({} m)", self.head_length_m()),
            ));
        }
        Ok(())
    }

    /// Section positions x from the tail (−ℓ) to the tip (0): uniform behind the head, the
    /// head start exactly on a section, at least four sections in the head.
    pub fn section_xs(&self) -> Vec<f64> {
        let lh = self.head_length_m();
        let body = self.body_length_m - lh;
        let nb = (body / self.section_spacing_m).ceil().max(1.0) as usize;
        let nh = (lh / self.section_spacing_m).ceil().max(4.0) as usize;
        let mut xs: Vec<f64> = (0..nb)
            .map(|i| -self.body_length_m + body * i as f64 / nb as f64)
            .collect();
        xs.extend((0..nh).map(|i| -lh + lh * i as f64 / nh as f64));
        // The tip exactly at 0 (where h = 0), not at a rounded −ℓ_h + ℓ_h.
        xs.push(0.0);
        xs
    }
}

/// A generated body.
#[derive(Debug, Clone)]
pub struct SandfishBody {
    /// The closed, outward-oriented mesh (reference configuration, t = 0).
    pub mesh: TriangleMesh,
    /// Its parameters.
    pub params: SandfishBodyParams,
}

/// Generate the body.
pub fn sandfish_body(params: &SandfishBodyParams) -> Result<SandfishBody> {
    params.validate()?;
    let xs = params.section_xs();
    let hw = 0.5 * params.width_m;
    let corners = |x: f64| {
        let y = params.centreline_y(x);
        let hh = 0.5 * params.height_at(x);
        // LT, RT, RB, LB (L on the −y side).
        [
            Vector3::new(x, y - hw, hh),
            Vector3::new(x, y + hw, hh),
            Vector3::new(x, y + hw, -hh),
            Vector3::new(x, y - hw, -hh),
        ]
    };
    let mut b = MeshBuilder::default();
    let tail = corners(xs[0]);
    b.quad(tail[0], tail[1], tail[2], tail[3], &-Vector3::x());
    for (k, pair) in xs.windows(2).enumerate() {
        let (p, q) = (corners(pair[0]), corners(pair[1]));
        let tip = k + 2 == xs.len();
        if tip {
            // q[0] == q[3] and q[1] == q[2]: the jaws meet in the tip edge.
            b.quad(p[0], p[1], q[1], q[0], &Vector3::z());
            b.quad(p[3], p[2], q[2], q[3], &-Vector3::z());
            b.triangle(p[1], p[2], q[1], &Vector3::y());
            b.triangle(p[0], p[3], q[0], &-Vector3::y());
        } else {
            b.quad(p[0], p[1], q[1], q[0], &Vector3::z());
            b.quad(p[3], p[2], q[2], q[3], &-Vector3::z());
            b.quad(p[1], p[2], q[2], q[1], &Vector3::y());
            b.quad(p[0], p[3], q[3], q[0], &-Vector3::y());
        }
    }
    Ok(SandfishBody {
        mesh: b.finish("sandfish_body")?,
        params: *params,
    })
}
