//! The pile file: one sphere per line, `x,y,z,radius` in metres after a header line, the format
//! `sandfish repose-angle` reads. Numbers in shortest round-trip scientific form, so the file
//! reads back to the same bits.

use nalgebra::Vector3;
use std::fmt::Write;

/// Pile-file text of the spheres at `positions` with `radii_m`, in slot order.
pub fn pile_csv(positions: &[Vector3<f64>], radii_m: &[f64]) -> String {
    let mut s = String::from("x,y,z,radius\n");
    for (p, r) in positions.iter().zip(radii_m) {
        let _ = writeln!(s, "{:e},{:e},{:e},{:e}", p.x, p.y, p.z, r);
    }
    s
}
