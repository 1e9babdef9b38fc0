//! The bispectral matrix of a fluorescent surface (docs/model.md, "Fluorescent surfaces"):
//! power reflected, and for a film transmitted, into each outgoing bin j per unit power
//! incident in bin k. Checked on construction (finite, non-negative, R + T <= 1 per
//! incident bin, Stokes within a tolerance); applied to a polychromatic row as a
//! row-times-matrix product and sampled bin by bin for a monochromatic photon.

/// Largest excess of an incident bin's total R + T over 1 taken as rounding.
pub const TOTAL_TOLERANCE: f64 = 1e-9;

/// Largest power an incident bin may send into bins below it (anti-Stokes) before the
/// matrix is refused: a fraction of the incident power. Resampling a matrix onto a grid that
/// does not line up with its own bins moves up to half a bin of power either way, so the
/// check is made on the matrix's own bins.
pub const ANTI_STOKES_TOLERANCE: f64 = 1e-6;

/// Which way a packet leaves a bispectral surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Leaving {
    /// Back to the side it came from.
    Reflected,
    /// Through to the other side (films only).
    Transmitted,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Bispectral {
    pub bins: usize,
    /// `reflected[k * bins + j]`: power reflected into bin j per unit power incident in k.
    pub reflected: Vec<f64>,
    /// As `reflected`, transmitted; all zero for an opaque surface.
    pub transmitted: Vec<f64>,
    /// Whether the surface transmits at all (a film).
    pub film: bool,
    /// Per incident bin, the column total: reflected plus transmitted power.
    pub total: Vec<f64>,
    /// Per incident bin, the cumulative distribution over its `2 * bins` outcomes (reflected
    /// into 0..bins, then transmitted into 0..bins), normalised to 1 (all 0 where the total is).
    cdf: Vec<f64>,
}

impl Bispectral {
    /// From matrices indexed `[k * bins + j]` (incident k, outgoing j); `transmitted` is
    /// `None` for an opaque surface. Errors say which rule an incident bin breaks, at
    /// `lambda_nm` (the bins' centres).
    pub fn new(
        lambda_nm: &[f64],
        reflected: Vec<f64>,
        transmitted: Option<Vec<f64>>,
        allow_anti_stokes: bool,
    ) -> Result<Self, String> {
        let nb = lambda_nm.len();
        let film = transmitted.is_some();
        let transmitted = transmitted.unwrap_or_else(|| vec![0.0; nb * nb]);
        if reflected.len() != nb * nb || transmitted.len() != nb * nb {
            return Err(format!("the matrices must be {nb} x {nb}"));
        }
        let mut total = vec![0.0; nb];
        let mut cdf = vec![0.0; nb * 2 * nb];
        for k in 0..nb {
            let r = &reflected[k * nb..(k + 1) * nb];
            let t = &transmitted[k * nb..(k + 1) * nb];
            check_column(lambda_nm, k, r, t, allow_anti_stokes)?;
            let sum: f64 = r.iter().chain(t).sum();
            total[k] = sum;
            let mut acc = 0.0;
            for (o, x) in r.iter().chain(t).enumerate() {
                acc += x;
                cdf[k * 2 * nb + o] = if sum > 0.0 { acc / sum } else { 0.0 };
            }
            // exactly 1 from the last possible outcome on, so rounding never lets a draw
            // fall past it onto an outcome of zero probability
            let last = t.iter().rposition(|x| *x > 0.0).map(|j| nb + j);
            if let Some(last) = last.or_else(|| r.iter().rposition(|x| *x > 0.0)) {
                cdf[k * 2 * nb + last..(k + 1) * 2 * nb].fill(1.0);
            }
        }
        Ok(Self {
            bins: nb,
            reflected,
            transmitted,
            film,
            total,
            cdf,
        })
    }

    /// A monochromatic photon incident in bin `k`: its outgoing way and bin, drawn with
    /// probability `M[k][j] / total[k]` by inverse CDF from a uniform `u`; `None` where the
    /// surface returns nothing of bin k.
    pub fn sample(&self, k: usize, u: f64) -> Option<(Leaving, usize)> {
        if !(self.total[k] > 0.0) {
            return None;
        }
        let nb = self.bins;
        let cdf = &self.cdf[k * 2 * nb..(k + 1) * 2 * nb];
        // the first outcome whose cumulative probability exceeds u, skipping empty ones
        let o = cdf.partition_point(|&c| c <= u).min(2 * nb - 1);
        Some(if o < nb {
            (Leaving::Reflected, o)
        } else {
            (Leaving::Transmitted, o - nb)
        })
    }

