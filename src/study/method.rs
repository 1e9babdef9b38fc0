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

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Method {
    pub estimator: Estimator,
    pub phase: Phase,
    pub bins: usize,
}

impl Method {
    /// Short name: `poly-hg-64`, `mono-mie-128`.
    pub fn label(&self) -> String {
        let e = match self.estimator {
            Estimator::Polychromatic => "poly",
            Estimator::Monochromatic => "mono",
            Estimator::Hero => "hero",
        };
        format!("{e}-{}-{}", self.phase.label(), self.bins)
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
        let est = match self.estimator {
            Estimator::Polychromatic => "polychromatic",
            Estimator::Monochromatic => "monochromatic",
            Estimator::Hero => "hero",
        };
        run.insert("estimator".into(), est.into());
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
            estimator: Estimator::Monochromatic,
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
}
