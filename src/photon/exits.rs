//! Light leaving a body or the scene, as recorded by the refraction stage and binned into
//! tallies by the detection stage (in batch order, for determinism).

use super::heat::HeatDeposits;
use super::ledger_term::{LedgerTerm, LEDGER_LEN};
use crate::geometry::Face;
use glam::DVec3;
use std::ops::{Index, IndexMut};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExitKind {
    /// Refracted out of `body` through `face`.
    Face { body: u16, face: Face },
    /// Left the scene towards infinity.
    Escape,
}

/// A batch's exit records, each photon's ledger and each statistical block's emitted
/// spectrum. Detection bins the records photon by photon (`order`), so that every sum comes
/// out in the same order whatever engine traced the batch.
#[derive(Clone, Debug, Default)]
pub struct ExitBatch {
    pub batch_id: u64,
    /// Index in the run of the batch's first photon.
    pub first_photon: u64,
    pub photons: u64,
    /// Photons per statistical block (the last one of a run may hold fewer).
    pub block_photons: u64,
    pub bins: usize,
    pub kind: Vec<ExitKind>,
    /// The photon (index in the batch) each record belongs to.
    pub photon: Vec<u32>,
    pub pos: Vec<DVec3>,
    pub dir: Vec<DVec3>,
    /// Whether the light was scattered or re-emitted at least once.
    pub diffuse: Vec<bool>,
    /// Power per bin, W (weight already folded in).
    pub power: Vec<f64>,
    /// Emitted power per bin, W, one row per statistical block.
    pub emitted: Vec<f64>,
    /// Each photon's ledger.
    pub ledgers: Vec<BatchLedger>,
    /// Record indices sorted by photon, records of one photon in event order.
    pub order: Vec<u32>,
    /// Where heat was deposited (recorded only for scenes with a heat map).
    pub heat: HeatDeposits,
    /// Drop the records of faces (`push` keeps only escapes): set by the engines where no
    /// detector bins face records (`TallyLayout::records_faces`), so that a photon leaving
    /// a slab makes one record, not two. Off by default; `reset` keeps it.
    pub drop_faces: bool,
}

/// Energy bookkeeping of one photon or block (docs/model.md, energy ledger): one value per
/// `LedgerTerm` (W, photons/s or counts, as the term's unit says), indexed by the term.
/// Surfaces absorb into `Absorbed`; binder absorption, Stokes loss and quantum-yield loss go
/// to `Heat`; `Lost` is what the bounce limit cut; the reweighting terms are the net weight
/// change of the importance reweighting (zero in expectation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BatchLedger([f64; LEDGER_LEN]);

impl BatchLedger {
    /// The values in storage order (`LedgerTerm::ALL`).
    pub fn values(&self) -> &[f64; LEDGER_LEN] {
        &self.0
    }
}

impl std::ops::AddAssign<&BatchLedger> for BatchLedger {
    fn add_assign(&mut self, o: &BatchLedger) {
        for (a, b) in self.0.iter_mut().zip(&o.0) {
            *a += b;
        }
    }
}

impl Index<LedgerTerm> for BatchLedger {
    type Output = f64;
    #[inline(always)]
    fn index(&self, t: LedgerTerm) -> &f64 {
        &self.0[t as usize]
    }
}

impl IndexMut<LedgerTerm> for BatchLedger {
    #[inline(always)]
    fn index_mut(&mut self, t: LedgerTerm) -> &mut f64 {
        &mut self.0[t as usize]
    }
}

impl ExitBatch {
    /// Empty, ready for `photons` photons from index `first_photon` of the run in blocks of
    /// `block_photons`.
    pub fn reset(&mut self, bins: usize, first_photon: u64, photons: u64, block_photons: u64) {
        self.reset_but_ledgers(bins, first_photon, photons, block_photons);
        self.ledgers
            .resize(photons as usize, BatchLedger::default());
    }

    /// As `reset`, but the ledgers are left empty: for a batch whose ledgers are kept
    /// elsewhere while it is traced (the streaming lanes' staging) and appended when it is
    /// done, so that they are not cleared only to be overwritten.
    pub fn reset_but_ledgers(
        &mut self,
        bins: usize,
        first_photon: u64,
        photons: u64,
        block_photons: u64,
    ) {
        assert!(block_photons > 0, "a statistical block holds photons");
        self.bins = bins;
        self.first_photon = first_photon;
        self.photons = photons;
        self.block_photons = block_photons;
        self.kind.clear();
        self.photon.clear();
        self.pos.clear();
        self.dir.clear();
        self.diffuse.clear();
        self.power.clear();
        self.order.clear();
        self.heat.clear();
        self.emitted.clear();
        self.emitted.resize(self.blocks() * bins, 0.0);
        self.ledgers.clear();
    }

    /// Statistical blocks in the batch.
    pub fn blocks(&self) -> usize {
        self.photons.div_ceil(self.block_photons) as usize
    }

    /// Emitted power per bin of the block holding photon `photon` of the batch.
    pub fn emitted_row_mut(&mut self, photon: usize) -> &mut [f64] {
        let b = photon / self.block_photons as usize;
        &mut self.emitted[b * self.bins..(b + 1) * self.bins]
    }

    /// Sort the exit records and the heat deposits by photon (stable counting sorts).
    pub fn order_by_photon(&mut self) {
        let photons = self.photons as usize;
        super::heat::order_by_photon(&self.photon, photons, &mut self.order);
        self.heat.order_by_photon(photons);
    }

    pub fn len(&self) -> usize {
        self.kind.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kind.is_empty()
    }

    pub fn row(&self, i: usize) -> &[f64] {
        &self.power[i * self.bins..(i + 1) * self.bins]
    }

    /// Record an exit of photon `photon` carrying `weight` times `spectrum`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn push(
        &mut self,
        kind: ExitKind,
        photon: u32,
        pos: DVec3,
        dir: DVec3,
        diffuse: bool,
        weight: f64,
        spectrum: &[f64],
    ) {
        if self.drop_faces && kind != ExitKind::Escape {
            return;
        }
        self.kind.push(kind);
        self.photon.push(photon);
        self.pos.push(pos);
        self.dir.push(dir);
        self.diffuse.push(diffuse);
        match spectrum {
            // a grey run's one cell: a push, not a call to the general extend
            [s] => self.power.push(s * weight),
            _ => self.power.extend(spectrum.iter().map(|s| s * weight)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropping_faces_keeps_the_escapes_and_nothing_else() {
        let face = ExitKind::Face {
            body: 0,
            face: Face::Top,
        };
        for drop_faces in [false, true] {
            let mut exits = ExitBatch {
                drop_faces,
                ..Default::default()
            };
            exits.reset(1, 0, 2, 2);
            exits.push(face, 0, DVec3::Z, DVec3::Z, false, 0.5, &[1.0]);
            exits.push(ExitKind::Escape, 0, DVec3::Z, DVec3::Z, false, 0.5, &[1.0]);
            let kept: &[ExitKind] = if drop_faces {
                &[ExitKind::Escape]
            } else {
                &[face, ExitKind::Escape]
            };
            assert_eq!(exits.kind, kept);
            assert_eq!(exits.power.len(), kept.len());
            assert!(exits.drop_faces == drop_faces, "reset keeps the setting");
        }
    }
}
