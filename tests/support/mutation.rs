//! Line mutations of a TOML text for the never-panic tests of `tests/scenario.rs` and
//! `tests/experiment_scenarios.rs`.

/// Mutates line `line` (mod the line count) of `text` by `op` (mod 4): delete it, overwrite its
/// value with `nasty[pick]`, add an unknown key after it, or duplicate it.
pub fn mutate_line(text: &str, nasty: &[&str], line: usize, op: usize, pick: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let k = line % lines.len();
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    match op % 4 {
        0 => {
            out.remove(k);
        }
        1 => {
            if let Some(eq) = out[k].find('=') {
                let key = out[k][..eq].to_string();
                out[k] = format!("{key}= {}", nasty[pick % nasty.len()]);
            }
        }
        2 => out.insert(k + 1, "unexpected_key = 1".to_string()),
        _ => {
            let dup = out[k].clone();
            out.insert(k + 1, dup);
        }
    }
    out.join("\n")
}
