//! One homogeneous sphere in a non-absorbing host (Lorenz-Mie theory; Bohren and Huffman,
//! "Absorption and Scattering of Light by Small Particles", 1983, ch. 4).
//!
//! Inputs are the size parameter x = 2 pi a n_host / lambda (lambda in vacuum) and the
//! relative index m = (n + ik) / n_host, k >= 0 absorbing (Bohren and Huffman's e^(-i omega t)
//! convention; codes writing m = n - ik, such as Wiscombe's MIEV0, report conjugate
//! amplitudes and the same efficiencies). Outputs: the efficiencies (cross sections over
//! pi a^2), the asymmetry `g = <cos theta>`, the amplitudes S1, S2, and the unpolarised phase
//! function per steradian p(cos theta) = (|S1|^2 + |S2|^2) / (2 pi x^2 Q_sca), which
//! integrates to 1 over the sphere.
//!
//! The series is `scatrs::mie` (N = x + 6 x^(1/3) + 3 terms, logarithmic derivative by
//! downward recurrence, Q_abs summed without the cancellation of Q_ext - Q_sca); we accept
//! what its validated domain accepts (1e-6 <= x <= 2e4, Re m <= 10, Im m <= 10), which covers
//! the range x = 0.01 to 10 000 and Im m up to 1. The tests at the end hold it to
//! Bohren and Huffman's BHMIE example, Wiscombe's (1979) tables, Wiscombe's MIEV0 test cases,
//! and the Rayleigh, extinction-paradox, energy and sum-rule limits.

use super::MieError;
use num_complex::Complex64;
use scatrs::mie::{AmplitudeBuffers, Mie, MieOptions};

/// Efficiencies and asymmetry of one sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereOptics {
    /// Size parameter x = 2 pi a n_host / lambda.
    pub x: f64,
    /// Relative refractive index (n + ik) / n_host.
    pub m: Complex64,
    /// Extinction efficiency C_ext / (pi a^2) = Q_sca + Q_abs.
    pub q_ext: f64,
    /// Scattering efficiency.
    pub q_sca: f64,
    /// Absorption efficiency.
    pub q_abs: f64,
    /// Backscattering efficiency 4 |S1(180 deg)|^2 / x^2 (Bohren and Huffman's Q_b).
    pub q_back: f64,
    /// Asymmetry parameter `<cos theta>` of the scattered light.
    pub g: f64,
}

/// A reusable Mie workspace (its buffers grow to the largest number of terms used); one per
/// thread.
#[derive(Debug, Default)]
pub struct SphereSolver {
    mie: Mie<f64>,
}

impl SphereSolver {
    pub fn new() -> Self {
        Self::default()
    }

    /// Efficiencies and g of the sphere (x, m).
    pub fn optics(&mut self, x: f64, m: Complex64) -> Result<SphereOptics, MieError> {
        self.solve(x, m, &[]).map(|(o, _, _)| o)
    }

    /// Efficiencies and the amplitudes S1, S2 at the scattering-angle cosines `cos_theta`.
    pub fn amplitudes(
        &mut self,
        x: f64,
        m: Complex64,
        cos_theta: &[f64],
    ) -> Result<(SphereOptics, Vec<Complex64>, Vec<Complex64>), MieError> {
        self.solve(x, m, cos_theta)
    }

    fn solve(
        &mut self,
        x: f64,
        m: Complex64,
        cos_theta: &[f64],
    ) -> Result<(SphereOptics, Vec<Complex64>, Vec<Complex64>), MieError> {
        check(x, m)?;
        let sol = self
            .mie
            .compute(x, m, &MieOptions::new())
            .map_err(|e| MieError::from_series(e, x, m))?;
        let q = sol.efficiencies();
        let optics = SphereOptics {
            x,
            m,
            q_ext: q.q_ext,
            q_sca: q.q_sca,
            q_abs: q.q_abs,
            q_back: q.q_back,
            g: q.g,
        };
        let mut s1 = vec![Complex64::default(); cos_theta.len()];
        let mut s2 = s1.clone();
        if !cos_theta.is_empty() {
            sol.amplitudes(
                cos_theta,
                AmplitudeBuffers {
                    s1: &mut s1,
                    s2: &mut s2,
                },
            )
            .map_err(|e| MieError::from_series(e, x, m))?;
        }
        Ok((optics, s1, s2))
    }

