//! Coarse graining (size scaling): particle diameters × k and the parameter changes that keep
//! the pile's statics similar. Derivation, sources and what is *not* preserved:
//! `docs/coarse-graining.md`.
//!
//! Two rules, because "keep the Bond number" and "keep the pile" only coincide when the
//! apparatus is scaled with the particles:
//! - [`CoarseGrainRule::FixedApparatus`]: the cylinder, plate and pile stay the same size. Surface
//!   energy γ × k (cohesive force ∝ γR ∝ k², like every other contact force at fixed bulk
//!   stress ρgH), moduli unchanged; preserves the bulk cohesion number c/(ρgH) and the relative
//!   overlaps, not the grain Bond number (which falls as 1/k). Thakur, Ooi & Ahmadian (Powder
//!   Technol. 293, 2016) found adhesive forces scaling with the square of particle size give
//!   scale-independent bulk response. Stable time step × k.
//! - [`CoarseGrainRule::GeometricSimilarity`]: everything, apparatus included, × k (Froude
//!   scaling): γ × k² (grain Bond number F_c/mg kept), moduli × k (relative overlaps kept),
//!   velocities and times × √k.
//!
//! Rolling friction μ_r (EDEM's torque μ_r·F_n·R), static friction and restitution are
//! dimensionless and unchanged under both. [`coarse_grain`] returns the scaled parameters with a
//! [`CoarseGrainRecord`] of every change, so coarse graining is never silent.

use crate::engine::factory::SizeDistribution;
use crate::{Result, SandfishError};
use std::fmt::Write;

/// Which similarity the scaled system keeps (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoarseGrainRule {
    /// Apparatus unchanged: γ × k, moduli × 1, time step × k.
    FixedApparatus,
    /// Apparatus × k too: γ × k², moduli × k, times and velocities × √k.
    GeometricSimilarity,
}

/// The parameters a coarse-graining factor touches.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseGrainParams {
    pub distribution: SizeDistribution,
    /// Particle–particle surface energy γ (J/m²).
    pub surface_energy_pp_j_m2: f64,
    /// Particle–wall surface energy γ (J/m²).
    pub surface_energy_pw_j_m2: f64,
    /// Particle shear modulus G (Pa); the Young's modulus follows with the same factor.
    pub particle_shear_modulus_pa: f64,
    /// Rolling friction coefficients (dimensionless), particle–particle and particle–wall.
    pub rolling_friction_pp: f64,
    pub rolling_friction_pw: f64,
    /// Integration time step (s).
    pub time_step_s: f64,
}

/// One line of the record: a quantity, its value before and after, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledQuantity {
    pub name: String,
    pub before: f64,
    pub after: f64,
    /// after / before, as a power of k: `factor = k^exponent`.
    pub exponent: f64,
    pub reason: &'static str,
}

/// What [`coarse_grain`] changed, what it left alone, and the factors the caller must apply to
/// the quantities it owns (apparatus size, wall speeds, simulated durations).
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseGrainRecord {
    pub k: f64,
    pub rule: CoarseGrainRule,
    pub scaled: Vec<ScaledQuantity>,
    /// Factor for apparatus lengths (cylinder radius and height, plate size): 1 or k.
    pub apparatus_length_factor: f64,
    /// Factor for prescribed speeds (cylinder lift speed): 1 or √k.
    pub velocity_factor: f64,
    /// Factor for simulated durations (settling, lifting, rest): 1 or √k.
    pub duration_factor: f64,
    /// Similarity that this rule does not keep, in words.
    pub not_preserved: &'static str,
}

