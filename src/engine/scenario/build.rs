//! The world of a validated scenario: materials, pairs, spheres and walls in file order, then
//! the `[world]`, `[time_step]` and `[guards]` settings.

use super::Scenario;
use super::fields::v3;
use super::schema::IntegratorName;
use crate::Result;
use crate::engine::integrator::Integrator;
use crate::engine::world::{DEFAULT_MAX_IMPACT_VELOCITY, World, WorldBuilder};

impl Scenario {
    /// A [`WorldBuilder`] holding the scenario's world.
    pub fn world_builder(&self) -> WorldBuilder {
        let mut b = WorldBuilder::new();
        for m in &self.materials {
            b.add_material(*m);
        }
        for &(x, y, pair) in &self.pairs {
            b.set_interaction(x, y, pair);
        }
        for s in &self.spheres {
            b.add_sphere(*s);
        }
        for wall in &self.walls {
            b.add_wall(wall.clone());
        }
        let w = &self.file.world;
        if let Some(r) = w.max_radius_m {
            b.max_radius(r);
        }
        if let Some(skin) = w.skin_m {
            b.skin(skin);
        }
        if let Some(sort) = w.sort_by_cell {
            b.sort_by_cell(sort);
        }
        b.domain(v3(w.domain_min_m), v3(w.domain_max_m))
            .gravity(v3(w.gravity_m_s2))
            .time_step(self.time_step_s)
            .integrator(match w.integrator {
                IntegratorName::VelocityVerlet => Integrator::VelocityVerlet,
                IntegratorName::SymplecticEuler => Integrator::SymplecticEuler,
            })
            .rolling_resistance(w.rolling_resistance)
            .twisting_resistance(w.twisting_resistance)
            .max_overlap_fraction(self.file.guards.max_overlap_fraction)
            .max_impact_velocity(
                self.file
                    .time_step
                    .max_impact_velocity_m_s
                    .unwrap_or(DEFAULT_MAX_IMPACT_VELOCITY),
            );
        b
    }

    /// Builds the world at step 0.
    pub fn build_world(&self) -> Result<World> {
        self.world_builder().build()
    }
}
