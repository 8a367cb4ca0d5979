//! Wedge–soil force balance of §4.2, eqs (6)–(10), as a two-dimensional free-body model of one soil
//! element on the face of a wedge (derivation, sketch and limits: `docs/wedge-theory.md`).
//!
//! Frame: x along the wedge's travel (forward), y up. The face makes the angle α with x (Fig. 13b:
//! the relative velocity v_e along the face is inclined at α). The soil element slides up the face
//! relative to the wedge, so the wedge pushes it with the normal load F_N along the face normal
//! n = (sin α, cos α) and the Coulomb friction F_f = μ F_N (eqs 7–8, μ = tan φ) along
//! −u = (cos α, −sin α), opposite to the relative sliding direction u = (−cos α, sin α).
//! The resultant F_1 = F_N + F_f (eq. 6, a vector sum) then points at β = 90° − α − φ above the
//! horizontal (eq. 9): the element is driven, and slips, along that direction. Eq. (10),
//! F + G + τ s = 0, is read as the equilibrium of the element along its slip direction:
//! F = G sin β + τ s, with |F_1| = F; the normal component G cos β is carried by the soil under the
//! slip surface (a reaction the paper does not write). Adhesion, inertia and cohesion are left out.

use crate::{Result, SandfishError};
use std::f64::consts::FRAC_PI_2;

/// Inputs of the force balance, SI units, angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WedgeSoilInputs {
    /// α: inclination of the wedge face to the direction of travel (Fig. 13), rad, in (0, π/2].
    pub wedge_angle_rad: f64,
    /// φ: soil–tool (external) friction angle, μ = tan φ (eq. 8), rad, in [0, π/2).
    pub friction_angle_rad: f64,
    /// G: weight of the soil element, N (per unit wedge width if given per width).
    pub element_weight_n: f64,
    /// τ: shear stress between soil particles along the slip surface, Pa.
    pub shear_stress_pa: f64,
    /// s: stressed (sheared) area of the element on the slip surface, m² (per width: m).
    pub stressed_area_m2: f64,
}

impl WedgeSoilInputs {
    /// Inputs with the two angles given in degrees (converted here, at the edge).
    pub fn from_degrees(
        wedge_angle_deg: f64,
        friction_angle_deg: f64,
        element_weight_n: f64,
        shear_stress_pa: f64,
        stressed_area_m2: f64,
    ) -> Self {
        WedgeSoilInputs {
            wedge_angle_rad: wedge_angle_deg.to_radians(),
            friction_angle_rad: friction_angle_deg.to_radians(),
            element_weight_n,
            shear_stress_pa,
            stressed_area_m2,
        }
    }

    fn validate_except_slip(&self) -> Result<()> {
        let a = self.wedge_angle_rad;
        if !(a.is_finite() && a > 0.0 && a <= FRAC_PI_2) {
            return Err(SandfishError::invalid(
                "wedge_angle_rad",
                a,
                "in (0, pi/2] (0° < α ≤ 90°)",
            ));
        }
        let p = self.friction_angle_rad;
        if !(p.is_finite() && (0.0..FRAC_PI_2).contains(&p)) {
            return Err(SandfishError::invalid(
                "friction_angle_rad",
                p,
                "in [0, pi/2) (0° ≤ φ < 90°)",
            ));
        }
        for (field, v) in [
            ("element_weight_n", self.element_weight_n),
            ("shear_stress_pa", self.shear_stress_pa),
            ("stressed_area_m2", self.stressed_area_m2),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SandfishError::invalid(field, v, "finite and >= 0"));
            }
        }
        Ok(())
    }
}

/// Eq. (8): friction angle φ = atan μ from a soil–tool friction coefficient μ ≥ 0, rad.
pub fn friction_angle_rad(friction_coefficient: f64) -> Result<f64> {
    if !(friction_coefficient.is_finite() && friction_coefficient >= 0.0) {
        return Err(SandfishError::invalid(
            "friction_coefficient",
            friction_coefficient,
            "finite and >= 0",
        ));
    }
    Ok(friction_coefficient.atan())
}

