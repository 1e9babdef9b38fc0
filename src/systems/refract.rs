//! Interface refraction (docs/model.md, interfaces): at a body face, Fresnel reflection or
//! refraction chosen stochastically (weight unchanged), total internal reflection past the
//! critical angle, into the world or into a body in optical contact; at an opaque surface, reflection (diffuse or specular) of the reflected
//! part with the rest absorbed; at the edge of the scene, escape. Exits are recorded.

use super::dispersion::interface_indices;
use super::roulette::after_event;
use crate::config::ReflectionKind;
use crate::geometry::sampling::sample_lambertian;
use crate::geometry::Face;
use crate::optics::fresnel::fresnel_unpolarised;
use crate::optics::reflect::{reflect, refract as snell};
use crate::photon::batch::WORLD;
use crate::photon::{ExitBatch, ExitKind, Fate, Hit, PhotonBatch};
use crate::scene::Scene;
use crate::tally::LedgerTerm;
use glam::DVec3;

/// Resolve every photon standing on a boundary.
pub fn refract(batch: &mut PhotonBatch, scene: &Scene, exits: &mut ExitBatch) {
    for i in 0..batch.len() {
        if batch.fate[i] == Fate::AtInterface {
            cross(batch, i, scene, exits);
        }
    }
}

/// Photon `i` at its boundary: escape the scene, leave or enter a body (refracted or
/// reflected), or meet an opaque surface; survivors then play roulette. The escape, exit
/// and entry are inlined here (each returned its direction through memory as a call).
#[inline]
pub fn cross(batch: &mut PhotonBatch, i: usize, scene: &Scene, exits: &mut ExitBatch) {
    let survived = match batch.hit[i] {
        Hit::None => unreachable!("a photon at an interface has a hit"),
        Hit::Escape => {
            escape(batch, i, scene, exits);
            false
        }
        Hit::Exit { body, face, normal } => {
            leave_body(batch, i, scene, body, face, normal, exits);
            if batch.region[i] == WORLD && scene.exit_escapes {
                return leave_scene(batch, i, scene, exits);
            }
            true
        }
        Hit::Enter { body, normal, .. } => {
            enter_body(batch, i, scene, body, normal, exits);
            true
        }
        Hit::Surface { surface } => strike_surface(batch, i, scene, surface, exits),
    };
    if !survived {
        return;
    }
    after_event(
        batch,
        i,
        &scene.run,
        &mut exits.ledgers[batch.photon[i] as usize],
    );
}

/// Out of the only body into the world, with nothing to hit: roulette, then the world
/// segment (booked, as `hop` books it) and the escape, without searching the world.
#[inline(always)]
fn leave_scene(batch: &mut PhotonBatch, i: usize, scene: &Scene, exits: &mut ExitBatch) {
    let ledger = &mut exits.ledgers[batch.photon[i] as usize];
    after_event(batch, i, &scene.run, ledger);
    if batch.fate[i] != Fate::Propagating {
        return;
    }
    ledger[LedgerTerm::Segments] += 1.0;
    escape(batch, i, scene, exits);
}

/// Nothing ahead: the packet leaves the scene, recorded as an escape.
#[inline(always)]
fn escape(batch: &mut PhotonBatch, i: usize, scene: &Scene, exits: &mut ExitBatch) {
    let w = batch.weight[i];
    let ledger = &mut exits.ledgers[batch.photon[i] as usize];
    ledger[LedgerTerm::Escaped] += w;
    ledger[LedgerTerm::EscapedPhotons] += super::photon_rate(w, batch.row(i), &scene.lambda_nm);
    if scene.run.loss_split && batch.events[i] == 0 {
        // from the source straight out of the scene: it missed everything
        ledger[LedgerTerm::EscapedUntouched] += w;
    }
    record_exit(batch, i, ExitKind::Escape, batch.dir[i], exits);
    batch.fate[i] = Fate::Dead;
}

