//! Spectral lines narrower than a bin: a packet's spectrum is power per fixed bin
//! (physics.md section 2), so a line of FWHM below about two bin widths is represented by
//! one or two bins. Everything evaluated at bin centres or as bin averages (extinction,
//! yield, the colour-matching functions) is then wrong by the curvature across the bin:
//! a binning error in colour and flux that no photon count removes. Checked for the
//! sources' spectra and the fluorescent emission (parametric yields by their FWHM, CSV
//! matrices by the FWHM of their summed emission).

use super::{config_table, number, Warning};
use crate::config::SpectrumConfig;
use crate::scene::spectra::SpectralFn;
use crate::scene::Scene;
use crate::spectrum::Tabulated;
use serde::Deserialize;

/// A line is resolved when its FWHM spans at least this many bins.
pub const MIN_BINS_PER_FWHM: f64 = 2.0;

/// Full width at half maximum of a tabulated (piecewise-linear) spectrum, nm; the distance
/// to the table's end where the line does not fall to half there.
pub fn fwhm_nm(nm: &[f64], value: &[f64]) -> Option<f64> {
    let (peak_i, &peak) = value.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if !(peak > 0.0) {
        return None;
    }
    let half = peak / 2.0;
    let cross = |i: usize, j: usize| {
        // value[i] >= half > value[j]: linear interpolation between the two points
        let t = (value[i] - half) / (value[i] - value[j]);
        nm[i] + t * (nm[j] - nm[i])
    };
    let left = (0..peak_i)
        .rev()
        .find(|&j| value[j] < half)
        .map_or(nm[0], |j| cross(j + 1, j));
    let right = (peak_i + 1..value.len())
        .find(|&j| value[j] < half)
        .map_or(nm[nm.len() - 1], |j| cross(j - 1, j));
    Some(right - left)
}

fn spectrum_fwhm(cfg: &SpectrumConfig, scene: &Scene) -> Option<f64> {
    match SpectralFn::resolve(cfg, &scene.config_dir).ok()? {
        SpectralFn::Constant(_) => None,
        SpectralFn::Gaussian(g) => Some(g.fwhm_nm),
        SpectralFn::Table(t) => fwhm_nm(&t.nm, &t.value),
    }
}

/// FWHM of the summed rows of an excitation-emission CSV (header `label, emission nm...`).
fn eem_fwhm(text: &str) -> Option<f64> {
    let (em, sum) = crate::fluorescence::YieldMatrix::csv_summed_emission(text)?;
    let t = Tabulated::new(em, sum).ok()?;
    fwhm_nm(&t.nm, &t.value)
}

/// FWHM of a fluorescence table's emission, nm.
fn emission_fwhm(fl: &toml::Value, scene: &Scene) -> Option<f64> {
    let y = fl.get("yield_matrix")?;
    if let Some(p) = y.get("parametric") {
        return number(p.get("emission_fwhm_nm"));
    }
    let path = scene.config_dir.join(y.as_str()?);
    eem_fwhm(&std::fs::read_to_string(path).ok()?)
}

fn narrow(what: String, fwhm: f64, scene: &Scene) -> Option<Warning> {
    let width = scene.grid.width_nm();
    if fwhm >= MIN_BINS_PER_FWHM * width {
        return None;
    }
    let span = scene.grid.hi_nm - scene.grid.lo_nm;
    let need = (MIN_BINS_PER_FWHM * span / fwhm).ceil() as usize;
    Some(Warning::new(
        "narrow_line",
        format!(
            "{what} has FWHM {fwhm:.1} nm < {MIN_BINS_PER_FWHM} bin widths ({:.1} nm with {} \
             bins): binning error in colour and flux, not reduced by more photons",
            MIN_BINS_PER_FWHM * width,
            scene.grid.bins
        ),
        Some(format!("a finer grid: grid.bins >= {need}")),
    ))
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let table = config_table(scene);
    let mut out = Vec::new();
    if let Some(sources) = table.get("source").and_then(|s| s.as_table()) {
        for (name, s) in sources {
            let fwhm = s
                .get("spectrum")
                .and_then(|v| SpectrumConfig::deserialize(v.clone()).ok())
                .and_then(|c| spectrum_fwhm(&c, scene));
            if let Some(f) = fwhm {
                out.extend(narrow(format!("source '{name}' spectrum"), f, scene));
            }
        }
    }
    if let Some(bodies) = table.get("body").and_then(|b| b.as_table()) {
        for (name, b) in bodies {
            for part in ["phosphor", "scattering"] {
                let fl = b.get(part).and_then(|p| p.get("fluorescence"));
                if let Some(f) = fl.and_then(|fl| emission_fwhm(fl, scene)) {
                    out.extend(narrow(
                        format!("body '{name}' fluorescent emission"),
                        f,
                        scene,
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fwhm_of_a_sampled_gaussian() {
        let nm: Vec<f64> = (0..=400).map(|i| 400.0 + i as f64 * 0.5).collect();
        let s = 20.0 / (8.0 * std::f64::consts::LN_2).sqrt();
        let v: Vec<f64> = nm
            .iter()
            .map(|x| (-0.5 * ((x - 500.0) / s).powi(2)).exp())
            .collect();
        assert!((fwhm_nm(&nm, &v).unwrap() - 20.0).abs() < 0.01);
        // a triangle 0-1-0 on 0, 10, 20 nm: half maximum at 5 and 15
        assert!((fwhm_nm(&[0.0, 10.0, 20.0], &[0.0, 1.0, 0.0]).unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(fwhm_nm(&[0.0, 1.0], &[0.0, 0.0]), None);
    }

    #[test]
    fn eem_fwhm_sums_rows() {
        let text = "# c\nex,500,510,520,530\n450,0,1,0,0\n460,0,1,0,0\n";
        assert!((eem_fwhm(text).unwrap() - 10.0).abs() < 1e-12);
    }
}
