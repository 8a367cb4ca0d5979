//! Checks of command-line values before any work, each refusal naming the flag and the unit
//! the user typed (`--lift-speed`, m/s), not the library's internal field.

use sandfish::{Result, SandfishError};

/// `value` if it is finite and > 0; `unit` is the unit the flag is given in.
pub fn positive(flag: &str, value: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SandfishError::invalid(
            flag,
            format!("{value} {unit}"),
            format!("a finite value > 0 {unit}"),
        ))
    }
}

/// `value` if it is finite and in `lo..=hi` (or `lo < value` when `open_low`).
pub fn in_range(
    flag: &str,
    value: f64,
    unit: &str,
    lo: f64,
    hi: f64,
    open_low: bool,
) -> Result<f64> {
    let above_low = if open_low { value > lo } else { value >= lo };
    if value.is_finite() && above_low && value <= hi {
        Ok(value)
    } else {
        let open = if open_low { "(" } else { "[" };
        Err(SandfishError::invalid(
            flag,
            format!("{value} {unit}"),
            format!("in {open}{lo}, {hi}] {unit}"),
        ))
    }
}

/// The letters of `--serrated` (a–h, each at most once, in the order given); any other
/// character is refused by name.
pub fn serrated_letters(flag: &str, text: &str) -> Result<Vec<char>> {
    let mut letters = Vec::new();
    for c in text.chars().filter(|c| !matches!(c, ',' | ' ')) {
        if !('a'..='h').contains(&c) {
            return Err(SandfishError::invalid(
                flag,
                format!("\"{text}\" (letter '{c}')"),
                "letters a–h, the serrated wedges of Figure 11 (e.g. `be`; empty: none)",
            ));
        }
        if !letters.contains(&c) {
            letters.push(c);
        }
    }
    Ok(letters)
}

/// The error of a library call with its field replaced by `flag` (the range and value kept).
pub fn as_flag(flag: &str, e: SandfishError) -> SandfishError {
    match e {
        SandfishError::InvalidParameter { value, allowed, .. } => SandfishError::InvalidParameter {
            field: flag.to_string(),
            value,
            allowed,
        },
        other => other,
    }
}
