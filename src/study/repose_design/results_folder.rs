//! The results folder of a calibration: one record per finished (run, seed) in `DIR/runs/`, and
//! `runs/inputs.txt`, the inputs those records were computed from, which a resumed calibration
//! must match.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use super::run_list::DesignRun;
use super::run_record::{RunRecord, read_record};
use crate::engine::io::write_atomically;
use crate::study::experiments::repose::ReposePreset;
use crate::{Result, SandfishError};

/// The inputs the records of `runs/` were computed from: the preset and every design run's
/// factors (Debug text, exact to the last bit of each f64).
fn run_inputs_text(tasks: &[(DesignRun, u64)], preset: &ReposePreset) -> String {
    let mut text = format!("{preset:#?}\n");
    let mut seen = BTreeSet::new();
    for (run, _) in tasks {
        if seen.insert(run.id.clone()) {
            text.push_str(&format!("{} {:?}\n", run.id, run.factors));
        }
    }
    text
}

/// Preset fields a folder's `inputs.txt` may lack, each at the value its records ran with: a
/// record without the line ran with that value.
const DEFAULTED_PRESET_LINES: [&str; 6] = [
    "    jkr_model: JkrEdem,",
    "    twisting_resistance: None,",
    "    rest_measure: KineticEnergy,",
    "    rest_angle_tolerance_deg: 0.1,",
    "    rest_window_s: 0.05,",
    "    jkr_friction_load: Thornton,",
];

/// Resumption guard: `runs/inputs.txt` records the inputs of the folder's runs. A folder
/// without it gets it; a folder whose runs came from other inputs (another preset file with
/// the same name, another `--surface-energy-factor`) is refused instead of mixed.
pub(super) fn check_run_inputs(
    runs: &Path,
    tasks: &[(DesignRun, u64)],
    preset: &ReposePreset,
) -> Result<()> {
    let path = runs.join("inputs.txt");
    let text = run_inputs_text(tasks, preset);
    match std::fs::read_to_string(&path) {
        Ok(existing) => {
            // Every line must be known, except the runs of ids the folder has not seen yet
            // (a later invocation with more `--runs`, a verification at a new solution: its id
            // is the hash of its factors), which are added.
            let known: BTreeSet<&str> = existing.lines().collect();
            let known_ids: BTreeSet<&str> = existing
                .lines()
                .filter_map(|l| l.split_once(" ReposeFactors").map(|(id, _)| id))
                .collect();
            // A default line is skipped only where the record has no line for its field: a
            // record that names another value for it ran with that value.
            let field = |line: &str| line.split_once(':').map(|(key, _)| key.to_owned());
            let recorded_fields: BTreeSet<String> = existing.lines().filter_map(field).collect();
            let mut added = String::new();
            for line in text.lines() {
                let added_with_default = DEFAULTED_PRESET_LINES.contains(&line)
                    && field(line).is_some_and(|key| !recorded_fields.contains(&key));
                if known.contains(line) || added_with_default {
                    continue;
                }
                match line.split_once(" ReposeFactors") {
                    Some((id, _)) if !known_ids.contains(id) => {
                        added.push_str(line);
                        added.push('\n');
                    }
                    _ => {
                        return Err(SandfishError::invalid(
                            "calibrate.out",
                            path.display(),
                            "a folder whose runs/inputs.txt matches this preset and these factors \
                             (use a new --out folder for other inputs)",
                        ));
                    }
                }
            }
            if added.is_empty() {
                Ok(())
            } else {
                write_atomically(&path, format!("{existing}{added}").as_bytes())
            }
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            write_atomically(&path, text.as_bytes())
        }
        Err(e) => Err(SandfishError::io(&path, e)),
    }
}

/// Where the record of `id` at `seed` is kept in the folder `dir`.
pub(super) fn record_path(dir: &Path, id: &str, seed: u64) -> PathBuf {
    dir.join("runs").join(format!("{id}_seed{seed}.csv"))
}

