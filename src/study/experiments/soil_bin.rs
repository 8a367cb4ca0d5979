//! The soil bin of the tool experiments (`docs/tools-in-soil.md` §1): Table 9 soil and steel,
//! a box of analytic steel planes filled by the particle factory (RSA, φ = 0.38), settled under
//! gravity to a kinetic-energy criterion, and saved/reloaded bit-identically so that every tool
//! of a seed runs in the same bed.
//!
//! The bed file is deliberately minimal (positions, velocities, angular velocities and radii as
//! IEEE-754 bit patterns in hex, plus the bin dimensions); contact histories are not stored, so a
//! reloaded bed restarts with fresh contacts, exactly as every tool run does. Full checkpoints are
//! the scenario module's job.

use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::Path;

use crate::engine::coarse_grain::{
    CoarseGrainParams, CoarseGrainRecord, CoarseGrainRule, coarse_grain,
};
use crate::engine::contact::CohesionModel;
use crate::engine::contact::{InteractionPair, PairFields};
use crate::engine::factory::SizeDistribution;
use crate::engine::material::Material;
use crate::engine::particles::SphereSpec;
use crate::engine::timestep::rayleigh_time_step;
use crate::engine::world::World;
use crate::{Result, SandfishError};

/// Table 9 surface energy (J/m²) before coarse graining.
pub const TABLE9_SURFACE_ENERGY_J_M2: f64 = 4.0;
/// Solid fraction of the random sequential fill (the factory reaches ≤ 0.40 for the mixture).
pub const FILL_PACKING_FRACTION: f64 = 0.38;
/// Gravity (m/s²), −z.
pub const GRAVITY_M_S2: f64 = 9.81;
/// Largest relative impact speed the time step must be stable for (m/s): tool speeds are
/// ≤ 0.6 m/s and the settling drop is ≤ 5 cm (free fall 1 m/s).
pub const MAX_IMPACT_SPEED_M_S: f64 = 2.0;

/// Largest overlap (fraction of the smaller radius) allowed while the bed is poured. A 9 mm
/// grain of the soft quick-scale soil (G = 2 MPa) landing at 0.7 m/s on a 3 mm grain backed by
/// the bed compresses it by ≈ 28 % of its radius (Hertz impact, δ = (15 m* v²/(16 E* √R*))^{2/5});
/// the pour is not measured, only the settled bed (static overlaps ≈ 3 %), and every tool run
/// keeps the world's 20 % limit.
pub const POUR_MAX_OVERLAP_FRACTION: f64 = 0.35;

/// Soil bin and soil of one preset.
#[derive(Debug, Clone, PartialEq)]
pub struct SoilBinSpec {
    /// Inner length (x), width (y) of the bin (m).
    pub length_m: f64,
    pub width_m: f64,
    /// Nominal bed height (m): the fill is 1.5 × this high. The cohesive Table 9 beds settle
    /// loose and stand at 1.25–1.30 × this; tools are placed from the measured surface.
    pub bed_height_m: f64,
    /// Coarse-graining factor k (diameters × k, fixed-apparatus rule).
    pub coarse_grain_k: f64,
    /// Particle shear modulus (Pa): Table 9's 20 MPa, or softer at quick scale (documented).
    pub soil_shear_modulus_pa: f64,
    /// JKR surface energy γ of soil–soil and soil–steel contacts before coarse graining
    /// (J/m²): Table 9's 4 J/m² ([`TABLE9_SURFACE_ENERGY_J_M2`]); other values are the
    /// cohesion investigation of `docs/tools-in-soil.md` §7.4.
    pub surface_energy_j_m2: f64,
    /// Time step as a fraction of the Rayleigh time of the smallest particle.
    pub time_step_fraction: f64,
    /// Seed of the factory fill.
    pub seed: u64,
    /// Settled when the kinetic energy per unit mass of the slowest 98 % of the grains (the 2 %
    /// fastest are rattlers spinning in pores) is below this (J/kg), checked every 0.01 s.
    pub settled_ke_per_mass_j_kg: f64,
    /// Minimum and maximum settling time (s).
    pub min_settle_s: f64,
    pub max_settle_s: f64,
}

