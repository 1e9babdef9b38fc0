//! Where each detector's cells live in the flat tally array. Every cell group ("block") is
//! one spectrum of `bins` values, so detectors are spectral everywhere.

use crate::config::{FaceName, Hemisphere};
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum DetectorSpec {
    /// Spectral map of light leaving `body` through `face`, over an nx x ny grid covering
    /// [x0, x1] x [y0, y1] mm.
    SurfaceMap {
        body: u16,
        face: FaceName,
        nx: usize,
        ny: usize,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    },
    /// Spectrum leaving `body` through `face`.
    SurfaceSpectrum { body: u16, face: FaceName },
    /// Spectrum leaving the scene per polar-angle bin (0-180 degrees from +z).
    EscapeAngle { bins: usize },
    /// Spectrum leaving the scene into one hemisphere: block 0 its direct (never
    /// scattered) part, block 1 its diffuse part.
    EscapeHemisphere { hemisphere: Hemisphere },
}

#[derive(Clone, Debug, Serialize)]
pub struct DetectorSlot {
    pub name: String,
    pub spec: DetectorSpec,
    /// First block.
    pub first_block: usize,
    pub blocks: usize,
}

impl DetectorSpec {
    pub fn blocks(&self) -> usize {
        match *self {
            DetectorSpec::SurfaceMap { nx, ny, .. } => nx * ny,
            DetectorSpec::SurfaceSpectrum { .. } => 1,
            DetectorSpec::EscapeAngle { bins } => bins,
            DetectorSpec::EscapeHemisphere { .. } => 2,
        }
    }
}

/// Built-in blocks: 0 = all light escaping the scene, 1 = its direct (never scattered)
/// part, 2 = emitted light. Detectors follow.
pub const BLOCK_ESCAPED: usize = 0;
pub const BLOCK_ESCAPED_DIRECT: usize = 1;
pub const BLOCK_EMITTED: usize = 2;
const BUILTIN_BLOCKS: usize = 3;

#[derive(Clone, Debug, Serialize)]
pub struct TallyLayout {
    pub bins: usize,
    pub detectors: Vec<DetectorSlot>,
    pub blocks: usize,
}

impl TallyLayout {
    pub fn new(bins: usize, detectors: Vec<(String, DetectorSpec)>) -> Self {
        let mut next = BUILTIN_BLOCKS;
        let detectors = detectors
            .into_iter()
            .map(|(name, spec)| {
                let blocks = spec.blocks();
                let slot = DetectorSlot {
                    name,
                    spec,
                    first_block: next,
                    blocks,
                };
                next += blocks;
                slot
            })
            .collect();
        Self {
            bins,
            detectors,
            blocks: next,
        }
    }

    pub fn cells(&self) -> usize {
        self.blocks * self.bins
    }

    pub fn detector(&self, name: &str) -> Option<(usize, &DetectorSlot)> {
        self.detectors
            .iter()
            .enumerate()
            .find(|(_, d)| d.name == name)
    }
}
