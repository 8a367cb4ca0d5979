//! Reads the particle centres and radii back from sandfish's own snapshots: legacy ASCII `.vtk`
//! ([`super::vtk::particles_vtk`]) and binary XML `.vtu` ([`super::vtu::particles_vtu`]), so a
//! snapshot of a run can be measured (`sandfish repose-angle particles_000004.vtk`).
//!
//! The readers accept what sandfish writes (and the same layout from other writers): points as
//! `POINTS n double|float` / a `Points` array, and a point-data scalar named `radius_m`. Anything
//! else is an error naming the file and what was missing.

use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::path::Path;

/// Centres (m) and radii (m) of the particles of a snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticlePoints {
    /// Particle centres (m).
    pub positions: Vec<Vector3<f64>>,
    /// Radii (m), point data `radius_m`.
    pub radii_m: Vec<f64>,
}

/// Reads `path` as legacy `.vtk` or XML `.vtu`, chosen by its extension.
pub fn read_particle_points(path: &Path) -> Result<ParticlePoints> {
    let bytes = std::fs::read(path).map_err(|e| SandfishError::io(path, e))?;
    let source = path.display().to_string();
    match path.extension().and_then(|e| e.to_str()) {
        Some("vtk") => parse_legacy(&source, &String::from_utf8_lossy(&bytes)),
        Some("vtu") => parse_vtu(&source, &bytes),
        _ => Err(format_error(&source, "expected a `.vtk` or `.vtu` file")),
    }
}

fn format_error(source: &str, message: impl Into<String>) -> SandfishError {
    SandfishError::Format {
        path: source.to_string(),
        message: message.into(),
    }
}

/// Legacy ASCII POLYDATA: `POINTS`, cell sections (skipped), `POINT_DATA`/`CELL_DATA` with
/// `SCALARS` and `VECTORS` arrays; keeps `POINTS` and point scalar `radius_m`.
pub fn parse_legacy(source: &str, text: &str) -> Result<ParticlePoints> {
    let err = |m: String| format_error(source, m);
    let mut lines = text.lines();
    if !lines
        .next()
        .is_some_and(|l| l.starts_with("# vtk DataFile"))
    {
        return Err(err(
            "not a legacy VTK file (no `# vtk DataFile` line)".into()
        ));
    }
    let _title = lines.next();
    if lines.next().map(str::trim) != Some("ASCII") {
        return Err(err("only ASCII legacy VTK is read".into()));
    }
    let mut tokens = lines.flat_map(str::split_whitespace);
    let mut next = |what: &str| {
        tokens
            .next()
            .ok_or_else(|| err(format!("file ends inside {what}")))
    };
    let mut positions: Option<Vec<Vector3<f64>>> = None;
    let mut radii = None;
    let mut on_points = false;
    let mut count = 0usize;
    while let Ok(keyword) = next("the data") {
        match keyword {
            "DATASET" => {
                let kind = next("DATASET")?;
                if kind != "POLYDATA" {
                    return Err(err(format!("DATASET {kind}: only POLYDATA is read")));
                }
            }
            "POINTS" => {
                let n = parse_count(&err, next("POINTS")?)?;
                let _type = next("POINTS")?;
                let xyz = numbers(&err, &mut next, 3 * n, "POINTS")?;
                positions = Some(
                    xyz.chunks(3)
                        .map(|c| Vector3::new(c[0], c[1], c[2]))
                        .collect(),
                );
            }
            "VERTICES" | "LINES" | "POLYGONS" | "TRIANGLE_STRIPS" => {
                let _cells = next(keyword)?;
                let size = parse_count(&err, next(keyword)?)?;
                numbers(&err, &mut next, size, keyword)?;
            }
            "POINT_DATA" | "CELL_DATA" => {
                on_points = keyword == "POINT_DATA";
                count = parse_count(&err, next(keyword)?)?;
            }
            "SCALARS" => {
                let name = next("SCALARS")?.to_string();
                let _type = next("SCALARS")?;
                let mut t = next("SCALARS")?;
                let mut components = 1;
                if t != "LOOKUP_TABLE" {
                    components = parse_count(&err, t)?;
                    t = next("SCALARS")?;
                }
                if t != "LOOKUP_TABLE" {
                    return Err(err(format!("SCALARS {name}: expected LOOKUP_TABLE")));
                }
                let _table = next("SCALARS")?;
                let v = numbers(&err, &mut next, components * count, &name)?;
                if on_points && name == "radius_m" && components == 1 {
                    radii = Some(v);
                }
            }
            "VECTORS" | "NORMALS" => {
                let name = next(keyword)?.to_string();
                let _type = next(keyword)?;
                numbers(&err, &mut next, 3 * count, &name)?;
            }
            other => return Err(err(format!("unexpected section `{other}`"))),
        }
    }
    finish(source, positions, radii)
}

