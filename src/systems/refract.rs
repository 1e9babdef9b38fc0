//! Interface refraction (physics.md section 6): at a body face, Fresnel reflection or
//! refraction chosen stochastically (weight unchanged), total internal reflection past the
//! critical angle; at an opaque surface, reflection (diffuse or specular) of the reflected
//! part with the rest absorbed; at the edge of the scene, escape. Exits are recorded.

use super::roulette::roulette;
use crate::config::ReflectionKind;
use crate::geometry::sampling::sample_lambertian;
use crate::optics::fresnel::fresnel_unpolarised;
use crate::optics::reflect::{reflect, refract as snell};
use crate::photon::batch::WORLD;
use crate::photon::exits::BatchLedger;
use crate::photon::{ExitBatch, ExitKind, Fate, Hit, PhotonBatch};
use crate::scene::Scene;
use glam::DVec3;

/// Resolve every photon standing on a boundary.
pub fn refract(batch: &mut PhotonBatch, scene: &Scene, exits: &mut ExitBatch) {
    for i in 0..batch.len() {
        if batch.fate[i] == Fate::AtInterface {
            cross(batch, i, scene, exits);
        }
    }
}

/// Photon `i` at its boundary: refract, reflect, be absorbed, or escape.
#[inline]
pub fn cross(batch: &mut PhotonBatch, i: usize, scene: &Scene, exits: &mut ExitBatch) {
    let nb = batch.bins;
    let n_world = scene.media[WORLD as usize].refractive_index;
    {
        let d = batch.dir[i];
        let ledger: &mut BatchLedger = &mut exits.ledger;
        match batch.hit[i] {
            Hit::None => unreachable!("a photon at an interface has a hit"),
            Hit::Escape => {
                let w = batch.weight[i];
                ledger.escaped_w += w;
                ledger.escaped_photons += super::photon_rate(w, batch.row(i), &scene.lambda_nm);
                exits.push(
                    ExitKind::Escape,
                    batch.pos[i],
                    d,
                    batch.scatters[i] > 0,
                    w,
                    &batch.spectrum[i * nb..(i + 1) * nb],
                );
                batch.fate[i] = Fate::Dead;
                return;
            }
            Hit::Exit { body, face, normal } => {
                let n1 = scene.media[body as usize + 1].refractive_index;
                let cos_i = d.dot(normal).clamp(0.0, 1.0);
                let r = fresnel_unpolarised(cos_i, n1, n_world);
                let refracted = if batch.rng.uniform() < r {
                    None
                } else {
                    snell(d, -normal, n1 / n_world)
                };
                match refracted {
                    None => batch.dir[i] = reflect(d, normal),
                    Some(t) => {
                        batch.dir[i] = t;
                        batch.region[i] = WORLD;
                        exits.push(
                            ExitKind::Face { body, face },
                            batch.pos[i],
                            t,
                            batch.scatters[i] > 0,
                            batch.weight[i],
                            &batch.spectrum[i * nb..(i + 1) * nb],
                        );
                    }
                }
            }
            Hit::Enter { body, normal, .. } => {
                let n2 = scene.media[body as usize + 1].refractive_index;
                let cos_i = (-d.dot(normal)).clamp(0.0, 1.0);
                let r = fresnel_unpolarised(cos_i, n_world, n2);
                let refracted = if batch.rng.uniform() < r {
                    None
                } else {
                    snell(d, normal, n_world / n2)
                };
                match refracted {
                    None => batch.dir[i] = reflect(d, normal),
                    Some(t) => {
                        batch.dir[i] = t;
                        batch.region[i] = body + 1;
                    }
                }
            }
            Hit::Surface { surface } => {
                let s = &scene.surfaces[surface as usize];
                let row = &mut batch.spectrum[i * nb..(i + 1) * nb];
                let mut kept = 0.0;
                for (x, r) in row.iter_mut().zip(&s.reflectance) {
                    *x *= r;
                    kept += *x;
                }
                let w = batch.weight[i];
                ledger.absorbed_w += w * (1.0 - kept);
                if !(kept > 0.0) {
                    batch.weight[i] = 0.0;
                    batch.fate[i] = Fate::Dead;
                    return;
                }
                for x in row.iter_mut() {
                    *x /= kept;
                }
                batch.weight[i] = w * kept;
                let normal = if d.z < 0.0 { DVec3::Z } else { DVec3::NEG_Z };
                batch.dir[i] = match s.reflection {
                    ReflectionKind::Diffuse => {
                        batch.scatters[i] += 1;
                        sample_lambertian(normal, &mut batch.rng)
                    }
                    ReflectionKind::Specular => reflect(d, normal),
                };
            }
        }
        batch.events[i] += 1;
        batch.fate[i] = roulette(
            &mut batch.weight[i],
            batch.initial_weight[i],
            batch.events[i],
            &scene.run,
            &mut batch.rng,
            &mut exits.ledger,
        );
    }
}
