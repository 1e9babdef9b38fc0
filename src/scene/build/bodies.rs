//! `[world]` and `[body.*]` -> medium entities: the surrounding world's clear medium and one
//! entity per body with its shape, its medium (binder, and grains or coefficients) and the
//! facts of that medium; then the check that no two bodies overlap.

use crate::config::{BodyConfig, Config, ShapeKind};
use crate::geometry::Shape;
use crate::medium::{mean_index, Medium, PhaseModel};
use crate::scene::entities::{self, Name, Region};
use crate::scene::facts::{GrainFacts, MediumFacts};
use crate::scene::field::{fail, finite2, positive, positive2, required, FieldError};
use crate::scene::refractive_index::index_per_bin;
use crate::scene::spectra::per_bin;
use crate::scene::yields::YieldInput;
use crate::scene::{coefficients, grains, Body};
use crate::spectrum::SpectralGrid;
use glam::DVec3;
use std::path::Path;

/// Each body's fluorescence table (from its grains, else its coefficients), files read.
pub fn yield_inputs(c: &Config, dir: &Path) -> Result<Vec<Option<YieldInput>>, FieldError> {
    c.body
        .iter()
        .map(|(name, b)| {
            let phosphor = b.phosphor.as_ref().and_then(|p| p.fluorescence.as_ref());
            let scattering = b.scattering.as_ref().and_then(|s| s.fluorescence.as_ref());
            match (phosphor, scattering) {
                (Some(fl), _) => {
                    YieldInput::read(&format!("body.{name}.phosphor.fluorescence"), fl, dir)
                        .map(Some)
                }
                (None, Some(fl)) => {
                    YieldInput::read(&format!("body.{name}.scattering.fluorescence"), fl, dir)
                        .map(Some)
                }
                (None, None) => b
                    .dye
                    .as_ref()
                    .map(|d| YieldInput::read_dye(&format!("body.{name}.dye"), d, dir))
                    .transpose(),
            }
        })
        .collect()
}

