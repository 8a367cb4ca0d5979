//! Field checks shared by every section: each refusal is an `InvalidParameter` whose field is
//! the key as the user wrote it (`particles[3].radius_m`), with the value and the allowed range.

use nalgebra::Vector3;

use super::MAX_STEPS;
use super::schema::Vec3;
use crate::{Result, SandfishError};

/// `[x, y, z]` as a vector.
pub(super) fn v3(a: Vec3) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Refuses a 3-vector with a NaN or infinite component.
pub(super) fn finite3(field: &str, a: Vec3) -> Result<()> {
    if a.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(SandfishError::invalid(
            field,
            format!("{a:?}"),
            "finite components",
        ))
    }
}

/// `v` if it is finite and > 0.
pub(super) fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SandfishError::invalid(field, v, "finite and > 0"))
    }
}

/// Prefixes the field of an `InvalidParameter` error with `path.` (other errors unchanged).
pub(crate) fn at(path: &str, e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter {
            field,
            value,
            allowed,
        } => SandfishError::InvalidParameter {
            field: if field.is_empty() {
                path.to_string()
            } else {
                format!("{path}.{field}")
            },
            value,
            allowed,
        },
        other => other,
    }
}

/// Drops the field of an `InvalidParameter` so [`at`] can put the scenario path in its place.
pub(super) fn strip(e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter { value, allowed, .. } => SandfishError::InvalidParameter {
            field: String::new(),
            value,
            allowed,
        },
        other => other,
    }
}

/// Whether `x` lies in the closed box `lo..hi`.
pub(super) fn inside(x: &Vector3<f64>, (lo, hi): &(Vector3<f64>, Vector3<f64>)) -> bool {
    (0..3).all(|k| x[k] >= lo[k] && x[k] <= hi[k])
}

/// Steps in `interval_s` at step `dt`: rounded to nearest, at least 1, at most [`MAX_STEPS`].
pub(super) fn steps_for(field: &str, interval_s: f64, dt: f64) -> Result<u64> {
    let n = (interval_s / dt).round().max(1.0);
    if n > MAX_STEPS as f64 {
        return Err(SandfishError::invalid(
            field,
            interval_s,
            format!("at most {MAX_STEPS} time steps of {dt:e} s"),
        ));
    }
    Ok(n as u64)
}