/// Fresnel's choice at a face from index `n1` into `n2` (`normal` faces against the travel,
/// as `snell` takes it): the refracted direction, or `None` for reflection, Fresnel's or
/// total internal reflection past the critical angle (where `snell` has no solution).
/// Always inlined, as `record_exit` is: a call returned its direction through memory.
#[inline(always)]
fn fresnel_choice(
    batch: &mut PhotonBatch,
    i: usize,
    cos_i: f64,
    n1: f64,
    n2: f64,
    normal: DVec3,
) -> Option<DVec3> {
    let r = fresnel_unpolarised(cos_i, n1, n2);
    if batch.rng[i].uniform() < r {
        None
    } else {
        snell(batch.dir[i], normal, n1 / n2)
    }
}

/// At face `face` of `body` from inside: refract into the world or, where the face touches
/// another body, straight into that body (optical contact: one interface between the two
/// indices, none between equal ones), with an exit record of the face either way; or
/// reflect back in.
#[inline(always)]
fn leave_body(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    body: u16,
    face: Face,
    normal: DVec3,
    exits: &mut ExitBatch,
) {
    let into = scene
        .contacts
        .neighbour(body, normal, batch.pos[i])
        .map_or(WORLD, |b| b + 1);
    let ledger = &mut exits.ledgers[batch.photon[i] as usize];
    let (n1, n2) = interface_indices(batch, i, scene, body + 1, into, ledger);
    let d = batch.dir[i];
    let t = if n1 == n2 {
        // matched indices (into the world or a body in contact): no interface, no draw,
        // the direction kept exactly
        Some(d)
    } else {
        let cos_i = d.dot(normal).clamp(0.0, 1.0);
        fresnel_choice(batch, i, cos_i, n1, n2, -normal)
    };
    match t {
        None => batch.dir[i] = reflect(d, normal),
        Some(t) => {
            batch.dir[i] = t;
            batch.region[i] = into;
            record_exit(batch, i, ExitKind::Face { body, face }, t, exits);
        }
    }
}

/// At a face of `body` from the world: refract into the body or reflect off it.
#[inline(always)]
fn enter_body(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    body: u16,
    normal: DVec3,
    exits: &mut ExitBatch,
) {
    let ledger = &mut exits.ledgers[batch.photon[i] as usize];
    let (n_world, n2) = interface_indices(batch, i, scene, WORLD, body + 1, ledger);
    let d = batch.dir[i];
    let cos_i = (-d.dot(normal)).clamp(0.0, 1.0);
    // matched indices: no interface, no draw, the direction kept exactly
    let t = if n_world == n2 {
        Some(d)
    } else {
        fresnel_choice(batch, i, cos_i, n_world, n2, normal)
    };
    match t {
        None => {
            if scene.run.loss_split && batch.events[i] == 0 {
                // the first thing the packet met turned it away: reflected before entering
                let ledger = &mut exits.ledgers[batch.photon[i] as usize];
                ledger[LedgerTerm::ReflectedBeforeEntering] += batch.weight[i];
            }
            batch.dir[i] = reflect(d, normal)
        }
        Some(t) => {
            batch.dir[i] = t;
            batch.region[i] = body + 1;
        }
    }
}

/// An opaque surface reflects each bin's reflectance (diffusely or specularly) and absorbs
/// the rest; returns whether anything was reflected.
fn strike_surface(
    batch: &mut PhotonBatch,
    i: usize,
    scene: &Scene,
    surface: u16,
    exits: &mut ExitBatch,
) -> bool {
    let nb = batch.bins;
    let s = &scene.surfaces[surface as usize];
    if s.bispectral.is_some() {
        return super::surface_fluorescence::strike(batch, i, scene, surface, exits);
    }
    let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
    let mut kept = 0.0;
    for (x, r) in row.iter_mut().zip(&s.reflectance) {
        *x *= r;
        kept += *x;
    }
    let w = batch.weight[i];
    exits.ledgers[batch.photon[i] as usize][LedgerTerm::Absorbed] += w * (1.0 - kept);
    if !(kept > 0.0) {
        batch.weight[i] = 0.0;
        batch.fate[i] = Fate::Dead;
        return false;
    }
    for x in row.iter_mut() {
        *x /= kept;
    }
    batch.weight[i] = w * kept;
    if scene.run.estimator == crate::config::Estimator::Hero {
        super::hero::reflect_lanes(batch, i, &s.reflectance);
    }
    let d = batch.dir[i];
    let normal = if d.z < 0.0 { DVec3::Z } else { DVec3::NEG_Z };
    batch.dir[i] = match s.reflection {
        ReflectionKind::Diffuse => {
            batch.scatters[i] += 1;
            sample_lambertian(normal, &mut batch.rng[i])
        }
        ReflectionKind::Specular => reflect(d, normal),
    };
    true
}

