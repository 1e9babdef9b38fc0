//! The phase function a medium scatters with (docs/model.md, "Phase functions"): one Henyey-Greenstein
//! lobe shared by every bin (grey: the direction does not touch the spectrum), or one
//! tabulated Mie phase function per bin.
//!
//! With per-bin tables a polychromatic packet whose scattered spectrum is q (unit sum)
//! samples its direction from the mixture sum_k q_k p_k(theta) (pick bin k with probability
//! q_k, then theta from p_k) and reweights every bin by p_j(theta) / sum_k q_k p_k(theta):
//! the estimator of each bin is then that of sampling its own p_j, unbiased, and the
//! identity for a grey phase function. The reweighted row sums to 1 up to rounding; that sum
//! is returned so the caller can fold it into the packet weight and book it in the ledger.

use super::phase_hg::HenyeyGreenstein;
use crate::geometry::frame::rotate_by_turns;
use crate::mie::PhaseTableSet;
use crate::rng::BatchRng;
use crate::spectrum::kernels::{find_cumulative, scale, scale_sum, sum_dot};
use glam::DVec3;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub enum PhaseModel {
    /// Henyey-Greenstein with one g for all bins.
    Hg(HenyeyGreenstein),
    /// Henyey-Greenstein with one g per bin (Mie's g_k): sampled like the tables, as a
    /// mixture with per-bin reweighting, but evaluated in closed form.
    HgPerBin(Arc<Vec<HenyeyGreenstein>>),
    /// Tabulated phase functions, one per bin (Mie).
    Table(Arc<PhaseTableSet>),
}

impl PhaseModel {
    /// Isotropic scattering.
    pub fn isotropic() -> Self {
        Self::Hg(HenyeyGreenstein::new(0.0).expect("g = 0 is valid"))
    }

    /// Mean cosine in bin `k`.
    pub fn mean_cos(&self, k: usize) -> f64 {
        match self {
            Self::Hg(hg) => hg.g(),
            Self::HgPerBin(h) => h[k].g(),
            Self::Table(t) => t.mean_cos(k),
        }
    }

    /// A scattered direction for a hero packet: sampled in the hero's bin `bins[0]` as a
    /// monochromatic photon samples its bin, with the density per steradian of that
    /// direction in each lane's bin into `pdf` (one per bin of `bins`; all equal for one
    /// lobe).
    #[inline]
    pub fn sample_direction_for_lanes(
        &self,
        incoming: DVec3,
        bins: &[u16],
        pdf: &mut [f64],
        rng: &mut BatchRng,
    ) -> DVec3 {
        let k = bins[0] as usize;
        match self {
            Self::Hg(hg) => {
                pdf.fill(1.0);
                hg.sample_direction(incoming, rng)
            }
            Self::HgPerBin(h) => {
                let c = h[k].sample_cos(rng.uniform());
                for (p, &b) in pdf.iter_mut().zip(bins) {
                    *p = h[b as usize].pdf(c);
                }
                rotate_by_turns(incoming, c, rng.uniform())
            }
            Self::Table(t) => {
                // the sampled cell gives every lane's density without a search
                let (c, cell) = t.sample_located(k, rng.uniform());
                for (p, &b) in pdf.iter_mut().zip(bins) {
                    *p = t.pdf_located(b as usize, cell);
                }
                rotate_by_turns(incoming, c, rng.uniform())
            }
        }
    }

    /// A scattered direction for a photon of bin `k` (monochromatic estimator).
    #[inline]
    pub fn sample_direction_in_bin(&self, incoming: DVec3, k: usize, rng: &mut BatchRng) -> DVec3 {
        match self {
            Self::Hg(hg) => hg.sample_direction(incoming, rng),
            Self::HgPerBin(h) => h[k].sample_direction(incoming, rng),
            Self::Table(t) => {
                let c = t.sample_cos(k, rng.uniform());
                rotate_by_turns(incoming, c, rng.uniform())
            }
        }
    }

