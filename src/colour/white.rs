//! The paper's colour-uniformity metric: how far an RGB triple is from neutral white.

/// Deviation from white, eq. 7 of the paper: with `W = (R + G + B) / 3`,
/// `d = sqrt((R - W)^2 + (G - W)^2 + (B - W)^2) / W`.
///
/// `d` is 0 for any neutral grey and grows with saturation; dividing by `W` makes it
/// independent of brightness. Returns `None` when `W` is not a positive finite number (no
/// light, or invalid input), where the ratio is undefined.
pub fn deviation_from_white(rgb: [f64; 3]) -> Option<f64> {
    let w = (rgb[0] + rgb[1] + rgb[2]) / 3.0;
    if !(w > 0.0 && w.is_finite()) {
        return None;
    }
    let ss: f64 = rgb.iter().map(|c| (c - w) * (c - w)).sum();
    Some(ss.sqrt() / w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neutral_is_zero() {
        assert_eq!(deviation_from_white([0.5, 0.5, 0.5]), Some(0.0));
        assert_eq!(deviation_from_white([3.0, 3.0, 3.0]), Some(0.0));
    }

    #[test]
    fn pure_red_is_sqrt6() {
        // W = 1/3, deviations (2/3, -1/3, -1/3): norm sqrt(6)/3, divided by W gives sqrt(6).
        // (sqrt(2) would be the RMS variant, norm / sqrt(3); eq. 7 as printed has no 1/3.)
        let d = deviation_from_white([1.0, 0.0, 0.0]).unwrap();
        assert!((d - 6f64.sqrt()).abs() < 1e-12, "{d}");
    }

    #[test]
    fn brightness_invariant() {
        let a = deviation_from_white([0.2, 0.5, 0.9]).unwrap();
        let b = deviation_from_white([2.0, 5.0, 9.0]).unwrap();
        assert!((a - b).abs() < 1e-12);
    }

    #[test]
    fn undefined_without_light() {
        assert_eq!(deviation_from_white([0.0, 0.0, 0.0]), None);
        assert_eq!(deviation_from_white([-1.0, 0.0, 0.0]), None);
        assert_eq!(deviation_from_white([f64::NAN, 1.0, 1.0]), None);
    }
}
