//! `[colour]` -> the central zone of a surface map whose colour is judged (the paper's
//! eq. 7): the map's pixels whose centres lie in the zone, added as the `central` figure.

use crate::config::ColourConfig;
use crate::scene::field::{fail, finite2, positive2, FieldError};
use crate::scene::ColourZone;
use crate::tally::{FigureSet, TallyLayout};

/// The zone of `cz` on its map in `layout`; adds the `central` figure to `figures`.
pub fn zone(
    cz: &ColourConfig,
    layout: &TallyLayout,
    figures: &mut FigureSet,
) -> Result<ColourZone, FieldError> {
    let (di, slot) = layout.detector(&cz.map).ok_or_else(|| {
        FieldError::new("colour.map", format!("= '{}': no such detector", cz.map))
    })?;
    let Some(grid) = slot.spec.map_grid() else {
        return fail(
            "colour.map",
            format!("= '{}': must name a surface_map detector", cz.map),
        );
    };
    let [zx, zy] = finite2("colour.zone_centre_mm", cz.zone_centre_mm)?;
    let [sx, sy] = positive2("colour.zone_size_mm", cz.zone_size_mm)?;
    let inside: Vec<usize> = (0..grid.pixels())
        .filter(|&p| {
            let (cx, cy) = grid.centre_mm(p);
            (cx - zx).abs() <= sx / 2.0 && (cy - zy).abs() <= sy / 2.0
        })
        .map(|p| slot.first_block + p)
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
