//! Transport (docs/model.md, free flight): free flight to a collision or to the next boundary.
//! A polychromatic packet samples its distance with its mean extinction mu_bar and every bin
//! is reweighted exactly (unbiased); the net weight change is booked as reweighting.

use crate::config::Estimator;
use crate::medium::Medium;
use crate::photon::batch::WORLD;
use crate::photon::exits::BatchLedger;
use crate::photon::{Fate, Hit, PhotonBatch};
use crate::scene::Scene;
use crate::spectrum::kernels::{attenuate, dot};
use crate::tally::LedgerTerm;
use glam::DVec3;

/// The next boundary ahead of a ray in `region`: distance (mm) and what is there. Always
/// inlined: returned through memory, the pair costs a store and reload on every segment.
#[inline(always)]
pub fn next_boundary(scene: &Scene, region: u16, p: DVec3, d: DVec3) -> (f64, Hit) {
    if region != WORLD {
        let body = region - 1;
        let h = scene.bodies[body as usize].shape.exit(p, d);
        return (
            h.t,
            Hit::Exit {
                body,
                face: h.face,
                normal: h.normal,
            },
        );
    }
    let mut best = (f64::INFINITY, Hit::Escape);
    for (i, b) in scene.bodies.iter().enumerate() {
        if let Some(h) = b.shape.entry(p, d) {
            if h.t < best.0 {
                best = (
                    h.t,
                    Hit::Enter {
                        body: i as u16,
                        face: h.face,
                        normal: h.normal,
                    },
                );
            }
        }
    }
    // sorted by priority: a coplanar surface of lower priority must be strictly nearer
    for (i, s) in scene.surfaces.iter().enumerate() {
        if let Some(t) = s.planar.hit(p, d) {
            if t < best.0 {
                best = (t, Hit::Surface { surface: i as u16 });
            }
        }
    }
    best
}

/// Move every propagating photon to its collision or boundary (`ledgers`: the batch's
/// ledger per photon). Returns how many collided (the rest stand on a boundary).
pub fn transport(batch: &mut PhotonBatch, scene: &Scene, ledgers: &mut [BatchLedger]) -> usize {
    let mut collided = 0;
    for i in 0..batch.len() {
        if batch.fate[i] == Fate::Propagating {
            hop(batch, i, scene, &mut ledgers[batch.photon[i] as usize]);
            collided += (batch.fate[i] == Fate::Collided) as usize;
        }
    }
    collided
}

/// Start segment `i`'s flight, booked in its `ledger`: the boundary ahead, and where the
/// medium is clear (or nothing lies ahead) the whole move to it. Returns the boundary's
/// distance and hit when the photon must fly through an extinguishing medium.
#[inline]
pub fn segment_to_boundary(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    ledger: &mut BatchLedger,
) -> Option<(f64, Hit)> {
    flight_ahead(batch, i, scene, ledger).map(|f| (f.dist, f.hit))
}

/// A flight through an extinguishing medium, as `flight_ahead` found it: where it starts,
/// the boundary ahead and the medium (kept in registers across `hop`, not read again).
struct Flight<'s> {
    p: DVec3,
    d: DVec3,
    dist: f64,
    hit: Hit,
    m: &'s Medium,
}

/// `segment_to_boundary` with what it read: always inlined, so that the pair it returns
/// stays in registers rather than going through memory on every segment.
#[inline(always)]
fn flight_ahead<'s>(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &'s Scene,
    ledger: &mut BatchLedger,
) -> Option<Flight<'s>> {
    ledger[LedgerTerm::Segments] += 1.0;
    let (p, d, region) = (batch.pos[i], batch.dir[i], batch.region[i]);
    let (dist, hit) = next_boundary(scene, region, p, d);
    let m = &scene.media[region as usize];
    // nothing ahead at a finite distance: in a clear medium the photon leaves the scene
    // (into a semi-infinite slab's depth, or parallel to a slab's faces)
    if matches!(hit, Hit::Escape) || (m.clear && !dist.is_finite()) {
        batch.fate[i] = Fate::AtInterface;
        batch.hit[i] = Hit::Escape;
        return None;
    }
    if m.clear {
        batch.pos[i] = p + d * dist;
        batch.fate[i] = Fate::AtInterface;
        batch.hit[i] = hit;
        return None;
    }
    Some(Flight { p, d, dist, hit, m })
}

/// One free flight of photon `i` (MCML's hop), booked in its `ledger`. Always inlined: a
/// call per flight cost the slab about 100 instructions per photon.
#[inline(always)]
pub fn hop(batch: &mut PhotonBatch, i: usize, scene: &Scene, ledger: &mut BatchLedger) {
    if scene.run.estimator == Estimator::Hero {
        return super::hero::hop(batch, i, scene, ledger);
    }
    let mono = scene.run.estimator == Estimator::Monochromatic;
    let region = batch.region[i];
    if region != WORLD {
        let m = &scene.media[region as usize];
        if !m.clear && !super::spectral_flight::may_apply(scene, m) {
            return hop_in_body(batch, i, scene, region, m, mono, ledger);
        }
    }
    let Some(Flight { p, d, dist, hit, m }) = flight_ahead(batch, i, scene, ledger) else {
        return;
    };
    if super::spectral_flight::applies(scene, m, dist) {
        return super::spectral_flight::track(batch, i, m, dist, hit, ledger);
    }
    let (t, mu_bar) = free_path(batch, i, m, mono);
    end_flight(batch, i, (p, d), (dist, hit), (t, mu_bar), m, mono, ledger);
}

