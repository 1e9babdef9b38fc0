//! A digest of the tally arrays (FNV-1a 64 over their bit patterns), so that runs can be
//! compared bit for bit across thread counts, shards and merges.

use super::RunTally;
use crate::io::fnv::Fnv1a;

/// Hex digest of sums, sums of squares, ledger, figure groups and photon count.
pub fn tally_digest(t: &RunTally) -> String {
    let mut h = Fnv1a::new();
    let all = t
        .sum
        .iter()
        .chain(&t.sum_sq_per_n)
        .chain(&t.ledger_sum)
        .chain(&t.ledger_sum_sq_per_n)
        .chain(&t.figures.values);
    for v in all {
        h.write(&v.to_le_bytes());
    }
    for p in &t.figures.photons {
        h.write(&p.to_le_bytes());
    }
    h.write(&t.photons.to_le_bytes());
    format!("{:016x}", h.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digest_sees_one_bit() {
        let mut t = RunTally::new(2, 2, 1, crate::tally::FixedScale::for_run(1.0, 1, 1.0));
        let a = tally_digest(&t);
        t.sum[3] = 1;
        assert_ne!(a, tally_digest(&t));
    }
}
