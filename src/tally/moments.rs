//! Block tallies and run totals. The statistical unit is a block of photons fixed by photon
//! index (photons kK..(k+1)K of the run, K = `block_photons`), not the engine's batch: a
//! batch bins its exits block by block, photon by photon, into a sparse scratch tally, and
//! the run adds each block: sum x_b and sum x_b^2 / n_b, so the variance of a total over N
//! photons is N / (B - 1) * (sum x_b^2 / n_b - (sum x_b)^2 / N), exact for unequal block
//! sizes (x_b has mean n_b mu and variance n_b sigma^2). With per-photon random streams the
//! blocks, and so the tally, are the same bit for bit whatever the engine, thread count or
//! batch size (any multiple of K).

use super::batch_sums::BatchSums;
use super::figures::{FigureGroups, COMPONENTS};
use super::fixed::{from_fixed, FixedScale};
use crate::photon::exits::BatchLedger;
use serde::Deserialize;
use serde::Serialize;

pub use crate::photon::ledger_term::{LedgerTerm, LedgerUnit, LEDGER_LEN, LEDGER_TERMS};

/// Photons per statistical block at most; a block never spans two batches.
pub const MAX_BLOCK_PHOTONS: u64 = 256;

/// Photons per statistical block for batches of `batch_size`: the largest power of two that
/// divides the batch size, up to `MAX_BLOCK_PHOTONS` (256 for any batch size that is a
/// multiple of 256, so such runs block alike). The tally header's batch size fixes it.
pub fn block_photons(batch_size: u32) -> u64 {
    assert!(batch_size > 0, "a batch holds photons");
    (1u64 << batch_size.trailing_zeros()).min(MAX_BLOCK_PHOTONS)
}

/// A layout block no row of the scratch holds.
const NO_ROW: u32 = u32::MAX;

/// One block's binned exits: a row of cells (one spectrum) for each layout block it touched,
/// in the order first touched, so that adding it to the run costs what the block touched,
/// not the whole layout, and each thread's scratch is sized by what a statistical block
/// reaches (4 B per layout block for the row table), not by the layout's cells.
#[derive(Clone, Debug)]
pub struct BatchTally {
    pub bins: usize,
    /// Row k holds the cells of layout block `touched[k]`.
    rows: Vec<f64>,
    touched: Vec<u32>,
    /// Per layout block: its row, or `NO_ROW`.
    row_of: Vec<u32>,
    pub ledger: BatchLedger,
    pub photons: u64,
    /// The block's index in the run (its first photon / `block_photons`).
    pub block_id: u64,
    /// `[figure][component]` sums of this block.
    pub figure_values: Vec<f64>,
}

impl BatchTally {
    pub fn new(bins: usize, blocks: usize, figures: usize) -> Self {
        assert!(u32::try_from(blocks).is_ok(), "layout blocks fit 32 bits");
        Self {
            bins,
            rows: Vec::new(),
            touched: Vec::new(),
            row_of: vec![NO_ROW; blocks],
            ledger: BatchLedger::default(),
            photons: 0,
            block_id: 0,
            figure_values: vec![0.0; figures * COMPONENTS],
        }
    }

    /// The layout blocks touched, in the order of their rows.
    pub fn touched(&self) -> &[u32] {
        &self.touched
    }

    /// The cells of the k-th touched block (`touched()[k]`).
    pub fn row(&self, k: usize) -> &[f64] {
        &self.rows[k * self.bins..(k + 1) * self.bins]
    }

    /// Touched blocks, their rows (row k for `touched[k]`) and figure sums, borrowed apart.
    pub fn split_for_figures(&mut self) -> (&[u32], &[f64], &mut [f64]) {
        (&self.touched, &self.rows, &mut self.figure_values)
    }

    /// The first cell of block `block`'s row, the row zeroed and appended when first touched.
    #[inline]
    fn row_start(&mut self, block: usize) -> usize {
        let mut k = self.row_of[block];
        if k == NO_ROW {
            k = self.touched.len() as u32;
            self.row_of[block] = k;
            self.touched.push(block as u32);
            self.rows.resize(self.rows.len() + self.bins, 0.0);
        }
        k as usize * self.bins
    }

    /// Add `power` (one spectrum) into block `block`.
    #[inline]
    pub fn add(&mut self, block: usize, power: &[f64]) {
        let start = self.row_start(block);
        let cells = &mut self.rows[start..start + self.bins];
        match (cells, power) {
            // a grey run's one cell: one addition, not a zipped loop
            ([c], [p]) => *c += p,
            (cells, power) => {
                for (c, p) in cells.iter_mut().zip(power) {
                    *c += p;
                }
            }
        }
    }

