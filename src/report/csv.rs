//! CSV outputs: exit spectra per bin, maps per pixel, escape by polar angle. Every value
//! has its standard error beside it. A value that does not exist (the chromaticity of a bin
//! that holds no light, the standard error of a single block) is an empty field, never a
//! literal NaN. Files are named by plain names only (`output_path`).

use crate::error::Error;
use crate::scene::Scene;
use crate::tally::layout::{BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT};
use crate::tally::{DetectorSlot, DetectorSpec, RunTally};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `out_dir/<stem>.<ext>` for a detector's (or other named) output. The scene build admits
/// only plain names (`scene::names`); this refuses anything else again, so that no name can
/// ever place a file outside `out_dir` or over another.
pub fn output_path(out_dir: &Path, stem: &str, ext: &str) -> Result<PathBuf, Error> {
    if !crate::scene::names::is_plain(stem) {
        return Err(Error::input(format!(
            "{}: refusing to write output {stem:?}: not a plain name",
            out_dir.display()
        )));
    }
    Ok(out_dir.join(format!("{stem}.{ext}")))
}

/// `v` formatted by `f`, or an empty field if it is not finite.
fn finite_or_empty(v: f64, f: impl Fn(f64) -> String) -> String {
    if v.is_finite() {
        f(v)
    } else {
        String::new()
    }
}

/// spectra.csv: per bin, power (W) emitted, escaped, escaped direct, per surface spectrum
/// detector, and the direct and diffuse parts of escape_hemisphere detectors and of each
/// face of box_faces detectors, each with `_se`.
pub fn write_spectra(scene: &Scene, t: &RunTally, path: &Path) -> Result<(), Error> {
    let nb = scene.grid.bins;
    let mut cols: Vec<(String, usize)> = vec![
        ("emitted_w".into(), BLOCK_EMITTED),
        ("escaped_w".into(), BLOCK_ESCAPED),
        ("escaped_direct_w".into(), BLOCK_ESCAPED_DIRECT),
    ];
    for d in &scene.layout.detectors {
        match d.spec {
            DetectorSpec::SurfaceSpectrum { .. } => {
                cols.push((format!("{}_w", d.name), d.first_block))
            }
            DetectorSpec::EscapeHemisphere { .. } => {
                cols.push((format!("{}_direct_w", d.name), d.first_block));
                cols.push((format!("{}_diffuse_w", d.name), d.first_block + 1));
            }
            DetectorSpec::BoxFaces { .. } => {
                for (f, face) in crate::tally::layout::BOX_FACES.iter().enumerate() {
                    let b = d.first_block + 2 * f;
                    cols.push((format!("{}_{face}_direct_w", d.name), b));
                    cols.push((format!("{}_{face}_diffuse_w", d.name), b + 1));
                }
            }
            _ => {}
        }
    }
    let mut s = String::from("lambda_nm,bin_lo_nm,bin_hi_nm");
    for (c, _) in &cols {
        let _ = write!(s, ",{c},{c}_se");
    }
    s.push('\n');
    let edges = scene.grid.edges_nm();
    for k in 0..nb {
        let _ = write!(
            s,
            "{:.4},{:.4},{:.4}",
            scene.lambda_nm[k],
            edges[k],
            edges[k + 1]
        );
        for (_, b) in &cols {
            let e = t.cell(b * nb + k);
            let _ = write!(s, ",{:.9e},{:.3e}", e.value, e.std_error);
        }
        s.push('\n');
    }
    crate::io::write_atomic(path, s.as_bytes())
}

