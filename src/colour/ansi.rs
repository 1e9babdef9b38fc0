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

/// Source: ANSI C78.377-2008 (and -2017) Table 1, nominal CCT: target CCT and tolerance,
/// target Duv (tolerance +/-0.006 for all).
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
