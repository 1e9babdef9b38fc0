//! One rung of one method over its independent seeds: the root-mean-square error against
//! the reference (what a user of that method sees at that cost: noise and bias together),
//! the seeds' own spread sigma (sample standard deviation), and the figures of merit
//! FOM = 1 / (sigma^2 t) from that spread and the mean wall time t.

use super::{Cell, Figures, Phase};
use serde::Serialize;

/// A method's rung, over its seeds.
#[derive(Clone, Debug, Serialize)]
pub struct Rung {
    pub method: String,
    /// The spectral method's label (the chart's colour).
    pub spectral: String,
    pub phase: Phase,
    pub bins: usize,
    pub photons: u64,
    pub seeds: usize,
    /// Mean wall time of one run, s.
    pub wall_s: f64,
    /// sqrt(mean over seeds of |xy - xy_ref|^2), and likewise for d and relative flux.
    pub rms_xy: f64,
    pub rms_d: f64,
    pub rms_flux_rel: f64,
    /// Spread over the seeds: sqrt(var x + var y), sd d, sd flux / flux_ref.
    pub sigma_xy: f64,
    pub sigma_d: f64,
    pub sigma_flux_rel: f64,
    /// 1 / (sigma^2 t), 1/s.
    pub fom_xy: f64,
    pub fom_d: f64,
    pub fom_flux: f64,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample variance (n - 1); NaN for fewer than two values.
pub fn sample_variance(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = mean(v);
    v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64
}

/// sqrt(mean of squares).
pub fn rms(v: &[f64]) -> f64 {
    mean(&v.iter().map(|x| x * x).collect::<Vec<_>>()).sqrt()
}

/// The rung of `cells` (one method, one photon count, one cell per seed; not empty).
pub fn rung(cells: &[&Cell], reference: &Figures) -> Rung {
    let c0 = cells[0];
    let col = |f: fn(&Cell) -> f64| cells.iter().map(|c| f(c)).collect::<Vec<f64>>();
    let wall_s = mean(&col(|c| c.figures.wall_s));
    let f_ref = reference.flux_lm.value;
    let var_xy =
        sample_variance(&col(|c| c.figures.x.value)) + sample_variance(&col(|c| c.figures.y.value));
    let var_d = sample_variance(&col(|c| c.figures.d.value));
    let var_flux = sample_variance(&col(|c| c.figures.flux_lm.value)) / (f_ref * f_ref);
    let fom = |var: f64| 1.0 / (var * wall_s);
    Rung {
        method: c0.method.clone(),
        spectral: c0.spectral.clone(),
        phase: c0.phase,
        bins: c0.bins,
        photons: c0.figures.photons,
        seeds: cells.len(),
        wall_s,
        rms_xy: rms(&col(|c| c.errors.xy)),
        rms_d: rms(&col(|c| c.errors.d)),
        rms_flux_rel: rms(&col(|c| c.errors.flux_rel)),
        sigma_xy: var_xy.sqrt(),
        sigma_d: var_d.sqrt(),
        sigma_flux_rel: var_flux.sqrt(),
        fom_xy: fom(var_xy),
        fom_d: fom(var_d),
        fom_flux: fom(var_flux),
    }
}

/// Every (method, photon count) of `cells` as a rung, in first-seen order.
pub fn rungs(cells: &[Cell], reference: &Figures) -> Vec<Rung> {
    let mut keys: Vec<(&str, u64)> = Vec::new();
    for c in cells {
        let k = (c.method.as_str(), c.figures.photons);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.iter()
        .map(|&(m, n)| {
            let of: Vec<&Cell> = (cells.iter())
                .filter(|c| c.method == m && c.figures.photons == n)
                .collect();
            rung(&of, reference)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{errors, method::spectral, Value};

    fn cell(x: f64, y: f64, d: f64, flux: f64, wall_s: f64, reference: &Figures) -> Cell {
        let v = |value| Value {
            value,
            std_error: 0.01,
        };
        let figures = Figures {
            x: v(x),
            y: v(y),
            d: v(d),
            flux_lm: v(flux),
            photons: 1000,
            wall_s,
            warnings: vec![],
        };
        let s = spectral("poly").unwrap();
        Cell {
            method: "poly-hg-16".into(),
            spectral: s.label.into(),
            estimator: s.estimator,
            phase: Phase::Config,
            bins: 16,
            rung: 0,
            seed: 1,
            errors: errors(&figures, reference),
            figures,
        }
    }

    #[test]
    fn rms_spread_and_fom_of_known_values() {
        let v = |value| Value {
            value,
            std_error: 0.0,
        };
        let reference = Figures {
            x: v(0.30),
            y: v(0.30),
            d: v(0.0),
            flux_lm: v(10.0),
            photons: 1,
            wall_s: 1.0,
            warnings: vec![],
        };
        // x errors +0.01, -0.01, +0.03 (y exact); d 0.1, 0.2, 0.3; flux 9, 10, 11
        let cs = [
            cell(0.31, 0.30, 0.1, 9.0, 1.0, &reference),
            cell(0.29, 0.30, 0.2, 10.0, 2.0, &reference),
            cell(0.33, 0.30, 0.3, 11.0, 3.0, &reference),
        ];
        let r = rung(&cs.iter().collect::<Vec<_>>(), &reference);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(close(r.wall_s, 2.0));
        // rms of 0.01, 0.01, 0.03 = sqrt(11e-4 / 3)
        assert!(close(r.rms_xy, (11e-4f64 / 3.0).sqrt()));
        assert!(close(r.rms_d, (0.14f64 / 3.0).sqrt()));
        assert!(close(r.rms_flux_rel, (0.02f64 / 3.0).sqrt()));
        // sample variance of x: mean 0.31, squares 0, 4e-4, 4e-4 over 2 = 4e-4
        assert!(close(r.sigma_xy, 0.02));
        assert!(close(r.fom_xy, 1.0 / (4e-4 * 2.0)));
        assert!(close(r.sigma_d, 0.1));
        assert!(close(r.fom_d, 1.0 / (0.01 * 2.0)));
        assert!(close(r.sigma_flux_rel, 0.1));
        assert!(close(r.fom_flux, 1.0 / (0.01 * 2.0)));
        assert_eq!(r.seeds, 3);
        assert!(sample_variance(&[1.0]).is_nan());
    }
}
