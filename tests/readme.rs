//! The README's commands work as shown. Every `fluoray ...` or `cargo run --release -- ...`
//! command in README.md (code blocks and inline code) is extracted and
//! - parse-checked: its subcommand exists and every flag it names is in that subcommand's
//!   `--help`, synopses with placeholders (`CONFIG`, `[--out DIR]`) included;
//! - run for real where it is concrete (no placeholders), from a scratch directory that sees
//!   the repository's `configs/`, with the photon count cut to a test-sized one (replacing or
//!   appending `--photons`), and must exit 0. A code block runs as one `sh -e` script (so
//!   `for` loops and globs work as the README shows them, background `&` made sequential).
//!   Inline `--set KEY=VALUE` examples are run on the bundled LED.
//!
//! `cargo test --release`, the README's other main command, is this suite itself: not rerun.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn readme() -> String {
    std::fs::read_to_string(repo().join("README.md")).unwrap()
}

/// A command the README shows: the words after `fluoray`, where it is, and the loop
/// variables bound around it (`for k in ...`).
#[derive(Clone, Debug)]
struct Shown {
    words: Vec<String>,
    line: usize,
    bound: Vec<String>,
}

/// What a README fragment becomes.
#[derive(Debug)]
enum Piece {
    /// A code block: its command lines and shell scaffolding, in order.
    Block(Vec<Line>),
    /// Inline code in prose.
    Inline(Shown),
    /// An inline `--set KEY=VALUE` example.
    SetExample(String, usize),
}

#[derive(Debug)]
enum Line {
    Fluoray(Shown),
    /// `for k in 0 1 2 3; do`, `done; wait`.
    Shell(String),
}

/// The words after `fluoray ` or `cargo run --release -- `.
fn fluoray_words(text: &str) -> Option<Vec<String>> {
    let t = text.trim();
    let rest = t
        .strip_prefix("fluoray ")
        .or_else(|| t.strip_prefix("cargo run --release -- "))
        .or_else(|| {
            t.strip_prefix("cargo run --release --")
                .filter(|r| r.is_empty())
        })?;
    let mut words: Vec<String> = rest.split_whitespace().map(str::to_string).collect();
    if words.last().is_some_and(|w| w == "&") {
        words.pop();
    }
    Some(words)
}

/// A shell comment: `#` at a word start.
fn strip_comment(line: &str) -> &str {
    let b = line.as_bytes();
    for i in 0..b.len() {
        if b[i] == b'#' && (i == 0 || b[i - 1].is_ascii_whitespace()) {
            return &line[..i];
        }
    }
    line
}

fn block_lines(body: &[(usize, &str)]) -> Vec<Line> {
    // join backslash continuations first
    let mut joined: Vec<(usize, String)> = Vec::new();
    let mut open = false;
    for &(n, raw) in body {
        let text = strip_comment(raw).trim_end();
        let (text, more) = match text.strip_suffix('\\') {
            Some(t) => (t, true),
            None => (text, false),
        };
        match joined.last_mut() {
            Some((_, prev)) if open => {
                prev.push(' ');
                prev.push_str(text.trim());
            }
            _ => joined.push((n, text.trim().to_string())),
        }
        open = more;
    }
    let mut bound: Vec<String> = Vec::new();
    let mut out = Vec::new();
    for (n, text) in joined {
        if let Some(rest) = text.strip_prefix("for ") {
            bound.push(rest.split_whitespace().next().unwrap_or("").to_string());
            out.push(Line::Shell(text));
        } else if text.starts_with("done") {
            bound.pop();
            out.push(Line::Shell(text));
        } else if let Some(words) = fluoray_words(&text) {
            out.push(Line::Fluoray(Shown {
                words,
                line: n,
                bound: bound.clone(),
            }));
        }
    }
    out
}

