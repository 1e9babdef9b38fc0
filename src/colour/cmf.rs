//! Colour-matching functions averaged over the bins of an arbitrary spectral grid, so that a
//! binned power spectrum (W per bin) converts to XYZ and luminous flux by a dot product.
//!
//! Bin averages, not point samples at bin centres: a tally bin holds the power of every photon
//! that fell anywhere in it, so the matching weight is the mean of the CMF over the bin. The
//! mean is taken of the piecewise-linear interpolant of the 1 nm CIE table, computed exactly.

use super::tables::{cmf_1nm, TABLE_END_NM, TABLE_ROWS, TABLE_START_NM};
use super::xyz::Xyz;

/// Luminous efficacy of monochromatic 555 nm radiation, lm/W. The SI defines 683 lm/W at
/// 540 THz (about 555.016 nm), where ybar is 1 to within 1e-4; this is the Km used for photopic
/// vision.
pub const KM_LM_PER_W: f64 = 683.0;

/// CIE 1931 2-degree colour-matching functions averaged over each bin of a spectral grid.
#[derive(Clone, Debug, PartialEq)]
pub struct BinnedCmf {
    /// Bin-averaged x-bar, one value per bin.
    pub xbar: Vec<f64>,
    /// Bin-averaged y-bar (photopic luminous efficiency V), one value per bin.
    pub ybar: Vec<f64>,
    /// Bin-averaged z-bar, one value per bin.
    pub zbar: Vec<f64>,
}

/// Exact integral over `[a, b]` (nm) of the piecewise-linear interpolant of the 1 nm table,
/// taken as zero outside 360-830 nm. Returns `[∫xbar, ∫ybar, ∫zbar]` in nm.
fn integrate_cmf(a: f64, b: f64) -> [f64; 3] {
    let table = cmf_1nm();
    let lo = a.max(TABLE_START_NM);
    let hi = b.min(TABLE_END_NM);
    let mut acc = [0.0; 3];
    if hi <= lo {
        return acc;
    }
    // The table is validated to be exactly 1 nm apart from 360 nm, so segment i spans
    // [360 + i, 361 + i] and the first overlapping segment can be found by flooring.
    let first = ((lo - TABLE_START_NM).floor() as usize).min(TABLE_ROWS - 2);
    for i in first..TABLE_ROWS - 1 {
        let (w0, v0) = table[i];
        let (w1, v1) = table[i + 1];
        if w0 >= hi {
            break;
        }
        let s0 = lo.max(w0);
        let s1 = hi.min(w1);
        if s1 <= s0 {
            continue;
        }
        for c in 0..3 {
            let slope = v1[c] - v0[c]; // per nm, since w1 - w0 = 1
            let f0 = v0[c] + slope * (s0 - w0);
            let f1 = v0[c] + slope * (s1 - w0);
            // Trapezoid is exact for a linear function.
            acc[c] += 0.5 * (f0 + f1) * (s1 - s0);
        }
    }
    acc
}

/// Step of the integrals of [`BinnedCmf::weighted`], nm: a 12 nm FWHM line (sigma 5 nm) is
/// then sampled 200 times per sigma, far below any colour difference that matters.
pub const SHAPE_STEP_NM: f64 = 0.025;

/// The linear interpolant of the 1 nm table at `nm` (zero outside 360-830 nm).
fn cmf_at(nm: f64) -> [f64; 3] {
    let table = cmf_1nm();
    if !(TABLE_START_NM..=TABLE_END_NM).contains(&nm) {
        return [0.0; 3];
    }
    let i = ((nm - TABLE_START_NM) as usize).min(TABLE_ROWS - 2);
    let t = nm - table[i].0;
    let (a, b) = (table[i].1, table[i + 1].1);
    [0, 1, 2].map(|c| a[c] + t * (b[c] - a[c]))
}