/// Soil and steel materials, their pairs and the time step of a bin spec.
#[derive(Debug, Clone)]
pub struct SoilModel {
    pub soil: Material,
    pub steel: Material,
    pub soil_soil: InteractionPair,
    pub soil_steel: InteractionPair,
    pub distribution: SizeDistribution,
    pub time_step_s: f64,
    pub record: CoarseGrainRecord,
}

impl SoilBinSpec {
    /// Table 9 materials (surface energy `surface_energy_j_m2`) with coarse graining (γ × k under the fixed-apparatus rule) and the
    /// time step `time_step_fraction` × T_R(r_min).
    pub fn soil_model(&self) -> Result<SoilModel> {
        let soil = Material::new(self.soil_shear_modulus_pa, 0.4, 2100.0)?;
        let steel = Material::new(79e9, 0.3, 7850.0)?;
        let base = crate::study::theory::soil::paper_sandy_loam()?;
        let r_min = 0.5
            * base
                .classes()
                .iter()
                .map(|c| c.diameter_m)
                .fold(f64::INFINITY, f64::min);
        let params = CoarseGrainParams {
            distribution: base,
            surface_energy_pp_j_m2: self.surface_energy_j_m2,
            surface_energy_pw_j_m2: self.surface_energy_j_m2,
            particle_shear_modulus_pa: self.soil_shear_modulus_pa,
            rolling_friction_pp: 0.462,
            rolling_friction_pw: 0.5,
            time_step_s: self.time_step_fraction * rayleigh_time_step(r_min, &soil),
        };
        let (scaled, record) = coarse_grain(
            &params,
            self.coarse_grain_k,
            CoarseGrainRule::FixedApparatus,
        )?;
        // Table 9: particle–particle e 0.187, μs 0.54, μr 0.462; particle–steel e 0.355, μs 0.7,
        // μr 0.5; EDEM's Hertz–Mindlin with JKR.
        let soil_soil = InteractionPair::new(PairFields {
            restitution: 0.187,
            static_friction: 0.54,
            rolling_friction: 0.462,
            surface_energy_j_m2: scaled.surface_energy_pp_j_m2,
            cohesion: CohesionModel::JkrEdem,
            ..PairFields::default()
        })?;
        let soil_steel = InteractionPair::new(PairFields {
            restitution: 0.355,
            static_friction: 0.7,
            rolling_friction: 0.5,
            surface_energy_j_m2: scaled.surface_energy_pw_j_m2,
            cohesion: CohesionModel::JkrEdem,
            ..PairFields::default()
        })?;
        Ok(SoilModel {
            soil,
            steel,
            soil_soil,
            soil_steel,
            distribution: scaled.distribution,
            time_step_s: scaled.time_step_s,
            record,
        })
    }
}

/// A settled bed: the particle state in stable-id order and the bin it lies in.
#[derive(Debug, Clone, PartialEq)]
pub struct SettledBed {
    pub length_m: f64,
    pub width_m: f64,
    /// Height of the bed surface (m): solid volume / (L W φ_bulk), φ_bulk measured in the
    /// middle third of the bed.
    pub surface_z_m: f64,
    /// Settling time (s) and the criterion's E_k/M at the end (J/kg, slowest 98 %).
    pub settle_time_s: f64,
    pub ke_per_mass_j_kg: f64,
    pub positions: Vec<Vector3<f64>>,
    pub velocities: Vec<Vector3<f64>>,
    pub angular_velocities: Vec<Vector3<f64>>,
    pub radii_m: Vec<f64>,
}

