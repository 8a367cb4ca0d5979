//! The pile file: one sphere per line, `x,y,z,radius` in metres.

use std::fmt::Write;

use super::pile::PileParticle;
use crate::{Result, SandfishError};
use nalgebra::Vector3;

/// Parse a pile file: one particle per line, `x,y,z,radius` in metres, comma-separated.
///
/// Blank lines and lines starting with `#` are skipped. One header line is allowed as the first
/// data line: it must name the columns `x,y,z,radius` (case-insensitive, each optionally with a
/// `_m` suffix), in that order. Extra columns are refused (so a file in another layout is not
/// silently misread). `source` names the file in error messages, with the line number.
pub fn parse_pile_csv(source: &str, text: &str) -> Result<Vec<PileParticle>> {
    let err = |line: usize, message: String| SandfishError::Format {
        path: source.to_string(),
        message: format!("line {line}: {message}"),
    };
    let mut particles = Vec::new();
    let mut seen_data_line = false;
    for (idx, raw) in text.lines().enumerate() {
        let line_no = idx + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let first_line = !seen_data_line;
        seen_data_line = true;
        if first_line && fields.first().is_some_and(|f| f.parse::<f64>().is_err()) {
            let names: Vec<String> = fields
                .iter()
                .map(|f| f.to_ascii_lowercase().trim_end_matches("_m").to_string())
                .collect();
            if names != ["x", "y", "z", "radius"] {
                return Err(err(
                    line_no,
                    format!("header `{line}` must be `x,y,z,radius` (optionally with _m suffixes)"),
                ));
            }
            continue;
        }
        if fields.len() != 4 {
            return Err(err(
                line_no,
                format!(
                    "expected 4 comma-separated numbers x,y,z,radius (m), found {} fields in `{line}`",
                    fields.len()
                ),
            ));
        }
        let mut v = [0.0; 4];
        for (k, f) in fields.iter().enumerate() {
            v[k] = f
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    err(
                        line_no,
                        format!("column {} `{f}` is not a finite number", k + 1),
                    )
                })?;
        }
        if v[3] <= 0.0 {
            return Err(err(line_no, format!("radius {} m must be > 0", v[3])));
        }
        particles.push(PileParticle {
            position_m: Vector3::new(v[0], v[1], v[2]),
            radius_m: v[3],
        });
    }
    if particles.is_empty() {
        return Err(SandfishError::Format {
            path: source.to_string(),
            message: "no particles: expected rows `x,y,z,radius` in metres".into(),
        });
    }
    Ok(particles)
}

/// Render particles as a pile file (`x,y,z,radius` with header), the format
/// [`parse_pile_csv`] reads; numbers in shortest round-trip form, so the file reads back to the
/// same bits.
pub fn pile_csv(particles: &[PileParticle]) -> String {
    let mut s = String::from("x,y,z,radius\n");
    for p in particles {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e}",
            p.position_m.x, p.position_m.y, p.position_m.z, p.radius_m
        );
    }
    s
}
