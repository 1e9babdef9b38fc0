//! The white-point optimum: golden-section search over the design parameter on common random
//! numbers, photon counts raised as the bracket closes in, and a confidence interval from
//! independent searches with different seeds.
//!
//! Per seed: (1) a coarse scan at a quarter of the photons brackets the minimum (golden
//! section assumes one minimum in its bracket; the scan makes that safe); (2) golden-section
//! search inside the bracket, the photon count doubling each time the bracket shrinks
//! fourfold (up to `max_refine` times the base count), both interior points re-evaluated when
//! the count changes so that every comparison is on the same random numbers. The optimum is
//! the mean over seeds with a Student-t 95 % interval; it is then traced once more at the
//! finest photon count to report its colour (CCT, Duv, Ra).

use super::point::{design_point, DesignPoint};
use super::range::VaryRange;
use super::sweep::{prepare_one, trace_value};
use super::target::Target;
use crate::engine::Workers;
use crate::error::Error;
use indicatif::ProgressBar;
use serde::Serialize;
use std::path::Path;

/// How hard to search.
#[derive(Clone, Debug, Serialize)]
pub struct OptimiseSettings {
    /// Base photon count per evaluation.
    pub photons: u64,
    /// One independent search per seed.
    pub seeds: Vec<u64>,
    /// Points of the coarse bracketing scan.
    pub scan_points: usize,
    /// Stop when the bracket is narrower than this (units of the parameter).
    pub tolerance: f64,
    /// Largest multiple of `photons` used near the optimum.
    pub max_refine: u64,
}

/// One seed's search.
#[derive(Clone, Debug, Serialize)]
pub struct SeedSearch {
    /// Its seed.
    pub seed: u64,
    /// Argument of the minimum found.
    pub value: f64,
    /// Objective at the last evaluation nearest to it.
    pub objective: f64,
    /// Objective evaluations (traced runs).
    pub evaluations: usize,
    /// Photon packets traced in all.
    pub photons_traced: u64,
    /// The coarse scan: (value, objective).
    pub scan: Vec<(f64, f64)>,
}

/// The result written to optimum.json.
#[derive(Clone, Debug, Serialize)]
pub struct Optimum {
    /// The varied parameter and its interval.
    pub vary: VaryRange,
    /// What was minimised.
    pub target: Target,
    /// In words.
    pub objective: &'static str,
    /// Search settings.
    pub settings: OptimiseSettings,
    /// Mean over seeds of the argument of the minimum.
    pub value: f64,
    /// Standard deviation over seeds.
    pub std_dev: f64,
    /// Standard error of the mean.
    pub std_error: f64,
    /// Student-t 95 % confidence interval of the optimum (NaN with one seed).
    pub ci95: [f64; 2],
    /// Per-seed searches.
    pub searches: Vec<SeedSearch>,
    /// The design traced at the optimum (first seed, finest photon count).
    pub at_optimum: DesignPoint,
    /// For `cct=` and `xy=`: whether the best point meets the target to within
    /// `REACHED_UV`, and how far it is (u'v'); `None` for `white`, which is a minimum.
    pub reachable: Option<bool>,
    pub miss_uv: Option<f64>,
}

/// A target counts as reached within this u'v' distance: about the radius of a one-step
/// MacAdam ellipse (ANSI C78.377 quadrangles span some 7 steps).
pub const REACHED_UV: f64 = 0.001;

/// Photons a search of `settings` traces per seed (the scan, the golden steps and their
/// refinement; the widths shrink on a fixed schedule, so this is exact for a minimum inside
/// the scan) plus the final run at the optimum.
pub fn photons_planned(settings: &OptimiseSettings, from: f64, to: f64) -> u64 {
    let mid = 0.5 * (from + to);
    let (.., traced, _) = search(&mut |v, _| (v - mid).powi(2), from, to, settings);
    traced * settings.seeds.len() as u64 + settings.photons * settings.max_refine.max(1)
}

/// Two-sided 95 % Student-t quantile for `dof` degrees of freedom.
pub fn t_quantile_975(dof: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::NAN,
        1..=30 => T[dof - 1],
        _ => 1.96,
    }
}

/// Golden-section search with photon refinement. `f(value, photons)` returns the objective.
/// Returns (argument, objective there, evaluations, photons traced, scan).
pub fn search(
    f: &mut dyn FnMut(f64, u64) -> f64,
    from: f64,
    to: f64,
    s: &OptimiseSettings,
) -> (f64, f64, usize, u64, Vec<(f64, f64)>) {
    let mut evals = 0usize;
    let mut traced = 0u64;
    let mut eval = |v: f64, n: u64| {
        evals += 1;
        traced += n;
        f(v, n)
    };
    let m = s.scan_points.max(3);
    let n_scan = (s.photons / 4).max(1);
    let scan: Vec<(f64, f64)> = (0..m)
        .map(|i| {
            let v = from + (to - from) * i as f64 / (m - 1) as f64;
            (v, eval(v, n_scan))
        })
        .collect();
    let best = (0..m)
        .min_by(|&a, &b| scan[a].1.total_cmp(&scan[b].1))
        .expect("scan points");
    let (mut a, mut b) = (
        scan[best.saturating_sub(1)].0,
        scan[(best + 1).min(m - 1)].0,
    );
    let width0 = b - a;
    let refine = |width: f64| -> u64 {
        let level = ((width0 / width).ln() / 4f64.ln()).floor().max(0.0) as u32;
        s.photons * 2u64.pow(level.min(16)).min(s.max_refine.max(1))
    };
    let inv_phi = crate::colour::golden::INV_PHI;
    let mut n = refine(b - a);
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut fc, mut fd) = (eval(c, n), eval(d, n));
    while b - a > s.tolerance {
        let n_new = refine(b - a);
        if n_new != n {
            n = n_new;
            fc = eval(c, n);
            fd = eval(d, n);
        }
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = eval(c, n);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = eval(d, n);
        }
    }
    (0.5 * (a + b), fc.min(fd), evals, traced, scan)
}

