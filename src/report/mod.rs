//! From run tallies to what a user reads: summary.json (every figure with its standard
//! error), the top-surface map as an sRGB PNG, and CSV spectra. Written atomically.

pub mod csv;
pub mod eulumdat;
pub mod far_field;
pub mod font;
pub mod from_tally;
pub mod heat_map;
pub mod ies;
pub mod lighting;
pub mod lsc;
pub mod lsc_losses;
pub mod map_figures;
pub mod map_image;
pub mod polar_plot;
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
                map_figures::write_map_figures(scene, &result.tally, d, out_dir)?;
            }
            crate::tally::DetectorSpec::EscapeAngle { .. } => {
                csv::write_angles(
                    scene,
                    &result.tally,
                    d,
                    &csv::output_path(out_dir, &d.name, "csv")?,
                )?;
            }
            crate::tally::DetectorSpec::FarField { ies, ldt, .. } => {
                write_far_field(scene, &summary, &d.name, out_dir, ies, ldt)?
            }
            crate::tally::DetectorSpec::HeatMap { .. } => {
                let h = heat_map::heat_density(&result.tally, d).expect("a heat map");
                h.write_csv(&csv::output_path(out_dir, &d.name, "csv")?)?;
                h.write_png(&d.name, &csv::output_path(out_dir, &d.name, "png")?)?;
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

/// A far field's files: `NAME.csv` (cd and u'v' per direction), `NAME_polar.png`
/// (intensity and CCT over angle), and `NAME.ies` / `NAME.ldt` where the detector asks.
fn write_far_field(
    scene: &Scene,
    summary: &Summary,
    name: &str,
    out_dir: &Path,
    ies: bool,
    ldt: bool,
) -> Result<(), Error> {
    let Some(ff) = summary.far_field.get(name) else {
        return Ok(());
    };
    csv::write_far_field(ff, &csv::output_path(out_dir, name, "csv")?)?;
    polar_plot::write_polar_png(
        ff,
        name,
        &csv::output_path(out_dir, &format!("{name}_polar"), "png")?,
    )?;
    let meta = photometry_meta(scene, summary, name);
    if ies {
        ies::write_ies(ff, &meta, &csv::output_path(out_dir, name, "ies")?)?;
    }
    if ldt {
        eulumdat::write_ldt(ff, &meta, &csv::output_path(out_dir, name, "ldt")?)?;
    }
    Ok(())
}

/// What photometric files say of their run.
fn photometry_meta(scene: &Scene, summary: &Summary, detector: &str) -> ies::PhotometryMeta {
    let (mut lo, mut hi) = (
        glam::DVec3::splat(f64::INFINITY),
        glam::DVec3::splat(f64::NEG_INFINITY),
    );
    for b in &scene.bodies {
        let (a, z) = b.shape.bounds();
        (lo, hi) = (lo.min(a), hi.max(z));
    }
    let size = hi - lo;
    let size_mm = [size.x, size.y, size.z].map(|v| if v.is_finite() { v } else { 0.0 });
    let total = summary
        .colour
        .lighting
        .as_ref()
        .and_then(|l| l.total.as_ref());
    ies::PhotometryMeta {
        test: format!(
            "fluoray {} run: seed {}, {} photons ({} estimator)",
            summary.fluoray_version,
            summary.seed,
            summary.photons_total,
            serde_json::to_value(summary.estimator)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default()
        ),
        catalogue: scene.name.clone(),
        luminaire: scene
            .description
            .clone()
            .unwrap_or_else(|| scene.name.clone()),
        detector: detector.to_string(),
        source_power_w: scene.total_power_w,
        issue_date: ies::utc_date_today(),
        cct_k: total.and_then(|t| t.cct_k),
        ra: total.and_then(|t| t.ra),
        size_mm,
    }
}
