//! How precise a tally's headline figures are: the jackknife standard errors (over the 64
//! figure groups) of the central zone's xy and d and the relative one of the escaping flux,
//! and the targets (`--until xy=1e-4`) they are held to. All three are ratios, so a partial
//! tally (weights of a larger run) gives the same errors as the run it would become.

use crate::colour::{deviation_from_white, xyz_to_linear_srgb, Xyz};
use crate::error::Error;
use crate::scene::Scene;
use crate::tally::RunTally;
use serde::Serialize;

/// Fewest statistical blocks before a precision is trusted: every figure group filled, so
/// the jackknife has its full 64 groups.
pub const MIN_BLOCKS: u64 = crate::tally::figures::FIGURE_GROUPS as u64;

/// A figure and the standard error it must reach.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "figure", content = "std_error", rename_all = "snake_case")]
pub enum Target {
    /// The larger of the central zone's x and y standard errors.
    Xy(f64),
    /// The central zone's d (deviation from white).
    D(f64),
    /// The escaping luminous flux, relative (0.001 = 0.1 %).
    FluxRelative(f64),
}

impl Target {
    /// `xy=1e-4`, `d=0.005`, `flux=0.1%` (or `flux=0.001`).
    pub fn parse(spec: &str) -> Result<Target, Error> {
        let bad = |why: &str| {
            Error::input(format!(
                "--until {spec}: {why} (expected xy=1e-4, d=0.005 or flux=0.1%)"
            ))
        };
        let (key, value) = spec.split_once('=').ok_or_else(|| bad("no '='"))?;
        let (number, percent) = match value.trim().strip_suffix('%') {
            Some(v) => (v, true),
            None => (value.trim(), false),
        };
        let v: f64 = number
            .trim()
            .parse()
            .map_err(|_| bad(&format!("{value:?} is not a number")))?;
        let v = if percent { v / 100.0 } else { v };
        if !(v > 0.0 && v.is_finite()) {
            return Err(bad("the standard error must be a positive number"));
        }
        match key.trim() {
            "xy" if !percent => Ok(Target::Xy(v)),
            "d" if !percent => Ok(Target::D(v)),
            "flux" => Ok(Target::FluxRelative(v)),
            "xy" | "d" => Err(bad(
                "xy and d take an absolute standard error, not a percentage",
            )),
            k => Err(bad(&format!("unknown figure {k:?}"))),
        }
    }

    /// The standard error this target asks for.
    pub fn std_error(self) -> f64 {
        match self {
            Target::Xy(v) | Target::D(v) | Target::FluxRelative(v) => v,
        }
    }

    /// What `p` has reached of this target's figure (NaN: not measurable yet).
    pub fn reached(self, p: &Precision) -> f64 {
        match self {
            Target::Xy(_) => p.xy_std_error,
            Target::D(_) => p.d_std_error,
            Target::FluxRelative(_) => p.flux_relative_std_error,
        }
    }

    /// Met by `p` (never while the figure is not measurable).
    pub fn met(self, p: &Precision) -> bool {
        self.reached(p) <= self.std_error()
    }

    /// `xy=0.0001`, as the flag is written.
    pub fn label(self) -> String {
        match self {
            Target::Xy(v) => format!("xy={v}"),
            Target::D(v) => format!("d={v}"),
            Target::FluxRelative(v) => format!("flux={}%", v * 100.0),
        }
    }

    /// Refuse a target the scene cannot measure (xy and d need a `[colour]` zone).
    pub fn check_scene(self, scene: &Scene) -> Result<(), Error> {
        let needs = match self {
            Target::Xy(_) | Target::D(_) => "central",
            Target::FluxRelative(_) => "escaped",
        };
        if scene.figures.index(needs).is_none() {
            return Err(Error::input(format!(
                "--until {}: {}: the scene has no {} figure (xy and d need a [colour] zone)",
                self.label(),
                scene.name,
                needs
            )));
        }
        Ok(())
    }
}

