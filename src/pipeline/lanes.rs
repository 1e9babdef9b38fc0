//! A streaming worker's lanes: a photon array of fixed width (the batch size) kept full by
//! refilling the lanes of dead photons with newly emitted ones, so that a wavefront step
//! works on a full array instead of a batch's long multiple-scattering tail.
//!
//! Photons of several batches share the lanes. Each batch in flight owns a ring slot `r`;
//! its photon `j` is lane-tagged `r * batch_size + j`, which indexes the shared staging
//! ledgers and tags its exit records. After every step the new records move to their batch's
//! own `ExitBatch` (in event order per photon); when a batch's last photon dies its ledgers
//! follow and the batch is handed on, holding exactly what tracing it alone gives: photon g draws only from stream f(seed, g) and every per-photon sum is
//! taken in the same order, so refilling cannot change any tally.

use super::counters::StageCounters;
use super::trace::{count, step as wavefront_step};
use crate::config::Estimator;
use crate::photon::{ExitBatch, Fate, PhotonBatch};
use crate::scene::Scene;
use crate::systems::emit::emit_photon_staged;
use crate::tally::moments::block_photons;
use std::time::Instant;

/// Batches a worker keeps in flight. A batch stays open until its slowest photon dies; with
/// this many, a straggler rarely stops the refill (see docs/architecture.md, streaming).
pub const FLIGHTS: usize = 16;

/// The tag of a dead lane whose death is already counted.
const RETIRED: u32 = u32::MAX;

/// One batch in flight.
struct Flight {
    exits: ExitBatch,
    /// Next photon of the run to emit, and the end of the batch's photons.
    next: u64,
    end: u64,
    /// Emitted and not yet dead.
    live: u64,
}

impl Flight {
    fn finished(&self) -> bool {
        self.next == self.end && self.live == 0
    }
}

pub struct Lanes<'s> {
    scene: &'s Scene,
    width: usize,
    batch_size: u64,
    weight_w: f64,
    lanes: PhotonBatch,
    /// Ledgers (by tag) and exit records (tagged) of every batch in flight.
    staging: ExitBatch,
    flights: Vec<Option<Flight>>,
    /// The ring slot whose batch is being emitted.
    emitting: Option<usize>,
    /// Newly emitted photons on their way into the lanes.
    fresh: PhotonBatch,
    /// The dead lanes, ascending: those the last step killed (found as it counts them) and
    /// those no photon has refilled yet.
    holes: Vec<usize>,
    scratch: Vec<f64>,
    live: usize,
}

impl<'s> Lanes<'s> {
    pub fn new(scene: &'s Scene) -> Self {
        Self::with_flights(scene, FLIGHTS)
    }

    /// Lanes keeping at most `flights` batches in flight.
    pub fn with_flights(scene: &'s Scene, flights: usize) -> Self {
        let bins = scene.grid.bins;
        let run = &scene.run;
        let batch_size = run.batch_size as u64;
        let tags = flights as u64 * batch_size;
        assert!(tags < RETIRED as u64, "lane tags fit below RETIRED");
        let mut staging = ExitBatch::default();
        staging.reset(bins, 0, tags, batch_size);
        // records are pushed here first: the flights receive only what it keeps
        staging.drop_faces = !scene.layout.records_faces;
        Self {
            scene,
            width: run.batch_size as usize,
            batch_size,
            weight_w: scene.total_power_w / run.photons as f64,
            lanes: PhotonBatch::new(bins),
            staging,
            flights: (0..flights).map(|_| None).collect(),
            emitting: None,
            fresh: PhotonBatch::new(bins),
            holes: Vec::new(),
            scratch: Vec::new(),
            live: 0,
        }
    }

    /// Photons alive in the lanes.
    pub fn live(&self) -> usize {
        self.live
    }