impl CoarseGrainRecord {
    /// Markdown table of the record, for the report of every coarse-grained run.
    pub fn to_markdown(&self) -> String {
        let rule = match self.rule {
            CoarseGrainRule::FixedApparatus => "fixed apparatus",
            CoarseGrainRule::GeometricSimilarity => "geometric similarity",
        };
        let mut s = format!("Coarse graining k = {}, rule: {rule}.\n\n", self.k);
        let rows: Vec<Vec<String>> = self
            .scaled
            .iter()
            .map(|q| {
                vec![
                    q.name.clone(),
                    format!("{}", twelve_significant_digits(q.before)),
                    format!("{}", twelve_significant_digits(q.after)),
                    format!("k^{}", q.exponent),
                    q.reason.to_string(),
                ]
            })
            .collect();
        s.push_str(&crate::engine::io::markdown_table(
            &["quantity", "before", "after", "factor", "why"],
            &rows,
        ));
        let _ = write!(
            s,
            "\nApparatus lengths × {}, prescribed speeds × {}, durations × {}. Not preserved: {}\n",
            self.apparatus_length_factor,
            self.velocity_factor,
            self.duration_factor,
            self.not_preserved
        );
        s
    }
}

/// Scale `params` by the coarse-graining factor `k` under `rule`; see the module docs for the
/// exponents and `docs/coarse-graining.md` for their derivation.
pub fn coarse_grain(
    params: &CoarseGrainParams,
    k: f64,
    rule: CoarseGrainRule,
) -> Result<(CoarseGrainParams, CoarseGrainRecord)> {
    if !(k.is_finite() && k > 0.0) {
        return Err(SandfishError::invalid(
            "coarse_grain.k",
            k,
            "a finite factor > 0",
        ));
    }
    let exponents = rule.exponents();
    let mut scaled = ScaledQuantities {
        k,
        list: Vec::new(),
    };
    let distribution = params.distribution.with_diameters_scaled(k)?;
    for c_old in params.distribution.classes() {
        // Same product d·k as `with_diameters_scaled`, so the record matches the distribution.
        scaled.record(
            format!(
                "diameter_m (class {} % by mass)",
                100.0 * c_old.mass_fraction
            ),
            c_old.diameter_m,
            1.0,
            "the coarse-graining definition; mass fractions unchanged",
        );
    }
    let surface_energy_pp_j_m2 = scaled.record(
        "surface_energy_pp_j_m2".into(),
        params.surface_energy_pp_j_m2,
        exponents.surface_energy,
        rule.surface_energy_reason(),
    );
    let surface_energy_pw_j_m2 = scaled.record(
        "surface_energy_pw_j_m2".into(),
        params.surface_energy_pw_j_m2,
        exponents.surface_energy,
        rule.surface_energy_reason(),
    );
    let particle_shear_modulus_pa = scaled.record(
        "particle_shear_modulus_pa".into(),
        params.particle_shear_modulus_pa,
        exponents.modulus,
        rule.modulus_reason(),
    );
    let time_step_s = scaled.record(
        "time_step_s".into(),
        params.time_step_s,
        exponents.time_step,
        "Rayleigh time πR√(ρ/G)/(0.1631ν+0.8766) ∝ R/√G",
    );
    let out = CoarseGrainParams {
        distribution,
        surface_energy_pp_j_m2,
        surface_energy_pw_j_m2,
        particle_shear_modulus_pa,
        rolling_friction_pp: params.rolling_friction_pp,
        rolling_friction_pw: params.rolling_friction_pw,
        time_step_s,
    };
    let (apparatus_length_factor, velocity_factor, duration_factor) = rule.apparatus_factors(k);
    let rec = CoarseGrainRecord {
        k,
        rule,
        scaled: scaled.list,
        apparatus_length_factor,
        velocity_factor,
        duration_factor,
        not_preserved: rule.not_preserved(),
    };
    Ok((out, rec))
}

/// Exponents of k under one rule: a quantity q becomes q·k^exponent.
struct ScalingExponents {
    /// Surface energy γ (both pairs).
    surface_energy: f64,
    /// Shear and Young's moduli.
    modulus: f64,
    /// Integration time step.
    time_step: f64,
}

