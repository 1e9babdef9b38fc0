//! One batch's share of the run tally, already in fixed point. Each statistical block's
//! cells, ledger and figures are converted (x_b and x_b^2 / n_b, rounded to the run's units)
//! on the thread that binned the batch; what is left for the run is integer additions, cheap
//! enough to do in batch order on one thread. Fixed-point addition is associative, so the
//! run tally is the same bits as adding the blocks one at a time (`RunTally::add_block`).

use super::fixed::{to_fixed, FixedScale};
use super::moments::{ledger_units, BatchTally, LEDGER_LEN};

/// The fixed-point sums of one batch's blocks: sparse over the cells they touched.
#[derive(Clone, Debug)]
pub struct BatchSums {
    pub batch_id: u64,
    /// Photons and statistical blocks of the batch.
    pub photons: u64,
    pub blocks: u64,
    /// The units the sums are in (the run's; checked when added).
    pub scale: FixedScale,
    /// Nonzero cells of every block, in block order (a cell touched by two blocks appears
    /// twice): flat cell index, x_b and x_b^2 / n_b.
    pub(super) cell: Vec<u32>,
    pub(super) sum: Vec<i128>,
    pub(super) sum_sq_per_n: Vec<i128>,
    pub(super) ledger_sum: [i128; LEDGER_LEN],
    pub(super) ledger_sum_sq_per_n: [i128; LEDGER_LEN],
    /// Per block: its id and photons, and its `[figure][component]` sums.
    pub(super) figure_blocks: Vec<(u64, u64)>,
    pub(super) figure_values: Vec<i128>,
}

impl BatchSums {
    /// Empty sums in units `scale`.
    pub fn new(scale: FixedScale) -> Self {
        Self {
            batch_id: 0,
            photons: 0,
            blocks: 0,
            scale,
            cell: Vec::new(),
            sum: Vec::new(),
            sum_sq_per_n: Vec::new(),
            ledger_sum: [0; LEDGER_LEN],
            ledger_sum_sq_per_n: [0; LEDGER_LEN],
            figure_blocks: Vec::new(),
            figure_values: Vec::new(),
        }
    }

    /// Empty, for batch `batch_id` in units `scale` (buffers kept).
    pub fn reset(&mut self, batch_id: u64, scale: FixedScale) {
        self.batch_id = batch_id;
        self.photons = 0;
        self.blocks = 0;
        self.scale = scale;
        self.cell.clear();
        self.sum.clear();
        self.sum_sq_per_n.clear();
        self.ledger_sum = [0; LEDGER_LEN];
        self.ledger_sum_sq_per_n = [0; LEDGER_LEN];
        self.figure_blocks.clear();
        self.figure_values.clear();
    }

    /// Convert block `b` and add it: the conversions `RunTally::add_block` makes, once each.
    pub fn add_block(&mut self, b: &BatchTally) {
        let n = b.photons.max(1) as f64;
        let (u, u2) = (self.scale.power_w, self.scale.power_sq);
        let bins = b.bins;
        for (row, &blk) in b.touched().iter().enumerate() {
            let first = blk as usize * bins;
            for (k, &x) in b.row(row).iter().enumerate() {
                if x == 0.0 {
                    // adds nothing; most of a monochromatic photon's row (the conversion
                    // of a zero is a library call)
                    continue;
                }
                let i = u32::try_from(first + k).expect("tally cells fit 32 bits");
                self.cell.push(i);
                self.sum.push(to_fixed(x, u));
                self.sum_sq_per_n.push(to_fixed(x * x / n, u2));
            }
        }
        for (i, x) in b.ledger.values().iter().enumerate() {
            let (u, u2) = ledger_units(&self.scale, i);
            self.ledger_sum[i] += to_fixed(*x, u);
            self.ledger_sum_sq_per_n[i] += to_fixed(x * x / n, u2);
        }
        self.figure_blocks.push((b.block_id, b.photons));
        let values = b.figure_values.iter().map(|&v| to_fixed(v, u));
        self.figure_values.extend(values);
        self.photons += b.photons;
        self.blocks += 1;
    }

    /// Nonzero cells held (a measure of the work of adding the batch).
    pub fn len(&self) -> usize {
        self.cell.len()
    }