/// Code blocks and inline code of the README, in order.
fn pieces(text: &str) -> Vec<Piece> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut prose: Vec<(usize, &str)> = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if let Some(lang) = lines[i].trim_start().strip_prefix("```") {
            let lang = lang.trim().to_string();
            let start = i + 1;
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                i += 1;
            }
            if lang.is_empty() || lang == "sh" || lang == "bash" {
                let body: Vec<(usize, &str)> = (start..i).map(|k| (k + 1, lines[k])).collect();
                out.push(Piece::Block(block_lines(&body)));
            }
        } else {
            prose.push((i + 1, lines[i]));
        }
        i += 1;
    }
    // inline code may wrap over a line break
    let mut span: Option<(usize, String)> = None;
    for (n, l) in prose {
        for (k, part) in l.split('`').enumerate() {
            if k > 0 {
                span = match span.take() {
                    None => Some((n, String::new())),
                    Some((at, s)) => {
                        let s = s.split_whitespace().collect::<Vec<_>>().join(" ");
                        if let Some(words) = fluoray_words(&s) {
                            out.push(Piece::Inline(Shown {
                                words,
                                line: at,
                                bound: Vec::new(),
                            }));
                        } else if let Some(set) = s.strip_prefix("--set ") {
                            out.push(Piece::SetExample(set.to_string(), at));
                        }
                        None
                    }
                };
            }
            if let Some((_, s)) = span.as_mut() {
                if k > 0 || !s.is_empty() {
                    s.push_str(part);
                }
            }
        }
        if let Some((_, s)) = span.as_mut() {
            s.push(' ');
        }
    }
    out
}

/// A placeholder word of a synopsis: `CONFIG`, `FILE.tally`, `K/N`, `[--out`, `<name>`,
/// `...`, or a shell variable no loop binds.
fn is_placeholder(word: &str, bound: &[String]) -> bool {
    if word.contains(['[', ']', '<', '>', '|']) || word.contains("...") {
        return true;
    }
    if let Some(i) = word.find('$') {
        let var: String = word[i + 1..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        return !bound.contains(&var);
    }
    let head = word.split(['.', '/', '=']).next().unwrap_or("");
    !head.is_empty()
        && head.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        && head
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

fn is_concrete(s: &Shown) -> bool {
    !s.words.is_empty() && !s.words.iter().any(|w| is_placeholder(w, &s.bound))
}

/// `fluoray SUB --help`, once per subcommand.
fn help<'a>(cache: &'a mut BTreeMap<String, String>, sub: &str, at: usize) -> &'a str {
    cache.entry(sub.to_string()).or_insert_with(|| {
        let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
            .args([sub, "--help"])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "README line {at}: `fluoray {sub}` is not a subcommand: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    })
}

/// The flags a command names (`[--out` -> `--out`, `--set-range=..` -> `--set-range`).
fn flags(words: &[String]) -> Vec<String> {
    words
        .iter()
        .map(|w| w.trim_start_matches(['[', '(']))
        .filter(|w| {
            w.starts_with('-') && w.len() > 1 && !w[1..].starts_with(|c: char| c.is_ascii_digit())
        })
        .map(|w| {
            w.split(['=', ']', ')', '|', ','])
                .next()
                .unwrap_or("")
                .to_string()
        })
        .collect()
}

fn check_flags(s: &Shown, cache: &mut BTreeMap<String, String>) {
    let Some(sub) = s.words.first() else { return };
    let text = help(cache, sub, s.line);
    let known: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || matches!(c, ',' | '[' | ']' | '=' | '<'))
        .collect();
    for f in flags(&s.words) {
        assert!(
            known.contains(&f.as_str()),
            "README line {}: `fluoray {}`: {f} is not a flag of `fluoray {sub}`:\n{text}",
            s.line,
            s.words.join(" ")
        );
    }
}

/// The photon count a test traces per run of `sub` (None: `sub` traces nothing). The
/// validation cases keep the suite's own test count (tests/validation_suite.rs), at which
/// its statistical checks are meaningful.
fn test_photons(sub: &str) -> Option<u64> {
    match sub {
        "validate" => Some(100_000),
        "run" => Some(4096),
        "sweep" | "bench" => Some(1000),
        "optimise" | "study" => Some(128),
        // photons per incident bin (64 bins)
        "characterise" => Some(100),
        _ => None,
    }
}

/// The command as the test runs it: `fluoray` words with the photon count cut.
fn test_command(s: &Shown) -> String {
    let mut words = s.words.clone();
    if let Some(n) = test_photons(&words[0]) {
        match words.iter().position(|w| w == "--photons") {
            Some(i) if i + 1 < words.len() => words[i + 1] = n.to_string(),
            _ => words.extend(["--photons".to_string(), n.to_string()]),
        }
    }
    format!("fluoray {}", words.join(" "))
}

/// Run `script` with `sh -e` in a fresh directory that has the repository's `configs/` and
/// `fluoray` on PATH; panics with its output unless it exits 0.
fn run_script(script: &str, what: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(repo().join("configs"), dir.path().join("configs")).unwrap();
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_fluoray"), bin.join("fluoray")).unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new("sh")
        .args(["-e", "-c", script])
        .current_dir(dir.path())
        .env("PATH", path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "{what} failed ({}):\n{script}\n--- stderr (tail) ---\n{}",
        o.status,
        &err[err.len().saturating_sub(4000)..]
    );
}

/// The scripts the test runs: (what, script).
fn scripts(pieces: &[Piece]) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for p in pieces {
        match p {
            Piece::Block(lines) => {
                let mut script = String::new();
                let mut first = None;
                for l in lines {
                    match l {
                        Line::Shell(t) => script.push_str(t),
                        Line::Fluoray(s) if is_concrete(s) => {
                            first.get_or_insert(s.line);
                            script.push_str(&test_command(s));
                        }
                        Line::Fluoray(_) => {}
                    }
                    script.push('\n');
                }
                if let Some(at) = first {
                    out.push((format!("README code block at line {at}"), script));
                }
            }
            Piece::Inline(s) => {
                let positional = s.words.get(1).is_some_and(|w| !w.starts_with('-'));
                if is_concrete(s) && (positional || s.words[0] == "validate") {
                    out.push((format!("README line {}", s.line), test_command(s)));
                }
            }
            Piece::SetExample(set, at) => {
                if !set.contains("...") {
                    let s = Shown {
                        words: ["run", "configs/led_white.toml", "--set", set]
                            .map(String::from)
                            .to_vec(),
                        line: *at,
                        bound: Vec::new(),
                    };
                    out.push((format!("README line {at}: --set {set}"), test_command(&s)));
                }
            }
        }
    }
    out
}