/// Find the value of `vary.key` in `[vary.from, vary.to]` that best meets `target`. Both ends
/// are validated (config applied, scene built) before anything is traced.
pub fn optimise(
    config: &Path,
    base: &[String],
    vary: &VaryRange,
    target: Target,
    settings: &OptimiseSettings,
    workers: Workers,
    bar: &ProgressBar,
) -> Result<Optimum, Error> {
    for v in [vary.from, vary.to] {
        prepare_one(config, base, &vary.key, v)?;
    }
    let mut searches = Vec::new();
    for (k, &seed) in settings.seeds.iter().enumerate() {
        bar.set_message(format!("seed {}/{} ({seed})", k + 1, settings.seeds.len()));
        let mut failure: Option<Error> = None;
        let mut f = |v: f64, n: u64| -> f64 {
            let mut ov = base.to_vec();
            ov.push(format!("run.photons={n}"));
            ov.push(format!("run.seed={seed}"));
            match prepare_one(config, &ov, &vary.key, v) {
                Ok(p) => {
                    let r = trace_value(&p.scene, workers.engine, workers.threads, bar);
                    let pt = design_point(v, &p.scene, &r, p.build_s);
                    target.objective(&pt).unwrap_or(f64::INFINITY)
                }
                Err(e) => {
                    failure.get_or_insert(e);
                    f64::INFINITY
                }
            }
        };
        let (value, objective, evaluations, photons_traced, scan) =
            search(&mut f, vary.from, vary.to, settings);
        if let Some(e) = failure {
            return Err(e);
        }
        searches.push(SeedSearch {
            seed,
            value,
            objective,
            evaluations,
            photons_traced,
            scan,
        });
    }
    let n = searches.len() as f64;
    let mean = searches.iter().map(|s| s.value).sum::<f64>() / n;
    let std_dev = if searches.len() > 1 {
        (searches
            .iter()
            .map(|s| (s.value - mean).powi(2))
            .sum::<f64>()
            / (n - 1.0))
            .sqrt()
    } else {
        f64::NAN
    };
    let std_error = std_dev / n.sqrt();
    let half = t_quantile_975(searches.len() - 1) * std_error;
    let mut ov = base.to_vec();
    ov.push(format!(
        "run.photons={}",
        settings.photons * settings.max_refine.max(1)
    ));
    ov.push(format!("run.seed={}", settings.seeds[0]));
    let p = prepare_one(config, &ov, &vary.key, mean)?;
    bar.set_message("at the optimum");
    let r = trace_value(&p.scene, workers.engine, workers.threads, bar);
    let at_optimum = design_point(mean, &p.scene, &r, p.build_s);
    let objective_at = target
        .uv_prime()
        .and_then(|_| target.objective(&at_optimum));
    Ok(Optimum {
        vary: vary.clone(),
        target,
        objective: target.objective_name(),
        settings: settings.clone(),
        value: mean,
        std_dev,
        std_error,
        ci95: [mean - half, mean + half],
        searches,
        reachable: objective_at.map(|o| o <= REACHED_UV),
        miss_uv: objective_at,
        at_optimum,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_minimum_of_a_noisy_free_bowl_and_refines_photons() {
        let s = OptimiseSettings {
            photons: 1000,
            seeds: vec![1],
            scan_points: 9,
            tolerance: 1e-4,
            max_refine: 4,
        };
        let mut counts = Vec::new();
        let mut f = |v: f64, n: u64| {
            counts.push(n);
            (v - 0.123).powi(2)
        };
        let (v, obj, evals, traced, scan) = search(&mut f, 0.0, 0.3, &s);
        assert!((v - 0.123).abs() < 1e-4, "{v}");
        assert!(obj < 1e-8);
        assert_eq!(scan.len(), 9);
        assert_eq!(counts[0], 250, "scan at a quarter of the photons");
        assert_eq!(
            *counts.last().unwrap(),
            4000,
            "refined to max_refine x photons"
        );
        assert_eq!(evals, counts.len());
        assert_eq!(traced, counts.iter().sum::<u64>());
    }

    #[test]
    fn t_quantiles() {
        assert_eq!(t_quantile_975(4), 2.776);
        assert!(t_quantile_975(0).is_nan());
        assert_eq!(t_quantile_975(100), 1.96);
    }
}
