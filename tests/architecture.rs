//! Layering of the crate: collects the `crate::<module>` references of every top-level
//! module's source (comments, strings and `#[cfg(test)]` items left out: unit tests may
//! reach up the layers) and fails on any cycle between top-level modules and on any module
//! other than `cli` referencing `cli` (the library never calls its command line).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// The source with comments, string and char literals blanked (so their text is no code).
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let rest = &src[i..];
        if rest.starts_with("//") {
            let end = rest.find('\n').map_or(b.len(), |e| i + e);
            i = end;
        } else if rest.starts_with("/*") {
            let mut depth = 0;
            while i < b.len() {
                if src[i..].starts_with("/*") {
                    depth += 1;
                    i += 2;
                } else if src[i..].starts_with("*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if let Some(hashes) = raw_string_start(rest) {
            let close = format!("\"{}", "#".repeat(hashes));
            let body = i + 2 + hashes;
            i = src[body..]
                .find(&close)
                .map_or(b.len(), |e| body + e + close.len());
            out.push_str("\"\"");
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && char_literal_len(&b[i..]).is_some() {
            i += char_literal_len(&b[i..]).unwrap();
            out.push_str("' '");
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

/// `r"`, `r#"`, ... (also after `b`): the number of hashes.
fn raw_string_start(s: &str) -> Option<usize> {
    let s = s.strip_prefix('b').unwrap_or(s);
    let s = s.strip_prefix('r')?;
    let hashes = s.bytes().take_while(|&c| c == b'#').count();
    (s.as_bytes().get(hashes) == Some(&b'"')).then_some(hashes)
}

/// The length of a char literal starting at `b[0] == '\''` (None: a lifetime).
fn char_literal_len(b: &[u8]) -> Option<usize> {
    if b.get(1) == Some(&b'\\') {
        return b[2..].iter().position(|&c| c == b'\'').map(|p| p + 3);
    }
    let s = std::str::from_utf8(b).ok()?;
    let c = s[1..].chars().next()?;
    let after = 1 + c.len_utf8();
    (b.get(after) == Some(&b'\'')).then_some(after + 1)
}

/// `code` without its `#[cfg(test)]` items; also the names of `#[cfg(test)] mod NAME;` files.
fn without_test_items(code: &str) -> (String, Vec<String>) {
    const ATTR: &str = "#[cfg(test)]";
    let mut out = String::new();
    let mut test_mods = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(ATTR) {
        out.push_str(&rest[..at]);
        let item = &rest[at + ATTR.len()..];
        let semi = item.find(';').unwrap_or(item.len());
        let brace = item.find('{').unwrap_or(item.len());
        let end = if semi < brace {
            let head: Vec<&str> = item[..semi].split_whitespace().collect();
            if let Some(p) = head.iter().position(|w| *w == "mod") {
                test_mods.push(head[p + 1].to_string());
            }
            semi + 1
        } else {
            let mut depth = 0;
            let mut end = item.len();
            for (k, c) in item[brace..].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = brace + k + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            end
        };
        rest = &item[end..];
    }
    out.push_str(rest);
    (out, test_mods)
}

/// The first path segment after every `crate::` (each member of a `crate::{a, b::c}` group).
fn crate_refs(code: &str) -> BTreeSet<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut refs = BTreeSet::new();
    for (at, _) in code.match_indices("crate::") {
        if at > 0 {
            let prev = code[..at].chars().next_back().unwrap();
            if prev.is_alphanumeric() || prev == '_' {
                continue; // e.g. `$crate::` or `my_crate::`
            }
        }
        let after = &code[at + "crate::".len()..];
        if let Some(group) = after.strip_prefix('{') {
            let mut depth = 0;
            let mut start = 0;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        refs.insert(ident(&group[start..k]));
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        refs.insert(ident(&group[start..k]));
                        start = k + 1;
                    }
                    _ => {}
                }
            }
        } else {
            refs.insert(ident(after));
        }
    }
    refs.remove("");
    refs
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The files named by `#[path = "..."]` on `#[cfg(test)]` module declarations.
fn test_path_attrs(raw: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = raw;
    while let Some(at) = rest.find("#[cfg(test)]") {
        let after = rest[at + "#[cfg(test)]".len()..].trim_start();
        if let Some(attr) = after.strip_prefix("#[path = \"") {
            if let Some(end) = attr.find('"') {
                out.push(attr[..end].to_string());
            }
        }
        rest = &rest[at + 1..];
    }
    out
}

/// Top-level module -> the other top-level modules its non-test code references.
fn crate_graph(src: &Path) -> Graph {
    let mut files = Vec::new();
    rs_files(src, &mut files);
    files.sort();
    let top_of = |p: &Path| -> String {
        let rel = p.strip_prefix(src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        first.trim_end_matches(".rs").to_string()
    };
    let tops: BTreeSet<String> = files
        .iter()
        .map(|p| top_of(p))
        .filter(|t| t != "lib" && t != "main")
        .collect();
    let mut test_only: BTreeSet<PathBuf> = BTreeSet::new();
    let mut graph: Graph = tops.iter().map(|t| (t.clone(), BTreeSet::new())).collect();
    // parents before children (sorted paths: `x.rs`/`x/mod.rs` come before `x/y.rs`)
    for p in &files {
        let top = top_of(p);
        if !tops.contains(&top) || test_only.iter().any(|t| p.starts_with(t) || p == t) {
            continue;
        }
        let raw = std::fs::read_to_string(p).unwrap();
        // `#[cfg(test)] #[path = "x_tests.rs"] mod tests;`: the file named by the path is
        // test-only too (code_only drops the string, so read it from the raw text)
        for path in test_path_attrs(&raw) {
            test_only.insert(p.parent().unwrap().join(path));
        }
        let (code, test_mods) = without_test_items(&code_only(&raw));
        let dir = if p.file_name().is_some_and(|n| n == "mod.rs") {
            p.parent().unwrap().to_path_buf()
        } else {
            p.with_extension("")
        };
        for m in test_mods {
            test_only.insert(dir.join(format!("{m}.rs")));
            test_only.insert(dir.join(&m));
        }
        for r in crate_refs(&code) {
            if r != top && tops.contains(&r) {
                graph.get_mut(&top).unwrap().insert(r);
            }
        }
    }
    graph
}

/// A cycle of `graph` as a path `a -> b -> ... -> a`, if there is one.
fn find_cycle(graph: &Graph) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &Graph,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        path.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let from = path.iter().position(|x| x == m).unwrap();
                    let mut cycle = path[from..].to_vec();
                    cycle.push(m.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(m, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn only_the_cli_references_the_cli() {
    let g = crate_graph(&src());
    let users: Vec<&String> = g
        .iter()
        .filter(|(m, deps)| *m != "cli" && deps.contains("cli"))
        .map(|(m, _)| m)
        .collect();
    assert!(users.is_empty(), "modules importing cli: {users:?}");
}

#[test]
fn top_level_modules_form_no_cycle() {
    let g = crate_graph(&src());
    for (m, deps) in &g {
        println!("{m}: {deps:?}");
    }
    assert_eq!(
        find_cycle(&g),
        None,
        "an import cycle between top-level modules"
    );
}

#[test]
fn a_deliberate_cycle_and_a_cli_import_are_caught() {
    let dir = tempfile::tempdir().unwrap();
    let s = dir.path();
    std::fs::create_dir_all(s.join("a")).unwrap();
    std::fs::write(
        s.join("a/mod.rs"),
        "//! crate::c in a comment is no import\npub mod x;\n#[cfg(test)]\nmod t;\n",
    )
    .unwrap();
    std::fs::write(s.join("a/x.rs"), "use crate::{b::Thing, error};\n").unwrap();
    // a test-only file may reach anywhere
    std::fs::write(s.join("a/t.rs"), "use crate::cli::Run;\n").unwrap();
    std::fs::write(
        s.join("b.rs"),
        "fn f() { let s = \"crate::a\"; crate::c::g(); }\n#[cfg(test)]\nmod tests { use crate::cli; }\n",
    )
    .unwrap();
    std::fs::write(s.join("c.rs"), "use crate::a::x;\n").unwrap();
    std::fs::write(s.join("cli.rs"), "use crate::a;\n").unwrap();
    std::fs::write(s.join("error.rs"), "").unwrap();
    let g = crate_graph(s);
    let deps = |m: &str| g[m].iter().cloned().collect::<Vec<_>>();
    assert_eq!(deps("a"), ["b", "error"]);
    assert_eq!(deps("b"), ["c"]);
    assert_eq!(find_cycle(&g).unwrap(), ["a", "b", "c", "a"]);
    // break it: the graph is a chain, with cli on top
    std::fs::write(s.join("c.rs"), "use crate::error::Error;\n").unwrap();
    let g = crate_graph(s);
    assert_eq!(find_cycle(&g), None);
    assert!(g.iter().all(|(m, d)| m == "cli" || !d.contains("cli")));
    std::fs::write(s.join("error.rs"), "pub use crate::cli::Oops;\n").unwrap();
    assert!(crate_graph(s)["error"].contains("cli"));
}
