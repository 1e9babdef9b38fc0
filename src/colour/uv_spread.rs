//! The spread of chromaticity over a set of directions or pixels in CIE 1976 u'v': the
//! weighted mean point and each point's distance Delta u'v' from it (ENERGY STAR's colour
//! uniformity measure; docs/model.md, "Far field").

/// Euclidean distance between two u'v' points.
pub fn delta_uv_prime(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The weighted mean of `(u'v', weight)` points, or `None` if no weight is positive.
pub fn weighted_mean_uv_prime(points: impl Iterator<Item = ([f64; 2], f64)>) -> Option<[f64; 2]> {
    let (mut su, mut sv, mut sw) = (0.0, 0.0, 0.0);
    for (uv, w) in points {
        su += w * uv[0];
        sv += w * uv[1];
        sw += w;
    }
    (sw > 0.0).then(|| [su / sw, sv / sw])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_distance_of_known_points() {
        let m = weighted_mean_uv_prime([([0.2, 0.4], 1.0), ([0.3, 0.5], 3.0)].into_iter());
        let m = m.unwrap();
        assert!((m[0] - 0.275).abs() < 1e-15 && (m[1] - 0.475).abs() < 1e-15);
        assert!((delta_uv_prime([0.0, 0.0], [0.003, 0.004]) - 0.005).abs() < 1e-15);
        assert!(weighted_mean_uv_prime(std::iter::empty()).is_none());
    }
}
