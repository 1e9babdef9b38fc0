//! The outputs of `run` (summary.json, PNG, CSV) from any tally file: a merged run, a shard
//! or a checkpoint (marked incomplete, scaled to the whole run). The scene is rebuilt from
//! the config stored in the file and must hash the same as when the tally was written.

use super::Summary;
use crate::config::load_config_text;
use crate::error::Error;
use crate::pipeline::{RunResult, StageCounters};
use crate::scene::{build_scene, Scene};
use crate::tally::file::TallyFile;
use std::path::{Path, PathBuf};

/// A report written from a tally file.
pub struct Reported {
    /// The scene rebuilt from the tally's stored config.
    pub scene: Scene,
    /// Its summary (as written).
    pub summary: Summary,
    /// The output directory.
    pub out: PathBuf,
}

/// Rebuild the scene of the tally file `tally` and write its outputs into `out` (`None`:
/// `out/<scene name>`).
pub fn report_tally(tally: &Path, out: Option<&Path>) -> Result<Reported, Error> {
    let f = TallyFile::read(tally)?;
    let h = &f.header;
    let origin = tally.with_extension("toml");
    let loaded = load_config_text(
        &h.config_toml,
        &origin,
        Path::new(&h.config_dir),
        &h.scene_name,
        &[],
    )
    .map_err(|e| {
        Error::input(format!(
            "{}: its stored config does not load: {e}",
            tally.display()
        ))
    })?;
    let scene = build_scene(&loaded).map_err(|e| {
        Error::input(format!(
            "{}: its scene does not build here: {e}",
            tally.display()
        ))
    })?;
    let hash = crate::scene::hash::scene_hash(&scene);
    if hash != h.scene_hash {
        return Err(Error::input(format!(
            "{}: the scene rebuilt from the stored config differs from the traced one (hash {hash} vs {}): its data files under {} changed",
            tally.display(),
            h.scene_hash,
            h.config_dir
        )));
    }
    let out = out.map_or_else(|| Path::new("out").join(&scene.name), Path::to_path_buf);
    let _lock = crate::io::outdir::claim(&out, "summary.json")?;
    let complete = f.tally.photons == scene.run.photons;
    let provenance = super::Provenance::of_header(h);
    let engine = if h.engine == "scalar" {
        "scalar"
    } else {
        "pipeline"
    };
    let result = RunResult {
        tally: f.tally,
        wall_s: h.wall_s,
        counters: StageCounters::default(),
        threads: provenance
            .parts
            .iter()
            .map(|p| p.threads)
            .max()
            .unwrap_or(0) as usize,
        interrupted: !complete,
        engine,
    };
    let summary = super::summarise_with(&scene, &result, tally, &provenance);
    let summary = super::write_outputs_of(&scene, &result, &out, summary)?;
    Ok(Reported {
        scene,
        summary,
        out,
    })
}
