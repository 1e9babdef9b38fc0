//! A grain population on the scene's spectral grid: per bin, the mean cross sections per
//! grain, the asymmetry and (optionally) the tabulated phase function; independent of the
//! loading, so one computation serves every volume fraction (see `cache`).
//!
//! Per bin k (centre lambda_k, vacuum): relative index m_k = (n_p + i k_k) / n_host and size
//! parameter x = pi d n_host / lambda_k. Monodisperse grains take the series directly; a
//! log-normal is averaged over size by `scatrs::ensemble` (adaptive Gauss-Kronrod panels in
//! ln r, to relative tolerance [`SIZE_RTOL`] in the cross sections and g), with the phase
//! function averaged as <C_sca p> / <C_sca>. The coefficients at volume fraction c are
//! `mu_s = c <C_sca> / <V>`, `mu_a = c <C_abs> / <V>`.

use super::distribution::SizeDistribution;
use super::phase_table::{cos_grid_for, PhaseTableSet};
use super::sphere::check;
use super::MieError;
use num_complex::Complex64;
use scatrs::mie::{AngularTable, Mie, MieOptions, Normalization, PhaseBuffers};
use std::f64::consts::PI;
use std::sync::Arc;

/// Relative tolerance of the size integration of a log-normal: 0.1 % in mu_s is below the
/// Monte Carlo noise of the colour figures, and 1e-4 costs 16 times as much (18 s instead of
/// 1.1 s for the LED's 64 bins with d50 = 15 um, span 0.8).
pub const SIZE_RTOL: f64 = 1e-3;

/// What the grain optics depend on: the cache key is made of exactly these.
#[derive(Clone, Debug, PartialEq)]
pub struct GrainSpec {
    pub distribution: SizeDistribution,
    /// Real index of the grain material.
    pub n_particle: f64,
    /// Imaginary index k of the grain material per bin (alpha = 4 pi k / lambda).
    pub k_particle: Vec<f64>,
    /// Index of the (non-absorbing, for the series) host.
    pub n_host: f64,
    /// Bin centres, nm (vacuum).
    pub lambda_nm: Vec<f64>,
    /// Build the phase tables too (not needed for Henyey-Greenstein).
    pub phase_tables: bool,
}

impl GrainSpec {
    /// Relative index of bin `k`.
    pub fn m(&self, k: usize) -> Complex64 {
        Complex64::new(self.n_particle, self.k_particle[k]) / self.n_host
    }

    /// Size parameter of diameter `d_um` at bin `k`.
    pub fn x(&self, d_um: f64, k: usize) -> f64 {
        PI * d_um * 1e3 * self.n_host / self.lambda_nm[k]
    }

    /// Bits of every input, for the cache.
    pub fn key(&self) -> Vec<u64> {
        let mut k = vec![GRID_VERSION, self.phase_tables as u64];
        k.extend(self.distribution.key_bits());
        k.push(self.n_particle.to_bits());
        k.push(self.n_host.to_bits());
        k.extend(self.lambda_nm.iter().map(|v| v.to_bits()));
        k.extend(self.k_particle.iter().map(|v| v.to_bits()));
        k
    }
}

/// Changes whenever the angle grid or the quadrature changes, so stale keys cannot match.
const GRID_VERSION: u64 = 1;

/// Grain optics per bin.
#[derive(Clone, Debug)]
pub struct GrainOptics {
    pub spec: GrainSpec,
    /// Size parameter of the median grain per bin.
    pub x_median: Vec<f64>,
    /// Mean scattering and absorption cross sections per grain, mm^2.
    pub c_sca_mm2: Vec<f64>,
    pub c_abs_mm2: Vec<f64>,
    /// Efficiencies relative to the mean geometric cross section <pi d^2 / 4>.
    pub q_sca: Vec<f64>,
    pub q_abs: Vec<f64>,
    /// Asymmetry <C_sca g> / <C_sca> per bin.
    pub g: Vec<f64>,
    /// Number-mean grain volume, mm^3.
    pub mean_volume_mm3: f64,
    /// Per-bin phase tables (when asked for).
    pub phase: Option<Arc<PhaseTableSet>>,
    /// Wall time of the computation, s.
    pub build_s: f64,
}

