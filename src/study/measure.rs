//! What the study measures of one run: the central zone's chromaticity xy and deviation
//! from white d (eq. 7), and the luminous flux of all escaping light, each with its
//! jackknife standard error over the tally's batch groups (`FigureGroups::derived`); the
//! wall time; the run's warning codes.

use crate::colour::KM_LM_PER_W;
use crate::error::Error;
use crate::pipeline::RunResult;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A value and its standard error.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Value {
    pub value: f64,
    pub std_error: f64,
}

/// The study's figures of one run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Figures {
    pub x: Value,
    pub y: Value,
    pub d: Value,
    pub flux_lm: Value,
    pub photons: u64,
    pub wall_s: f64,
    pub warnings: Vec<String>,
}

impl Figures {
    /// Standard error of xy as one number: sqrt(se_x^2 + se_y^2).
    pub fn xy_std_error(&self) -> f64 {
        self.x.std_error.hypot(self.y.std_error)
    }
}

/// Measure a finished run.
pub fn measure(scene: &Scene, r: &RunResult, config: &Path) -> Result<Figures, Error> {
    let s = crate::report::summarise(scene, r, config);
    let c = s.colour.central.as_ref().ok_or_else(|| {
        Error::input(format!(
            "{}: the study needs a [colour] central zone (its xy and d are measured)",
            config.display()
        ))
    })?;
    let f = scene
        .figures
        .index("escaped")
        .ok_or_else(|| Error::runtime("no 'escaped' figure"))?;
    let (flux, flux_se) = r
        .tally
        .figures
        .derived(f, |t| Some(KM_LM_PER_W * t[2]))
        .unwrap_or((f64::NAN, f64::NAN));
    let v = |value, std_error| Value { value, std_error };
    Ok(Figures {
        x: v(c.xy[0], c.xy_std_error[0]),
        y: v(c.xy[1], c.xy_std_error[1]),
        d: v(c.d, c.d_std_error),
        flux_lm: v(flux, flux_se),
        photons: r.tally.photons,
        wall_s: r.wall_s,
        warnings: s.warnings.iter().map(|w| w.code.to_string()).collect(),
    })
}

/// Errors of a run against the reference and its figures of merit.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Errors {
    /// |xy - xy_ref| (Euclidean in the chromaticity plane).
    pub xy: f64,
    /// |d - d_ref|.
    pub d: f64,
    /// |flux - flux_ref| / flux_ref.
    pub flux_rel: f64,
    /// 1 / (se^2 t) of xy (se^2 = se_x^2 + se_y^2), d and the relative flux, 1/s.
    pub fom_xy: f64,
    pub fom_d: f64,
    pub fom_flux: f64,
}

pub fn errors(f: &Figures, reference: &Figures) -> Errors {
    let t = f.wall_s.max(1e-9);
    let rel_se = f.flux_lm.std_error / f.flux_lm.value;
    Errors {
        xy: (f.x.value - reference.x.value).hypot(f.y.value - reference.y.value),
        d: (f.d.value - reference.d.value).abs(),
        flux_rel: ((f.flux_lm.value - reference.flux_lm.value) / reference.flux_lm.value).abs(),
        fom_xy: 1.0 / (f.xy_std_error().powi(2) * t),
        fom_d: 1.0 / (f.d.std_error.powi(2) * t),
        fom_flux: 1.0 / (rel_se * rel_se * t),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig(x: f64, se: f64, t: f64) -> Figures {
        let v = |value| Value {
            value,
            std_error: se,
        };
        Figures {
            x: v(x),
            y: v(0.3),
            d: v(0.1),
            flux_lm: Value {
                value: 2.0,
                std_error: se,
            },
            photons: 1,
            wall_s: t,
            warnings: vec![],
        }
    }

    #[test]
    fn errors_and_fom() {
        let e = errors(&fig(0.33, 0.01, 2.0), &fig(0.30, 0.0, 1.0));
        assert!((e.xy - 0.03).abs() < 1e-12 && e.d == 0.0);
        // se_xy^2 = 2e-4, t = 2 -> 2500
        assert!((e.fom_xy - 2500.0).abs() < 1e-6);
        assert!((e.fom_flux - 1.0 / (0.005f64.powi(2) * 2.0)).abs() < 1e-3);
    }
}
