//! One batch of photon packets in structure-of-arrays layout. Positions and directions are
//! columns; the spectrum is one row of `bins` values per photon (power fractions summing to
//! one; the packet's power is `weight` times the row). The batch owns its random stream.

use crate::config::FaceName;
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
        face: FaceName,
        normal: DVec3,
    },
    /// Entering body `body` through `face` (outward normal of the body).
    Enter {
        body: u16,
        face: FaceName,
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
    pub rng: BatchRng,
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
            rng: BatchRng::from_seed(0),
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
    }

    /// Append one photon; the spectrum row starts at zero for the caller to fill.
    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, pos: DVec3, dir: DVec3, weight: f64, bin: u16, region: u16) -> usize {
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
        i
    }

    pub fn row(&self, i: usize) -> &[f64] {
        &self.spectrum[i * self.bins..(i + 1) * self.bins]
    }

    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.spectrum[i * self.bins..(i + 1) * self.bins]
    }

    /// Remove dead photons, keeping the survivors' order (so the random stream is consumed
    /// in the same order whoever traces the batch).
    pub fn compact(&mut self) {
        let nb = self.bins;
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compaction_keeps_survivors_in_order() {
        let mut b = PhotonBatch::new(2);
        for k in 0..5 {
            let i = b.push(DVec3::splat(k as f64), DVec3::Z, k as f64, 0, WORLD);
            b.row_mut(i)[1] = k as f64;
        }
        b.fate[1] = Fate::Dead;
        b.fate[3] = Fate::Dead;
        b.compact();
        assert_eq!(b.weight, vec![0.0, 2.0, 4.0]);
        assert_eq!(b.spectrum, vec![0.0, 0.0, 0.0, 2.0, 0.0, 4.0]);
    }
}
