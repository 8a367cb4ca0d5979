//! The timed beds as LAMMPS data files (`atom_style sphere`), for running the same bed in
//! LAMMPS (`validation/cross-engine/lammps/`).

use std::fmt::Write as _;
use std::path::Path;

use crate::engine::error::Result;
use crate::engine::io::write_atomically;
use crate::engine::world::World;

/// Writes the world's spheres as a LAMMPS data file (atom_style sphere, units si): box
/// [−1 cm, l + 1 cm] laterally and [−1 cm, height + 1 cm] vertically, one atom type, ids 1..N in
/// sandfish id order, with velocities and angular velocities.
pub(super) fn write_lammps_data(
    path: &Path,
    world: &World,
    lx: f64,
    ly: f64,
    height: f64,
) -> Result<()> {
    let p = world.particles();
    let margin = 0.01;
    let mut s = String::new();
    let _ = writeln!(s, "sandfish bench bed ({} spheres)\n", p.len());
    let _ = writeln!(s, "{} atoms\n1 atom types\n", p.len());
    let _ = writeln!(s, "{} {} xlo xhi", -margin, lx + margin);
    let _ = writeln!(s, "{} {} ylo yhi", -margin, ly + margin);
    let _ = writeln!(s, "{} {} zlo zhi\n", -margin, height + margin);
    let _ = writeln!(s, "Atoms # sphere\n");
    let slots: Vec<usize> = (0..p.len() as u32)
        .map(|id| p.slot_of(id).expect("every id has a slot"))
        .collect();
    for (id, &k) in slots.iter().enumerate() {
        let (x, r) = (p.position[k], p.radius[k]);
        let density = p.mass[k] / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
        let _ = writeln!(
            s,
            "{} 1 {} {} {} {} {}",
            id + 1,
            2.0 * r,
            density,
            x.x,
            x.y,
            x.z
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (id, &k) in slots.iter().enumerate() {
        let (v, w) = (p.velocity[k], p.angular_velocity[k]);
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {}",
            id + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    write_atomically(path, s.as_bytes())
}
