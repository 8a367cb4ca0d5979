//! `[[materials]]` and `[[interactions]]`: named materials, the interaction properties of each
//! pair of them, and the check that every pair of materials that can touch has an entry.

use super::fields::at;
use super::schema::{CohesionName, InteractionEntry, MaterialEntry};
use crate::engine::contact::CohesionModel;
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::walls::Wall;
use crate::{Result, SandfishError};

/// Interaction properties of the materials with indices `.0` and `.1`.
pub(super) type MaterialPair = (usize, usize, InteractionPair);

/// The validated materials in file order (a material's index is its index in the world) and
/// their names.
pub(super) struct Materials {
    /// The materials.
    pub(super) materials: Vec<Material>,
    names: Vec<String>,
}

impl Materials {
    /// Validates `[[materials]]`: at least one, unique non-empty names, physical properties.
    pub(super) fn from_entries(entries: &[MaterialEntry]) -> Result<Materials> {
        if entries.is_empty() {
            return Err(SandfishError::invalid(
                "materials",
                0,
                "at least one [[materials]] table",
            ));
        }
        let mut materials = Vec::new();
        let mut names: Vec<String> = Vec::new();
        for (k, m) in entries.iter().enumerate() {
            let path = format!("materials[{k}]");
            if m.name.trim().is_empty() || names.contains(&m.name) {
                return Err(SandfishError::invalid(
                    format!("{path}.name"),
                    format!("\"{}\"", m.name),
                    "a non-empty name used by no other material",
                ));
            }
            let mat = Material::new(m.shear_modulus_pa, m.poisson_ratio, m.density_kg_m3)
                .map_err(|e| at(&path, e))?;
            materials.push(mat);
            names.push(m.name.clone());
        }
        Ok(Materials { materials, names })
    }

    /// Index of the material called `name`; `path` is the key that names it.
    pub(super) fn index(&self, path: &str, name: &str) -> Result<usize> {
        self.names.iter().position(|m| m == name).ok_or_else(|| {
            SandfishError::invalid(
                path,
                format!("\"{name}\""),
                format!("one of the material names {:?}", self.names),
            )
        })
    }

    /// Validates `[[interactions]]`: known material names, each pair at most once.
    pub(super) fn pairs(&self, entries: &[InteractionEntry]) -> Result<Vec<MaterialPair>> {
        let mut pairs: Vec<MaterialPair> = Vec::new();
        for (k, e) in entries.iter().enumerate() {
            let path = format!("interactions[{k}]");
            let a = self.index(&format!("{path}.materials[0]"), &e.materials[0])?;
            let b = self.index(&format!("{path}.materials[1]"), &e.materials[1])?;
            if find_pair(&pairs, a, b).is_some() {
                return Err(SandfishError::invalid(
                    format!("{path}.materials"),
                    format!("{:?}", e.materials),
                    "each pair of materials at most once",
                ));
            }
            pairs.push((a, b, interaction_pair(e).map_err(|err| at(&path, err))?));
        }
        Ok(pairs)
    }

    /// Refuses a pair of materials that can meet (two particle materials, or a particle
    /// material and a wall material) without an `[[interactions]]` entry.
    pub(super) fn check_pairs_cover_contacts(
        &self,
        pairs: &[MaterialPair],
        spheres: &[SphereSpec],
        walls: &[Wall],
    ) -> Result<()> {
        let mut used: Vec<usize> = spheres.iter().map(|s| s.material).collect();
        used.sort_unstable();
        used.dedup();
        let mut meet: Vec<(usize, usize)> = Vec::new();
        for (k, &a) in used.iter().enumerate() {
            meet.extend(used[k..].iter().map(|&b| (a, b)));
            meet.extend(walls.iter().map(|w| (a, w.material)));
        }
        match meet
            .into_iter()
            .find(|&(a, b)| find_pair(pairs, a, b).is_none())
        {
            None => Ok(()),
            Some((a, b)) => Err(SandfishError::invalid(
                "interactions",
                format!(
                    "no entry for materials [\"{}\", \"{}\"]",
                    self.names[a], self.names[b]
                ),
                "an [[interactions]] entry for every pair of materials that can touch",
            )),
        }
    }
}

/// The entry for materials `a` and `b` in either order.
fn find_pair(pairs: &[MaterialPair], a: usize, b: usize) -> Option<&MaterialPair> {
    pairs
        .iter()
        .find(|&&(x, y, _)| (x, y) == (a, b) || (x, y) == (b, a))
}

/// The contact law's pair properties of one `[[interactions]]` entry.
fn interaction_pair(e: &InteractionEntry) -> Result<InteractionPair> {
    let cohesion = match e.cohesion {
        CohesionName::None => CohesionModel::None,
        CohesionName::JkrEdem => CohesionModel::JkrEdem,
        CohesionName::JkrHysteretic => CohesionModel::JkrHysteretic,
    };
    InteractionPair::new(PairFields {
        restitution: e.restitution,
        static_friction: e.static_friction,
        rolling_friction: e.rolling_friction,
        surface_energy_j_m2: e.surface_energy_j_m2,
        cohesion,
        rolling_resistance: e.rolling_resistance,
        twisting_resistance: e.twisting_resistance,
        jkr_friction_load: e.jkr_friction_load,
    })
}