/// Spawn the world medium and the bodies; refuse overlapping bodies.
pub fn spawn(
    world: &mut hecs::World,
    c: &Config,
    yields: &[Option<YieldInput>],
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<(), FieldError> {
    let n_world = index_per_bin(
        "world.refractive_index",
        &c.world.refractive_index,
        grid,
        dir,
    )?;
    let clear = Medium::clear(n_world[0], grid.bins).with_index_per_bin(n_world);
    world.spawn((Name::new("world", "world"), Region(0), clear));
    for (i, ((name, b), y)) in c.body.iter().zip(yields).enumerate() {
        let p = format!("body.{name}");
        let shape = body_shape(&p, b)?;
        let n = index_per_bin(
            &format!("{p}.refractive_index"),
            &b.refractive_index,
            grid,
            dir,
        )?;
        let (medium, facts) = body_medium(&p, b, mean_index(&n), y.as_ref(), grid, dir)?;
        let medium = medium.with_index_per_bin(n);
        let body = Body {
            name: name.clone(),
            shape,
        };
        let region = Region(u16::try_from(i + 1).unwrap_or(u16::MAX));
        world.spawn((Name::new("body", name), region, body, medium, facts));
    }
    if c.body.len() >= u16::MAX as usize - 1 {
        return fail("body", "too many bodies");
    }
    if let Some((a, b)) = entities::overlapping_bodies(world).first() {
        return fail(a.clone(), format!("overlaps {b}: nested or intersecting bodies are not supported (the engine tracks one body at a time)"));
    }
    Ok(())
}

fn body_shape(p: &str, b: &BodyConfig) -> Result<Shape, FieldError> {
    let (z0, z1) = (b.z_min_mm, b.z_max_mm);
    for (f, z) in [("z_min_mm", z0), ("z_max_mm", z1)] {
        if z.is_nan() {
            return fail(
                format!("{p}.{f}"),
                "= NaN: must be a number (or inf for a slab)",
            );
        }
    }
    if !(z1 > z0) {
        return fail(
            format!("{p}.z_max_mm"),
            format!("= {z1}: must be above z_min_mm = {z0}"),
        );
    }
    // a semi-infinite slab is allowed (light reaching infinity escapes); other shapes and
    // a slab infinite on both sides are not
    let infinite = !z0.is_finite() || !z1.is_finite();
    if infinite && (b.shape != ShapeKind::Slab || !(z0.is_finite() || z1.is_finite())) {
        return fail(
            format!("{p}.z_min_mm"),
            format!("= {z0}, z_max_mm = {z1}: only a slab may be semi-infinite, on one side"),
        );
    }
    let [cx, cy] = finite2(&format!("{p}.centre_mm"), b.centre_mm)?;
    Ok(match b.shape {
        ShapeKind::Box => {
            let f = format!("{p}.size_mm");
            let s = positive2(&f, required(&f, b.size_mm, "a box needs size_mm = [x, y]")?)?;
            Shape::Box {
                min: DVec3::new(cx - s[0] / 2.0, cy - s[1] / 2.0, z0),
                max: DVec3::new(cx + s[0] / 2.0, cy + s[1] / 2.0, z1),
            }
        }
        ShapeKind::Cylinder => {
            let r = required(
                &format!("{p}.radius_mm"),
                b.radius_mm,
                "a cylinder needs radius_mm",
            )?;
            Shape::Cylinder {
                cx,
                cy,
                radius: positive(&format!("{p}.radius_mm"), r)?,
                z0,
                z1,
            }
        }
        ShapeKind::Slab => Shape::Slab { z0, z1 },
    })
}

/// The medium of body `p` (binder index `n`, the mean over the bins where it disperses)
/// and its facts; `y` is its fluorescence table, if any.
fn body_medium(
    p: &str,
    b: &BodyConfig,
    n: f64,
    y: Option<&YieldInput>,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<(Medium, MediumFacts), FieldError> {
    let mu_a_binder = per_bin(
        &format!("{p}.absorption_per_mm"),
        &b.absorption_per_mm,
        grid,
        dir,
    )?;
    let mut facts = MediumFacts {
        binder_refractive_index: n,
        grains: None,
        fluorescence: y.map(YieldInput::facts),
    };
    if let Some(dye) = &b.dye {
        if b.phosphor.is_some() || b.scattering.is_some() {
            return fail(
                format!("{p}.dye"),
                "give the medium as a dye, phosphor grains or coefficients: one of them",
            );
        }
        let y = y.expect("yield_inputs reads every dye's table");
        let m =
            crate::scene::dye::dye_medium(&format!("{p}.dye"), n, dye, &mu_a_binder, y, grid, dir)?;
        return Ok((m, facts));
    }
    if let Some(sc) = &b.scattering {
        if b.phosphor.is_some() {
            return fail(
                format!("{p}.scattering"),
                "give the medium as phosphor grains or by coefficients, not both",
            );
        }
        let q = format!("{p}.scattering");
        let m = coefficients::coefficient_medium(&q, n, sc, mu_a_binder, y, grid, dir)?;
        return Ok((m, facts));
    }
    let Some(ph) = &b.phosphor else {
        let none = vec![0.0; grid.bins];
        let m =
            Medium::from_coefficients(n, &none, &none, &mu_a_binder, PhaseModel::isotropic(), None);
        return Ok((m, facts));
    };
    let q = format!("{p}.phosphor");
    let g = grains::grain_coefficients(&q, ph, n, grid, dir)?;
    facts.grains = Some(GrainFacts {
        volume_fraction: g.volume_fraction,
        diameter_um: ph.diameter_um.or(ph.d50_um),
        particle_refractive_index: g.particle_refractive_index,
    });
    let fluorescence = y.map(|y| y.matrix(grid)).transpose()?;
    let m = Medium::from_coefficients(
        n,
        &g.mu_s_per_mm,
        &g.mu_a_per_mm,
        &mu_a_binder,
        g.phase,
        fluorescence,
    );
    Ok((m, facts))
}
