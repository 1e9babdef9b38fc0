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

    /// Overwrite photon `i` with a new photon, every column as `push` sets it (the row
    /// zeroed for the caller to fill); the scalar engine reuses its one lane so, instead of
    /// clearing and pushing thirteen columns per photon. Not for hero lanes (`push` them).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn overwrite(
        &mut self,
        i: usize,
        pos: DVec3,
        dir: DVec3,
        weight: f64,
        bin: u16,
        region: u16,
        photon: u32,
        rng: BatchRng,
    ) {
        self.pos[i] = pos;
        self.dir[i] = dir;
        self.weight[i] = weight;
        match self.row_mut(i) {
            // a grey run's one cell: a store, not a call to memset
            [cell] => *cell = 0.0,
            row => row.fill(0.0),
        }
        self.bin[i] = bin;
        self.region[i] = region;
        self.fate[i] = Fate::Propagating;
        self.hit[i] = Hit::None;
        self.events[i] = 0;
        self.scatters[i] = 0;
        self.initial_weight[i] = weight;
        self.photon[i] = photon;
        self.rng[i] = rng;
    }

    /// Overwrite photon `d` with photon `k` of `src`, every column (hero lanes included);
    /// its random stream moves here (swapped with `d`'s). The one place besides `push` and
    /// `compact` that lists the columns: refilled lanes use it.
    pub fn copy_photon_from(&mut self, d: usize, src: &mut PhotonBatch, k: usize) {
        let nb = self.bins;
        self.pos[d] = src.pos[k];
        self.dir[d] = src.dir[k];
        self.weight[d] = src.weight[k];
        self.spectrum[d * nb..(d + 1) * nb].copy_from_slice(src.row(k));
        self.bin[d] = src.bin[k];
        self.region[d] = src.region[k];
        self.fate[d] = src.fate[k];
        self.hit[d] = src.hit[k];
        self.events[d] = src.events[k];
        self.scatters[d] = src.scatters[k];
        self.initial_weight[d] = src.initial_weight[k];
        self.photon[d] = src.photon[k];
        std::mem::swap(&mut self.rng[d], &mut src.rng[k]);
        self.hero.copy_row_from(d, &src.hero, k);
    }

    /// Append photon `k` of `src` with every column (hero lanes included) and a copy of its
    /// stream; returns its index.
    pub fn push_photon_from(&mut self, src: &PhotonBatch, k: usize) -> usize {
        let i = self.push(
            src.pos[k],
            src.dir[k],
            src.weight[k],
            src.bin[k],
            src.region[k],
            src.photon[k],
            src.rng[k].clone(),
        );
        self.row_mut(i).copy_from_slice(src.row(k));
        self.fate[i] = src.fate[k];
        self.hit[i] = src.hit[k];
        self.events[i] = src.events[k];
        self.scatters[i] = src.scatters[k];
        self.initial_weight[i] = src.initial_weight[k];
        self.hero.push_row_from(&src.hero, k);
        i
    }

    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.spectrum[i * self.bins..(i + 1) * self.bins]
    }

    #[inline]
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

    /// Every column of photon `k` of `b`, as comparable bits.
    fn columns(b: &PhotonBatch, k: usize) -> String {
        format!(
            "{:?} {:?} {} {:?} {} {} {:?} {:?} {} {} {} {} {:?}",
            b.pos[k],
            b.dir[k],
            b.weight[k].to_bits(),
            b.row(k),
            b.bin[k],
            b.region[k],
            b.fate[k],
            b.hit[k],
            b.events[k],
            b.scatters[k],
            b.initial_weight[k].to_bits(),
            b.photon[k],
            (
                &b.hero.bin[k * b.hero.lanes..(k + 1) * b.hero.lanes],
                &b.hero.share[k * b.hero.lanes..(k + 1) * b.hero.lanes],
                &b.hero.mis[k * b.hero.lanes..(k + 1) * b.hero.lanes],
            ),
        )
    }

    /// A batch of `n` hero photons whose every column differs from photon to photon.
    fn distinct(n: usize, seed: u64) -> PhotonBatch {
        let mut b = PhotonBatch::new(3);
        for k in 0..n {
            let x = (seed * 100 + k as u64) as f64;
            let rng = BatchRng::for_photon(seed, k as u64);
            let i = b.push(DVec3::splat(x), DVec3::X * x, x, k as u16, 1, k as u32, rng);
            b.row_mut(i).copy_from_slice(&[x, 2.0 * x, 3.0 * x]);
            b.fate[i] = Fate::Collided;
            b.hit[i] = Hit::Surface { surface: k as u16 };
            b.events[i] = 2 * k as u32 + 1;
            b.scatters[i] = k as u32 + 5;
            b.initial_weight[i] = x + 0.5;
            let q = x as u16;
            b.hero.push(&[q, q + 1]);
            b.hero.share[2 * i] = x + 0.25;
            b.hero.mis[2 * i + 1] = x + 0.75;
        }
        b
    }

    #[test]
    fn copied_and_pushed_photons_carry_every_column_and_their_stream() {
        let mut src = distinct(3, 1);
        let mut dst = distinct(2, 2);
        let want = (columns(&src, 2), columns(&src, 1));
        let streams = (src.rng[2].clone(), src.rng[1].clone());
        dst.copy_photon_from(0, &mut src, 2);
        let i = dst.push_photon_from(&src, 1);
        assert_eq!(i, 2);
        assert_eq!((columns(&dst, 0), columns(&dst, 2)), want);
        // the untouched photon keeps its columns
        assert_eq!(columns(&dst, 1), columns(&distinct(2, 2), 1));
        let (mut a, mut b) = streams;
        assert_eq!(dst.rng[0].next_u64(), a.next_u64());
        assert_eq!(dst.rng[2].next_u64(), b.next_u64());
    }

    #[test]
    fn an_overwritten_lane_equals_a_pushed_photon() {
        let mut used = distinct(2, 3);
        used.hero = Default::default();
        let (pos, dir) = (DVec3::new(1.0, 2.0, 3.0), DVec3::NEG_Z);
        let rng = BatchRng::for_photon(9, 4);
        used.overwrite(1, pos, dir, 0.5, 2, 1, 7, rng.clone());
        let mut fresh = PhotonBatch::new(3);
        fresh.push(DVec3::ZERO, DVec3::Z, 1.0, 0, 0, 0, rng.clone());
        fresh.push(pos, dir, 0.5, 2, 1, 7, rng);
        assert_eq!(columns(&used, 1), columns(&fresh, 1));
        assert_eq!(used.rng[1].next_u64(), fresh.rng[1].next_u64());
    }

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
