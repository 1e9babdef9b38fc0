//! The spectral grid: from `[grid]` where given, else derived from where the sources'
//! spectra and the fluorescent emission carry power, rounded out to 5 nm.

use crate::config::{Config, GridConfig};
use crate::scene::field::{fail, FieldError};
use crate::scene::spectra::SpectralFn;
use crate::scene::yields::YieldInput;
use crate::spectrum::SpectralGrid;

const DEFAULT_BINS: usize = 64;

fn widen(range: &mut Option<(f64, f64)>, r: Option<(f64, f64)>) {
    if let Some((a, b)) = r {
        *range = Some(range.map_or((a, b), |(x, y)| (x.min(a), y.max(b))));
    }
}

/// Where the sources' spectra are significant (each paired with its source's name); a
/// constant spectrum needs the grid's bounds given.
pub fn source_range_nm(
    c: &Config,
    source_fns: &[(String, SpectralFn)],
) -> Result<Option<(f64, f64)>, FieldError> {
    let mut range: Option<(f64, f64)> = None;
    for (name, f) in source_fns {
        if f.is_zero() {
            return fail(
                format!("source.{name}.spectrum"),
                "is zero everywhere: a source must emit somewhere",
            );
        }
        if f.significant_range().is_none()
            && c.grid
                .as_ref()
                .is_none_or(|g| g.lo_nm.is_none() || g.hi_nm.is_none())
        {
            return fail(
                format!("source.{name}.spectrum"),
                "a constant spectrum has no range: set grid.lo_nm and grid.hi_nm",
            );
        }
        widen(&mut range, f.significant_range());
    }
    Ok(range)
}

/// The wavelength range the grid must cover: the sources' and the fluorescent emission.
pub fn light_range_nm(
    source_range: Option<(f64, f64)>,
    yields: &[Option<YieldInput>],
) -> Option<(f64, f64)> {
    let mut range = source_range;
    for y in yields.iter().flatten() {
        // emission cannot reach below the shortest exciting light (Stokes)
        let r = y.emission_range_nm();
        widen(
            &mut range,
            r.map(|(a, b)| (a.max(source_range.map_or(a, |s| s.0)), b)),
        );
    }
    range
}

/// The grid of `[grid]`, its unset fields filled from `range` (380-780 nm without one).
pub fn grid(g: Option<&GridConfig>, range: Option<(f64, f64)>) -> Result<SpectralGrid, FieldError> {
    let (mut lo, mut hi) = range
        .map(|(a, b)| ((a / 5.0).floor() * 5.0, (b / 5.0).ceil() * 5.0))
        .unwrap_or((380.0, 780.0));
    lo = lo.max(1.0);
    let mut bins = DEFAULT_BINS;
    if let Some(g) = g {
        lo = g.lo_nm.unwrap_or(lo);
        hi = g.hi_nm.unwrap_or(hi);
        bins = g.bins.unwrap_or(bins);
    }
    SpectralGrid::new(lo, hi, bins).map_err(FieldError::at("grid"))
}
