//! Emitters on the grid: where photons start, in which directions, with which spectrum.

use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub enum SourceShape {
    /// Lambertian rectangle in z = centre.z facing `normal` (+z or -z); half side lengths.
    Rectangle {
        centre: DVec3,
        half: [f64; 2],
        normal: DVec3,
    },
    /// Collimated beam.
    Pencil { origin: DVec3, direction: DVec3 },
    /// Isotropic point.
    Point { origin: DVec3 },
    /// Collimated light crossing `area` in the plane z = centre.z, uniform over it, along
    /// `direction` or uniformly in solid angle within the cone `cos_spread` about it.
    Collimated {
        centre: DVec3,
        area: CollimatedArea,
        direction: DVec3,
        /// Cosine of the cone's half-angle (1: a single direction).
        cos_spread: f64,
    },
}

/// The footprint of a collimated source in its plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CollimatedArea {
    /// Half side lengths along x and y, mm.
    Rectangle {
        half: [f64; 2],
    },
    Disc {
        radius_mm: f64,
    },
}

impl CollimatedArea {
    pub fn area_mm2(&self) -> f64 {
        match *self {
            CollimatedArea::Rectangle { half } => 4.0 * half[0] * half[1],
            CollimatedArea::Disc { radius_mm } => std::f64::consts::PI * radius_mm * radius_mm,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Source {
    pub name: String,
    pub shape: SourceShape,
    pub power_w: f64,
    /// Power fractions per bin (sum 1): the polychromatic packet's starting spectrum.
    pub spectrum: Vec<f64>,
    /// Its cumulative sum (monochromatic bin sampling).
    pub spectrum_cdf: Vec<f64>,
    /// The region photons start in.
    pub region: u16,
}
