//! VTK snapshots for ParaView: particles as a point cloud with per-point data (radius,
//! velocity, force, ...) and triangle meshes with per-cell data (pressure, ...).
//!
//! Format: legacy VTK, ASCII, `DATASET POLYDATA`, file version 3.0 (VTK User's Guide, "VTK File
//! Formats"; read by ParaView and VisIt). Numbers are written with Rust's shortest round-trip
//! representation, so a snapshot read back gives the same `f64` bits. For ParaView, colour the
//! particles by `radius_m` and use the "Point Gaussian" representation or a Glyph filter
//! (sphere, scale by `radius_m`, scale factor 2) to see spheres of the right size.

use crate::engine::io::write_atomically;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::fmt::Write;
use std::path::Path;

/// A named data array attached to points (particles) or cells (triangles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DataArray<'a> {
    /// One value per point or cell (`SCALARS name double 1`).
    Scalars(&'a str, &'a [f64]),
    /// One 3-vector per point or cell (`VECTORS name double`).
    Vectors(&'a str, &'a [Vector3<f64>]),
}

impl DataArray<'_> {
    fn name(&self) -> &str {
        match self {
            DataArray::Scalars(n, _) | DataArray::Vectors(n, _) => n,
        }
    }

    fn len(&self) -> usize {
        match self {
            DataArray::Scalars(_, v) => v.len(),
            DataArray::Vectors(_, v) => v.len(),
        }
    }
}

