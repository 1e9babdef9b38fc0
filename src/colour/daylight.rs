//! CIE daylight illuminants (the D series) at any CCT from 4000 to 25000 K, CIE 15:2018
//! sec. 4.1.2: chromaticity from the CCT by the CIE polynomials, SPD as S0 + M1 S1 + M2 S2.
//! The colour rendering index uses them as the reference at and above 5000 K (CIE 13.3).

use super::spd::Spd1nm;
use super::tables_5nm::daylight_basis_1nm;

/// Chromaticity (x, y) of CIE daylight at `t_k`, or `None` outside 4000-25000 K.
pub fn daylight_xy(t_k: f64) -> Option<[f64; 2]> {
    let (t, t2, t3) = (t_k, t_k * t_k, t_k * t_k * t_k);
    let x = if (4000.0..=7000.0).contains(&t) {
        -4.6070e9 / t3 + 2.9678e6 / t2 + 0.09911e3 / t + 0.244063
    } else if (7000.0..=25000.0).contains(&t) {
        -2.0064e9 / t3 + 1.9018e6 / t2 + 0.24748e3 / t + 0.237040
    } else {
        return None;
    };
    Some([x, -3.000 * x * x + 2.870 * x - 0.275])
}

/// Relative SPD of CIE daylight at `t_k` (S0 + M1 S1 + M2 S2, 100 at 560 nm), or `None`
/// outside 4000-25000 K.
pub fn daylight_spd(t_k: f64) -> Option<Spd1nm> {
    let [x, y] = daylight_xy(t_k)?;
    let m = 0.0241 + 0.2562 * x - 0.7341 * y;
    let m1 = (-1.3515 - 1.7703 * x + 5.9114 * y) / m;
    let m2 = (0.0300 - 31.4424 * x + 30.0717 * y) / m;
    let b = daylight_basis_1nm();
    Some(Spd1nm {
        values: (0..b[0].len())
            .map(|i| b[0][i] + m1 * b[1][i] + m2 * b[2][i])
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_chromaticity() {
        // D65 is daylight at 6500 * 1.4388 / 1.4380 = 6504 K. The daylight-locus polynomial
        // gives (0.31271, 0.32912) (CIE 15 quotes x_D = 0.3127, y_D = 0.3291); the SPD built
        // from S0-S2 gives the published D65 point (0.3127, 0.3290) to 2e-4.
        let [x, y] = daylight_xy(6504.0).unwrap();
        assert!(
            (x - 0.31271).abs() < 1e-5 && (y - 0.32912).abs() < 1e-5,
            "{x} {y}"
        );
        let [x2, y2] = daylight_spd(6504.0).unwrap().xyz().chromaticity().unwrap();
        println!("daylight 6504 K SPD: xy = ({x2:.5}, {y2:.5})");
        assert!(
            (x2 - 0.3127).abs() < 2e-4 && (y2 - 0.3290).abs() < 2e-4,
            "{x2} {y2}"
        );
        assert!(daylight_xy(3000.0).is_none());
    }
}
