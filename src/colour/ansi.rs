//! The ANSI C78.377 chromaticity quadrangles of white solid-state lighting: eight nominal
//! CCTs, each a quadrangle bounded by two isotemperature lines (target CCT -/+ tolerance)
//! and two lines at Duv = target -/+ 0.006.
//!
//! The standard tabulates the four corners in (x, y) and joins them by straight lines; here
//! a light is in a bin when its CCT and Duv lie within the same limits, which is that
//! quadrangle with its edges drawn along isotemperature lines and lines of constant Duv
//! instead of chords (they differ only along the constant-Duv edges, which curve with the
//! locus while the chords are straight).

use super::cct::CctDuv;

/// Half-width of every quadrangle in Duv.
pub const DUV_TOLERANCE: f64 = 0.006;

/// One quadrangle: nominal CCT, target CCT, its tolerance (K) and target Duv.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnsiQuadrangle {
    pub nominal_k: u32,
    pub target_cct_k: f64,
    pub cct_tolerance_k: f64,
    pub target_duv: f64,
}

const fn q(
    nominal_k: u32,
    target_cct_k: f64,
    cct_tolerance_k: f64,
    target_duv: f64,
) -> AnsiQuadrangle {
    AnsiQuadrangle {
        nominal_k,
        target_cct_k,
        cct_tolerance_k,
        target_duv,
    }
}

/// ANSI C78.377-2008 Table 1, nominal CCT: target CCT and tolerance, target Duv (tolerance
/// +/-0.006 for all). Checked against the 2008 table of centres and corners in xy as two
/// public copies give it (FireView by MultiTouch Oy, Binning.cpp; a spectrum-report web app's
/// "C78.377-2008, Tolerance Quadrangle"; src/colour/testdata/ansi_c78377_2008.csv): every
/// centre and corner lies at these limits to the rounding of its four decimals (the test
/// below); the standard itself was not read. Later editions (a copy labelled 2015 agrees)
/// keep the CCT limits but centre the Duv limits on a target that varies with CCT
/// (0.0001 at 3045 K, 0.0005 at 3465 K, 0.0015 at 4503 K, 0.0024 at 5665 K), so their
/// quadrangles above 2700 K differ from these by up to 0.0005 in Duv.
pub const QUADRANGLES: [AnsiQuadrangle; 8] = [
    q(2700, 2725.0, 145.0, 0.000),
    q(3000, 3045.0, 175.0, 0.000),
    q(3500, 3465.0, 245.0, 0.000),
    q(4000, 3985.0, 275.0, 0.001),
    q(4500, 4503.0, 243.0, 0.001),
    q(5000, 5028.0, 283.0, 0.002),
    q(5700, 5665.0, 355.0, 0.002),
    q(6500, 6530.0, 510.0, 0.003),
];

impl AnsiQuadrangle {
    /// True when `c` lies in this quadrangle (edges included).
    pub fn contains(&self, c: CctDuv) -> bool {
        (c.cct_k - self.target_cct_k).abs() <= self.cct_tolerance_k
            && (c.duv - self.target_duv).abs() <= DUV_TOLERANCE
    }
}

/// The nominal CCT (K) of the quadrangle `c` lies in, or `None` outside all eight.
pub fn ansi_bin(c: CctDuv) -> Option<u32> {
    QUADRANGLES
        .iter()
        .find(|b| b.contains(c))
        .map(|b| b.nominal_k)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 2008 table's centres and corners, (nominal K, [centre, four corners] in xy).
    fn table_2008() -> Vec<(u32, [[f64; 2]; 5])> {
        include_str!("testdata/ansi_c78377_2008.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("nominal"))
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
                let p = |i: usize| [v[1 + 2 * i], v[2 + 2 * i]];
                (v[0] as u32, [p(0), p(1), p(2), p(3), p(4)])
            })
            .collect()
    }

    fn cct_of_xy([x, y]: [f64; 2]) -> CctDuv {
        let d = -2.0 * x + 12.0 * y + 3.0;
        crate::colour::cct_duv([4.0 * x / d, 6.0 * y / d]).unwrap()
    }

    /// The most CCT and Duv move within the box of half the table's last digit around `xy`
    /// (a smooth map over so small a box is linear: its extremes are at the corners).
    fn rounding(xy: [f64; 2]) -> (f64, f64) {
        let c = cct_of_xy(xy);
        let mut worst = (0.0f64, 0.0f64);
        for (dx, dy) in [(5e-5, 5e-5), (-5e-5, 5e-5), (5e-5, -5e-5), (-5e-5, -5e-5)] {
            let m = cct_of_xy([xy[0] + dx, xy[1] + dy]);
            worst.0 = worst.0.max((m.cct_k - c.cct_k).abs());
            worst.1 = worst.1.max((m.duv - c.duv).abs());
        }
        worst
    }

    #[test]
    fn quadrangles_match_the_published_2008_centres_and_corners() {
        let table = table_2008();
        assert_eq!(table.len(), QUADRANGLES.len());
        for ((nominal, pts), q) in table.iter().zip(QUADRANGLES) {
            assert_eq!(*nominal, q.nominal_k);
            let t = (q.target_cct_k, q.cct_tolerance_k, q.target_duv);
            // centre, then corners: upper warm, upper cool, lower cool, lower warm
            let want = [
                (t.0, t.2),
                (t.0 - t.1, t.2 + DUV_TOLERANCE),
                (t.0 + t.1, t.2 + DUV_TOLERANCE),
                (t.0 + t.1, t.2 - DUV_TOLERANCE),
                (t.0 - t.1, t.2 - DUV_TOLERANCE),
            ];
            for (p, (cct, duv)) in pts.iter().zip(want) {
                let (c, (tol_k, tol_duv)) = (cct_of_xy(*p), rounding(*p));
                println!(
                    "{nominal} K {p:?}: {:.1} K {:+.5} (want {cct} K {duv:+.4})",
                    c.cct_k, c.duv
                );
                assert!((c.cct_k - cct).abs() <= tol_k, "{nominal} K {p:?}: {c:?}");
                assert!((c.duv - duv).abs() <= tol_duv, "{nominal} K {p:?}: {c:?}");
            }
            // a tenth of the way in from each corner is in the bin, a tenth out is not
            let at = |p: [f64; 2], s: f64| {
                let c = pts[0];
                cct_of_xy([c[0] + s * (p[0] - c[0]), c[1] + s * (p[1] - c[1])])
            };
            for p in &pts[1..] {
                assert!(q.contains(at(*p, 0.9)), "{nominal} K {p:?}");
                assert!(!q.contains(at(*p, 1.1)), "{nominal} K {p:?}");
            }
        }
    }

    #[test]
    fn bins_tile_the_range_and_centres_fall_in_their_own() {
        for w in QUADRANGLES.windows(2) {
            let gap = (w[1].target_cct_k - w[1].cct_tolerance_k)
                - (w[0].target_cct_k + w[0].cct_tolerance_k);
            assert!(gap.abs() <= 1.0, "{w:?}: gap {gap} K");
        }
        for b in QUADRANGLES {
            let c = CctDuv {
                cct_k: b.target_cct_k,
                duv: b.target_duv,
            };
            assert_eq!(ansi_bin(c), Some(b.nominal_k));
        }
        let off = |cct_k, duv| ansi_bin(CctDuv { cct_k, duv });
        assert_eq!(off(3000.0, 0.0061), None);
        assert_eq!(off(2500.0, 0.0), None);
        assert_eq!(off(7100.0, 0.003), None);
        assert_eq!(off(2871.0, 0.0), Some(3000));
    }
}
