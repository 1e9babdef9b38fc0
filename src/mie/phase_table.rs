//! Tabulated phase functions, one per spectral bin on one shared grid of scattering-angle
//! cosines, sampled by inverse CDF.
//!
//! The density between nodes is the linear interpolant in cos theta of the tabulated values,
//! normalised so that 2 pi int p d(cos theta) = 1; its CDF is then piecewise quadratic and is
//! inverted exactly in each cell. `pdf` and `sample_cos` therefore describe the same
//! distribution to rounding (the chi-square test at the end checks it), and what the table
//! leaves out of the Mie phase function is the interpolation error, which the grid bounds:
//!
//! The grid ([`cos_grid`]) is built in angle. Mie's forward diffraction peak has a width of
//! about 1/x radians, so the first steps are 0.1/x and grow by 5 % per step
//! (h = 0.1/x + 0.05 theta) up to the ripple step pi/(8 x) (about eight points per period of
//! the interference ripples, whose period is about pi/x), clamped to [0.05, 1] degree, which
//! it keeps to 180 degrees. For the LED's 15 um grains (x up to ~190) that is about 1500
//! nodes; the tables' mean cosine then matches Mie's g to a few 1e-4.

use super::phase_node::{invert_cell, BinNode};
use super::MieError;
use std::f64::consts::PI;

/// Cosines of the scattering angle, ascending from -1 to 1, resolving the forward peak and
/// the ripples of spheres up to size parameter `x_max` (see the module notes).
pub fn cos_grid(x_max: f64) -> Vec<f64> {
    cos_grid_for(x_max, x_max)
}

/// As [`cos_grid`], with the forward peak resolved for size parameters up to `x_peak` and
/// the ripple step set by `x_ripple` (a size distribution washes out the ripples of its
/// largest grains: the median's step is enough there).
pub fn cos_grid_for(x_peak: f64, x_ripple: f64) -> Vec<f64> {
    let x = x_peak.max(1.0);
    let h_max =
        (PI / (8.0 * x_ripple.clamp(1.0, x))).clamp(0.05f64.to_radians(), 1f64.to_radians());
    let h0 = (0.1 / x).min(h_max);
    let mut theta = vec![0.0];
    let mut t = 0.0f64;
    loop {
        let h = (h0 + 0.05 * t).min(h_max);
        t += h;
        if t >= PI - 0.3 * h {
            break;
        }
        theta.push(t);
    }
    theta.push(PI);
    let mut cos: Vec<f64> = theta.iter().rev().map(|t| t.cos()).collect();
    cos[0] = -1.0;
    *cos.last_mut().expect("two nodes at least") = 1.0;
    cos
}

/// Per-bin phase functions on one cosine grid.
#[derive(Clone, Debug)]
pub struct PhaseTableSet {
    cos: Vec<f64>,
    bins: usize,
    /// p_k at the nodes, per steradian, node-major (`j * bins + k`): the mixture reweighting
    /// reads every bin at one node, which then lies in a few cache lines.
    pdf: Vec<f64>,
    /// Per bin and node, bin-major (`k * nodes + j`): the CDF of cos theta (0 at -1, 1 at
    /// +1) and, beside it, the density again, for the sampler (`phase_node`).
    nodes: Vec<BinNode>,
    /// Mean cosine of each bin's interpolated density.
    mean_cos: Vec<f64>,
    /// Guide table, `GUIDE + 1` entries per bin: entry g is the first node whose CDF exceeds
    /// g / GUIDE, so an inverse-CDF search scans only the nodes between two entries (the
    /// same node a search of the whole row finds; a power of two keeps g / GUIDE exact).
    /// 16 bits (4 kB a bin) leave more of the cache to the nodes.
    guide: Vec<u16>,
}

// 2048 entries: the LED's tables have ~1500 nodes, most of them at the ripple step over the
// low, flat back lobe, where 256 entries left ~10 nodes per entry to bisect (a few
// mispredicted branches per scatter); with 2048 it is one or two.
const GUIDE: usize = 2048;

