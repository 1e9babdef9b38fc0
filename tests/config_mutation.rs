//! Mutated bundled configs are refused or run cleanly, never anything in between. Each case
//! takes one bundled scene (configs/led_white.toml or a validation case), mutates one thing
//! (a number to NaN, inf, -inf, its negative, zero or a huge value; a value to the wrong
//! type; a table removed; a key written twice) and loads, builds and traces it in-process at
//! 256 photons. The outcome must be either a refusal of kind input (exit code 2, before any
//! tracing, so nothing is written) or a run whose energy ledger closes to rounding and whose
//! summary holds no NaN or infinity except where the design says "no light here" (a
//! chromaticity of a figure with zero power, written as null).
//!
//! Excluded, on purpose: a huge `run.photons` or `run.max_bounces` is a valid long run, not
//! a fault; the huge values listed in `HUGE_REPORTED` are known faults of the scene build
//! (left out until it refuses them); and the photon count and batch size are the test's own knobs (256 photons in
//! blocks of 64, so every standard error has 4 blocks) unless the mutation targets them.

use fluoray::config::load_config_text;
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::error::Error;
use fluoray::scene::build_scene;
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed};
use std::path::{Path, PathBuf};
use toml::Value;

/// Fields whose huge values (1e300) the scene build accepts though the run cannot report
/// them, left out of the property test until the build refuses them. Empty: source power,
/// luminous flux and the grid's end are bounded now (`regression_huge_source_power_and_grid_end`).
const HUGE_REPORTED: [&str; 0] = [];

const PHOTONS: i64 = 256;
const BATCH: i64 = 64;

/// The bundled scenes: the LED and every validation case.
fn bundled() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut v: Vec<PathBuf> = std::fs::read_dir(root.join("validation"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v.insert(0, root.join("led_white.toml"));
    v
}

/// A step into a TOML tree.
#[derive(Clone, Debug, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

type Route = Vec<Step>;

/// Routes to every scalar leaf and every table (arrays of tables included) of `v`.
fn walk(v: &Value, at: &mut Route, leaves: &mut Vec<Route>, tables: &mut Vec<Route>) {
    match v {
        Value::Table(t) => {
            if !at.is_empty() {
                tables.push(at.clone());
            }
            for (k, x) in t {
                at.push(Step::Key(k.clone()));
                walk(x, at, leaves, tables);
                at.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(Step::Index(i));
                walk(x, at, leaves, tables);
                at.pop();
            }
        }
        _ => leaves.push(at.clone()),
    }
}

fn get_mut<'a>(v: &'a mut Value, route: &[Step]) -> &'a mut Value {
    route.iter().fold(v, |v, s| match s {
        Step::Key(k) => v.get_mut(k.as_str()).unwrap(),
        Step::Index(i) => v.get_mut(*i).unwrap(),
    })
}

fn remove(v: &mut Value, route: &[Step]) {
    let (last, parent) = route.split_last().unwrap();
    match (get_mut(v, parent), last) {
        (Value::Table(t), Step::Key(k)) => {
            t.remove(k);
        }
        (Value::Array(a), Step::Index(i)) => {
            a.remove(*i);
        }
        _ => unreachable!("routes come from walk"),
    }
}

