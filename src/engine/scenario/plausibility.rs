//! Plausibility ranges: magnitudes far outside anything a granular simulation runs (gravity of
//! 1e30 m/s², a friction coefficient of 1e300, grains at 1000 m/s) are refused as the typos they
//! almost always are, before any work. `[guards] allow_implausible_values = true` lifts these
//! ranges (the hard limits — finite, positive, a stable step — stay). The initial speeds are also
//! checked against `time_step.max_impact_velocity_m_s`, the speed the step is made stable for;
//! that check is not lifted. Ranges: `docs/scenario-format.md`, "Plausibility ranges".

use super::schema::{ScenarioFile, SizeDistributionEntry};
use crate::engine::world::DEFAULT_MAX_IMPACT_VELOCITY;
use crate::{Result, SandfishError};

/// Largest magnitude of `world.gravity_m_s2` (m/s²): 100 g.
pub const MAX_GRAVITY_M_S2: f64 = 1000.0;
/// Largest friction coefficient (static and rolling).
pub const MAX_FRICTION: f64 = 10.0;
/// Largest surface energy (J/m²).
pub const MAX_SURFACE_ENERGY_J_M2: f64 = 1000.0;
/// Range of the shear modulus (Pa): a soft gel to above diamond.
pub const SHEAR_MODULUS_RANGE_PA: (f64, f64) = (1e3, 1e12);
/// Range of the material density (kg/m³): a foam bead to above osmium.
pub const DENSITY_RANGE_KG_M3: (f64, f64) = (1.0, 3e4);
/// Range of a particle radius (m).
pub const RADIUS_RANGE_M: (f64, f64) = (1e-6, 1.0);
/// Largest speed (m/s): initial particle speeds and `max_impact_velocity_m_s`.
pub const MAX_SPEED_M_S: f64 = 100.0;

/// Refuses a value outside its plausibility range, unless the file lifts the ranges. Reads the
/// file only, so it runs before any fill.
pub(super) fn check_plausible(file: &ScenarioFile) -> Result<()> {
    if file.guards.allow_implausible_values {
        return Ok(());
    }
    let g = file.world.gravity_m_s2;
    let g_norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    at_most(
        "world.gravity_m_s2",
        g_norm,
        MAX_GRAVITY_M_S2,
        "m/s^2 (magnitude)",
    )?;
    for (k, m) in file.materials.iter().enumerate() {
        let path = format!("materials[{k}]");
        let g = m.shear_modulus_pa;
        within(
            &format!("{path}.shear_modulus_pa"),
            g,
            SHEAR_MODULUS_RANGE_PA,
            "Pa",
        )?;
        let rho = m.density_kg_m3;
        within(
            &format!("{path}.density_kg_m3"),
            rho,
            DENSITY_RANGE_KG_M3,
            "kg/m^3",
        )?;
    }
    for (k, i) in file.interactions.iter().enumerate() {
        let path = format!("interactions[{k}]");
        at_most(
            &format!("{path}.static_friction"),
            i.static_friction,
            MAX_FRICTION,
            "",
        )?;
        at_most(
            &format!("{path}.rolling_friction"),
            i.rolling_friction,
            MAX_FRICTION,
            "",
        )?;
        let gamma = i.surface_energy_j_m2;
        at_most(
            &format!("{path}.surface_energy_j_m2"),
            gamma,
            MAX_SURFACE_ENERGY_J_M2,
            "J/m^2",
        )?;
    }
    if let Some(v) = file.time_step.max_impact_velocity_m_s {
        at_most("time_step.max_impact_velocity_m_s", v, MAX_SPEED_M_S, "m/s")?;
    }
    for (k, p) in file.particles.iter().enumerate() {
        within(
            &format!("particles[{k}].radius_m"),
            p.radius_m,
            RADIUS_RANGE_M,
            "m",
        )?;
    }
    for (k, f) in file.factories.iter().enumerate() {
        let path = format!("factories[{k}].size_distribution");
        let (diameters, scale) = match &f.size_distribution {
            SizeDistributionEntry::Constant { diameter_m } => (vec![*diameter_m], 1.0),
            SizeDistributionEntry::Classes {
                diameter_m, scale, ..
            } => (diameter_m.clone(), *scale),
        };
        for d in diameters {
            within(
                &format!("{path} (radius)"),
                0.5 * d * scale,
                RADIUS_RANGE_M,
                "m",
            )?;
        }
    }
    Ok(())
}

/// Refuses an initial particle speed (`particles[k].velocity_m_s`, `factories[k].velocity_m_s`)
/// above `time_step.max_impact_velocity_m_s` (default [`DEFAULT_MAX_IMPACT_VELOCITY`]): the
/// step would not be stable for the impacts it makes. Reads the file only.
pub(super) fn check_initial_speeds(file: &ScenarioFile) -> Result<()> {
    let v_max = file
        .time_step
        .max_impact_velocity_m_s
        .unwrap_or(DEFAULT_MAX_IMPACT_VELOCITY);
    let speeds = file
        .particles
        .iter()
        .enumerate()
        .map(|(k, p)| (format!("particles[{k}].velocity_m_s"), p.velocity_m_s))
        .chain(
            file.factories
                .iter()
                .enumerate()
                .map(|(k, f)| (format!("factories[{k}].velocity_m_s"), f.velocity_m_s)),
        );
    for (key, v) in speeds {
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        // NaN components are refused later as not finite, by the same key.
        if speed > v_max {
            return Err(SandfishError::invalid(
                key,
                format!("speed {} m/s", shown(speed)),
                format!(
                    "at most time_step.max_impact_velocity_m_s = {v_max} m/s, the impact speed \
                     the time step is made stable for (raise it to start particles faster)"
                ),
            ));
        }
    }
    Ok(())
}

/// `v` as typed in a file: plain for ordinary magnitudes, in exponent form for huge or tiny ones.
fn shown(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn lifted() -> &'static str {
    "a plausibility range; set [guards] allow_implausible_values = true to run it anyway"
}

/// Values that are not finite or not positive are left to the hard checks, which name them.
fn at_most(field: &str, v: f64, max: f64, unit: &str) -> Result<()> {
    if !v.is_finite() || v <= max {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            field,
            format!("{} {unit}", shown(v)).trim_end(),
            format!("at most {max} {unit} ({})", lifted()).replace("  ", " "),
        ))
    }
}

fn within(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<()> {
    if !v.is_finite() || v <= 0.0 || (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            field,
            format!("{} {unit}", shown(v)),
            format!("in [{lo:e}, {hi:e}] {unit} ({})", lifted()),
        ))
    }
}