impl GrainOptics {
    /// (mu_s, mu_a) per bin in 1/mm at volume fraction `c` (independent scattering).
    pub fn coefficients_per_mm(&self, volume_fraction: f64) -> (Vec<f64>, Vec<f64>) {
        let n = volume_fraction / self.mean_volume_mm3;
        (
            self.c_sca_mm2.iter().map(|c| n * c).collect(),
            self.c_abs_mm2.iter().map(|c| n * c).collect(),
        )
    }
}

/// Compute the grain optics of `spec` (uncached; see [`super::cache::grain_optics`]).
pub fn build(spec: &GrainSpec) -> Result<GrainOptics, MieError> {
    let start = std::time::Instant::now();
    let bins = spec.lambda_nm.len();
    if bins == 0 || spec.k_particle.len() != bins {
        return Err(MieError::new(format!(
            "grain optics need one imaginary index per bin: {} for {bins} bins",
            spec.k_particle.len()
        )));
    }
    if !(spec.n_host.is_finite() && spec.n_host >= 1.0) {
        return Err(MieError::new(format!(
            "host index n = {}: must be >= 1 (the series assumes a transparent host)",
            spec.n_host
        )));
    }
    if let Some((k, v)) = spec
        .k_particle
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
    {
        return Err(MieError::new(format!(
            "grain extinction index k = {v} at {:.1} nm: must be >= 0 (absorbing or clear)",
            spec.lambda_nm[k]
        )));
    }
    let d = spec.distribution;
    let cos = spec.phase_tables.then(|| {
        let x_of = |d_um: f64| (0..bins).map(|k| spec.x(d_um, k)).fold(0.0, f64::max);
        cos_grid_for(
            x_of(d.resolved_max_diameter_um()),
            x_of(d.median_diameter_um()),
        )
    });
    let mut out = GrainOptics {
        spec: spec.clone(),
        x_median: (0..bins)
            .map(|k| spec.x(d.median_diameter_um(), k))
            .collect(),
        c_sca_mm2: vec![0.0; bins],
        c_abs_mm2: vec![0.0; bins],
        q_sca: vec![0.0; bins],
        q_abs: vec![0.0; bins],
        g: vec![0.0; bins],
        mean_volume_mm3: d.mean_volume_mm3(),
        phase: None,
        build_s: 0.0,
    };
    let mut rows = Vec::new();
    match d {
        SizeDistribution::Monodisperse { diameter_um } => {
            let area = PI / 4.0 * (diameter_um * 1e-3).powi(2);
            let mut mie = Mie::<f64>::new();
            let opts = MieOptions::new();
            // pi_n, tau_n at the grid's cosines once, for the largest sphere's terms
            let table = match &cos {
                Some(c) => {
                    let n_max = (0..bins)
                        .map(|k| scatrs::mie::n_terms(spec.x(diameter_um, k), spec.m(k), &opts))
                        .try_fold(0usize, |a, n| n.map(|n| a.max(n)))
                        .map_err(|e| MieError::from_series(e, spec.x(diameter_um, 0), spec.m(0)))?;
                    Some(
                        AngularTable::new(c, n_max)
                            .map_err(|e| MieError::new(format!("angle table: {e}")))?,
                    )
                }
                None => None,
            };
            let n_cos = cos.as_ref().map_or(0, Vec::len);
            let (mut f11, mut f12, mut f33, mut f34) = (
                vec![0.0; n_cos],
                vec![0.0; n_cos],
                vec![0.0; n_cos],
                vec![0.0; n_cos],
            );
            for k in 0..bins {
                let (x, m) = (spec.x(diameter_um, k), spec.m(k));
                check(x, m)?;
                let sol = mie
                    .compute(x, m, &opts)
                    .map_err(|e| MieError::from_series(e, x, m))?;
                let q = sol.efficiencies();
                out.q_sca[k] = q.q_sca;
                out.q_abs[k] = q.q_abs;
                out.c_sca_mm2[k] = q.q_sca * area;
                out.c_abs_mm2[k] = q.q_abs * area;
                out.g[k] = q.g;
                if let Some(t) = &table {
                    sol.phase_matrix_from_table(
                        t,
                        Normalization::Normalized,
                        PhaseBuffers {
                            f11: &mut f11,
                            f12: &mut f12,
                            f33: &mut f33,
                            f34: &mut f34,
                        },
                    )
                    .map_err(|e| MieError::from_series(e, x, m))?;
                    rows.push(f11.clone());
                }
            }
        }
        SizeDistribution::LogNormal {
            median_diameter_um,
            geometric_std,
        } => {
            let dist = scatrs::ensemble::SizeDistribution::LogNormal {
                median_radius: median_diameter_um * 0.5e-3,
                width: geometric_std,
            };
            // wavelengths in the host, mm, and relative indices: x = 2 pi r n_host / lambda
            let lambda_host: Vec<f64> = spec
                .lambda_nm
                .iter()
                .map(|l| l * 1e-6 / spec.n_host)
                .collect();
            let m: Vec<Complex64> = (0..bins).map(|k| spec.m(k)).collect();
            let opts = scatrs::ensemble::EnsembleOptions::new().with_rtol(SIZE_RTOL);
            let res = scatrs::ensemble::compute(&dist, &lambda_host, &m, &opts).map_err(|e| {
                MieError::new(format!(
                    "size average over the log-normal (d_g = {median_diameter_um} um, \
                     sigma_g = {geometric_std}): {e}"
                ))
            })?;
            let area = PI / 4.0 * d.moment_um(2.0) * 1e-6;
            out.mean_volume_mm3 = res
                .first()
                .map_or(out.mean_volume_mm3, |r| r.values.mean_volume);
            for (k, r) in res.iter().enumerate() {
                let v = &r.values;
                out.c_sca_mm2[k] = v.c_sca;
                out.c_abs_mm2[k] = v.c_abs;
                out.q_sca[k] = v.c_sca / area;
                out.q_abs[k] = v.c_abs / area;
                out.g[k] = v.g;
            }
            if let Some(c) = &cos {
                rows = lognormal_phase_rows(spec, c)?;
            }
        }
    }
    if let Some(c) = cos {
        out.phase = Some(Arc::new(PhaseTableSet::from_values(c, &rows)?));
    }
    out.build_s = start.elapsed().as_secs_f64();
    Ok(out)
}