    /// Add `value` into cell `cell` of the layout's flat array (a detector whose cells are
    /// not spectra: a heat map's voxels).
    #[inline]
    pub fn add_cell(&mut self, cell: usize, value: f64) {
        let block = cell / self.bins;
        let start = self.row_start(block);
        self.rows[start + (cell - block * self.bins)] += value;
    }

    /// Empty, ready for the next block.
    pub fn reset(&mut self) {
        for &b in &self.touched {
            self.row_of[b as usize] = NO_ROW;
        }
        self.touched.clear();
        self.rows.clear();
        self.ledger = BatchLedger::default();
        self.photons = 0;
        self.figure_values.fill(0.0);
    }
}

/// A figure with its standard error.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub std_error: f64,
}

/// Run totals over statistical blocks, in exact fixed point (see `fixed`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunTally {
    pub bins: usize,
    pub scale: FixedScale,
    pub sum: Vec<i128>,
    pub sum_sq_per_n: Vec<i128>,
    pub ledger_sum: [i128; LEDGER_LEN],
    pub ledger_sum_sq_per_n: [i128; LEDGER_LEN],
    pub photons: u64,
    /// Statistical blocks added.
    pub blocks: u64,
    /// The batches this tally holds, as sorted disjoint half-open ranges.
    pub batch_ranges: Vec<(u64, u64)>,
    pub figures: FigureGroups,
}

/// The fixed-point units (of the value and of its square) of ledger term `i`.
pub(super) fn ledger_units(s: &FixedScale, i: usize) -> (f64, f64) {
    match LedgerTerm::ALL[i].unit() {
        LedgerUnit::Power => (s.power_w, s.power_sq),
        LedgerUnit::PhotonRate => (s.photons, s.photons_sq),
        LedgerUnit::Count => (s.count, s.count_sq),
    }
}

impl RunTally {
    pub fn new(bins: usize, blocks: usize, figures: usize, scale: FixedScale) -> Self {
        Self {
            bins,
            scale,
            sum: vec![0; bins * blocks],
            sum_sq_per_n: vec![0; bins * blocks],
            ledger_sum: [0; LEDGER_LEN],
            ledger_sum_sq_per_n: [0; LEDGER_LEN],
            photons: 0,
            blocks: 0,
            batch_ranges: Vec::new(),
            figures: FigureGroups::new(figures),
        }
    }

    /// Add one statistical block (converted as a batch's blocks are, `BatchSums`).
    pub fn add_block(&mut self, b: &BatchTally) {
        let mut s = BatchSums::new(self.scale);
        s.add_block(b);
        self.add_sums(&s);
    }

    /// Add a whole batch's sums (integer additions only) and record the batch as done.
    pub fn add_batch(&mut self, s: &BatchSums) {
        self.add_sums(s);
        self.record_batch(s.batch_id);
    }

    fn add_sums(&mut self, s: &BatchSums) {
        assert_eq!(s.scale, self.scale, "sums in the run's units");
        for ((&i, &x), &x2) in s.cell.iter().zip(&s.sum).zip(&s.sum_sq_per_n) {
            self.sum[i as usize] += x;
            self.sum_sq_per_n[i as usize] += x2;
        }
        for i in 0..LEDGER_LEN {
            self.ledger_sum[i] += s.ledger_sum[i];
            self.ledger_sum_sq_per_n[i] += s.ledger_sum_sq_per_n[i];
        }
        let w = s.figure_values.len() / s.figure_blocks.len().max(1);
        for (k, &(block_id, photons)) in s.figure_blocks.iter().enumerate() {
            let values = &s.figure_values[k * w..(k + 1) * w];
            (self.figures).add_fixed(block_id, photons, values, self.scale.power_w);
        }
        self.photons += s.photons;
        self.blocks += s.blocks;
    }

    /// Note that batch `batch_id` is complete (its blocks added).
    pub fn record_batch(&mut self, batch_id: u64) {
        insert_range(&mut self.batch_ranges, (batch_id, batch_id + 1))
            .expect("a batch is added once");
    }

    /// The total and its error from the sums; `unit_sq` is the fixed-point unit of the
    /// squares. Each block's square is rounded to that unit, so the variance is known only to
    /// about N `unit_sq`: a nonzero total's error is at least sqrt(N `unit_sq`) (about
    /// 3e-14 of the source power). Without that floor a bin reached only by packets of
    /// negligible weight (a hero lane's share of 1e-17, whose squares all round to zero)
    /// would read as exact, error zero.
    fn estimate(&self, sum: f64, sum_sq_per_n: f64, unit_sq: f64) -> Estimate {
        let n = self.photons as f64;
        let std_error = if self.blocks > 1 && n > 0.0 {
            let var = (n / (self.blocks - 1) as f64 * (sum_sq_per_n - sum * sum / n)).max(0.0);
            let floor = if sum != 0.0 {
                (n * unit_sq).sqrt()
            } else {
                0.0
            };
            var.sqrt().max(floor)
        } else {
            f64::NAN
        };
        Estimate {
            value: sum,
            std_error,
        }
    }

