//! What the study measures of one run: each of the scene's figures (`figure::select`), every
//! component with its jackknife standard error over the tally's batch groups
//! (`FigureGroups::derived`); the wall time; the run's warning codes.

use super::figure::{FigureSpec, Quantity};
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

/// One figure of one run: its key and its components (x, y of a chromaticity; else one).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Measured {
    pub key: String,
    pub components: Vec<Value>,
}

/// The study's figures of one run, in the order of the plan's figures.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Figures {
    pub values: Vec<Measured>,
    pub photons: u64,
    pub wall_s: f64,
    pub warnings: Vec<String>,
}

impl Figures {
    /// Whether these are the figures `specs` name, in their order.
    pub fn matches(&self, specs: &[FigureSpec]) -> bool {
        self.values.len() == specs.len()
            && self.values.iter().zip(specs).all(|(v, s)| v.key == s.key)
    }
}

/// Measure figure `spec` of a finished run (`central`: the report's colour zone, if any).
fn measure_one(
    spec: &FigureSpec,
    scene: &Scene,
    r: &RunResult,
    central: Option<&crate::report::summary::ZoneColour>,
    config: &Path,
) -> Result<Vec<Value>, Error> {
    let v = |value, std_error| Value { value, std_error };
    let zone = || {
        central.ok_or_else(|| {
            Error::input(format!(
                "{}: figure '{}' needs a [colour] central zone",
                config.display(),
                spec.key
            ))
        })
    };
    let derived = |name: &str, q: &dyn Fn([f64; 4]) -> Option<f64>| -> Result<Value, Error> {
        let f = scene
            .figures
            .index(name)
            .ok_or_else(|| Error::runtime(format!("no '{name}' figure")))?;
        let (value, se) = r
            .tally
            .figures
            .derived(f, q)
            .unwrap_or((f64::NAN, f64::NAN));
        Ok(v(value, se))
    };
    Ok(match &spec.quantity {
        Quantity::CentralXy => {
            let c = zone()?;
            vec![v(c.xy[0], c.xy_std_error[0]), v(c.xy[1], c.xy_std_error[1])]
        }
        Quantity::CentralD => {
            let c = zone()?;
            vec![v(c.d, c.d_std_error)]
        }
        Quantity::LuminousFlux => vec![derived("escaped", &|t| Some(KM_LM_PER_W * t[2]))?],
        Quantity::PowerFraction { figure } => {
            let p = scene.total_power_w;
            vec![derived(figure, &|t| Some(t[0] / p))?]
        }
        Quantity::Chromaticity { figure } => {
            // x = X / (X + Y + Z), y = Y / (X + Y + Z); undefined where no light arrived
            let xy = |c: usize| {
                move |t: [f64; 4]| (t[1] + t[2] + t[3] > 0.0).then(|| t[c] / (t[1] + t[2] + t[3]))
            };
            vec![derived(figure, &xy(1))?, derived(figure, &xy(2))?]
        }
    })
}

