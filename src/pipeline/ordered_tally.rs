//! The run tally fed in batch order: batches' fixed-point sums arrive from the workers in
//! any order and are added once every batch before them has been, so `on_batch` (progress,
//! checkpoints) always sees a prefix of whole batches. Both engines' collectors use it.

use super::counters::StageCounters;
use super::in_order::InOrder;
use crate::scene::Scene;
use crate::tally::{BatchSums, RunTally};
use crossbeam_channel::Sender;
use std::time::Instant;

pub struct OrderedTally {
    pub pending: InOrder<BatchSums>,
    pub tally: RunTally,
}

impl OrderedTally {
    /// The tally of `scene`'s run from batch `first` on: `resume` (a checkpoint holding the
    /// batches before it) or an empty one.
    pub fn new(scene: &Scene, resume: Option<RunTally>, first: u64) -> Self {
        let tally = resume.unwrap_or_else(|| {
            let (bins, blocks, figures) =
                (scene.grid.bins, scene.layout.blocks, scene.figures.len());
            RunTally::new(bins, blocks, figures, scene.fixed_scale())
        });
        Self {
            pending: InOrder::new(first),
            tally,
        }
    }

    /// Take `sums`, then add every batch now due (integer additions only), report each to
    /// `on_batch` and hand its sums back to `free`.
    pub fn accept(
        &mut self,
        sums: BatchSums,
        counters: &mut StageCounters,
        on_batch: &mut dyn FnMut(u64, &RunTally),
        free: &Sender<BatchSums>,
    ) {
        self.pending.push(sums.batch_id, sums);
        while let Some(s) = self.pending.pop_ready() {
            let t = Instant::now();
            self.tally.add_batch(&s);
            counters.ordered_add.record(t, s.len());
            on_batch(s.photons, &self.tally);
            // the workers have gone only when the run is over
            let _ = free.send(s);
        }
    }
}