    pub fn ledger(&self, t: LedgerTerm) -> Estimate {
        let i = t as usize;
        let (u, u2) = ledger_units(&self.scale, i);
        self.estimate(
            from_fixed(self.ledger_sum[i], u),
            from_fixed(self.ledger_sum_sq_per_n[i], u2),
            u2,
        )
    }

    /// A ledger term's total.
    pub fn ledger_value(&self, t: LedgerTerm) -> f64 {
        from_fixed(
            self.ledger_sum[t as usize],
            ledger_units(&self.scale, t as usize).0,
        )
    }

    pub fn cell(&self, i: usize) -> Estimate {
        self.estimate(
            from_fixed(self.sum[i], self.scale.power_w),
            from_fixed(self.sum_sq_per_n[i], self.scale.power_sq),
            self.scale.power_sq,
        )
    }

    /// Power per bin (W) of block `b`.
    pub fn block(&self, b: usize) -> Vec<f64> {
        self.sum[b * self.bins..(b + 1) * self.bins]
            .iter()
            .map(|&v| from_fixed(v, self.scale.power_w))
            .collect()
    }

    /// Every total times `f`, as if each block held `f` times its photons: a partial tally
    /// of n of N photons, scaled by N / n, estimates the whole run, with per-photon figures
    /// (collisions per photon) unchanged. The photon counts scale with the sums and the sums
    /// of squares per photon by `f` alone (x_b^2 / n_b), so standard errors scale by `f`,
    /// those of the extrapolation. For reports only; not exact.
    pub fn scaled(&self, f: f64) -> RunTally {
        let mut t = self.clone();
        let s = |v: &mut i128| *v = (*v as f64 * f) as i128;
        let n = |v: &mut u64| *v = (*v as f64 * f).round() as u64;
        t.sum.iter_mut().for_each(s);
        t.sum_sq_per_n.iter_mut().for_each(s);
        t.ledger_sum.iter_mut().for_each(s);
        t.ledger_sum_sq_per_n.iter_mut().for_each(s);
        t.figures.values.iter_mut().for_each(s);
        t.figures.photons.iter_mut().for_each(n);
        n(&mut t.photons);
        t
    }

    /// Merge `o` into this tally; refuses overlapping batches.
    pub fn merge(&mut self, o: &RunTally) -> Result<(), String> {
        if self.bins != o.bins
            || self.sum.len() != o.sum.len()
            || self.figures.figures != o.figures.figures
            || self.scale != o.scale
        {
            return Err("tallies of different layouts or runs".into());
        }
        for r in &o.batch_ranges {
            insert_range(&mut self.batch_ranges, *r)?;
        }
        for (a, b) in self.sum.iter_mut().zip(&o.sum) {
            *a += b;
        }
        for (a, b) in self.sum_sq_per_n.iter_mut().zip(&o.sum_sq_per_n) {
            *a += b;
        }
        for i in 0..LEDGER_LEN {
            self.ledger_sum[i] += o.ledger_sum[i];
            self.ledger_sum_sq_per_n[i] += o.ledger_sum_sq_per_n[i];
        }
        self.figures.merge(&o.figures);
        self.photons += o.photons;
        self.blocks += o.blocks;
        Ok(())
    }
}

