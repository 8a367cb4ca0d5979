//! The force passes of a step: gravity, every particle–particle candidate pair and every
//! particle–wall contact (geometry discovery, contact persistence, the overlap guard), each
//! contact applied by [`interact`].

use nalgebra::Vector3;

use crate::engine::contact::{self, ContactGeometry, ContactHistory};
use crate::engine::contacts::{ActiveContact, NO_CONTACT, WallContact, WallContacts};
use crate::engine::error::{Result, SandfishError};
use crate::engine::walls::{FeatureKey, SurfaceContact};

use super::interaction::{Bodies, SubModelDefaults, interact};
use super::rolling_resistance::RollingCapacity;
use super::{Scratch, World};

impl World {
    /// Gravity plus all contact forces on particles and walls, then rolling resistance; the
    /// torques will change the spins they were computed from over `spin_horizon` (s).
    pub(super) fn compute_forces(&mut self, spin_horizon: f64) -> Result<()> {
        self.apply_gravity();
        self.particle_contact_forces()?;
        self.wall_contact_forces()?;
        self.apply_rolling_resistance(spin_horizon);
        Ok(())
    }

    /// The sub-models of contacts whose pair names none of its own.
    fn sub_model_defaults(&self) -> SubModelDefaults {
        SubModelDefaults {
            rolling: self.rolling_resistance,
            twisting: self.twisting_resistance,
        }
    }

    /// Resets forces to m g, torques and rolling capacities to zero.
    fn apply_gravity(&mut self) {
        let p = &mut self.particles;
        for ((f, t), &m) in p.force.iter_mut().zip(p.torque.iter_mut()).zip(&p.mass) {
            *f = self.gravity * m;
            *t = Vector3::zeros();
        }
        self.scratch.rolling_capacity.clear();
        self.scratch
            .rolling_capacity
            .resize(p.len(), RollingCapacity::default());
    }

