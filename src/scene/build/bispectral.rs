//! `[surface.X.bispectral]` -> the surface's bispectral matrix on the grid: the CSV read,
//! checked on its own bins (finite, non-negative, R + T <= 1, Stokes) and resampled.

use crate::config::BispectralConfig;
use crate::fluorescence::{BinnedMatrix, Bispectral};
use crate::scene::field::FieldError;
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// The matrix of the table at dotted path `field`; errors name `field.matrix` and the file.
pub fn matrix(
    field: &str,
    b: &BispectralConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Bispectral, FieldError> {
    let f = format!("{field}.matrix");
    let path = dir.join(&b.matrix);
    let origin = path.display().to_string();
    let text = crate::io::read_data_text(&path).map_err(FieldError::at(&f))?;
    let m = BinnedMatrix::parse(&text, &origin).map_err(FieldError::at(&f))?;
    m.on_grid(grid, b.allow_anti_stokes)
        .map_err(|e| FieldError::new(&f, format!("{origin}: {e}")))
}
