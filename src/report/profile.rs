//! The per-stage profile: wall time, items, items per second and mean batch occupancy per
//! stage, plus segments and interactions per photon. Stage times are summed over threads,
//! so with N workers they add up to about N times the wall time.

use crate::pipeline::counters::{StageCounters, StageTime};
use crate::tally::{LedgerTerm, RunTally};
use serde::Serialize;
use std::fmt::Write;

#[derive(Clone, Debug, Serialize)]
pub struct StageProfile {
    pub stage: &'static str,
    pub wall_s: f64,
    pub items: u64,
    pub items_per_s: f64,
    /// Mean live photons per call over the batch size (wavefront stages).
    pub mean_batch_occupancy: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Profile {
    pub stages: Vec<StageProfile>,
    pub segments_per_photon: f64,
    pub interactions_per_photon: f64,
    pub run_wall_s: f64,
}

impl Profile {
    pub fn new(c: &StageCounters, t: &RunTally, batch_size: u32, run_wall_s: f64) -> Self {
        let st = |stage: &'static str, s: &StageTime, occupancy: bool| StageProfile {
            stage,
            wall_s: s.wall_s,
            items: s.items,
            items_per_s: if s.wall_s > 0.0 {
                s.items as f64 / s.wall_s
            } else {
                0.0
            },
            mean_batch_occupancy: (occupancy && s.calls > 0)
                .then(|| s.items as f64 / (s.calls as f64 * batch_size as f64)),
        };
        let stages = vec![
            st("emission", &c.emission, false),
            st("transport", &c.transport, true),
            st("particle_interaction", &c.particle_interaction, true),
            st("interface_refraction", &c.interface_refraction, true),
            st("detection", &c.detection, false),
            st("ordered_tally_add", &c.ordered_add, false),
            st("scalar_trace", &c.scalar_trace, false),
            st("lane_bookkeeping", &c.lanes, false),
            st("wait_worker_for_batch", &c.worker_wait, false),
            st("wait_detection_for_result", &c.collector_wait, false),
        ];
        let n = t.photons.max(1) as f64;
        Self {
            stages,
            segments_per_photon: t.ledger_value(LedgerTerm::Segments) / n,
            interactions_per_photon: t.ledger_value(LedgerTerm::Collisions) / n,
            run_wall_s,
        }
    }
}

/// The profile as a text table.
pub fn table(s: &super::Summary) -> String {
    let p = &s.profile;
    let mut out = format!(
        "{:<28} {:>10} {:>12} {:>12} {:>10}\n",
        "stage", "wall_s", "items", "items/s", "occupancy"
    );
    for st in p.stages.iter().filter(|st| st.items > 0 || st.wall_s > 0.0) {
        let occ = st
            .mean_batch_occupancy
            .map_or(String::from("-"), |o| format!("{o:.3}"));
        let _ = writeln!(
            out,
            "{:<28} {:>10.3} {:>12} {:>12.4e} {:>10}",
            st.stage, st.wall_s, st.items, st.items_per_s, occ
        );
    }
    let _ = writeln!(
        out,
        "run wall {:.3} s on {} threads; {:.2} segments and {:.2} interactions per photon",
        p.run_wall_s, s.threads, p.segments_per_photon, p.interactions_per_photon
    );
    out
}
