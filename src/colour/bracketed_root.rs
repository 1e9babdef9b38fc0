//! The root of a continuous function inside a bracket where it changes sign, by the Illinois
//! variant of regula falsi (Dowell and Jarratt, BIT 11, 168-174 (1971)): the CCT's nearest
//! point of the locus, where golden-section search on the distance took about 50
//! evaluations of the locus and this takes about 7 (at most 15 in the colour tests). The
//! `roots` crate has Brent's method but is at 0.0.8 and unmaintained; this is twenty lines.

/// A root of `g` in `[a, b]`, given `ga = g(a)` and `gb = g(b)` (a caller often has them
/// from a table), once the step falls below `tol` (absolute, in the argument's units), or
/// `None` when `ga` and `gb` have the same sign (no bracket) or are not finite.
/// Each iteration costs one evaluation of `g`; the interval always brackets the root, and
/// halving the stale end's value keeps convergence superlinear (order about 1.44).
pub fn illinois(
    g: impl Fn(f64) -> f64,
    (a, ga): (f64, f64),
    (b, gb): (f64, f64),
    tol: f64,
) -> Option<f64> {
    let (mut a, mut b, mut ga, mut gb) = (a, b, ga, gb);
    if !(ga.is_finite() && gb.is_finite()) || ga.signum() == gb.signum() && ga != 0.0 {
        return None;
    }
    if ga == 0.0 {
        return Some(a);
    }
    for _ in 0..200 {
        if gb == 0.0 {
            return Some(b);
        }
        let mut c = b - gb * (b - a) / (gb - ga);
        if !(c > a.min(b) && c < a.max(b)) {
            // rounding put the secant point outside: bisect instead
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if (gc > 0.0) != (gb > 0.0) {
            // the root lies between b and c: b becomes the far end
            (a, ga) = (b, gb);
        } else {
            // the same end is kept twice: halve its value so the next secant moves it
            ga *= 0.5;
        }
        let step = (c - b).abs();
        (b, gb) = (c, gc);
        if step < tol || (a - b).abs() < tol {
            return Some(b);
        }
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bracketed(g: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> Option<f64> {
        let (ga, gb) = (g(a), g(b));
        illinois(g, (a, ga), (b, gb), tol)
    }

    #[test]
    fn finds_roots_to_rounding() {
        // x^3 - 2 on [0, 2]: the cube root of 2, to a few ulp
        let r = bracketed(|x| x * x * x - 2.0, 0.0, 2.0, 1e-15).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-14, "{r}");
        // a decreasing function and a reversed bracket
        let r = bracketed(|x| 0.5 - x.sin(), 1.0, 0.0, 1e-15).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_6).abs() < 1e-14, "{r}");
    }

    #[test]
    fn converges_in_a_few_evaluations() {
        let calls = std::cell::Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            (x - 0.3) * (1.0 + x * x)
        };
        let r = bracketed(f, -2.0, 5.0, 1e-14).unwrap();
        assert!((r - 0.3).abs() < 1e-14, "{r}");
        assert!(calls.get() <= 20, "{} evaluations", calls.get());
    }

    #[test]
    fn refuses_a_missing_bracket() {
        assert_eq!(bracketed(|x| x * x + 1.0, -1.0, 1.0, 1e-12), None);
        assert_eq!(bracketed(|_| f64::NAN, -1.0, 1.0, 1e-12), None);
        assert_eq!(bracketed(|x| x, 0.0, 1.0, 1e-12), Some(0.0));
    }
}
