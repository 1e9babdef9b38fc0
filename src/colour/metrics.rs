//! The quantities a lighting engineer reads off a spectrum, from power per bin of the
//! simulation grid: radiant and luminous flux, luminous efficacy of radiation, xy, u'v', CCT,
//! Duv, the colour rendering index Ra and the special indices R9-R14, the fidelity and gamut
//! indices Rf and Rg, the ANSI C78.377 bin, and the blue-to-converted power ratio.

use super::ansi::ansi_bin;
use super::cct::cct_duv;
use super::cmf::{BinnedCmf, KM_LM_PER_W};
use super::cri::colour_rendering;
use super::spd::Spd1nm;
use super::tm30::fidelity;

/// Wavelength (nm) separating the die's blue from phosphor-converted light in the
/// blue-to-converted ratio: the valley between a 450-460 nm die and a Ce:YAG-like band.
pub const BLUE_SPLIT_NM: f64 = 500.0;

/// Photometric and colorimetric figures of one spectrum. `None` where undefined (no light,
/// or too far from white for a CCT).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LightMetrics {
    /// Radiant flux, W.
    pub power_w: f64,
    /// Luminous flux, lm (683 lm/W times the V-weighted power).
    pub flux_lm: f64,
    /// Luminous efficacy of radiation, lm/W (flux_lm / power_w).
    pub ler_lm_per_w: Option<f64>,
    /// CIE 1931 xy.
    pub xy: Option<[f64; 2]>,
    /// CIE 1976 u'v'.
    pub uv_prime: Option<[f64; 2]>,
    /// Correlated colour temperature, K.
    pub cct_k: Option<f64>,
    /// Distance from the Planckian locus (CIE 1960 uv), positive above.
    pub duv: Option<f64>,
    /// CIE 13.3 general colour rendering index.
    pub ra: Option<f64>,
    /// CIE 13.3 special index R9 (strong red).
    pub r9: Option<f64>,
    /// CIE 13.3 special indices R9-R14 (red, yellow, green, blue, skin, leaf).
    pub r9_r14: Option<[f64; 6]>,
    /// CIE 224:2017 / IES TM-30 colour fidelity index Rf.
    pub rf: Option<f64>,
    /// IES TM-30 gamut index Rg.
    pub rg: Option<f64>,
    /// Nominal CCT (K) of the ANSI C78.377 quadrangle the light falls in, if any.
    pub ansi_bin_k: Option<u32>,
    /// Power below [`BLUE_SPLIT_NM`] over power above it.
    pub blue_to_converted: Option<f64>,
}

/// Power below and above `split_nm` of a binned spectrum; a bin straddling the split is
/// divided in proportion to its width on each side.
pub fn split_power(edges_nm: &[f64], power_per_bin: &[f64], split_nm: f64) -> (f64, f64) {
    let mut below = 0.0;
    let mut above = 0.0;
    for (e, p) in edges_nm.windows(2).zip(power_per_bin) {
        let f = ((split_nm - e[0]) / (e[1] - e[0])).clamp(0.0, 1.0);
        below += p * f;
        above += p * (1.0 - f);
    }
    (below, above)
}

/// All the figures of a spectrum given as power per bin (W) of the grid with `edges_nm`,
/// whose bin-averaged colour-matching functions are `cmf`.
pub fn light_metrics(cmf: &BinnedCmf, edges_nm: &[f64], power_per_bin: &[f64]) -> LightMetrics {
    let xyz = cmf.xyz(power_per_bin);
    let power_w: f64 = power_per_bin.iter().sum();
    let flux_lm = KM_LM_PER_W * xyz.y;
    let c = xyz.uv_1960().and_then(cct_duv);
    let (blue, converted) = split_power(edges_nm, power_per_bin, BLUE_SPLIT_NM);
    let spd = Spd1nm::from_bins(edges_nm, power_per_bin);
    let cr = colour_rendering(&spd);
    let fid = fidelity(&spd);
    LightMetrics {
        power_w,
        flux_lm,
        ler_lm_per_w: (power_w > 0.0).then(|| flux_lm / power_w),
        xy: xyz.chromaticity(),
        uv_prime: xyz.uv_prime(),
        cct_k: c.map(|c| c.cct_k),
        duv: c.map(|c| c.duv),
        ra: cr.as_ref().map(|r| r.ra),
        r9: cr.as_ref().map(|r| r.r[8]),
        r9_r14: cr.as_ref().map(|r| [8, 9, 10, 11, 12, 13].map(|i| r.r[i])),
        rf: fid.as_ref().map(|f| f.rf),
        rg: fid.and_then(|f| f.rg),
        ansi_bin_k: c.and_then(ansi_bin),
        blue_to_converted: (converted > 0.0).then(|| blue / converted),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monochromatic_555_is_683_lm_per_w() {
        let edges = [554.5, 555.5];
        let m = light_metrics(&BinnedCmf::new(&edges), &edges, &[2.0]);
        assert!((m.flux_lm - 1366.0).abs() < 1.0, "{m:?}");
        assert!((m.ler_lm_per_w.unwrap() - 683.0).abs() < 0.5);
        assert_eq!(m.blue_to_converted, Some(0.0));
    }

    #[test]
    fn split_power_divides_a_straddling_bin() {
        let (b, a) = split_power(&[480.0, 490.0, 510.0], &[1.0, 2.0], 500.0);
        assert_eq!((b, a), (2.0, 1.0));
    }

    #[test]
    fn planckian_spectrum_on_a_grid() {
        let edges: Vec<f64> = (0..=94).map(|i| 360.0 + 5.0 * i as f64).collect();
        let p: Vec<f64> = edges
            .windows(2)
            .map(|e| 5.0 * crate::colour::planck::planck_exitance_w_per_m2_nm(e[0] + 2.5, 4000.0))
            .collect();
        let m = light_metrics(&BinnedCmf::new(&edges), &edges, &p);
        println!("{m:?}");
        assert!((m.cct_k.unwrap() - 4000.0).abs() < 5.0, "{m:?}");
        assert!(m.ra.unwrap() > 99.0, "{m:?}");
    }
}
