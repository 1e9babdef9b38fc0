//! Emission (docs/model.md, emission): pick a source by power, a start point, a direction and
//! a spectrum; every packet carries (total power) / (packets in the run).

use crate::config::Estimator;
use crate::constants::HC_W_S_NM;
use crate::geometry::sampling::{sample_cone, sample_disc, sample_isotropic, sample_lambertian};
use crate::photon::exits::BatchLedger;
use crate::photon::{ExitBatch, PhotonBatch};
use crate::rng::BatchRng;
use crate::scene::{CollimatedArea, Scene, SourceShape};
use crate::tally::LedgerTerm;
use glam::DVec3;

/// Append photons `photons` of the run (indices in the run; `exits` holds their batch) to
/// `batch`, each of weight `weight_w` drawn from its own stream. The emitted power goes to
/// each photon's ledger and its block's emitted spectrum.
pub fn emit(
    batch: &mut PhotonBatch,
    scene: &Scene,
    photons: std::ops::Range<u64>,
    weight_w: f64,
    exits: &mut ExitBatch,
) {
    for g in photons {
        emit_photon(batch, None, scene, g, weight_w, exits);
    }
}

/// As `emit` for photon `g` alone, into lane `lane` of `batch` (overwritten; `None`:
/// appended). A hero photon must be appended (its lanes are pushed).
#[inline]
pub fn emit_photon(
    batch: &mut PhotonBatch,
    lane: Option<usize>,
    scene: &Scene,
    g: u64,
    weight_w: f64,
    exits: &mut ExitBatch,
) {
    emit_one(batch, lane, scene, g, weight_w, exits, None);
}

/// As `emit_photon`, for the streaming lanes: the photon is tagged `tag` (its column of
/// `batch.photon`) and its ledger is written whole to `ledgers[tag]` (the staging ledgers,
/// which need no clearing), not added to `exits`' own; the block's emitted spectrum still
/// goes to `exits`. The ledger's bits are those `emit_photon` gives a cleared one.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn emit_photon_staged(
    batch: &mut PhotonBatch,
    lane: Option<usize>,
    scene: &Scene,
    g: u64,
    weight_w: f64,
    exits: &mut ExitBatch,
    ledgers: &mut [BatchLedger],
    tag: u32,
) {
    emit_one(batch, lane, scene, g, weight_w, exits, Some((ledgers, tag)));
}

/// The one emission: `staged` names the staging ledgers and the photon's tag there, or none
/// for the photon's row of `exits.ledgers`, added to.
#[inline(always)]
fn emit_one(
    batch: &mut PhotonBatch,
    lane: Option<usize>,
    scene: &Scene,
    g: u64,
    weight_w: f64,
    exits: &mut ExitBatch,
    staged: Option<(&mut [BatchLedger], u32)>,
) {
    let nb = scene.grid.bins;
    let j = (g - exits.first_photon) as usize;
    let tag = staged.as_ref().map_or(j as u32, |s| s.1);
    let mut rng = BatchRng::for_photon(scene.run.seed, g);
    let (si, pos, dir, bin) = sample_start(scene, &mut rng);
    let src = &scene.sources[si];
    debug_assert!(
        lane.is_none() || scene.run.estimator != Estimator::Hero,
        "hero lanes are pushed, never overwritten"
    );
    let i = match lane {
        Some(i) => {
            batch.overwrite(i, pos, dir, weight_w, bin as u16, src.region, tag, rng);
            i
        }
        None => batch.push(pos, dir, weight_w, bin as u16, src.region, tag, rng),
    };
    let ledger = match staged {
        Some((ledgers, tag)) => {
            // a cleared ledger, then the sums below: 0 + x has the bits of x's sum
            let l = &mut ledgers[tag as usize];
            *l = BatchLedger::default();
            l
        }
        None => &mut exits.ledgers[j],
    };
    match scene.run.estimator {
        Estimator::Monochromatic => {
            batch.row_mut(i)[bin] = 1.0;
            book_unit_row(ledger, bin, weight_w, scene);
            exits.emitted_row_mut(j)[bin] += weight_w;
            return;
        }
        Estimator::Hero => {
            super::hero::start_lanes(batch, i, &src.spectrum_cdf, scene.run.hero_lanes)
        }
        Estimator::Polychromatic => batch.row_mut(i).copy_from_slice(&src.spectrum),
    }
    let row = &batch.spectrum[i * nb..(i + 1) * nb];
    ledger[LedgerTerm::Emitted] += weight_w;
    ledger[LedgerTerm::EmittedPhotons] += super::photon_rate(weight_w, row, &scene.lambda_nm);
    for (e, s) in exits.emitted_row_mut(j).iter_mut().zip(row) {
        *e += weight_w * s;
    }
}

