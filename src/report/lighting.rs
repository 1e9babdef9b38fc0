//! Lighting figures for summary.json's colour section: lm, lm/W, xy, u'v', CCT, Duv, Ra and
//! the blue-to-converted ratio of all escaping light and of the central zone, plus the
//! packaging efficiency (escaped / emitted power).

use crate::colour::{light_metrics, LightMetrics};
use crate::scene::Scene;
use crate::tally::{LedgerTerm, RunTally};
use serde::Serialize;

/// The lighting figures of one run.
#[derive(Clone, Debug, Serialize)]
pub struct Lighting {
    /// All light escaping the scene.
    pub total: Option<LightMetrics>,
    /// Light leaving the central zone of the colour map.
    pub central: Option<LightMetrics>,
    /// Escaped over emitted power.
    pub packaging_efficiency: Option<f64>,
}

/// Power per bin (W) summed over the blocks of figure `name` ("escaped", "central", a
/// detector), or `None` if the scene has no such figure.
pub fn figure_spectrum(scene: &Scene, tally: &RunTally, name: &str) -> Option<Vec<f64>> {
    let f = scene.figures.index(name)? as u32;
    let mut out = vec![0.0; scene.grid.bins];
    for (b, members) in scene.figures.members.iter().enumerate() {
        if members.contains(&f) {
            for (o, v) in out.iter_mut().zip(tally.block(b)) {
                *o += v;
            }
        }
    }
    Some(out)
}

/// Lighting figures of a run's tally.
pub fn lighting(scene: &Scene, tally: &RunTally) -> Lighting {
    let edges = scene.grid.edges_nm();
    let of = |name: &str| {
        figure_spectrum(scene, tally, name).map(|p| light_metrics(&scene.cmf, &edges, &p))
    };
    let emitted = tally.ledger_value(LedgerTerm::Emitted);
    Lighting {
        total: of("escaped"),
        central: scene.colour.as_ref().and_then(|_| of("central")),
        packaging_efficiency: (emitted > 0.0)
            .then(|| tally.ledger_value(LedgerTerm::Escaped) / emitted),
    }
}