/// Parse every `--until` flag.
pub fn parse_targets(specs: &[String]) -> Result<Vec<Target>, Error> {
    specs.iter().map(|s| Target::parse(s)).collect()
}

/// The standard errors of a tally's headline figures (NaN where not measurable).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Precision {
    pub xy_std_error: f64,
    pub d_std_error: f64,
    pub flux_relative_std_error: f64,
}

fn xyz_of(t: [f64; 4]) -> Xyz {
    Xyz {
        x: t[1],
        y: t[2],
        z: t[3],
    }
}

/// The precision of `tally`, a tally of `scene` (or of a part of its run).
pub fn measure(scene: &Scene, tally: &RunTally) -> Precision {
    let g = &tally.figures;
    let nan = (f64::NAN, f64::NAN);
    let (mut xy, mut d) = (f64::NAN, f64::NAN);
    if let Some(f) = scene.figures.index("central") {
        let se = |c: usize| {
            g.derived(f, |t| xyz_of(t).chromaticity().map(|xy| xy[c]))
                .unwrap_or(nan)
                .1
        };
        xy = se(0).max(se(1));
        d = g
            .derived(f, |t| deviation_from_white(xyz_to_linear_srgb(xyz_of(t))))
            .unwrap_or(nan)
            .1;
    }
    let flux = scene.figures.index("escaped").map_or(f64::NAN, |f| {
        let (v, se) = g.derived(f, |t| Some(t[2])).unwrap_or(nan);
        se / v
    });
    Precision {
        xy_std_error: xy,
        d_std_error: d,
        flux_relative_std_error: flux,
    }
}

/// Every target met by `tally` (which must hold at least `MIN_BLOCKS` blocks).
pub fn all_met(scene: &Scene, tally: &RunTally, targets: &[Target]) -> bool {
    if tally.blocks < MIN_BLOCKS || targets.is_empty() {
        return false;
    }
    let p = measure(scene, tally);
    targets.iter().all(|t| t.met(&p))
}

/// Photons a run needs for every target, from `p` measured on `photons` (errors fall as
/// 1/sqrt(N)); `None` when a figure is not measurable.
pub fn photons_needed(p: &Precision, photons: u64, targets: &[Target]) -> Option<u64> {
    let mut need = 0.0f64;
    for t in targets {
        let r = t.reached(p) / t.std_error();
        if !r.is_finite() {
            return None;
        }
        need = need.max(photons as f64 * r * r);
    }
    Some(need.ceil() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_parse_and_refuse() {
        assert_eq!(Target::parse("xy=1e-4").unwrap(), Target::Xy(1e-4));
        assert_eq!(Target::parse("d=0.005").unwrap(), Target::D(0.005));
        assert_eq!(
            Target::parse("flux=0.1%").unwrap(),
            Target::FluxRelative(0.001)
        );
        assert_eq!(
            Target::parse("flux=0.002").unwrap(),
            Target::FluxRelative(0.002)
        );
        for bad in [
            "xy", "xy=", "xy=-1", "xy=0", "xy=nan", "q=1", "xy=1%", "d=x",
        ] {
            let e = Target::parse(bad).unwrap_err().to_string();
            assert!(e.contains("--until") && e.contains(bad), "{e}");
        }
    }

    #[test]
    fn photons_needed_scales_as_the_square_of_the_error_ratio() {
        let p = Precision {
            xy_std_error: 2e-4,
            d_std_error: 0.004,
            flux_relative_std_error: f64::NAN,
        };
        assert_eq!(
            photons_needed(&p, 10_000, &[Target::Xy(1e-4)]),
            Some(40_000)
        );
        // the stricter of two targets decides
        assert_eq!(
            photons_needed(&p, 10_000, &[Target::Xy(1e-4), Target::D(0.001)]),
            Some(160_000)
        );
        assert_eq!(
            photons_needed(&p, 10_000, &[Target::FluxRelative(0.01)]),
            None
        );
    }
}
