//! Contact store: the per-contact parameters (computed once, when the contact forms) and history
//! (tangential spring, JKR bond), kept while the pair stays within its interaction range.
//!
//! Particle pairs live alongside the Verlet candidate lists of [`crate::engine::neighbour`]: entry `k` of
//! the list has `slot[k]`, an index into `active` or [`NO_CONTACT`]. When the lists are rebuilt,
//! every active contact is carried over by merging the old and new rows of its owner, both sorted
//! by the partner's stable id, so a contact (a JKR contact at a gap, too) survives any rebuild and
//! any reordering of particle slots. Wall contacts are a list sorted by (particle slot, wall,
//! feature), merged step by step. Design: `docs/neighbour-search.md`.

use crate::engine::contact::{ContactHistory, ContactParams};
use crate::engine::neighbour::NeighbourList;
use crate::engine::particles::Particles;
use crate::engine::walls::FeatureKey;
use serde::{Deserialize, Serialize};

/// Marks a candidate pair with no active contact.
pub const NO_CONTACT: u32 = u32::MAX;

/// A contact in force: its pair parameters, its history and the largest gap it survives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ActiveContact {
    /// Parameters of the pair, computed when the contact formed.
    pub params: ContactParams,
    /// State carried from step to step.
    pub history: ContactHistory,
    /// The contact persists while the overlap stays above −`range_m` (JKR: δ_c; Hertz: 0).
    pub range_m: f64,
}

/// Contacts between particles, indexed in parallel with a [`NeighbourList`].
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PairContacts {
    /// For each candidate entry, the index of its contact in `active`, or [`NO_CONTACT`].
    pub slot: Vec<u32>,
    /// Contact records; some are vacant (listed in `free`).
    pub active: Vec<ActiveContact>,
    free: Vec<u32>,
    /// Carried contacts grouped by owner stable id: rows `carried_start[id]..carried_start[id+1]`.
    carried_start: Vec<u32>,
    /// (partner stable id, index into `previous`), sorted by partner id within a row.
    carried: Vec<(u32, u32)>,
    previous: Vec<ActiveContact>,
}

impl PairContacts {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of contacts in force.
    pub fn count(&self) -> usize {
        self.active.len() - self.free.len()
    }

    /// Records the contacts of `list` by stable ids; call before particles are permuted and the
    /// list rebuilt, then [`PairContacts::finish_rebuild`].
    pub fn begin_rebuild(&mut self, list: &NeighbourList, particles: &Particles) {
        // Rows are indexed by stable id; ids of removed particles stay unused.
        let n = particles.slot_of_id.len();
        self.carried_start.clear();
        self.carried_start.resize(n + 1, 0);
        self.carried.clear();
        self.carried.resize(self.count(), (0, 0));
        // Rows of the old list: particles appended since are new and own nothing yet.
        let old_n = list.start.len().saturating_sub(1);
        if self.slot.len() == list.partner.len() && old_n <= n {
            for p in 0..old_n {
                let row = list.start[p] as usize..list.start[p + 1] as usize;
                let in_force = self.slot[row].iter().filter(|&&c| c != NO_CONTACT).count();
                self.carried_start[particles.id[p] as usize + 1] = in_force as u32;
            }
            for i in 1..=n {
                self.carried_start[i] += self.carried_start[i - 1];
            }
            for p in 0..old_n {
                let mut cursor = self.carried_start[particles.id[p] as usize] as usize;
                for k in list.start[p] as usize..list.start[p + 1] as usize {
                    let c = self.slot[k];
                    if c != NO_CONTACT {
                        let partner_id = particles.id[list.partner[k] as usize];
                        self.carried[cursor] = (partner_id, c);
                        cursor += 1;
                    }
                }
            }
        }
        std::mem::swap(&mut self.active, &mut self.previous);
        self.active.clear();
        self.free.clear();
    }

    /// Re-attaches the carried contacts to the rebuilt `list`, storing them in list order.
    pub fn finish_rebuild(&mut self, list: &NeighbourList, particles: &Particles) {
        self.slot.clear();
        self.slot.resize(list.partner.len(), NO_CONTACT);
        for p in 0..particles.len() {
            let owner = particles.id[p] as usize;
            let carried = &self.carried
                [self.carried_start[owner] as usize..self.carried_start[owner + 1] as usize];
            let mut c = 0;
            for k in list.start[p] as usize..list.start[p + 1] as usize {
                let partner_id = particles.id[list.partner[k] as usize];
                while c < carried.len() && carried[c].0 < partner_id {
                    c += 1; // out of range of the new list: it had left its range.
                }
                if c < carried.len() && carried[c].0 == partner_id {
                    self.slot[k] = self.active.len() as u32;
                    self.active.push(self.previous[carried[c].1 as usize]);
                    c += 1;
                }
            }
        }
    }

    /// Starts contact `contact` on candidate entry `k`.
    pub fn open(&mut self, k: usize, contact: ActiveContact) {
        let c = match self.free.pop() {
            Some(c) => {
                self.active[c as usize] = contact;
                c
            }
            None => {
                self.active.push(contact);
                (self.active.len() - 1) as u32
            }
        };
        self.slot[k] = c;
    }

    /// Ends the contact on candidate entry `k`.
    pub fn close(&mut self, k: usize) {
        let c = self.slot[k];
        debug_assert_ne!(c, NO_CONTACT);
        self.free.push(c);
        self.slot[k] = NO_CONTACT;
    }
}

/// A particle–wall contact with its key.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallContact {
    /// Particle slot.
    pub particle: u32,
    /// Wall index.
    pub wall: u32,
    /// Feature of the wall.
    pub feature: FeatureKey,
    /// Parameters and history.
    pub contact: ActiveContact,
}

impl WallContact {
    /// Sort key: (particle slot, wall, feature).
    pub fn key(&self) -> (u32, u32, FeatureKey) {
        (self.particle, self.wall, self.feature)
    }
}

/// Particle–wall contacts, sorted by [`WallContact::key`].
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct WallContacts {
    /// Contacts of the last step.
    pub current: Vec<WallContact>,
    /// Contacts of the step before, consumed by the merge.
    pub previous: Vec<WallContact>,
}

impl WallContacts {
    /// Makes the current contacts the previous ones, ready for a new step's merge.
    pub fn begin_step(&mut self) {
        std::mem::swap(&mut self.current, &mut self.previous);
        self.current.clear();
    }

    /// Re-keys contacts after particle slots were permuted; `old_ids[s]` is the stable id that
    /// was in slot `s` before.
    pub fn remap_particles(&mut self, particles: &Particles, old_ids: &[u32]) {
        for c in &mut self.current {
            let id = old_ids[c.particle as usize];
            c.particle = particles.slot_of_id[id as usize];
        }
        self.current.sort_unstable_by_key(WallContact::key);
    }
}