impl BinnedCmf {
    /// Bin-averaged colour-matching functions for the grid with bin edges `edges_nm`
    /// (`bins + 1` values, strictly ascending, nm). Each value is the integral over the bin of
    /// the piecewise-linear interpolant of the 1 nm CIE table, divided by the bin width; the
    /// functions are taken as zero outside 360-830 nm, so bins partly or wholly outside that
    /// range get correspondingly smaller (or zero) weights.
    ///
    /// # Panics
    /// If fewer than two edges are given, or the edges are not finite and strictly ascending.
    pub fn new(edges_nm: &[f64]) -> BinnedCmf {
        assert!(
            edges_nm.len() >= 2,
            "BinnedCmf::new: need at least 2 bin edges, got {}",
            edges_nm.len()
        );
        let bins = edges_nm.len() - 1;
        let mut out = BinnedCmf {
            xbar: Vec::with_capacity(bins),
            ybar: Vec::with_capacity(bins),
            zbar: Vec::with_capacity(bins),
        };
        for e in edges_nm.windows(2) {
            let (a, b) = (e[0], e[1]);
            assert!(
                a.is_finite() && b.is_finite() && b > a,
                "BinnedCmf::new: bin edges must be finite and strictly ascending, got {a} then {b}"
            );
            let [ix, iy, iz] = integrate_cmf(a, b);
            let w = b - a;
            out.xbar.push(ix / w);
            out.ybar.push(iy / w);
            out.zbar.push(iz / w);
        }
        out
    }

    /// Colour-matching functions averaged over each bin against an in-bin weight: bin k gets
    /// `int_k shape * cmf / int_k shape`, so a spectrum of that shape binned to power per bin
    /// has the XYZ of its fine spectrum (bin means, [`BinnedCmf::new`], assume a flat one).
    /// `shape` is a spectral density (any unit per nm, >= 0); a bin where it integrates to
    /// zero keeps the plain bin mean. The integrals are trapezoid sums at steps of at most
    /// [`SHAPE_STEP_NM`] against the linear interpolant of the 1 nm table.
    pub fn weighted(edges_nm: &[f64], shape: impl Fn(f64) -> f64) -> BinnedCmf {
        let mut out = BinnedCmf::new(edges_nm);
        for (k, e) in edges_nm.windows(2).enumerate() {
            let n = ((e[1] - e[0]) / SHAPE_STEP_NM).ceil().max(8.0) as usize;
            let h = (e[1] - e[0]) / n as f64;
            let (mut area, mut acc) = (0.0, [0.0; 3]);
            for i in 0..=n {
                let w = e[0] + i as f64 * h;
                let s = shape(w) * if i == 0 || i == n { 0.5 } else { 1.0 };
                let c = cmf_at(w);
                area += s;
                for j in 0..3 {
                    acc[j] += s * c[j];
                }
            }
            if area > 0.0 && area.is_finite() {
                out.xbar[k] = acc[0] / area;
                out.ybar[k] = acc[1] / area;
                out.zbar[k] = acc[2] / area;
            }
        }
        out
    }

    /// Number of spectral bins.
    pub fn bins(&self) -> usize {
        self.ybar.len()
    }

    /// XYZ of a binned spectrum: `sum_k P_k * cmf_k`, with `P_k` the power in bin `k` (W).
    /// No normalisation: `y` is the V-weighted power in W (multiply by [`KM_LM_PER_W`] for lm).
    ///
    /// # Panics
    /// If `power_per_bin.len()` differs from the number of bins.
    pub fn xyz(&self, power_per_bin: &[f64]) -> Xyz {
        self.check_len(power_per_bin);
        let dot = |cmf: &[f64]| -> f64 { cmf.iter().zip(power_per_bin).map(|(c, p)| c * p).sum() };
        Xyz {
            x: dot(&self.xbar),
            y: dot(&self.ybar),
            z: dot(&self.zbar),
        }
    }

    /// Luminous flux (lm) of a binned spectrum (W per bin): `683 * sum_k P_k * ybar_k`.
    ///
    /// # Panics
    /// If `power_per_bin.len()` differs from the number of bins.
    pub fn luminous_flux_lm(&self, power_per_bin: &[f64]) -> f64 {
        self.check_len(power_per_bin);
        let v: f64 = self
            .ybar
            .iter()
            .zip(power_per_bin)
            .map(|(c, p)| c * p)
            .sum();
        KM_LM_PER_W * v
    }