fn dotted(route: &[Step]) -> String {
    route
        .iter()
        .map(|s| match s {
            Step::Key(k) => k.clone(),
            Step::Index(i) => format!("[{i}]"),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// What a case does to its scene.
#[derive(Clone, Copy, Debug)]
enum Mutation {
    Nan,
    Inf,
    NegInf,
    Negative,
    Zero,
    Huge,
    WrongType,
    RemoveTable,
    DuplicateKey,
}

const MUTATIONS: [Mutation; 9] = [
    Mutation::Nan,
    Mutation::Inf,
    Mutation::NegInf,
    Mutation::Negative,
    Mutation::Zero,
    Mutation::Huge,
    Mutation::WrongType,
    Mutation::RemoveTable,
    Mutation::DuplicateKey,
];

/// The new value of a leaf, or None where the mutation does not apply to it.
fn mutate_leaf(old: &Value, m: Mutation) -> Option<Value> {
    let num = match old {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    };
    let int = matches!(old, Value::Integer(_));
    Some(match (m, num) {
        (Mutation::Nan, Some(_)) => Value::Float(f64::NAN),
        (Mutation::Inf, Some(_)) => Value::Float(f64::INFINITY),
        (Mutation::NegInf, Some(_)) => Value::Float(f64::NEG_INFINITY),
        (Mutation::Negative, Some(x)) if int => Value::Integer(-(x.abs() as i64).max(1)),
        (Mutation::Negative, Some(x)) => Value::Float(-x.abs().max(1e-3)),
        (Mutation::Zero, Some(_)) if int => Value::Integer(0),
        (Mutation::Zero, Some(_)) => Value::Float(0.0),
        (Mutation::Huge, Some(_)) if int => Value::Integer(i64::MAX),
        (Mutation::Huge, Some(_)) => Value::Float(1e300),
        (Mutation::WrongType, Some(_)) => Value::String("12".into()),
        (Mutation::WrongType, None) => match old {
            Value::String(_) => Value::Integer(7),
            Value::Boolean(_) => Value::String("yes".into()),
            _ => Value::Boolean(true),
        },
        _ => return None,
    })
}

/// The mutated config text and a label, or None where the mutation does not apply.
fn mutated(text: &str, pick: usize, m: Mutation) -> Option<(String, String)> {
    let mut tree: Value = toml::from_str(text).unwrap();
    let (mut leaves, mut tables) = (Vec::new(), Vec::new());
    walk(&tree, &mut Vec::new(), &mut leaves, &mut tables);
    let is = |r: &Route, a: &str, b: &str| r == &[Step::Key(a.into()), Step::Key(b.into())];
    // a huge photon count or bounce limit is a valid long run; the huge values of
    // HUGE_REPORTED are known faults of the scene build
    let last = |r: &Route| match r.last() {
        Some(Step::Key(k)) => k.clone(),
        _ => String::new(),
    };
    leaves.retain(|r| {
        !matches!(m, Mutation::Huge)
            || !(is(r, "run", "photons")
                || is(r, "run", "max_bounces")
                || HUGE_REPORTED.contains(&last(r).as_str()))
    });
    let label;
    let touched_run;
    match m {
        Mutation::DuplicateKey => {
            // write one top-level `key = value` line twice: TOML forbids it
            let lines: Vec<&str> = text.lines().collect();
            let keyed: Vec<usize> = (0..lines.len())
                .filter(|&i| {
                    let l = lines[i].trim_start();
                    !l.starts_with('#') && !l.starts_with('[') && l.contains(" = ")
                })
                .collect();
            let i = *keyed.get(pick % keyed.len().max(1))?;
            let mut out: Vec<&str> = lines.clone();
            out.insert(i + 1, lines[i]);
            return Some((out.join("\n"), format!("line {} twice", i + 1)));
        }
        Mutation::RemoveTable => {
            let r = tables.get(pick % tables.len().max(1))?.clone();
            label = format!("remove [{}]", dotted(&r));
            // a removed [run] comes back below with the test's photon count alone
            touched_run = false;
            remove(&mut tree, &r);
        }
        _ => {
            let r = leaves.get(pick % leaves.len().max(1))?.clone();
            let leaf = get_mut(&mut tree, &r);
            let new = mutate_leaf(leaf, m)?;
            label = format!("{} = {new} (was {leaf})", dotted(&r));
            touched_run = is(&r, "run", "photons") || is(&r, "run", "batch_size");
            *leaf = new;
        }
    }
    let t = tree.as_table_mut().unwrap();
    let run = t
        .entry("run")
        .or_insert_with(|| Value::Table(Default::default()));
    if !touched_run {
        let run = run.as_table_mut()?;
        run.insert("photons".into(), Value::Integer(PHOTONS));
        run.insert("batch_size".into(), Value::Integer(BATCH));
    }
    Some((toml::to_string(&tree).ok()?, label))
}

/// Where NaN is the design, not a fault: the chromaticity of a figure with no light (zero
/// power), and the jackknife error of a figure whose light fell in fewer than two groups of
/// blocks (leaving that group out leaves no light, so the error is undefined).
struct Exempt {
    /// Figures lit in fewer than two groups.
    thin: Vec<String>,
}

impl Exempt {
    fn of(scene: &fluoray::scene::Scene, t: &fluoray::tally::RunTally) -> Self {
        let g = &t.figures;
        let lit = |f: usize| {
            (0..fluoray::tally::figures::FIGURE_GROUPS)
                .filter(|&k| g.values[(k * g.figures + f) * fluoray::tally::COMPONENTS] != 0)
                .count()
        };
        let thin = (0..g.figures)
            .filter(|&f| lit(f) < 2)
            .map(|f| scene.figures.names[f].clone())
            .collect();
        Exempt { thin }
    }
}

/// Every non-finite number of `v` that `ex` does not excuse. The summary is walked as a
/// TOML tree because TOML keeps NaN and infinity as numbers and leaves an absent optional
/// field out, where JSON would write both as null.
fn non_finite(v: &Value, at: &str, ex: &Exempt, why: Option<&str>, out: &mut Vec<String>) {
    match v {
        Value::Float(f) if !f.is_finite() => {
            let excused = match why {
                Some("dark") => true,
                Some("thin") => at.ends_with("_std_error") || at.contains("_std_error["),
                _ => false,
            };
            if !excused {
                out.push(format!("{at} = {f}"));
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                non_finite(x, &format!("{at}[{i}]"), ex, why, out);
            }
        }
        Value::Table(t) => {
            let dark = t.get("power_w").and_then(Value::as_float) == Some(0.0);
            let why = if dark { Some("dark") } else { why };
            for (k, x) in t {
                // colour.total is the colour of the figure "escaped"
                let figure = if at == "summary.colour" && k == "total" {
                    "escaped"
                } else {
                    k
                };
                let why = if why.is_none() && ex.thin.iter().any(|t| t == figure) {
                    Some("thin")
                } else {
                    why
                };
                non_finite(x, &format!("{at}.{k}"), ex, why, out);
            }
        }
        _ => {}
    }
}

/// The outcome of one mutated config: Ok(()) if refused as input or run cleanly.
fn judge(path: &Path, text: &str) -> Result<(), String> {
    let dir = path.parent().unwrap();
    let name = path.file_stem().unwrap().to_string_lossy();
    let built = load_config_text(text, path, dir, &name, &[]).and_then(|c| build_scene(&c));
    let scene = match built {
        Err(Error::Input(_)) => return Ok(()),
        Err(e) => return Err(format!("refused, but not as input: {e}")),
        Ok(s) => s,
    };
    let r = trace(&scene, TraceOptions::new(Engine::Pipeline, 1));
    let imbalance = fluoray::report::summary::relative_imbalance(&r.tally);
    if imbalance.is_nan() || imbalance.abs() >= 1e-9 {
        return Err(format!(
            "ledger does not close: relative imbalance {imbalance:e}"
        ));
    }
    let summary = fluoray::report::summarise(&scene, &r, path);
    let tree = Value::try_from(&summary).map_err(|e| format!("summary as a tree: {e}"))?;
    let mut bad = Vec::new();
    non_finite(
        &tree,
        "summary",
        &Exempt::of(&scene, &r.tally),
        None,
        &mut bad,
    );
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!("non-finite in the summary: {}", bad.join(", ")))
    }
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 512,
        rng_seed: RngSeed::Fixed(20261215),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_mutated_bundled_config_is_refused_or_runs_cleanly(
        file in any::<prop::sample::Index>(),
        pick in 0usize..10_000,
        kind in 0usize..MUTATIONS.len(),
    ) {
        let files = bundled();
        let path = file.get(&files);
        let text = std::fs::read_to_string(path).unwrap();
        let m = MUTATIONS[kind];
        if let Some((text, label)) = mutated(&text, pick, m) {
            let verdict = judge(path, &text);
            prop_assert!(verdict.is_ok(), "{}: {m:?} {label}: {}", path.display(), verdict.unwrap_err());
        }
    }
}

#[test]
fn the_unmutated_bundled_configs_run_cleanly() {
    for path in bundled() {
        let text = std::fs::read_to_string(&path).unwrap();
        let mut tree: Value = toml::from_str(&text).unwrap();
        let run = tree
            .as_table_mut()
            .unwrap()
            .entry("run")
            .or_insert_with(|| Value::Table(Default::default()));
        run.as_table_mut()
            .unwrap()
            .insert("photons".into(), Value::Integer(PHOTONS));
        run.as_table_mut()
            .unwrap()
            .insert("batch_size".into(), Value::Integer(BATCH));
        let text = toml::to_string(&tree).unwrap();
        judge(&path, &text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// Every mutation of every leaf and table, reporting each fault (slow: run by hand with
/// `--ignored --nocapture` to survey; the property test above samples the same space).
#[test]
#[ignore]
fn survey_every_mutation() {
    let mut faults = 0;
    // FLUORAY_SURVEY=stem limits the survey to one scene
    let only = std::env::var("FLUORAY_SURVEY").ok();
    for path in bundled() {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        if only.as_ref().is_some_and(|o| *o != stem) {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for m in MUTATIONS {
            let mut first = None;
            for pick in 0..1000 {
                let Some((t, label)) = mutated(&text, pick, m) else {
                    continue;
                };
                if first.as_ref() == Some(&label) {
                    break;
                }
                first.get_or_insert(label.clone());
                eprintln!("{stem}: {m:?} {label}");
                if let Err(e) = judge(&path, &t) {
                    faults += 1;
                    println!("FAULT {}: {m:?} {label}: {e}", path.display());
                }
            }
        }
    }
    println!("{faults} faults");
}

/// The inputs of `HUGE_REPORTED`, each refused or run cleanly once the scene build bounds
/// them.
#[test]
fn regression_huge_source_power_and_grid_end() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/validation");
    let cases = [
        ("beer_lambert.toml", "[source.beam]", "power_w"),
        ("critical_angle_point.toml", "[grid]", "hi_nm"),
    ];
    for (file, table, key) in cases {
        let path = root.join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut tree: Value = toml::from_str(&text).unwrap();
        let t = table.trim_matches(['[', ']']).split('.');
        let leaf = t.fold(&mut tree, |v, k| v.get_mut(k).unwrap());
        leaf.as_table_mut()
            .unwrap()
            .insert(key.into(), Value::Float(1e300));
        let run = tree.get_mut("run").unwrap().as_table_mut().unwrap();
        run.insert("photons".into(), Value::Integer(PHOTONS));
        run.insert("batch_size".into(), Value::Integer(BATCH));
        let text = toml::to_string(&tree).unwrap();
        judge(&path, &text).unwrap_or_else(|e| panic!("{file}: {table} {key} = 1e300: {e}"));
    }
}
