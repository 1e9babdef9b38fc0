//! The lane columns of hero-wavelength packets (docs/model.md, "Hero wavelength sampling"):
//! per photon `lanes` bins (lane 0 the hero, which drives the path), each lane's share of
//! the packet's power and its spectral-MIS weight. Rows of `lanes` values per photon, in the
//! batch's photon order; empty unless the run uses the hero estimator.

/// Most lanes a packet carries.
pub const MAX_LANES: usize = 8;

#[derive(Clone, Debug, Default)]
pub struct HeroLanes {
    /// Lanes per photon (0 until the first hero packet is pushed).
    pub lanes: usize,
    /// Each lane's bin.
    pub bin: Vec<u16>,
    /// q_m: lane m's part of the packet's power (the row sums to one).
    pub share: Vec<f64>,
    /// rho_m: lane m's path density over the sum of all lanes' (the row sums to one).
    pub mis: Vec<f64>,
}

impl HeroLanes {
    pub fn clear(&mut self) {
        self.bin.clear();
        self.share.clear();
        self.mis.clear();
    }

    /// Append a freshly emitted packet with lane bins `bins`: equal shares and MIS weights.
    pub fn push(&mut self, bins: &[u16]) {
        assert!((1..=MAX_LANES).contains(&bins.len()), "1 to 8 lanes");
        debug_assert!(self.lanes == 0 || self.lanes == bins.len());
        self.lanes = bins.len();
        let equal = 1.0 / bins.len() as f64;
        self.bin.extend_from_slice(bins);
        self.share.extend(bins.iter().map(|_| equal));
        self.mis.extend(bins.iter().map(|_| equal));
    }

    /// The lane rows of photon `i`: bins, shares, MIS weights.
    #[inline]
    pub fn rows_mut(&mut self, i: usize) -> (&mut [u16], &mut [f64], &mut [f64]) {
        let r = i * self.lanes..(i + 1) * self.lanes;
        (
            &mut self.bin[r.clone()],
            &mut self.share[r.clone()],
            &mut self.mis[r],
        )
    }

    /// Overwrite photon `d`'s rows with photon `k`'s of `src` (a lane refilled in place).
    pub fn copy_row_from(&mut self, d: usize, src: &HeroLanes, k: usize) {
        let l = src.lanes;
        if l == 0 {
            return;
        }
        self.lanes = l;
        let (from, to) = (k * l..(k + 1) * l, d * l..(d + 1) * l);
        self.bin[to.clone()].copy_from_slice(&src.bin[from.clone()]);
        self.share[to.clone()].copy_from_slice(&src.share[from.clone()]);
        self.mis[to].copy_from_slice(&src.mis[from]);
    }

    /// Append photon `k`'s rows of `src` (a lane appended at refill).
    pub fn push_row_from(&mut self, src: &HeroLanes, k: usize) {
        let l = src.lanes;
        if l == 0 {
            return;
        }
        self.lanes = l;
        let from = k * l..(k + 1) * l;
        self.bin.extend_from_slice(&src.bin[from.clone()]);
        self.share.extend_from_slice(&src.share[from.clone()]);
        self.mis.extend_from_slice(&src.mis[from]);
    }

    /// Keep the rows of photons whose `dead` flag is false, in order (the batch's
    /// compaction).
    pub fn retain(&mut self, dead: impl Fn(usize) -> bool) {
        let l = self.lanes;
        if l == 0 || self.bin.is_empty() {
            return;
        }
        let photons = self.bin.len() / l;
        let mut w = 0;
        for r in 0..photons {
            if dead(r) {
                continue;
            }
            if w != r {
                self.bin.copy_within(r * l..(r + 1) * l, w * l);
                self.share.copy_within(r * l..(r + 1) * l, w * l);
                self.mis.copy_within(r * l..(r + 1) * l, w * l);
            }
            w += 1;
        }
        self.bin.truncate(w * l);
        self.share.truncate(w * l);
        self.mis.truncate(w * l);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn retain_keeps_the_survivors_rows_in_order() {
        let mut h = HeroLanes::default();
        for p in 0..4u16 {
            h.push(&[p, p + 10, p + 20, p + 30]);
            h.share[4 * p as usize] = p as f64;
        }
        h.retain(|r| r == 1 || r == 2);
        assert_eq!(h.bin, vec![0, 10, 20, 30, 3, 13, 23, 33]);
        assert_eq!(h.share[4], 3.0);
        assert_eq!(h.mis.len(), 8);
    }
}
