//! The LSC loss split (docs/model.md, "The LSC loss split"): where the incident power went,
//! in W and as a fraction of it, each part with its standard error. The faces' parts come
//! from the box_faces tallies (direct light: never scattered or re-emitted; diffuse: the
//! escape cone), the rest from the ledger's loss-split terms; together they are the
//! incident power. What is left over (`unaccounted_w`) is rounding, plus Russian roulette
//! where it plays on a packet as it leaves the plate (that packet's face tally and its
//! roulette term then differ; zero in expectation).

use super::lsc::{figure, WithError};
use crate::scene::Scene;
use crate::tally::{LedgerTerm, RunTally};
use serde::Serialize;

/// One part of the incident power.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LossPart {
    pub power_w: WithError,
    /// Of the incident power.
    pub fraction: WithError,
}

#[derive(Clone, Debug, Serialize)]
pub struct LossSplit {
    /// The sources' power, W (exact).
    pub incident_w: f64,
    /// Fresnel-reflected at the plate before entering it.
    pub reflected_before_entering: LossPart,
    /// Leaving the scene without meeting anything (the source overshoots the plate).
    pub missed: LossPart,
    /// Direct light (never absorbed or scattered) out of the top: back out after reflections
    /// inside.
    pub unconverted_top: LossPart,
    /// Direct light out of the bottom: transmitted through the plate.
    pub unconverted_bottom: LossPart,
    /// Re-emitted or scattered light out of the top: the escape cone towards the sun.
    pub escape_cone_top: LossPart,
    /// Re-emitted or scattered light out of the bottom.
    pub escape_cone_bottom: LossPart,
    /// Everything out of the four edges (the solar cells' share).
    pub edges: LossPart,
    /// Absorbed by the host (its own absorption, not the dye's).
    pub host_absorbed: LossPart,
    /// Absorbed by the dye and not re-emitted: the quantum-yield loss.
    pub quantum_yield_loss: LossPart,
    /// Re-emitted photons' energy below the absorbed ones': the Stokes shift.
    pub stokes_heat: LossPart,
    /// Absorbed by opaque or fluorescent surfaces.
    pub surfaces_absorbed: LossPart,
    /// Russian roulette, the bounce limit and free-flight reweighting, net (zero in
    /// expectation except the bounce limit's loss).
    pub roulette_and_reweighting: LossPart,
    /// The incident power minus every part above, W.
    pub unaccounted_w: f64,
}

/// The loss split of box_faces detector `name` (its figures `name.top.direct` ...).
pub fn loss_split(scene: &Scene, t: &RunTally, name: &str) -> LossSplit {
    let incident_w = t.ledger_value(LedgerTerm::Emitted);
    let part = |v: WithError| LossPart {
        power_w: v,
        fraction: WithError {
            value: v.value / incident_w,
            std_error: v.std_error / incident_w,
        },
    };
    let face = |label: &str| part(figure(scene, t, &format!("{name}.{label}")));
    let term = |x: LedgerTerm| part(t.ledger(x).into());
    let net = |plus: &[LedgerTerm], minus: &[LedgerTerm]| {
        let v = |xs: &[LedgerTerm]| xs.iter().map(|x| t.ledger_value(*x)).sum::<f64>();
        // the terms' errors added in quadrature (they are nearly independent)
        let se = plus
            .iter()
            .chain(minus)
            .map(|x| t.ledger(*x).std_error.powi(2))
            .sum::<f64>()
            .sqrt();
        part(WithError {
            value: v(plus) - v(minus),
            std_error: se,
        })
    };
    let mut s = LossSplit {
        incident_w,
        reflected_before_entering: term(LedgerTerm::ReflectedBeforeEntering),
        missed: term(LedgerTerm::EscapedUntouched),
        unconverted_top: face("top.direct"),
        unconverted_bottom: face("bottom.direct"),
        escape_cone_top: face("top.diffuse"),
        escape_cone_bottom: face("bottom.diffuse"),
        edges: face("edges"),
        host_absorbed: term(LedgerTerm::HeatHost),
        quantum_yield_loss: term(LedgerTerm::HeatQuantumYield),
        stokes_heat: term(LedgerTerm::HeatStokes),
        surfaces_absorbed: term(LedgerTerm::Absorbed),
        roulette_and_reweighting: net(
            &[
                LedgerTerm::RouletteKilled,
                LedgerTerm::Lost,
                LedgerTerm::ReweightLost,
            ],
            &[LedgerTerm::RouletteGained, LedgerTerm::ReweightGained],
        ),
        unaccounted_w: 0.0,
    };
    s.unaccounted_w = incident_w - s.parts().iter().map(|(_, p)| p.power_w.value).sum::<f64>();
    s
}

impl LossSplit {
    /// Every part with its name in summary.json, in the order of the light's path.
    pub fn parts(&self) -> [(&'static str, LossPart); 12] {
        [
            ("reflected_before_entering", self.reflected_before_entering),
            ("missed", self.missed),
            ("unconverted_top", self.unconverted_top),
            ("unconverted_bottom", self.unconverted_bottom),
            ("escape_cone_top", self.escape_cone_top),
            ("escape_cone_bottom", self.escape_cone_bottom),
            ("edges", self.edges),
            ("host_absorbed", self.host_absorbed),
            ("quantum_yield_loss", self.quantum_yield_loss),
            ("stokes_heat", self.stokes_heat),
            ("surfaces_absorbed", self.surfaces_absorbed),
            ("roulette_and_reweighting", self.roulette_and_reweighting),
        ]
    }

    /// Lines for the run's printout: each part in % of the incident power.
    pub fn describe(&self) -> Vec<String> {
        let pct = |p: LossPart| {
            format!(
                "{:.2} +- {:.2} %",
                100.0 * p.fraction.value,
                100.0 * p.fraction.std_error
            )
        };
        let parts = self.parts();
        let line = |range: std::ops::Range<usize>| {
            parts[range]
                .iter()
                .map(|(n, p)| format!("{} {}", n.replace('_', " "), pct(*p)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        vec![
            format!("  power in ({:.6e} W): {}", self.incident_w, line(0..2)),
            format!("  power out: {}", line(2..7)),
            format!(
                "  heat and the rest: {}; unaccounted {:.2e} W",
                line(7..12),
                self.unaccounted_w
            ),
        ]
    }
}