/// The ledger of a monochromatic photon's emission, whose row is the unit vector of `bin`,
/// booked as the general sums would book it without their loops over the row: its photon
/// rate is `w lambda_bin / hc`, and the caller adds `w` to the bin of the block's emitted
/// row alone (every other term of those sums is `+0`, so the bits are the same).
#[inline(always)]
fn book_unit_row(ledger: &mut BatchLedger, bin: usize, weight_w: f64, scene: &Scene) {
    ledger[LedgerTerm::Emitted] += weight_w;
    ledger[LedgerTerm::EmittedPhotons] += weight_w * scene.lambda_nm[bin] / HC_W_S_NM;
}

/// A photon's start: a source by power (its index), a point, a direction, and for the
/// monochromatic estimator a bin of the source spectrum (else 0). One source, or one bin,
/// still draws its uniform (the streams do not depend on the scene's shape) but skips
/// the search.
#[inline(always)]
fn sample_start(scene: &Scene, rng: &mut BatchRng) -> (usize, DVec3, DVec3, usize) {
    let u = rng.uniform();
    let si = match scene.sources.len() {
        1 => 0,
        n => scene.source_cdf.partition_point(|&c| c < u).min(n - 1),
    };
    let src = &scene.sources[si];
    let (pos, dir) = match src.shape {
        SourceShape::Rectangle {
            centre,
            half,
            normal,
        } => {
            let (a, b) = (rng.uniform(), rng.uniform());
            let p = centre + DVec3::new((2.0 * a - 1.0) * half[0], (2.0 * b - 1.0) * half[1], 0.0);
            (p, sample_lambertian(normal, rng))
        }
        SourceShape::Pencil { origin, direction } => (origin, direction),
        SourceShape::Point { origin } => (origin, sample_isotropic(rng)),
        SourceShape::Collimated {
            centre,
            area,
            direction,
            cos_spread,
        } => {
            let (x, y) = match area {
                CollimatedArea::Rectangle { half } => {
                    let (a, b) = (rng.uniform(), rng.uniform());
                    ((2.0 * a - 1.0) * half[0], (2.0 * b - 1.0) * half[1])
                }
                CollimatedArea::Disc { radius_mm } => sample_disc(radius_mm, rng),
            };
            let p = centre + DVec3::new(x, y, 0.0);
            (p, sample_cone(direction, cos_spread, rng))
        }
    };
    let bin = if scene.run.estimator == Estimator::Monochromatic {
        let u = rng.uniform();
        match scene.grid.bins {
            1 => 0,
            n => src.spectrum_cdf.partition_point(|&c| c <= u).min(n - 1),
        }
    } else {
        0
    };
    (si, pos, dir, bin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::test_support::scene_from_toml;
    use crate::stats::chi2::{chi2_test, histogram, histogram_expected_from_cdf};

    const SCENE: &str = r#"
[run]
estimator = "monochromatic"
[grid]
lo_nm = 400.0
hi_nm = 520.0
bins = 24
[source.sky]
kind = "rectangle"
position_mm = [0.0, 0.0, 1.0]
size_mm = [2.0, 1.0]
normal = [0.0, 0.0, -1.0]
power_w = 2.0
spectrum = { gaussian = { peak_nm = 455.0, fwhm_nm = 22.0 } }
"#;

    /// Emit `n` photons in chunks, calling `each` on every chunk's batch; `seed` picks
    /// the photon indices (and so the streams) used.
    fn emit_many(scene: &Scene, n: usize, seed: u64, mut each: impl FnMut(&PhotonBatch)) {
        let mut batch = PhotonBatch::new(scene.grid.bins);
        let mut exits = ExitBatch::default();
        let chunk = 10_000u64;
        for c in 0..n as u64 / chunk {
            let first = (seed << 32) + c * chunk;
            batch.clear();
            exits.reset(scene.grid.bins, first, chunk, 256);
            emit(&mut batch, scene, first..first + chunk, 1.0, &mut exits);
            each(&batch);
        }
    }

    #[test]
    fn monochromatic_bins_follow_the_source_spectrum() {
        let scene = scene_from_toml(SCENE);
        let src = &scene.sources[0];
        let n = 200_000;
        let mut bins = Vec::with_capacity(n);
        emit_many(&scene, n, 31, |b| {
            bins.extend(b.bin.iter().map(|&k| k as f64));
            for i in 0..b.len() {
                // one bin carries the whole unit spectrum
                assert_eq!(b.row(i)[b.bin[i] as usize], 1.0);
            }
        });
        let edges: Vec<f64> = (0..=scene.grid.bins).map(|k| k as f64).collect();
        let obs = histogram(bins.into_iter(), &edges);
        let exp: Vec<f64> = src.spectrum.iter().map(|p| p * n as f64).collect();
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!("source spectrum bins: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }

    #[test]
    fn a_staged_emission_is_the_emission_with_its_ledger_elsewhere() {
        // the staged ledger, written over a stale one, has the bits of a cleared ledger's
        // sums; the photon differs only in its tag; the emitted rows are the same
        for est in ["monochromatic", "polychromatic"] {
            let scene = scene_from_toml(&SCENE.replace("monochromatic", est));
            let nb = scene.grid.bins;
            let (mut a, mut b) = (PhotonBatch::new(nb), PhotonBatch::new(nb));
            let (mut ea, mut eb) = (ExitBatch::default(), ExitBatch::default());
            ea.reset(nb, 5000, 600, 256);
            eb.reset_but_ledgers(nb, 5000, 600, 256);
            let mut stale = BatchLedger::default();
            stale[LedgerTerm::Emitted] = 7.0;
            let mut staged = vec![stale; 2000];
            for g in 5000..5600 {
                emit_photon(&mut a, None, &scene, g, 0.3, &mut ea);
                let tag = (g - 5000) as u32 + 1024;
                emit_photon_staged(&mut b, None, &scene, g, 0.3, &mut eb, &mut staged, tag);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for j in 0..600 {
                let (want, got) = (ea.ledgers[j].values(), staged[j + 1024].values());
                assert_eq!(bits(want), bits(got), "{est} photon {j}");
                assert_eq!((a.photon[j], b.photon[j]), (j as u32, j as u32 + 1024));
                assert_eq!(
                    (a.pos[j], a.dir[j], a.bin[j]),
                    (b.pos[j], b.dir[j], b.bin[j])
                );
                assert_eq!(bits(a.row(j)), bits(b.row(j)));
            }
            assert_eq!(bits(&ea.emitted), bits(&eb.emitted));
            assert!(eb.ledgers.is_empty(), "its own ledgers are untouched");
        }
    }

    #[test]
    fn a_unit_row_is_booked_with_the_bits_of_the_general_sums() {
        // photon rate and emitted row as `photon_rate` and the zipped addition give them
        let scene = scene_from_toml(SCENE);
        let nb = scene.grid.bins;
        let (mut batch, mut exits) = (PhotonBatch::new(nb), ExitBatch::default());
        exits.reset(nb, 0, 2000, 256);
        let w = 0.3;
        emit(&mut batch, &scene, 0..2000, w, &mut exits);
        let mut emitted = vec![0.0; exits.emitted.len()];
        for i in 0..batch.len() {
            let rate = crate::systems::photon_rate(w, batch.row(i), &scene.lambda_nm);
            let ledger = &exits.ledgers[i];
            assert_eq!(ledger[LedgerTerm::Emitted].to_bits(), w.to_bits());
            assert_eq!(ledger[LedgerTerm::EmittedPhotons].to_bits(), rate.to_bits());
            let b = i / 256;
            for (e, s) in emitted[b * nb..(b + 1) * nb].iter_mut().zip(batch.row(i)) {
                *e += w * s;
            }
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&exits.emitted), bits(&emitted));
    }

    #[test]
    fn polychromatic_packets_carry_the_source_spectrum() {
        let text = SCENE.replace("monochromatic", "polychromatic");
        let scene = scene_from_toml(&text);
        emit_many(&scene, 10_000, 32, |b| {
            for i in 0..b.len() {
                assert_eq!(b.row(i), &scene.sources[0].spectrum[..]);
            }
        });
    }

    #[test]
    fn downward_rectangle_is_lambertian_and_uniform() {
        // three chi-square tests in this function: Sidak over 3
        let scene = scene_from_toml(SCENE);
        let n = 200_000;
        let (mut cos, mut x, mut y) = (Vec::new(), Vec::new(), Vec::new());
        emit_many(&scene, n, 33, |b| {
            for i in 0..b.len() {
                assert!((b.pos[i].z - 1.0).abs() < 1e-15 && b.dir[i].z < 0.0);
                cos.push(-b.dir[i].z);
                x.push(b.pos[i].x);
                y.push(b.pos[i].y);
            }
        });
        let edges: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        let obs = histogram(cos.into_iter(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |c| c * c, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 3);
        assert!(r.passed, "cos theta about -z\n{}", r.table);
        for (v, half) in [(x, 1.0), (y, 0.5)] {
            let edges: Vec<f64> = (0..=20).map(|i| -half + half * i as f64 / 10.0).collect();
            let obs = histogram(v.into_iter(), &edges);
            let exp = histogram_expected_from_cdf(&edges, |u| (u + half) / (2.0 * half), n as f64);
            let r = chi2_test(&obs, &exp, 5.0, 0.01, 3);
            assert!(r.passed, "position\n{}", r.table);
        }
    }

    #[test]
    fn collimated_sources_are_uniform_over_their_area_and_cone() {
        // a disc with a 15-degree cone about a tilted direction, and a rectangle with one
        // direction; five chi-square tests in this function: Sidak over 5
        let base = r#"
[grid]
lo_nm = 500.0
hi_nm = 520.0
bins = 2
[source.sun]
kind = "collimated"
position_mm = [1.0, -2.0, 3.0]
direction = [0.3, 0.0, -1.0]
photon_flux_per_s = 1e18
spectrum = 1.0
"#;
        let scene = scene_from_toml(&format!("{base}radius_mm = 2.0\nspread_deg = 15.0\n"));
        let axis = DVec3::new(0.3, 0.0, -1.0).normalize();
        let cos_max = 15f64.to_radians().cos();
        let n = 200_000;
        let (mut r2, mut cos, mut az) = (Vec::new(), Vec::new(), Vec::new());
        let (t, b) = crate::geometry::frame::orthonormal_basis(axis);
        emit_many(&scene, n, 35, |batch| {
            for i in 0..batch.len() {
                let (p, d) = (batch.pos[i], batch.dir[i]);
                assert_eq!(p.z, 3.0);
                r2.push(((p.x - 1.0).powi(2) + (p.y + 2.0).powi(2)) / 4.0);
                cos.push(d.dot(axis));
                az.push(d.dot(b).atan2(d.dot(t)).rem_euclid(std::f64::consts::TAU));
            }
        });
        let unit: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        let obs = histogram(r2.into_iter(), &unit);
        let exp = histogram_expected_from_cdf(&unit, |u| u, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 5);
        assert!(r.passed, "disc r^2\n{}", r.table);
        let edges: Vec<f64> = unit.iter().map(|u| cos_max + u * (1.0 - cos_max)).collect();
        let obs = histogram(cos.into_iter(), &edges);
        let exp =
            histogram_expected_from_cdf(&edges, |c| (c - cos_max) / (1.0 - cos_max), n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 5);
        assert!(r.passed, "cone cos theta\n{}", r.table);
        let edges: Vec<f64> = unit.iter().map(|u| u * std::f64::consts::TAU).collect();
        let obs = histogram(az.into_iter(), &edges);
        let exp = histogram_expected_from_cdf(&edges, |a| a / std::f64::consts::TAU, n as f64);
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 5);
        assert!(r.passed, "cone azimuth\n{}", r.table);
        // power from the photon flux: 1e18 photons/s at 505 and 515 nm, half each
        let mean_nm = 510.0;
        let expect_w = 1e18 * crate::constants::HC_W_S_NM / mean_nm;
        assert!((scene.sources[0].power_w / expect_w - 1.0).abs() < 1e-12);

        let scene = scene_from_toml(&format!("{base}size_mm = [4.0, 1.0]\n"));
        let (mut x, mut y) = (Vec::new(), Vec::new());
        emit_many(&scene, n, 36, |batch| {
            for i in 0..batch.len() {
                assert_eq!(batch.dir[i], axis);
                x.push(batch.pos[i].x - 1.0);
                y.push(batch.pos[i].y + 2.0);
            }
        });
        for (v, half) in [(x, 2.0), (y, 0.5)] {
            let edges: Vec<f64> = unit.iter().map(|u| (2.0 * u - 1.0) * half).collect();
            let obs = histogram(v.into_iter(), &edges);
            let exp = histogram_expected_from_cdf(&edges, |u| (u + half) / (2.0 * half), n as f64);
            let r = chi2_test(&obs, &exp, 5.0, 0.01, 5);
            assert!(r.passed, "rectangle position\n{}", r.table);
        }
    }

    #[test]
    fn sources_are_chosen_by_power() {
        // three point sources of 1, 3 and 0.5 W at x = 0, 1, 2 mm: the share of photons
        // from each is its power fraction (chi-square on the source index)
        let scene = scene_from_toml(
            r#"
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.a]
kind = "point"
position_mm = [0.0, 0.0, 1.0]
power_w = 1.0
spectrum = 1.0
[source.b]
kind = "point"
position_mm = [1.0, 0.0, 1.0]
power_w = 3.0
spectrum = 1.0
[source.c]
kind = "point"
position_mm = [2.0, 0.0, 1.0]
power_w = 0.5
spectrum = 1.0
"#,
        );
        let n = 200_000;
        let mut index = Vec::with_capacity(n);
        emit_many(&scene, n, 34, |b| index.extend(b.pos.iter().map(|p| p.x)));
        let edges = [-0.5, 0.5, 1.5, 2.5];
        let obs = histogram(index.into_iter(), &edges);
        let exp: Vec<f64> = [1.0, 3.0, 0.5].iter().map(|p| n as f64 * p / 4.5).collect();
        let r = chi2_test(&obs, &exp, 5.0, 0.01, 1);
        println!("source index: p = {:.4}", r.p_value);
        assert!(r.passed, "{}", r.table);
    }
}