impl PhaseTableSet {
    /// Tables from phase-function values (any positive scale) at the ascending cosines `cos`,
    /// one row per bin; each row's linear interpolant is normalised to 1 over the sphere.
    pub fn from_values(cos: Vec<f64>, rows: &[Vec<f64>]) -> Result<Self, MieError> {
        let n = cos.len();
        if n < 2 || cos[0] != -1.0 || cos[n - 1] != 1.0 || cos.windows(2).any(|w| w[1] <= w[0]) {
            return Err(MieError::new(
                "a phase table needs cosines ascending strictly from -1 to 1",
            ));
        }
        if n > u16::MAX as usize {
            return Err(MieError::new(format!(
                "a phase table holds at most {} cosines, not {n}",
                u16::MAX
            )));
        }
        let bins = rows.len();
        let (mut pdf, mut nodes, mut mean_cos) = (
            vec![0.0; bins * n],
            Vec::with_capacity(bins * n),
            Vec::with_capacity(bins),
        );
        for (k, row) in rows.iter().enumerate() {
            if row.len() != n || row.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
                return Err(MieError::new(format!(
                    "phase table of bin {k}: needs {n} finite non-negative values"
                )));
            }
            let mut acc = vec![0.0; n];
            let mut moment = 0.0;
            for j in 0..n - 1 {
                let (c0, h) = (cos[j], cos[j + 1] - cos[j]);
                let (p0, d) = (row[j], row[j + 1] - row[j]);
                acc[j + 1] = acc[j] + h * (p0 + 0.5 * d);
                moment += h * (c0 * (p0 + 0.5 * d) + h * (0.5 * p0 + d / 3.0));
            }
            let total = acc[n - 1];
            if total.is_nan() || total <= 0.0 {
                return Err(MieError::new(format!(
                    "phase table of bin {k}: the phase function is zero everywhere"
                )));
            }
            let scale = 1.0 / (2.0 * PI * total);
            for (j, v) in row.iter().enumerate() {
                pdf[j * bins + k] = v * scale;
            }
            nodes.extend(acc.iter().zip(row).map(|(a, v)| BinNode {
                cdf: a / total,
                pdf: v * scale,
            }));
            let last = nodes.len() - 1;
            nodes[last].cdf = 1.0;
            mean_cos.push(moment / total);
        }
        let mut guide = Vec::with_capacity(bins * (GUIDE + 1));
        for k in 0..bins {
            let f = &nodes[k * n..(k + 1) * n];
            for g in 0..=GUIDE {
                let u = g as f64 / GUIDE as f64;
                guide.push(f.partition_point(|v| v.cdf <= u) as u16);
            }
        }
        Ok(Self {
            cos,
            bins,
            pdf,
            nodes,
            mean_cos,
            guide,
        })
    }

    pub fn bins(&self) -> usize {
        self.bins
    }

    /// The shared cosine grid.
    pub fn cos_grid(&self) -> &[f64] {
        &self.cos
    }

    /// Bin `k`'s table as a stand-alone sampler.
    pub fn table(&self, k: usize) -> PhaseTable<'_> {
        assert!(k < self.bins, "bin {k} of {}", self.bins);
        PhaseTable { set: self, bin: k }
    }

    /// Mean cosine (asymmetry) of bin `k`'s interpolated density.
    pub fn mean_cos(&self, k: usize) -> f64 {
        self.mean_cos[k]
    }

    /// The cell `j` (`cos[j] <= c <= cos[j + 1]`) and fraction `t` in it of the cosine `c`.
    #[inline]
    pub fn locate(&self, c: f64) -> (usize, f64) {
        let n = self.cos.len();
        let c = c.clamp(-1.0, 1.0);
        let j = self.cos.partition_point(|&v| v <= c).clamp(1, n - 1) - 1;
        let t = ((c - self.cos[j]) / (self.cos[j + 1] - self.cos[j])).clamp(0.0, 1.0);
        (j, t)
    }

    /// Density of bin `k` at a located cosine.
    #[inline]
    pub fn pdf_located(&self, k: usize, (j, t): (usize, f64)) -> f64 {
        let (p0, p1) = (
            self.pdf[j * self.bins + k],
            self.pdf[(j + 1) * self.bins + k],
        );
        p0 + t * (p1 - p0)
    }

    /// Densities of every bin at a located cosine, into `out` (one value per bin).
    #[inline]
    pub fn pdf_all_located(&self, (j, t): (usize, f64), out: &mut [f64]) {
        let b = self.bins;
        let (row0, row1) = (
            &self.pdf[j * b..(j + 1) * b],
            &self.pdf[(j + 1) * b..(j + 2) * b],
        );
        for ((o, p0), p1) in out.iter_mut().zip(row0).zip(row1) {
            *o = p0 + t * (p1 - p0);
        }
    }

    /// Density per steradian of bin `k` at cosine `c`.
    #[inline]
    pub fn pdf(&self, k: usize, c: f64) -> f64 {
        self.pdf_located(k, self.locate(c))
    }

    /// Cumulative probability of cos theta <= c in bin `k`.
    pub fn cdf(&self, k: usize, c: f64) -> f64 {
        let n = self.cos.len();
        let (j, t) = self.locate(c);
        let h = self.cos[j + 1] - self.cos[j];
        let (p0, p1) = (
            self.pdf[j * self.bins + k],
            self.pdf[(j + 1) * self.bins + k],
        );
        let f0 = self.nodes[k * n + j].cdf;
        (f0 + 2.0 * PI * h * t * (p0 + 0.5 * t * (p1 - p0))).clamp(0.0, 1.0)
    }

    /// A scattering cosine of bin `k` for a uniform `u` in [0, 1), with its cell: the exact
    /// inverse of [`Self::cdf`].
    #[inline]
    pub fn sample_located(&self, k: usize, u: f64) -> (f64, (usize, f64)) {
        self.sample_cell(k, u)
    }

    /// [`Self::sample_located`], always inlined: the monochromatic scatter
    /// ([`Self::sample_cos`]) waits on this cosine, and a call returns it through memory.
    #[inline(always)]
    fn sample_cell(&self, k: usize, u: f64) -> (f64, (usize, f64)) {
        let n = self.cos.len();
        // of length n, like the cosines: the reads at j and j + 1 <= n - 1 need no checks
        let f = &self.nodes[k * n..][..n];
        // the cell with f[j] <= u < f[j + 1] (cells of zero probability are never chosen),
        // searched between the guide entries that bracket u
        let (a, b) = self.guide_bracket(k, u);
        let j = (a + f[a..b].partition_point(|v| v.cdf <= u)).clamp(1, n - 1) - 1;
        let (c, t) = invert_cell(f[j], f[j + 1], (self.cos[j], self.cos[j + 1]), u);
        (c, (j, t))
    }

    /// The nodes of bin `k` between which the cell holding `u` lies: the guide entries that
    /// bracket `u` (what [`Self::sample_located`] searches and [`Self::prefetch`] warms).
    #[inline]
    fn guide_bracket(&self, k: usize, u: f64) -> (usize, usize) {
        // the same entry as `as usize` then `min`, but a signed conversion: x86 has one,
        // where an unsigned one takes a dozen instructions (u * GUIDE is exact)
        let g = ((u * GUIDE as f64) as i64).clamp(0, GUIDE as i64 - 1) as usize;
        let row = &self.guide[k * (GUIDE + 1)..][..GUIDE + 1];
        (row[g] as usize, row[g + 1] as usize)
    }

    /// Asks the cache for the nodes [`Self::sample_located`] will read for bin `k` and the
    /// uniform `u` (a hint: it changes no result).
    #[inline]
    pub fn prefetch(&self, k: usize, u: f64) {
        let n = self.cos.len();
        let (a, _) = self.guide_bracket(k, u);
        let node = &self.nodes[k * n + a.max(1) - 1];
        // SAFETY: a prefetch reads nothing and cannot fault; SSE is in every x86-64
        #[cfg(target_arch = "x86_64")]
        unsafe {
            std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                (node as *const BinNode).cast(),
            )
        };
        #[cfg(not(target_arch = "x86_64"))]
        let _ = node;
    }

    /// A scattering cosine of bin `k` for a uniform `u` in [0, 1): always inlined (the
    /// monochromatic scatter's).
    #[inline(always)]
    pub fn sample_cos(&self, k: usize, u: f64) -> f64 {
        self.sample_cell(k, u).0
    }
}

