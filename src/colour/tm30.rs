//! Colour fidelity Rf (CIE 224:2017, identical to IES TM-30-18/20 Rf) and the IES TM-30 gamut
//! index Rg: how the 99 colour evaluation samples (CES) look under the lamp against a
//! reference illuminant of the same CCT, in CAM02-UCS.
//!
//! - CCT with the CIE 1931 2-degree functions; everything else with the 1964 10-degree ones.
//! - Reference: Planckian below 4000 K, CIE daylight above 5000 K, between them a mix of the
//!   two (each normalised to Y = 1), daylight's weight rising linearly from 0 at 4000 K to 1
//!   at 5000 K.
//! - Each source normalised to Y10 = 100; CIECAM02 with D = 1, L_A = 100 cd/m^2, Y_b = 20,
//!   average surround; colour shift dE_i = |J'a'b'(test) - J'a'b'(reference)|.
//! - Rf = 10 ln(1 + exp((100 - 6.73 mean dE) / 10)).
//! - Rg: the CES sorted into 16 hue bins of 22.5 deg by their hue under the reference; the
//!   area of the polygon of the bins' mean (a', b') under the lamp over that under the
//!   reference, times 100.
//!
//! Computed on the 5 nm grid 380-780 nm, which CIE 224:2017 allows, from the lamp's 1 nm
//! samples at those wavelengths.

use super::cam02::{ucs, Viewing};
use super::cct::cct_duv;
use super::daylight::daylight_spd;
use super::planck::planckian_spd;
use super::spd::Spd1nm;
use super::tables::{cmf_1nm, TABLE_START_NM};
use super::tables_5nm::{ces_5nm, cmf10_5nm, CES_ROWS, CES_START_NM};
use super::xyz::Xyz;

/// Scaling constant of Rf (CIE 224:2017 eq. 8; TM-30-15 used 7.54).
const CF: f64 = 6.73;
/// Number of TM-30 hue bins.
pub const HUE_BINS: usize = 16;

/// Colour fidelity and gamut of a light source.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Fidelity {
    /// General colour fidelity index (0-100).
    pub rf: f64,
    /// Gamut index (100: the reference's gamut); `None` if a hue bin holds no sample.
    pub rg: Option<f64>,
    /// The CCT the reference was made at, K.
    pub cct_k: f64,
}

/// The 1 nm spectrum at 380, 385, ..., 780 nm.
fn on_5nm(spd: &Spd1nm) -> Vec<f64> {
    let first = (CES_START_NM - TABLE_START_NM) as usize;
    (0..CES_ROWS).map(|i| spd.values[first + 5 * i]).collect()
}