fn all_shown(pieces: &[Piece]) -> Vec<&Shown> {
    let mut out = Vec::new();
    for p in pieces {
        match p {
            Piece::Block(lines) => out.extend(lines.iter().filter_map(|l| match l {
                Line::Fluoray(s) => Some(s),
                Line::Shell(_) => None,
            })),
            Piece::Inline(s) => out.push(s),
            Piece::SetExample(..) => {}
        }
    }
    out
}

#[test]
fn extraction_finds_the_commands_the_readme_is_built_around() {
    let p = pieces(&readme());
    let s = scripts(&p);
    let has = |needle: &str| s.iter().any(|(_, script)| script.contains(needle));
    assert!(
        has("fluoray run configs/led_white.toml --photons"),
        "{s:#?}"
    );
    assert!(has("fluoray validate mcml_slab --photons"), "{s:#?}");
    assert!(has("--set die.reflectance=0.9"), "{s:#?}");
    assert!(has("fluoray merge out/led4/"), "{s:#?}");
    assert!(has("for k in 0 1 2 3; do"), "{s:#?}");
    let synopses = all_shown(&p).iter().filter(|s| !is_concrete(s)).count();
    assert!(synopses >= 8, "{synopses} synopses");
    // placeholders and loop variables are told apart
    let bound = ["k".to_string()];
    assert!(is_placeholder("$k/4", &[]) && !is_placeholder("$k/4", &bound));
    for w in [
        "CONFIG",
        "FILE.tally",
        "K/N",
        "[--out",
        "DIR/<name>.tally",
        "...",
    ] {
        assert!(is_placeholder(w, &[]), "{w}");
    }
    for w in [
        "configs/led_white.toml",
        "cct=5000",
        "--target",
        "0.3127,0.3290",
    ] {
        assert!(!is_placeholder(w, &[]), "{w}");
    }
}

#[test]
fn every_command_shown_names_real_flags() {
    let p = pieces(&readme());
    let mut cache = BTreeMap::new();
    let shown = all_shown(&p);
    assert!(shown.len() >= 20, "{} commands found", shown.len());
    for s in shown {
        check_flags(s, &mut cache);
    }
}

#[test]
fn every_concrete_command_runs() {
    let p = pieces(&readme());
    let s = scripts(&p);
    assert!(s.len() >= 6, "{s:#?}");
    for (what, script) in &s {
        eprintln!("{what}:\n{script}");
        run_script(script, what);
    }
}

#[test]
fn a_wrong_flag_in_a_readme_command_would_be_caught() {
    let mut cache = BTreeMap::new();
    let bad = Shown {
        words: ["run", "CONFIG", "[--photonz", "N]"]
            .map(String::from)
            .to_vec(),
        line: 0,
        bound: Vec::new(),
    };
    let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        check_flags(&bad, &mut cache)
    }));
    assert!(caught.is_err());
}
