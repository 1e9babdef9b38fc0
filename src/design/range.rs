//! The swept or varied parameter: a `--set` dotted path with a numeric range. Malformed
//! ranges are refused here, and every value is applied to the config and the scene built
//! (see [`super::sweep::prepare`]) before any photon is traced.

use crate::error::Error;

/// Most values a sweep takes. Every value's scene is built before anything is traced, so
/// the count must be bounded; 10000 values is far past any figure (the paper's has 13).
pub const MAX_STEPS: usize = 10_000;

/// `KEY=FROM:TO:STEPS`: `steps` equally spaced values from `from` to `to` inclusive.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SweepRange {
    /// Dotted config path, as for `--set`.
    pub key: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (at least 2).
    pub steps: usize,
}

/// `KEY=FROM:TO`: the interval searched by `optimise`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct VaryRange {
    /// Dotted config path, as for `--set`.
    pub key: String,
    /// Lower end.
    pub from: f64,
    /// Upper end.
    pub to: f64,
}

fn split_key<'a>(flag: &str, spec: &'a str) -> Result<(&'a str, Vec<&'a str>), Error> {
    let (key, range) = spec.split_once('=').ok_or_else(|| {
        Error::input(format!(
            "{flag} {spec}: expected KEY=FROM:TO{}",
            if flag == "--set-range" { ":STEPS" } else { "" }
        ))
    })?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(Error::input(format!(
            "{flag} {spec}: '{key}' is not a dotted config path"
        )));
    }
    Ok((key, range.split(':').map(str::trim).collect()))
}

fn number(flag: &str, spec: &str, what: &str, s: &str) -> Result<f64, Error> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            Error::input(format!(
                "{flag} {spec}: {what} '{s}' is not a finite number"
            ))
        })
}

impl SweepRange {
    /// Parses `KEY=FROM:TO:STEPS`.
    pub fn parse(spec: &str) -> Result<SweepRange, Error> {
        let flag = "--set-range";
        let (key, parts) = split_key(flag, spec)?;
        let [from, to, steps] = parts.as_slice() else {
            return Err(Error::input(format!(
                "{flag} {spec}: expected KEY=FROM:TO:STEPS (three numbers after '=')"
            )));
        };
        let from = number(flag, spec, "FROM", from)?;
        let to = number(flag, spec, "TO", to)?;
        let steps_text = *steps;
        let steps: usize = match steps.parse() {
            Ok(n) => n,
            // too many for usize is too many: refused below with the maximum
            Err(e) if *e.kind() == std::num::IntErrorKind::PosOverflow => usize::MAX,
            Err(_) => {
                return Err(Error::input(format!(
                    "{flag} {spec}: STEPS '{steps}' is not a whole number"
                )))
            }
        };
        if steps < 2 {
            return Err(Error::input(format!(
                "{flag} {spec}: STEPS must be at least 2, got {steps}"
            )));
        }
        if steps > MAX_STEPS {
            return Err(Error::input(format!(
                "{flag} {spec}: STEPS must be at most {MAX_STEPS}, got {steps_text}"
            )));
        }
        if from == to {
            return Err(Error::input(format!(
                "{flag} {spec}: FROM and TO are equal; nothing to sweep"
            )));
        }
        Ok(SweepRange {
            key: key.to_string(),
            from,
            to,
            steps,
        })
    }

    /// The values, `from` to `to` inclusive.
    pub fn values(&self) -> Vec<f64> {
        (0..self.steps)
            .map(|i| {
                let v = self.from + (self.to - self.from) * i as f64 / (self.steps - 1) as f64;
                // Round off binary noise so that 0.1 prints as 0.1 in files and labels.
                (v * 1e12).round() / 1e12
            })
            .collect()
    }
}

impl VaryRange {
    /// Parses `KEY=FROM:TO` (FROM < TO).
    pub fn parse(spec: &str) -> Result<VaryRange, Error> {
        let flag = "--vary";
        let (key, parts) = split_key(flag, spec)?;
        let [from, to] = parts.as_slice() else {
            return Err(Error::input(format!(
                "{flag} {spec}: expected KEY=FROM:TO (two numbers after '=')"
            )));
        };
        let from = number(flag, spec, "FROM", from)?;
        let to = number(flag, spec, "TO", to)?;
        if !(from < to) {
            return Err(Error::input(format!(
                "{flag} {spec}: FROM must be below TO, got {from} and {to}"
            )));
        }
        Ok(VaryRange {
            key: key.to_string(),
            from,
            to,
        })
    }
}

/// The `--set` assignment of `value` to `key`.
pub fn assignment(key: &str, value: f64) -> String {
    format!("{key}={value}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_sweep() {
        let r = SweepRange::parse("cap.phosphor.volume_fraction=0:0.3:7").unwrap();
        assert_eq!(r.key, "cap.phosphor.volume_fraction");
        assert_eq!(r.values(), vec![0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]);
    }

    #[test]
    fn refuses_bad_sweeps() {
        for (spec, why) in [
            ("cap.phosphor.volume_fraction", "expected KEY=FROM:TO:STEPS"),
            ("=0:1:3", "not a dotted config path"),
            ("a..b=0:1:3", "not a dotted config path"),
            ("k=0:1", "three numbers"),
            ("k=x:1:3", "FROM 'x'"),
            ("k=0:nan:3", "TO 'nan'"),
            ("k=0:1:2.5", "not a whole number"),
            ("k=0:1:1", "at least 2"),
            ("k=0:0.2:10001", "at most 10000"),
            ("k=0:0.2:100000000", "at most 10000"),
            ("k=0:0.2:99999999999999999999999", "at most 10000"),
            ("k=1:1:3", "equal"),
        ] {
            let e = SweepRange::parse(spec).unwrap_err();
            assert!(e.to_string().contains(why), "{spec}: {e}");
            assert_eq!(e.exit_code(), 2);
        }
    }

    #[test]
    fn the_largest_sweep_is_accepted() {
        let r = SweepRange::parse(&format!("k=0:1:{MAX_STEPS}")).unwrap();
        assert_eq!(r.values().len(), MAX_STEPS);
    }

    #[test]
    fn parses_and_refuses_vary() {
        let r = VaryRange::parse("cap.phosphor.volume_fraction=0.02:0.3").unwrap();
        assert_eq!((r.from, r.to), (0.02, 0.3));
        assert!(VaryRange::parse("k=0.3:0.1")
            .unwrap_err()
            .to_string()
            .contains("below"));
        assert!(VaryRange::parse("k=0:1:3")
            .unwrap_err()
            .to_string()
            .contains("two numbers"));
    }
}