/// Smallest slip angle treated as positive, rad. Degree→radian conversion leaves ~1e-16 rad of
/// round-off, so α + φ = 90° entered in degrees can give β = +1e-16; 1e-9 rad (5.7e-8°) is far above
/// that and far below any physical angle.
pub const MIN_SLIP_ANGLE_RAD: f64 = 1e-9;

/// Eq. (9): slip angle β = 90° − α − φ, rad. `Err` when α + φ ≥ 90° (β ≤ 0, or below
/// [`MIN_SLIP_ANGLE_RAD`]): the resultant does not point upward out of the soil, no element is
/// lifted by sliding along the face and the soil is bulldozed ahead of the wedge instead — a
/// regime this model does not describe.
pub fn slip_angle_rad(wedge_angle_rad: f64, friction_angle_rad: f64) -> Result<f64> {
    let beta = FRAC_PI_2 - wedge_angle_rad - friction_angle_rad;
    if beta >= MIN_SLIP_ANGLE_RAD {
        Ok(beta)
    } else {
        Err(SandfishError::invalid(
            "wedge_angle_rad + friction_angle_rad",
            wedge_angle_rad + friction_angle_rad,
            "< pi/2 (α + φ < 90°), so that the slip angle β = 90° − α − φ is positive",
        ))
    }
}

/// The forces of eqs (6)–(10) on one soil element. Vectors are (x forward, y up), N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WedgeForceBalance {
    /// β = 90° − α − φ, the slip angle (direction of the resultant and of slip above horizontal), rad.
    pub slip_angle_rad: f64,
    /// F = |F_1| = G sin β + τ s: lifting force the wedge must provide (eq. 10 along the slip direction), N.
    pub lifting_force_n: f64,
    /// F_N = F cos φ: normal load on the face, N.
    pub normal_force_n: f64,
    /// F_f = μ F_N = F sin φ: friction on the face, N (eq. 7).
    pub friction_force_n: f64,
    /// F_1 = F_N n + F_f (−u): resultant force of the wedge on the element (eq. 6), N.
    pub resultant_on_soil_n: [f64; 2],
    /// Normal reaction of the soil below the slip surface, G cos β, N (not written in the paper).
    pub slip_surface_reaction_n: f64,
    /// Work the wedge does per unit height the element is lifted, N (= J/m):
    /// F cos β cos φ / (sin α sin β) = G + τ s / sin β + F_f / sin α. Derivation: `docs/wedge-theory.md`.
    pub lifting_work_per_height_n: f64,
}

impl WedgeForceBalance {
    /// Horizontal component of F_1: the force resisting the wedge's motion from this element, N.
    pub fn horizontal_force_n(&self) -> f64 {
        self.resultant_on_soil_n[0]
    }

    /// Vertical component of F_1 (lift), N.
    pub fn vertical_force_n(&self) -> f64 {
        self.resultant_on_soil_n[1]
    }
}

/// Solve eqs (6)–(10) for one soil element (see the module docs for the reading of each equation).
pub fn wedge_force_balance(inputs: &WedgeSoilInputs) -> Result<WedgeForceBalance> {
    inputs.validate_except_slip()?;
    let alpha = inputs.wedge_angle_rad;
    let phi = inputs.friction_angle_rad;
    let beta = slip_angle_rad(alpha, phi)?;
    let shear_force_n = inputs.shear_stress_pa * inputs.stressed_area_m2;
    let lifting_force_n = inputs.element_weight_n * beta.sin() + shear_force_n;
    let normal_force_n = lifting_force_n * phi.cos();
    let friction_force_n = phi.tan() * normal_force_n;
    // F_1 = F_N (sin α, cos α) + F_f (cos α, −sin α), built from the face geometry (not from β),
    // so that its direction checks eq. (9) independently.
    let resultant_on_soil_n = [
        normal_force_n * alpha.sin() + friction_force_n * alpha.cos(),
        normal_force_n * alpha.cos() - friction_force_n * alpha.sin(),
    ];
    Ok(WedgeForceBalance {
        slip_angle_rad: beta,
        lifting_force_n,
        normal_force_n,
        friction_force_n,
        resultant_on_soil_n,
        slip_surface_reaction_n: inputs.element_weight_n * beta.cos(),
        lifting_work_per_height_n: lifting_work_per_height_n(lifting_force_n, alpha, phi, beta),
    })
}

