//! One batch of photon packets in structure-of-arrays layout. Positions and directions are
//! columns; the spectrum is one row of `bins` values per photon (power fractions summing to
//! one; the packet's power is `weight` times the row). Each photon carries its own random
//! stream and its index in the batch (its ledger row), both moving with it at compaction.

use crate::geometry::Face;
use crate::rng::BatchRng;
use glam::DVec3;

/// What happens to a photon next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// Free flight from its position.
    Propagating,
    /// Reached a boundary; `hit` says which.
    AtInterface,
    /// Collided with a particle or the binder.
    Collided,
    /// Gone: escaped, absorbed, rouletted or cut; removed at compaction.
    Dead,
}

/// The boundary a photon in `AtInterface` stands on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hit {
    None,
    /// Leaving body `body` through `face` (outward normal).
    Exit {
        body: u16,
        face: Face,
        normal: DVec3,
    },
    /// Entering body `body` through `face` (outward normal of the body).
    Enter {
        body: u16,
        face: Face,
        normal: DVec3,
    },
    /// Striking opaque surface `surface` travelling along -z (`from_above`) or +z.
    Surface {
        surface: u16,
    },
    /// Nothing ahead: leaves the scene.
    Escape,
}

/// Region index of the surrounding medium; bodies are 1..
pub const WORLD: u16 = 0;

#[derive(Clone, Debug)]
pub struct PhotonBatch {
    pub batch_id: u64,
    pub bins: usize,
    pub pos: Vec<DVec3>,
    pub dir: Vec<DVec3>,
    pub weight: Vec<f64>,
    pub spectrum: Vec<f64>,
    /// Monochromatic estimator: the photon's bin.
    pub bin: Vec<u16>,
    pub region: Vec<u16>,
    pub fate: Vec<Fate>,
    pub hit: Vec<Hit>,
    /// Collisions and surface events so far (bounce limit).
    pub events: Vec<u32>,
    /// Scattering or re-emission events so far (0 = direct light).
    pub scatters: Vec<u32>,
    /// Weight at emission (roulette threshold is relative to it).
    pub initial_weight: Vec<f64>,
    /// Index of the photon in its batch (its row of the batch's ledgers).
    pub photon: Vec<u32>,
    /// The photon's random stream.
    pub rng: Vec<BatchRng>,
    /// Hero estimator: each photon's lanes (empty otherwise).
    pub hero: super::hero_lanes::HeroLanes,
}

impl PhotonBatch {
    pub fn new(bins: usize) -> Self {
        Self {
            batch_id: 0,
            bins,
            pos: Vec::new(),
            dir: Vec::new(),
            weight: Vec::new(),
            spectrum: Vec::new(),
            bin: Vec::new(),
            region: Vec::new(),
            fate: Vec::new(),
            hit: Vec::new(),
            events: Vec::new(),
            scatters: Vec::new(),
            initial_weight: Vec::new(),
            photon: Vec::new(),
            rng: Vec::new(),
            hero: Default::default(),
        }
    }

    pub fn len(&self) -> usize {
        self.weight.len()
    }

    pub fn is_empty(&self) -> bool {
        self.weight.is_empty()
    }

    pub fn clear(&mut self) {
        self.pos.clear();
        self.dir.clear();
        self.weight.clear();
        self.spectrum.clear();
        self.bin.clear();
        self.region.clear();
        self.fate.clear();
        self.hit.clear();
        self.events.clear();
        self.scatters.clear();
        self.initial_weight.clear();
        self.photon.clear();
        self.rng.clear();
        self.hero.clear();
    }

    /// Append photon `photon` of the batch with its stream `rng`; the spectrum row starts at
    /// zero for the caller to fill.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        pos: DVec3,
        dir: DVec3,
        weight: f64,
        bin: u16,
        region: u16,
        photon: u32,
        rng: BatchRng,
    ) -> usize {
        let i = self.len();
        self.pos.push(pos);
        self.dir.push(dir);
        self.weight.push(weight);
        self.spectrum.resize(self.spectrum.len() + self.bins, 0.0);
        self.bin.push(bin);
        self.region.push(region);
        self.fate.push(Fate::Propagating);
        self.hit.push(Hit::None);
        self.events.push(0);
        self.scatters.push(0);
        self.initial_weight.push(weight);
        self.photon.push(photon);
        self.rng.push(rng);
        i
    }

    pub fn row(&self, i: usize) -> &[f64] {
        &self.spectrum[i * self.bins..(i + 1) * self.bins]
    }

    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.spectrum[i * self.bins..(i + 1) * self.bins]
    }

    /// Remove dead photons, keeping the survivors' order (exit records then come out in the
    /// same order whoever traces the batch).
    pub fn compact(&mut self) {
        let nb = self.bins;
        let fate = &self.fate;
        self.hero.retain(|r| fate[r] == Fate::Dead);
        let mut w = 0;
        for r in 0..self.len() {
            if self.fate[r] == Fate::Dead {
                continue;
            }
            if w != r {
                self.pos[w] = self.pos[r];
                self.dir[w] = self.dir[r];
                self.weight[w] = self.weight[r];
                self.spectrum.copy_within(r * nb..(r + 1) * nb, w * nb);
                self.bin[w] = self.bin[r];
                self.region[w] = self.region[r];
                self.fate[w] = self.fate[r];
                self.hit[w] = self.hit[r];
                self.events[w] = self.events[r];
                self.scatters[w] = self.scatters[r];
                self.initial_weight[w] = self.initial_weight[r];
                self.photon[w] = self.photon[r];
                self.rng.swap(w, r);
            }
            w += 1;
        }
        self.pos.truncate(w);
        self.dir.truncate(w);
        self.weight.truncate(w);
        self.spectrum.truncate(w * nb);
        self.bin.truncate(w);
        self.region.truncate(w);
        self.fate.truncate(w);
        self.hit.truncate(w);
        self.events.truncate(w);
        self.scatters.truncate(w);
        self.initial_weight.truncate(w);
        self.photon.truncate(w);
        self.rng.truncate(w);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compaction_keeps_survivors_in_order() {
        let mut b = PhotonBatch::new(2);
        for k in 0..5 {
            let rng = BatchRng::for_photon(1, k);
            let i = b.push(
                DVec3::splat(k as f64),
                DVec3::Z,
                k as f64,
                0,
                WORLD,
                k as u32,
                rng,
            );
            b.row_mut(i)[1] = k as f64;
        }
        b.fate[1] = Fate::Dead;
        b.fate[3] = Fate::Dead;
        b.compact();
        assert_eq!(b.weight, vec![0.0, 2.0, 4.0]);
        assert_eq!(b.spectrum, vec![0.0, 0.0, 0.0, 2.0, 0.0, 4.0]);
        assert_eq!(b.photon, vec![0, 2, 4]);
        // each survivor keeps its own stream
        let want = BatchRng::for_photon(1, 4).next_u64();
        assert_eq!(b.rng[2].next_u64(), want);
    }
}
