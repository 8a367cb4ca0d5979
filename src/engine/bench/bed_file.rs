//! The base-bed cache: `<stem>_jkr_<on|off>.csv`, read if present, else settled and written,
//! so repeated benchmarks time the same bed without settling it again.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::bed::{Bed, settle_base_bed};
use crate::engine::error::{Result, SandfishError};
use crate::engine::io::write_atomically;

/// The settled base bed from `<stem>_jkr_<on|off>.csv` if present, else settled and written there.
pub(super) fn cached_base_bed(stem: &Path, jkr: bool, seed: u64) -> Result<Bed> {
    let path = PathBuf::from(format!(
        "{}_jkr_{}.csv",
        stem.display(),
        if jkr { "on" } else { "off" }
    ));
    match std::fs::read_to_string(&path) {
        Ok(text) => bed_from_csv(&text, &path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let bed = settle_base_bed(jkr, seed)?;
            write_atomically(&path, bed_to_csv(&bed).as_bytes())?;
            Ok(bed)
        }
        Err(e) => Err(SandfishError::io(&path, e)),
    }
}

/// The base-bed cache format: `# width_m <w>`, a header, then `x_m,y_m,z_m,radius_m` rows.
fn bed_to_csv(bed: &Bed) -> String {
    let mut csv = format!("# width_m {}\nx_m,y_m,z_m,radius_m\n", bed.width);
    for (x, r) in &bed.spheres {
        // `{}` prints the shortest representation that reads back to the same f64.
        let _ = writeln!(csv, "{},{},{},{}", x.x, x.y, x.z, r);
    }
    csv
}

/// Parses [`bed_to_csv`]'s format; `path` names the file in errors.
fn bed_from_csv(text: &str, path: &Path) -> Result<Bed> {
    let mut lines = text.lines();
    let width: f64 = lines
        .next()
        .and_then(|l| l.strip_prefix("# width_m "))
        .and_then(|w| w.parse().ok())
        .ok_or_else(|| format_error(path, 1, "expected '# width_m <value>'"))?;
    let mut spheres = Vec::new();
    for (line_no, line) in lines.skip(1).enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(str::parse::<f64>)
            .collect::<std::result::Result<_, _>>()
            .map_err(|e: std::num::ParseFloatError| {
                format_error(path, line_no + 3, &e.to_string())
            })?;
        if v.len() != 4 {
            return Err(format_error(path, line_no + 3, "expected 4 fields"));
        }
        spheres.push((Vector3::new(v[0], v[1], v[2]), v[3]));
    }
    let height = spheres.iter().map(|(x, r)| x.z + r).fold(0.0, f64::max);
    Ok(Bed {
        width,
        spheres,
        height,
        settle_steps: 0,
    })
}

fn format_error(path: &Path, line: usize, message: &str) -> SandfishError {
    SandfishError::Format {
        path: path.display().to_string(),
        message: format!("line {line}: {message}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::bench::bed::tests::two_sphere_bed;

    #[test]
    fn base_bed_cache_round_trips_bit_exactly() {
        let bed = two_sphere_bed();
        let back = bed_from_csv(&bed_to_csv(&bed), Path::new("t.csv")).unwrap();
        assert_eq!(back.spheres, bed.spheres);
        assert_eq!(back.width.to_bits(), bed.width.to_bits());
        let bad = bed_from_csv(
            "# width_m 0.01\nx_m,y_m,z_m,radius_m\n1,2,x,4\n",
            Path::new("t.csv"),
        );
        assert!(matches!(bad, Err(SandfishError::Format { .. })));
    }
}