/// Work per unit lift height, N: while the element rises by h the wedge advances h cos φ /(sin α sin β)
/// (velocity triangle, `slip_velocities`), pushing with F cos β, so W/h = F cos β cos φ /(sin α sin β).
/// In steady state the wedge meets a fixed number of elements per metre of advance whatever α, so the
/// mean horizontal resistance is proportional to this quantity: it is the model's resistance-vs-α curve.
fn lifting_work_per_height_n(lifting_force_n: f64, alpha: f64, phi: f64, beta: f64) -> f64 {
    lifting_force_n * beta.cos() * phi.cos() / (alpha.sin() * beta.sin())
}

/// Velocity triangle of Fig. 13b for a wedge moving at `wedge_speed_m_s` (v_m): the element's
/// absolute speed along the slip direction v_s = v_m sin α / cos φ and its speed relative to the face
/// v_e = v_m sin β / cos φ, from v_s (cos β, sin β) = (v_m, 0) + v_e (−cos α, sin α). Returns (v_s, v_e).
pub fn slip_velocities(
    wedge_angle_rad: f64,
    friction_angle_rad: f64,
    wedge_speed_m_s: f64,
) -> Result<(f64, f64)> {
    if !(wedge_speed_m_s.is_finite() && wedge_speed_m_s >= 0.0) {
        return Err(SandfishError::invalid(
            "wedge_speed_m_s",
            wedge_speed_m_s,
            "finite and >= 0",
        ));
    }
    let beta = slip_angle_rad(wedge_angle_rad, friction_angle_rad)?;
    let c = friction_angle_rad.cos();
    Ok((
        wedge_speed_m_s * wedge_angle_rad.sin() / c,
        wedge_speed_m_s * beta.sin() / c,
    ))
}

/// One point of the resistance-vs-α curve; `None` where α + φ ≥ 90° (no sliding solution).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResistancePoint {
    pub wedge_angle_deg: f64,
    pub balance: Option<WedgeForceBalance>,
}

/// The force balance for each wedge angle in `wedge_angles_deg` (same φ, G, τ, s). Angles with
/// α + φ ≥ 90° give `balance: None`; any other invalid input is an `Err`. Plot
/// `lifting_work_per_height_n` (mean resistance) or `horizontal_force_n()` (instantaneous, per
/// element) against α beside the DEM wedge sweep.
pub fn resistance_curve(
    wedge_angles_deg: &[f64],
    friction_angle_deg: f64,
    element_weight_n: f64,
    shear_stress_pa: f64,
    stressed_area_m2: f64,
) -> Result<Vec<ResistancePoint>> {
    wedge_angles_deg
        .iter()
        .map(|&alpha_deg| {
            let inputs = WedgeSoilInputs::from_degrees(
                alpha_deg,
                friction_angle_deg,
                element_weight_n,
                shear_stress_pa,
                stressed_area_m2,
            );
            inputs.validate_except_slip()?;
            let balance = match slip_angle_rad(inputs.wedge_angle_rad, inputs.friction_angle_rad) {
                Ok(_) => Some(wedge_force_balance(&inputs)?),
                Err(_) => None,
            };
            Ok(ResistancePoint {
                wedge_angle_deg: alpha_deg,
                balance,
            })
        })
        .collect()
}