/// Record photon `i` leaving along `dir` as an exit of `kind`.
#[inline(always)]
fn record_exit(batch: &PhotonBatch, i: usize, kind: ExitKind, dir: DVec3, exits: &mut ExitBatch) {
    exits.push(
        kind,
        batch.photon[i],
        batch.pos[i],
        dir,
        batch.scatters[i] > 0,
        batch.weight[i],
        batch.row(i),
    );
}

#[cfg(test)]
mod tests {
    //! The Fresnel split as the refraction stage runs it: at each angle of incidence the
    //! share of photons reflected is the unpolarised Fresnel reflectance (chi-square on the
    //! two cells, Sidak over the angles), directions obey the law of reflection and Snell's
    //! law, and past the critical angle every photon is reflected.

    use super::*;
    use crate::scene::test_support::scene_from_toml;
    use crate::stats::chi2::chi2_test;

    const N: usize = 40_000;
    const COS: [f64; 6] = [1.0, 0.9, 0.8, 0.6, 0.4, 0.15];

    fn scene() -> Scene {
        scene_from_toml(&scene_text())
    }

    /// A slab of n = 1.5 in air, lit by a pencil beam.
    fn scene_text() -> String {
        r#"
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 1.0
refractive_index = 1.5
"#
        .to_string()
    }

    /// Photons on the top face at incidence `cos_i`: leaving the slab (`leaving`, travelling
    /// up from inside) or entering it (travelling down from the world).
    fn at_top(cos_i: f64, leaving: bool, seed: u64) -> PhotonBatch {
        let mut b = PhotonBatch::new(1);
        let sin_i = (1.0 - cos_i * cos_i).sqrt();
        let d = DVec3::new(sin_i, 0.0, if leaving { cos_i } else { -cos_i });
        for p in 0..N {
            let rng = crate::rng::BatchRng::for_photon(seed, p as u64);
            let i = b.push(
                DVec3::new(0.0, 0.0, 1.0),
                d,
                1.0,
                0,
                leaving as u16,
                p as u32,
                rng,
            );
            b.row_mut(i)[0] = 1.0;
            b.fate[i] = Fate::AtInterface;
            b.hit[i] = if leaving {
                Hit::Exit {
                    body: 0,
                    face: Face::Top,
                    normal: DVec3::Z,
                }
            } else {
                Hit::Enter {
                    body: 0,
                    face: Face::Top,
                    normal: DVec3::Z,
                }
            };
        }
        b
    }

