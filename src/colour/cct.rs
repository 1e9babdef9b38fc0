//! Correlated colour temperature (CCT) and Duv, the distance from the Planckian locus.
//!
//! CIE 15:2018 (sec. 9.5) defines the CCT as the temperature of the Planckian radiator whose
//! chromaticity is nearest to the stimulus in the CIE 1960 UCS (u, v), and Duv as that
//! distance, positive above the locus (towards green) and negative below (towards purple).
//! Ohno (2014, LEUKOS 10:47) computes it with a cascade of tables and a parabolic fit; here
//! the same definition is solved directly: the nearest point of a 1 % table of the locus
//! (1000-100000 K, `locus_table`) brackets the minimum, and a root search on ln T over the
//! two neighbouring intervals finds the point where the distance stops falling, first on the
//! table's Hermite interpolation (no evaluation of Planck's law), then by the secant method
//! on the exact locus (Planck's law and the 1 nm CIE 1931 functions) from that estimate.
//! It converges to a relative 1e-13 in T, far below Ohno's 1 K target, so Planckian stimuli
//! return their own temperature. (Golden-section search on the distance, the fallback where
//! there is no sign change, needed about 50 evaluations of the locus; the root search on the
//! exact locus alone about 7; with the table's estimate first, 3. It matters for a CCT per
//! map pixel.)

use super::bracketed_root::illinois;
use super::locus_table::{locus_table, LocusRow};
use super::planck::{planckian_uv, planckian_uv_with_slope};
use std::cell::Cell;

/// Lowest temperature searched, K.
pub const CCT_MIN_K: f64 = 1000.0;
/// Highest temperature searched, K.
pub const CCT_MAX_K: f64 = 100_000.0;
/// |Duv| beyond which CIE 15 considers a CCT meaningless.
pub const DUV_LIMIT: f64 = 0.05;

/// A correlated colour temperature and the signed distance from the locus.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CctDuv {
    /// Correlated colour temperature, K.
    pub cct_k: f64,
    /// Signed distance from the Planckian locus in CIE 1960 (u, v); positive above it.
    pub duv: f64,
}

