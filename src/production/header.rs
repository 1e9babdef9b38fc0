//! The tally header of a traced scene: what the tally is of, from the scene's facts.

use crate::engine::Engine;
use crate::scene::hash::{layout_digest, scene_hash};
use crate::scene::Scene;
use crate::tally::file::TallyHeader;

/// The header of a tally of `scene` traced by `engine` as shard `shard` = (K, N), assigned
/// batches `assigned`, with `photons_traced` so far in `wall_s` seconds.
pub fn tally_header(
    scene: &Scene,
    engine: Engine,
    shard: (u64, u64),
    assigned: (u64, u64),
    photons_traced: u64,
    wall_s: f64,
) -> TallyHeader {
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
        seed: scene.run.seed,
        photons_total: scene.run.photons,
        batch_size: scene.run.batch_size,
        estimator: format!("{:?}", scene.run.estimator).to_lowercase(),
        engine: engine.name().to_string(),
        shard_index: shard.0,
        shard_count: shard.1,
        assigned_batches: assigned,
        photons_traced,
        wall_s,
    }
}
