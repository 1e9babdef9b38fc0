//! Golden-section search for the minimum of a unimodal function on an interval: used for the
//! CCT (nearest point of the locus) and, through `design`, for the white-point optimum.

/// 1 / phi = (sqrt(5) - 1) / 2.
pub const INV_PHI: f64 = 0.618_033_988_749_894_9;

/// Minimises `f` on `[a, b]` by golden-section search until the bracket is narrower than
/// `tol` (absolute, in the units of the argument); returns the argument of the minimum.
/// Each step reuses one interior point, so it costs one evaluation of `f`.
pub fn minimise(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_parabola_minimum() {
        // Near the minimum f differs from f(0.3) by less than an ulp within ~sqrt(eps): the
        // attainable accuracy is about 1e-8.
        let x = minimise(|x| (x - 0.3).powi(2) + 1.0, -2.0, 5.0, 1e-10);
        assert!((x - 0.3).abs() < 1e-7, "{x}");
    }

    #[test]
    fn finds_an_endpoint_minimum() {
        let x = minimise(|x| x, 1.0, 2.0, 1e-9);
        assert!((x - 1.0).abs() < 1e-8, "{x}");
    }
}
