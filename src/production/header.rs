//! The tally header of a traced scene: what the tally is of, from the scene's facts.

use crate::engine::Engine;
use crate::scene::hash::{layout_digest, scene_hash};
use crate::scene::Scene;
use crate::tally::file::{config_hash, TallyHeader, TracePart};
use crate::tally::moments::block_photons;

/// How far a trace has got: photons so far, in `wall_s` seconds on `threads` threads.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub photons_traced: u64,
    pub wall_s: f64,
    pub threads: usize,
}

/// The header of a tally of `scene` traced by `engine` as shard `shard` = (K, N), assigned
/// batches `assigned`, as far as `progress`. Every run setting that changes the physics or
/// the random streams is recorded, so that resume and merge can refuse another run's tally.
pub fn tally_header(
    scene: &Scene,
    engine: Engine,
    shard: (u64, u64),
    assigned: (u64, u64),
    progress: Progress,
) -> TallyHeader {
    let run = &scene.run;
    TallyHeader {
        fluoray_version: env!("CARGO_PKG_VERSION").to_string(),
        scene_name: scene.name.clone(),
        scene_hash: scene_hash(scene),
        config_toml: scene.config_toml.clone(),
        config_dir: scene.config_dir.display().to_string(),
        grid_lo_nm: scene.grid.lo_nm,
        grid_hi_nm: scene.grid.hi_nm,
        grid_bins: scene.grid.bins,
        detectors: scene
            .layout
            .detectors
            .iter()
            .map(|d| d.name.clone())
            .collect(),
        layout_digest: layout_digest(scene),
        config_hash: config_hash(&scene.config_toml),
        seed: run.seed,
        photons_total: run.photons,
        batch_size: run.batch_size,
        block_photons: block_photons(run.batch_size),
        estimator: format!("{:?}", run.estimator).to_lowercase(),
        max_bounces: run.max_bounces,
        roulette_weight: run.roulette_weight,
        roulette_survival: run.roulette_survival,
        engine: engine.name().to_string(),
        shard_index: shard.0,
        shard_count: shard.1,
        assigned_batches: assigned,
        photons_traced: progress.photons_traced,
        wall_s: progress.wall_s,
        parts: vec![TracePart {
            shard_index: shard.0,
            shard_count: shard.1,
            threads: progress.threads as u64,
            wall_s: progress.wall_s,
            photons: progress.photons_traced,
        }],
    }
}