    /// Evaluates every particle pair in the candidate lists, opening contacts that came within
    /// range and closing those that left it.
    // One loop body (about 100 lines): particle i's force and torque are summed in locals and
    // added once, in this order, which the bit-for-bit results depend on.
    fn particle_contact_forces(&mut self) -> Result<()> {
        let dt = self.dt;
        let max_range = self.particle_range_m;
        let overlap_limit = self.max_overlap_fraction;
        let tables = &self.tables;
        let list = &self.list;
        let defaults = self.sub_model_defaults();
        let store = &mut self.pair_contacts;
        let capacity = &mut self.scratch.rolling_capacity;
        let p = &mut self.particles;
        for i in 0..p.len() {
            let (xi, vi, wi, ri) = (
                p.position[i],
                p.velocity[i],
                p.angular_velocity[i],
                p.radius[i],
            );
            let mut force_i = Vector3::zeros();
            let mut torque_i = Vector3::zeros();
            let mut rolling_i = RollingCapacity::default();
            for k in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.partner[k] as usize;
                let d = xi - p.position[j];
                let c = store.slot[k];
                let range = if c == NO_CONTACT {
                    max_range
                } else {
                    store.active[c as usize].range_m
                };
                let reach = ri + p.radius[j] + range;
                let dist2 = d.norm_squared();
                if dist2 > reach * reach {
                    if c != NO_CONTACT {
                        store.close(k);
                    }
                    continue;
                }
                let dist = dist2.sqrt();
                let overlap = ri + p.radius[j] - dist;
                if overlap > overlap_limit * ri.min(p.radius[j]) {
                    let xj = p.position[j];
                    return Err(overlap_error(
                        overlap,
                        ri.min(p.radius[j]),
                        overlap_limit,
                        (p.id[i], &xi, ri),
                        &format!(
                            "particle {} (centre ({:e}, {:e}, {:e}) m, radius {:e} m)",
                            p.id[j], xj.x, xj.y, xj.z, p.radius[j]
                        ),
                        self.steps,
                    ));
                }
                if c == NO_CONTACT {
                    let params = tables.particle_params(p, i, j);
                    let range_m = contact::contact_range(&params);
                    if overlap < -range_m {
                        continue;
                    }
                    let history = ContactHistory::default();
                    store.open(
                        k,
                        ActiveContact {
                            params,
                            history,
                            range_m,
                        },
                    );
                }
                let n = d / dist;
                let branch_i = n * -(ri - 0.5 * overlap);
                let branch_j = n * (p.radius[j] - 0.5 * overlap);
                let (vj, wj) = (p.velocity[j], p.angular_velocity[j]);
                let geom = ContactGeometry {
                    normal: n,
                    overlap,
                    relative_velocity: vi + wi.cross(&branch_i) - vj - wj.cross(&branch_j),
                    branch_i,
                    branch_j,
                };
                let contact = &mut store.active[store.slot[k] as usize];
                let bodies = Bodies {
                    spin_i: wi,
                    spin_j: wj,
                    radius_i: ri,
                    radius_j: p.radius[j],
                };
                let x = interact(&geom, contact, &bodies, &defaults, dt);
                force_i += x.law.force_on_i;
                torque_i += x.law.torque_on_i;
                p.force[j] -= x.law.force_on_i;
                p.torque[j] += x.law.torque_on_j;
                x.add_resistance_torques(&mut torque_i, &mut p.torque[j]);
                rolling_i.add(&x.capacity_i);
                capacity[j].add(&x.capacity_j);
            }
            p.force[i] += force_i;
            p.torque[i] += torque_i;
            capacity[i].add(&rolling_i);
        }
        Ok(())
    }

    /// Evaluates every particle–wall contact, merging this step's contacts with the last
    /// step's by (particle, wall, feature) so that histories carry over.
    // One loop body (about 110 lines): the merge cursor into last step's contacts and the split
    // borrows of walls, particles and scratch run through the whole pass.
    fn wall_contact_forces(&mut self) -> Result<()> {
        for load in &mut self.wall_load {
            *load = (Vector3::zeros(), Vector3::zeros());
        }
        self.scratch.wall_rolling_capacity.clear();
        if self.walls.is_empty() {
            return Ok(());
        }
        let dt = self.dt;
        let max_range = self.wall_range_m;
        let overlap_limit = self.max_overlap_fraction;
        let defaults = self.sub_model_defaults();
        for wall in &mut self.walls {
            wall.shape.begin_force_pass();
        }
        self.wall_contacts.begin_step();
        let WallContacts { current, previous } = &mut self.wall_contacts;
        let Scratch {
            surface,
            wall_rolling_capacity,
            ..
        } = &mut self.scratch;
        let p = &mut self.particles;
        let mut cursor = 0;
        for i in 0..p.len() {
            let (xi, ri) = (p.position[i], p.radius[i]);
            let row = self.wall_rows_start[i] as usize..self.wall_rows_start[i + 1] as usize;
            for &w in &self.wall_rows[row] {
                let (w, wall) = (w as usize, &mut self.walls[w as usize]);
                surface.clear();
                wall.shape
                    .sphere_contacts(&xi, ri, max_range, &mut |f, s| surface.push((f, s)));
                surface.sort_unstable_by_key(|&(f, _)| f);
                for &(feature, s) in surface.iter() {
                    let key = (i as u32, w as u32, feature);
                    while cursor < previous.len() && previous[cursor].key() < key {
                        cursor += 1;
                    }
                    let inherited = if cursor < previous.len() && previous[cursor].key() == key {
                        Some(previous[cursor].contact)
                    } else {
                        inherited_wall_contact(
                            previous,
                            i as u32,
                            w as u32,
                            feature,
                            surface,
                            &wall.shape,
                        )
                    };
                    let mut contact = if let Some(c) = inherited {
                        c
                    } else {
                        let params = self.tables.wall_params(p, i, wall.material);
                        let range_m = contact::contact_range(&params);
                        let history = ContactHistory::default();
                        ActiveContact {
                            params,
                            history,
                            range_m,
                        }
                    };
                    if s.overlap < -contact.range_m {
                        continue;
                    }
                    if s.overlap > overlap_limit * ri {
                        return Err(overlap_error(
                            s.overlap,
                            ri,
                            overlap_limit,
                            (p.id[i], &xi, ri),
                            &format!("wall {w}"),
                            self.steps,
                        ));
                    }
                    let n = s.normal;
                    let branch_i = n * -(ri - 0.5 * s.overlap);
                    let point = xi + branch_i;
                    let wi = p.angular_velocity[i];
                    let geom = ContactGeometry {
                        normal: n,
                        overlap: s.overlap,
                        relative_velocity: p.velocity[i] + wi.cross(&branch_i)
                            - wall.motion.velocity_at(&point)
                            - s.surface_velocity,
                        branch_i,
                        branch_j: Vector3::zeros(),
                    };
                    let bodies = Bodies {
                        spin_i: wi,
                        spin_j: wall.motion.angular_velocity,
                        radius_i: ri,
                        radius_j: f64::INFINITY,
                    };
                    let x = interact(&geom, &mut contact, &bodies, &defaults, dt);
                    p.force[i] += x.law.force_on_i;
                    p.torque[i] += x.law.torque_on_i;
                    wall.shape.record_force(feature, &-x.law.force_on_i);
                    let load = &mut self.wall_load[w];
                    load.0 -= x.law.force_on_i;
                    load.1 -= (point - wall.motion.pivot).cross(&x.law.force_on_i);
                    x.add_resistance_torques(&mut p.torque[i], &mut load.1);
                    wall_rolling_capacity.push(x.capacity_i);
                    current.push(WallContact {
                        particle: i as u32,
                        wall: w as u32,
                        feature,
                        contact,
                    });
                }
            }
        }
        Ok(())
    }
}

