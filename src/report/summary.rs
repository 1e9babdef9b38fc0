//! summary.json: run facts, the energy ledger with standard errors, colour of the central
//! zone and of all escaping light, and per detector its power and chromaticity.

use crate::colour::{deviation_from_white, xyz_to_linear_srgb, Xyz, KM_LM_PER_W};
use crate::pipeline::RunResult;
use crate::scene::Scene;
use crate::tally::file::{TallyHeader, TracePart};
use crate::tally::moments::LedgerUnit;
use crate::tally::{LedgerTerm, RunTally, COMPONENTS};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub fluoray_version: &'static str,
    pub scene: String,
    pub config: String,
    pub description: Option<String>,
    pub estimator: crate::config::Estimator,
    /// Photons traced (in this tally).
    pub photons: u64,
    /// Photons of the whole run; figures of a partial tally are scaled to it.
    pub photons_total: u64,
    /// Photons of the batches this tally was assigned: its shard's share (a whole run or a
    /// merge: `photons_total`).
    pub photons_assigned: u64,
    /// `[K, N]`: shard K of N (a whole run or a merge: `[0, 1]`).
    pub shard: [u64; 2],
    pub seed: u64,
    /// Processes whose tallies make this one (1 for a run or shard; a merge: its inputs).
    pub shards: usize,
    /// Threads of each process (the most, where they differ), and the fewest.
    pub threads: usize,
    pub threads_min: usize,
    pub batches: u64,
    /// Wall time of the tracing, s (a merge: its longest part, the elapsed time if the
    /// parts ran at once).
    pub wall_s: f64,
    /// The processes' wall times added up, s (equal to `wall_s` for one process).
    pub shard_wall_total_s: f64,
    pub photons_per_s: f64,
    pub grid: crate::spectrum::SpectralGrid,
    pub ledger: BTreeMap<String, f64>,
    pub ledger_std_error: BTreeMap<String, f64>,
    pub photon_number: PhotonNumber,
    pub colour: ColourSummary,
    pub detectors: BTreeMap<String, DetectorSummary>,
    /// Per box_faces detector: the figures of a luminescent solar concentrator.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub lsc: BTreeMap<String, super::lsc::LscFigures>,
    /// Every figure (built-in blocks, detectors, their direct/diffuse parts and angle bins,
    /// the central zone): power, flux and chromaticity, each with its standard error. The
    /// far fields' per-direction figures are in `far_field` instead.
    pub figures: BTreeMap<String, FigureColour>,
    /// Each far_field detector: intensity (cd) per direction, lumens, peak, colour over
    /// angle (report/far_field.rs).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub far_field: BTreeMap<String, super::far_field::FarField>,
    /// Each surface map's spatial colour uniformity and peak luminance
    /// (report/map_figures.rs).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub map_colour: BTreeMap<String, super::map_figures::MapColour>,
    /// Each heat_map detector: total heat (W) and its share of the ledger's heat term, the
    /// peak density (W/mm^3) and where (report/heat_map.rs).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub heat_map: BTreeMap<String, super::heat_map::HeatMapFigures>,
    pub segments_per_photon: f64,
    pub interactions_per_photon: f64,
    /// Packets collapsed to one bin before refracting at a dispersive interface, per
    /// emitted photon (docs/model.md, "Dispersion"); absent without dispersive media.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispersion_collapses_per_photon: Option<f64>,
    pub profile: super::profile::Profile,
    /// FNV-1a digest of the tally arrays: equal digests, bit-identical tallies.
    pub tally_digest: String,
    pub engine: String,
    /// False when the run stopped before tracing every photon.
    pub complete: bool,
    /// Where the methods are out of their depth (`crate::diagnostics`): code, message and
    /// the safer method, if any.
    pub warnings: Vec<crate::diagnostics::Warning>,
    /// A run to target precision (`--until`): the targets, what was reached, whether they
    /// were met before the photon cap.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub until: Option<UntilOutcome>,
}

/// The outcome of `--until`.
#[derive(Clone, Debug, Serialize)]
pub struct UntilOutcome {
    pub targets: Vec<crate::report::precision::Target>,
    pub reached: crate::report::precision::Precision,
    pub met: bool,
    pub photons: u64,
}