/// The five analytic steel planes of an open bin L × W (floor z = 0), normals into the bin.
pub fn bin_planes(length_m: f64, width_m: f64) -> [(Vector3<f64>, Vector3<f64>); 5] {
    [
        (Vector3::zeros(), Vector3::z()),
        (Vector3::zeros(), Vector3::x()),
        (Vector3::new(length_m, 0.0, 0.0), -Vector3::x()),
        (Vector3::zeros(), Vector3::y()),
        (Vector3::new(0.0, width_m, 0.0), -Vector3::y()),
    ]
}

/// The world's particles in stable-id order, with the measured bed surface.
pub fn bed_from_world(world: &World, length_m: f64, width_m: f64, ke_per_mass: f64) -> SettledBed {
    let p = world.particles();
    let n = p.len();
    let mut bed = SettledBed {
        length_m,
        width_m,
        surface_z_m: 0.0,
        settle_time_s: world.time(),
        ke_per_mass_j_kg: ke_per_mass,
        positions: Vec::with_capacity(n),
        velocities: Vec::with_capacity(n),
        angular_velocities: Vec::with_capacity(n),
        radii_m: Vec::with_capacity(n),
    };
    let mut ids: Vec<u32> = p.id.clone();
    ids.sort_unstable();
    for id in ids {
        // Every id in `p.id` has a slot: slot_of_id is the inverse permutation.
        let s = p.slot_of(id).expect("id from the particle set");
        bed.positions.push(p.position[s]);
        bed.velocities.push(p.velocity[s]);
        bed.angular_velocities.push(p.angular_velocity[s]);
        bed.radii_m.push(p.radius[s]);
    }
    bed.surface_z_m = bed_surface_z(&bed.positions, &bed.radii_m, length_m, width_m);
    bed
}

/// Bed surface height: total solid volume / (L W φ_bulk), with φ_bulk the solid fraction of the
/// centres in the middle third of the occupied height (away from floor and surface layers).
fn bed_surface_z(positions: &[Vector3<f64>], radii: &[f64], length_m: f64, width_m: f64) -> f64 {
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let total: f64 = radii.iter().map(|&r| vol(r)).sum();
    let top = positions.iter().map(|p| p.z).fold(0.0, f64::max);
    let (lo, hi) = (top / 3.0, 2.0 * top / 3.0);
    let slab: f64 = positions
        .iter()
        .zip(radii)
        .filter(|(p, _)| p.z >= lo && p.z < hi)
        .map(|(_, &r)| vol(r))
        .sum();
    let phi = slab / (length_m * width_m * (hi - lo));
    if phi > 0.0 {
        total / (length_m * width_m * phi)
    } else {
        top
    }
}

impl SettledBed {
    /// The particles as sphere specs of material `material` (state as saved).
    pub fn sphere_specs(&self, material: usize) -> Vec<SphereSpec> {
        (0..self.positions.len())
            .map(|i| {
                SphereSpec::at_rest(self.positions[i], self.radii_m[i], material)
                    .with_velocity(self.velocities[i])
                    .with_angular_velocity(self.angular_velocities[i])
            })
            .collect()
    }

    /// The bed file: a magic line, `bin` with L, W, surface, settle time, E_k/M, then one line
    /// per particle `x y z vx vy vz wx wy wz r`; every number is the 16-hex-digit IEEE-754 bit
    /// pattern (`f64::to_bits`), so reloading is exact.
    pub fn to_text(&self) -> String {
        let hex = |v: f64| format!("{:016x}", v.to_bits());
        let mut s = String::from("# sandfish settled bed v1 (f64 bit patterns in hex)\n");
        let _ = writeln!(
            s,
            "bin {} {} {} {} {}",
            hex(self.length_m),
            hex(self.width_m),
            hex(self.surface_z_m),
            hex(self.settle_time_s),
            hex(self.ke_per_mass_j_kg)
        );
        for (((p, v), w), r) in self
            .positions
            .iter()
            .zip(&self.velocities)
            .zip(&self.angular_velocities)
            .zip(&self.radii_m)
        {
            let fields = [p.x, p.y, p.z, v.x, v.y, v.z, w.x, w.y, w.z, *r];
            let line: Vec<String> = fields.iter().map(|&f| hex(f)).collect();
            s.push_str(&line.join(" "));
            s.push('\n');
        }
        s
    }