/// Measure a finished run's `specs`.
pub fn measure(
    scene: &Scene,
    r: &RunResult,
    config: &Path,
    specs: &[FigureSpec],
) -> Result<Figures, Error> {
    let s = crate::report::summarise(scene, r, config);
    let values = (specs.iter())
        .map(|spec| {
            Ok(Measured {
                key: spec.key.clone(),
                components: measure_one(spec, scene, r, s.colour.central.as_ref(), config)?,
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    Ok(Figures {
        values,
        photons: r.tally.photons,
        wall_s: r.wall_s,
        warnings: s.warnings.iter().map(|w| w.code.to_string()).collect(),
    })
}

/// The scale a figure's errors are divided by: the reference's value where the figure is
/// taken relative to it, else 1.
pub fn scale(spec: &FigureSpec, reference: &Measured) -> f64 {
    if spec.relative() {
        reference.components[0].value.abs()
    } else {
        1.0
    }
}

/// Errors of a run against the reference and its figures of merit, per figure.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Errors {
    /// |v - v_ref| (Euclidean over the components: in the chromaticity plane for xy),
    /// over the reference's value for a relative figure.
    pub error: Vec<f64>,
    /// 1 / (se^2 t), se^2 the sum of the components' squared standard errors (relative
    /// where the figure is), 1/s.
    pub fom: Vec<f64>,
}

pub fn errors(f: &Figures, reference: &Figures, specs: &[FigureSpec]) -> Errors {
    let t = f.wall_s.max(1e-9);
    let (mut error, mut fom) = (Vec::new(), Vec::new());
    for ((m, r), spec) in f.values.iter().zip(&reference.values).zip(specs) {
        let k = scale(spec, r);
        let pairs = m.components.iter().zip(&r.components);
        let d2: f64 = pairs.map(|(a, b)| (a.value - b.value).powi(2)).sum();
        let se2: f64 = m.components.iter().map(|a| a.std_error.powi(2)).sum();
        error.push(d2.sqrt() / k);
        fom.push(k * k / (se2 * t));
    }
    Errors { error, fom }
}

#[cfg(test)]
pub mod tests {
    use super::*;
    use crate::study::figure::{FigureSpec, Quantity};

    /// The LED's three figures.
    pub fn led_specs() -> Vec<FigureSpec> {
        let spec = |key: &str, quantity| FigureSpec {
            key: key.into(),
            title: key.into(),
            quantity,
        };
        vec![
            spec("xy", Quantity::CentralXy),
            spec("d", Quantity::CentralD),
            spec("flux", Quantity::LuminousFlux),
        ]
    }

    /// LED-like figures: xy = (x, y), d, flux, every standard error `se`.
    pub fn led_figures(x: f64, y: f64, d: f64, flux: f64, se: f64, wall_s: f64) -> Figures {
        let v = |value| Value {
            value,
            std_error: se,
        };
        let m = |key: &str, components| Measured {
            key: key.into(),
            components,
        };
        Figures {
            values: vec![
                m("xy", vec![v(x), v(y)]),
                m("d", vec![v(d)]),
                m("flux", vec![v(flux)]),
            ],
            photons: 1000,
            wall_s,
            warnings: vec![],
        }
    }

    #[test]
    fn errors_and_fom() {
        let specs = led_specs();
        let e = errors(
            &led_figures(0.33, 0.3, 0.1, 2.0, 0.01, 2.0),
            &led_figures(0.30, 0.3, 0.1, 2.0, 0.0, 1.0),
            &specs,
        );
        assert!((e.error[0] - 0.03).abs() < 1e-12 && e.error[1] == 0.0);
        // se_xy^2 = 2e-4, t = 2 -> 2500
        assert!((e.fom[0] - 2500.0).abs() < 1e-6);
        // relative flux: se 0.01 of 2.0 = 0.005
        assert!((e.fom[2] - 1.0 / (0.005f64.powi(2) * 2.0)).abs() < 1e-3);
        assert!(led_figures(0.3, 0.3, 0.1, 2.0, 0.0, 1.0).matches(&specs));
        assert!(!led_figures(0.3, 0.3, 0.1, 2.0, 0.0, 1.0).matches(&specs[..2]));
    }

    #[test]
    fn slab_fractions_are_absolute() {
        let spec = FigureSpec {
            key: "Rd".into(),
            title: "Rd".into(),
            quantity: Quantity::PowerFraction {
                figure: "reflect.diffuse".into(),
            },
        };
        let one = |value, std_error, wall_s| Figures {
            values: vec![Measured {
                key: "Rd".into(),
                components: vec![Value { value, std_error }],
            }],
            photons: 1,
            wall_s,
            warnings: vec![],
        };
        // Rd 0.0990 +- 0.0005 in 0.5 s against 0.09739: error 0.00161, FOM 1 / (2.5e-7 * 0.5)
        let e = errors(&one(0.0990, 5e-4, 0.5), &one(0.09739, 0.0, 1.0), &[spec]);
        assert!((e.error[0] - 0.00161).abs() < 1e-12);
        assert!((e.fom[0] / 8.0e6 - 1.0).abs() < 1e-9);
    }
}
