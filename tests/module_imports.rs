//! No import cycle among the modules of `src/` (the library crate; the
//! binaries under `src/bin` are crates of their own).
//!
//! Reads every module file, collects the paths it names through `crate::`,
//! `super::` and `self::` (in `use` items, braces expanded, and inline in
//! code, test modules included), resolves each to the deepest module it
//! names, and fails on a cycle in the resulting graph, naming it. Declaring
//! a child (`mod cosim;`) is not an import: a child may use its parent.
//! `cargo test --test module_imports -- --nocapture` prints a dependency
//! order of `fmi2`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

type Module = Vec<String>;

/// Every module file of the library: its module path and its text.
fn modules(src: &Path) -> BTreeMap<Module, String> {
    let mut out = BTreeMap::new();
    let mut dirs = vec![src.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in fs::read_dir(&dir).expect("readable src") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                if path != src.join("bin") {
                    dirs.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = fs::read_to_string(&path).expect("utf-8 source");
                out.insert(module_of(src, &path), text);
            }
        }
    }
    out
}

fn module_of(src: &Path, file: &Path) -> Module {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Module = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// The text without comments (doc links are not imports).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `a::{b, c::{d, e}}` -> `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.split_whitespace().collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let (prefix, rest) = (&tree[..open], &tree[open + 1..tree.len() - 1]);
    let (mut items, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, ch) in rest.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&rest[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&rest[start..]);
    let items = items.into_iter().filter(|s| !s.is_empty());
    items
        .flat_map(|item| expand(item).into_iter().map(|p| format!("{prefix}{p}")))
        .collect()
}

/// Every relative or crate path named in `code`.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("use ") {
        let boundary = at == 0 || !rest.as_bytes()[at - 1].is_ascii_alphanumeric();
        let end = rest[at..].find(';').map_or(rest.len(), |e| at + e);
        if boundary {
            out.extend(expand(&rest[at + 4..end]));
        }
        rest = &rest[(at + 4).min(end)..];
    }
    let bytes = code.as_bytes();
    for root in ["crate::", "super::", "self::"] {
        for (at, _) in code.match_indices(root) {
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
                continue;
            }
            let end = code[at..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(code.len(), |e| at + e);
            out.push(code[at..end].to_string());
        }
    }
    out
}

/// The module a path names, seen from `from`; `None` for other crates.
fn target(from: &Module, path: &str, known: &BTreeSet<Module>) -> Option<Module> {
    let mut segs = path.split("::").filter(|s| !s.is_empty()).peekable();
    let first = *segs.peek()?;
    let mut child = from.clone();
    child.push(first.to_string());
    let mut abs: Module = match first {
        "crate" => Vec::new(),
        "super" | "self" => from.clone(),
        // `use child::Item` in a parent (edition 2018 paths).
        _ if known.contains(&child) => from.clone(),
        _ => return None,
    };
    for seg in segs {
        match seg {
            "crate" | "self" => {}
            "super" => {
                abs.pop();
            }
            name => abs.push(name.to_string()),
        }
    }
    while !known.contains(&abs) {
        abs.pop();
    }
    Some(abs)
}

fn graph(src: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let files = modules(src);
    let known: BTreeSet<Module> = files.keys().cloned().collect();
    let mut edges = BTreeMap::new();
    for (module, text) in &files {
        // In an inline `mod tests { .. }`, `super` is the file's module.
        let code = code(text);
        let (outer, inner) = code.split_at(code.find("mod tests {").unwrap_or(code.len()));
        let inner = inner.replace("super::", "self::");
        let deps: BTreeSet<Module> = paths(outer)
            .into_iter()
            .chain(paths(&inner))
            .filter_map(|p| target(module, &p, &known))
            .filter(|t| t != module)
            .collect();
        edges.insert(module.clone(), deps);
    }
    edges
}

/// A cycle of the graph, if there is one (depth-first search).
fn cycle(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    fn visit(
        m: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        stack: &mut Vec<Module>,
        done: &mut BTreeSet<Module>,
    ) -> Option<Vec<Module>> {
        if let Some(at) = stack.iter().position(|s| s == m) {
            let mut c = stack[at..].to_vec();
            c.push(m.clone());
            return Some(c);
        }
        if done.contains(m) {
            return None;
        }
        stack.push(m.clone());
        for d in edges.get(m).into_iter().flatten() {
            if let Some(c) = visit(d, edges, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(m.clone());
        None
    }
    let mut done = BTreeSet::new();
    edges
        .keys()
        .find_map(|m| visit(m, edges, &mut Vec::new(), &mut done))
}

fn name(m: &Module) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The graph restricted to the modules under `folder`.
fn within(
    edges: &BTreeMap<Module, BTreeSet<Module>>,
    folder: &str,
) -> BTreeMap<Module, BTreeSet<Module>> {
    let inside = |m: &Module| m.first().is_some_and(|f| f == folder);
    edges
        .iter()
        .filter(|(m, _)| inside(m))
        .map(|(m, deps)| {
            (
                m.clone(),
                deps.iter().filter(|d| inside(d)).cloned().collect(),
            )
        })
        .collect()
}

#[test]
fn no_module_of_src_imports_a_module_that_imports_it_back() {
    // Every module of src/, every folder (solver, physics, fmi2) included.
    let all = graph(&src_dir());
    check(&all);
    let edges = within(&all, "fmi2");
    print_order(&edges);
}

fn check(edges: &BTreeMap<Module, BTreeSet<Module>>) {
    if let Some(c) = cycle(edges) {
        let names: Vec<String> = c.iter().map(name).collect();
        panic!("import cycle: {}", names.join(" -> "));
    }
}

fn print_order(edges: &BTreeMap<Module, BTreeSet<Module>>) {
    // A dependency order of fmi2: each module after everything it imports.
    let mut order: Vec<Module> = Vec::new();
    let fmi2: Vec<&Module> = edges
        .keys()
        .filter(|m| m.first().is_some_and(|f| f == "fmi2"))
        .collect();
    while order.len() < fmi2.len() {
        let next = fmi2
            .iter()
            .find(|m| {
                !order.contains(m)
                    && edges[**m]
                        .iter()
                        .all(|d| order.contains(d) || d.first().is_none_or(|f| f != "fmi2"))
            })
            .expect("acyclic");
        order.push((*next).clone());
    }
    let names: Vec<String> = order.iter().map(name).collect();
    println!("fmi2 dependency order: {}", names.join(" -> "));
}

#[test]
fn the_checker_sees_imports_and_cycles() {
    assert_eq!(
        expand("super::{a, b::{c, d}}"),
        ["super::a", "super::b::c", "super::b::d"]
    );
    let known: BTreeSet<Module> = [vec![], vec!["x".into()], vec!["x".into(), "y".into()]].into();
    let y: Module = vec!["x".into(), "y".into()];
    assert_eq!(target(&y, "super::Thing", &known), Some(vec!["x".into()]));
    assert_eq!(target(&y, "crate::x::y::z", &known), Some(y.clone()));
    assert_eq!(target(&y, "std::ffi", &known), None);
    let mut edges = BTreeMap::new();
    edges.insert(vec!["a".to_string()], [vec!["b".to_string()]].into());
    edges.insert(vec!["b".to_string()], [vec!["a".to_string()]].into());
    assert!(cycle(&edges).is_some());
    edges.insert(vec!["b".to_string()], BTreeSet::new());
    assert!(cycle(&edges).is_none());
}
