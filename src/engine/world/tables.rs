//! The materials and the symmetric table of interaction pairs, the parameters of a new contact
//! from them, and the checks every pair in use must pass: the time step and the interaction range.

use serde::{Deserialize, Serialize};

use crate::engine::contact::InteractionPair;
use crate::engine::contact::{self, ContactParams, rolling};
use crate::engine::error::{Result, SandfishError};
use crate::engine::material::Material;
use crate::engine::particles::Particles;
use crate::engine::timestep;
use crate::engine::walls::Wall;

/// Materials and the symmetric per-material-pair interaction table.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct MaterialTables {
    pub(super) materials: Vec<Material>,
    pub(super) pairs: Vec<Option<InteractionPair>>,
    /// The JKR friction load of every contact ([`contact::JkrFrictionLoad`]).
    pub(super) jkr_friction_load: contact::JkrFrictionLoad,
}

impl MaterialTables {
    pub(super) fn pair(&self, a: usize, b: usize) -> Result<&InteractionPair> {
        self.pairs[a * self.materials.len() + b]
            .as_ref()
            .ok_or_else(|| {
                SandfishError::invalid(
                    format!("world.interactions[{a}][{b}]"),
                    "missing",
                    "interaction properties for every pair of materials that can meet",
                )
            })
    }

    /// Checks that every pair of materials that can meet (of particles, of particles and walls)
    /// has interaction properties; returns which materials the particles use.
    pub(super) fn check_pairs_in_use(
        &self,
        particles: &Particles,
        walls: &[Wall],
    ) -> Result<Vec<bool>> {
        let n_mat = self.materials.len();
        let used: Vec<bool> = (0..n_mat)
            .map(|m| particles.material.iter().any(|&pm| pm as usize == m))
            .collect();
        for a in (0..n_mat).filter(|&a| used[a]) {
            for b in (0..n_mat).filter(|&b| used[b]) {
                self.pair(a, b)?;
            }
            for wall in walls {
                self.pair(a, wall.material)?;
            }
        }
        Ok(used)
    }

    /// Parameters of a new particle–particle contact.
    pub(super) fn particle_params(&self, p: &Particles, i: usize, j: usize) -> ContactParams {
        let (mi, mj) = (p.material[i] as usize, p.material[j] as usize);
        // Validated in `WorldBuilder::build` for every material pair in use.
        let pair = self.pairs[mi * self.materials.len() + mj]
            .as_ref()
            .expect("interaction table checked at build");
        ContactParams::between_particles(
            &self.materials[mi],
            &self.materials[mj],
            pair,
            p.radius[i],
            p.mass[i],
            p.radius[j],
            p.mass[j],
        )
        .with_jkr_friction_load(pair.jkr_friction_load.unwrap_or(self.jkr_friction_load))
    }

    /// Parameters of a new particle–wall contact.
    pub(super) fn wall_params(
        &self,
        p: &Particles,
        i: usize,
        wall_material: usize,
    ) -> ContactParams {
        let mi = p.material[i] as usize;
        let pair = self.pairs[mi * self.materials.len() + wall_material]
            .as_ref()
            .expect("interaction table checked at build");
        ContactParams::particle_wall(
            &self.materials[mi],
            &self.materials[wall_material],
            pair,
            p.radius[i],
            p.mass[i],
        )
        .with_jkr_friction_load(pair.jkr_friction_load.unwrap_or(self.jkr_friction_load))
    }

    /// Refuses a step above the stability bound of the stiffest contact that can occur: for
    /// every material pair in use, between the smallest spheres of each material and between
    /// those and every wall (the bound scales with the radius, so the smallest is stiffest),
    /// shortened for the pairs whose rolling form (their own, or `default_form`) is a spring
    /// ([`timestep::stable_time_step_for`]).
    pub(super) fn check_time_step(
        &self,
        dt: f64,
        max_impact_velocity: f64,
        default_form: rolling::RollingResistance,
        particles: &Particles,
        walls: &[Wall],
    ) -> Result<()> {
        let n = self.materials.len();
        let mut smallest: Vec<Option<(f64, f64)>> = vec![None; n];
        for s in 0..particles.len() {
            let m = particles.material[s] as usize;
            let r = particles.radius[s];
            if smallest[m].is_none_or(|(r0, _)| r < r0) {
                smallest[m] = Some((r, particles.mass[s]));
            }
        }
        for (a, &sa) in smallest.iter().enumerate() {
            let Some((ra, ma)) = sa else {
                continue;
            };
            for (b, &sb) in smallest.iter().enumerate() {
                let Some((rb, mb)) = sb else {
                    continue;
                };
                let pair = self.pair(a, b)?;
                let params = ContactParams::between_particles(
                    &self.materials[a],
                    &self.materials[b],
                    pair,
                    ra,
                    ma,
                    rb,
                    mb,
                );
                let spring = pair.rolling_form(default_form).is_spring();
                timestep::check_time_step_for(dt, &params, max_impact_velocity, spring)?;
            }
            for w in walls {
                let pair = self.pair(a, w.material)?;
                let params = ContactParams::particle_wall(
                    &self.materials[a],
                    &self.materials[w.material],
                    pair,
                    ra,
                    ma,
                );
                let spring = pair.rolling_form(default_form).is_spring();
                timestep::check_time_step_for(dt, &params, max_impact_velocity, spring)?;
            }
        }
        Ok(())
    }

    /// Largest interaction ranges (particle–particle, particle–wall) for spheres up to `r_max`.
    /// JKR's δ_c grows with R* (as R*^{1/3}), so the largest radius bounds it.
    pub(super) fn largest_ranges(
        &self,
        r_max: f64,
        used: &[bool],
        walls: &[Wall],
    ) -> Result<(f64, f64)> {
        let mass = 1.0; // δ_c does not depend on mass; any positive value.
        let mut particle: f64 = 0.0;
        let mut wall: f64 = 0.0;
        let n = self.materials.len();
        for a in (0..n).filter(|&a| used[a]) {
            for b in (0..n).filter(|&b| used[b]) {
                let params = ContactParams::between_particles(
                    &self.materials[a],
                    &self.materials[b],
                    self.pair(a, b)?,
                    r_max,
                    mass,
                    r_max,
                    mass,
                );
                particle = particle.max(contact::contact_range(&params));
            }
            for w in walls {
                let params = ContactParams::particle_wall(
                    &self.materials[a],
                    &self.materials[w.material],
                    self.pair(a, w.material)?,
                    r_max,
                    mass,
                );
                wall = wall.max(contact::contact_range(&params));
            }
        }
        Ok((particle, wall))
    }
}
