//! Validation: canonical scenes with known answers, and the two estimators that
//! must agree. A case is a normal scene file under `configs/validation/` that also states,
//! in `[expect.NAME]` tables, what its run must measure: the quantity, the reference value
//! and its source, and the tolerance rule (`|z| <= 4` from the estimator's own standard
//! error, or exact to rounding where the estimator has no variance). `[validation]` says
//! which estimators run it and whether they are compared with each other.
//!
//! Cases run in-process through the library: load and build the scene (with the photon
//! count and estimator as overrides), resolve every expectation against it before tracing,
//! trace, then judge (`check`, `measure`, `compare`; `table` prints the result).

pub mod blocks;
pub mod check;
pub mod compare;
pub mod measure;
pub mod table;

pub use check::Check;

use crate::config::{load_config, Estimator, LoadedConfig};
use crate::engine::{self, Engine, TraceOptions};
use crate::error::Error;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One case's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    pub case: String,
    pub config: String,
    pub photons: u64,
    pub wall_s: f64,
    pub checks: Vec<Check>,
}

/// The suite's outcome.
#[derive(Clone, Debug, Serialize)]
pub struct SuiteResult {
    pub cases: Vec<CaseResult>,
    pub checks: usize,
    pub failed: usize,
    pub passed: bool,
    pub wall_s: f64,
}

/// The case files of `dir` (`*.toml`, sorted), or those named (file stems) in `names`.
pub fn select_cases(dir: &Path, names: &[String]) -> Result<Vec<PathBuf>, Error> {
    let rd = std::fs::read_dir(dir)
        .map_err(|e| Error::input(format!("{}: cannot list cases: {e}", dir.display())))?;
    let mut all: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    all.sort();
    if names.is_empty() {
        if all.is_empty() {
            return Err(Error::input(format!("{}: no *.toml cases", dir.display())));
        }
        return Ok(all);
    }
    let stem = |p: &Path| p.file_stem().map(|s| s.to_string_lossy().into_owned());
    names
        .iter()
        .map(|n| {
            let want = n.strip_suffix(".toml").unwrap_or(n);
            all.iter()
                .find(|p| stem(p).as_deref() == Some(want))
                .cloned()
                .ok_or_else(|| {
                    let known: Vec<String> = all.iter().filter_map(|p| stem(p)).collect();
                    Error::input(format!(
                        "{}: no case '{n}' (cases: {})",
                        dir.display(),
                        known.join(", ")
                    ))
                })
        })
        .collect()
}

fn label(e: Estimator) -> &'static str {
    match e {
        Estimator::Polychromatic => "poly",
        Estimator::Monochromatic => "mono",
        Estimator::Hero => "hero",
    }
}

/// Run one case: every expectation for every estimator it names, then the estimator
/// comparison if asked. `photons` overrides the file's `run.photons`; `engine` traces.
pub fn run_case(
    path: &Path,
    photons: Option<u64>,
    threads: usize,
    engine: Engine,
) -> Result<CaseResult, Error> {
    run_case_as(path, photons, threads, engine, None)
}

/// As `run_case`, with every expectation checked for `estimators` instead of those the case
/// names (`None`: the case's own). A case that compares estimators also compares each of
/// these that is neither polychromatic nor monochromatic with both.
pub fn run_case_as(
    path: &Path,
    photons: Option<u64>,
    threads: usize,
    engine: Engine,
    estimators: Option<&[Estimator]>,
) -> Result<CaseResult, Error> {
    run_case_with(path, photons, threads, engine, estimators, &[])
}

