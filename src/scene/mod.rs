//! The validated, derived, immutable scene: spectral grid, media tables per region,
//! geometry, sources, detectors. Built once from the config (`build`) and shared read-only
//! by every stage. The scene's objects are entities of one `hecs::World` (`entities`): the
//! build spawns and cross-checks them there, reads the stages' flat tables out of it, and the
//! diagnostics query it for the facts the build recorded (`facts`).

pub mod build;
pub mod coefficients;
pub mod contact;
pub mod dye;
pub mod entities;
pub mod facts;
pub mod field;
pub mod grains;
pub mod hash;
pub mod load;
pub mod names;
pub mod refractive_index;
pub mod source;
pub mod spectra;
pub mod surface;
#[cfg(test)]
pub mod test_support;
pub mod yields;

pub use build::build_scene;
pub use load::load;
pub use source::{CollimatedArea, Source, SourceShape};
pub use surface::OpaqueSurface;

use crate::colour::BinnedCmf;
use crate::config::{Absorption, Estimator, Flight};
use crate::geometry::{Face, Shape};
use crate::medium::Medium;
use crate::spectrum::SpectralGrid;
use crate::tally::{FigureSet, TallyLayout};
use serde::Serialize;

/// How a run is traced (from `[run]`, after overrides).
#[derive(Clone, Debug, Serialize)]
pub struct RunSettings {
    pub photons: u64,
    pub seed: u64,
    pub estimator: Estimator,
    pub max_bounces: u32,
    pub roulette_weight: f64,
    pub roulette_survival: f64,
    pub batch_size: u32,
    pub flight: Flight,
    /// Monochromatic collisions: analog or by weight (polychromatic packets: always by
    /// weight; hero packets: analog only, checked at build).
    pub absorption: Absorption,
    /// Wavelengths per hero packet (4 or 8; used by the hero estimator only).
    pub hero_lanes: usize,
    /// Book the loss split's ledger terms (`photon::ledger_term::LOSS_SPLIT`): set where a
    /// box_faces detector reports it.
    pub loss_split: bool,
}

/// A z-aligned body filled with one medium; its region is its index + 1.
#[derive(Clone, Debug)]
pub struct Body {
    pub name: String,
    pub shape: Shape,
}

/// The central zone of a map whose colour is judged (the paper's eq. 7).
#[derive(Clone, Debug)]
pub struct ColourZone {
    pub detector: usize,
    pub centre_mm: [f64; 2],
    pub size_mm: [f64; 2],
}

pub struct Scene {
    pub name: String,
    /// The resolved config and its data directory (for tally headers and reports).
    pub config_toml: String,
    pub config_dir: std::path::PathBuf,
    pub description: Option<String>,
    pub grid: SpectralGrid,
    pub lambda_nm: Vec<f64>,
    pub run: RunSettings,
    /// Media by region: 0 is the surrounding world, `i + 1` body `i`.
    pub media: Vec<Medium>,
    pub bodies: Vec<Body>,
    /// The faces bodies share (optical contact), per body.
    pub contacts: contact::Contacts,
    /// Sorted by descending priority (the first hit among coplanar surfaces wins).
    pub surfaces: Vec<OpaqueSurface>,
    /// A packet that leaves a body into the world escapes the scene at once: the scene is
    /// one slab and no surface (a slab's `Shape::entry` is none from any point between its
    /// faces: the ray's interval starts at least a thickness behind it).
    pub exit_escapes: bool,
    pub sources: Vec<Source>,
    /// Cumulative source powers normalised to 1 (docs/model.md, "Sources and emission").
    pub source_cdf: Vec<f64>,
    pub total_power_w: f64,
    pub layout: TallyLayout,
    /// Power and XYZ summed over detectors and the central zone, per batch group.
    pub figures: FigureSet,
    /// Bin-averaged CIE 1931 2-degree colour-matching functions on the grid.
    pub cmf: BinnedCmf,
    pub colour: Option<ColourZone>,
    /// The sources' colour on the grid against a fine grid (`scene::build::grid`).
    pub colour_binning: Option<crate::colour::binning::BinningError>,
    /// The scene's objects as entities (the source of truth the tables above are read from):
    /// names, bodies with their media and medium facts, surfaces, sources with their facts,
    /// detectors. Queried outside the hot path (`entities`).
    pub entities: hecs::World,
}

impl Scene {
    /// Fixed-point units of this run's tallies (from its power and photon count).
    pub fn fixed_scale(&self) -> crate::tally::FixedScale {
        let max_rate = self.total_power_w * self.grid.hi_nm / crate::constants::HC_W_S_NM;
        crate::tally::FixedScale::for_run(self.total_power_w, self.run.photons, max_rate)
    }

    pub fn body_face_name(&self, body: u16, face: Face) -> String {
        format!("{}.{:?}", self.bodies[body as usize].name, face).to_lowercase()
    }
}
