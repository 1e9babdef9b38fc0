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