    // A silent zip-truncation would hide a grid mismatch between tally and colorimetry.
    fn check_len(&self, power_per_bin: &[f64]) {
        assert_eq!(
            power_per_bin.len(),
            self.bins(),
            "BinnedCmf: spectrum has {} bins, colour-matching functions have {}",
            power_per_bin.len(),
            self.bins()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::tables::{illuminant_a, illuminant_d65};

    /// Integral over each bin of the piecewise-linear interpolant of a 1 nm table (zero outside
    /// the table). Written independently of `integrate_cmf`: trapezoid over the bin edges plus
    /// every tabulated wavelength inside the bin, which is exact for a piecewise-linear function.
    fn integrate_table_over_bins(table: &[(f64, f64)], edges: &[f64]) -> Vec<f64> {
        let (first, last) = (table[0].0, table[table.len() - 1].0);
        let f = |w: f64| -> f64 {
            if !(first..=last).contains(&w) {
                return 0.0;
            }
            let i = ((w - first) as usize).min(table.len() - 2);
            let t = w - table[i].0;
            table[i].1 * (1.0 - t) + table[i + 1].1 * t
        };
        edges
            .windows(2)
            .map(|e| {
                let (a, b) = (e[0].max(first), e[1].min(last));
                if b <= a {
                    return 0.0;
                }
                let mut pts = vec![a];
                pts.extend(table.iter().map(|r| r.0).filter(|&w| w > a && w < b));
                pts.push(b);
                pts.windows(2)
                    .map(|p| 0.5 * (f(p[0]) + f(p[1])) * (p[1] - p[0]))
                    .sum()
            })
            .collect()
    }

    /// xy of a 1 nm SPD by direct summation against the 1 nm table.
    fn xy_1nm(spd: &[(f64, f64)]) -> [f64; 2] {
        let mut xyz = Xyz {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        };
        for (&(ws, s), &(wc, [xb, yb, zb])) in spd.iter().zip(cmf_1nm()) {
            assert_eq!(ws, wc);
            xyz.x += s * xb;
            xyz.y += s * yb;
            xyz.z += s * zb;
        }
        xyz.chromaticity().unwrap()
    }

    fn xy_binned(spd: &[(f64, f64)], edges: &[f64]) -> [f64; 2] {
        let power = integrate_table_over_bins(spd, edges);
        BinnedCmf::new(edges).xyz(&power).chromaticity().unwrap()
    }

    fn uniform_edges(lo: f64, hi: f64, bins: usize) -> Vec<f64> {
        (0..=bins)
            .map(|i| lo + (hi - lo) * i as f64 / bins as f64)
            .collect()
    }

    fn assert_xy(label: &str, got: [f64; 2], want: [f64; 2], tol: f64) {
        println!("{label}: xy = ({:.6}, {:.6})", got[0], got[1]);
        assert!(
            (got[0] - want[0]).abs() < tol && (got[1] - want[1]).abs() < tol,
            "{label}: xy = {got:?}, expected {want:?} within {tol}"
        );
    }

    // Published D65 white point (CIE 15): x = 0.3127, y = 0.3290; these tables give
    // (0.312727, 0.329023) by direct 1 nm summation (tests print the values).
    const D65_XY: [f64; 2] = [0.3127, 0.3290];
    // Published illuminant A: (0.44758, 0.40745); these tables give (0.447574, 0.407439).
    const A_XY: [f64; 2] = [0.44758, 0.40745];

    #[test]
    fn d65_xy_at_1nm() {
        assert_xy("D65 1 nm", xy_1nm(illuminant_d65()), D65_XY, 1e-4);
    }

    #[test]
    fn d65_xy_with_5nm_bins() {
        let edges = uniform_edges(360.0, 830.0, 94);
        assert_xy(
            "D65 5 nm bins",
            xy_binned(illuminant_d65(), &edges),
            D65_XY,
            1e-4,
        );
    }

    #[test]
    fn d65_xy_with_64_bins_380_780() {
        // 6.25 nm bins over 380-780 nm. Two error sources, both small: bin-averaging the CMF
        // and the SPD separately (error ~ width^2 * S' * cmf' / 12 per bin) and dropping the
        // tails outside 380-780 nm. Observed: (0.312766, 0.329079), i.e. 4e-5 and 6e-5 from the
        // 1 nm result and under 1e-4 from the published point; 2e-3 is the looser bound asked for
        // coarse grids, not a sign that the error is that large.
        let edges = uniform_edges(380.0, 780.0, 64);
        assert_xy(
            "D65 64 bins",
            xy_binned(illuminant_d65(), &edges),
            D65_XY,
            2e-3,
        );
    }

    #[test]
    fn illuminant_a_xy() {
        assert_xy("A 1 nm", xy_1nm(illuminant_a()), A_XY, 1e-4);
        let edges = uniform_edges(360.0, 830.0, 94);
        assert_xy("A 5 nm bins", xy_binned(illuminant_a(), &edges), A_XY, 1e-4);
    }

    #[test]
    fn monochromatic_555nm_gives_683_lm_per_w() {
        // A 1 W line at 555 nm, in a narrow bin around it so the bin average of ybar is ~1.
        let cmf = BinnedCmf::new(&[554.9, 555.1]);
        let lm = cmf.luminous_flux_lm(&[1.0]);
        assert!((lm / 683.0 - 1.0).abs() < 1e-3, "{lm} lm");
        // Same line inside a 1 nm bin of a full grid.
        let edges = uniform_edges(360.5, 830.5, 470);
        let mut p = vec![0.0; 470];
        p[195] = 1.0; // bin [555.0 +- 0.5]
        let lm = BinnedCmf::new(&edges).luminous_flux_lm(&p);
        assert!((lm / 683.0 - 1.0).abs() < 1e-3, "{lm} lm");
    }

    #[test]
    fn bin_average_matches_independent_integration() {
        let table: Vec<(f64, f64)> = cmf_1nm().iter().map(|&(w, v)| (w, v[1])).collect();
        let edges = [
            300.0, 359.0, 361.3, 400.0, 555.25, 555.75, 700.1, 829.5, 900.0,
        ];
        let want = integrate_table_over_bins(&table, &edges);
        let got = BinnedCmf::new(&edges);
        for (k, e) in edges.windows(2).enumerate() {
            let avg = want[k] / (e[1] - e[0]);
            assert!((got.ybar[k] - avg).abs() < 1e-12, "bin {k}");
        }
        assert_eq!(got.ybar[0], 0.0);
    }

    /// A 12 nm FWHM line at 631 nm beside a 455 nm die, tabulated every 1 nm.
    fn narrow_red_led() -> Vec<(f64, f64)> {
        let g = |w: f64, p: f64, fwhm: f64| {
            let s = fwhm / (8.0 * std::f64::consts::LN_2).sqrt();
            (-0.5 * ((w - p) / s).powi(2)).exp()
        };
        (300..=700)
            .map(f64::from)
            .map(|w| (w, 0.5 * g(w, 455.0, 20.0) + 0.9 * g(w, 631.0, 12.0)))
            .collect()
    }

    #[test]
    fn shape_weights_give_the_fine_colour_of_that_shape() {
        let spd = narrow_red_led();
        let shape = |w: f64| {
            let i = ((w - 300.0) as usize).min(spd.len() - 2);
            let t = w - spd[i].0;
            spd[i].1 * (1.0 - t) + spd[i + 1].1 * t
        };
        let coarse = uniform_edges(415.0, 655.0, 16);
        let power = integrate_table_over_bins(&spd, &coarse);
        let fine_edges = uniform_edges(415.0, 655.0, 4800);
        let fine = BinnedCmf::new(&fine_edges).xyz(&integrate_table_over_bins(&spd, &fine_edges));
        let want = fine.chromaticity().unwrap();
        let flat = BinnedCmf::new(&coarse).xyz(&power).chromaticity().unwrap();
        let shaped = BinnedCmf::weighted(&coarse, shape).xyz(&power);
        // 15 nm bins: the bin means are off by 1e-3 in x; the shape weights leave the error of
        // the two quadratures (0.025 nm steps here, 0.05 nm bins in the reference), ~1e-7
        assert!((flat[0] - want[0]).abs() > 1e-3, "{flat:?} {want:?}");
        assert_xy("shape-weighted", shaped.chromaticity().unwrap(), want, 1e-6);
        assert!(
            (shaped.y / fine.y - 1.0).abs() < 1e-6,
            "{} {}",
            shaped.y,
            fine.y
        );
        // a flat weight is the bin mean; a weight that is zero in a bin keeps it
        let flat_w = BinnedCmf::weighted(&coarse, |_| 2.0);
        let mean = BinnedCmf::new(&coarse);
        for k in 0..16 {
            assert!((flat_w.xbar[k] - mean.xbar[k]).abs() < 1e-5 * mean.xbar[k].max(1e-3));
        }
        let none = BinnedCmf::weighted(&coarse, |w| if w < 500.0 { 0.0 } else { 1.0 });
        assert_eq!(none.ybar[0], mean.ybar[0]);
    }

    #[test]
    fn zero_outside_table() {
        let c = BinnedCmf::new(&[100.0, 200.0, 300.0, 850.0, 1000.0]);
        assert_eq!(c.xbar, vec![0.0, 0.0, c.xbar[2], 0.0]);
        assert!(c.xbar[2] > 0.0);
        assert_eq!(c.zbar[3], 0.0);
    }

    #[test]
    #[should_panic(expected = "strictly ascending")]
    fn rejects_descending_edges() {
        BinnedCmf::new(&[500.0, 400.0]);
    }

    #[test]
    #[should_panic(expected = "spectrum has 1 bins")]
    fn rejects_length_mismatch() {
        BinnedCmf::new(&[400.0, 500.0, 600.0]).xyz(&[1.0]);
    }
}
