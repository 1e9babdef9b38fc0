//! A packet meeting a fluorescent surface (docs/model.md, "Fluorescent surfaces"): its
//! spectrum goes through the surface's bispectral matrix, the power not returned is absorbed
//! by the surface, and it leaves reflected (back to its own side) or, from a film,
//! transmitted (on through), diffusely (Lambertian) or specularly.

use crate::config::{Estimator, ReflectionKind};
use crate::fluorescence::{Bispectral, Leaving};
use crate::geometry::sampling::sample_lambertian;
use crate::optics::reflect::reflect;
use crate::photon::{ExitBatch, Fate, PhotonBatch, MAX_BINS};
use crate::scene::Scene;
use crate::tally::LedgerTerm;
use glam::DVec3;

/// Photon `i` on fluorescent surface `surface` (one with a bispectral matrix); returns
/// whether anything left the surface.
pub fn strike(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    surface: u16,
    exits: &mut ExitBatch,
) -> bool {
    let s = &scene.surfaces[surface as usize];
    let front = s.bispectral.as_deref().expect("a fluorescent surface");
    // the surface faces +z: a packet travelling +z meets its back
    let m = match &s.bispectral_back {
        Some(back) if batch.dir[i].z > 0.0 => back,
        _ => front,
    };
    let kind = s.reflection;
    let w = batch.weight[i];
    let outcome = if scene.run.estimator == Estimator::Monochromatic {
        pick_in_bin(batch, i, m)
    } else {
        pick_for_row(batch, i, m)
    };
    let ledger = &mut exits.ledgers[batch.photon[i] as usize];
    let Some((way, kept)) = outcome else {
        ledger[LedgerTerm::Absorbed] += w;
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
        return false;
    };
    let w_out = w * kept;
    ledger[LedgerTerm::Absorbed] += w - w_out;
    ledger[match way {
        Leaving::Reflected => LedgerTerm::SurfaceReflected,
        Leaving::Transmitted => LedgerTerm::SurfaceTransmitted,
    }] += w_out;
    batch.weight[i] = w_out;
    let d = batch.dir[i];
    // the normal on the side the packet came from
    let back = if d.z < 0.0 { DVec3::Z } else { DVec3::NEG_Z };
    batch.dir[i] = match (kind, way) {
        (ReflectionKind::Diffuse, Leaving::Reflected) => sample_lambertian(back, &mut batch.rng[i]),
        (ReflectionKind::Diffuse, Leaving::Transmitted) => {
            sample_lambertian(-back, &mut batch.rng[i])
        }
        (ReflectionKind::Specular, Leaving::Reflected) => reflect(d, back),
        (ReflectionKind::Specular, Leaving::Transmitted) => d,
    };
    if kind == ReflectionKind::Diffuse {
        batch.scatters[i] += 1;
    }
    true
}

/// Monochromatic (bin k): the outgoing way and bin drawn from column k of the matrix, the
/// weight kept by its total R + T; the photon moves to its new bin.
fn pick_in_bin(batch: &mut PhotonBatch, i: usize, m: &Bispectral) -> Option<(Leaving, f64)> {
    let nb = batch.bins;
    let k = batch.bin[i] as usize;
    let (way, j) = m.sample(k, batch.rng[i].uniform())?;
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    row[k] = 0.0;
    row[j] = 1.0;
    batch.bin[i] = j as u16;
    Some((way, m.total[k]))
}

/// Polychromatic (row s): the reflected row s.R and transmitted row s.T with sums rho and
/// tau; reflected with probability rho / (rho + tau), the row becoming its part normalised,
/// the weight kept by rho + tau.
fn pick_for_row(batch: &mut PhotonBatch, i: usize, m: &Bispectral) -> Option<(Leaving, f64)> {
    let nb = batch.bins;
    let mut buf = [0.0; 2 * MAX_BINS];
    let (out_r, out_t) = buf[..2 * nb].split_at_mut(nb);
    let (rho, tau) = m.apply_row(batch.row(i), out_r, out_t);
    let kept = rho + tau;
    if !(kept > 0.0) {
        return None;
    }
    // a draw only where both ways are open, so an opaque surface uses no random number
    let reflected = tau == 0.0 || (rho > 0.0 && batch.rng[i].uniform() * kept < rho);
    let (way, part, sum) = if reflected {
        (Leaving::Reflected, &*out_r, rho)
    } else {
        (Leaving::Transmitted, &*out_t, tau)
    };
    for (x, p) in batch.row_mut(i).iter_mut().zip(part) {
        *x = p / sum;
    }
    Some((way, kept))
}
