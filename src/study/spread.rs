//! One rung of one method over its independent seeds: the root-mean-square error against
//! the reference (what a user of that method sees at that cost: noise and bias together),
//! the seeds' own spread sigma (sample standard deviation), and the figures of merit
//! FOM = 1 / (sigma^2 t) from that spread and the mean wall time t.

use super::figure::FigureSpec;
use super::measure::scale;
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
    /// Per figure: sqrt(mean over seeds of the squared error against the reference).
    pub rms: Vec<f64>,
    /// Per figure: the spread over the seeds, sqrt of the sum of the components' sample
    /// variances (sqrt(var x + var y) for xy), over the reference's value where relative.
    pub sigma: Vec<f64>,
    /// Per figure: 1 / (sigma^2 t), 1/s.
    pub fom: Vec<f64>,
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
pub fn rung(cells: &[&Cell], reference: &Figures, specs: &[FigureSpec]) -> Rung {
    let c0 = cells[0];
    let wall_s = mean(&cells.iter().map(|c| c.figures.wall_s).collect::<Vec<_>>());
    let (mut rms_of, mut sigma, mut fom) = (Vec::new(), Vec::new(), Vec::new());
    for (i, spec) in specs.iter().enumerate() {
        let k = scale(spec, &reference.values[i]);
        let var: f64 = (0..reference.values[i].components.len())
            .map(|c| {
                let v: Vec<f64> = (cells.iter())
                    .map(|cell| cell.figures.values[i].components[c].value)
                    .collect();
                sample_variance(&v)
            })
            .sum::<f64>()
            / (k * k);
        rms_of.push(rms(&cells
            .iter()
            .map(|c| c.errors.error[i])
            .collect::<Vec<_>>()));
        sigma.push(var.sqrt());
        fom.push(1.0 / (var * wall_s));
    }
    Rung {
        method: c0.method.clone(),
        spectral: c0.spectral.clone(),
        phase: c0.phase,
        bins: c0.bins,
        photons: c0.figures.photons,
        seeds: cells.len(),
        wall_s,
        rms: rms_of,
        sigma,
        fom,
    }
}

/// Every (method, photon count) of `cells` as a rung, in first-seen order.
pub fn rungs(cells: &[Cell], reference: &Figures, specs: &[FigureSpec]) -> Vec<Rung> {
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
            rung(&of, reference, specs)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::measure::tests::{led_figures, led_specs};
    use crate::study::{errors, method::spectral};

    fn cell(x: f64, d: f64, flux: f64, wall_s: f64, reference: &Figures) -> Cell {
        let figures = led_figures(x, 0.30, d, flux, 0.01, wall_s);
        let s = spectral("poly").unwrap();
        Cell {
            method: "poly-hg-16".into(),
            spectral: s.label.into(),
            estimator: s.estimator,
            phase: Phase::Config,
            bins: 16,
            rung: 0,
            seed: 1,
            errors: errors(&figures, reference, &led_specs()),
            figures,
        }
    }

    #[test]
    fn rms_spread_and_fom_of_known_values() {
        let reference = led_figures(0.30, 0.30, 0.0, 10.0, 0.0, 1.0);
        // x errors +0.01, -0.01, +0.03 (y exact); d 0.1, 0.2, 0.3; flux 9, 10, 11
        let cs = [
            cell(0.31, 0.1, 9.0, 1.0, &reference),
            cell(0.29, 0.2, 10.0, 2.0, &reference),
            cell(0.33, 0.3, 11.0, 3.0, &reference),
        ];
        let r = rung(&cs.iter().collect::<Vec<_>>(), &reference, &led_specs());
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(close(r.wall_s, 2.0));
        // rms of 0.01, 0.01, 0.03 = sqrt(11e-4 / 3)
        assert!(close(r.rms[0], (11e-4f64 / 3.0).sqrt()));
        assert!(close(r.rms[1], (0.14f64 / 3.0).sqrt()));
        assert!(close(r.rms[2], (0.02f64 / 3.0).sqrt()));
        // sample variance of x: mean 0.31, squares 0, 4e-4, 4e-4 over 2 = 4e-4
        assert!(close(r.sigma[0], 0.02));
        assert!(close(r.fom[0], 1.0 / (4e-4 * 2.0)));
        assert!(close(r.sigma[1], 0.1));
        assert!(close(r.fom[1], 1.0 / (0.01 * 2.0)));
        assert!(close(r.sigma[2], 0.1));
        assert!(close(r.fom[2], 1.0 / (0.01 * 2.0)));
        assert_eq!(r.seeds, 3);
        assert!(sample_variance(&[1.0]).is_nan());
    }
}
