//! Where heat is deposited: one record per collision that turned power into heat (binder
//! and grain absorption not re-emitted, Stokes loss, quantum-yield loss), written by the
//! interaction stage only when the scene has a heat map, and binned by detection photon by
//! photon, as exits are (docs/model.md, "Heat deposition").

use glam::DVec3;

/// One deposit. A record is one push (not one per column): the interaction stage writes
/// one per absorbing collision, and detection reads them in photon order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatDeposit {
    /// The photon (index in the batch, or lane tag while staged).
    pub photon: u32,
    /// The region (medium) of the collision: 0 the world, `i + 1` body `i`.
    pub region: u16,
    /// The collision point, mm.
    pub pos: DVec3,
    /// Heat deposited, W (the packet weight already folded in).
    pub heat_w: f64,
}

/// A batch's heat deposits.
#[derive(Clone, Debug, Default)]
pub struct HeatDeposits {
    pub records: Vec<HeatDeposit>,
    /// Record indices sorted by photon, records of one photon in event order.
    pub order: Vec<u32>,
}

impl HeatDeposits {
    pub fn clear(&mut self) {
        self.records.clear();
        self.order.clear();
    }

    pub fn len(&self) -> usize {
        self.records.len()
    }

    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    #[inline]
    pub fn push(&mut self, photon: u32, pos: DVec3, region: u16, heat_w: f64) {
        self.records.push(HeatDeposit {
            photon,
            region,
            pos,
            heat_w,
        });
    }

    /// The deposit `order[k]`: the k-th in photon order.
    #[inline]
    pub fn in_order(&self, k: usize) -> &HeatDeposit {
        &self.records[self.order[k] as usize]
    }

    /// Sort the records of a batch of `photons` photons by photon (stable).
    pub fn order_by_photon(&mut self, photons: usize) {
        let photon: Vec<u32> = self.records.iter().map(|d| d.photon).collect();
        order_by_photon(&photon, photons, &mut self.order);
    }
}

/// Record indices of `photon` (each record's photon, below `photons`) sorted by photon, in
/// record order within a photon: a stable counting sort into `order`.
pub fn order_by_photon(photon: &[u32], photons: usize, order: &mut Vec<u32>) {
    if photon.is_sorted() {
        // the scalar engine's records (one photon at a time): the stable order is theirs
        order.clear();
        order.extend(0..photon.len() as u32);
        return;
    }
    let mut start = vec![0u32; photons + 1];
    for &p in photon {
        start[p as usize + 1] += 1;
    }
    for j in 1..start.len() {
        start[j] += start[j - 1];
    }
    order.clear();
    order.resize(photon.len(), 0);
    for (r, &p) in photon.iter().enumerate() {
        let slot = &mut start[p as usize];
        order[*slot as usize] = r as u32;
        *slot += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::order_by_photon;
    use crate::rng::BatchRng;

    #[test]
    fn the_order_is_the_stable_sort_by_photon_sorted_or_not() {
        let mut rng = BatchRng::from_seed(41);
        for sorted in [false, true] {
            let mut photon: Vec<u32> = (0..500).map(|_| (rng.uniform() * 40.0) as u32).collect();
            if sorted {
                photon.sort();
            }
            let mut want: Vec<u32> = (0..photon.len() as u32).collect();
            want.sort_by_key(|&r| photon[r as usize]);
            let mut order = vec![7; 3];
            order_by_photon(&photon, 40, &mut order);
            assert_eq!(order, want, "sorted input: {sorted}");
        }
    }
}
