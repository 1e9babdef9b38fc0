//! Where each detector's cells live in the flat tally array. Every cell group ("block") is
//! one spectrum of `bins` values, so detectors are spectral everywhere.

pub use super::heat_grid::HeatGrid;
use crate::geometry::Face;
use serde::Serialize;

/// The half-space of directions an escape_hemisphere detector collects (the runtime
/// counterpart of the config's `Hemisphere`, converted in the scene build).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Hemisphere {
    /// Travelling towards +z (d.z >= 0).
    Up,
    /// Travelling towards -z.
    Down,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum DetectorSpec {
    /// Spectral map of light leaving `body` through `face`, over an nx x ny grid covering
    /// [x0, x1] x [y0, y1] mm.
    SurfaceMap {
        body: u16,
        face: Face,
        nx: usize,
        ny: usize,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    },
    /// Spectrum leaving `body` through `face`.
    SurfaceSpectrum { body: u16, face: Face },
    /// Spectrum leaving the scene per polar-angle bin (0-180 degrees from +z).
    EscapeAngle { bins: usize },
    /// Spectrum leaving the scene into one hemisphere: block 0 its direct (never
    /// scattered) part, block 1 its diffuse part.
    EscapeHemisphere { hemisphere: Hemisphere },
    /// Spectrum leaving the scene per direction cell of a far-field grid
    /// (`far_field::FarFieldGrid`, blocks vertical-major), and whether the report also
    /// writes IES LM-63 and EULUMDAT files of it.
    FarField {
        polar_steps: usize,
        azimuth_steps: usize,
        ies: bool,
        ldt: bool,
    },
    /// Heat deposited in `body`'s volume, W per voxel of an (r, z) grid (`HeatGrid`):
    /// cells packed one per voxel, then the map's total.
    HeatMap { body: u16, grid: HeatGrid },
    /// Spectra leaving each of the six faces of box `body` (whose sides lie at x0, x1, y0,
    /// y1 mm), direct and diffuse apart: block `2 f + diffuse` for face f of `BOX_FACES`.
    BoxFaces {
        body: u16,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    },
}

/// The faces of a box_faces detector, in block order.
pub const BOX_FACES: [&str; 6] = ["+x", "-x", "+y", "-y", "top", "bottom"];

/// The faces of a box_faces detector's `BOX_FACES` that are its edges (the sides).
pub const BOX_EDGE_FACES: std::ops::Range<usize> = 0..4;

/// Which of `BOX_FACES` an exit through `face` at `(x, y)` mm left by: top and bottom as
/// recorded; a side exit lies on one of the four side planes, the nearest.
#[inline]
pub fn box_face_index(face: Face, x: f64, y: f64, sides: [f64; 4]) -> usize {
    match face {
        Face::Top => 4,
        Face::Bottom => 5,
        Face::Side => {
            let [x0, x1, y0, y1] = sides;
            let d = [
                (x - x1).abs(),
                (x - x0).abs(),
                (y - y1).abs(),
                (y - y0).abs(),
            ];
            (1..4).fold(0, |best, i| if d[i] < d[best] { i } else { best })
        }
    }
}

/// The pixel grid of a surface map: `nx` x `ny` pixels covering [x0, x1] x [y0, y1] mm,
/// numbered row-major from (x0, y0). Detection, the layout and the map writers all take
/// their pixel geometry from here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapGrid {
    pub nx: usize,
    pub ny: usize,
    pub x0_mm: f64,
    pub x1_mm: f64,
    pub y0_mm: f64,
    pub y1_mm: f64,
}

impl MapGrid {
    pub fn pixels(&self) -> usize {
        self.nx * self.ny
    }

    /// Pixel side lengths (mm).
    pub fn pitch_mm(&self) -> (f64, f64) {
        (
            (self.x1_mm - self.x0_mm) / self.nx as f64,
            (self.y1_mm - self.y0_mm) / self.ny as f64,
        )
    }

    /// The pixel holding (x, y) mm; points on or past an edge go to the edge pixel.
    #[inline]
    pub fn pixel_of(&self, x_mm: f64, y_mm: f64) -> usize {
        let ix = (((x_mm - self.x0_mm) / (self.x1_mm - self.x0_mm) * self.nx as f64)
            .floor()
            .max(0.0) as usize)
            .min(self.nx - 1);
        let iy = (((y_mm - self.y0_mm) / (self.y1_mm - self.y0_mm) * self.ny as f64)
            .floor()
            .max(0.0) as usize)
            .min(self.ny - 1);
        iy * self.nx + ix
    }

    /// Centre (mm) of pixel `p`.
    pub fn centre_mm(&self, p: usize) -> (f64, f64) {
        let (ix, iy) = (p % self.nx, p / self.nx);
        let (dx, dy) = self.pitch_mm();
        (
            self.x0_mm + (ix as f64 + 0.5) * dx,
            self.y0_mm + (iy as f64 + 0.5) * dy,
        )
    }

    /// Area of one pixel (mm^2).
    pub fn pixel_area_mm2(&self) -> f64 {
        (self.x1_mm - self.x0_mm) * (self.y1_mm - self.y0_mm) / self.pixels() as f64
    }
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
    /// A surface map's pixel grid.
    pub fn map_grid(&self) -> Option<MapGrid> {
        match *self {
            DetectorSpec::SurfaceMap {
                nx,
                ny,
                x0,
                x1,
                y0,
                y1,
                ..
            } => Some(MapGrid {
                nx,
                ny,
                x0_mm: x0,
                x1_mm: x1,
                y0_mm: y0,
                y1_mm: y1,
            }),
            _ => None,
        }
    }

