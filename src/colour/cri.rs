//! The CIE colour rendering index (CIE 13.3-1995): how far the colours of the eight test
//! samples TCS01-TCS08 under the lamp are from their colours under a reference illuminant of
//! the same CCT, after a von Kries adaptation in the CIE 1960 UCS, measured in CIE 1964
//! U*V*W*. `R_i = 100 - 4.6 dE_i`; the general index Ra is the mean of R1-R8.
//!
//! Reference: the Planckian radiator below 5000 K, CIE daylight at and above (CIE 13.3
//! sec. 5.2). Everything is computed at 1 nm from 360 to 830 nm with the CIE 1931 2-degree
//! functions (the TCS are interpolated linearly from their 5 nm table).

use super::cct::cct_duv;
use super::daylight::daylight_spd;
use super::planck::planckian_spd;
use super::spd::Spd1nm;
use super::tables_5nm::{tcs_1nm, TCS_COUNT};

/// Which reference illuminant the index was computed against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Reference {
    /// The Planckian radiator at the lamp's CCT (CCT < 5000 K).
    Planckian,
    /// CIE daylight at the lamp's CCT (5000 K and above).
    Daylight,
}

/// The colour rendering of a light source.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ColourRendering {
    /// General colour rendering index: the mean of R1-R8.
    pub ra: f64,
    /// Special indices R1-R14.
    pub r: [f64; TCS_COUNT],
    /// The lamp's CCT, K (the reference's temperature).
    pub cct_k: f64,
    /// Distance of the lamp from the reference in CIE 1960 (u, v); CIE 13.3 asks for
    /// DC < 5.4e-3 for the index to be meaningful.
    pub dc: f64,
    /// The reference illuminant used.
    pub reference: Reference,
}

/// Y (source normalised to Y = 100), u, v (CIE 1960) of `spd` reflected by each TCS, and
/// of the source itself (last).
fn samples(spd: &Spd1nm) -> Option<Vec<[f64; 3]>> {
    let white = spd.xyz();
    if !(white.y > 0.0) {
        return None;
    }
    let k = 100.0 / white.y;
    let mut out: Vec<[f64; 3]> = tcs_1nm()
        .iter()
        .map(|r| {
            let xyz = spd.times(r).xyz().scaled(k);
            let [u, v] = xyz.uv_1960().unwrap_or([f64::NAN; 2]);
            [xyz.y, u, v]
        })
        .collect();
    let [u, v] = white.uv_1960()?;
    out.push([100.0, u, v]);
    Some(out)
}

/// The von Kries coefficients c, d of CIE 13.3 eq. (5).
fn cd(u: f64, v: f64) -> (f64, f64) {
    (
        (4.0 - u - 10.0 * v) / v,
        (1.708 * v + 0.404 - 1.481 * u) / v,
    )
}

/// CIE 1964 U*V*W* of a sample (Y, u, v) against the white (u_w, v_w).
fn uvw(y: f64, u: f64, v: f64, uw: f64, vw: f64) -> [f64; 3] {
    let w = 25.0 * y.cbrt() - 17.0;
    [13.0 * w * (u - uw), 13.0 * w * (v - vw), w]
}

/// The CIE 13.3 colour rendering of `spd`, or `None` when the source has no light or no
/// CCT (its chromaticity too far from any white, see [`cct_duv`]).
pub fn colour_rendering(spd: &Spd1nm) -> Option<ColourRendering> {
    let [u, v] = spd.xyz().uv_1960()?;
    let c = cct_duv([u, v])?;
    let (reference, ref_spd) = if c.cct_k < 5000.0 {
        (Reference::Planckian, planckian_spd(c.cct_k))
    } else {
        (
            Reference::Daylight,
            daylight_spd(c.cct_k.min(25_000.0)).expect("5000-25000 K"),
        )
    };
    let test = samples(spd)?;
    let refr = samples(&ref_spd)?;
    let [_, uk, vk] = test[TCS_COUNT];
    let [_, ur, vr] = refr[TCS_COUNT];
    let (ck, dk) = cd(uk, vk);
    let (cr, dr) = cd(ur, vr);
    let mut r = [0.0; TCS_COUNT];
    for i in 0..TCS_COUNT {
        let [yk, uki, vki] = test[i];
        let (cki, dki) = cd(uki, vki);
        // Adapted test-sample chromaticity, CIE 13.3 eq. (4): the test white maps onto the
        // reference white.
        let den = 16.518 + 1.481 * (cr / ck) * cki - (dr / dk) * dki;
        let ua = (10.872 + 0.404 * (cr / ck) * cki - 4.0 * (dr / dk) * dki) / den;
        let va = 5.520 / den;
        let [yr, uri, vri] = refr[i];
        let a = uvw(yk, ua, va, ur, vr);
        let b = uvw(yr, uri, vri, ur, vr);
        let de = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        r[i] = 100.0 - 4.6 * de;
    }
    Some(ColourRendering {
        ra: r[..8].iter().sum::<f64>() / 8.0,
        r,
        cct_k: c.cct_k,
        dc: ((uk - ur).powi(2) + (vk - vr).powi(2)).sqrt(),
        reference,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::tables::{illuminant_a, illuminant_d65};
    use crate::colour::tables_5nm::f_series_1nm;

    #[test]
    fn illuminant_a_renders_perfectly() {
        // A is (to within its tabulation) the Planckian radiator at its CCT: Ra = 100.
        let c = colour_rendering(&Spd1nm::from_table(illuminant_a())).unwrap();
        println!("A: Ra {:.3}, R = {:?}", c.ra, c.r);
        assert_eq!(c.reference, Reference::Planckian);
        assert!((c.ra - 100.0).abs() < 0.1, "{c:?}");
    }

    #[test]
    fn planckian_and_daylight_render_perfectly() {
        for t in [3000.0, 4000.0] {
            let c = colour_rendering(&planckian_spd(t)).unwrap();
            assert!((c.ra - 100.0).abs() < 1e-6, "{t}: {c:?}");
        }
        let c = colour_rendering(&daylight_spd(6500.0).unwrap()).unwrap();
        assert!((c.ra - 100.0).abs() < 1e-2, "{c:?}");
        // D65 as tabulated (CIE 15) against daylight computed at its CCT: Ra ~ 99.7+.
        let c = colour_rendering(&Spd1nm::from_table(illuminant_d65())).unwrap();
        println!("D65: Ra {:.3}, CCT {:.1}", c.ra, c.cct_k);
        assert!(c.ra > 99.5 && c.reference == Reference::Daylight, "{c:?}");
    }

    #[test]
    fn published_fluorescent_lamps() {
        // CIE 15:2004 Table T.8.2: Ra of F2 = 64, F7 = 90, F11 = 83 (integers); F4 = 51.
        for (n, want) in [(2, 64.0), (4, 51.0), (7, 90.0), (11, 83.0)] {
            let c = colour_rendering(&Spd1nm {
                values: f_series_1nm(n),
            })
            .unwrap();
            println!(
                "F{n}: Ra {:.2} (published {want}), CCT {:.0} K",
                c.ra, c.cct_k
            );
            assert!((c.ra - want).abs() <= 1.0, "F{n}: {c:?}");
        }
    }

    #[test]
    fn no_light_no_index() {
        assert!(colour_rendering(&Spd1nm::from_fn(|_| 0.0)).is_none());
    }
}