/// Insert a half-open range into sorted disjoint ranges, joining neighbours; errors if it
/// overlaps one.
pub fn insert_range(ranges: &mut Vec<(u64, u64)>, r: (u64, u64)) -> Result<(), String> {
    let i = ranges.partition_point(|x| x.1 <= r.0);
    if i < ranges.len() && ranges[i].0 < r.1 {
        return Err(format!(
            "batches {}..{} overlap batches {}..{} already present",
            r.0, r.1, ranges[i].0, ranges[i].1
        ));
    }
    ranges.insert(i, r);
    // join with neighbours
    if i + 1 < ranges.len() && ranges[i].1 == ranges[i + 1].0 {
        ranges[i].1 = ranges[i + 1].1;
        ranges.remove(i + 1);
    }
    if i > 0 && ranges[i - 1].1 == ranges[i].0 {
        ranges[i - 1].1 = ranges[i].1;
        ranges.remove(i);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_error_of_a_known_variance() {
        // each photon contributes 1 with probability p: the total over N has variance N p (1-p)
        let mut rng = crate::rng::BatchRng::from_seed(3);
        let (p, per_batch, batches) = (0.3, 1000u64, 400);
        let mut run = RunTally::new(1, 1, 0, FixedScale::for_run(400.0, 400_000, 1.0));
        let mut b = BatchTally::new(1, 1, 0);
        for bid in 0..batches {
            b.reset();
            b.block_id = bid;
            b.photons = per_batch;
            let hits = (0..per_batch).filter(|_| rng.uniform() < p).count() as f64;
            b.add(0, &[hits]);
            run.add_block(&b);
            run.record_batch(bid);
        }
        let e = run.cell(0);
        let n = (per_batch * batches) as f64;
        let expected_se = (n * p * (1.0 - p)).sqrt();
        // the SE estimate from 400 batches is good to ~ 1/sqrt(2*400) = 3.5 %
        assert!(
            (e.std_error / expected_se - 1.0).abs() < 4.0 * 0.035,
            "{} vs {}",
            e.std_error,
            expected_se
        );
        assert!(((e.value - n * p) / expected_se).abs() < 4.0);
    }
}

#[cfg(test)]
mod scaled_tests {
    use super::*;

    /// A tally of `batches` blocks of 100 photons, each scoring Bernoulli(0.3) hits into
    /// cell 0 and the collision counter.
    fn bernoulli_tally(batches: u64) -> RunTally {
        let mut rng = crate::rng::BatchRng::from_seed(5);
        let mut run = RunTally::new(1, 1, 0, FixedScale::for_run(1.0, 100 * batches, 1.0));
        let mut b = BatchTally::new(1, 1, 0);
        for bid in 0..batches {
            b.reset();
            b.block_id = bid;
            b.photons = 100;
            let hits = (0..100).filter(|_| rng.uniform() < 0.3).count() as f64;
            b.add(0, &[hits]);
            b.ledger[LedgerTerm::Collisions] = 40.0 * hits;
            run.add_block(&b);
            run.record_batch(bid);
        }
        run
    }

    #[test]
    fn a_total_of_negligible_weights_is_not_exact() {
        // 1e-20 of the source power per block: every square rounds to zero in fixed point
        let (blocks, per_block) = (64u64, 256u64);
        let scale = FixedScale::for_run(1.0, blocks * per_block, 1.0);
        let mut run = RunTally::new(1, 1, 0, scale);
        let mut b = BatchTally::new(1, 1, 0);
        for bid in 0..blocks {
            b.reset();
            b.block_id = bid;
            b.photons = per_block;
            b.add(0, &[if bid % 2 == 0 { 1e-20 } else { 0.0 }]);
            run.add_block(&b);
            run.record_batch(bid);
        }
        assert_eq!(run.sum_sq_per_n[0], 0, "the squares are below the unit");
        let e = run.cell(0);
        assert!(e.value > 0.0);
        // the error is the squares' resolution, far above the value: not an exact figure
        let floor = ((blocks * per_block) as f64 * scale.power_sq).sqrt();
        assert_eq!(e.std_error, floor);
        assert!(e.std_error > 1e3 * e.value, "{e:?}");
        // an empty cell stays exactly zero
        let mut empty = RunTally::new(1, 1, 0, scale);
        for bid in 0..2 {
            b.reset();
            b.block_id = bid;
            b.photons = per_block;
            empty.add_block(&b);
        }
        assert_eq!(empty.cell(0).std_error, 0.0);
    }

    #[test]
    fn a_scaled_tally_keeps_per_photon_figures_and_scales_its_errors() {
        let t = bernoulli_tally(50);
        let f = 32.0;
        let s = t.scaled(f);
        assert_eq!(s.photons, 32 * t.photons);
        let per_photon = |t: &RunTally| t.ledger_value(LedgerTerm::Collisions) / t.photons as f64;
        assert!((per_photon(&s) / per_photon(&t) - 1.0).abs() < 1e-12);
        let (e, es) = (t.cell(0), s.cell(0));
        assert!((es.value / e.value - f).abs() < 1e-9 * f);
        // the error of the extrapolation: f times the partial tally's
        assert!(
            (es.std_error / e.std_error - f).abs() < 1e-9 * f,
            "{} vs {}",
            es.std_error,
            f * e.std_error
        );
    }
}

#[cfg(test)]
mod range_tests {
    use super::insert_range;

    #[test]
    fn ranges_join_and_refuse_overlaps() {
        let mut r = Vec::new();
        insert_range(&mut r, (4, 8)).unwrap();
        insert_range(&mut r, (0, 2)).unwrap();
        insert_range(&mut r, (2, 4)).unwrap();
        assert_eq!(r, vec![(0, 8)]);
        insert_range(&mut r, (10, 12)).unwrap();
        assert!(insert_range(&mut r, (7, 9)).is_err());
        assert!(insert_range(&mut r, (11, 11 + 1)).is_err());
        insert_range(&mut r, (8, 10)).unwrap();
        assert_eq!(r, vec![(0, 12)]);
    }
}
