//! From run tallies to what a user reads: summary.json (every figure with its standard
//! error), the top-surface map as an sRGB PNG, and CSV spectra. Written atomically.

pub mod csv;
pub mod font;
pub mod from_tally;
pub mod lighting;
pub mod lsc;
pub mod map_image;
pub mod precision;
pub mod profile;
pub mod summary;

pub use summary::{summarise, summarise_with, Provenance, Summary};

use crate::error::Error;
use crate::pipeline::RunResult;
use crate::scene::Scene;
use std::path::Path;

/// Write every output of a run into `out_dir`; summary.json last, so its presence means the
/// rest is there.
pub fn write_outputs(
    scene: &Scene,
    result: &RunResult,
    out_dir: &Path,
    config_path: &Path,
) -> Result<Summary, Error> {
    write_outputs_of(
        scene,
        result,
        out_dir,
        summarise(scene, result, config_path),
    )
}

/// As `write_outputs`, with the summary already made (of a tally file's provenance).
pub fn write_outputs_of(
    scene: &Scene,
    result: &RunResult,
    out_dir: &Path,
    summary: Summary,
) -> Result<Summary, Error> {
    std::fs::create_dir_all(out_dir)
        .map_err(|e| Error::runtime(format!("{}: cannot create: {e}", out_dir.display())))?;
    csv::write_spectra(scene, &result.tally, &out_dir.join("spectra.csv"))?;
    for d in &scene.layout.detectors {
        match d.spec {
            crate::tally::DetectorSpec::SurfaceMap { .. } => {
                map_image::write_map_png(
                    scene,
                    &result.tally,
                    d,
                    &csv::output_path(out_dir, &d.name, "png")?,
                )?;
                csv::write_map(
                    scene,
                    &result.tally,
                    d,
                    &csv::output_path(out_dir, &d.name, "csv")?,
                )?;
            }
            crate::tally::DetectorSpec::EscapeAngle { .. } => {
                csv::write_angles(
                    scene,
                    &result.tally,
                    d,
                    &csv::output_path(out_dir, &d.name, "csv")?,
                )?;
            }
            crate::tally::DetectorSpec::SurfaceSpectrum { .. }
            | crate::tally::DetectorSpec::EscapeHemisphere { .. }
            | crate::tally::DetectorSpec::BoxFaces { .. } => {}
        }
    }
    let json = serde_json::to_vec_pretty(&summary).map_err(|e| Error::runtime(e.to_string()))?;
    crate::io::write_atomic(&out_dir.join("summary.json"), &json)?;
    Ok(summary)
}
