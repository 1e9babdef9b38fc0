//! The study's reference: the finest method at a high photon count, traced once and cached
//! in the output directory as `reference-<key>.json`, the key being the built scene's hash
//! (grid, media, geometry, sources, estimator), the photon count and the seed, so a rerun
//! on the same scene skips it and any change to the scene, or to the figures measured of
//! it, traces it afresh.

use super::{Base, FigureSpec, Figures, Method};
use crate::engine::{self, progress::photon_bar, Engine, TraceOptions};
use crate::error::Error;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CachedReference {
    pub key: String,
    pub method: String,
    pub seed: u64,
    pub figures: Figures,
}

/// Cache key of a reference scene.
pub fn key(scene: &Scene) -> String {
    format!(
        "{}-{}-{}",
        crate::scene::hash::scene_hash(scene),
        scene.run.photons,
        scene.run.seed
    )
}

pub fn path(out: &Path, key: &str) -> PathBuf {
    out.join(format!("reference-{key}.json"))
}

/// The reference figures and whether they came from the cache.
pub fn load_or_run(
    base: &Base,
    method: &Method,
    photons: u64,
    seed: u64,
    threads: usize,
    out: &Path,
    specs: &[FigureSpec],
) -> Result<(Figures, bool), Error> {
    let scene = base.scene(method, photons, seed)?;
    let k = key(&scene);
    let p = path(out, &k);
    if let Ok(text) = std::fs::read_to_string(&p) {
        match serde_json::from_str::<CachedReference>(&text) {
            Ok(c) if c.key == k && c.figures.matches(specs) => return Ok((c.figures, true)),
            _ => eprintln!(
                "{}: not a reference of this scene; tracing it again",
                p.display()
            ),
        }
    }
    let bar = photon_bar(scene.run.photons, true);
    let mut inc = |p: u64, _: &crate::tally::RunTally| bar.inc(p);
    let r = engine::trace(
        &scene,
        TraceOptions::new(Engine::Pipeline, threads).on_batch(&mut inc),
    );
    bar.finish_and_clear();
    let figures = super::measure(&scene, &r, &base.config, specs)?;
    let c = CachedReference {
        key: k,
        method: method.label(),
        seed,
        figures: figures.clone(),
    };
    let json = serde_json::to_vec_pretty(&c).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&p, &json)?;
    Ok((figures, false))
}
