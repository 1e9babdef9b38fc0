//! CIE XYZ tristimulus values and the chromaticity coordinates derived from them
//! (CIE 1931 xy and CIE 1976 u'v').

/// CIE 1931 XYZ tristimulus values. No normalisation is implied: when produced by
/// [`crate::colour::BinnedCmf::xyz`] from powers in W, `y` is the V-weighted power in W.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xyz {
    /// X tristimulus value.
    pub x: f64,
    /// Y tristimulus value (luminance-like).
    pub y: f64,
    /// Z tristimulus value.
    pub z: f64,
}

impl Xyz {
    /// CIE 1931 chromaticity `[x, y]` = `[X, Y] / (X + Y + Z)`.
    ///
    /// Returns `None` when `X + Y + Z` is not a positive finite number (e.g. no light
    /// reached the detector), because any pair returned then, such as `[0, 0]`, would look
    /// like a real but absurd colour.
    pub fn chromaticity(&self) -> Option<[f64; 2]> {
        let s = self.x + self.y + self.z;
        if s > 0.0 && s.is_finite() {
            Some([self.x / s, self.y / s])
        } else {
            None
        }
    }

    /// CIE 1976 UCS chromaticity `[u', v']` = `[4X, 9Y] / (X + 15Y + 3Z)`.
    ///
    /// Returns `None` when the denominator is not a positive finite number, for the same
    /// reason as [`Xyz::chromaticity`].
    pub fn uv_prime(&self) -> Option<[f64; 2]> {
        let d = self.x + 15.0 * self.y + 3.0 * self.z;
        if d > 0.0 && d.is_finite() {
            Some([4.0 * self.x / d, 9.0 * self.y / d])
        } else {
            None
        }
    }

    /// CIE 1960 UCS chromaticity `[u, v]` = `[4X, 6Y] / (X + 15Y + 3Z)`: the space in which
    /// CCT, Duv (CIE 15:2018 sec. 9.5) and the CIE 13.3 adaptation are defined
    /// (u = u', v = 2v'/3).
    ///
    /// Returns `None` when the denominator is not a positive finite number.
    pub fn uv_1960(&self) -> Option<[f64; 2]> {
        self.uv_prime().map(|[u, v]| [u, v * 2.0 / 3.0])
    }

    /// Returns these values multiplied by `k` (e.g. to normalise to Y = 1).
    pub fn scaled(&self, k: f64) -> Xyz {
        Xyz {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_energy_point() {
        let e = Xyz {
            x: 1.0,
            y: 1.0,
            z: 1.0,
        };
        let [x, y] = e.chromaticity().unwrap();
        assert!((x - 1.0 / 3.0).abs() < 1e-15 && (y - 1.0 / 3.0).abs() < 1e-15);
        // Illuminant E in CIE 1976 UCS: u' = 4/19, v' = 9/19.
        let [u, v] = e.uv_prime().unwrap();
        assert!((u - 4.0 / 19.0).abs() < 1e-15 && (v - 9.0 / 19.0).abs() < 1e-15);
    }

    #[test]
    fn uv_prime_matches_xy_conversion() {
        // u' = 4x / (-2x + 12y + 3), v' = 9y / (-2x + 12y + 3).
        let c = Xyz {
            x: 0.4,
            y: 0.7,
            z: 0.2,
        };
        let [x, y] = c.chromaticity().unwrap();
        let [u, v] = c.uv_prime().unwrap();
        let d = -2.0 * x + 12.0 * y + 3.0;
        assert!((u - 4.0 * x / d).abs() < 1e-14);
        assert!((v - 9.0 * y / d).abs() < 1e-14);
    }

    #[test]
    fn darkness_has_no_chromaticity() {
        let zero = Xyz {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        };
        assert_eq!(zero.chromaticity(), None);
        assert_eq!(zero.uv_prime(), None);
        let nan = Xyz {
            x: f64::NAN,
            y: 1.0,
            z: 1.0,
        };
        assert_eq!(nan.chromaticity(), None);
        assert_eq!(nan.uv_prime(), None);
    }

    #[test]
    fn scaling_keeps_chromaticity() {
        let c = Xyz {
            x: 0.3,
            y: 0.5,
            z: 0.9,
        };
        let a = c.chromaticity().unwrap();
        let b = c.scaled(7.5).chromaticity().unwrap();
        assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15);
    }
}