    pub fn is_empty(&self) -> bool {
        self.cell.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tally::figures::COMPONENTS;
    use crate::tally::moments::{LedgerTerm, RunTally};
    use crate::tally::FIGURE_GROUPS;

    const BINS: usize = 4;
    const BLOCKS: usize = 6;
    const FIGURES: usize = 2;

    /// Block `id` of random cells (some zero), ledger terms and figure sums.
    fn random_block(rng: &mut crate::rng::BatchRng, id: u64) -> BatchTally {
        let mut b = BatchTally::new(BINS, BLOCKS, FIGURES);
        b.block_id = id;
        b.photons = 1 + (rng.uniform() * 256.0) as u64;
        for _ in 0..5 {
            let blk = (rng.uniform() * BLOCKS as f64) as usize;
            let row: Vec<f64> = (0..BINS)
                .map(|_| {
                    if rng.uniform() < 0.3 {
                        0.0
                    } else {
                        rng.uniform() * 1e-3
                    }
                })
                .collect();
            b.add(blk, &row);
        }
        b.ledger[LedgerTerm::Collisions] = (rng.uniform() * 1e4).floor();
        b.ledger[LedgerTerm::Segments] = (rng.uniform() * 1e4).floor();
        for v in &mut b.figure_values {
            *v = rng.uniform() * 1e-2;
        }
        b
    }

    /// `RunTally::add_block` as it was before batches were converted on their workers.
    fn add_block_before(run: &mut RunTally, b: &BatchTally) {
        let n = b.photons.max(1) as f64;
        let (u, u2) = (run.scale.power_w, run.scale.power_sq);
        for (row, &blk) in b.touched().iter().enumerate() {
            for (k, &x) in b.row(row).iter().enumerate() {
                let i = blk as usize * BINS + k;
                if x == 0.0 {
                    continue;
                }
                run.sum[i] += to_fixed(x, u);
                run.sum_sq_per_n[i] += to_fixed(x * x / n, u2);
            }
        }
        for (i, x) in b.ledger.values().iter().enumerate() {
            let (u, u2) = ledger_units(&run.scale, i);
            run.ledger_sum[i] += to_fixed(*x, u);
            run.ledger_sum_sq_per_n[i] += to_fixed(x * x / n, u2);
        }
        let unit = run.scale.power_w;
        run.figures
            .add(b.block_id, b.photons, &b.figure_values, unit);
        run.photons += b.photons;
        run.blocks += 1;
    }

    #[test]
    fn batches_added_in_any_order_equal_the_blocks_added_one_by_one() {
        let mut rng = crate::rng::BatchRng::from_seed(17);
        let scale = FixedScale::for_run(1.0, 1 << 20, 1e18);
        // 9 batches of 1 to 4 blocks, the block ids running on across FIGURE_GROUPS
        let mut id = FIGURE_GROUPS as u64 - 3;
        let batches: Vec<Vec<BatchTally>> = (0..9)
            .map(|_| {
                let k = 1 + (rng.uniform() * 4.0) as usize;
                (0..k)
                    .map(|_| (random_block(&mut rng, id), id += 1).0)
                    .collect()
            })
            .collect();
        let mut before = RunTally::new(BINS, BLOCKS, FIGURES, scale);
        for (bid, blocks) in batches.iter().enumerate() {
            blocks.iter().for_each(|b| add_block_before(&mut before, b));
            before.record_batch(bid as u64);
        }
        let sums: Vec<BatchSums> = batches
            .iter()
            .enumerate()
            .map(|(bid, blocks)| {
                let mut s = BatchSums::new(scale);
                s.reset(bid as u64, scale);
                blocks.iter().for_each(|b| s.add_block(b));
                s
            })
            .collect();
        let mut forward = RunTally::new(BINS, BLOCKS, FIGURES, scale);
        sums.iter().for_each(|s| forward.add_batch(s));
        let mut shuffled = RunTally::new(BINS, BLOCKS, FIGURES, scale);
        for k in [4, 0, 8, 2, 6, 1, 7, 3, 5] {
            shuffled.add_batch(&sums[k]);
        }
        assert_eq!(forward, before);
        assert_eq!(shuffled, before);
        assert_eq!(
            before.figures.values.len(),
            FIGURE_GROUPS * FIGURES * COMPONENTS
        );
        let mut one_by_one = RunTally::new(BINS, BLOCKS, FIGURES, scale);
        for b in batches.iter().flatten() {
            one_by_one.add_block(b);
        }
        one_by_one.batch_ranges = before.batch_ranges.clone();
        assert_eq!(one_by_one, before);
    }
}
