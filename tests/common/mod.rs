//! Helpers shared by the whole-run tests: scenes from TOML text, runs, figures with errors.
#![allow(dead_code)]

use fluoray::engine::{self, Engine, TraceOptions};
use fluoray::pipeline::RunResult;
use fluoray::scene::Scene;
use fluoray::tally::layout::BLOCK_EMITTED;
use std::path::PathBuf;

/// The repository's configs/ directory.
pub fn configs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs")
}

/// Build a scene from TOML text (data files resolve against configs/).
pub fn scene_from_toml(text: &str, overrides: &[&str]) -> Result<Scene, fluoray::Error> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    // data paths in test scenes are written relative to configs/
    let text = text.replace("@CONFIGS@", &configs().display().to_string());
    std::fs::write(&path, text).unwrap();
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    fluoray::scene::load(&path, &ov)
}

pub fn led(overrides: &[&str]) -> Scene {
    let ov: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    fluoray::scene::load(&configs().join("led_white.toml"), &ov).expect("LED config builds")
}

pub fn run(scene: &Scene, threads: usize) -> RunResult {
    engine::trace(scene, TraceOptions::new(Engine::Pipeline, threads))
}

/// Power (W) and its standard error of a named figure.
pub fn figure_power(scene: &Scene, r: &RunResult, name: &str) -> (f64, f64) {
    let f = scene
        .figures
        .index(name)
        .unwrap_or_else(|| panic!("no figure {name}"));
    r.tally.figures.derived(f, |v| Some(v[0])).unwrap()
}

/// Emitted power per bin.
pub fn emitted_spectrum(_scene: &Scene, r: &RunResult) -> Vec<f64> {
    r.tally.block(BLOCK_EMITTED)
}

/// Block `b`'s spectrum.
pub fn block(_scene: &Scene, r: &RunResult, b: usize) -> Vec<f64> {
    r.tally.block(b)
}

/// A pencil beam, Gaussian at 500 nm, 1 W.
pub const PENCIL_UP: &str = r#"
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, -1.0]
direction = [0.0, 0.0, 1.0]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 500.0, fwhm_nm = 20.0 } }
"#;
