//! `[surface.*]` -> opaque surface entities (plane, extent, reflectance per bin or a
//! bispectral matrix); then the
//! check that none lies inside a body.

use crate::config::{Config, SpectrumConfig, SurfaceConfig, SurfaceShape};
use crate::geometry::Planar;
use crate::scene::entities::{self, Name};
use crate::scene::field::{fail, finite3, positive, positive2, required, FieldError};
use crate::scene::spectra::per_bin;
use crate::scene::OpaqueSurface;
use crate::spectrum::SpectralGrid;
use std::path::Path;

/// Spawn the surfaces; refuse one inside a body (bodies are spawned before).
pub fn spawn(
    world: &mut hecs::World,
    c: &Config,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<(), FieldError> {
    for (name, s) in &c.surface {
        let p = format!("surface.{name}");
        let planar = planar(&p, s)?;
        let (reflectance, bispectral, bispectral_back) = match (&s.reflectance, &s.bispectral) {
            (Some(r), None) => (reflectance(&p, r, grid, dir)?, None, None),
            (None, Some(b)) => {
                let (m, back) =
                    super::bispectral::matrices(&format!("{p}.bispectral"), b, grid, dir)?;
                let arc = std::sync::Arc::new;
                (m.reflected_totals(), Some(arc(m)), back.map(arc))
            }
            (Some(_), Some(_)) => {
                return fail(
                    format!("{p}.bispectral"),
                    "give either reflectance (an opaque reflector) or bispectral (a fluorescent surface), not both",
                )
            }
            (None, None) => {
                return fail(
                    format!("{p}.reflectance"),
                    "missing: a surface needs reflectance, or bispectral for a fluorescent surface",
                )
            }
        };
        let surface = OpaqueSurface {
            name: name.clone(),
            planar,
            reflectance,
            reflection: s.reflection,
            priority: s.priority,
            bispectral,
            bispectral_back,
        };
        world.spawn((Name::new("surface", name), surface));
    }
    if let Some((s, b)) = entities::surfaces_inside_bodies(world).first() {
        return fail(
            s.clone(),
            format!("lies inside {b}: opaque surfaces must be in the surrounding medium"),
        );
    }
    Ok(())
}

/// The reflectance of an opaque reflector, per bin, in [0, 1].
fn reflectance(
    p: &str,
    r: &SpectrumConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<Vec<f64>, FieldError> {
    let f = format!("{p}.reflectance");
    let reflectance = per_bin(&f, r, grid, dir)?;
    if let Some(r) = reflectance.iter().find(|r| **r > 1.0 + 1e-12) {
        return fail(f, format!("reaches {r}: a reflectance must be in [0, 1]"));
    }
    Ok(reflectance)
}

fn planar(p: &str, s: &SurfaceConfig) -> Result<Planar, FieldError> {
    let pos = finite3(&format!("{p}.position_mm"), s.position_mm)?;
    Ok(match s.shape {
        SurfaceShape::Rectangle => {
            let f = format!("{p}.size_mm");
            let sz = positive2(
                &f,
                required(&f, s.size_mm, "a rectangle needs size_mm = [x, y]")?,
            )?;
            Planar::Rectangle {
                centre: pos,
                half: [sz[0] / 2.0, sz[1] / 2.0],
            }
        }
        SurfaceShape::Disc => {
            let f = format!("{p}.radius_mm");
            let r = required(&f, s.radius_mm, "a disc needs radius_mm")?;
            Planar::Disc {
                centre: pos,
                radius: positive(&f, r)?,
            }
        }
        SurfaceShape::Plane => Planar::Plane { z: pos.z },
    })
}
