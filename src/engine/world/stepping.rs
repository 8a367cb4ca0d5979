//! The step (`docs/time-integration.md`) and the neighbour update (`docs/neighbour-search.md`):
//! kicks, drift, wall motion, Verlet rebuilds with the contacts carried over.

use crate::engine::error::{Result, SandfishError};
use crate::engine::integrator::{self, Integrator};

use super::World;

impl World {
    /// Advances the world by one time step.
    ///
    /// Velocity Verlet: half kick, drift, move walls, neighbours, forces, half kick.
    /// Symplectic Euler: neighbours, forces, kick, drift, move walls.
    pub fn step(&mut self) -> Result<()> {
        match self.integrator {
            Integrator::VelocityVerlet => {
                if !self.forces_current {
                    self.update_neighbours();
                    // These torques only enter the opening half kick.
                    self.compute_forces(0.5 * self.dt)?;
                }
                integrator::kick(&mut self.particles, 0.5, self.dt);
                self.drift()?;
                self.move_walls();
                self.update_neighbours();
                // Closing half kick now, opening half kick of the next step: a full Δt.
                self.compute_forces(self.dt)?;
                integrator::kick(&mut self.particles, 0.5, self.dt);
                self.forces_current = true;
            }
            Integrator::SymplecticEuler => {
                self.update_neighbours();
                self.compute_forces(self.dt)?;
                integrator::kick(&mut self.particles, 1.0, self.dt);
                self.drift()?;
                self.move_walls();
            }
        }
        self.time += self.dt;
        self.steps += 1;
        Ok(())
    }

    /// Runs `n` steps, stopping at the first error.
    pub fn run(&mut self, n: u64) -> Result<()> {
        (0..n).try_for_each(|_| self.step())
    }

    /// Moves every particle by dt v; a non-finite result stops the run naming the particle.
    fn drift(&mut self) -> Result<()> {
        if integrator::drift(&mut self.particles, self.dt) {
            return Ok(());
        }
        let p = &self.particles;
        let bad = (0..p.len())
            .find(|&s| !(p.position[s].iter().chain(p.velocity[s].iter())).all(|c| c.is_finite()))
            .unwrap_or(0);
        Err(SandfishError::Simulation {
            message: format!(
                "particle {} has a non-finite position or velocity at step {} (t = {} s): \
                 position {:?}, velocity {:?}",
                p.id[bad],
                self.steps + 1,
                self.time + self.dt,
                p.position[bad],
                p.velocity[bad]
            ),
        })
    }

    /// Moves walls along their prescribed motion, and requests a rebuild once any wall may have
    /// moved more than skin/2 since the last one (so, with particles also moving at most skin/2,
    /// a wall feature left out of a particle's wall row stays beyond the interaction range).
    fn move_walls(&mut self) {
        let half_skin = 0.5 * self.neighbour.skin_m;
        for (wall, travel) in self.walls.iter_mut().zip(&mut self.wall_travel_m) {
            if wall.motion.is_moving() || wall.shape.moves_by_itself() {
                *travel += wall.shape.max_surface_speed(&wall.motion) * self.dt;
                wall.shape.advance(&wall.motion, self.dt);
                wall.motion.pivot += wall.motion.velocity * self.dt;
                if *travel > half_skin {
                    self.walls_changed = true;
                }
            }
        }
    }

    /// Rebuilds the grid and candidate lists if any particle moved more than skin/2, carrying
    /// every contact over (and sorting slots by cell, if enabled).
    fn update_neighbours(&mut self) {
        if !self.walls_changed
            && !self
                .list
                .needs_rebuild(&self.particles.position, self.neighbour.skin_m)
        {
            return;
        }
        self.pair_contacts
            .begin_rebuild(&self.list, &self.particles);
        self.finish_neighbour_rebuild();
    }

    /// Second half of a rebuild, after the contact store recorded its contacts by stable id:
    /// bin, sort slots, rebuild the candidate lists and wall rows, re-attach the contacts.
    pub(super) fn finish_neighbour_rebuild(&mut self) {
        self.grid.bin(&self.particles.position);
        if self.neighbour.sort_by_cell {
            self.sort_particles_by_cell();
        }
        let max_gap = self.particle_range_m + self.neighbour.skin_m;
        self.list.build(&self.grid, &self.particles, max_gap);
        self.pair_contacts
            .finish_rebuild(&self.list, &self.particles);
        self.build_wall_rows();
        self.walls_changed = false;
    }

    /// Lists, per particle, the walls it may touch before the next rebuild: each wall with a
    /// feature within range + skin (particles and walls each move at most skin/2 between
    /// rebuilds, `move_walls`, so a wall left out stays beyond its range), and every wall whose
    /// speed has no bound.
    fn build_wall_rows(&mut self) {
        let reach = self.wall_range_m + self.neighbour.skin_m;
        let p = &self.particles;
        self.wall_rows_start.clear();
        self.wall_rows.clear();
        self.wall_rows_start.push(0);
        for (travel, wall) in self.wall_travel_m.iter_mut().zip(&self.walls) {
            let unbounded = (wall.motion.is_moving() || wall.shape.moves_by_itself())
                && wall.shape.max_surface_speed(&wall.motion).is_infinite();
            *travel = if unbounded { f64::INFINITY } else { 0.0 };
        }
        for i in 0..p.len() {
            for (w, wall) in self.walls.iter_mut().enumerate() {
                let mut near = self.wall_travel_m[w].is_infinite();
                if !near {
                    wall.shape
                        .sphere_contacts(&p.position[i], p.radius[i], reach, &mut |_, _| {
                            near = true
                        });
                }
                if near {
                    self.wall_rows.push(w as u32);
                }
            }
            self.wall_rows_start.push(self.wall_rows.len() as u32);
        }
    }

    /// Permutes particle slots into the grid's Morton cell order and re-bins the grid for the
    /// new slots.
    fn sort_particles_by_cell(&mut self) {
        let s = &mut self.scratch;
        self.grid.locality_order(&mut s.order);
        s.old_ids.clear();
        s.old_ids.extend_from_slice(&self.particles.id);
        self.particles.permute(&s.order, &mut s.permute);
        self.wall_contacts
            .remap_particles(&self.particles, &s.old_ids);
        self.grid.bin(&self.particles.position);
    }
}
