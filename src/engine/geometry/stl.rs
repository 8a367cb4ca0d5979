//! STL import and export (ASCII and binary), hand-written.
//!
//! Binary STL: an 80-byte header, a little-endian u32 facet count, then 50 bytes per facet
//! (normal, three vertices as 12 little-endian f32, a u16 attribute). ASCII STL:
//! `solid … facet normal … outer loop vertex x y z ×3 endloop endfacet … endsolid`.
//! Facet normals in the file are ignored: the normal follows the vertex order (right-hand rule),
//! which is what every CAD exporter writes. Vertices are welded when their coordinates are
//! bit-identical (CAD exports repeat shared vertices exactly), which restores the edge sharing
//! the coplanar rule needs. Coordinates are multiplied by `metres_per_unit` (1e-3 for mm).

use super::mesh::TriangleMesh;
use crate::engine::io::write_atomically;
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::path::Path;

/// STL flavour to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StlFormat {
    /// Binary (compact, 50 bytes per facet, f32 coordinates).
    Binary,
    /// ASCII (readable, full f64 precision as written by `{:e}`).
    Ascii,
}

/// Length unit of an STL file: metres per file unit.
pub fn metres_per_unit(unit: &str) -> Result<f64> {
    match unit {
        "m" => Ok(1.0),
        "mm" => Ok(1e-3),
        "cm" => Ok(1e-2),
        "um" => Ok(1e-6),
        other => Err(SandfishError::invalid("stl.unit", other, "m, cm, mm or um")),
    }
}

/// Read an STL file (ASCII or binary) into a validated mesh, scaling coordinates by
/// `metres_per_unit`.
pub fn read_stl(path: &Path, metres_per_unit: f64) -> Result<TriangleMesh> {
    let bytes = std::fs::read(path).map_err(|e| SandfishError::io(path, e))?;
    parse_stl(&path.display().to_string(), &bytes, metres_per_unit)
}

/// Parse STL bytes; `name` is used in error messages (the file name).
pub fn parse_stl(name: &str, bytes: &[u8], metres_per_unit: f64) -> Result<TriangleMesh> {
    if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
        return Err(SandfishError::invalid(
            "stl.metres_per_unit",
            metres_per_unit,
            "a positive finite scale",
        ));
    }
    let err = |message: String| SandfishError::Format {
        path: name.to_string(),
        message,
    };
    let binary_len = |n: u32| 84 + 50 * n as usize;
    let looks_binary = bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        binary_len(n) == bytes.len()
    };
    let soup = if looks_binary {
        parse_binary(bytes)
    } else if bytes.trim_ascii_start().starts_with(b"solid") {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            err(format!(
                "ASCII STL is not valid UTF-8 at byte {}",
                e.valid_up_to()
            ))
        })?;
        parse_ascii(text).map_err(err)?
    } else if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        return Err(err(format!(
            "binary STL declares {n} facets ({} bytes) but the file has {} bytes (truncated or \
             not an STL file)",
            binary_len(n),
            bytes.len()
        )));
    } else {
        return Err(err(format!(
            "not an STL file: {} bytes, no `solid` keyword and shorter than a binary header",
            bytes.len()
        )));
    };
    for (f, tri) in soup.iter().enumerate() {
        if tri.iter().flatten().any(|c| !c.is_finite()) {
            return Err(err(format!("face {f} has a non-finite coordinate")));
        }
    }
    let (vertices, triangles) = weld(&soup, metres_per_unit);
    TriangleMesh::new(name, vertices, triangles)
}

fn parse_binary(bytes: &[u8]) -> Vec<[[f64; 3]; 3]> {
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let f32_at =
        |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64;
    (0..n)
        .map(|f| {
            let base = 84 + 50 * f + 12; // skip the stored normal
            let mut tri = [[0.0; 3]; 3];
            for (k, v) in tri.iter_mut().enumerate() {
                for (a, c) in v.iter_mut().enumerate() {
                    *c = f32_at(base + 12 * k + 4 * a);
                }
            }
            tri
        })
        .collect()
}

