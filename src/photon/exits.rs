//! Light leaving a body or the scene, as recorded by the refraction stage and binned into
//! tallies by the detection stage (in batch order, for determinism).

use crate::config::FaceName;
use crate::tally::moments::{LedgerTerm, LEDGER_LEN};
use glam::DVec3;
use std::ops::{Index, IndexMut};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExitKind {
    /// Refracted out of `body` through `face`.
    Face { body: u16, face: FaceName },
    /// Left the scene towards infinity.
    Escape,
}

/// A batch's exit records and its scalar ledger terms (W).
#[derive(Clone, Debug, Default)]
pub struct ExitBatch {
    pub batch_id: u64,
    pub photons: u64,
    pub bins: usize,
    pub kind: Vec<ExitKind>,
    pub pos: Vec<DVec3>,
    pub dir: Vec<DVec3>,
    /// Whether the light was scattered or re-emitted at least once.
    pub diffuse: Vec<bool>,
    /// Power per bin, W (weight already folded in).
    pub power: Vec<f64>,
    /// Emitted power per bin, W.
    pub emitted: Vec<f64>,
    pub ledger: BatchLedger,
}

/// Energy bookkeeping of one batch (docs/model.md, energy ledger): one value per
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
    pub fn clear(&mut self, bins: usize) {
        self.bins = bins;
        self.kind.clear();
        self.pos.clear();
        self.dir.clear();
        self.diffuse.clear();
        self.power.clear();
        self.emitted.clear();
        self.emitted.resize(bins, 0.0);
        self.ledger = BatchLedger::default();
    }

    /// Drop the records, keeping the ledger and emitted spectrum (the scalar engine bins
    /// each photon's exits as it dies).
    pub fn clear_records(&mut self) {
        self.kind.clear();
        self.pos.clear();
        self.dir.clear();
        self.diffuse.clear();
        self.power.clear();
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

    /// Record an exit of `weight` times `spectrum`.
    pub fn push(
        &mut self,
        kind: ExitKind,
        pos: DVec3,
        dir: DVec3,
        diffuse: bool,
        weight: f64,
        spectrum: &[f64],
    ) {
        self.kind.push(kind);
        self.pos.push(pos);
        self.dir.push(dir);
        self.diffuse.push(diffuse);
        self.power.extend(spectrum.iter().map(|s| s * weight));
    }
}