/// `hop` in an extinguishing body: the free path first; a flight that surely ends inside
/// the body collides without its exit distance (the two divisions and the square root of a
/// cylinder's), which is searched only when the end point lies near or beyond a face.
/// Draws and bits as `flight_ahead` then the comparison: the margin of
/// `Shape::surely_inside` keeps `t < dist` true wherever it skips the search.
#[inline(always)]
fn hop_in_body(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    region: u16,
    m: &Medium,
    mono: bool,
    ledger: &mut BatchLedger,
) {
    ledger[LedgerTerm::Segments] += 1.0;
    let (p, d) = (batch.pos[i], batch.dir[i]);
    let (t, mu_bar) = free_path(batch, i, m, mono);
    let end = p + d * t;
    if scene.bodies[region as usize - 1].shape.surely_inside(end) {
        batch.pos[i] = end;
        batch.fate[i] = Fate::Collided;
        if !(mono || m.grey) {
            reweight_spectrum(batch, i, &m.mu_t_per_mm, mu_bar, t, true, ledger);
        }
        return;
    }
    let boundary = next_boundary(scene, region, p, d);
    end_flight(batch, i, (p, d), boundary, (t, mu_bar), m, mono, ledger);
}

/// The free path of photon `i` in medium `m` (mm; infinite where the packet's bins have no
/// extinction) and the extinction it was sampled with, mu_bar (1/mm).
#[inline(always)]
fn free_path(batch: &mut PhotonBatch, i: usize, m: &Medium, mono: bool) -> (f64, f64) {
    let nb = batch.bins;
    let mu_bar = if mono {
        m.mu_t_per_mm[batch.bin[i] as usize]
    } else if m.grey {
        // sum_k s_k mu = mu, since the row sums to one
        m.mu_t_per_mm[0]
    } else {
        dot(&batch.spectrum[i * nb..(i + 1) * nb], &m.mu_t_per_mm)
    };
    let t = if mu_bar > 0.0 {
        batch.rng[i].exponential() / mu_bar
    } else {
        f64::INFINITY
    };
    (t, mu_bar)
}

/// Photon `i`'s flight from `p` along `d` with free path `t` (sampled with `mu_bar`) towards
/// the boundary `hit` at `dist`: to a collision or to the boundary, or out of the scene.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn end_flight(
    batch: &mut PhotonBatch,
    i: usize,
    (p, d): (DVec3, DVec3),
    (dist, hit): (f64, Hit),
    (t, mu_bar): (f64, f64),
    m: &Medium,
    mono: bool,
    ledger: &mut BatchLedger,
) {
    let collided = t < dist;
    if !collided && !dist.is_finite() {
        // no extinction in the packet's bins and no boundary ahead: it leaves the scene
        batch.fate[i] = Fate::AtInterface;
        batch.hit[i] = Hit::Escape;
        return;
    }
    let step = move_to_event(batch, i, (p, d), (t, dist), hit);
    if mono || m.grey {
        return;
    }
    reweight_spectrum(batch, i, &m.mu_t_per_mm, mu_bar, step, collided, ledger);
}

/// Move photon `i` from `p` along `d` by its free path `t` if that ends before the boundary
/// `hit` at `dist` (it has collided), else to the boundary; returns the step (mm). Shared by
/// every estimator's flight.
#[inline(always)]
pub fn move_to_event(
    batch: &mut PhotonBatch,
    i: usize,
    (p, d): (DVec3, DVec3),
    (t, dist): (f64, f64),
    hit: Hit,
) -> f64 {
    let collided = t < dist;
    let step = if collided { t } else { dist };
    batch.pos[i] = p + d * step;
    if collided {
        batch.fate[i] = Fate::Collided;
    } else {
        batch.fate[i] = Fate::AtInterface;
        batch.hit[i] = hit;
    }
    step
}

/// Polychromatic packet `i` after a flight of `step` mm sampled with `mu_bar`: every bin is
/// reweighted exactly, s_k <- s_k (mu_k / mu_bar)^[collided] exp(-(mu_k - mu_bar) step),
/// renormalised; the net weight change is booked as reweighting.
fn reweight_spectrum(
    batch: &mut PhotonBatch,
    i: usize,
    mu_t_per_mm: &[f64],
    mu_bar: f64,
    step: f64,
    collided: bool,
    ledger: &mut BatchLedger,
) {
    let nb = batch.bins;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let sum = attenuate(row, mu_t_per_mm, mu_bar, step, collided);
    let w = batch.weight[i];
    if sum > 0.0 {
        let inv = 1.0 / sum;
        for s in row.iter_mut() {
            *s *= inv;
        }
    }
    if sum >= 1.0 {
        ledger[LedgerTerm::ReweightGained] += w * (sum - 1.0);
    } else {
        ledger[LedgerTerm::ReweightLost] += w * (1.0 - sum);
    }
    batch.weight[i] = w * sum;
    if sum <= 0.0 {
        batch.fate[i] = Fate::Dead;
    }
}