    #[test]
    fn fresnel_split_matches_the_reflectance() {
        let scene = scene();
        let tests = 2 * COS.len();
        for leaving in [false, true] {
            let (n1, n2) = if leaving { (1.5, 1.0) } else { (1.0, 1.5) };
            for (a, &cos_i) in COS.iter().enumerate() {
                let mut b = at_top(cos_i, leaving, 60 + a as u64 + 10 * leaving as u64);
                let d_in = b.dir[0];
                let mut exits = ExitBatch::default();
                exits.reset(1, 0, N as u64, 256);
                refract(&mut b, &scene, &mut exits);
                let r = fresnel_unpolarised(cos_i, n1, n2);
                let mut reflected = 0.0;
                for i in 0..N {
                    let d = b.dir[i];
                    let inside_before = leaving as u16;
                    if b.region[i] == inside_before {
                        reflected += 1.0;
                        assert!((d - reflect(d_in, DVec3::Z)).length() < 1e-12);
                    } else {
                        // Snell: n1 sin_i = n2 sin_t, same azimuth, same side as travel
                        let sin_t = (d.x * d.x + d.y * d.y).sqrt();
                        assert!((n2 * sin_t - n1 * d_in.x).abs() < 1e-12);
                        assert!(d.z * d_in.z > 0.0);
                    }
                    assert_eq!(b.weight[i], 1.0, "the split keeps the weight");
                }
                // an exit record for every photon that left the slab, and (nothing else in
                // the scene) its escape at once
                let left = if leaving { N as f64 - reflected } else { 0.0 };
                let escapes = exits
                    .kind
                    .iter()
                    .filter(|k| **k == ExitKind::Escape)
                    .count();
                assert_eq!(exits.len() as f64, 2.0 * left);
                assert_eq!(escapes as f64, left);
                if r >= 1.0 {
                    assert_eq!(reflected, N as f64, "total internal reflection");
                    continue;
                }
                let obs = [reflected, N as f64 - reflected];
                let exp = [N as f64 * r, N as f64 * (1.0 - r)];
                // two cells with fixed total: one degree of freedom; a cell expecting < 5
                // would be pooled away, so keep N large enough that it does not
                let res = chi2_test(&obs, &exp, 5.0, 0.01, tests);
                println!(
                    "{} cos_i = {cos_i}: R = {r:.5}, p = {:.4}",
                    if leaving { "leaving" } else { "entering" },
                    res.p_value
                );
                assert!(
                    res.passed,
                    "cos_i = {cos_i}, leaving = {leaving}\n{}",
                    res.table
                );
            }
        }
    }

    /// Touching bodies (alphabetical, so body indices 0..3): `beside` (a box of n = 1.7 at
    /// x 1-2) against the side of `upper` (a box of n = 1.5 at x -1..1), both standing on
    /// `lower` (a slab of n = 1.7, z 0-0.5).
    fn touching() -> Scene {
        scene_from_toml(
            r#"
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[body.beside]
shape = "box"
centre_mm = [1.5, 0.0]
size_mm = [1.0, 2.0]
z_min_mm = 0.5
z_max_mm = 1.0
refractive_index = 1.7
[body.lower]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.7
[body.upper]
shape = "box"
size_mm = [2.0, 2.0]
z_min_mm = 0.5
z_max_mm = 1.0
refractive_index = 1.5
"#,
        )
    }

    const BESIDE: u16 = 0;
    const LOWER: u16 = 1;
    const UPPER: u16 = 2;

    /// `N` photons of `body` at `pos` leaving through `face` (outward `normal`) at incidence
    /// `cos_i`, the tangential part along `tangent`.
    fn leaving(
        body: u16,
        face: Face,
        pos: DVec3,
        normal: DVec3,
        tangent: DVec3,
        cos_i: f64,
        seed: u64,
    ) -> PhotonBatch {
        let mut b = PhotonBatch::new(1);
        let d = normal * cos_i + tangent * (1.0 - cos_i * cos_i).sqrt();
        for p in 0..N {
            let rng = crate::rng::BatchRng::for_photon(seed, p as u64);
            let i = b.push(pos, d, 1.0, 0, body + 1, p as u32, rng);
            b.row_mut(i)[0] = 1.0;
            b.fate[i] = Fate::AtInterface;
            b.hit[i] = Hit::Exit { body, face, normal };
        }
        b
    }