    /// Tally blocks of `bins` cells the detector takes.
    pub fn blocks(&self, bins: usize) -> usize {
        match *self {
            DetectorSpec::SurfaceMap { .. } => self.map_grid().expect("a map").pixels(),
            DetectorSpec::SurfaceSpectrum { .. } => 1,
            DetectorSpec::EscapeAngle { bins } => bins,
            DetectorSpec::EscapeHemisphere { .. } => 2,
            DetectorSpec::BoxFaces { .. } => 2 * BOX_FACES.len(),
            DetectorSpec::FarField { .. } => self.far_field_grid().expect("far field").cells(),
            DetectorSpec::HeatMap { grid, .. } => grid.blocks(bins),
        }
    }

    /// A heat map's voxel grid.
    pub fn heat_grid(&self) -> Option<HeatGrid> {
        match *self {
            DetectorSpec::HeatMap { grid, .. } => Some(grid),
            _ => None,
        }
    }

    /// A far_field detector's direction grid.
    pub fn far_field_grid(&self) -> Option<super::far_field::FarFieldGrid> {
        match *self {
            DetectorSpec::FarField {
                polar_steps,
                azimuth_steps,
                ..
            } => Some(super::far_field::FarFieldGrid {
                polar_steps,
                azimuth_steps,
            }),
            _ => None,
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
    /// Whether any detector is a heat map: only then do collisions record where they
    /// deposit heat.
    #[serde(skip)]
    pub records_heat: bool,
    /// Whether any detector bins the records of light leaving a body through a face (a
    /// surface map or spectrum, box faces): without one, tracing keeps no such record.
    #[serde(skip)]
    pub records_faces: bool,
}

impl TallyLayout {
    pub fn new(bins: usize, detectors: Vec<(String, DetectorSpec)>) -> Self {
        let mut next = BUILTIN_BLOCKS;
        let detectors = detectors
            .into_iter()
            .map(|(name, spec)| {
                let blocks = spec.blocks(bins);
                let slot = DetectorSlot {
                    name,
                    spec,
                    first_block: next,
                    blocks,
                };
                next += blocks;
                slot
            })
            .collect::<Vec<DetectorSlot>>();
        let records_heat = detectors
            .iter()
            .any(|d| matches!(d.spec, DetectorSpec::HeatMap { .. }));
        let records_faces = detectors.iter().any(|d| {
            matches!(
                d.spec,
                DetectorSpec::SurfaceMap { .. }
                    | DetectorSpec::SurfaceSpectrum { .. }
                    | DetectorSpec::BoxFaces { .. }
            )
        });
        Self {
            bins,
            detectors,
            blocks: next,
            records_heat,
            records_faces,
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

#[cfg(test)]
mod tests {
    use super::MapGrid;

    #[test]
    fn pixel_centres_map_back_to_their_pixels() {
        let g = MapGrid {
            nx: 5,
            ny: 3,
            x0_mm: -1.0,
            x1_mm: 1.5,
            y0_mm: 0.0,
            y1_mm: 0.6,
        };
        for p in 0..g.pixels() {
            let (x, y) = g.centre_mm(p);
            assert_eq!(g.pixel_of(x, y), p);
        }
        // edges and beyond clamp to the edge pixels
        assert_eq!(g.pixel_of(-1.0, 0.0), 0);
        assert_eq!(g.pixel_of(1.5, 0.6), g.pixels() - 1);
        assert_eq!(g.pixel_of(-9.0, 9.0), 2 * 5);
        assert!((g.pixel_area_mm2() * g.pixels() as f64 - 2.5 * 0.6).abs() < 1e-15);
    }

    #[test]
    fn only_face_detectors_ask_for_face_records() {
        use super::{DetectorSpec, Face, Hemisphere, TallyLayout};
        let up = DetectorSpec::EscapeHemisphere {
            hemisphere: Hemisphere::Up,
        };
        let layout = |specs: Vec<DetectorSpec>| {
            let named = specs.into_iter().map(|s| ("d".to_string(), s)).collect();
            TallyLayout::new(4, named)
        };
        assert!(!layout(vec![up.clone()]).records_faces);
        let face = DetectorSpec::SurfaceSpectrum {
            body: 0,
            face: Face::Top,
        };
        assert!(layout(vec![up, face]).records_faces);
    }

    #[test]
    fn side_exits_go_to_the_nearest_side_plane() {
        use super::{box_face_index, Face, BOX_FACES};
        let sides = [-2.0, 2.0, -1.0, 1.0];
        let at = |f, x, y| BOX_FACES[box_face_index(f, x, y, sides)];
        assert_eq!(at(Face::Side, 2.0, 0.3), "+x");
        assert_eq!(at(Face::Side, -2.0 + 1e-12, 0.9), "-x");
        assert_eq!(at(Face::Side, 1.7, 1.0), "+y");
        assert_eq!(at(Face::Side, 0.0, -1.0), "-y");
        assert_eq!(at(Face::Top, 2.0, 1.0), "top");
        assert_eq!(at(Face::Bottom, 0.0, 0.0), "bottom");
    }
}
