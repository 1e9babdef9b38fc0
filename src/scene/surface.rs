//! Opaque reflectors (die, housing) on the grid.

use crate::config::ReflectionKind;
use crate::geometry::Planar;

#[derive(Clone, Debug)]
pub struct OpaqueSurface {
    pub name: String,
    pub planar: Planar,
    /// Reflectance per bin; the rest is absorbed.
    pub reflectance: Vec<f64>,
    pub reflection: ReflectionKind,
    pub priority: i32,
}
