//! CIECAM02 (CIE 159:2004) forward to lightness J, colourfulness M and hue h, and the
//! CAM02-UCS space of Luo, Cui and Li (2006, Color Res. Appl. 31:320) built from them: the
//! space in which CIE 224:2017 and IES TM-30 measure colour shifts.
//!
//! Only what the fidelity index needs: complete adaptation (D = 1, "discount the
//! illuminant"), the average surround (F = 1, c = 0.69, Nc = 1), and a white of Y = 100.

/// CAT02 chromatic adaptation matrix (CIE 159:2004 eq. 7).
const M_CAT02: [[f64; 3]; 3] = [
    [0.7328, 0.4296, -0.1624],
    [-0.7036, 1.6975, 0.0061],
    [0.0030, 0.0136, 0.9834],
];
/// Hunt-Pointer-Estevez cone space (CIE 159:2004 eq. 12).
const M_HPE: [[f64; 3]; 3] = [
    [0.38971, 0.68898, -0.07868],
    [-0.22981, 1.18340, 0.04641],
    [0.0, 0.0, 1.0],
];
/// Average surround: exponent c and chromatic induction Nc (CIE 159:2004 Table 1).
const SURROUND_C: f64 = 0.69;
const SURROUND_NC: f64 = 1.0;

fn mul(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// The inverse of a 3x3 matrix by cofactors (used once per viewing condition).
fn inverse(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        let (p, q) = ((j + 1) % 3, (j + 2) % 3);
        m[a][p] * m[b][q] - m[a][q] * m[b][p]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| c(j, i) / det))
}

/// A viewing condition: the adopted white and the parameters derived from it.
#[derive(Clone, Debug)]
pub struct Viewing {
    /// Von Kries gains in CAT02 space: Y_w / RGB_w (D = 1).
    gain: [f64; 3],
    /// CAT02 -> HPE: M_HPE M_CAT02^-1.
    to_hpe: [[f64; 3]; 3],
    f_l: f64,
    n: f64,
    z: f64,
    n_bb: f64,
    a_w: f64,
}

impl Viewing {
    /// The condition of CIE 224:2017: white `xyz_w` (Y = 100), adapting luminance
    /// `l_a` (cd/m^2; 100) and background `y_b` (20), average surround, D = 1.
    pub fn new(xyz_w: [f64; 3], l_a: f64, y_b: f64) -> Viewing {
        let rgb_w = mul(&M_CAT02, xyz_w);
        let inv = inverse(&M_CAT02);
        let to_hpe = [0, 1, 2]
            .map(|i| [0, 1, 2].map(|j| (0..3).map(|k| M_HPE[i][k] * inv[k][j]).sum::<f64>()));
        let k = 1.0 / (5.0 * l_a + 1.0);
        let k4 = k.powi(4);
        let f_l = 0.2 * k4 * 5.0 * l_a + 0.1 * (1.0 - k4).powi(2) * (5.0 * l_a).cbrt();
        let n = y_b / xyz_w[1];
        let n_bb = 0.725 * n.powf(-0.2);
        let mut v = Viewing {
            gain: rgb_w.map(|c| xyz_w[1] / c),
            to_hpe,
            f_l,
            n,
            z: 1.48 + n.sqrt(),
            n_bb,
            a_w: 0.0,
        };
        v.a_w = v.achromatic(&v.compressed(xyz_w));
        v
    }

    /// Post-adaptation cone responses R'a, G'a, B'a (CIE 159:2004 eq. 14, sign kept for
    /// negative responses as in its note).
    fn compressed(&self, xyz: [f64; 3]) -> [f64; 3] {
        let rgb = mul(&M_CAT02, xyz);
        let adapted = [0, 1, 2].map(|i| rgb[i] * self.gain[i]);
        mul(&self.to_hpe, adapted).map(|c| {
            let p = (self.f_l * c.abs() / 100.0).powf(0.42);
            400.0 * c.signum() * p / (27.13 + p) + 0.1
        })
    }

    fn achromatic(&self, a: &[f64; 3]) -> f64 {
        (2.0 * a[0] + a[1] + a[2] / 20.0 - 0.305) * self.n_bb
    }

    /// Lightness J, colourfulness M and hue angle h (degrees, 0-360) of `xyz` (relative
    /// to the white's Y = 100).
    pub fn jmh(&self, xyz: [f64; 3]) -> [f64; 3] {
        let r = self.compressed(xyz);
        let a = r[0] - 12.0 * r[1] / 11.0 + r[2] / 11.0;
        let b = (r[0] + r[1] - 2.0 * r[2]) / 9.0;
        let h = b.atan2(a).to_degrees().rem_euclid(360.0);
        let e_t = 0.25 * ((h.to_radians() + 2.0).cos() + 3.8);
        let j = 100.0 * (self.achromatic(&r) / self.a_w).powf(SURROUND_C * self.z);
        // N_cb = N_bb (CIE 159:2004 eq. 9)
        let t = 50000.0 / 13.0 * SURROUND_NC * self.n_bb * e_t * a.hypot(b)
            / (r[0] + r[1] + 21.0 / 20.0 * r[2]);
        let c = t.powf(0.9) * (j / 100.0).sqrt() * (1.64 - 0.29f64.powf(self.n)).powf(0.73);
        [j, c * self.f_l.powf(0.25), h]
    }
}

/// CAM02-UCS J', a', b' from CIECAM02 J, M, h (Luo et al. 2006, Table 2: K_L = 1,
/// c1 = 0.007, c2 = 0.0228).
pub fn ucs(jmh: [f64; 3]) -> [f64; 3] {
    let [j, m, h] = jmh;
    let jp = 1.7 * j / (1.0 + 0.007 * j);
    let mp = (0.0228 * m).ln_1p() / 0.0228;
    let h = h.to_radians();
    [jp, mp * h.cos(), mp * h.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn against_colour_science() {
        // colour-science 0.4.7: XYZ_to_CIECAM02(XYZ, [95.05, 100, 108.88], L_A = 100,
        // Y_b = 20, average surround, discount_illuminant=True), then
        // JMh_CIECAM02_to_CAM02UCS.
        let v = Viewing::new([95.05, 100.0, 108.88], 100.0, 20.0);
        let cases = [
            (
                [57.06, 43.06, 31.96],
                [66.11995299, 46.6007942, 19.79766163],
            ),
            ([3.53, 6.56, 2.14], [21.62637565, 40.94294402, 141.46012153]),
        ];
        let ucs_want = [
            [76.83953499, 29.8741429, 10.75397601],
            [31.93097916, -22.61896128, 18.01765239],
        ];
        for ((xyz, want), uw) in cases.into_iter().zip(ucs_want) {
            let got = v.jmh(xyz);
            let u = ucs(got);
            for i in 0..3 {
                assert!((got[i] - want[i]).abs() < 1e-6, "{got:?} vs {want:?}");
                assert!((u[i] - uw[i]).abs() < 1e-6, "{u:?} vs {uw:?}");
            }
        }
        // the white: J = 100 and almost no colourfulness (M_HPE's first row sums to
        // 1.00001, not 1: M = 0.006, as in colour-science)
        let [j, m, _] = v.jmh([95.05, 100.0, 108.88]);
        assert!((j - 100.0).abs() < 1e-9 && m < 0.01, "{j} {m}");
    }
}