    /// Fill every free lane with new photons, starting batches from `claim` (which gives
    /// the next batch of the run to trace, or none) as the emitting one runs out;
    /// `spare` supplies a recycled `ExitBatch` for each.
    pub fn refill(
        &mut self,
        claim: &mut dyn FnMut() -> Option<u64>,
        spare: &mut dyn FnMut() -> ExitBatch,
        counters: &mut StageCounters,
    ) {
        let room = self.holes.len() + (self.width - self.lanes.len());
        // hero lanes are pushed, never overwritten: those photons go through `fresh`
        let in_place = self.scene.run.estimator != Estimator::Hero;
        self.fresh.clear();
        let t = Instant::now();
        let mut emitted = 0;
        while emitted < room {
            let Some(r) = self.emitting_slot(claim, spare) else {
                break;
            };
            let f = self.flights[r].as_mut().expect("emitting slot in flight");
            let n = ((room - emitted) as u64).min(f.end - f.next);
            let (scene, w) = (self.scene, self.weight_w);
            let tag0 = r * self.batch_size as usize;
            for (k, g) in (emitted..).zip(f.next..f.next + n) {
                let tag = (tag0 + (g - f.exits.first_photon) as usize) as u32;
                let (exits, ledgers) = (&mut f.exits, &mut self.staging.ledgers);
                if in_place {
                    let lane = self.holes.get(k).copied();
                    emit_photon_staged(&mut self.lanes, lane, scene, g, w, exits, ledgers, tag);
                } else {
                    emit_photon_staged(&mut self.fresh, None, scene, g, w, exits, ledgers, tag);
                }
            }
            emitted += n as usize;
            f.next += n;
            f.live += n;
        }
        counters.emission.record(t, emitted);
        let t = Instant::now();
        self.place_fresh();
        self.live += emitted - self.fresh.len();
        let filled = emitted.min(self.holes.len());
        self.holes.drain(..filled);
        // after the run's last emission the lanes drain: compact as a lone batch would
        let dead = self.lanes.len() - self.live;
        if 4 * dead > self.lanes.len() {
            self.lanes.compact();
            self.holes.clear();
        }
        counters.lanes.record(t, emitted);
    }

    /// The ring slot to emit from: the emitting batch while it has photons left, else a new
    /// batch from `claim` in a free slot (none when the ring is full or the run is done).
    fn emitting_slot(
        &mut self,
        claim: &mut dyn FnMut() -> Option<u64>,
        spare: &mut dyn FnMut() -> ExitBatch,
    ) -> Option<usize> {
        if let Some(r) = self.emitting {
            let f = self.flights[r].as_ref().expect("emitting slot in flight");
            if f.next < f.end {
                return Some(r);
            }
        }
        let r = self.flights.iter().position(Option::is_none)?;
        let b = claim()?;
        let run = &self.scene.run;
        let first = b * self.batch_size;
        let photons = run.photons.saturating_sub(first).min(self.batch_size);
        let mut exits = spare();
        // its ledgers are staged until it retires
        exits.reset_but_ledgers(
            self.scene.grid.bins,
            first,
            photons,
            block_photons(run.batch_size),
        );
        exits.batch_id = b;
        self.flights[r] = Some(Flight {
            exits,
            next: first,
            end: first + photons,
            live: 0,
        });
        self.emitting = Some(r);
        Some(r)
    }

    /// Move the fresh (hero) photons into the dead lanes, then append the rest.
    fn place_fresh(&mut self) {
        let n = self.fresh.len();
        for k in 0..n {
            match self.holes.get(k) {
                Some(&d) => self.lanes.copy_photon_from(d, &mut self.fresh, k),
                None => {
                    self.lanes.push_photon_from(&self.fresh, k);
                }
            }
        }
        self.live += n;
    }