/// One bin's tabulated phase function: `sample_cos` and `pdf` side by side.
#[derive(Clone, Copy, Debug)]
pub struct PhaseTable<'a> {
    set: &'a PhaseTableSet,
    bin: usize,
}

impl PhaseTable<'_> {
    /// Density per steradian at cosine `c`.
    pub fn pdf(&self, c: f64) -> f64 {
        self.set.pdf(self.bin, c)
    }

    /// Cumulative probability of cos theta <= c.
    pub fn cdf(&self, c: f64) -> f64 {
        self.set.cdf(self.bin, c)
    }

    /// Inverse of [`Self::cdf`] for a uniform `u`.
    pub fn sample_cos(&self, u: f64) -> f64 {
        self.set.sample_cos(self.bin, u)
    }

    /// Mean cosine of the tabulated density.
    pub fn mean_cos(&self) -> f64 {
        self.set.mean_cos(self.bin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::HenyeyGreenstein;
    use crate::mie::sphere::SphereSolver;
    use crate::rng::BatchRng;
    use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};
    use num_complex::Complex64;

    /// Edges in cos theta of equal probability under `cdf`, by bisection (independent of
    /// the sampler): they crowd into the forward peak, so the peak is tested cell by cell.
    fn equal_probability_edges(cdf: impl Fn(f64) -> f64, bins: usize) -> Vec<f64> {
        let mut edges = vec![-1.0];
        for i in 1..bins {
            let target = i as f64 / bins as f64;
            let (mut lo, mut hi) = (-1.0f64, 1.0f64);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if cdf(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            edges.push(0.5 * (lo + hi));
        }
        edges.push(1.0);
        edges
    }

    /// Mie table for the LED grain (15 um, n = 2.0 in n = 1.5, weakly absorbing) at 450 nm.
    fn led_table() -> (PhaseTableSet, f64, f64) {
        let x = PI * 15.0e3 * 1.5 / 450.0;
        let m = Complex64::new(2.0 / 1.5, 1.2e-3 / 1.5);
        let cos = cos_grid(x);
        let (o, p) = SphereSolver::new().phase_function(x, m, &cos).unwrap();
        (PhaseTableSet::from_values(cos, &[p]).unwrap(), o.g, x)
    }

    #[test]
    fn grid_resolves_the_forward_peak() {
        for x in [0.5, 10.0, 157.0, 1000.0] {
            let c = cos_grid(x);
            assert_eq!((c[0], *c.last().unwrap()), (-1.0, 1.0));
            assert!(c.windows(2).all(|w| w[1] > w[0]), "x = {x}: ascending");
            // at least 8 nodes inside the diffraction peak theta < 1/x (for x >= 10)
            if x >= 10.0 {
                let inside = c.iter().filter(|&&v| v.acos() < 1.0 / x).count();
                assert!(inside >= 8, "x = {x}: {inside} nodes in the peak");
            }
        }
        let n = cos_grid(PI * 15.0e3 * 1.5 / 380.0).len();
        assert!((1000..2000).contains(&n), "LED grid: {n} nodes");
    }

    #[test]
    fn hg_table_reproduces_hg() {
        // A table of an analytic density: normalisation, cdf and mean cosine agree with the
        // closed forms to the interpolation error of the grid (O(h^2) relative).
        let hg = HenyeyGreenstein::new(0.9).unwrap();
        let cos = cos_grid(100.0);
        let vals: Vec<f64> = cos.iter().map(|&c| hg.pdf(c)).collect();
        let t = PhaseTableSet::from_values(cos.clone(), &[vals]).unwrap();
        let tab = t.table(0);
        assert!((tab.mean_cos() - 0.9).abs() < 1e-4, "{}", tab.mean_cos());
        for c in [-0.9, 0.0, 0.5, 0.99, 0.9999] {
            // the interpolant of a convex density overshoots it by ~h^2 p''/12 per cell; the
            // renormalisation spreads that over the cdf: about 1e-4 here
            let dc = tab.cdf(c) - hg.cdf_cos(c);
            assert!(dc.abs() < 3e-4, "c = {c}: cdf off by {dc:e}");
            // linear interpolation errs by h^2 p'' / (8 p): at c = 0.99, h = 1.1e-3 and
            // p''/p = 15.75 g^2 / (1 + g^2 - 2 g c)^2 = 1.6e4, i.e. 2.3e-3
            let rel = (tab.pdf(c) / hg.pdf(c) - 1.0).abs();
            assert!(rel < 4e-3, "c = {c}: {rel:e}");
        }
        // at the nodes the interpolant equals the (renormalised) values
        // (the excess mass of the interpolant of a convex peak, ~h^2 p''/12 per cell, is
        // renormalised away)
        let scale = tab.pdf(cos[100]) / hg.pdf(cos[100]);
        assert!((scale - 1.0).abs() < 3e-4, "normalisation {scale}");
    }

    #[test]
    fn sample_inverts_cdf() {
        let (t, _, _) = led_table();
        let tab = t.table(0);
        for i in 0..=1000 {
            let u = i as f64 / 1000.0 * (1.0 - 1e-12);
            let c = tab.sample_cos(u);
            assert!(
                (tab.cdf(c) - u).abs() < 1e-9,
                "u = {u}: cdf(sample) = {}",
                tab.cdf(c)
            );
        }
        assert_eq!(tab.sample_cos(0.0), -1.0);
    }

    #[test]
    fn mie_table_sum_rule_and_first_moment() {
        // The tabulated interpolant integrates to 1 by construction; its mean cosine must
        // reproduce Mie's g to the grid's interpolation error (5e-4 absolute).
        let (t, g, x) = led_table();
        let tab = t.table(0);
        println!(
            "LED grain at 450 nm: x = {x:.2}, g = {g:.6}, table <cos> = {:.6}",
            tab.mean_cos()
        );
        assert!((tab.mean_cos() - g).abs() < 5e-4);
        let total = 2.0 * PI * {
            let c = t.cos_grid();
            (0..c.len() - 1)
                .map(|j| 0.5 * (c[j + 1] - c[j]) * (tab.pdf(c[j]) + tab.pdf(c[j + 1])))
                .sum::<f64>()
        };
        assert!((total - 1.0).abs() < 1e-12, "{total}");
        // the forward peak holds a large share: diffraction is half of Q_ext ~ 2, and an Airy
        // pattern keeps 1 - J0(3)^2 - J1(3)^2 = 82 % of it inside theta = 3/x
        assert!(tab.cdf(1.0) - tab.cdf((3.0 / x).cos()) > 0.3);
    }

    #[test]
    fn sampler_passes_chi2_against_table_including_forward_peak() {
        // 2 tests in this function: Sidak over 2.
        let (t, _, x) = led_table();
        let tab = t.table(0);
        let n = 400_000;
        let mut rng = BatchRng::from_seed(4242);
        let samples: Vec<f64> = (0..n).map(|_| tab.sample_cos(rng.uniform())).collect();
        // (1) 200 equal-probability cells: most of them lie in the forward lobe
        let edges = equal_probability_edges(|c| tab.cdf(c), 200);
        let obs = histogram(samples.iter().copied(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| tab.cdf(c), n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 2);
        println!(
            "table sampler: chi2 = {:.1}, dof = {}, p = {:.4}",
            r.statistic, r.dof, r.p_value
        );
        assert!(r.passed, "{}", r.table);
        // (2) the peak itself, theta < 3/x, in 60 cells uniform in theta
        let th_max = 3.0 / x;
        let mut edges: Vec<f64> = (0..=60)
            .map(|i| (th_max * (60 - i) as f64 / 60.0).cos())
            .collect();
        edges[60] = 1.0;
        let obs = histogram(samples.iter().copied(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| tab.cdf(c), n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 2);
        println!(
            "forward peak: chi2 = {:.1}, dof = {}, p = {:.4}",
            r.statistic, r.dof, r.p_value
        );
        assert!(r.passed, "{}", r.table);
        assert!(
            exp.iter().sum::<f64>() > 0.3 * n as f64,
            "the peak holds the diffraction lobe"
        );
    }

    #[test]
    fn chi2_tells_mie_from_hg_with_the_same_g() {
        // The point of tables: HG with Mie's g is a different distribution, and the harness
        // sees it.
        let (t, g, _) = led_table();
        let tab = t.table(0);
        let hg = HenyeyGreenstein::new(g).unwrap();
        let n = 100_000;
        let mut rng = BatchRng::from_seed(99);
        let edges = equal_probability_edges(|c| tab.cdf(c), 50);
        let obs = histogram((0..n).map(|_| hg.sample_cos(rng.uniform())), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| tab.cdf(c), n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        assert!(!r.passed, "HG(g = {g}) passed as Mie: p = {}", r.p_value);
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(PhaseTableSet::from_values(vec![-1.0, 0.5], &[vec![1.0, 1.0]]).is_err());
        assert!(PhaseTableSet::from_values(vec![-1.0, 1.0], &[vec![0.0, 0.0]]).is_err());
        assert!(PhaseTableSet::from_values(vec![-1.0, 1.0], &[vec![1.0, -1.0]]).is_err());
        // the guide's 16-bit node indices
        let n = u16::MAX as usize + 1;
        let cos: Vec<f64> = (0..n)
            .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
            .collect();
        assert!(PhaseTableSet::from_values(cos, &[vec![1.0; n]]).is_err());
    }

    /// The sampler as it was before the bin-major nodes: the search of the whole CDF row and
    /// the solve from the node-major densities and the shared cosines.
    fn sample_from_node_major(t: &PhaseTableSet, k: usize, u: f64) -> (f64, (usize, f64)) {
        let n = t.cos.len();
        let f: Vec<f64> = t.nodes[k * n..(k + 1) * n].iter().map(|v| v.cdf).collect();
        let j = f.partition_point(|&v| v <= u).clamp(1, n - 1) - 1;
        let h = t.cos[j + 1] - t.cos[j];
        let rho = (u - f[j]).max(0.0) / (2.0 * PI * h);
        let p0 = t.pdf[j * t.bins + k];
        let d = t.pdf[(j + 1) * t.bins + k] - p0;
        let disc = (p0 * p0 + 2.0 * d * rho).max(0.0);
        let den = p0 + disc.sqrt();
        let tt = if den > 0.0 {
            (2.0 * rho / den).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ((t.cos[j] + h * tt).clamp(-1.0, 1.0), (j, tt))
    }

    #[test]
    fn bin_major_nodes_sample_the_bits_the_node_major_formula_samples() {
        // bins of different lobes on the LED's grid: Mie at 450 nm, HG from back to strongly
        // forward, flat
        let (mie, _, _) = led_table();
        let cos = mie.cos_grid().to_vec();
        let mut rows = vec![cos.iter().map(|&c| mie.pdf(0, c)).collect::<Vec<f64>>()];
        for g in [-0.5, 0.0, 0.3, 0.7, 0.9, 0.99] {
            let hg = HenyeyGreenstein::new(g).unwrap();
            rows.push(cos.iter().map(|&c| hg.pdf(c)).collect());
        }
        rows.push(vec![1.0; cos.len()]);
        let t = PhaseTableSet::from_values(cos, &rows).unwrap();
        let n = t.cos.len();
        for (k, row) in rows.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(t.nodes[k * n + j].pdf, t.pdf[j * t.bins + k], "{v}");
            }
        }
        let mut rng = BatchRng::from_seed(2024);
        let edges = [0.0, 1e-300, 0.5, 1.0 - f64::EPSILON / 2.0];
        for i in 0..200_000 {
            let k = i % t.bins();
            let u = match edges.get(i / t.bins()) {
                Some(&u) => u,
                None => rng.uniform(),
            };
            let (c, (j, tt)) = t.sample_located(k, u);
            let (c0, (j0, t0)) = sample_from_node_major(&t, k, u);
            assert_eq!(
                (c.to_bits(), j, tt.to_bits()),
                (c0.to_bits(), j0, t0.to_bits()),
                "bin {k}, u = {u:e}"
            );
        }
    }

    #[test]
    fn guided_search_finds_the_cell_a_full_search_finds() {
        let cos: Vec<f64> = (0..=400).map(|i| -1.0 + i as f64 / 200.0).collect();
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                cos.iter()
                    .map(|c| (1.0 + c).powi(8 * k + 1) + 1e-3)
                    .collect()
            })
            .collect();
        let t = PhaseTableSet::from_values(cos.clone(), &rows).unwrap();
        let n = cos.len();
        let mut rng = crate::rng::BatchRng::from_seed(17);
        for i in 0..100_000 {
            let k = i % 3;
            let u = if i < 300 {
                (i as f64) / 300.0
            } else {
                rng.uniform()
            };
            let f = &t.nodes[k * n..(k + 1) * n];
            let full = f.partition_point(|v| v.cdf <= u).clamp(1, n - 1) - 1;
            assert_eq!(t.sample_located(k, u).1 .0, full, "u = {u}, bin {k}");
        }
    }
}