#[derive(Clone, Debug, Serialize)]
pub struct PhotonNumber {
    pub emitted_photons_per_s: f64,
    pub escaped_photons_per_s: f64,
    pub escaped_photons_per_s_std_error: f64,
}

#[derive(Clone, Debug, Serialize, Default)]
pub struct ColourSummary {
    pub central: Option<ZoneColour>,
    pub total: Option<FigureColour>,
    /// lm, lm/W, CCT, Duv, Ra, blue/converted and packaging efficiency (report/lighting.rs).
    pub lighting: Option<super::lighting::Lighting>,
    /// The sources' xy and CCT on the grid against bins of about 1 nm: the binning error.
    pub binning: Option<crate::colour::binning::BinningError>,
}

/// Colour of a figure, each value with its jackknife standard error.
#[derive(Clone, Debug, Serialize)]
pub struct FigureColour {
    pub power_w: f64,
    pub power_w_std_error: f64,
    pub flux_lm: f64,
    pub xy: [f64; 2],
    pub xy_std_error: [f64; 2],
}

#[derive(Clone, Debug, Serialize)]
pub struct ZoneColour {
    /// Linear sRGB of the zone's mean luminous exitance (Y in lm/mm^2).
    pub rgb_linear: [f64; 3],
    pub xy: [f64; 2],
    pub xy_std_error: [f64; 2],
    /// The paper's eq. 7 deviation from white.
    pub d: f64,
    pub d_std_error: f64,
    pub power_w: f64,
    pub area_mm2: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct DetectorSummary {
    pub kind: &'static str,
    pub power_w: f64,
    pub power_w_std_error: f64,
    pub xy: Option<[f64; 2]>,
    pub xy_std_error: Option<[f64; 2]>,
}

fn xyz_of(t: [f64; COMPONENTS]) -> Xyz {
    Xyz {
        x: t[1],
        y: t[2],
        z: t[3],
    }
}

fn rgb_of(t: [f64; COMPONENTS]) -> [f64; 3] {
    xyz_to_linear_srgb(xyz_of(t))
}

/// Colour and power of figure `f`, with jackknife errors (xy NaN where it holds no light).
pub fn figure_colour(tally: &RunTally, f: usize) -> Option<FigureColour> {
    let g = &tally.figures;
    let (power_w, power_se) = g.derived(f, |t| Some(t[0]))?;
    // no light: no chromaticity (NaN, written as null), but the power still counts
    let none = (f64::NAN, f64::NAN);
    let (x, xse) = g
        .derived(f, |t| xyz_of(t).chromaticity().map(|c| c[0]))
        .unwrap_or(none);
    let (y, yse) = g
        .derived(f, |t| xyz_of(t).chromaticity().map(|c| c[1]))
        .unwrap_or(none);
    Some(FigureColour {
        power_w,
        power_w_std_error: power_se,
        flux_lm: KM_LM_PER_W * g.total(f)[2],
        xy: [x, y],
        xy_std_error: [xse, yse],
    })
}

/// Where a tally came from: which shard, the photons it was assigned, and the processes
/// that traced it (threads, wall time).
#[derive(Clone, Debug)]
pub struct Provenance {
    pub shard: (u64, u64),
    pub photons_assigned: u64,
    pub parts: Vec<TracePart>,
}

impl Provenance {
    /// A whole run traced by one process, as `result` says.
    pub fn whole_run(scene: &Scene, result: &RunResult) -> Self {
        Provenance {
            shard: (0, 1),
            photons_assigned: scene.run.photons,
            parts: vec![TracePart {
                shard_index: 0,
                shard_count: 1,
                threads: result.threads as u64,
                wall_s: result.wall_s,
                photons: result.tally.photons,
            }],
        }
    }