    /// One wavefront step over the lanes; hands its exit records to their batches and
    /// counts each death against its batch.
    pub fn step(&mut self, counters: &mut StageCounters) {
        let (lanes, staging) = (&mut self.lanes, &mut self.staging);
        wavefront_step(
            lanes,
            self.scene,
            staging,
            &mut self.scratch,
            counters,
            self.live,
        );
        let t = Instant::now();
        self.distribute_records();
        self.collect_dead();
        debug_assert_eq!(self.live, self.lanes.len() - count(&self.lanes, Fate::Dead));
        counters.lanes.record(t, 0);
    }

    /// Count every photon the last step killed against its batch, retag its lane `RETIRED`
    /// and add the lane to the holes, kept ascending: the one pass over the lanes between
    /// a step and the refill.
    fn collect_dead(&mut self) {
        let had = self.holes.len();
        let lanes = &mut self.lanes;
        for i in 0..lanes.len() {
            if lanes.fate[i] == Fate::Dead && lanes.photon[i] != RETIRED {
                let r = lanes.photon[i] as usize / self.batch_size as usize;
                let f = self.flights[r].as_mut();
                f.expect("photon's batch in flight").live -= 1;
                lanes.photon[i] = RETIRED;
                self.holes.push(i);
            }
        }
        self.live -= self.holes.len() - had;
        if had > 0 && self.holes.len() > had {
            // unfilled holes from before and the step's: rare (the ring full, or the run's end)
            self.holes.sort_unstable();
        }
    }

    /// Hand every batch whose photons are all dead to `done`, its records ordered by photon.
    pub fn retire(&mut self, counters: &mut StageCounters, done: &mut dyn FnMut(ExitBatch)) {
        for r in 0..self.flights.len() {
            if !self.flights[r].as_ref().is_some_and(Flight::finished) {
                continue;
            }
            let t = Instant::now();
            let mut f = self.flights[r].take().expect("finished slot in flight");
            // emission overwrites a staged ledger whole: the slot needs no clearing
            let tag0 = r * self.batch_size as usize;
            let tags = tag0..tag0 + f.exits.photons as usize;
            f.exits
                .ledgers
                .extend_from_slice(&self.staging.ledgers[tags]);
            f.exits.order_by_photon();
            if self.emitting == Some(r) {
                self.emitting = None;
            }
            counters.lanes.record(t, 0);
            done(f.exits);
        }
    }

