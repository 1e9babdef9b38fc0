//! Per-stage wall time and item counts, bracketing each system call (rapier's
//! stages_counters): the cost of timing is per batch and wavefront step, not per photon.

use serde::Serialize;
use std::ops::AddAssign;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct StageTime {
    pub wall_s: f64,
    /// Photons (or records) passed through the stage.
    pub items: u64,
    /// System calls (batches or wavefront steps).
    pub calls: u64,
}

impl StageTime {
    pub fn record(&mut self, since: Instant, items: usize) {
        self.wall_s += since.elapsed().as_secs_f64();
        self.items += items as u64;
        self.calls += 1;
    }
}

impl AddAssign for StageTime {
    fn add_assign(&mut self, o: Self) {
        self.wall_s += o.wall_s;
        self.items += o.items;
        self.calls += o.calls;
    }
}

#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct StageCounters {
    pub emission: StageTime,
    pub transport: StageTime,
    pub particle_interaction: StageTime,
    pub interface_refraction: StageTime,
    /// Binning a batch's exits and converting its blocks to fixed point, on the thread that
    /// traced it (items: exit records).
    pub detection: StageTime,
    /// Adding each batch's fixed-point sums to the run tally in batch order, on the
    /// collecting thread (items: nonzero cells added).
    pub ordered_add: StageTime,
    /// The scalar engine's whole per-photon loop (emission to death, binning included).
    pub scalar_trace: StageTime,
    /// Streaming workers' lane bookkeeping: placing fresh photons, counting deaths, moving
    /// a finished batch's records out of the shared staging.
    pub lanes: StageTime,
    /// Time workers waited to hand over a batch, and the collector for a result.
    pub worker_wait: StageTime,
    pub collector_wait: StageTime,
}

impl AddAssign for StageCounters {
    fn add_assign(&mut self, o: Self) {
        self.emission += o.emission;
        self.transport += o.transport;
        self.particle_interaction += o.particle_interaction;
        self.interface_refraction += o.interface_refraction;
        self.detection += o.detection;
        self.ordered_add += o.ordered_add;
        self.scalar_trace += o.scalar_trace;
        self.lanes += o.lanes;
        self.worker_wait += o.worker_wait;
        self.collector_wait += o.collector_wait;
    }
}

pub fn wait_time(since: Instant) -> Duration {
    since.elapsed()
}