/// Size nodes of the phase-function average of a log-normal (see `lognormal_phase_rows`).
pub const PHASE_SIZE_NODES: usize = 48;

/// The size-averaged phase function <C_sca p> / <C_sca> of a log-normal at the cosines `cos`,
/// per bin, by a fixed trapezoid over ln d: PHASE_SIZE_NODES nodes across +-3.5 standard
/// deviations of the area-weighted distribution (median d_g exp(2 ln^2 sigma_g)), each
/// weighted by exp(-t^2/2) Q_sca. The adaptive ensemble (cross sections, g) would evaluate
/// the phase function at every one of its hundreds of size nodes; the table needs far less,
/// as the distribution washes out the ripples that need them (the table's mean cosine is
/// checked against the ensemble's g in the tests). Bins run in parallel.
fn lognormal_phase_rows(spec: &GrainSpec, cos: &[f64]) -> Result<Vec<Vec<f64>>, MieError> {
    use rayon::prelude::*;
    let d = spec.distribution;
    let s = d.ln_sigma();
    let centre = d.median_diameter_um() * (2.0 * s * s).exp();
    let nodes: Vec<(f64, f64)> = (0..PHASE_SIZE_NODES)
        .map(|i| {
            let t = -3.5 + 7.0 * i as f64 / (PHASE_SIZE_NODES - 1) as f64;
            (centre * (t * s).exp(), (-0.5 * t * t).exp())
        })
        .collect();
    let d_max = nodes.last().expect("nodes").0;
    let opts = MieOptions::new();
    let bins = spec.lambda_nm.len();
    let n_max = (0..bins)
        .map(|k| scatrs::mie::n_terms(spec.x(d_max, k), spec.m(k), &opts))
        .try_fold(0usize, |a, n| n.map(|n| a.max(n)))
        .map_err(|e| MieError::from_series(e, spec.x(d_max, 0), spec.m(0)))?;
    let table =
        AngularTable::new(cos, n_max).map_err(|e| MieError::new(format!("angle table: {e}")))?;
    (0..bins)
        .into_par_iter()
        .map(|k| {
            let mut mie = Mie::<f64>::new();
            let n = cos.len();
            let mut acc = vec![0.0; n];
            let (mut f11, mut f12, mut f33, mut f34) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            for &(d_um, w) in &nodes {
                let (x, m) = (spec.x(d_um, k), spec.m(k));
                check(x, m)?;
                let sol = mie
                    .compute(x, m, &opts)
                    .map_err(|e| MieError::from_series(e, x, m))?;
                // unnormalised: the phase matrix times Q_sca, the quantity that sums
                sol.phase_matrix_from_table(
                    &table,
                    Normalization::Unnormalized,
                    PhaseBuffers {
                        f11: &mut f11,
                        f12: &mut f12,
                        f33: &mut f33,
                        f34: &mut f34,
                    },
                )
                .map_err(|e| MieError::from_series(e, x, m))?;
                for (a, f) in acc.iter_mut().zip(&f11) {
                    *a += w * f;
                }
            }
            Ok(acc)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mie::sphere::sphere_optics;

    fn led_spec(bins: usize, dist: SizeDistribution, tables: bool) -> GrainSpec {
        let lambda_nm: Vec<f64> = (0..bins)
            .map(|i| 380.0 + (i as f64 + 0.5) * 420.0 / bins as f64)
            .collect();
        // alpha = 34/mm at 455 nm, Gaussian 55 nm FWHM: k = alpha lambda / (4 pi)
        let k_particle = lambda_nm
            .iter()
            .map(|l| {
                let s = 55.0 / (8.0 * 2f64.ln()).sqrt();
                let alpha = 34.0 * (-0.5 * ((l - 455.0) / s).powi(2)).exp();
                alpha * l * 1e-6 / (4.0 * PI)
            })
            .collect();
        GrainSpec {
            distribution: dist,
            n_particle: 2.0,
            k_particle,
            n_host: 1.5,
            lambda_nm,
            phase_tables: tables,
        }
    }

    #[test]
    fn monodisperse_matches_the_single_sphere() {
        let spec = led_spec(8, SizeDistribution::monodisperse(15.0).unwrap(), true);
        let g = build(&spec).unwrap();
        let area = PI / 4.0 * 0.015f64.powi(2);
        for k in 0..8 {
            let o = sphere_optics(spec.x(15.0, k), spec.m(k)).unwrap();
            assert_eq!(g.q_sca[k], o.q_sca);
            assert!((g.c_abs_mm2[k] - o.q_abs * area).abs() <= 1e-15 * area);
            let t = g.phase.as_ref().unwrap().table(k);
            assert!(
                (t.mean_cos() - o.g).abs() < 1e-3,
                "bin {k}: {} vs {}",
                t.mean_cos(),
                o.g
            );
        }
        // 12 % by volume: mu_t = c Q_ext (pi d^2/4) / (pi d^3/6) = 1.5 c Q_ext / d ~ 24/mm
        let (s, a) = g.coefficients_per_mm(0.12);
        for k in 0..8 {
            let q_ext = g.q_sca[k] + g.q_abs[k];
            let mu_t = 1.5 * 0.12 * q_ext / 0.015;
            assert!(((s[k] + a[k]) / mu_t - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn lognormal_matches_independent_quadrature() {
        // <C_sca>, <C_abs> per grain volume and g of a log-normal, by scatrs' adaptive
        // integration, against a trapezoid over ln d (+-8 sigma, 4001 single-sphere
        // evaluations: the Gaussian weight is smooth, so the trapezoid converges
        // geometrically and resolves the ripple of Q in x at x ~ 35). Tolerance 2e-3: the
        // ensemble's rtol is 1e-3 (SIZE_RTOL), with narrow resonances below the trapezoid's
        // step on top.
        let d = SizeDistribution::lognormal(3.0, 1.1).unwrap();
        let spec = led_spec(3, d, true);
        let ens = build(&spec).unwrap();
        let s = 1.1f64.ln();
        let mut solver = crate::mie::SphereSolver::new();
        for k in 0..3 {
            let (mut w_sum, mut v, mut cs, mut ca, mut csg) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for i in -2000..=2000 {
                let t = i as f64 * 8.0 / 2000.0;
                let w = (-0.5 * t * t).exp();
                let dm = 3.0e-3 * (t * s).exp(); // mm
                let o = solver.optics(spec.x(dm * 1e3, k), spec.m(k)).unwrap();
                let area = PI / 4.0 * dm * dm;
                w_sum += w;
                v += w * PI / 6.0 * dm.powi(3);
                cs += w * o.q_sca * area;
                ca += w * o.q_abs * area;
                csg += w * o.q_sca * area * o.g;
            }
            let (mu_s, mu_a, g) = (cs / v, ca / v, csg / cs);
            let (es, ea) = ens.coefficients_per_mm(1.0);
            println!(
                "bin {k}: mu_s/c {:.6} vs {mu_s:.6}, mu_a/c {:.6} vs {mu_a:.6}, g {:.6} vs {g:.6}",
                es[k], ea[k], ens.g[k]
            );
            assert!((es[k] / mu_s - 1.0).abs() < 2e-3);
            // absorption to 2e-3 of the extinction: the integration's tolerance is relative to
            // the cross sections it refines, and mu_a is 1e-9 of mu_s in the yellow
            assert!((ea[k] - mu_a).abs() < 2e-3 * (mu_s + mu_a));
            assert!((ens.g[k] - g).abs() < 2e-3);
            let t = ens.phase.as_ref().unwrap().table(k);
            // the table's fixed 48-node size average against the adaptive g: the sharp
            // resonances of clear spheres at x ~ 35 alias on 48 nodes, a few 1e-3 in <cos>
            assert!(
                (t.mean_cos() - g).abs() < 5e-3,
                "table <cos> {} vs g {g}",
                t.mean_cos()
            );
            let rel_v = v / w_sum / d.mean_volume_mm3() - 1.0;
            assert!(rel_v.abs() < 1e-9, "mean volume: {rel_v:e}");
        }
    }

    #[test]
    fn refuses_inconsistent_specs() {
        let mut spec = led_spec(4, SizeDistribution::monodisperse(15.0).unwrap(), false);
        spec.k_particle.pop();
        assert!(build(&spec)
            .unwrap_err()
            .0
            .contains("one imaginary index per bin"));
        let mut spec = led_spec(4, SizeDistribution::monodisperse(15.0).unwrap(), false);
        spec.k_particle[1] = -1e-3;
        assert!(build(&spec).unwrap_err().0.contains("k = -0.001"));
    }

    /// Speed target: LED's tables (64 bins, 15 um grains) in under 1 s on one core.
    /// A timing, so ignored by default: `cargo test --release -- --ignored led_tables`.
    #[test]
    #[ignore]
    fn led_tables_build_in_under_a_second() {
        let spec = led_spec(64, SizeDistribution::monodisperse(15.0).unwrap(), true);
        let g = build(&spec).unwrap();
        let n = g.phase.as_ref().unwrap().cos_grid().len();
        println!(
            "LED grain tables: 64 bins x {n} angles in {:.3} s",
            g.build_s
        );
        assert!(g.build_s < 1.0);
    }
}
