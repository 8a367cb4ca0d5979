//! The layering of `src/`, checked on the source text.
//!
//! - The engine (`src/engine/`) is a DEM code that knows nothing of the paper: no file under it
//!   may name the study layer.
//! - No two modules of the crate import each other, directly or around a longer circle: every
//!   module can be read after the modules it uses.
//!
//! Both rules read `use` paths and qualified paths (`crate::…`, `super::…`) with comments
//! stripped, the way a reader follows them; a module's `mod` declarations of its children are
//! not imports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file below `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("read src/") {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The text of a Rust file with `//` comments (doc comments included) and string literals
/// removed, so that prose and messages do not count as imports.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_string = false;
        let mut escaped = false;
        let mut prev = ' ';
        for c in line.chars() {
            if in_string {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == '"' {
                    in_string = false;
                }
                continue;
            }
            if c == '/' && prev == '/' {
                out.pop();
                break;
            }
            if c == '"' {
                in_string = true;
                continue;
            }
            out.push(c);
            prev = c;
        }
        out.push('\n');
    }
    out
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn no_engine_file_names_the_study_layer() {
    let engine = src().join("engine");
    let files = rust_files(&engine);
    assert!(files.len() > 20, "src/engine/ has {} files", files.len());
    let mut offenders = Vec::new();
    for file in &files {
        let code = code_only(&std::fs::read_to_string(file).expect("read engine file"));
        for (n, line) in code.lines().enumerate() {
            let named = line
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .any(|word| word == "study");
            if named {
                offenders.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "the engine must not name the study layer:\n{}",
        offenders.join("\n")
    );
}

/// The module path of a source file: `src/engine/contact/mod.rs` → `engine::contact`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src()).expect("file under src/");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("file name");
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// Every path that starts with `crate::` or `super::` in `code`, as module segments resolved
/// against `module` (the importing file's module), including the items of `{…}` groups.
fn imported_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let tokens: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let starts_word = i == 0 || !(tokens[i - 1].is_alphanumeric() || tokens[i - 1] == '_');
        let rest: String = tokens[i..tokens.len().min(i + 7)].iter().collect();
        if starts_word && (rest.starts_with("crate::") || rest.starts_with("super::")) {
            let (base, mut j) = if rest.starts_with("crate::") {
                (Vec::new(), i + 7)
            } else {
                // `super` is the parent of the file's module (for `a/mod.rs`, the parent of `a`).
                let mut base = module.to_vec();
                base.pop();
                let mut j = i + 7;
                while tokens[j..].starts_with(&['s', 'u', 'p', 'e', 'r', ':', ':']) {
                    base.pop();
                    j += 7;
                }
                (base, j)
            };
            let mut segs = base;
            loop {
                let start = j;
                while j < tokens.len() && (tokens[j].is_alphanumeric() || tokens[j] == '_') {
                    j += 1;
                }
                if j > start {
                    segs.push(tokens[start..j].iter().collect());
                }
                if tokens[j..].starts_with(&[':', ':']) {
                    j += 2;
                    if j < tokens.len() && tokens[j] == '{' {
                        // A group: each item is a path below `segs`.
                        let mut depth = 0;
                        let mut k = j;
                        let mut item = String::new();
                        while k < tokens.len() {
                            let c = tokens[k];
                            match c {
                                '{' => depth += 1,
                                '}' => depth -= 1,
                                _ => {}
                            }
                            if depth == 1 && (c == ',' || c == '}') || depth == 0 {
                                let first: String = item
                                    .trim()
                                    .trim_start_matches('{')
                                    .split("::")
                                    .next()
                                    .unwrap_or("")
                                    .trim()
                                    .to_string();
                                if !first.is_empty() && first != "self" {
                                    let mut p = segs.clone();
                                    p.push(first);
                                    out.push(p);
                                }
                                item.clear();
                                if depth == 0 {
                                    break;
                                }
                            } else if depth >= 1 && !(depth == 1 && c == '{') {
                                item.push(c);
                            }
                            k += 1;
                        }
                        break;
                    }
                    continue;
                }
                break;
            }
            out.push(segs);
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The module graph: for each module (file), the other modules its code uses.
fn module_graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let files: Vec<PathBuf> = rust_files(&src())
        .into_iter()
        .filter(|f| !f.starts_with(src().join("cli")) && !f.ends_with("main.rs"))
        .collect();
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(f)).collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let module = module_of(file);
        let code = code_only(&std::fs::read_to_string(file).expect("read source file"));
        let mut uses = BTreeSet::new();
        for mut path in imported_paths(&code, &module) {
            // The longest prefix that is a module of the crate is the file that is used.
            while !path.is_empty() && !modules.contains(&path) {
                path.pop();
            }
            // The crate root and a module's own ancestors (their re-exports of `Result`) are
            // not edges between files of one layer.
            let ancestor = module.starts_with(&path);
            if !path.is_empty() && !ancestor {
                uses.insert(path);
            }
        }
        graph.insert(module, uses);
    }
    graph
}

/// The circles of a directed graph: its strongly connected components with more than one node
/// (Tarjan's algorithm).
fn circles(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    struct State<'a> {
        graph: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on_stack: BTreeSet<&'a Vec<String>>,
        found: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a Vec<String>) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in s.graph.get(v).into_iter().flatten() {
            let Some((w, _)) = s.graph.get_key_value(w) else {
                continue;
            };
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.join("::"));
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.found
}

#[test]
fn no_two_modules_import_each_other() {
    let graph = module_graph();
    assert!(graph.len() > 60, "read {} modules", graph.len());
    // The reader must see the obvious edges, or an empty graph would pass.
    let world = graph
        .get(&vec!["engine".to_string(), "world".to_string()])
        .expect("engine::world is a module");
    assert!(
        world.contains(&vec!["engine".to_string(), "particles".to_string()]),
        "engine::world uses engine::particles: {world:?}"
    );
    let found = circles(&graph);
    assert!(
        found.is_empty(),
        "modules that import each other (directly or around a circle):\n{}",
        found
            .iter()
            .map(|c| c.join(" <-> "))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn the_circle_finder_finds_a_circle() {
    let m = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    let mut graph = BTreeMap::new();
    graph.insert(m("a"), BTreeSet::from([m("b")]));
    graph.insert(m("b"), BTreeSet::from([m("c")]));
    graph.insert(m("c"), BTreeSet::from([m("a")]));
    graph.insert(m("d"), BTreeSet::from([m("a")]));
    assert_eq!(circles(&graph), vec![vec!["a", "b", "c"]]);
}

#[test]
fn paths_are_read_from_groups_and_relative_to_the_file() {
    let here = vec!["study".to_string(), "report".to_string(), "x".to_string()];
    let code = code_only(
        "use crate::engine::{io::write_atomically, world::{World, Step}};\n\
         use super::Section; // crate::study::theory\n\
         let s = \"crate::engine::rng\";",
    );
    let paths: Vec<String> = imported_paths(&code, &here)
        .into_iter()
        .map(|p| p.join("::"))
        .collect();
    assert!(paths.contains(&"engine::io".to_string()), "{paths:?}");
    assert!(paths.contains(&"engine::world".to_string()), "{paths:?}");
    assert!(
        paths.contains(&"study::report::Section".to_string()),
        "{paths:?}"
    );
    assert!(
        !paths
            .iter()
            .any(|p| p.contains("theory") || p.contains("rng")),
        "{paths:?}"
    );
}