impl CoarseGrainRule {
    /// γ × k, moduli × 1, dt × k (fixed apparatus); γ × k², moduli × k, dt × √k (geometric).
    fn exponents(self) -> ScalingExponents {
        match self {
            CoarseGrainRule::FixedApparatus => ScalingExponents {
                surface_energy: 1.0,
                modulus: 0.0,
                time_step: 1.0,
            },
            CoarseGrainRule::GeometricSimilarity => ScalingExponents {
                surface_energy: 2.0,
                modulus: 1.0,
                time_step: 0.5,
            },
        }
    }

    /// Factors for the caller's apparatus lengths, prescribed speeds and durations: 1, 1, 1
    /// (fixed apparatus) or k, √k, √k (geometric similarity, Froude scaling).
    fn apparatus_factors(self, k: f64) -> (f64, f64, f64) {
        match self {
            CoarseGrainRule::FixedApparatus => (1.0, 1.0, 1.0),
            CoarseGrainRule::GeometricSimilarity => {
                let sqrt_k = k.sqrt();
                (k, sqrt_k, sqrt_k)
            }
        }
    }

    /// Why γ scales as it does under this rule.
    fn surface_energy_reason(self) -> &'static str {
        match self {
            CoarseGrainRule::FixedApparatus => {
                "cohesive force 1.5πγR* ∝ k² like contact forces at fixed bulk stress: keeps c/(ρgH)"
            }
            CoarseGrainRule::GeometricSimilarity => {
                "cohesive force ∝ γR ∝ k³ like the weight: keeps the Bond number F_c/(mg)"
            }
        }
    }

    /// Why the moduli scale as they do under this rule.
    fn modulus_reason(self) -> &'static str {
        match self {
            CoarseGrainRule::FixedApparatus => {
                "relative overlap δ/R ∝ (F/(E*R²))^(2/3) already constant with F ∝ k²"
            }
            CoarseGrainRule::GeometricSimilarity => {
                "keeps δ/R with F ∝ k³ and the JKR ratio γ/(E*R)"
            }
        }
    }

    /// The similarity this rule does not keep, in words.
    fn not_preserved(self) -> &'static str {
        match self {
            CoarseGrainRule::FixedApparatus => {
                "the grain Bond number F_c/(mg) (× 1/k) and the pile-to-particle size ratio H/d (× 1/k): \
                 surface grains are k times heavier relative to their cohesion and the slope is coarser"
            }
            CoarseGrainRule::GeometricSimilarity => {
                "nothing within the model, but the apparatus is k times larger than the experiment's, \
                 and the contact durations are not those of real soil"
            }
        }
    }
}

/// The lines of a [`CoarseGrainRecord`] as they are computed.
struct ScaledQuantities {
    k: f64,
    list: Vec<ScaledQuantity>,
}

impl ScaledQuantities {
    /// `before · k^exponent`, recorded with its name and reason.
    fn record(&mut self, name: String, before: f64, exponent: f64, reason: &'static str) -> f64 {
        let after = before * self.k.powf(exponent);
        self.list.push(ScaledQuantity {
            name,
            before,
            after,
            exponent,
            reason,
        });
        after
    }
}

/// `x` rounded to 12 significant digits, so a table shows 0.009 for 3 × 0.003 m rather than
/// the binary product's 0.009000000000000001 (the values themselves are not rounded).
fn twelve_significant_digits(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
    if !scale.is_finite() || scale == 0.0 {
        return x; // |x| beyond ~1e±290: leave it as it is
    }
    (x * scale).round() / scale
}

#[cfg(test)]
mod tests {

    #[test]
    fn table_values_show_twelve_significant_digits() {
        assert_eq!(twelve_significant_digits(3.0 * 0.003), 0.009);
        assert_eq!(twelve_significant_digits(2e7), 2e7);
        assert_eq!(twelve_significant_digits(0.0), 0.0);
        assert_eq!(twelve_significant_digits(1e-300), 1e-300);
    }
    use super::*;
    use std::f64::consts::PI;

