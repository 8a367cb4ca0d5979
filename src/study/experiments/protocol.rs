//! An experiment as a protocol over an engine [`Scenario`]: the experiment file is turned into a
//! scenario (materials, pairs, particles, walls, time step, guards), the scenario builds the
//! [`World`], and the run is a sequence of phases, each stepping the world in chunks until its
//! stop criterion holds (fill, settle, lift and rest for the repose test; settle for the soil
//! bin). The phases of each experiment are in [`super::repose_phases`] and
//! [`super::soil_bin`]; what is common to them is here.

use std::path::Path;

use crate::engine::contact::CohesionModel;
use crate::engine::material::{InteractionPair, Material};
use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::{
    CohesionName, InteractionEntry, MaterialEntry, ScenarioFile,
};
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// The engine scenario of a scenario file composed in code. The file goes through its TOML text
/// (`toml` writes every `f64` in its shortest round-trip form, so the parse gives back the same
/// bits) and is validated as any scenario file is; `name` labels errors.
pub fn scenario_of(file: &ScenarioFile, name: &str) -> Result<Scenario> {
    let text = toml::to_string(file).map_err(|e| SandfishError::Format {
        path: name.to_string(),
        message: e.to_string(),
    })?;
    Scenario::parse(&text, Path::new("."), name)
}

/// What a phase's criterion says after a chunk of steps.
#[derive(Debug, Clone, PartialEq)]
pub enum Check<T> {
    /// Run another chunk.
    Continue,
    /// The phase is over, with this result.
    Stop(T),
}

/// Steps `world` in chunks of `chunk_steps`, asking `criterion` after each chunk, until it says
/// [`Check::Stop`]. The criterion sees the world only between chunks, so a phase's result does
/// not depend on how the criterion is written, only on the chunk length.
pub fn run_phase<T>(
    world: &mut World,
    chunk_steps: u64,
    mut criterion: impl FnMut(&World) -> Result<Check<T>>,
) -> Result<T> {
    loop {
        world.run(chunk_steps)?;
        if let Check::Stop(result) = criterion(world)? {
            return Ok(result);
        }
    }
}

/// The whole number of steps of `interval_s` at step `dt_s`, rounded up, at least one.
pub fn steps_in(interval_s: f64, dt_s: f64) -> u64 {
    ((interval_s / dt_s).ceil() as u64).max(1)
}

/// The `[[materials]]` entry of `material`, named `name`.
pub fn material_entry(name: &str, material: &Material) -> MaterialEntry {
    MaterialEntry {
        name: name.to_string(),
        shear_modulus_pa: material.shear_modulus_pa,
        poisson_ratio: material.poisson_ratio,
        density_kg_m3: material.density_kg_m3,
    }
}

/// The `[[interactions]]` entry of `pair` between the materials named `materials`.
pub fn interaction_entry(materials: [&str; 2], pair: &InteractionPair) -> InteractionEntry {
    InteractionEntry {
        materials: materials.map(String::from),
        restitution: pair.restitution,
        static_friction: pair.static_friction,
        rolling_friction: pair.rolling_friction,
        surface_energy_j_m2: pair.surface_energy_j_m2,
        cohesion: match pair.cohesion {
            CohesionModel::None => CohesionName::None,
            CohesionModel::JkrEdem => CohesionName::JkrEdem,
            CohesionModel::JkrHysteretic => CohesionName::JkrHysteretic,
        },
    }
}