    /// Efficiencies and the unpolarised phase function per steradian at `cos_theta`:
    /// p = (|S1|^2 + |S2|^2) / (2 pi x^2 Q_sca), so that 2 pi int p d(cos theta) = 1.
    pub fn phase_function(
        &mut self,
        x: f64,
        m: Complex64,
        cos_theta: &[f64],
    ) -> Result<(SphereOptics, Vec<f64>), MieError> {
        let (o, s1, s2) = self.amplitudes(x, m, cos_theta)?;
        if o.q_sca.is_nan() || o.q_sca <= 0.0 {
            return Err(MieError::new(format!(
                "the sphere x = {x:e}, m = {} + {}i scatters nothing (Q_sca = {}): it has no \
                 phase function",
                m.re, m.im, o.q_sca
            )));
        }
        let norm = 1.0 / (2.0 * std::f64::consts::PI * x * x * o.q_sca);
        let p = s1
            .iter()
            .zip(&s2)
            .map(|(a, b)| (a.norm_sqr() + b.norm_sqr()) * norm)
            .collect();
        Ok((o, p))
    }
}

/// Efficiencies and g of one sphere (a one-off workspace; use [`SphereSolver`] in loops).
pub fn sphere_optics(x: f64, m: Complex64) -> Result<SphereOptics, MieError> {
    SphereSolver::new().optics(x, m)
}