/// How fast the distance from `uv` to the locus falls with ln T at the locus point `p`
/// whose slope is `slope`: (uv - p) . dp/d ln T, zero at the nearest point.
fn falling(uv: [f64; 2], p: [f64; 2], slope: [f64; 2]) -> f64 {
    (uv[0] - p[0]) * slope[0] + (uv[1] - p[1]) * slope[1]
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// The table's three rows around its point nearest `uv`, with the root search's bracket:
/// (ln T, `falling`) at the outer two, exact from the table.
struct Bracket {
    rows: &'static [LocusRow],
    lo: (f64, f64),
    hi: (f64, f64),
}

/// The bracket about `uv`'s nearest table point; `None` where that is an end of the table.
fn bracket(uv: [f64; 2]) -> Option<Bracket> {
    let table = locus_table();
    let nearest = (0..table.len())
        .min_by(|&a, &b| dist2(uv, table[a].uv).total_cmp(&dist2(uv, table[b].uv)))
        .expect("non-empty table");
    if nearest == 0 || nearest == table.len() - 1 {
        return None;
    }
    let end = |r: &LocusRow| (r.ln_t, falling(uv, r.uv, r.slope));
    Some(Bracket {
        rows: &table[nearest - 1..=nearest + 1],
        lo: end(&table[nearest - 1]),
        hi: end(&table[nearest + 1]),
    })
}

/// CCT and Duv of a CIE 1960 chromaticity `uv`. Returns `None` for a non-finite input or when
/// the nearest locus point lies at the end of the searched range (1000 or 100000 K), where
/// the stimulus is too far from any white for a CCT to mean anything (a saturated blue, say).
/// A result with |Duv| > [`DUV_LIMIT`] is returned but is, by CIE 15, not a proper CCT.
pub fn cct_duv(uv: [f64; 2]) -> Option<CctDuv> {
    if !(uv[0].is_finite() && uv[1].is_finite()) {
        return None;
    }
    let b = bracket(uv)?;
    let (lo, hi) = (b.lo, b.hi);
    // the last exact point evaluated, kept for Duv
    let last = Cell::new((f64::NAN, [0.0; 2]));
    // the nearest point is where the distance stops falling
    let at = |ln_t: f64| {
        let (p, slope) = planckian_uv_with_slope(ln_t.exp());
        last.set((ln_t, p));
        falling(uv, p, slope)
    };
    let ln_t = refine(&at, uv, &b)
        .or_else(|| illinois(at, lo, hi, 1e-13))
        .unwrap_or_else(|| {
            // no sign change (the distance not unimodal there): search the distance itself
            let f = |ln_t: f64| dist2(uv, planckian_uv(ln_t.exp()));
            super::golden::minimise(f, lo.0, hi.0, 1e-12)
        });
    let t = ln_t.exp();
    let p = match last.get() {
        (x, p) if x == ln_t => p,
        _ => planckian_uv(t),
    };
    // Sign from the side of the locus: the locus runs from high u (warm) to low u (cold)
    // with v roughly level, so "above" is the side of larger v at the nearest point.
    let d = dist2(uv, p).sqrt();
    let duv = if uv[1] >= p[1] { d } else { -d };
    Some(CctDuv { cct_k: t, duv })
}

/// Where the distance from `uv` stops falling: first on the table's Hermite locus over the
/// bracket's three rows, then by the secant method on the exact locus `at` from that estimate and a
/// point 1e-9 beside it in ln T. The estimate is off by about 1e-10 (the table's points by at
/// most 2e-11 in (u, v)), so the secant converges in two or three exact evaluations instead
/// of the seven of a search over the whole bracket (regula falsi from a bracket with one end
/// that close to the root halves its distance per step instead). `None` where a step would
/// leave the bracket or it does not converge: the caller searches the bracket then.
fn refine(at: &impl Fn(f64) -> f64, uv: [f64; 2], b: &Bracket) -> Option<f64> {
    let rows = b.rows;
    let on_table = |ln_t: f64| {
        let a = if ln_t < rows[1].ln_t { 0 } else { 1 };
        let (p, slope) = super::locus_table::between(&rows[a], &rows[a + 1], ln_t);
        falling(uv, p, slope)
    };
    let (min, max) = (b.lo.0.min(b.hi.0), b.lo.0.max(b.hi.0));
    let mut x0 = illinois(on_table, b.lo, b.hi, 1e-12)?;
    let mut f0 = at(x0);
    let mut x1 = x0 + 1e-9;
    let mut f1 = at(x1);
    for _ in 0..6 {
        if f1 == f0 {
            return None;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        if !(x2 > min && x2 < max) {
            return None;
        }
        if (x2 - x1).abs() < 1e-13 {
            // within 1e-13 of the root: the point last evaluated, whose locus point the
            // caller keeps for Duv
            return Some(x1);
        }
        (x0, f0) = (x1, f1);
        x1 = x2;
        f1 = at(x2);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::planck::planckian_spd;
    use crate::colour::spd::Spd1nm;
    use crate::colour::tables::{illuminant_a, illuminant_d65};
    use crate::colour::Xyz;

    fn of_xy(x: f64, y: f64) -> CctDuv {
        let xyz = Xyz {
            x: x / y,
            y: 1.0,
            z: (1.0 - x - y) / y,
        };
        cct_duv(xyz.uv_1960().unwrap()).unwrap()
    }

    #[test]
    fn planckian_spectra_give_their_own_temperature() {
        // The locus is computed by the same path as the stimulus, so the only error is the
        // search's: it stops once its step in ln T falls below 1e-13, superlinearly, so the
        // error is below the last step (measured: at most 2.2e-14 over 1100-90000 K). The
        // bound is ten times that step; Duv is then the locus's distance over it, du/dlnT ~
        // 0.1 times 1e-12 (measured: at most 3.6e-16).
        for t in [
            1100.0, 2000.0, 3000.0, 4000.0, 6500.0, 10_000.0, 25_000.0, 90_000.0,
        ] {
            let c = cct_duv(planckian_spd(t).xyz().uv_1960().unwrap()).unwrap();
            let rel = (c.cct_k / t).ln();
            println!("Planck {t} K: ln(CCT / T) {rel:.2e}, Duv {:.2e}", c.duv);
            assert!(rel.abs() < 1e-12, "{t}: {c:?}");
            assert!(c.duv.abs() < 1e-13, "{t}: {c:?}");
        }
    }

    #[test]
    fn planckian_through_a_64_bin_grid() {
        // The path the simulator takes: binned power, bin-averaged CMFs (380-780 nm, 64 bins).
        let edges: Vec<f64> = (0..=64).map(|i| 380.0 + 6.25 * i as f64).collect();
        let cmf = crate::colour::BinnedCmf::new(&edges);
        for t in [3000.0, 4000.0, 6500.0] {
            let p: Vec<f64> = edges
                .windows(2)
                .map(|e| {
                    (0..100)
                        .map(|k| {
                            let w = e[0] + (k as f64 + 0.5) * (e[1] - e[0]) / 100.0;
                            crate::colour::planck::planck_exitance_w_per_m2_nm(w, t) * (e[1] - e[0])
                                / 100.0
                        })
                        .sum()
                })
                .collect();
            let c = cct_duv(cmf.xyz(&p).uv_1960().unwrap()).unwrap();
            println!(
                "Planck {t} K, 64 bins: CCT {:.3} K, Duv {:.2e}",
                c.cct_k, c.duv
            );
            assert!(
                (c.cct_k - t).abs() < 5.0 && c.duv.abs() < 2e-4,
                "{t}: {c:?}"
            );
        }
    }

    #[test]
    fn illuminant_a_is_2856k() {
        // Published CCT of A: 2856 K (2848 K with c2 = 1.435e-2, i.e. 2855.5 K with ITS-90).
        let c = cct_duv(Spd1nm::from_table(illuminant_a()).xyz().uv_1960().unwrap()).unwrap();
        println!("A: CCT {:.2} K, Duv {:.2e}", c.cct_k, c.duv);
        assert!((c.cct_k - 2855.5).abs() < 1.0, "{c:?}");
        assert!(c.duv.abs() < 1e-4, "{c:?}");
    }

    #[test]
    fn d65_is_6504k_above_the_locus() {
        // Published: D65 CCT 6504 K, Duv +0.0032.
        let c = cct_duv(
            Spd1nm::from_table(illuminant_d65())
                .xyz()
                .uv_1960()
                .unwrap(),
        )
        .unwrap();
        println!("D65: CCT {:.2} K, Duv {:.5}", c.cct_k, c.duv);
        assert!((c.cct_k - 6504.0).abs() < 2.0, "{c:?}");
        assert!((c.duv - 0.0032).abs() < 1e-4, "{c:?}");
        // From the published chromaticity (0.31271, 0.32902): 6504 K.
        let c = of_xy(0.31271, 0.32902);
        assert!((c.cct_k - 6504.0).abs() < 2.0, "{c:?}");
    }

    #[test]
    fn published_fluorescent_ccts() {
        // CIE 15:2004 Table T.8.2: F2 (0.3721, 0.3751) 4230 K; F7 (0.3129, 0.3292) 6500 K;
        // F11 (0.3805, 0.3769) 4000 K (published to 10 K).
        for (x, y, t) in [
            (0.3721, 0.3751, 4230.0),
            (0.3129, 0.3292, 6500.0),
            (0.3805, 0.3769, 4000.0),
        ] {
            let c = of_xy(x, y);
            println!("({x}, {y}): CCT {:.1} K, Duv {:.5}", c.cct_k, c.duv);
            assert!((c.cct_k - t).abs() < 15.0, "{x},{y}: {c:?}");
        }
    }

    #[test]
    fn below_the_locus_is_negative_and_saturated_blue_has_none() {
        let c = of_xy(0.30, 0.28);
        assert!(c.duv < 0.0, "{c:?}");
        let blue = Xyz {
            x: 0.16,
            y: 0.02,
            z: 0.82,
        };
        let r = cct_duv(blue.uv_1960().unwrap());
        assert!(r.is_none_or(|c| c.duv.abs() > DUV_LIMIT), "{r:?}");
        assert_eq!(cct_duv([f64::NAN, 0.3]), None);
    }

    #[test]
    fn the_table_estimate_leaves_three_exact_evaluations() {
        let points = [
            [0.20, 0.31],
            [0.22, 0.33],
            [0.25, 0.35],
            [0.30, 0.36],
            [0.19, 0.29],
        ];
        let (mut most, mut worst) = (0, 0.0f64);
        for uv in points.into_iter().chain(
            [2000.0, 4000.0, 6500.0, 20000.0].map(|t| planckian_spd(t).xyz().uv_1960().unwrap()),
        ) {
            let b = bracket(uv).unwrap();
            let calls = Cell::new(0);
            let at = |ln_t: f64| {
                calls.set(calls.get() + 1);
                let (p, slope) = planckian_uv_with_slope(ln_t.exp());
                falling(uv, p, slope)
            };
            let fast = refine(&at, uv, &b).unwrap();
            most = most.max(calls.get());
            let n = calls.get();
            let full = illinois(at, b.lo, b.hi, 1e-15).unwrap();
            println!("{uv:?}: {n} evaluations, {:.1e}", fast - full);
            worst = worst.max((fast - full).abs());
        }
        println!(
            "at most {most} exact evaluations; largest difference from the full search {worst:.1e}"
        );
        assert!(most <= 3, "{most} evaluations");
        assert!(worst < 1e-12, "{worst:e}");
    }
}