    /// Move the records and heat deposits the last step staged into their batches
    /// (untagged), each once, in event order.
    fn distribute_records(&mut self) {
        let (nb, bs) = (self.staging.bins, self.batch_size as usize);
        let s = &mut self.staging;
        for i in 0..s.len() {
            let tag = s.photon[i] as usize;
            let r = tag / bs;
            let f = self.flights[r].as_mut().expect("record's batch in flight");
            // weight 1: the staged power is already weighted, and x * 1.0 == x
            f.exits.push(
                s.kind[i],
                (tag - r * bs) as u32,
                s.pos[i],
                s.dir[i],
                s.diffuse[i],
                1.0,
                &s.power[i * nb..(i + 1) * nb],
            );
        }
        s.kind.clear();
        s.photon.clear();
        s.pos.clear();
        s.dir.clear();
        s.diffuse.clear();
        s.power.clear();
        for d in &s.heat.records {
            let tag = d.photon as usize;
            let r = tag / bs;
            let f = self.flights[r].as_mut().expect("deposit's batch in flight");
            let mut mine = *d;
            mine.photon = (tag - r * bs) as u32;
            f.exits.heat.records.push(mine);
        }
        s.heat.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::trace::trace_batch;
    use crate::systems::emit::emit;
    use std::path::Path;

    /// Batch `b` traced alone, as the scalar-order reference.
    fn alone(scene: &Scene, b: u64) -> ExitBatch {
        let run = &scene.run;
        let bs = run.batch_size as u64;
        let (first, n) = (b * bs, run.photons.saturating_sub(b * bs).min(bs));
        let mut exits = ExitBatch::default();
        exits.reset(scene.grid.bins, first, n, block_photons(run.batch_size));
        let mut batch = PhotonBatch::new(scene.grid.bins);
        let w = scene.total_power_w / run.photons as f64;
        emit(&mut batch, scene, first..first + n, w, &mut exits);
        let mut c = StageCounters::default();
        trace_batch(&mut batch, scene, &mut exits, &mut Vec::new(), &mut c);
        exits
    }

    /// A record as comparable bits: kind, photon, position and direction, diffuse, power.
    type Record = (String, u32, [u64; 6], bool, Vec<u64>);

    /// The records of `e` in photon order.
    fn records(e: &ExitBatch) -> Vec<Record> {
        let bits = |v: glam::DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        (e.order.iter().map(|&r| r as usize))
            .map(|r| {
                let (p, d) = (bits(e.pos[r]), bits(e.dir[r]));
                (
                    format!("{:?}", e.kind[r]),
                    e.photon[r],
                    [p[0], p[1], p[2], d[0], d[1], d[2]],
                    e.diffuse[r],
                    e.row(r).iter().map(|x| x.to_bits()).collect(),
                )
            })
            .collect()
    }

    /// The heat deposits of `e` in photon order, as bits: photon, position, region, heat.
    fn deposits(e: &ExitBatch) -> Vec<(u32, [u64; 3], u16, u64)> {
        (0..e.heat.len())
            .map(|k| {
                let d = e.heat.in_order(k);
                let bits = [d.pos.x.to_bits(), d.pos.y.to_bits(), d.pos.z.to_bits()];
                (d.photon, bits, d.region, d.heat_w.to_bits())
            })
            .collect()
    }

    #[test]
    fn refilled_lanes_give_every_batch_exactly_as_traced_alone() {
        let led = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml");
        // 12 batches, the last one partial, so batches overlap in the lanes and one is short;
        // a heat map, so that collisions record their deposits
        let text = std::fs::read_to_string(&led)
            .unwrap()
            .replace("\"data/", "\"@CONFIGS@/data/")
            + "[detector.heat]\nkind = \"heat_map\"\nbody = \"cap\"\n";
        let text = text
            .replace("photons = 200000", "photons = 3000")
            .replace("batch_size = 1024", "batch_size = 256");
        let scene = crate::scene::test_support::scene_from_toml(&text);
        assert!(scene.layout.records_heat);
        // 2 in flight: the ring fills and a straggler holds the refill back
        for flights in [FLIGHTS, 2] {
            check_against_alone(&scene, Lanes::with_flights(&scene, flights));
        }
    }

    fn check_against_alone(scene: &Scene, mut lanes: Lanes<'_>) {
        let mut next = 0u64;
        let mut claim = || (next < 12).then(|| (next, next += 1).0);
        let mut spare = ExitBatch::default;
        let mut c = StageCounters::default();
        let mut done: Vec<ExitBatch> = Vec::new();
        loop {
            lanes.refill(&mut claim, &mut spare, &mut c);
            if lanes.live() == 0 {
                break;
            }
            lanes.step(&mut c);
            lanes.retire(&mut c, &mut |e| done.push(e));
        }
        done.sort_by_key(|e| e.batch_id);
        assert_eq!(
            done.iter().map(|e| e.batch_id).collect::<Vec<_>>(),
            (0..12).collect::<Vec<_>>()
        );
        for e in &done {
            let want = alone(scene, e.batch_id);
            assert_eq!(
                (e.first_photon, e.photons),
                (want.first_photon, want.photons)
            );
            assert_eq!(e.ledgers, want.ledgers, "batch {}", e.batch_id);
            assert_eq!(e.emitted, want.emitted, "batch {}", e.batch_id);
            assert_eq!(records(e), records(&want), "batch {}", e.batch_id);
            assert_eq!(deposits(e), deposits(&want), "batch {}", e.batch_id);
        }
    }
}
