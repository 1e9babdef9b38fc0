//! The one digest of a tally (FNV-1a 64 over the bit patterns of everything that defines its
//! figures), so that runs can be compared bit for bit across thread counts, shards and
//! merges. `run`, `merge` and `report` all print this digest of the tally as stored (never
//! of a copy scaled to the whole run). The batch ranges are left out: they count the
//! engine's batches, which differ between batch sizes that give the same tally; the photon
//! and block counts that the figures depend on are in.

use super::moments::LEDGER_LEN;
use super::{LedgerTerm, RunTally};
use crate::io::fnv::Fnv1a;

struct Fnv(Fnv1a);

impl Fnv {
    fn bytes(&mut self, bytes: &[u8]) {
        self.0.write(bytes);
    }
    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn ints(&mut self, v: &[i128]) {
        self.u64(v.len() as u64);
        for x in v {
            self.bytes(&x.to_le_bytes());
        }
    }
}

/// Hex digest of the layout (bins, figure count), the fixed-point units of every sum
/// (`scale`, the figures' `unit`), the sums and sums of squares of cells and ledger, the
/// figure groups, and the photon and block counts.
pub fn tally_digest(t: &RunTally) -> String {
    let mut h = Fnv(Fnv1a::new());
    h.u64(t.bins as u64);
    let s = &t.scale;
    for unit in [
        s.power_w,
        s.power_sq,
        s.photons,
        s.photons_sq,
        s.count,
        s.count_sq,
    ] {
        h.f64(unit);
    }
    h.ints(&t.sum);
    h.ints(&t.sum_sq_per_n);
    // the last ledger terms (the surface flows, the dispersion collapses, the loss split) are
    // hashed only where a run booked any (a fluorescent surface, a dispersive interface, a
    // box_faces detector), so a scene with none keeps the digest it had before they existed
    let flows = LedgerTerm::SurfaceReflected as usize;
    let collapses = LedgerTerm::DispersionCollapses as usize;
    h.ints(&t.ledger_sum[..flows]);
    h.ints(&t.ledger_sum_sq_per_n[..flows]);
    let split = LedgerTerm::HeatHost as usize;
    for terms in [flows..collapses, collapses..split, split..LEDGER_LEN] {
        if t.ledger_sum[terms.clone()]
            .iter()
            .chain(&t.ledger_sum_sq_per_n[terms.clone()])
            .any(|x| *x != 0)
        {
            h.ints(&t.ledger_sum[terms.clone()]);
            h.ints(&t.ledger_sum_sq_per_n[terms]);
        }
    }
    h.u64(t.figures.figures as u64);
    h.f64(t.figures.unit);
    h.ints(&t.figures.values);
    h.u64(t.figures.photons.len() as u64);
    for p in &t.figures.photons {
        h.u64(*p);
    }
    h.u64(t.photons);
    h.u64(t.blocks);
    format!("{:016x}", h.0.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RunTally {
        let mut t = RunTally::new(2, 2, 1, crate::tally::FixedScale::for_run(1.0, 1, 1.0));
        t.figures.unit = t.scale.power_w;
        t
    }

    #[test]
    fn digest_sees_one_bit_of_any_sum() {
        let a = tally_digest(&sample());
        let mut t = sample();
        t.sum[3] = 1;
        assert_ne!(a, tally_digest(&t));
        let mut t = sample();
        t.ledger_sum_sq_per_n[12] = 1;
        assert_ne!(a, tally_digest(&t));
        let mut t = sample();
        t.ledger_sum[LedgerTerm::SurfaceTransmitted as usize] = 1;
        assert_ne!(a, tally_digest(&t));
        let mut t = sample();
        t.ledger_sum_sq_per_n[LedgerTerm::DispersionCollapses as usize] = 1;
        assert_ne!(a, tally_digest(&t));
        let mut t = sample();
        t.figures.photons[63] = 1;
        assert_ne!(a, tally_digest(&t));
    }

    #[test]
    fn digest_sees_the_units_and_counts() {
        let a = tally_digest(&sample());
        let forged: [fn(&mut RunTally); 5] = [
            |t| t.figures.unit = f64::from_bits(t.figures.unit.to_bits() ^ 1 << 62),
            |t| t.scale.power_w *= 2.0,
            |t| t.scale.count_sq *= 2.0,
            |t| t.blocks += 1,
            |t| t.photons += 1,
        ];
        for f in forged {
            let mut t = sample();
            f(&mut t);
            assert_ne!(a, tally_digest(&t));
        }
        // the batch ranges are bookkeeping of the engine's batches, not of the figures
        let mut t = sample();
        t.batch_ranges = vec![(0, 4)];
        assert_eq!(a, tally_digest(&t));
    }
}
