//! A sweep: the scene at every value of a range, with the same seed at each (common random
//! numbers: the photons of batch b start from the same random stream at every value, so the
//! curve is smooth and differences between values are not swamped by noise).
//!
//! Every value is applied to the config and its scene built before any tracing, so a bad key
//! or an out-of-range value (a volume fraction above 0.74, say) is refused up front. The
//! only per-value cost beyond tracing is building the scene for that value (milliseconds:
//! the config's optics are derived per body, and nothing is traced twice); the figures'
//! `build_s` and `trace_s` show it.

use super::point::{design_point, map_image, DesignPoint, MapImage};
use super::range::assignment;
use crate::config::load_config;
use crate::engine::{self, Engine, TraceOptions};
use crate::error::Error;
use crate::pipeline::RunResult;
use crate::scene::{build_scene, Scene};
use crate::tally::RunTally;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// A value with its validated scene.
pub struct Prepared {
    /// The parameter's value.
    pub value: f64,
    /// The scene at that value.
    pub scene: Scene,
    /// Seconds to load and build it.
    pub build_s: f64,
}

/// Load and build the scene at `value` of `key`, on top of `base` overrides.
pub fn prepare_one(
    config: &Path,
    base: &[String],
    key: &str,
    value: f64,
) -> Result<Prepared, Error> {
    let start = Instant::now();
    let mut ov = base.to_vec();
    ov.push(assignment(key, value));
    let ctx = |e: Error| Error::input(format!("{key} = {value}: {e}"));
    let loaded = load_config(config, &ov).map_err(ctx)?;
    let scene = build_scene(&loaded).map_err(ctx)?;
    if scene.colour.is_none() {
        return Err(Error::input(format!(
            "{}: no [colour] section: the central zone whose colour is designed is undefined",
            config.display()
        )));
    }
    Ok(Prepared {
        value,
        scene,
        build_s: start.elapsed().as_secs_f64(),
    })
}

/// Validate and build the scene at every value (nothing traced).
pub fn prepare(
    config: &Path,
    base: &[String],
    key: &str,
    values: &[f64],
) -> Result<Vec<Prepared>, Error> {
    values
        .iter()
        .map(|&v| prepare_one(config, base, key, v))
        .collect()
}

/// A progress bar over `photons` packets on stderr (hidden when stderr is not a terminal).
pub fn progress_bar(photons: u64, show: bool) -> ProgressBar {
    if !(show && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(photons), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template("{msg} {bar:40} {pos}/{len} photons  ETA {eta}")
            .expect("valid template"),
    );
    b
}

/// Trace one scene on `engine`, counting photons into `bar`.
pub fn trace_value(scene: &Scene, engine: Engine, threads: usize, bar: &ProgressBar) -> RunResult {
    let mut inc = |p: u64, _: &RunTally| bar.inc(p);
    engine::trace(scene, TraceOptions::new(engine, threads).on_batch(&mut inc))
}

/// Trace every prepared value in order on `engine`; returns each point's figures and map.
pub fn run_sweep(
    prepared: &[Prepared],
    engine: Engine,
    threads: usize,
    bar: &ProgressBar,
) -> Vec<(DesignPoint, Option<MapImage>)> {
    prepared
        .iter()
        .enumerate()
        .map(|(i, p)| {
            bar.set_message(format!("value {}/{} = {}", i + 1, prepared.len(), p.value));
            let r = trace_value(&p.scene, engine, threads, bar);
            (
                design_point(p.value, &p.scene, &r, p.build_s),
                map_image(&p.scene, &r),
            )
        })
        .collect()
}