/// Refuse unphysical inputs before the series sees them, in our terms.
pub(crate) fn check(x: f64, m: Complex64) -> Result<(), MieError> {
    if !(x.is_finite() && x > 0.0) {
        return Err(MieError::new(format!(
            "size parameter x = 2 pi a n_host / lambda = {x}: must be positive and finite \
             (a positive grain radius and wavelength)"
        )));
    }
    if !(m.re.is_finite() && m.im.is_finite() && m.re > 0.0) {
        return Err(MieError::new(format!(
            "relative refractive index m = {} + {}i: its real part n_particle / n_host must \
             be positive and finite",
            m.re, m.im
        )));
    }
    if m.im < 0.0 {
        return Err(MieError::new(format!(
            "relative refractive index m = {} + {}i: a negative imaginary part is optical \
             gain; an absorbing grain has k >= 0 (alpha = 4 pi k / lambda)",
            m.re, m.im
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use scatrs::special::gauss_legendre;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// |ours - published| within half a unit of the published last decimal `digits`.
    fn close(ours: f64, published: f64, digits: i32, what: &str) {
        let tol = 0.5 * 10f64.powi(-digits) * (1.0 + 1e-9);
        assert!(
            (ours - published).abs() <= tol,
            "{what}: ours {ours:.9} vs published {published} (tolerance {tol:e})"
        );
    }

    /// Half a unit of the 6th significant digit of `published`, times `units`.
    fn close_6_significant_units(ours: f64, published: f64, units: f64, what: &str) {
        let tol = 0.5 * units * 10f64.powf(published.abs().log10().floor() - 5.0) * (1.0 + 1e-9);
        assert!(
            (ours - published).abs() <= tol,
            "{what}: ours {ours:.7e} vs published {published:e} (tolerance {tol:e})"
        );
    }

    fn close_6_significant(ours: f64, published: f64, what: &str) {
        close_6_significant_units(ours, published, 1.0, what)
    }

    fn cosd(deg: f64) -> f64 {
        if deg == 90.0 {
            0.0
        } else {
            deg.to_radians().cos()
        }
    }

    /// Bohren and Huffman (1983), appendix A: BHMIE for a sphere of radius 0.525 um,
    /// m = 1.55, lambda = 0.6328 um (x = 5.213), printing Q_sca, Q_ext, Q_back and, every
    /// 9 degrees, S11 normalised to its forward value, POL = -S12/S11, S33/S11 and S34/S11.
    #[test]
    fn bohren_huffman_bhmie_example() {
        let x = 2.0 * std::f64::consts::PI * 0.525 / 0.6328;
        let mut s = SphereSolver::new();
        let o = s.optics(x, c(1.55, 0.0)).unwrap();
        println!(
            "BHMIE: x = {x:.5}, Q_sca = {:.6}, Q_ext = {:.6}, Q_back = {:.6}, g = {:.6}",
            o.q_sca, o.q_ext, o.q_back, o.g
        );
        close(o.q_sca, 3.10543, 5, "BHMIE Q_sca");
        close(o.q_ext, 3.10543, 5, "BHMIE Q_ext");
        close(o.q_back, 2.92534, 5, "BHMIE Q_back");
        assert_eq!(o.q_abs, 0.0);
        let table = crate::io::csv::Csv::parse(
            include_str!("testdata/bhmie_example.csv"),
            "bhmie_example.csv",
        )
        .unwrap();
        // after the header row
        let rows: Vec<Vec<f64>> = table.rows[1..]
            .iter()
            .map(|r| table.numbers(r, 0).unwrap())
            .collect();
        assert_eq!(rows.len(), 21);
        let mu: Vec<f64> = rows.iter().map(|r| cosd(r[0])).collect();
        let (_, s1, s2) = s.amplitudes(x, c(1.55, 0.0), &mu).unwrap();
        let s11 = |i: usize| 0.5 * (s1[i].norm_sqr() + s2[i].norm_sqr());
        for (i, r) in rows.iter().enumerate() {
            let p = s2[i] * s1[i].conj();
            let ang = r[0];
            close_6_significant(s11(i) / s11(0), r[1], &format!("BHMIE S11 at {ang} deg"));
            let pol = -0.5 * (s2[i].norm_sqr() - s1[i].norm_sqr()) / s11(i);
            let s33 = p.re / s11(i);
            let s34 = p.im / s11(i);
            // POL, S33, S34 are printed to 6 decimals of a number of order 1 (0.xxxxxxE+00);
            // at 0 and 180 degrees the book prints exact zeros and ones.
            for (ours, published, name) in
                [(pol, r[2], "POL"), (s33, r[3], "S33"), (s34, r[4], "S34")]
            {
                if published == 0.0 || published.abs() == 1.0 {
                    assert!((ours - published).abs() < 1e-9, "{name} at {ang}: {ours}");
                } else {
                    // BHMIE ran in single precision (REAL, 24-bit mantissa, ~7 digits): the
                    // ratios of nearly cancelling sums keep 6 digits to within one unit.
                    close_6_significant_units(
                        ours,
                        published,
                        2.0,
                        &format!("BHMIE {name} at {ang} deg"),
                    );
                }
            }
        }
    }

    /// Wiscombe, "Mie scattering calculations: advances in technique and fast, vector-speed
    /// computer codes", NCAR/TN-140+STR (1979), appendix: Q_ext, Q_sca, g to 6 decimals and
    /// S11 = (|S1|^2 + |S2|^2) / 2 to 6 significant digits every 5 degrees, for m = 1.5 and
    /// 1.5 + 0.1i at x = 10, 100, 1000, 5000.
    #[test]
    fn wiscombe_1979_tables() {
        let text = crate::io::csv::Csv::parse(
            include_str!("testdata/wiscombe1979_s11.csv"),
            "wiscombe1979_s11.csv",
        )
        .unwrap();
        let mut s = SphereSolver::new();
        let mu: Vec<f64> = (0..37).map(|i| cosd(5.0 * i as f64)).collect();
        let mut cases = 0;
        for row in &text.rows {
            let v = text.numbers(row, 0).unwrap();
            let (x, m) = (v[0], c(v[1], v[2]));
            let (q_ext, q_sca, g) = (v[3], v[4], v[5]);
            let s11_pub = &v[6..];
            assert_eq!(s11_pub.len(), 37);
            let (o, s1, s2) = s.amplitudes(x, m, &mu).unwrap();
            println!(
                "Wiscombe x = {x}, m = {m}: Q_ext {:.6} ({q_ext}), Q_sca {:.6} ({q_sca}), g {:.6} ({g})",
                o.q_ext, o.q_sca, o.g
            );
            let what = format!("x = {x}, m = {m}");
            close(o.q_ext, q_ext, 6, &format!("{what} Q_ext"));
            close(o.q_sca, q_sca, 6, &format!("{what} Q_sca"));
            close(o.g, g, 6, &format!("{what} g"));
            for (i, &p) in s11_pub.iter().enumerate() {
                let ours = 0.5 * (s1[i].norm_sqr() + s2[i].norm_sqr());
                close_6_significant(ours, p, &format!("{what} S11 at {} deg", 5 * i));
            }
            cases += 1;
        }
        assert_eq!(cases, 8);
    }

    /// Wiscombe's MIEV0 test cases (MVTstNew.out, the 1996 revision of the 1979 report; m
    /// printed there as n - ik): Q_sca and g to 6 decimals; and Du, "Mie-scattering
    /// calculation", Appl. Opt. 43, 1951 (2004), table 1: Q_ext and Q_sca of the same cases to
    /// 7 significant digits. Includes large x and strongly absorbing spheres.
    #[test]
    fn wiscombe_miev0_test_cases() {
        // x, Re m, Im m, then MIEV0's Q_sca and g, then Du's Q_ext and Q_sca (NaN: not in Du)
        let cases: [(f64, f64, f64, f64, f64, f64, f64); 15] = [
            (
                0.099,
                0.75,
                0.0,
                0.000007,
                0.001448,
                7.417859e-06,
                7.417859e-06,
            ),
            (
                0.101,
                0.75,
                0.0,
                0.000008,
                0.001507,
                8.033538e-06,
                8.033538e-06,
            ),
            (10.0, 0.75, 0.0, 2.232265, 0.896473, 2.232265, 2.232265),
            (1000.0, 0.75, 0.0, 1.997908, 0.844944, 1.997908, 1.997908),
            (1.0, 1.33, 1e-5, 0.093923, 0.184517, f64::NAN, f64::NAN),
            (100.0, 1.33, 1e-5, 2.096594, 0.868959, 2.101321, 2.096594),
            (10000.0, 1.33, 1e-5, 1.723857, 0.907840, 2.004089, 1.723857),
            (
                0.055,
                1.5,
                1.0,
                0.000011,
                0.000491,
                0.10149104,
                1.131687e-05,
            ),
            (0.056, 1.5, 1.0, 0.000012, 0.000509, 0.1033467, 1.216311e-05),
            (1.0, 1.5, 1.0, 0.663454, 0.192136, f64::NAN, f64::NAN),
            (100.0, 1.5, 1.0, 1.283697, 0.850252, 2.097502, 1.283697),
            (10000.0, 1.5, 1.0, 1.236575, 0.846309, 2.004368, 1.236574),
            (1.0, 10.0, 10.0, 2.049405, -0.110664, 2.532993, 2.049405),
            (100.0, 10.0, 10.0, 1.836785, 0.556215, 2.071124, 1.836785),
            (10000.0, 10.0, 10.0, 1.795393, 0.548194, 2.005914, 1.795393),
        ];
        let mut s = SphereSolver::new();
        for (x, re, im, q_sca, g, du_ext, du_sca) in cases {
            let o = s.optics(x, c(re, im)).unwrap();
            let what = format!("MIEV0 x = {x}, m = {re} + {im}i");
            println!(
                "{what}: Q_ext {:.7e} (Du {du_ext}), Q_sca {:.7e} (MIEV0 {q_sca}, Du {du_sca}), \
                 g {:.7} (MIEV0 {g})",
                o.q_ext, o.q_sca, o.g
            );
            if du_ext.is_finite() {
                close_7_significant(o.q_ext, du_ext, &format!("{what} Q_ext (Du)"));
                close_7_significant(o.q_sca, du_sca, &format!("{what} Q_sca (Du)"));
            }
            if x == 10000.0 && re == 1.5 {
                // The one case where MIEV0's last digit is off: it prints Q_sca = 1.236575 and
                // g = 0.846309, Du prints Q_sca = 1.236574; ours are 1.2365743 and 0.8463100.
                // We agree with Du to 7 digits; MIEV0 (single precision) is within one unit
                // of its 6th decimal, which is what we allow it here.
                assert!((o.q_sca - q_sca).abs() <= 1e-6, "{what} Q_sca (MIEV0)");
                assert!((o.g - g).abs() <= 1e-6, "{what} g (MIEV0)");
            } else {
                close(o.q_sca, q_sca, 6, &format!("{what} Q_sca (MIEV0)"));
                close(o.g, g, 6, &format!("{what} g (MIEV0)"));
            }
        }
    }

    /// Half a unit of the 7th significant digit (Du 2004 prints 7).
    fn close_7_significant(ours: f64, published: f64, what: &str) {
        let tol = 0.5 * 10f64.powf(published.abs().log10().floor() - 6.0) * (1.0 + 1e-9);
        assert!(
            (ours - published).abs() <= tol,
            "{what}: ours {ours:.8e} vs published {published:e} (tolerance {tol:e})"
        );
    }

    #[test]
    fn rayleigh_limit() {
        // Q_sca = 8/3 x^4 |K|^2, Q_abs = 4 x Im K, K = (m^2 - 1)/(m^2 + 2) (Bohren and
        // Huffman eq. 5.8, 5.11); the next terms are O(x^2) relative, so the tolerance is
        // a few x^2 and shrinks by 100 when x does by 10.
        let mut s = SphereSolver::new();
        for m in [c(1.5, 0.0), c(1.33, 0.0), c(2.0 / 1.5, 1e-3), c(1.5, 1.0)] {
            let k = (m * m - 1.0) / (m * m + 2.0);
            for x in [0.01, 0.001] {
                let o = s.optics(x, m).unwrap();
                let q_sca = 8.0 / 3.0 * x.powi(4) * k.norm_sqr();
                let rel = (o.q_sca / q_sca - 1.0).abs();
                assert!(
                    rel < 5.0 * x * x,
                    "m = {m}, x = {x}: Q_sca rel. error {rel:e}"
                );
                if m.im > 0.0 {
                    let q_abs = 4.0 * x * k.im;
                    let rel = (o.q_abs / q_abs - 1.0).abs();
                    assert!(
                        rel < 5.0 * x * x,
                        "m = {m}, x = {x}: Q_abs rel. error {rel:e}"
                    );
                }
                // Rayleigh scattering is symmetric fore and aft: g = O(x^2)
                assert!(o.g.abs() < x * x, "m = {m}, x = {x}: g = {}", o.g);
            }
        }
    }

    #[test]
    fn extinction_paradox() {
        // Q_ext -> 2 for x -> infinity; the edge correction is O(x^(-2/3)) (van de Hulst
        // 1957, sec. 17.4, Nussenzveig 1992): |Q_ext - 2| < 3 x^(-2/3), shrinking with x.
        let mut s = SphereSolver::new();
        for m in [c(1.5, 0.1), c(2.0 / 1.5, 1e-3), c(1.33, 1e-5), c(1.5, 1.0)] {
            let mut last = f64::INFINITY;
            for x in [100.0, 1000.0, 10000.0, 20000.0] {
                let o = s.optics(x, m).unwrap();
                let dev = (o.q_ext - 2.0).abs();
                assert!(
                    dev < 3.0 * x.powf(-2.0 / 3.0),
                    "m = {m}, x = {x}: Q_ext = {}",
                    o.q_ext
                );
                if m.im >= 0.1 {
                    // no resonance ripple when absorbing: monotonic approach
                    assert!(dev < last, "m = {m}, x = {x}");
                }
                last = dev;
            }
        }
    }

    /// Gauss-Legendre nodes and weights on [-1, 1] with `n` points.
    fn rule(n: usize) -> (Vec<f64>, Vec<f64>) {
        let r = gauss_legendre::<f64>(n).unwrap();
        (r.nodes, r.weights)
    }

    #[test]
    fn energy_optical_theorem_sum_rule_and_first_moment() {
        // Independent checks of the series against its own amplitudes:
        // optical theorem Q_ext = 4 Re S(0) / x^2 against Q_sca + Q_abs;
        // |S1|^2 + |S2|^2 is a polynomial of degree 2N in cos theta, so an (N + 2)-point
        // Gauss-Legendre rule integrates the phase function (sum rule: 1) and its first
        // moment (g) exactly, to rounding.
        let mut s = SphereSolver::new();
        for (x, m) in [
            (0.01, c(1.5, 0.0)),
            (1.0, c(1.5, 1.0)),
            (5.213, c(1.55, 0.0)),
            (50.0, c(1.33, 1e-3)),
            (150.0, c(2.0 / 1.5, 1.2e-3 / 1.5)),
            (1000.0, c(1.5, 0.1)),
            (10000.0, c(1.33, 1e-5)),
        ] {
            let o = s.optics(x, m).unwrap();
            assert!(
                ((o.q_sca + o.q_abs) - o.q_ext).abs() <= 1e-14 * o.q_ext,
                "x = {x}: Q_ext = Q_sca + Q_abs"
            );
            let (_, s1, _) = s.amplitudes(x, m, &[1.0]).unwrap();
            let q_ext_theorem = 4.0 * s1[0].re / (x * x);
            let rel = (q_ext_theorem / o.q_ext - 1.0).abs();
            // the optical theorem cancels for tiny non-absorbing spheres (Re S ~ x^6 against
            // Im S ~ x^3): relative 1e-6 there, 1e-10 elsewhere
            let tol = if x < 0.1 { 1e-6 } else { 1e-10 };
            assert!(
                rel < tol,
                "x = {x}, m = {m}: optical theorem {q_ext_theorem} vs {}",
                o.q_ext
            );

            let n = scatrs::mie::default_n_max(x) + 2;
            let (nodes, weights) = rule(n);
            let (_, p) = s.phase_function(x, m, &nodes).unwrap();
            let two_pi = 2.0 * std::f64::consts::PI;
            let total: f64 = two_pi * p.iter().zip(&weights).map(|(p, w)| p * w).sum::<f64>();
            let mean: f64 = two_pi
                * p.iter()
                    .zip(&weights)
                    .zip(&nodes)
                    .map(|((p, w), mu)| p * w * mu)
                    .sum::<f64>();
            // Rounding: the f64 nodes next to cos = 1 are off by half an ulp, which moves the
            // forward peak (slope ~x^4, weights ~1/x^2) by about x^2 2^-54 of the total
            // (scatrs, mie::ValidatedDomain): tolerance 1e-12 + x^2 2^-52.
            let tol = 1e-12 + x * x * f64::EPSILON;
            assert!((total - 1.0).abs() < tol, "x = {x}: int p dOmega = {total}");
            assert!(
                (mean - o.g).abs() < tol,
                "x = {x}: first moment {mean} vs g {}",
                o.g
            );
        }
    }

    #[test]
    fn refuses_unphysical_spheres_in_physical_terms() {
        let e = sphere_optics(-1.0, c(1.5, 0.0)).unwrap_err();
        assert!(e.0.contains("size parameter"), "{e}");
        let e = sphere_optics(1.0, c(1.5, -0.1)).unwrap_err();
        assert!(e.0.contains("gain"), "{e}");
        let e = sphere_optics(1e5, c(1.5, 0.0)).unwrap_err();
        assert!(e.0.contains("validated"), "{e}");
        assert!(sphere_optics(10000.0, c(1.33, 1.0)).is_ok());
    }
}