fn parse_ascii(text: &str) -> std::result::Result<Vec<[[f64; 3]; 3]>, String> {
    let mut soup = Vec::new();
    let mut current: Vec<[f64; 3]> = Vec::with_capacity(3);
    let mut in_facet = false;
    for (line_no, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let face = soup.len();
        match keyword {
            "solid" | "endsolid" | "outer" | "endloop" => {}
            "facet" => {
                if in_facet {
                    return Err(format!(
                        "line {}: face {face}: `facet` before `endfacet`",
                        line_no + 1
                    ));
                }
                in_facet = true;
                current.clear();
            }
            "vertex" => {
                if !in_facet {
                    return Err(format!("line {}: `vertex` outside a facet", line_no + 1));
                }
                let mut v = [0.0; 3];
                for c in &mut v {
                    let word = words.next().ok_or_else(|| {
                        format!(
                            "line {}: face {face}: vertex needs three coordinates",
                            line_no + 1
                        )
                    })?;
                    *c = word.parse::<f64>().map_err(|_| {
                        format!(
                            "line {}: face {face}: `{word}` is not a number",
                            line_no + 1
                        )
                    })?;
                }
                current.push(v);
            }
            "endfacet" => {
                if current.len() != 3 {
                    return Err(format!(
                        "line {}: face {face} has {} vertices, expected 3",
                        line_no + 1,
                        current.len()
                    ));
                }
                soup.push([current[0], current[1], current[2]]);
                in_facet = false;
            }
            other => {
                return Err(format!(
                    "line {}: unexpected keyword `{other}`",
                    line_no + 1
                ));
            }
        }
    }
    if in_facet {
        return Err(format!(
            "face {} is not closed (missing `endfacet`): file truncated?",
            soup.len()
        ));
    }
    if soup.is_empty() {
        return Err("no facets".into());
    }
    Ok(soup)
}

/// Merge bit-identical vertices (after scaling), keeping face order, in first-seen order.
fn weld(soup: &[[[f64; 3]; 3]], scale: f64) -> (Vec<Vector3<f64>>, Vec<[u32; 3]>) {
    // Adding 0.0 turns −0.0 into +0.0 so both weld.
    let key = |c: &[f64; 3]| c.map(|x| (x * scale + 0.0).to_bits());
    let mut corners: Vec<([u64; 3], u32)> = soup
        .iter()
        .flatten()
        .enumerate()
        .map(|(i, c)| (key(c), i as u32))
        .collect();
    corners.sort_unstable();
    let mut id_of_corner = vec![0u32; corners.len()];
    let mut first_corner = vec![0u32; corners.len()];
    let mut i = 0;
    while i < corners.len() {
        let mut j = i;
        while j < corners.len() && corners[j].0 == corners[i].0 {
            j += 1;
        }
        // corners[i] is the first occurrence (ties sorted by corner index).
        for c in &corners[i..j] {
            first_corner[c.1 as usize] = corners[i].1;
        }
        i = j;
    }
    let mut vertices = Vec::new();
    for c in 0..corners.len() {
        let first = first_corner[c] as usize;
        if first == c {
            id_of_corner[c] = vertices.len() as u32;
            let p = soup[c / 3][c % 3];
            vertices.push(Vector3::new(p[0], p[1], p[2]) * scale);
        } else {
            id_of_corner[c] = id_of_corner[first];
        }
    }
    let triangles = (0..soup.len())
        .map(|f| {
            [
                id_of_corner[3 * f],
                id_of_corner[3 * f + 1],
                id_of_corner[3 * f + 2],
            ]
        })
        .collect();
    (vertices, triangles)
}

