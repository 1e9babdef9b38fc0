//! `[colour]` -> the central zone of a surface map whose colour is judged (the paper's
//! eq. 7): the map's pixels whose centres lie in the zone, added as the `central` figure.

use crate::config::ColourConfig;
use crate::scene::field::{fail, positive, FieldError};
use crate::scene::ColourZone;
use crate::tally::{DetectorSpec, FigureSet, TallyLayout};

/// The zone of `cz` on its map in `layout`; adds the `central` figure to `figures`.
pub fn zone(
    cz: &ColourConfig,
    layout: &TallyLayout,
    figures: &mut FigureSet,
) -> Result<ColourZone, FieldError> {
    let (di, slot) = layout.detector(&cz.map).ok_or_else(|| {
        FieldError::new("colour.map", format!("= '{}': no such detector", cz.map))
    })?;
    let DetectorSpec::SurfaceMap {
        nx,
        ny,
        x0,
        x1,
        y0,
        y1,
        ..
    } = slot.spec
    else {
        return fail(
            "colour.map",
            format!("= '{}': must name a surface_map detector", cz.map),
        );
    };
    positive(
        "colour.zone_size_mm",
        cz.zone_size_mm[0].min(cz.zone_size_mm[1]),
    )?;
    let (dx, dy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
    let inside: Vec<usize> = (0..ny)
        .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
        .filter(|&(ix, iy)| {
            let (cx, cy) = (x0 + (ix as f64 + 0.5) * dx, y0 + (iy as f64 + 0.5) * dy);
            (cx - cz.zone_centre_mm[0]).abs() <= cz.zone_size_mm[0] / 2.0
                && (cy - cz.zone_centre_mm[1]).abs() <= cz.zone_size_mm[1] / 2.0
        })
        .map(|(ix, iy)| slot.first_block + iy * nx + ix)
        .collect();
    if inside.is_empty() {
        return fail(
            "colour.zone_size_mm",
            "the central zone holds no pixel centre of the map",
        );
    }
    figures.add("central", inside.into_iter());
    Ok(ColourZone {
        detector: di,
        centre_mm: cz.zone_centre_mm,
        size_mm: cz.zone_size_mm,
    })
}