/// Legacy VTK text of a particle snapshot: `POINTS` at the centres, one `VERTICES` cell per
/// particle, and `POINT_DATA` with `radius_m` followed by `arrays` (e.g. `velocity_m_s`,
/// `force_n`). `Err` if an array's length differs from the particle count, a name is empty or
/// contains whitespace, or any value is not finite.
pub fn particles_vtk(
    title: &str,
    positions: &[Vector3<f64>],
    radii_m: &[f64],
    arrays: &[DataArray<'_>],
) -> Result<String> {
    let n = positions.len();
    let mut all = vec![DataArray::Scalars("radius_m", radii_m)];
    all.extend_from_slice(arrays);
    check_arrays("vtk.point_data", n, &all)?;
    let mut s = header(title);
    write_points(&mut s, "vtk.points", positions)?;
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    write_arrays(&mut s, &all);
    Ok(s)
}

/// Legacy VTK text of a triangle mesh: `POINTS` at the vertices, `POLYGONS` with one triangle
/// per cell, and `CELL_DATA` with `cell_arrays` (e.g. `pressure_pa`). `Err` on an out-of-range
/// vertex index, a length mismatch, a bad name or a non-finite value.
pub fn triangle_mesh_vtk(
    title: &str,
    vertices: &[Vector3<f64>],
    triangles: &[[usize; 3]],
    cell_arrays: &[DataArray<'_>],
) -> Result<String> {
    let nt = triangles.len();
    check_arrays("vtk.cell_data", nt, cell_arrays)?;
    if let Some((t, tri)) = triangles
        .iter()
        .enumerate()
        .find(|(_, tri)| tri.iter().any(|&v| v >= vertices.len()))
    {
        return Err(SandfishError::invalid(
            format!("vtk.triangles[{t}]"),
            format!("{tri:?}"),
            format!("vertex indices < {}", vertices.len()),
        ));
    }
    let mut s = header(title);
    write_points(&mut s, "vtk.vertices", vertices)?;
    let _ = writeln!(s, "POLYGONS {nt} {}", 4 * nt);
    for [a, b, c] in triangles {
        let _ = writeln!(s, "3 {a} {b} {c}");
    }
    if !cell_arrays.is_empty() {
        let _ = writeln!(s, "CELL_DATA {nt}");
        write_arrays(&mut s, cell_arrays);
    }
    Ok(s)
}

/// Write a VTK text to `path` atomically (temporary file, then rename).
pub fn write_vtk(path: &Path, contents: &str) -> Result<()> {
    write_atomically(path, contents.as_bytes())
}

fn header(title: &str) -> String {
    // The title line is free text of at most 255 characters without a newline.
    let title: String = title
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .take(255)
        .collect();
    format!("# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA\n")
}

/// Refuses a point with a non-finite coordinate, naming it as `field[i]`.
pub(super) fn check_points(field: &str, points: &[Vector3<f64>]) -> Result<()> {
    match points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        None => Ok(()),
        Some(i) => Err(SandfishError::invalid(
            format!("{field}[{i}]"),
            format!("{:?}", points[i].as_slice()),
            "finite coordinates",
        )),
    }
}

fn write_points(s: &mut String, field: &str, points: &[Vector3<f64>]) -> Result<()> {
    check_points(field, points)?;
    let _ = writeln!(s, "POINTS {} double", points.len());
    for p in points {
        let _ = writeln!(s, "{} {} {}", num(p.x), num(p.y), num(p.z));
    }
    Ok(())
}

/// Shortest round-trip text of `v`: plain decimals for 1e-4 ≤ |v| < 1e15 (and 0), otherwise
/// scientific notation (Rust's plain `{}` would spell 1e-300 with 300 zeros).
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Refuses arrays with a bad name, a length other than `expected` or a non-finite value.
pub(super) fn check_arrays(field: &str, expected: usize, arrays: &[DataArray<'_>]) -> Result<()> {
    for a in arrays {
        let name = a.name();
        if name.is_empty() || name.chars().any(char::is_whitespace) {
            return Err(SandfishError::invalid(
                format!("{field}.name"),
                format!("`{name}`"),
                "a non-empty name without whitespace",
            ));
        }
        if a.len() != expected {
            return Err(SandfishError::invalid(
                format!("{field}.{name}.len"),
                a.len(),
                format!("{expected} (one per point or cell)"),
            ));
        }
        let finite = match a {
            DataArray::Scalars(_, v) => v.iter().all(|x| x.is_finite()),
            DataArray::Vectors(_, v) => v.iter().all(|x| x.iter().all(|c| c.is_finite())),
        };
        if !finite {
            return Err(SandfishError::invalid(
                format!("{field}.{name}"),
                "a non-finite value",
                "finite values",
            ));
        }
    }
    Ok(())
}

fn write_arrays(s: &mut String, arrays: &[DataArray<'_>]) {
    for a in arrays {
        match a {
            DataArray::Scalars(name, values) => {
                let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
                for v in *values {
                    let _ = writeln!(s, "{}", num(*v));
                }
            }
            DataArray::Vectors(name, values) => {
                let _ = writeln!(s, "VECTORS {name} double");
                for v in *values {
                    let _ = writeln!(s, "{} {} {}", num(v.x), num(v.y), num(v.z));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minimal reader of the subset written above: returns (section keyword line, data lines).
    fn sections(text: &str) -> Vec<(String, Vec<String>)> {
        let mut out: Vec<(String, Vec<String>)> = Vec::new();
        for line in text.lines().skip(4) {
            let keyword = line.split_whitespace().next().unwrap_or("");
            if [
                "POINTS",
                "VERTICES",
                "POLYGONS",
                "POINT_DATA",
                "CELL_DATA",
                "SCALARS",
                "VECTORS",
            ]
            .contains(&keyword)
            {
                out.push((line.to_string(), Vec::new()));
            } else if keyword != "LOOKUP_TABLE" {
                out.last_mut()
                    .expect("data before a section")
                    .1
                    .push(line.to_string());
            }
        }
        out
    }

    fn numbers(lines: &[String]) -> Vec<f64> {
        lines
            .iter()
            .flat_map(|l| l.split_whitespace().map(|v| v.parse::<f64>().unwrap()))
            .collect()
    }

    #[test]
    fn particle_snapshot_is_well_formed_and_round_trips() {
        let pos = vec![
            Vector3::new(0.1, -2.5e-7, 3.0),
            Vector3::new(1.0 / 3.0, 0.0, -0.0015),
            Vector3::new(1e-300, 7.0, 8.0),
        ];
        let radii = [0.0005, 0.001, 0.0015];
        let vel = vec![Vector3::new(1.0, 2.0, 3.0); 3];
        let force = vec![Vector3::new(-0.1, 0.2, 9.81e-6); 3];
        let text = particles_vtk(
            "pile\nseed 1",
            &pos,
            &radii,
            &[
                DataArray::Vectors("velocity_m_s", &vel),
                DataArray::Vectors("force_n", &force),
            ],
        )
        .unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "# vtk DataFile Version 3.0");
        assert_eq!(lines[1], "pile seed 1", "newline in the title removed");
        assert_eq!(&lines[2..4], &["ASCII", "DATASET POLYDATA"]);
        let secs = sections(&text);
        let kw: Vec<&str> = secs.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(
            kw,
            [
                "POINTS 3 double",
                "VERTICES 3 6",
                "POINT_DATA 3",
                "SCALARS radius_m double 1",
                "VECTORS velocity_m_s double",
                "VECTORS force_n double"
            ]
        );
        // Exact round trip of the coordinates and radii (shortest round-trip formatting).
        let xyz = numbers(&secs[0].1);
        let expected: Vec<f64> = pos.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
        assert_eq!(xyz, expected);
        assert_eq!(numbers(&secs[3].1), radii);
        assert_eq!(secs[1].1, ["1 0", "1 1", "1 2"]);
        assert_eq!(numbers(&secs[5].1).len(), 9);
        assert!(
            text.contains("1e-300 7 8") && text.contains("-2.5e-7"),
            "{text}"
        );
    }

    #[test]
    fn triangle_mesh_is_well_formed() {
        let v = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
        ];
        let t = [[0, 1, 2], [1, 3, 2]];
        let p = [101_325.0, 2.5e3];
        let text =
            triangle_mesh_vtk("wedge", &v, &t, &[DataArray::Scalars("pressure_pa", &p)]).unwrap();
        let secs = sections(&text);
        assert_eq!(secs[0].0, "POINTS 4 double");
        assert_eq!(secs[1].0, "POLYGONS 2 8");
        assert_eq!(secs[1].1, ["3 0 1 2", "3 1 3 2"]);
        assert_eq!(secs[2].0, "CELL_DATA 2");
        assert_eq!(numbers(&secs[3].1), p);
    }

    #[test]
    fn inconsistent_input_is_an_error() {
        let pos = vec![Vector3::zeros(); 2];
        assert!(particles_vtk("t", &pos, &[1.0], &[]).is_err());
        assert!(particles_vtk("t", &pos, &[1.0, f64::NAN], &[]).is_err());
        let vel = vec![Vector3::zeros(); 2];
        assert!(
            particles_vtk(
                "t",
                &pos,
                &[1.0, 1.0],
                &[DataArray::Vectors("my vel", &vel)]
            )
            .is_err()
        );
        assert!(triangle_mesh_vtk("t", &pos, &[[0, 1, 2]], &[]).is_err());
    }
}