fn parse_count(err: &impl Fn(String) -> SandfishError, t: &str) -> Result<usize> {
    t.parse::<usize>()
        .map_err(|_| err(format!("`{t}` is not a count")))
}

fn numbers<'a>(
    err: &impl Fn(String) -> SandfishError,
    next: &mut impl FnMut(&str) -> Result<&'a str>,
    n: usize,
    what: &str,
) -> Result<Vec<f64>> {
    (0..n)
        .map(|_| {
            let t = next(what)?;
            t.parse::<f64>()
                .map_err(|_| err(format!("{what}: `{t}` is not a number")))
        })
        .collect()
}

/// Checks that the points and radii were found and agree.
fn finish(
    source: &str,
    positions: Option<Vec<Vector3<f64>>>,
    radii: Option<Vec<f64>>,
) -> Result<ParticlePoints> {
    let positions = positions.ok_or_else(|| format_error(source, "no points"))?;
    let radii_m = radii.ok_or_else(|| {
        format_error(
            source,
            "no point data `radius_m` (the particle radii in metres)",
        )
    })?;
    if radii_m.len() != positions.len() {
        return Err(format_error(
            source,
            format!("{} radii for {} points", radii_m.len(), positions.len()),
        ));
    }
    if let Some(i) = radii_m.iter().position(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(format_error(
            source,
            format!(
                "radius_m of point {i} is {} m; radii must be finite and > 0",
                radii_m[i]
            ),
        ));
    }
    if let Some(i) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err(format_error(
            source,
            format!("point {i} has a non-finite coordinate"),
        ));
    }
    Ok(ParticlePoints { positions, radii_m })
}

/// XML UnstructuredGrid or PolyData with `format="appended"` arrays in a raw `AppendedData`
/// block, little-endian, `header_type="UInt64"` (what [`super::vtu`] writes).
pub fn parse_vtu(source: &str, bytes: &[u8]) -> Result<ParticlePoints> {
    let err = |m: &str| format_error(source, m);
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = find(bytes, marker)
        .ok_or_else(|| err("no raw `AppendedData` block (only appended raw binary is read)"))?;
    let head = std::str::from_utf8(&bytes[..at]).map_err(|_| err("XML head is not UTF-8"))?;
    if !head.contains("type=\"UnstructuredGrid\"") && !head.contains("type=\"PolyData\"") {
        return Err(err("expected an UnstructuredGrid or PolyData file"));
    }
    for (attr, want) in [
        ("byte_order=\"LittleEndian\"", "byte_order LittleEndian"),
        ("header_type=\"UInt64\"", "header_type UInt64"),
    ] {
        if !head.contains(attr) {
            return Err(format_error(source, format!("expected {want}")));
        }
    }
    let underscore = find(&bytes[at..], b"_").ok_or_else(|| err("no `_` in AppendedData"))?;
    let data = &bytes[at + underscore + 1..];
    let array = |name: &str| -> Result<Option<Vec<f64>>> {
        let Some(tag) = head
            .split("<DataArray ")
            .skip(1)
            .find(|t| t.contains(&format!("Name=\"{name}\"")))
        else {
            return Ok(None);
        };
        if !tag.contains("type=\"Float64\"") || !tag.contains("format=\"appended\"") {
            return Err(format_error(
                source,
                format!("array {name}: only appended Float64 is read"),
            ));
        }
        let offset = attribute(tag, "offset")
            .and_then(|o| o.parse::<usize>().ok())
            .ok_or_else(|| format_error(source, format!("array {name}: no offset")))?;
        read_block(data, offset)
            .map(Some)
            .ok_or_else(|| format_error(source, format!("array {name}: block past the end")))
    };
    let positions = array("Points")?.map(|xyz| {
        xyz.chunks_exact(3)
            .map(|c| Vector3::new(c[0], c[1], c[2]))
            .collect()
    });
    finish(source, positions, array("radius_m")?)
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// The Float64 values of the block at `offset`: a UInt64 byte count, then the bytes.
fn read_block(data: &[u8], offset: usize) -> Option<Vec<f64>> {
    let len = u64::from_le_bytes(data.get(offset..offset + 8)?.try_into().ok()?) as usize;
    let body = data.get(offset + 8..offset + 8 + len)?;
    Some(
        body.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8 bytes")))
            .collect(),
    )
}