/// The record of `run` at `seed` read back from `path`: refused if it names another run or seed
/// (a file renamed by hand) or another scale.
pub(super) fn read_finished(
    path: &Path,
    run: &DesignRun,
    seed: u64,
    preset: &ReposePreset,
) -> Result<RunRecord> {
    let r = read_record(path)?;
    if r.id != run.id || r.seed != seed {
        Err(SandfishError::invalid(
            "calibrate.out",
            path.display(),
            format!(
                "the record of run {} seed {seed} (found run {} seed {})",
                run.id, r.id, r.seed
            ),
        ))
    } else if r.scale == preset.name {
        Ok(r)
    } else {
        Err(SandfishError::invalid(
            "calibrate.out",
            path.display(),
            format!("results of scale {} (found {})", preset.name, r.scale),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::experiments::repose::ReposeJkr;
    use crate::study::repose_design::run_list::{paper_design, verification_id};

    #[test]
    fn a_folder_accepts_new_runs_but_refuses_changed_ones() {
        let dir = std::env::temp_dir().join(format!("sandfish_guard_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let preset = ReposePreset::quick();
        let design = paper_design().unwrap();
        let task = |id: &str| {
            let run = design.iter().find(|r| r.id == id).unwrap().clone();
            (run, 1)
        };
        // First `--runs pb01`, then `--runs pb01,pb02`: pb02 is added to the record.
        check_run_inputs(&dir, &[task("pb01")], &preset).unwrap();
        check_run_inputs(&dir, &[task("pb01"), task("pb02")], &preset).unwrap();
        let text = std::fs::read_to_string(dir.join("inputs.txt")).unwrap();
        assert!(text.contains("\npb02 ReposeFactors"), "{text}");
        // A record without the `jkr_model` line ran EDEM's law: still accepted.
        let older = text.replace(DEFAULTED_PRESET_LINES[0], "");
        assert_ne!(older, text);
        std::fs::write(dir.join("inputs.txt"), &older).unwrap();
        check_run_inputs(&dir, &[task("pb01")], &preset).unwrap();
        let hysteretic = ReposePreset {
            jkr_model: ReposeJkr::JkrHysteretic,
            ..preset.clone()
        };
        assert!(check_run_inputs(&dir, &[task("pb01")], &hysteretic).is_err());
        // A record that ran the steady-angle criterion is not resumed under the default one,
        // although the default line alone would be accepted for a record without the field.
        let steady_record = text.replace(
            "    rest_measure: KineticEnergy,",
            "    rest_measure: SteadyAngle,",
        );
        assert_ne!(steady_record, text);
        std::fs::write(dir.join("inputs.txt"), &steady_record).unwrap();
        assert!(check_run_inputs(&dir, &[task("pb01")], &preset).is_err());
        std::fs::write(dir.join("inputs.txt"), &older).unwrap();
        // pb02 with other factors (e.g. another --surface-energy-factor) is refused.
        let (mut changed, seed) = task("pb02");
        changed.factors.surface_energy_j_m2 = 1.0;
        let err = check_run_inputs(&dir, &[(changed, seed)], &preset).unwrap_err();
        assert!(err.to_string().contains("calibrate.out"), "{err}");
        // Verifications at two solutions are two runs with two ids, both recorded.
        let verify = |e: f64| {
            let (mut run, seed) = task("bbd02");
            run.factors.static_friction_pp = e;
            run.id = verification_id(&run.factors);
            run.table = "verify".into();
            (run, seed)
        };
        let (first, second) = (verify(0.58), verify(0.59));
        assert_ne!(first.0.id, second.0.id);
        check_run_inputs(&dir, std::slice::from_ref(&first), &preset).unwrap();
        check_run_inputs(&dir, std::slice::from_ref(&second), &preset).unwrap();
        let text = std::fs::read_to_string(dir.join("inputs.txt")).unwrap();
        assert!(
            text.contains(&first.0.id) && text.contains(&second.0.id),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