    /// The probability `sample` gives to leaving `way` in bin `j` from incident bin `k`.
    pub fn pdf(&self, k: usize, way: Leaving, j: usize) -> f64 {
        if !(self.total[k] > 0.0) {
            return 0.0;
        }
        self.matrix(way)[k * self.bins + j] / self.total[k]
    }

    /// Per incident bin, the reflected power (all outgoing bins).
    pub fn reflected_totals(&self) -> Vec<f64> {
        self.reflected
            .chunks(self.bins)
            .map(|r| r.iter().sum())
            .collect()
    }

    pub fn matrix(&self, way: Leaving) -> &[f64] {
        match way {
            Leaving::Reflected => &self.reflected,
            Leaving::Transmitted => &self.transmitted,
        }
    }

    /// A polychromatic row `s` (power fractions): the reflected and transmitted rows,
    /// `out_j = sum_k s_k M[k][j]`, and their sums.
    pub fn apply_row(&self, s: &[f64], out_r: &mut [f64], out_t: &mut [f64]) -> (f64, f64) {
        let nb = self.bins;
        out_r.fill(0.0);
        out_t.fill(0.0);
        for (k, &sk) in s.iter().enumerate() {
            if sk == 0.0 {
                continue;
            }
            let r = &self.reflected[k * nb..(k + 1) * nb];
            for (o, m) in out_r.iter_mut().zip(r) {
                *o += sk * m;
            }
            if self.film {
                let t = &self.transmitted[k * nb..(k + 1) * nb];
                for (o, m) in out_t.iter_mut().zip(t) {
                    *o += sk * m;
                }
            }
        }
        (out_r.iter().sum(), out_t.iter().sum())
    }
}