    /// Warms the cache for the next scatter of a photon of bin `k` whose stream is `rng`,
    /// should that be its third draw from now (a free path, the collision's outcome, then
    /// the cosine): a hint, it draws nothing from `rng` and changes no result.
    #[inline]
    pub fn prefetch_next_in_bin(&self, k: usize, rng: &BatchRng) {
        if let Self::Table(t) = self {
            let mut ahead = rng.clone();
            ahead.next_u64();
            ahead.next_u64();
            t.prefetch(k, ahead.uniform());
        }
    }

    /// A scattered direction for a packet with scattered spectrum `row` (unit sum), which is
    /// reweighted by p_j / sum_k q_k p_k and renormalised; returns the direction and the sum
    /// of the reweighted row before renormalisation (the factor for the packet weight: 1 to
    /// rounding). `scratch` holds one value per bin.
    #[inline]
    pub fn sample_direction_for_spectrum(
        &self,
        incoming: DVec3,
        row: &mut [f64],
        scratch: &mut [f64],
        rng: &mut BatchRng,
    ) -> (DVec3, f64) {
        match self {
            Self::Hg(hg) => (hg.sample_direction(incoming, rng), 1.0),
            Self::HgPerBin(h) => {
                let k = pick_bin(row, rng.uniform());
                let c = h[k].sample_cos(rng.uniform());
                let dir = rotate_by_turns(incoming, c, rng.uniform());
                for (p, hg) in scratch.iter_mut().zip(h.iter()) {
                    *p = hg.pdf(c);
                }
                (dir, reweight(row, scratch))
            }
            Self::Table(t) => {
                let k = pick_bin(row, rng.uniform());
                let (c, cell) = t.sample_located(k, rng.uniform());
                let dir = rotate_by_turns(incoming, c, rng.uniform());
                t.pdf_all_located(cell, scratch);
                (dir, reweight(row, scratch))
            }
        }
    }
}

/// The bin k with sum_{j<k} q_j <= u < sum_{j<=k} q_j of a row normalised to 1 (so u is
/// not rescaled by a re-sum; the last non-zero bin if rounding leaves u at the top).
#[inline]
fn pick_bin(row: &[f64], u: f64) -> usize {
    find_cumulative(row, u).unwrap_or_else(|| row.iter().rposition(|&q| q > 0.0).unwrap_or(0))
}