    #[test]
    fn a_shared_face_is_one_interface_between_the_two_indices() {
        let scene = touching();
        // (from, face, point, normal, tangent, into, n1, n2): lower's top under upper
        // (1.7 -> 1.5, total internal reflection past sin = 1.5/1.7), lower's top beside
        // both (-> air), upper's side against beside (1.5 -> 1.7)
        let cases = [
            (
                LOWER,
                Face::Top,
                DVec3::new(0.3, 0.2, 0.5),
                DVec3::Z,
                DVec3::X,
                UPPER + 1,
                1.7,
                1.5,
            ),
            (
                LOWER,
                Face::Top,
                DVec3::new(3.0, 0.2, 0.5),
                DVec3::Z,
                DVec3::X,
                WORLD,
                1.7,
                1.0,
            ),
            (
                UPPER,
                Face::Side,
                DVec3::new(1.0, 0.2, 0.7),
                DVec3::X,
                DVec3::Z,
                BESIDE + 1,
                1.5,
                1.7,
            ),
        ];
        let tests = cases.len() * COS.len();
        for (c, &(body, face, pos, normal, tangent, into, n1, n2)) in cases.iter().enumerate() {
            for (a, &cos_i) in COS.iter().enumerate() {
                let mut b = leaving(
                    body,
                    face,
                    pos,
                    normal,
                    tangent,
                    cos_i,
                    90 + 10 * c as u64 + a as u64,
                );
                let d_in = b.dir[0];
                let mut exits = ExitBatch::default();
                exits.reset(1, 0, N as u64, 256);
                refract(&mut b, &scene, &mut exits);
                let mut reflected = 0.0;
                for i in 0..N {
                    let d = b.dir[i];
                    if b.region[i] == body + 1 {
                        reflected += 1.0;
                        assert!((d - reflect(d_in, normal)).length() < 1e-12);
                    } else {
                        assert_eq!(b.region[i], into, "ends in the neighbour (or the world)");
                        let sin_t = d.cross(normal).length();
                        assert!((n2 * sin_t - n1 * d_in.cross(normal).length()).abs() < 1e-12);
                        assert!(d.dot(normal) > 0.0);
                    }
                }
                // every crossing is an exit record of the face it left by
                assert_eq!(exits.len() as f64, N as f64 - reflected);
                assert!(exits
                    .kind
                    .iter()
                    .all(|k| *k == ExitKind::Face { body, face }));
                let r = fresnel_unpolarised(cos_i, n1, n2);
                if r >= 1.0 {
                    assert_eq!(reflected, N as f64, "total internal reflection");
                    continue;
                }
                let obs = [reflected, N as f64 - reflected];
                let exp = [N as f64 * r, N as f64 * (1.0 - r)];
                let res = chi2_test(&obs, &exp, 5.0, 0.01, tests);
                assert!(res.passed, "case {c}, cos_i = {cos_i}\n{}", res.table);
            }
        }
    }

    #[test]
    fn matched_indices_in_contact_have_no_interface() {
        let scene = touching();
        // beside (1.7) stands on lower (1.7): every photon goes straight on into lower
        for &cos_i in &COS {
            let (pos, down) = (DVec3::new(1.5, 0.1, 0.5), DVec3::NEG_Z);
            let mut b = leaving(BESIDE, Face::Bottom, pos, down, DVec3::Y, cos_i, 7);
            let d_in = b.dir[0];
            let mut exits = ExitBatch::default();
            exits.reset(1, 0, N as u64, 256);
            refract(&mut b, &scene, &mut exits);
            assert!(b.region.iter().all(|&r| r == LOWER + 1));
            assert!(
                b.dir.iter().all(|&d| d == d_in),
                "the direction is kept exactly"
            );
            assert_eq!(exits.len(), N);
        }
    }

    #[test]
    fn matched_indices_into_and_out_of_the_world_have_no_interface() {
        // a slab of n = 1 in air: no Fresnel draw either way, the direction kept exactly
        let text = scene_text().replace("refractive_index = 1.5", "refractive_index = 1.0");
        let scene = scene_from_toml(&text);
        for leaving in [false, true] {
            let mut b = at_top(0.6, leaving, 90 + leaving as u64);
            let (d_in, streams) = (b.dir[0], b.rng.clone());
            let mut exits = ExitBatch::default();
            exits.reset(1, 0, N as u64, 256);
            refract(&mut b, &scene, &mut exits);
            let into = if leaving { WORLD } else { 1 };
            assert!(b.region.iter().all(|&r| r == into));
            assert!(
                b.dir.iter().all(|&d| d == d_in),
                "the direction is kept exactly"
            );
            let untouched = (b.rng.iter().zip(&streams))
                .all(|(a, s)| a.clone().next_u64() == s.clone().next_u64());
            assert!(untouched, "no random number drawn");
        }
    }
}