/// Binary STL bytes of `mesh`, coordinates divided by `metres_per_unit`.
pub fn stl_binary_bytes(mesh: &TriangleMesh, metres_per_unit: f64) -> Vec<u8> {
    let mut out = Vec::with_capacity(84 + 50 * mesh.triangles().len());
    let mut header = [b' '; 80];
    let title = format!("sandfish {} (units: {} m)", mesh.name(), metres_per_unit);
    for (h, b) in header.iter_mut().zip(title.bytes()) {
        *h = b;
    }
    out.extend_from_slice(&header);
    out.extend_from_slice(&(mesh.triangles().len() as u32).to_le_bytes());
    for t in 0..mesh.triangles().len() {
        let n = mesh.normal(t);
        for c in n.iter() {
            out.extend_from_slice(&(*c as f32).to_le_bytes());
        }
        for v in mesh.triangle_vertices(t) {
            for c in v.iter() {
                out.extend_from_slice(&((c / metres_per_unit) as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

/// ASCII STL text of `mesh`, coordinates divided by `metres_per_unit`, written with Rust's
/// shortest round-trip formatting (an f64 read back is bit-identical).
pub fn stl_ascii_string(mesh: &TriangleMesh, metres_per_unit: f64) -> String {
    let mut s = format!("solid {}\n", mesh.name());
    for t in 0..mesh.triangles().len() {
        let n = mesh.normal(t);
        s.push_str(&format!(
            "  facet normal {:e} {:e} {:e}\n    outer loop\n",
            n.x, n.y, n.z
        ));
        for v in mesh.triangle_vertices(t) {
            let v = v / metres_per_unit;
            s.push_str(&format!("      vertex {:e} {:e} {:e}\n", v.x, v.y, v.z));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str(&format!("endsolid {}\n", mesh.name()));
    s
}

/// Write `mesh` to `path` as STL (atomically: temp file, then rename).
pub fn write_stl(
    path: &Path,
    mesh: &TriangleMesh,
    format: StlFormat,
    metres_per_unit: f64,
) -> Result<()> {
    let bytes = match format {
        StlFormat::Binary => stl_binary_bytes(mesh, metres_per_unit),
        StlFormat::Ascii => stl_ascii_string(mesh, metres_per_unit).into_bytes(),
    };
    write_atomically(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> TriangleMesh {
        let v = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(0.01, 0.0, 0.0),
            Vector3::new(0.01, 0.02, 0.0),
            Vector3::new(0.0, 0.02, 0.0),
        ];
        TriangleMesh::new("square", v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn ascii_round_trip_is_exact_and_welds() {
        let m = square();
        let text = stl_ascii_string(&m, 1e-3);
        let back = parse_stl("square.stl", text.as_bytes(), 1e-3).unwrap();
        assert_eq!(back.vertices().len(), 4, "shared corners welded");
        assert_eq!(back.triangles(), m.triangles());
        for (a, b) in back.vertices().iter().zip(m.vertices()) {
            // mm → m → mm: one division and one multiplication by 1e-3, ≤ 2 ulp.
            assert!((a - b).norm() < 1e-17, "{a:?} {b:?}");
        }
    }

    #[test]
    fn binary_round_trip_within_f32() {
        let m = square();
        let bytes = stl_binary_bytes(&m, 1e-3);
        assert_eq!(bytes.len(), 84 + 100);
        let back = parse_stl("square.stl", &bytes, 1e-3).unwrap();
        assert_eq!(back.vertices().len(), 4);
        for (a, b) in back.vertices().iter().zip(m.vertices()) {
            // f32 keeps 24 bits: relative 6e-8 of 20 mm is ~1.2e-9 m.
            assert!((a - b).norm() < 2e-9);
        }
    }

    #[test]
    fn corrupt_inputs_name_file_and_face() {
        let truncated = "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n";
        let e = parse_stl("bad.stl", truncated.as_bytes(), 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.stl") && e.contains("face 0"), "{e}");
        let nan = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zz\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
        let e = parse_stl("nan.stl", nan.as_bytes(), 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("nan.stl") && e.contains("`zz`"), "{e}");
        let degenerate = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\nendsolid\n";
        let e = parse_stl("flat.stl", degenerate.as_bytes(), 1.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("flat.stl") && e.contains("face 1") && e.contains("degenerate"),
            "{e}"
        );
        let mut bytes = stl_binary_bytes(&square(), 1.0);
        bytes.truncate(120);
        let e = parse_stl("cut.stl", &bytes, 1.0).unwrap_err().to_string();
        assert!(e.contains("cut.stl") && e.contains("truncated"), "{e}");
        let e = parse_stl("tiny.stl", b"hello", 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("tiny.stl") && e.contains("not an STL"), "{e}");
    }
}
