//! Opaque reflectors (die, housing) and fluorescent surfaces on the grid.

use crate::config::ReflectionKind;
use crate::fluorescence::Bispectral;
use crate::geometry::Planar;

#[derive(Clone, Debug)]
pub struct OpaqueSurface {
    pub name: String,
    pub planar: Planar,
    /// Reflectance per bin; the rest is absorbed.
    pub reflectance: Vec<f64>,
    pub reflection: ReflectionKind,
    pub priority: i32,
    /// A fluorescent surface's matrices (then `reflectance` holds its reflected totals).
    pub bispectral: Option<std::sync::Arc<Bispectral>>,
    /// Its back side's (met travelling +z), where the sides differ; else the front's serve.
    pub bispectral_back: Option<std::sync::Arc<Bispectral>>,
}