    fn paper() -> CoarseGrainParams {
        CoarseGrainParams {
            distribution: crate::engine::factory::sandy_loam_for_tests(),
            surface_energy_pp_j_m2: 4.0,
            surface_energy_pw_j_m2: 4.0,
            particle_shear_modulus_pa: 20e6,
            rolling_friction_pp: 0.462,
            rolling_friction_pw: 0.5,
            time_step_s: 1.7e-6,
        }
    }

    /// JKR pull-off 1.5πγR* between two equal spheres (R* = R/2) and weight (4/3)πR³ρg.
    fn bond_number(gamma: f64, radius: f64) -> f64 {
        let pull_off = 1.5 * PI * gamma * radius / 2.0;
        let weight = 4.0 / 3.0 * PI * radius.powi(3) * 2100.0 * 9.81;
        pull_off / weight
    }

    /// The dimensionless groups each rule claims to keep, recomputed from the scaled values.
    /// Tolerance 1e-12 relative: only the rounding of k^exponent and of the products.
    #[test]
    fn rules_keep_their_dimensionless_groups() {
        let p = paper();
        let k = 2.5;
        let r0 = 0.5 * p.distribution.classes()[2].diameter_m;
        let (geo, rec) = coarse_grain(&p, k, CoarseGrainRule::GeometricSimilarity).unwrap();
        let r1 = 0.5 * geo.distribution.classes()[2].diameter_m;
        assert!((r1 / r0 - k).abs() < 1e-12);
        let bo0 = bond_number(p.surface_energy_pp_j_m2, r0);
        let bo1 = bond_number(geo.surface_energy_pp_j_m2, r1);
        assert!((bo1 / bo0 - 1.0).abs() < 1e-12, "Bond number kept");
        // JKR elastic–adhesive ratio γ/(G R) kept.
        let jkr = |g: &CoarseGrainParams, r: f64| {
            g.surface_energy_pp_j_m2 / (g.particle_shear_modulus_pa * r)
        };
        assert!((jkr(&geo, r1) / jkr(&p, r0) - 1.0).abs() < 1e-12);
        assert_eq!(rec.apparatus_length_factor, k);
        assert!((rec.duration_factor - k.sqrt()).abs() < 1e-15);

        let (fixed, rec) = coarse_grain(&p, k, CoarseGrainRule::FixedApparatus).unwrap();
        // Bulk cohesive stress ∝ F_c/R² = 1.5πγR*/R² ∝ γ/R kept; Bond number falls as 1/k.
        let stress = |g: &CoarseGrainParams, r: f64| g.surface_energy_pp_j_m2 / r;
        assert!((stress(&fixed, r1) / stress(&p, r0) - 1.0).abs() < 1e-12);
        let bo_fixed = bond_number(fixed.surface_energy_pp_j_m2, r1);
        assert!((bo_fixed / bo0 - 1.0 / k).abs() < 1e-12);
        assert!((fixed.time_step_s / p.time_step_s - k).abs() < 1e-12);
        assert_eq!(fixed.rolling_friction_pp, p.rolling_friction_pp);
        assert_eq!(
            fixed.distribution.classes()[0].mass_fraction,
            p.distribution.classes()[0].mass_fraction
        );
        // The record names every changed quantity: 3 diameters, 2 surface energies, G, dt.
        assert_eq!(rec.scaled.len(), 7);
        assert!(rec.to_markdown().contains("surface_energy_pp_j_m2"));
    }

    #[test]
    fn identity_and_bad_factor() {
        let p = paper();
        let (same, _) = coarse_grain(&p, 1.0, CoarseGrainRule::FixedApparatus).unwrap();
        assert_eq!(same, p);
        assert!(coarse_grain(&p, 0.0, CoarseGrainRule::FixedApparatus).is_err());
        assert!(coarse_grain(&p, f64::NAN, CoarseGrainRule::GeometricSimilarity).is_err());
    }
}
