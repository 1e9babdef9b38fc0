//! A digest of the tally arrays (FNV-1a 64 over their bit patterns), so that runs can be
//! compared bit for bit across thread counts, shards and merges.

use super::RunTally;

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// Hex digest of sums, sums of squares, ledger, figure groups and photon count.
pub fn tally_digest(t: &RunTally) -> String {
    let mut h = FNV_OFFSET;
    let all = t
        .sum
        .iter()
        .chain(&t.sum_sq_per_n)
        .chain(&t.ledger_sum)
        .chain(&t.ledger_sum_sq_per_n)
        .chain(&t.figures.values);
    for v in all {
        h = fnv(h, &v.to_le_bytes());
    }
    for p in &t.figures.photons {
        h = fnv(h, &p.to_le_bytes());
    }
    h = fnv(h, &t.photons.to_le_bytes());
    format!("{h:016x}")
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