    /// Parse [`SettledBed::to_text`]; errors name the line.
    pub fn from_text(source: &str, text: &str) -> Result<Self> {
        let err = |line: usize, message: String| SandfishError::Format {
            path: source.to_string(),
            message: format!("line {line}: {message}"),
        };
        let parse = |line: usize, field: &str| -> Result<f64> {
            u64::from_str_radix(field, 16)
                .map(f64::from_bits)
                .map_err(|e| err(line, format!("`{field}` is not a 16-digit hex f64 ({e})")))
        };
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, l)) if l.starts_with("# sandfish settled bed v1") => {}
            _ => return Err(err(1, "missing `# sandfish settled bed v1` header".into())),
        }
        let (n, bin_line) = lines
            .next()
            .ok_or_else(|| err(2, "missing `bin` line".into()))?;
        let bin: Vec<&str> = bin_line.split_whitespace().collect();
        if bin.len() != 6 || bin[0] != "bin" {
            return Err(err(
                n + 1,
                "expected `bin L W surface settle_time ke`".into(),
            ));
        }
        let mut bed = SettledBed {
            length_m: parse(n + 1, bin[1])?,
            width_m: parse(n + 1, bin[2])?,
            surface_z_m: parse(n + 1, bin[3])?,
            settle_time_s: parse(n + 1, bin[4])?,
            ke_per_mass_j_kg: parse(n + 1, bin[5])?,
            positions: Vec::new(),
            velocities: Vec::new(),
            angular_velocities: Vec::new(),
            radii_m: Vec::new(),
        };
        for (n, line) in lines {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() != 10 {
                return Err(err(n + 1, format!("expected 10 fields, found {}", f.len())));
            }
            let v: Vec<f64> = f.iter().map(|x| parse(n + 1, x)).collect::<Result<_>>()?;
            bed.positions.push(Vector3::new(v[0], v[1], v[2]));
            bed.velocities.push(Vector3::new(v[3], v[4], v[5]));
            bed.angular_velocities.push(Vector3::new(v[6], v[7], v[8]));
            bed.radii_m.push(v[9]);
        }
        Ok(bed)
    }

    /// Write the bed file atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        crate::engine::io::write_atomically(path, self.to_text().as_bytes())
    }

    /// Read a bed file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| SandfishError::io(path, e))?;
        Self::from_text(&path.display().to_string(), &text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bed_text_round_trip_is_bit_identical() {
        let bed = SettledBed {
            length_m: 0.1,
            width_m: 0.07,
            surface_z_m: 0.05123456789,
            settle_time_s: 0.13,
            ke_per_mass_j_kg: 1.234e-7,
            positions: vec![
                Vector3::new(0.1 / 3.0, -0.0, 1e-300),
                Vector3::new(1.0, 2.0, 3.0),
            ],
            velocities: vec![
                Vector3::new(-1e-9, 0.3, f64::MIN_POSITIVE),
                Vector3::zeros(),
            ],
            angular_velocities: vec![Vector3::new(7.0, -8.0, 9.5), Vector3::zeros()],
            radii_m: vec![0.0015, 0.0045],
        };
        let back = SettledBed::from_text("mem", &bed.to_text()).unwrap();
        assert_eq!(back, bed);
        // −0.0 keeps its sign bit.
        assert!(back.positions[0].y.is_sign_negative());
        let bad = bed.to_text().replace("bin ", "bni ");
        assert!(SettledBed::from_text("mem", &bad).is_err());
    }
}
