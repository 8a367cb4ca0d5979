//! The derivation notes point at real things: every relative link in README.md, docs/ and
//! validation/ resolves, and every `src/…`, `tests/…`, `docs/…` or `validation/…` path written in
//! backticks names a file or folder of the repository.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every markdown file below docs/ and validation/.
fn markdown_files() -> Vec<PathBuf> {
    let mut out = vec![root().join("README.md")];
    let mut stack = vec![root().join("docs"), root().join("validation")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("read folder") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Targets of inline markdown links `[text](target)` that are relative paths.
fn relative_links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = rest[..end].trim();
        let target = target.split('#').next().unwrap_or("");
        let external = target.contains("://") || target.starts_with("mailto:");
        if !target.is_empty() && !external && !target.contains(' ') {
            out.push(target.to_string());
        }
    }
    out
}

/// Repository paths written in backticks: `src/…`, `tests/…`, `docs/…`, `validation/…`,
/// `paper_data/…` (without globs, placeholders or `::` item paths).
fn backticked_paths(text: &str) -> Vec<String> {
    let prefixes = ["src/", "tests/", "docs/", "validation/", "paper_data/"];
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|s| prefixes.iter().any(|p| s.starts_with(p)))
        .map(|s| s.split_whitespace().next().unwrap_or("").to_string())
        .map(|s| s.split(':').next().unwrap_or("").to_string())
        .filter(|s| !s.contains(['*', '<', '{', '$', '…']) && !s.contains("..."))
        .collect()
}

fn exists_from(base: &Path, target: &str) -> bool {
    base.join(target).exists()
}

#[test]
fn every_relative_link_and_named_path_exists() {
    let mut broken = Vec::new();
    let files = markdown_files();
    assert!(files.len() > 20, "read {} markdown files", files.len());
    for file in &files {
        let text = std::fs::read_to_string(file).expect("read markdown");
        let dir = file.parent().expect("folder");
        let shown = file
            .strip_prefix(root())
            .unwrap_or(file)
            .display()
            .to_string();
        for link in relative_links(&text) {
            if !exists_from(dir, &link) {
                broken.push(format!("{shown}: link ({link})"));
            }
        }
        for path in backticked_paths(&text) {
            let path = path.trim_end_matches(['.', ',', ';', ')']);
            if !exists_from(&root(), path) {
                broken.push(format!("{shown}: `{path}`"));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "{} links or paths point at nothing:\n{}",
        broken.len(),
        broken.join("\n")
    );
}

#[test]
fn the_readers_find_links_and_paths() {
    let text = "see [jkr](docs/jkr.md#pull-off), [web](https://x.org) and `src/engine/world.rs` \
                or `tests/chung_ooi.rs:40`, not `src/**/*.rs`";
    assert_eq!(relative_links(text), vec!["docs/jkr.md"]);
    assert_eq!(
        backticked_paths(text),
        vec!["src/engine/world.rs", "tests/chung_ooi.rs"]
    );
}
