//! The interaction pair: what a contact between two materials is made of, as LAMMPS
//! `pair_style granular` chooses it per pair of atom types (`docs/contact-models.md`).
//!
//! Restitution, static and rolling friction, the JKR surface energy and the cohesion law, and the
//! sub-models the pair's contacts use: the rolling-resistance form, the twisting law and the JKR
//! friction load. A sub-model the pair does not name (`None`) is the world's default
//! ([`crate::engine::world::WorldBuilder::rolling_resistance`] and its siblings), so two pairs
//! in one world can differ while a world that names none keeps one form everywhere
//! (`docs/contact-models.md` §Sub-models per pair; test: `tests/rolling_friction.rs`,
//! `pairs_on_different_forms_match_single_form_worlds_contact_by_contact`).
//!
//! A pair validates on construction and on deserialisation, so a scenario file with a bad value
//! is an error naming the field, never a panic later.

use super::rolling::RollingResistance;
use super::twisting::TwistingResistance;
use super::{CohesionModel, JkrFrictionLoad};
use crate::{Result, SandfishError};
use serde::{Deserialize, Serialize};

/// Properties of a pair of materials (Table 9's "particle–particle" and "particle–steel" rows).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PairFields")]
pub struct InteractionPair {
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Coefficient of static friction μ_s, ≥ 0.
    pub static_friction: f64,
    /// Coefficient of rolling friction μ_r, ≥ 0.
    pub rolling_friction: f64,
    /// JKR surface energy γ (J/m²), ≥ 0; only used when `cohesion` is a JKR model.
    pub surface_energy_j_m2: f64,
    /// Cohesion law between the two materials.
    pub cohesion: CohesionModel,
    /// The pair's rolling-resistance form; `None`: the world's, read at every step.
    pub rolling_resistance: Option<RollingResistance>,
    /// The pair's twisting law; `None`: the world's, read at every step.
    pub twisting_resistance: Option<TwistingResistance>,
    /// The load the pair's friction and rolling resistance act with under JKR; `None`: the
    /// world's, taken when a contact forms.
    pub jkr_friction_load: Option<JkrFrictionLoad>,
}

/// The named fields of an [`InteractionPair`], unvalidated: the argument of
/// [`InteractionPair::new`] and the target of deserialisation. `Default` gives zero coefficients
/// and no cohesion, and leaves every sub-model to the world, so a call names what it sets:
/// `PairFields { restitution: 0.5, static_friction: 0.3, ..PairFields::default() }`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairFields {
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Coefficient of static friction μ_s, ≥ 0.
    pub static_friction: f64,
    /// Coefficient of rolling friction μ_r, ≥ 0.
    pub rolling_friction: f64,
    /// JKR surface energy γ (J/m²), ≥ 0.
    pub surface_energy_j_m2: f64,
    /// Cohesion law.
    pub cohesion: CohesionModel,
    /// Rolling-resistance form; `None`: the world's.
    #[serde(default)]
    pub rolling_resistance: Option<RollingResistance>,
    /// Twisting law; `None`: the world's.
    #[serde(default)]
    pub twisting_resistance: Option<TwistingResistance>,
    /// JKR friction load; `None`: the world's.
    #[serde(default)]
    pub jkr_friction_load: Option<JkrFrictionLoad>,
}

impl TryFrom<PairFields> for InteractionPair {
    type Error = SandfishError;
    fn try_from(fields: PairFields) -> Result<Self> {
        InteractionPair::new(fields)
    }
}

impl InteractionPair {
    /// A validated pair: 0 < e ≤ 1, μ_s ≥ 0, μ_r ≥ 0, γ ≥ 0 (all finite).
    ///
    /// e = 0 is excluded because β = ln e / √(ln² e + π²) needs ln e finite (β → −1 as e → 0).
    pub fn new(fields: PairFields) -> Result<Self> {
        let PairFields {
            restitution,
            static_friction,
            rolling_friction,
            surface_energy_j_m2,
            cohesion,
            rolling_resistance,
            twisting_resistance,
            jkr_friction_load,
        } = fields;
        if !(restitution > 0.0 && restitution <= 1.0) {
            return Err(SandfishError::invalid(
                "restitution",
                restitution,
                "in (0, 1]",
            ));
        }
        for (field, value) in [
            ("static_friction", static_friction),
            ("rolling_friction", rolling_friction),
            ("surface_energy_j_m2", surface_energy_j_m2),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SandfishError::invalid(field, value, "finite and >= 0"));
            }
        }
        Ok(InteractionPair {
            restitution,
            static_friction,
            rolling_friction,
            surface_energy_j_m2,
            cohesion,
            rolling_resistance,
            twisting_resistance,
            jkr_friction_load,
        })
    }

    /// The rolling form of this pair's contacts in a world whose default form is `default`.
    pub fn rolling_form(&self, default: RollingResistance) -> RollingResistance {
        self.rolling_resistance.unwrap_or(default)
    }
}
