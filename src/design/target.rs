//! What the optimiser aims at: `white` (the paper's d = 0, eq. 7, on the central zone), a
//! correlated colour temperature on the Planckian locus (`cct=K`) or a chromaticity
//! (`xy=X,Y`). The latter two are distances in CIE 1976 u'v' of the central zone's colour,
//! the space in which colour differences of lights are judged (ANSI C78.377 uses it).

use super::point::DesignPoint;
use crate::colour::planck::planckian_uv;
use crate::error::Error;

/// The optimisation target.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Target {
    /// Minimise d (eq. 7) of the central zone.
    White,
    /// Minimise the u'v' distance to the Planckian radiator at this temperature, K.
    Cct(f64),
    /// Minimise the u'v' distance to this CIE 1931 (x, y).
    Xy(f64, f64),
}

impl Target {
    /// Parses `white`, `cct=K` or `xy=X,Y`.
    pub fn parse(s: &str) -> Result<Target, Error> {
        let bad = |why: &str| Error::input(format!("--target {s}: {why}"));
        let s = s.trim();
        if s == "white" {
            return Ok(Target::White);
        }
        if let Some(k) = s.strip_prefix("cct=") {
            let t: f64 = k.parse().map_err(|_| bad("cct=K needs a number in K"))?;
            if !(1000.0..=100_000.0).contains(&t) {
                return Err(bad("the CCT must lie in 1000-100000 K"));
            }
            return Ok(Target::Cct(t));
        }
        if let Some(xy) = s.strip_prefix("xy=") {
            let v: Vec<f64> = xy
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad("xy=X,Y needs two numbers"))?;
            let [x, y] = v.as_slice() else {
                return Err(bad("xy=X,Y needs two numbers"));
            };
            if !(*x > 0.0 && *y > 0.0 && x + y < 1.0) {
                return Err(bad("x and y must be positive with x + y < 1"));
            }
            return Ok(Target::Xy(*x, *y));
        }
        Err(bad("expected white, cct=K or xy=X,Y"))
    }

    /// The target's u'v', or `None` for `white`.
    pub fn uv_prime(&self) -> Option<[f64; 2]> {
        match *self {
            Target::White => None,
            Target::Cct(t) => {
                let [u, v] = planckian_uv(t);
                Some([u, 1.5 * v])
            }
            Target::Xy(x, y) => {
                let d = -2.0 * x + 12.0 * y + 3.0;
                Some([4.0 * x / d, 9.0 * y / d])
            }
        }
    }

    /// The quantity minimised at a point (`None` where undefined, e.g. no light).
    pub fn objective(&self, p: &DesignPoint) -> Option<f64> {
        match self.uv_prime() {
            None => p.d,
            Some(t) => {
                let [u, v] = p.uv_prime?;
                Some(((u - t[0]).powi(2) + (v - t[1]).powi(2)).sqrt())
            }
        }
    }

    /// The objective's name for reports.
    pub fn objective_name(&self) -> &'static str {
        match self {
            Target::White => "d (eq. 7, central zone)",
            Target::Cct(_) => "u'v' distance from the Planckian point at the target CCT",
            Target::Xy(..) => "u'v' distance from the target xy",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_targets() {
        assert_eq!(Target::parse("white").unwrap(), Target::White);
        assert_eq!(Target::parse("cct=4000").unwrap(), Target::Cct(4000.0));
        assert_eq!(
            Target::parse("xy=0.33,0.34").unwrap(),
            Target::Xy(0.33, 0.34)
        );
        for bad in ["blue", "cct=", "cct=50", "xy=0.3", "xy=0.7,0.5"] {
            assert_eq!(Target::parse(bad).unwrap_err().exit_code(), 2, "{bad}");
        }
    }

    #[test]
    fn equal_energy_uv_prime() {
        let [u, v] = Target::Xy(1.0 / 3.0, 1.0 / 3.0).uv_prime().unwrap();
        assert!((u - 4.0 / 19.0).abs() < 1e-12 && (v - 9.0 / 19.0).abs() < 1e-12);
    }
}
