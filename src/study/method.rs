//! One method of the study grid: estimator x phase function x spectral bins, applied to a
//! scene's config as edits of its TOML tree (so every method is an ordinary, validated
//! config, and the reference is just the finest method).

use crate::config::Estimator;
use serde::Serialize;

/// The grains' phase function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// What the config says (the LED: geometric optics, Henyey-Greenstein with its g).
    Config,
    /// Mie optics with tabulated Mie phase functions per bin.
    MieTable,
    /// Mie optics with Henyey-Greenstein at Mie's g.
    MieHg,
}

impl Phase {
    pub fn label(self) -> &'static str {
        match self {
            Phase::Config => "hg",
            Phase::MieTable => "mie",
            Phase::MieHg => "mie-hg",
        }
    }
}

/// One point of the spectral-estimator axis: its label, its estimator and any further
/// `[run]` edits that select it (a flight option, say).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Spectral {
    pub label: &'static str,
    pub estimator: Estimator,
    #[serde(skip)]
    pub run: &'static [(&'static str, &'static str)],
}

/// Every spectral method the study compares. The match is exhaustive: a new `Estimator`
/// variant does not compile until it has its line, and a method that is an option of an
/// existing estimator is one more `Spectral` line in its arm.
pub fn spectral_axis() -> Vec<Spectral> {
    let line = |estimator: Estimator| -> Vec<Spectral> {
        let one = |label| Spectral {
            label,
            estimator,
            run: &[],
        };
        match estimator {
            Estimator::Polychromatic => vec![
                one("poly"),
                Spectral {
                    label: "poly-st",
                    estimator,
                    run: &[("flight", "spectral_tracking")],
                },
            ],
            Estimator::Monochromatic => vec![
                one("mono"),
                Spectral {
                    label: "mono-wt",
                    estimator,
                    run: &[("absorption", "weighted")],
                },
            ],
            Estimator::Hero => vec![one("hero")],
        }
    };
    [
        Estimator::Polychromatic,
        Estimator::Monochromatic,
        Estimator::Hero,
    ]
    .into_iter()
    .flat_map(line)
    .collect()
}

/// The axis point labelled `label`.
pub fn spectral(label: &str) -> Option<Spectral> {
    spectral_axis().into_iter().find(|s| s.label == label)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Method {
    pub spectral: Spectral,
    pub phase: Phase,
    pub bins: usize,
}

impl Method {
    pub fn estimator(&self) -> Estimator {
        self.spectral.estimator
    }

    /// Short name: `poly-hg-64`, `mono-mie-128`.
    pub fn label(&self) -> String {
        format!(
            "{}-{}-{}",
            self.spectral.label,
            self.phase.label(),
            self.bins
        )
    }

    /// Edit a config tree into this method, with `photons` and `seed`.
    pub fn apply(&self, tree: &mut toml::Table, photons: u64, seed: u64) {
        let sub = |tree: &mut toml::Table, key: &str| -> toml::Table {
            tree.get(key)
                .and_then(|v| v.as_table())
                .cloned()
                .unwrap_or_default()
        };
        let mut run = sub(tree, "run");
        // the config's own spelling of the estimator (serde's)
        let est = serde_json::to_value(self.estimator()).expect("an estimator serialises");
        let est = est.as_str().expect("estimators serialise as names");
        run.insert("estimator".into(), est.into());
        for (k, v) in self.spectral.run {
            run.insert((*k).into(), (*v).into());
        }
        run.insert("photons".into(), (photons as i64).into());
        run.insert("seed".into(), (seed as i64).into());
        tree.insert("run".into(), run.into());
        let mut grid = sub(tree, "grid");
        grid.insert("bins".into(), (self.bins as i64).into());
        tree.insert("grid".into(), grid.into());
        let phase = match self.phase {
            Phase::Config => return,
            Phase::MieTable => "table",
            Phase::MieHg => "hg",
        };
        if let Some(bodies) = tree.get_mut("body").and_then(|b| b.as_table_mut()) {
            for (_, b) in bodies.iter_mut() {
                if let Some(p) = b.get_mut("phosphor").and_then(|p| p.as_table_mut()) {
                    p.insert("optics".into(), "mie".into());
                    p.insert("phase".into(), phase.into());
                    // HG at Mie's own g, not the config's
                    p.remove("g");
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_edits_run_grid_and_phosphor() {
        let mut t: toml::Table = toml::from_str(
            "[run]\nphotons = 5\n[body.cap.phosphor]\ng = 0.8\noptics = \"geometric\"",
        )
        .unwrap();
        let m = Method {
            spectral: spectral("mono").unwrap(),
            phase: Phase::MieHg,
            bins: 32,
        };
        m.apply(&mut t, 1000, 7);
        assert_eq!(m.label(), "mono-mie-hg-32");
        assert_eq!(t["run"]["estimator"].as_str(), Some("monochromatic"));
        assert_eq!(t["run"]["photons"].as_integer(), Some(1000));
        assert_eq!(t["grid"]["bins"].as_integer(), Some(32));
        let p = &t["body"]["cap"]["phosphor"];
        assert_eq!(p["phase"].as_str(), Some("hg"));
        assert!(p.get("g").is_none());
    }

    #[test]
    fn axis_labels_are_unique_and_every_estimator_is_on_it() {
        let axis = spectral_axis();
        for (i, a) in axis.iter().enumerate() {
            assert!(
                axis[i + 1..].iter().all(|b| b.label != a.label),
                "{}",
                a.label
            );
        }
        for e in [Estimator::Polychromatic, Estimator::Monochromatic] {
            assert!(axis.iter().any(|s| s.estimator == e && s.run.is_empty()));
        }
    }
}
