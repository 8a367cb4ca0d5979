//! An experiment as a protocol over an engine [`Scenario`]: the experiment file is turned into a
//! scenario (materials, pairs, particles, walls, time step, guards), the scenario builds the
//! [`World`], and the run is a sequence of phases, each stepping the world in chunks until its
//! stop criterion holds (fill, settle, lift and rest for the repose test; settle for the soil
//! bin). The phases of each experiment are in [`super::repose_phases`] and
//! [`super::soil_bin`]; what is common to them is here.

use std::path::Path;

use crate::engine::scenario::Scenario;
use crate::engine::scenario::schema::ScenarioFile;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::contact::{InteractionPair, PairFields};
    use crate::engine::material::Material;
    use crate::engine::scenario::schema::{
        GeometryEntry, GuardSection, InteractionEntry, MaterialEntry, OutputSection, ParticleEntry,
        RunSection, TimeStepSection, WorldSection,
    };

    /// Every f64 of a composed file comes back with its bits: a signed zero, a sum that is not
    /// its decimal (0.1 + 0.2) and a cube root.
    #[test]
    fn a_composed_file_keeps_every_bit_through_its_text() {
        let odd = [-0.0, 0.1 + 0.2, 2f64.cbrt()];
        let steel = Material::new(7.9e10, 0.3, 7850.0).unwrap();
        let pair = InteractionPair::new(PairFields {
            restitution: 0.5,
            static_friction: 0.5,
            rolling_friction: 0.1,
            ..PairFields::default()
        })
        .unwrap();
        let file = ScenarioFile {
            name: "bits".into(),
            description: String::new(),
            world: WorldSection {
                gravity_m_s2: [0.0, 0.0, -9.81],
                domain_min_m: [-1.0; 3],
                domain_max_m: [1.0; 3],
                ..WorldSection::default()
            },
            time_step: TimeStepSection {
                seconds: Some(1e-6),
                rayleigh_fraction: None,
                max_impact_velocity_m_s: None,
            },
            run: RunSection {
                duration_s: None,
                steps: Some(1),
            },
            materials: vec![MaterialEntry::of("steel", &steel)],
            interactions: vec![InteractionEntry::of(["steel", "steel"], &pair)],
            particles: vec![ParticleEntry {
                material: "steel".into(),
                radius_m: 0.01,
                position_m: [0.0, 0.0, 0.5],
                velocity_m_s: odd,
                angular_velocity_rad_s: [0.0; 3],
                fixed: false,
            }],
            factories: Vec::new(),
            geometry: vec![GeometryEntry::Plane {
                material: "steel".into(),
                point_m: odd,
                // Facing down, so the sphere at z = 0.5 m is in front of the plane at z = 1.26 m
                // (validation takes the first step, which a sphere behind a plane fails).
                normal: [-0.0, -0.0, -1.0],
                half_extent_m: None,
                u_axis: None,
                motion: None,
            }],
            outflow: None,
            guards: GuardSection::default(),
            output: OutputSection::default(),
        };
        let scenario = scenario_of(&file, "bits").unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let back = scenario.file();
        assert_eq!(bits(&back.particles[0].velocity_m_s), bits(&odd));
        let GeometryEntry::Plane {
            point_m, normal, ..
        } = &back.geometry[0]
        else {
            panic!("a plane");
        };
        assert_eq!(bits(point_m), bits(&odd));
        assert_eq!(bits(normal), bits(&[-0.0, -0.0, -1.0]));
    }
}