/// q_j <- q_j p_j / sum_k q_k p_k, renormalised; returns the sum before renormalising
/// (relative to the sum of q, which is 1 for a normalised row).
#[inline]
fn reweight(row: &mut [f64], pdf: &[f64]) -> f64 {
    let (total, mix) = sum_dot(row, pdf);
    if mix.is_nan() || mix <= 0.0 || total.is_nan() || total <= 0.0 {
        return 1.0;
    }
    let sum = scale_sum(row, pdf, 1.0 / mix);
    if sum > 0.0 {
        scale(row, 1.0 / sum);
    }
    sum / total
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Two bins with very different lobes (tabulated HG 0.9 and isotropic).
    fn two_bins() -> PhaseModel {
        let cos = crate::mie::phase_table::cos_grid(50.0);
        let hg = HenyeyGreenstein::new(0.9).unwrap();
        let a: Vec<f64> = cos.iter().map(|&c| hg.pdf(c)).collect();
        let b = vec![1.0; cos.len()];
        PhaseModel::Table(Arc::new(PhaseTableSet::from_values(cos, &[a, b]).unwrap()))
    }

    #[test]
    fn lane_densities_reweight_the_hero_lobe_to_each_lane() {
        // sampled in lane 0's bin, lane m weighted by pdf_m / pdf_0: the weighted mean
        // cosine is lane m's own mean cosine (so the densities are the sampled ones)
        let hg = PhaseModel::HgPerBin(Arc::new(vec![
            HenyeyGreenstein::new(0.9).unwrap(),
            HenyeyGreenstein::new(-0.3).unwrap(),
        ]));
        for (t, m) in [two_bins(), hg].into_iter().enumerate() {
            for bins in [[0u16, 1], [1, 0]] {
                let n = 200_000;
                let mut rng = BatchRng::from_seed(13 + t as u64);
                let (mut s, mut ss) = ([0.0; 2], [0.0; 2]);
                let mut pdf = [0.0; 2];
                for _ in 0..n {
                    let d = m.sample_direction_for_lanes(DVec3::Z, &bins, &mut pdf, &mut rng);
                    for j in 0..2 {
                        let v = pdf[j] / pdf[0] * d.z;
                        s[j] += v;
                        ss[j] += v * v;
                    }
                }
                for j in 0..2 {
                    let mean = s[j] / n as f64;
                    let se = ((ss[j] / n as f64 - mean * mean) / n as f64).sqrt();
                    let want = m.mean_cos(bins[j] as usize);
                    println!(
                        "model {t}, lanes {bins:?}, lane {j}: {mean:.4} +- {se:.4} vs {want:.4}"
                    );
                    assert!(
                        (mean - want).abs() < 4.0 * se.max(1e-12),
                        "{mean} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn mixture_reweighting_is_unbiased_per_bin() {
        // E[w_j f(cos)] over the mixture equals E_j[f(cos)]: with f = cos, each bin's
        // weighted mean cosine is its own table's mean cosine, for any q.
        let m = two_bins();
        let PhaseModel::Table(t) = &m else { panic!() };
        let q = [0.3, 0.7];
        let n = 400_000;
        let mut rng = BatchRng::from_seed(11);
        let inc = DVec3::Z;
        let (mut s0, mut s1, mut ss0, mut ss1, mut weight_dev) = (0.0, 0.0, 0.0, 0.0, 0.0f64);
        let mut scratch = [0.0; 2];
        for _ in 0..n {
            let mut row = q;
            let (d, f) = m.sample_direction_for_spectrum(inc, &mut row, &mut scratch, &mut rng);
            weight_dev = weight_dev.max((f - 1.0).abs());
            // unnormalised per-bin factors: row_j * f / q_j
            let (w0, w1) = (row[0] * f / q[0], row[1] * f / q[1]);
            s0 += w0 * d.z;
            s1 += w1 * d.z;
            ss0 += (w0 * d.z).powi(2);
            ss1 += (w1 * d.z).powi(2);
        }
        let nf = n as f64;
        let (m0, m1) = (s0 / nf, s1 / nf);
        let se0 = ((ss0 / nf - m0 * m0) / nf).sqrt();
        let se1 = ((ss1 / nf - m1 * m1) / nf).sqrt();
        println!(
            "bin 0: {m0:.4} +- {se0:.4} vs {:.4}; bin 1: {m1:.4} +- {se1:.4} vs {:.4}",
            t.mean_cos(0),
            t.mean_cos(1)
        );
        assert!((m0 - t.mean_cos(0)).abs() < 4.0 * se0);
        assert!((m1 - t.mean_cos(1)).abs() < 4.0 * se1);
        assert!(
            weight_dev < 1e-12,
            "the reweighted row sums to 1: {weight_dev:e}"
        );
    }

    #[test]
    fn per_bin_hg_reweighting_is_unbiased() {
        let m = PhaseModel::HgPerBin(Arc::new(vec![
            HenyeyGreenstein::new(0.9).unwrap(),
            HenyeyGreenstein::new(-0.3).unwrap(),
        ]));
        let q = [0.6, 0.4];
        let n = 400_000;
        let mut rng = BatchRng::from_seed(12);
        let mut scratch = [0.0; 2];
        let (mut s, mut ss) = ([0.0; 2], [0.0; 2]);
        for _ in 0..n {
            let mut row = q;
            let (d, f) =
                m.sample_direction_for_spectrum(DVec3::Y, &mut row, &mut scratch, &mut rng);
            for j in 0..2 {
                let v = row[j] * f / q[j] * d.y;
                s[j] += v;
                ss[j] += v * v;
            }
        }
        for (j, g) in [0.9, -0.3].into_iter().enumerate() {
            let mean = s[j] / n as f64;
            let se = ((ss[j] / n as f64 - mean * mean) / n as f64).sqrt();
            assert!(
                (mean - g).abs() < 4.0 * se,
                "bin {j}: {mean} +- {se} vs g = {g}"
            );
        }
    }

    #[test]
    fn grey_tables_leave_the_spectrum_alone() {
        let cos = crate::mie::phase_table::cos_grid(20.0);
        let hg = HenyeyGreenstein::new(0.5).unwrap();
        let a: Vec<f64> = cos.iter().map(|&c| hg.pdf(c)).collect();
        let m = PhaseModel::Table(Arc::new(
            PhaseTableSet::from_values(cos, &[a.clone(), a.clone(), a]).unwrap(),
        ));
        let mut rng = BatchRng::from_seed(3);
        let mut scratch = [0.0; 3];
        for _ in 0..1000 {
            let mut row = [0.2, 0.5, 0.3];
            let (_, f) =
                m.sample_direction_for_spectrum(DVec3::X, &mut row, &mut scratch, &mut rng);
            assert!((f - 1.0).abs() < 1e-14);
            for (r, q) in row.iter().zip([0.2, 0.5, 0.3]) {
                assert!((r - q).abs() < 1e-14);
            }
        }
    }

    /// Edges in cos theta of equal probability under `cdf`, by bisection.
    fn equal_probability_edges(cdf: &dyn Fn(f64) -> f64, cells: usize) -> Vec<f64> {
        let mut edges = vec![-1.0];
        for i in 1..cells {
            let target = i as f64 / cells as f64;
            let (mut lo, mut hi) = (-1.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if cdf(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if hi > *edges.last().unwrap() {
                edges.push(hi);
            }
        }
        edges.push(1.0);
        edges
    }

    /// Weighted chi-square tests of the mixture sampler of `m` for a packet of spectrum `q`,
    /// `cdfs[j]` being bin j's CDF of cos theta: per bin, cos theta weighted by that bin's
    /// factor row_j f / q_j against the bin's own density; the same samples weighted for a
    /// flat power spectrum (sum_j row_j f / q_j / bins) against the flat mixture of the
    /// densities; and the azimuth, weighted for bin 0, against uniform. Returns the results.
    fn mixture_chi2(
        m: &PhaseModel,
        q: &[f64],
        cdfs: &[&dyn Fn(f64) -> f64],
        seed: u64,
        reweight: bool,
    ) -> Vec<(String, crate::stats::chi2::Chi2Result)> {
        use crate::stats::chi2::weighted_histogram;
        use crate::stats::chi2::{chi2_test_weighted, histogram_expected_from_cdf};
        let bins = q.len();
        let n = 200_000;
        let tests = bins + 2;
        let mut rng = BatchRng::from_seed(seed);
        let mut scratch = vec![0.0; bins];
        // (cos theta, azimuth, per-bin factor)
        let samples: Vec<(f64, f64, Vec<f64>)> = (0..n)
            .map(|_| {
                let mut row = q.to_vec();
                let (d, f) =
                    m.sample_direction_for_spectrum(DVec3::Z, &mut row, &mut scratch, &mut rng);
                let w = (0..bins)
                    .map(|j| if reweight { row[j] * f / q[j] } else { 1.0 })
                    .collect();
                (d.z, d.y.atan2(d.x).rem_euclid(2.0 * PI), w)
            })
            .collect();
        let mut out = Vec::new();
        for (j, cdf) in cdfs.iter().enumerate() {
            let edges = equal_probability_edges(cdf, 40);
            let h = weighted_histogram(samples.iter().map(|s| (s.0, s.2[j])), &edges);
            let exp = histogram_expected_from_cdf(&edges, cdf, n as f64);
            out.push((
                format!("bin {j}"),
                chi2_test_weighted(&h, &exp, 5.0, 0.01, tests),
            ));
        }
        let flat = |c: f64| cdfs.iter().map(|cdf| cdf(c)).sum::<f64>() / bins as f64;
        let edges = equal_probability_edges(&flat, 40);
        let h = weighted_histogram(
            samples
                .iter()
                .map(|s| (s.0, s.2.iter().sum::<f64>() / bins as f64)),
            &edges,
        );
        let exp = histogram_expected_from_cdf(&edges, flat, n as f64);
        out.push((
            "flat-power mixture".into(),
            chi2_test_weighted(&h, &exp, 5.0, 0.01, tests),
        ));
        let edges: Vec<f64> = (0..=36).map(|i| 2.0 * PI * i as f64 / 36.0).collect();
        let h = weighted_histogram(samples.iter().map(|s| (s.1, s.2[0])), &edges);
        let exp = histogram_expected_from_cdf(&edges, |p| p / (2.0 * PI), n as f64);
        out.push((
            "azimuth, bin 0".into(),
            chi2_test_weighted(&h, &exp, 5.0, 0.01, tests),
        ));
        for (name, r) in &out {
            println!(
                "{name}: chi2 = {:.1}, dof = {}, p = {:.4}",
                r.statistic, r.dof, r.p_value
            );
        }
        out
    }

    /// Three bins: tabulated HG 0.9, isotropic, tabulated HG -0.5.
    fn three_tables() -> (PhaseModel, Vec<HenyeyGreenstein>) {
        let cos = crate::mie::phase_table::cos_grid(50.0);
        let lobes: Vec<HenyeyGreenstein> = [0.9, 0.0, -0.5]
            .into_iter()
            .map(|g| HenyeyGreenstein::new(g).unwrap())
            .collect();
        let rows: Vec<Vec<f64>> = lobes
            .iter()
            .map(|hg| cos.iter().map(|&c| hg.pdf(c)).collect())
            .collect();
        let set = PhaseTableSet::from_values(cos, &rows).unwrap();
        (PhaseModel::Table(Arc::new(set)), lobes)
    }

    #[test]
    fn table_mixture_passes_weighted_chi2_per_bin() {
        let (m, _) = three_tables();
        let PhaseModel::Table(t) = &m else { panic!() };
        let c0 = |c: f64| t.cdf(0, c);
        let c1 = |c: f64| t.cdf(1, c);
        let c2 = |c: f64| t.cdf(2, c);
        for (name, r) in mixture_chi2(&m, &[0.5, 0.3, 0.2], &[&c0, &c1, &c2], 21, true) {
            assert!(r.passed, "{name}\n{}", r.table);
        }
    }

    #[test]
    fn hg_per_bin_mixture_passes_weighted_chi2_per_bin() {
        let lobes: Vec<HenyeyGreenstein> = [0.9, -0.3, 0.4]
            .into_iter()
            .map(|g| HenyeyGreenstein::new(g).unwrap())
            .collect();
        let cdfs: Vec<Box<dyn Fn(f64) -> f64>> = lobes
            .iter()
            .map(|hg| {
                let hg = *hg;
                Box::new(move |c: f64| hg.cdf_cos(c)) as Box<dyn Fn(f64) -> f64>
            })
            .collect();
        let refs: Vec<&dyn Fn(f64) -> f64> = cdfs.iter().map(|b| b.as_ref()).collect();
        let m = PhaseModel::HgPerBin(Arc::new(lobes));
        for (name, r) in mixture_chi2(&m, &[0.6, 0.1, 0.3], &refs, 22, true) {
            assert!(r.passed, "{name}\n{}", r.table);
        }
    }

    #[test]
    fn mixture_without_reweighting_fails_weighted_chi2() {
        // the test's power: samples of the mixture counted as if they were each bin's own
        let (m, _) = three_tables();
        let PhaseModel::Table(t) = &m else { panic!() };
        let c0 = |c: f64| t.cdf(0, c);
        let c1 = |c: f64| t.cdf(1, c);
        let c2 = |c: f64| t.cdf(2, c);
        let out = mixture_chi2(&m, &[0.5, 0.3, 0.2], &[&c0, &c1, &c2], 23, false);
        for (name, r) in &out[..3] {
            assert!(!r.passed, "{name}\n{}", r.table);
        }
    }
}
