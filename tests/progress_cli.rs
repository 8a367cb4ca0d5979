//! Progress on stderr when it is not a terminal (a pipe here, a log file in a batch job): plain
//! progress lines (`COMMAND: PHASE: P % [T elapsed, ETA E]` and `COMMAND: done in T`), and none
//! under `--quiet`; stdout carries the same results either way.

use std::process::Command;

fn run_hertz(quiet: bool) -> (String, String) {
    // The same folder for both runs (stdout names it), one after the other.
    let out = std::env::temp_dir().join(format!("sandfish_progress_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sandfish"));
    if quiet {
        cmd.arg("--quiet");
    }
    let output = cmd
        .args([
            "run",
            "validation/scenarios/hertz_two_spheres.toml",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    std::fs::remove_dir_all(&out).unwrap();
    (
        String::from_utf8(output.stdout).unwrap(),
        String::from_utf8(output.stderr).unwrap(),
    )
}

#[test]
fn a_piped_run_prints_plain_progress_lines_and_quiet_prints_none() {
    let (stdout, stderr) = run_hertz(false);
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("run: ") && l.contains(" % [") && l.contains("ETA"))
        .collect();
    assert!(!lines.is_empty(), "no progress line in: {stderr}");
    assert!(stderr.contains("run: done in "), "{stderr}");
    // No terminal control sequences (a bar) in a pipe.
    assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
    let (quiet_stdout, quiet_stderr) = run_hertz(true);
    assert_eq!(quiet_stderr, "", "--quiet still printed progress");
    assert_eq!(quiet_stdout, stdout);
}
