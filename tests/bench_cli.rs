//! `sandfish bench` refuses a rolling-resistance or twisting name it does not know, naming the
//! flag and the value, before it settles or times anything.

use std::process::Command;

/// `sandfish bench --particles 2000 --jkr off FLAG VALUE` must fail, naming every word of `named`,
/// without a panic.
fn refused(flag: &str, value: &str, named: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_sandfish"))
        .args(["bench", "--particles", "2000", "--jkr", "off", flag, value])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    for word in named {
        assert!(stderr.contains(word), "{word}: {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_unknown_rolling_form_is_refused_with_the_flag_named() {
    refused("--rolling", "spin", &["--rolling", "spin", "rvd-spring"]);
}

#[test]
fn an_unknown_twisting_model_is_refused_with_the_flag_named() {
    refused(
        "--twisting",
        "lubkin",
        &["--twisting", "lubkin", "marshall"],
    );
}