/// CIE 1931 2-degree XYZ of a 5 nm spectrum (sum over the grid).
fn xyz_2deg(s: &[f64]) -> Xyz {
    let c = cmf_1nm();
    let first = (CES_START_NM - TABLE_START_NM) as usize;
    let mut xyz = Xyz {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    for (i, v) in s.iter().enumerate() {
        let k = c[first + 5 * i].1;
        xyz.x += v * k[0];
        xyz.y += v * k[1];
        xyz.z += v * k[2];
    }
    xyz
}

/// The reference illuminant at `cct_k` on the 5 nm grid.
fn reference(cct_k: f64) -> Option<Vec<f64>> {
    let planck = || on_5nm(&planckian_spd(cct_k));
    let daylight = || daylight_spd(cct_k.min(25_000.0)).map(|d| on_5nm(&d));
    if cct_k < 4000.0 {
        return Some(planck());
    }
    if cct_k > 5000.0 {
        return daylight();
    }
    let (p, d) = (planck(), daylight()?);
    let (yp, yd) = (xyz_2deg(&p).y, xyz_2deg(&d).y);
    let m = (cct_k - 4000.0) / 1000.0;
    Some(
        p.iter()
            .zip(&d)
            .map(|(a, b)| (1.0 - m) * a / yp + m * b / yd)
            .collect(),
    )
}

/// J'a'b' of every CES under the 5 nm spectrum `s`, or `None` without light.
fn appearance(s: &[f64]) -> Option<Vec<[f64; 3]>> {
    let cmf = cmf10_5nm();
    let tri = |r: &dyn Fn(usize) -> f64| {
        let mut t = [0.0; 3];
        for (i, c) in cmf.iter().enumerate() {
            for k in 0..3 {
                t[k] += s[i] * r(i) * c[k];
            }
        }
        t
    };
    let white = tri(&|_| 1.0);
    if !(white[1] > 0.0 && white[1].is_finite()) {
        return None;
    }
    let k = 100.0 / white[1];
    let view = Viewing::new(white.map(|v| v * k), 100.0, 20.0);
    Some(
        ces_5nm()
            .iter()
            .map(|r| ucs(view.jmh(tri(&|i| r[i]).map(|v| v * k))))
            .collect(),
    )
}

/// Rf of a mean colour shift (CIE 224:2017 eq. 8-9).
pub fn rf_of_shift(de: f64) -> f64 {
    10.0 * ((100.0 - CF * de) / 10.0).exp().ln_1p()
}

/// Rg from the samples' J'a'b' under the lamp and the reference.
fn gamut(test: &[[f64; 3]], refr: &[[f64; 3]]) -> Option<f64> {
    let mut sum_t = [[0.0; 2]; HUE_BINS];
    let mut sum_r = [[0.0; 2]; HUE_BINS];
    let mut count = [0usize; HUE_BINS];
    for (t, r) in test.iter().zip(refr) {
        let hue = r[2].atan2(r[1]).to_degrees().rem_euclid(360.0);
        let b = ((hue / 22.5) as usize).min(HUE_BINS - 1);
        count[b] += 1;
        for k in 0..2 {
            sum_t[b][k] += t[k + 1];
            sum_r[b][k] += r[k + 1];
        }
    }
    if count.contains(&0) {
        return None;
    }
    let area = |sum: &[[f64; 2]; HUE_BINS]| {
        let p: Vec<[f64; 2]> = (0..HUE_BINS)
            .map(|b| sum[b].map(|v| v / count[b] as f64))
            .collect();
        (0..HUE_BINS)
            .map(|b| {
                let (u, v) = (p[b], p[(b + 1) % HUE_BINS]);
                0.5 * (u[0] * v[1] - u[1] * v[0])
            })
            .sum::<f64>()
    };
    Some(100.0 * area(&sum_t) / area(&sum_r))
}

/// Rf and Rg of `spd`, or `None` without light or without a CCT.
pub fn fidelity(spd: &Spd1nm) -> Option<Fidelity> {
    let s = on_5nm(spd);
    let c = cct_duv(xyz_2deg(&s).uv_1960()?)?;
    let test = appearance(&s)?;
    let refr = appearance(&reference(c.cct_k)?)?;
    let de: f64 = test
        .iter()
        .zip(&refr)
        .map(|(a, b)| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .sum::<f64>()
        / test.len() as f64;
    Some(Fidelity {
        rf: rf_of_shift(de),
        rg: gamut(&test, &refr),
        cct_k: c.cct_k,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::tables::{illuminant_a, illuminant_d65};
    use crate::colour::tables_5nm::f_series_1nm;

    // Rf, Rg, CCT by the independent implementation colour-science 0.4.7 of the same 5 nm
    // samples (the script that made it is beside it).
    const REFERENCE: &str = include_str!("data/tm30_colour_science.csv");

    /// Sums of Gaussian bands (peak nm, FWHM nm, weight), as in the script's `leds`.
    fn led(name: &str) -> Spd1nm {
        let bands: &[(f64, f64, f64)] = match name {
            "led_455_20+565_110" => &[(455.0, 20.0, 1.0), (565.0, 110.0, 0.75)],
            "led_450_18+545_100+630_80" => &[
                (450.0, 18.0, 1.0),
                (545.0, 100.0, 0.45),
                (630.0, 80.0, 0.35),
            ],
            "led_455_20+535_60+631_12" => {
                &[(455.0, 20.0, 0.5), (535.0, 60.0, 0.3), (631.0, 12.0, 0.9)]
            }
            "led_445_22+590_130" => &[(445.0, 22.0, 1.0), (590.0, 130.0, 0.9)],
            other => panic!("unknown spectrum {other}"),
        };
        Spd1nm::from_fn(|w| {
            bands
                .iter()
                .map(|&(p, f, k)| {
                    let s = f / (8.0 * std::f64::consts::LN_2).sqrt();
                    k * (-0.5 * ((w - p) / s).powi(2)).exp()
                })
                .sum()
        })
    }

    fn spectrum(name: &str) -> Spd1nm {
        match name {
            "A" => Spd1nm::from_table(illuminant_a()),
            "D65" => Spd1nm::from_table(illuminant_d65()),
            f if f.starts_with('F') => Spd1nm {
                values: f_series_1nm(f[1..].parse().unwrap()),
            },
            other => led(other),
        }
    }

    #[test]
    fn agrees_with_colour_science() {
        let mut worst = [0.0f64; 3];
        for line in REFERENCE.lines().filter(|l| !l.starts_with('#')) {
            let v: Vec<&str> = line.split(',').collect();
            let num = |i: usize| v[i].parse::<f64>().unwrap();
            let (cct, rf, rg) = (num(1), num(3), num(4));
            let f = fidelity(&spectrum(v[0])).unwrap();
            let d = [f.rf - rf, f.rg.unwrap() - rg, f.cct_k - cct];
            println!(
                "{:28} Rf {:8.4} ({rf:8.4}) Rg {:8.4} ({rg:8.4}) CCT {:9.2} ({cct:9.2})",
                v[0],
                f.rf,
                f.rg.unwrap(),
                f.cct_k
            );
            for k in 0..3 {
                worst[k] = worst[k].max(d[k].abs());
            }
        }
        println!(
            "largest |difference|: Rf {:.4}, Rg {:.4}, CCT {:.3} K",
            worst[0], worst[1], worst[2]
        );
        // achieved: Rf 0.0015, Rg 0.0013, CCT 0.04 K (colour-science's Ohno 2013 CCT against
        // our exact one; and it rounds the daylight M1, M2 to 3 decimals, we do not)
        assert!(
            worst[0] < 0.005 && worst[1] < 0.005 && worst[2] < 0.1,
            "{worst:?}"
        );
    }

    #[test]
    fn the_reference_itself_is_perfect() {
        // below 4000 K the reference is the black body, above 5000 K daylight; each made
        // at the CCT of the 5 nm sums (2700.03 K for a 2700 K black body)
        for t in [2700.0, 3500.0] {
            let f = fidelity(&planckian_spd(t)).unwrap();
            assert!(
                (f.rf - 100.0).abs() < 1e-3 && (f.rg.unwrap() - 100.0).abs() < 1e-3,
                "{t}: {f:?}"
            );
        }
        for t in [5500.0, 6500.0] {
            let d = fidelity(&daylight_spd(t).unwrap()).unwrap();
            assert!((d.rf - 100.0).abs() < 1e-2, "{t}: {d:?}");
        }
        assert!(fidelity(&Spd1nm::from_fn(|_| 0.0)).is_none());
    }
}
