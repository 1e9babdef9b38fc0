//! EULUMDAT (.ldt) files of a far field: the C-gamma system with gamma = polar angle from
//! the LED's +z axis (the photometric nadir) and C = azimuth from +x towards +y; intensities
//! in cd per 1000 lm of the "lamp", which is the whole package: its flux is the luminous
//! flux leaving the scene, so the light output ratio is 100 %. No symmetry is assumed
//! (Isym 0) unless the far field has one horizontal angle (Isym 1, rotational average).
//! The direct ratios for room indices (line 27) need a room model fluoray does not have:
//! they are written as 0.

use super::far_field::FarField;
use super::ies::{significant, PhotometryMeta};
use crate::error::Error;
use std::fmt::Write;
use std::path::Path;

/// Percentage of the flux going into gamma < 90 degrees (the LED's forward hemisphere;
/// the zone at 90 degrees counts half), from the ring fluxes.
fn downward_flux_percent(ff: &FarField) -> f64 {
    let (mut down, mut all) = (0.0, 0.0);
    for r in &ff.rings {
        all += r.flux_lm;
        if (r.vertical_deg - 90.0).abs() < 1e-9 {
            down += 0.5 * r.flux_lm;
        } else if r.vertical_deg < 90.0 {
            down += r.flux_lm;
        }
    }
    if all > 0.0 {
        100.0 * down / all
    } else {
        0.0
    }
}

/// The text of the EULUMDAT file (CRLF line ends, as the format's DOS origin has them).
pub fn ldt_text(ff: &FarField, meta: &PhotometryMeta, file_name: &str) -> String {
    let mut lines: Vec<String> = Vec::new();
    let mut line = |v: String| lines.push(v);
    let planes = ff.horizontal_angles_deg.len();
    let symmetric = planes == 1;
    let klm = ff.flux_lm / 1000.0;
    line("fluoray Monte Carlo simulation".into());
    line(if symmetric { "1" } else { "3" }.into()); // Ityp: point source, rotational or other symmetry
    line(if symmetric { "1" } else { "0" }.into()); // Isym
    line(planes.to_string()); // Mc
    line(significant(ff.azimuth_step_deg, 8)); // Dc
    line(ff.vertical_angles_deg.len().to_string()); // Ng
    line(significant(ff.polar_step_deg, 8)); // Dg
    line(meta.test.clone());
    line(meta.catalogue.clone());
    line(meta.detector.clone());
    line(file_name.to_string());
    line(meta.issue_date.clone());
    let [lx, ly, lz] = meta.size_mm.map(|v| significant(v, 6));
    line(lx.clone()); // length of luminaire, mm
    line(ly.clone()); // width
    line(lz); // height
    line(lx); // luminous area: the package's footprint
    line(ly);
    for _ in 0..4 {
        line("0".into()); // height of the luminous area in C0, C90, C180, C270
    }
    line(significant(downward_flux_percent(ff), 6)); // DFF, %
    line("100".into()); // LORL, %: the lamp is the package
    line("1".into()); // conversion factor for intensities
    line("0".into()); // tilt
    line("1".into()); // one set of lamps
    line("1".into());
    line("fluorescence-converted LED (fluoray)".into());
    line(significant(ff.flux_lm, 8)); // total luminous flux of the lamps, lm
    line(meta.cct_k.map_or(String::new(), |t| format!("{t:.0} K")));
    line(meta.ra.map_or(String::new(), |ra| format!("{ra:.1}")));
    line(significant(meta.source_power_w, 6)); // W: the sources' radiant power
    for _ in 0..10 {
        line("0".into()); // direct ratios: not computed
    }
    for a in &ff.horizontal_angles_deg {
        line(significant(*a, 8));
    }
    for a in &ff.vertical_angles_deg {
        line(significant(*a, 8));
    }
    for plane in &ff.candela {
        for cd in plane {
            line(significant(if klm > 0.0 { cd / klm } else { 0.0 }, 6));
        }
    }
    let mut s = String::new();
    for l in lines {
        let _ = write!(s, "{l}\r\n");
    }
    s
}

/// Write `path` (atomically).
pub fn write_ldt(ff: &FarField, meta: &PhotometryMeta, path: &Path) -> Result<(), Error> {
    let name = path
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    crate::io::write_atomic(path, ldt_text(ff, meta, &name).as_bytes())
}