/// History for a new wall contact of particle slot `i` on `feature` of wall `w` that had no
/// contact on that feature last step: the contact of the same particle and wall on another
/// feature that ended this step (not in this step's `surface`) and whose history the shape lets
/// pass to `feature` (a sphere rolling from one mesh triangle or patch to its neighbour).
fn inherited_wall_contact(
    previous: &[WallContact],
    i: u32,
    w: u32,
    feature: FeatureKey,
    surface: &[(FeatureKey, SurfaceContact)],
    shape: &crate::engine::walls::WallShape,
) -> Option<ActiveContact> {
    let start = previous.partition_point(|c| (c.particle, c.wall) < (i, w));
    previous[start..]
        .iter()
        .take_while(|c| (c.particle, c.wall) == (i, w))
        .find(|c| {
            surface.iter().all(|&(f, _)| f != c.feature)
                && shape.history_may_pass(c.feature, feature)
        })
        .map(|c| c.contact)
}

/// The overlap guard's error: the overlap, its fraction of the radius it is limited by, the
/// step, and where: each particle's id, centre and radius (and the wall's index), so that a
/// reader can find the pinch in the run's VTK output.
fn overlap_error(
    overlap: f64,
    limit_radius: f64,
    limit_fraction: f64,
    particle: (u32, &Vector3<f64>, f64),
    other: &str,
    steps: u64,
) -> SandfishError {
    let (id, x, r) = particle;
    SandfishError::Simulation {
        message: format!(
            "overlap {overlap:e} m ({:.3} of the radius {limit_radius:e} m; limit {limit_fraction}) \
             between particle {id} (centre ({:e}, {:e}, {:e}) m, radius {r:e} m) and {other} at \
             step {}: the contact is outside the model's range (time step too large, velocities \
             too high, or a grain pinched by a prescribed motion)",
            overlap / limit_radius,
            x.x,
            x.y,
            x.z,
            steps + 1
        ),
    }
}