    /// What a tally file's header records.
    pub fn of_header(h: &TallyHeader) -> Self {
        let bs = h.batch_size as u64;
        let photon = |b: u64| (b.saturating_mul(bs)).min(h.photons_total);
        Provenance {
            shard: (h.shard_index, h.shard_count),
            photons_assigned: photon(h.assigned_batches.1) - photon(h.assigned_batches.0),
            parts: h.parts.clone(),
        }
    }
}

/// The summary of a whole run traced by one process (see `summarise_with`).
pub fn summarise(scene: &Scene, result: &RunResult, config_path: &Path) -> Summary {
    summarise_with(
        scene,
        result,
        config_path,
        &Provenance::whole_run(scene, result),
    )
}

/// The summary of `result`, a tally of `provenance`: a partial tally (a shard, a
/// checkpoint) has its figures scaled to the whole run, its counts and digest as traced.
pub fn summarise_with(
    scene: &Scene,
    result: &RunResult,
    config_path: &Path,
    provenance: &Provenance,
) -> Summary {
    // a partial tally (shard, checkpoint) is scaled to estimate the whole run
    let scaled;
    let t = if result.tally.photons > 0 && result.tally.photons < scene.run.photons {
        scaled = result
            .tally
            .scaled(scene.run.photons as f64 / result.tally.photons as f64);
        &scaled
    } else {
        &result.tally
    };
    let traced = &result.tally;
    let threads: Vec<u64> = provenance.parts.iter().map(|p| p.threads).collect();
    let mut ledger = BTreeMap::new();
    let mut ledger_se = BTreeMap::new();
    // the energy balance: the power terms
    for term in LedgerTerm::ALL
        .into_iter()
        .filter(|t| t.unit() == LedgerUnit::Power)
    {
        let e = t.ledger(term);
        ledger.insert(term.name().to_string(), e.value);
        ledger_se.insert(term.name().to_string(), e.std_error);
    }
    ledger.insert("relative_imbalance".into(), relative_imbalance(t));
    let n = scene.run.photons.max(1) as f64;
    let mut detectors = BTreeMap::new();
    // heat maps have no figure: their cells are voxels (in `heat_map` below)
    for d in scene
        .layout
        .detectors
        .iter()
        .filter(|d| d.spec.heat_grid().is_none())
    {
        let f = scene
            .figures
            .index(&d.name)
            .expect("every detector but a heat map has a figure");
        let (p, pse) = t
            .figures
            .derived(f, |v| Some(v[0]))
            .unwrap_or((0.0, f64::NAN));
        let kind = match d.spec {
            crate::tally::DetectorSpec::SurfaceMap { .. } => "surface_map",
            crate::tally::DetectorSpec::SurfaceSpectrum { .. } => "surface_spectrum",
            crate::tally::DetectorSpec::EscapeAngle { .. } => "escape_angle",
            crate::tally::DetectorSpec::EscapeHemisphere { .. } => "escape_hemisphere",
            crate::tally::DetectorSpec::BoxFaces { .. } => "box_faces",
            crate::tally::DetectorSpec::FarField { .. } => "far_field",
            crate::tally::DetectorSpec::HeatMap { .. } => unreachable!("filtered out"),
        };
        detectors.insert(
            d.name.clone(),
            DetectorSummary {
                kind,
                power_w: p,
                power_w_std_error: pse,
                xy: xyz_of(t.figures.total(f)).chromaticity(),
                xy_std_error: figure_colour(t, f).map(|c| c.xy_std_error),
            },
        );
    }
    let central = scene.colour.as_ref().and_then(|zone| {
        let f = scene.figures.index("central")?;
        let fc = figure_colour(t, f)?;
        let total = t.figures.total(f);
        let pixels = scene
            .figures
            .members
            .iter()
            .filter(|m| m.contains(&(f as u32)))
            .count();
        let slot = &scene.layout.detectors[zone.detector];
        let area_mm2 = slot
            .spec
            .map_grid()
            .map_or(f64::NAN, |g| pixels as f64 * g.pixel_area_mm2());
        let scale = KM_LM_PER_W / area_mm2;
        let rgb = rgb_of(total).map(|v| v * scale);
        let (d, dse) = t
            .figures
            .derived(f, |v| deviation_from_white(rgb_of(v)))
            .unwrap_or((f64::NAN, f64::NAN));
        Some(ZoneColour {
            rgb_linear: rgb,
            xy: fc.xy,
            xy_std_error: fc.xy_std_error,
            d,
            d_std_error: dse,
            power_w: fc.power_w,
            area_mm2,
        })
    });
    let total = scene
        .figures
        .index("escaped")
        .and_then(|f| figure_colour(t, f));
    let far_field_cells = super::far_field::cell_and_ring_figures(scene);
    Summary {
        fluoray_version: env!("CARGO_PKG_VERSION"),
        scene: scene.name.clone(),
        config: config_path.display().to_string(),
        description: scene.description.clone(),
        estimator: scene.run.estimator,
        photons: traced.photons,
        seed: scene.run.seed,
        shards: provenance.parts.len(),
        threads: threads.iter().copied().max().unwrap_or(0) as usize,
        threads_min: threads.iter().copied().min().unwrap_or(0) as usize,
        batches: t.batch_ranges.iter().map(|r| r.1 - r.0).sum(),
        wall_s: result.wall_s,
        shard_wall_total_s: provenance.parts.iter().map(|p| p.wall_s).sum(),
        photons_per_s: traced.photons as f64 / result.wall_s.max(1e-9),
        photons_total: scene.run.photons,
        photons_assigned: provenance.photons_assigned,
        shard: [provenance.shard.0, provenance.shard.1],
        grid: scene.grid.clone(),
        ledger,
        ledger_std_error: ledger_se,
        photon_number: PhotonNumber {
            emitted_photons_per_s: t.ledger_value(LedgerTerm::EmittedPhotons),
            escaped_photons_per_s: t.ledger_value(LedgerTerm::EscapedPhotons),
            escaped_photons_per_s_std_error: t.ledger(LedgerTerm::EscapedPhotons).std_error,
        },
        colour: ColourSummary {
            central,
            total,
            lighting: Some(super::lighting::lighting(scene, t)),
            binning: scene.colour_binning.clone(),
        },
        detectors,
        lsc: super::lsc::lsc_figures(scene, t),
        // photon figures are in `lsc` as photon rates, not here as powers
        figures: scene
            .figures
            .names
            .iter()
            .enumerate()
            .filter(|(f, _)| !scene.figures.photon_equivalent[*f] && !far_field_cells.contains(f))
            .filter_map(|(f, name)| Some((name.clone(), figure_colour(t, f)?)))
            .collect(),
        far_field: scene
            .layout
            .detectors
            .iter()
            .filter_map(|d| Some((d.name.clone(), super::far_field::far_field(scene, t, d)?)))
            .collect(),
        map_colour: scene
            .layout
            .detectors
            .iter()
            .filter_map(|d| {
                let m = super::map_figures::photometry(scene, t, d)?;
                Some((d.name.clone(), m.colour()))
            })
            .collect(),
        heat_map: scene
            .layout
            .detectors
            .iter()
            .filter_map(|d| {
                Some((
                    d.name.clone(),
                    super::heat_map::heat_density(t, d)?.figures(t),
                ))
            })
            .collect(),
        segments_per_photon: t.ledger_value(LedgerTerm::Segments) / n,
        interactions_per_photon: t.ledger_value(LedgerTerm::Collisions) / n,
        dispersion_collapses_per_photon: scene
            .media
            .iter()
            .any(|m| m.dispersive)
            .then(|| t.ledger_value(LedgerTerm::DispersionCollapses) / n),
        profile: super::profile::Profile::new(
            &result.counters,
            t,
            scene.run.batch_size,
            result.wall_s,
        ),
        // of the tally as traced: the digest `merge` and `report` print for the same file
        tally_digest: crate::tally::tally_digest(traced),
        engine: result.engine.to_string(),
        complete: !result.interrupted && traced.photons == scene.run.photons,
        warnings: crate::diagnostics::all(scene, t),
        until: None,
    }
}

/// (emitted + gains - fates) / emitted: zero to rounding when the books close.
pub fn relative_imbalance(t: &RunTally) -> f64 {
    let l = |x: LedgerTerm| t.ledger_value(x);
    let emitted = l(LedgerTerm::Emitted);
    let out = l(LedgerTerm::Escaped)
        + l(LedgerTerm::Absorbed)
        + l(LedgerTerm::Heat)
        + l(LedgerTerm::RouletteKilled)
        - l(LedgerTerm::RouletteGained)
        + l(LedgerTerm::Lost)
        - l(LedgerTerm::ReweightGained)
        + l(LedgerTerm::ReweightLost);
    (emitted - out) / emitted
}
