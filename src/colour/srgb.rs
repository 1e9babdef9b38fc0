//! CIE XYZ to sRGB: the linear matrix, the sRGB transfer function and 8-bit encoding,
//! all as specified by IEC 61966-2-1:1999.

use super::xyz::Xyz;

/// XYZ (D65 white, Y = 1 for reference white) to linear sRGB, IEC 61966-2-1:1999, eq. (6):
/// the 4-decimal matrix the standard publishes (rounded, so D65 maps to (1, 1, 1) only to
/// about 1e-4).
const XYZ_TO_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// Linear sRGB `[R, G, B]` of `xyz`, with the IEC 61966-2-1 matrix. Scale `xyz` so that the
/// reference white has Y = 1 to get values in [0, 1]; colours outside the sRGB gamut give
/// components below 0 or above 1, which are left for the caller to handle.
pub fn xyz_to_linear_srgb(xyz: Xyz) -> [f64; 3] {
    let v = [xyz.x, xyz.y, xyz.z];
    XYZ_TO_SRGB.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// The sRGB transfer function (IEC 61966-2-1): linear value to non-linear (gamma-encoded)
/// value, both in [0, 1]. The input is clamped to [0, 1] first; NaN maps to 0 so that a bad
/// pixel shows as black rather than poisoning later arithmetic.
pub fn srgb_encode(linear: f64) -> f64 {
    if linear.is_nan() {
        return 0.0;
    }
    let c = linear.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// 8-bit sRGB of a linear sRGB triple: [`srgb_encode`] each component (clamping to [0, 1]),
/// then scale to 0-255 and round to nearest.
pub fn srgb8(linear_rgb: [f64; 3]) -> [u8; 3] {
    // The encoded value is in [0, 1], so the rounded product is in [0, 255] and the cast
    // cannot truncate.
    linear_rgb.map(|c| (srgb_encode(c) * 255.0).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::colour::cmf::BinnedCmf;
    use crate::colour::tables::illuminant_d65;

    #[test]
    fn d65_white_maps_to_unit_rgb() {
        // D65 through 1 nm bins centred on the table wavelengths, normalised to Y = 1.
        let edges: Vec<f64> = (0..=471).map(|i| 359.5 + i as f64).collect();
        let power: Vec<f64> = illuminant_d65().iter().map(|r| r.1).collect();
        let xyz = BinnedCmf::new(&edges).xyz(&power);
        let rgb = xyz_to_linear_srgb(xyz.scaled(1.0 / xyz.y));
        println!("D65 linear sRGB = {rgb:?}");
        for c in rgb {
            assert!((c - 1.0).abs() < 1e-3, "{rgb:?}");
        }
    }

    #[test]
    fn published_d65_white_point_maps_to_unit_rgb() {
        // D65 xy = (0.3127, 0.3290) at Y = 1.
        let (x, y) = (0.3127, 0.3290);
        let xyz = Xyz {
            x: x / y,
            y: 1.0,
            z: (1.0 - x - y) / y,
        };
        for c in xyz_to_linear_srgb(xyz) {
            assert!((c - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn transfer_function_values() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        // The two pieces meet (to the standard's rounding) at the breakpoint.
        let lin = 12.92 * 0.003_130_8;
        let pow = 1.055 * 0.003_130_8_f64.powf(1.0 / 2.4) - 0.055;
        assert!((lin - pow).abs() < 1e-6);
        // Middle grey: linear 0.2140 encodes to ~0.5.
        assert!((srgb_encode(0.214_041) - 0.5).abs() < 1e-4);
        assert_eq!(srgb_encode(-3.0), 0.0);
        assert!((srgb_encode(7.0) - 1.0).abs() < 1e-12);
        assert_eq!(srgb_encode(f64::NAN), 0.0);
    }

    #[test]
    fn eight_bit_encoding() {
        assert_eq!(srgb8([0.0, 1.0, 2.0]), [0, 255, 255]);
        // Linear 0.18 (photographic mid grey) encodes to 0.4614, i.e. 117.7 of 255.
        assert_eq!(srgb8([-1.0, f64::NAN, 0.18]), [0, 0, 118]);
    }
}