/// The rules for incident bin `k` with reflected row `r` and transmitted row `t`.
fn check_column(
    lambda_nm: &[f64],
    k: usize,
    r: &[f64],
    t: &[f64],
    allow_anti_stokes: bool,
) -> Result<(), String> {
    let at = lambda_nm[k];
    if let Some(x) = r.iter().chain(t).find(|x| !(x.is_finite() && **x >= 0.0)) {
        return Err(format!(
            "incident {at:.2} nm: entry {x} is negative or not finite"
        ));
    }
    let sum: f64 = r.iter().chain(t).sum();
    if sum > 1.0 + TOTAL_TOLERANCE {
        return Err(format!(
            "incident {at:.2} nm: reflected plus transmitted power is {sum:.9} of the incident, more than 1"
        ));
    }
    if !allow_anti_stokes {
        let below: f64 = r[..k].iter().chain(&t[..k]).sum();
        if below > ANTI_STOKES_TOLERANCE {
            let j = (0..k).find(|&j| r[j] + t[j] > 0.0).unwrap_or(0);
            return Err(format!(
                "anti-Stokes: incident {at:.2} nm sends {below:.3e} of its power below itself (down to {:.2} nm), more than {ANTI_STOKES_TOLERANCE:e} (set allow_anti_stokes = true if the material really does)",
                lambda_nm[j]
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    //! The checks refuse what they must, the polychromatic product is the matrix, and the
    //! monochromatic sampler draws each (way, bin) with its column share (chi-square per
    //! incident bin, Sidak over the bins).

    use super::*;
    use crate::rng::BatchRng;
    use crate::stats::chi2::chi2_test;

    const LAMBDA: [f64; 4] = [450.0, 500.0, 550.0, 600.0];

    /// A film: each bin keeps 0.3 reflected, 0.2 transmitted in itself, and sends a share of
    /// the rest to longer bins (0.1 reflected, 0.15 transmitted per longer bin, cut to fit).
    fn film() -> Bispectral {
        let nb = LAMBDA.len();
        let (mut r, mut t) = (vec![0.0; nb * nb], vec![0.0; nb * nb]);
        for k in 0..nb {
            r[k * nb + k] = 0.3;
            t[k * nb + k] = 0.2;
            for j in k + 1..nb.min(k + 3) {
                r[k * nb + j] = 0.1;
                t[k * nb + j] = 0.15;
            }
        }
        Bispectral::new(&LAMBDA, r, Some(t), false).unwrap()
    }

    #[test]
    fn refuses_gain_negatives_and_anti_stokes() {
        let nb = 4;
        let mut r = vec![0.0; nb * nb];
        r[5] = 0.7; // incident 500 nm, reflected in place
        let mut t = vec![0.0; nb * nb];
        t[5] = 0.4; // ... and transmitted: 1.1 in all
        let e = Bispectral::new(&LAMBDA, r.clone(), Some(t), false).unwrap_err();
        assert!(e.contains("500.00 nm") && e.contains("more than 1"), "{e}");
        let mut neg = r.clone();
        neg[6] = -0.1;
        let e = Bispectral::new(&LAMBDA, neg, None, false).unwrap_err();
        assert!(e.contains("negative"), "{e}");
        let mut nan = r.clone();
        nan[0] = f64::NAN;
        assert!(Bispectral::new(&LAMBDA, nan, None, false).is_err());
        let mut anti = r.clone();
        anti[4] = 0.01; // incident 500 nm reflected at 450 nm
        let e = Bispectral::new(&LAMBDA, anti.clone(), None, false).unwrap_err();
        assert!(e.contains("anti-Stokes") && e.contains("450.00 nm"), "{e}");
        assert!(Bispectral::new(&LAMBDA, anti.clone(), None, true).is_ok());
        // within the tolerance: accepted
        anti[4] = 0.5 * ANTI_STOKES_TOLERANCE;
        assert!(Bispectral::new(&LAMBDA, anti, None, false).is_ok());
    }

    #[test]
    fn the_row_product_is_the_matrix() {
        let m = film();
        let s = [0.1, 0.2, 0.3, 0.4];
        let (mut r, mut t) = (vec![0.0; 4], vec![0.0; 4]);
        let (sr, st) = m.apply_row(&s, &mut r, &mut t);
        for j in 0..4 {
            let er: f64 = (0..4).map(|k| s[k] * m.reflected[k * 4 + j]).sum();
            let et: f64 = (0..4).map(|k| s[k] * m.transmitted[k * 4 + j]).sum();
            assert!((r[j] - er).abs() < 1e-15 && (t[j] - et).abs() < 1e-15);
        }
        let total: f64 = (0..4).map(|k| s[k] * m.total[k]).sum();
        assert!((sr + st - total).abs() < 1e-15);
    }

    #[test]
    fn the_sampler_draws_each_outcome_with_its_share() {
        let m = film();
        let nb = m.bins;
        let n = 200_000;
        for k in 0..nb {
            let mut counts = vec![0.0; 2 * nb];
            let mut rng = BatchRng::for_photon(11, k as u64);
            for _ in 0..n {
                let (way, j) = m.sample(k, rng.uniform()).unwrap();
                let o = if way == Leaving::Reflected { j } else { nb + j };
                counts[o] += 1.0;
            }
            let expected: Vec<f64> = (0..2 * nb)
                .map(|o| {
                    let (way, j) = if o < nb {
                        (Leaving::Reflected, o)
                    } else {
                        (Leaving::Transmitted, o - nb)
                    };
                    n as f64 * m.pdf(k, way, j)
                })
                .collect();
            // outcomes of zero probability are never drawn
            for o in 0..2 * nb {
                if expected[o] == 0.0 {
                    assert_eq!(counts[o], 0.0, "bin {k}, outcome {o}");
                }
            }
            let res = chi2_test(&counts, &expected, 5.0, 0.01, nb);
            assert!(res.passed, "incident bin {k}\n{}", res.table);
        }
    }

    #[test]
    fn a_draw_next_to_one_lands_on_a_possible_outcome() {
        // thirds do not sum to 1 exactly; the largest uniform below 1 must still pick one
        let mut r = vec![0.0; 16];
        r[0] = 0.1;
        r[1] = 0.1;
        r[2] = 0.1;
        let m = Bispectral::new(&LAMBDA, r, Some(vec![0.0; 16]), false).unwrap();
        let (way, j) = m.sample(0, 1.0 - f64::EPSILON / 2.0).unwrap();
        assert_eq!((way, j), (Leaving::Reflected, 2));
    }

    #[test]
    fn nothing_returned_samples_nothing() {
        let m = Bispectral::new(&LAMBDA, vec![0.0; 16], None, false).unwrap();
        assert!(m.sample(2, 0.5).is_none());
        assert_eq!(m.pdf(2, Leaving::Reflected, 2), 0.0);
    }
}