/// `<map>.csv`: per pixel centre (mm), power (W), CIE XYZ (W, colour-matching weighted),
/// luminous exitance (lm/mm^2), the Lambertian-equivalent luminance (cd/m^2, exitance / pi:
/// report/map_figures.rs) and u'v'.
pub fn write_map(
    scene: &Scene,
    t: &RunTally,
    slot: &DetectorSlot,
    path: &Path,
) -> Result<(), Error> {
    let Some(grid) = slot.spec.map_grid() else {
        return Ok(());
    };
    let mut s = String::from(
        "x_mm,y_mm,power_w,X_w,Y_w,Z_w,exitance_lm_per_mm2,luminance_cd_per_m2,u_prime,v_prime\n",
    );
    let area_mm2 = grid.pixel_area_mm2();
    for p in 0..grid.pixels() {
        let cells = &t.block(slot.first_block + p);
        let xyz = scene.cmf.xyz(cells);
        let power: f64 = cells.iter().sum();
        let (cx, cy) = grid.centre_mm(p);
        let exitance = crate::colour::KM_LM_PER_W * xyz.y / area_mm2;
        let uv = xyz.uv_prime().unwrap_or([f64::NAN; 2]);
        let _ = writeln!(
            s,
            "{cx:.5},{cy:.5},{power:.6e},{:.6e},{:.6e},{:.6e},{exitance:.6e},{:.6e},{},{}",
            xyz.x,
            xyz.y,
            xyz.z,
            exitance * 1e6 / std::f64::consts::PI,
            finite_or_empty(uv[0], |v| format!("{v:.5}")),
            finite_or_empty(uv[1], |v| format!("{v:.5}"))
        );
    }
    crate::io::write_atomic(path, s.as_bytes())
}

/// `<escape>.csv`: per polar-angle bin, power (W), intensity (W/sr) and chromaticity.
pub fn write_angles(
    scene: &Scene,
    t: &RunTally,
    slot: &DetectorSlot,
    path: &Path,
) -> Result<(), Error> {
    let DetectorSpec::EscapeAngle { bins } = slot.spec else {
        return Ok(());
    };
    let mut s =
        String::from("theta_lo_deg,theta_hi_deg,power_w,power_w_se,intensity_w_per_sr,x,y\n");
    for a in 0..bins {
        let b = slot.first_block + a;
        let (lo, hi) = (
            a as f64 * 180.0 / bins as f64,
            (a + 1) as f64 * 180.0 / bins as f64,
        );
        let solid = 2.0 * std::f64::consts::PI * (lo.to_radians().cos() - hi.to_radians().cos());
        let cells = &t.block(b);
        let p: f64 = cells.iter().sum();
        let f = scene
            .figures
            .index(&format!("{}[{a}]", slot.name))
            .expect("a figure per angle bin");
        let se = t
            .figures
            .derived(f, |v| Some(v[0]))
            .map_or(f64::NAN, |x| x.1);
        let xy = scene.cmf.xyz(cells).chromaticity().unwrap_or([f64::NAN; 2]);
        let _ = writeln!(
            s,
            "{lo:.3},{hi:.3},{p:.6e},{},{:.6e},{},{}",
            finite_or_empty(se, |v| format!("{v:.3e}")),
            p / solid,
            finite_or_empty(xy[0], |v| format!("{v:.5}")),
            finite_or_empty(xy[1], |v| format!("{v:.5}"))
        );
    }
    crate::io::write_atomic(path, s.as_bytes())
}

/// `<far_field>.csv`: per direction, vertical and horizontal angle (degrees), luminous
/// intensity (cd) with its standard error, and CIE 1976 u'v'.
pub fn write_far_field(ff: &super::far_field::FarField, path: &Path) -> Result<(), Error> {
    let mut s =
        String::from("vertical_deg,horizontal_deg,intensity_cd,intensity_cd_se,u_prime,v_prime\n");
    for (k, h) in ff.horizontal_angles_deg.iter().enumerate() {
        for (j, v) in ff.vertical_angles_deg.iter().enumerate() {
            let uv = ff.u_prime_v_prime[k][j].unwrap_or([f64::NAN; 2]);
            let _ = writeln!(
                s,
                "{v:.4},{h:.4},{:.6e},{},{},{}",
                ff.candela[k][j],
                finite_or_empty(ff.candela_std_error[k][j], |x| format!("{x:.3e}")),
                finite_or_empty(uv[0], |x| format!("{x:.5}")),
                finite_or_empty(uv[1], |x| format!("{x:.5}"))
            );
        }
    }
    crate::io::write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_paths_join_only_plain_names() {
        let out = Path::new("/o");
        assert_eq!(
            output_path(out, "top_map", "csv").unwrap(),
            out.join("top_map.csv")
        );
        for bad in ["../x", "/etc/x", "a/b", "", "a\0b", ".x"] {
            assert!(output_path(out, bad, "csv").is_err(), "{bad:?}");
        }
        assert_eq!(finite_or_empty(f64::NAN, |v| v.to_string()), "");
        assert_eq!(finite_or_empty(1.5, |v| v.to_string()), "1.5");
    }
}