/// As `run_case_as`, every traced scene edited by `overrides` as well (`KEY=VALUE`, as
/// `--set` takes them), e.g. `run.absorption="weighted"` to check an option of an estimator.
pub fn run_case_with(
    path: &Path,
    photons: Option<u64>,
    threads: usize,
    engine: Engine,
    estimators: Option<&[Estimator]>,
    overrides: &[String],
) -> Result<CaseResult, Error> {
    let start = Instant::now();
    let file = path.display().to_string();
    let loaded = case_config(path, photons)?;
    let cfg = &loaded.config;
    let v = cfg.validation.clone();
    let compare = v.as_ref().is_some_and(|v| v.compare_estimators);
    if cfg.expect.is_empty() && !compare {
        return Err(Error::input(format!(
            "{file}: not a validation case: it has no [expect.NAME] table and does not compare estimators"
        )));
    }
    let estimators = match (estimators, v.as_ref().map(|v| v.estimators.clone())) {
        (Some(e), _) => e.to_vec(),
        (None, Some(e)) if !e.is_empty() => e,
        _ => vec![cfg.run.estimator],
    };
    let mut base = photons_override(photons);
    base.extend_from_slice(overrides);
    let scene_for = |e: Estimator| -> Result<crate::scene::Scene, Error> {
        let mut ov = base.clone();
        ov.push(format!("run.estimator=\"{}\"", label_long(e)));
        crate::scene::load(path, &ov)
    };
    let mut checks = Vec::new();
    let mut traced = 0;
    let mut runs = Vec::new();
    for &e in &estimators {
        let scene = scene_for(e)?;
        // resolve everything before tracing: a typo costs no photons
        let quantities = cfg
            .expect
            .iter()
            .map(|(name, x)| {
                measure::resolve(&scene, name, x)
                    .map(|q| (name, x, q))
                    .map_err(|(f, m)| Error::input(format!("{file}: {f}: {m}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let result = engine::trace(&scene, TraceOptions::new(engine, threads));
        traced = scene.run.photons;
        for (name, x, q) in quantities {
            let m = measure::evaluate(&q, &result);
            let (z, rule, pass) = check::judge(
                m.value,
                m.std_error,
                x.reference,
                x.reference_std_error,
                x.tolerance,
            );
            checks.push(Check {
                case: loaded.name.clone(),
                estimator: label(e).into(),
                quantity: name.clone(),
                reference: x.reference,
                reference_std_error: x.reference_std_error,
                measured: m.value,
                std_error: m.std_error,
                z,
                rule,
                pass,
                source: x.source.clone(),
            });
        }
        runs.push((e, scene, result));
    }
    if compare {
        let max_abs_z = v.as_ref().map_or(4.0, |v| v.max_abs_z);
        for e in [Estimator::Polychromatic, Estimator::Monochromatic] {
            if !runs.iter().any(|r| r.0 == e) {
                let scene = scene_for(e)?;
                let result = engine::trace(&scene, TraceOptions::new(engine, threads));
                traced = scene.run.photons;
                runs.push((e, scene, result));
            }
        }
        let arm = |e: Estimator| {
            let r = runs.iter().find(|r| r.0 == e).expect("both ran");
            compare::Arm {
                label: label(e),
                scene: &r.1,
                result: &r.2,
            }
        };
        checks.extend(compare::compare(
            &loaded.name,
            &arm(Estimator::Polychromatic),
            &arm(Estimator::Monochromatic),
            max_abs_z,
        ));
        if estimators.contains(&Estimator::Hero) {
            for e in [Estimator::Polychromatic, Estimator::Monochromatic] {
                checks.extend(compare::compare(
                    &loaded.name,
                    &arm(e),
                    &arm(Estimator::Hero),
                    max_abs_z,
                ));
            }
        }
    }
    Ok(CaseResult {
        case: loaded.name.clone(),
        config: file,
        photons: traced,
        wall_s: start.elapsed().as_secs_f64(),
        checks,
    })
}

fn photons_override(photons: Option<u64>) -> Vec<String> {
    photons
        .map(|n| format!("run.photons={n}"))
        .into_iter()
        .collect()
}

/// A case's config at `photons` (or its own `run.photons`), refused if its run would have
/// too few statistical blocks for a standard error.
pub fn case_config(path: &Path, photons: Option<u64>) -> Result<LoadedConfig, Error> {
    let loaded = load_config(path, &photons_override(photons))?;
    blocks::check(
        &path.display().to_string(),
        &loaded.config.run,
        photons.is_some(),
    )?;
    Ok(loaded)
}

fn label_long(e: Estimator) -> &'static str {
    match e {
        Estimator::Polychromatic => "polychromatic",
        Estimator::Monochromatic => "monochromatic",
        Estimator::Hero => "hero",
    }
}

/// Run the cases of `dir` (all, or those named).
pub fn run_suite(
    dir: &Path,
    names: &[String],
    photons: Option<u64>,
    threads: usize,
    engine: Engine,
) -> Result<SuiteResult, Error> {
    let start = Instant::now();
    let paths = select_cases(dir, names)?;
    // every case is refused or accepted before any is traced
    for p in &paths {
        case_config(p, photons)?;
    }
    let cases = paths
        .iter()
        .map(|p| run_case(p, photons, threads, engine))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SuiteResult::of(cases, start.elapsed().as_secs_f64()))
}

impl SuiteResult {
    /// The suite of `cases`, its checks counted, traced in `wall_s` seconds.
    pub fn of(cases: Vec<CaseResult>, wall_s: f64) -> Self {
        let checks = cases.iter().map(|c| c.checks.len()).sum();
        let failed = (cases.iter().flat_map(|c| &c.checks))
            .filter(|c| !c.pass)
            .count();
        SuiteResult {
            cases,
            checks,
            failed,
            passed: failed == 0,
            wall_s,
        }
    }
}

/// Where the bundled cases are: `configs/validation` under the working directory, else
/// under the source tree this binary was built from.
pub fn default_dir() -> PathBuf {
    let local = PathBuf::from("configs/validation");
    if local.is_dir() {
        return local;
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/validation")
}
