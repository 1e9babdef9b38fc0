//! `fluoray report FILE.tally --out DIR`: the outputs of `run` (summary.json, PNG, CSV) from
//! any tally file: a merged run, a shard or a checkpoint (marked incomplete, scaled to the
//! whole run). The scene is rebuilt from the config stored in the file and must hash the
//! same as when the tally was written.

use crate::config::load_config_text;
use crate::error::Error;
use crate::pipeline::{RunResult, StageCounters};
use crate::scene::build_scene;
use crate::tally::file::TallyFile;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct ReportArgs {
    /// A tally file.
    pub tally: PathBuf,
    /// Output directory (default out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn report(a: &ReportArgs) -> Result<(), Error> {
    let f = TallyFile::read(&a.tally)?;
    let h = &f.header;
    let origin = a.tally.with_extension("toml");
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
            a.tally.display()
        ))
    })?;
    let scene = build_scene(&loaded).map_err(|e| {
        Error::input(format!(
            "{}: its scene does not build here: {e}",
            a.tally.display()
        ))
    })?;
    let hash = crate::scene::hash::scene_hash(&scene);
    if hash != h.scene_hash {
        return Err(Error::input(format!(
            "{}: the scene rebuilt from the stored config differs from the traced one (hash {hash} vs {}): its data files under {} changed",
            a.tally.display(),
            h.scene_hash,
            h.config_dir
        )));
    }
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&scene.name));
    let complete = f.tally.photons == scene.run.photons;
    let engine = if h.engine == "scalar" {
        "scalar"
    } else {
        "pipeline"
    };
    let result = RunResult {
        tally: f.tally,
        wall_s: h.wall_s,
        counters: StageCounters::default(),
        threads: 0,
        interrupted: !complete,
        engine,
    };
    let summary = crate::report::write_outputs(&scene, &result, &out, &a.tally)?;
    super::run::print_summary(&scene, &summary, 0);
    eprintln!(
        "tally digest {}; outputs in {}",
        summary.tally_digest,
        out.display()
    );
    Ok(())
}
