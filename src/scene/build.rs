//! Config -> Scene: every check that can be made before tracing is made here, and every
//! error names the file, the field (dotted path), the value and the reason.

use super::entities::{self, BodyShape, EmitterOrigin, Name, SurfacePlane};
use super::spectra::SpectralFn;
use super::{Body, ColourZone, OpaqueSurface, RunSettings, Scene, Source, SourceShape};
use crate::colour::BinnedCmf;
use crate::config::*;
use crate::error::Error;
use crate::fluorescence::YieldMatrix;
use crate::geometry::{Planar, Shape};
use crate::medium::{Medium, PhaseModel};
use crate::spectrum::SpectralGrid;
use crate::tally::layout::{BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT};
use crate::tally::{DetectorSpec, FigureSet, TallyLayout};
use glam::DVec3;
use std::path::Path;

/// Densest packing of equal spheres (Kepler; Hales 2005): no suspension can exceed it.
pub const MAX_VOLUME_FRACTION: f64 = 0.74;
const DEFAULT_BINS: usize = 64;

/// Build the scene, or refuse with an input error.
pub fn build_scene(loaded: &LoadedConfig) -> Result<Scene, Error> {
    let file = loaded.path.display().to_string();
    build(loaded).map_err(|(field, msg)| {
        Error::input(if field.is_empty() {
            format!("{file}: {msg}")
        } else {
            format!("{file}: {field}: {msg}")
        })
    })
}

pub(super) type Fail = (String, String);

pub(super) fn fail<T>(field: impl Into<String>, msg: impl Into<String>) -> Result<T, Fail> {
    Err((field.into(), msg.into()))
}

fn positive(field: &str, v: f64) -> Result<f64, Fail> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        fail(field, format!("= {v}: must be a positive length or value"))
    }
}

fn finite3(field: &str, v: [f64; 3]) -> Result<DVec3, Fail> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(DVec3::from_array(v))
    } else {
        fail(field, format!("= {v:?}: must be finite"))
    }
}

pub(super) fn index(field: &str, n: f64) -> Result<f64, Fail> {
    if n.is_finite() && n >= 1.0 {
        Ok(n)
    } else {
        fail(field, format!("= {n}: a refractive index must be >= 1"))
    }
}

pub(super) fn resolve(field: &str, s: &SpectrumConfig, dir: &Path) -> Result<SpectralFn, Fail> {
    SpectralFn::resolve(s, dir).map_err(|e| (field.to_string(), e))
}

fn build(loaded: &LoadedConfig) -> Result<Scene, Fail> {
    let c = &loaded.config;
    let dir = loaded.dir.as_path();
    let run = run_settings(&c.run)?;
    index("world.refractive_index", c.world.refractive_index)?;
    if c.source.is_empty() {
        return fail("source", "the scene has no source");
    }

    // Spectra first: the grid is derived from the sources and the fluorescence.
    let mut source_fns = Vec::new();
    for (name, s) in &c.source {
        source_fns.push(resolve(
            &format!("source.{name}.spectrum"),
            &s.spectrum,
            dir,
        )?);
    }
    let mut range: Option<(f64, f64)> = None;
    for (f, (name, _)) in source_fns.iter().zip(&c.source) {
        if f.significant_range().is_none()
            && c.grid
                .as_ref()
                .is_none_or(|g| g.lo_nm.is_none() || g.hi_nm.is_none())
        {
            return fail(
                format!("source.{name}.spectrum"),
                "a constant spectrum has no range: set grid.lo_nm and grid.hi_nm",
            );
        }
        widen(&mut range, f.significant_range());
    }
    let source_range = range;
    for (name, b) in &c.body {
        let fl = b.phosphor.as_ref().and_then(|p| p.fluorescence.as_ref());
        let fl = fl.or(b.scattering.as_ref().and_then(|s| s.fluorescence.as_ref()));
        if let Some(fl) = fl {
            let r = match &fl.yield_matrix {
                YieldConfig::Parametric { parametric: p } => {
                    let half = 4.29 * p.emission_fwhm_nm / (8.0 * std::f64::consts::LN_2).sqrt();
                    let shift = p.peak_shift_per_nm.abs() * 100.0;
                    Some((
                        p.emission_peak_nm - half - shift,
                        p.emission_peak_nm + half + shift,
                    ))
                }
                YieldConfig::Csv(path) => {
                    let text = std::fs::read_to_string(dir.join(path)).map_err(|e| {
                        (
                            format!("body.{name}.phosphor.fluorescence.yield_matrix"),
                            format!("{}: cannot read: {e}", dir.join(path).display()),
                        )
                    })?;
                    YieldMatrix::csv_emission_range(&text)
                }
            };
            // emission cannot reach below the shortest exciting light (Stokes)
            widen(
                &mut range,
                r.map(|(a, b)| (a.max(source_range.map_or(a, |s| s.0)), b)),
            );
        }
    }
    let grid = grid(c.grid.as_ref(), range)?;
    let lambda_nm = grid.centres_nm();
    let cmf = BinnedCmf::new(&grid.edges_nm());

    let mut world = hecs::World::new();

    // Bodies and their media.
    let mut media = vec![Medium::clear(c.world.refractive_index, grid.bins)];
    let mut bodies = Vec::new();
    for (i, (name, b)) in c.body.iter().enumerate() {
        let p = format!("body.{name}");
        let shape = body_shape(&p, b)?;
        media.push(body_medium(&p, b, &grid, dir)?);
        world.spawn((
            Name {
                section: "body",
                name: name.clone(),
            },
            BodyShape {
                index: i as u16,
                shape: shape.clone(),
            },
        ));
        bodies.push(Body {
            name: name.clone(),
            shape,
        });
    }
    if bodies.len() >= u16::MAX as usize - 1 {
        return fail("body", "too many bodies");
    }
    if let Some((a, b)) = entities::overlapping_bodies(&world).first() {
        return fail(a.clone(), format!("overlaps {b}: nested or intersecting bodies are not supported (the engine tracks one body at a time)"));
    }

    // Opaque surfaces.
    let mut surfaces = Vec::new();
    for (name, s) in &c.surface {
        let p = format!("surface.{name}");
        let pos = finite3(&format!("{p}.position_mm"), s.position_mm)?;
        let planar = match s.shape {
            SurfaceShape::Rectangle => {
                let sz = s.size_mm.ok_or((
                    format!("{p}.size_mm"),
                    "a rectangle needs size_mm = [x, y]".to_string(),
                ))?;
                positive(&format!("{p}.size_mm"), sz[0].min(sz[1]))?;
                Planar::Rectangle {
                    centre: pos,
                    half: [sz[0] / 2.0, sz[1] / 2.0],
                }
            }
            SurfaceShape::Disc => {
                let r = s.radius_mm.ok_or((
                    format!("{p}.radius_mm"),
                    "a disc needs radius_mm".to_string(),
                ))?;
                Planar::Disc {
                    centre: pos,
                    radius: positive(&format!("{p}.radius_mm"), r)?,
                }
            }
            SurfaceShape::Plane => Planar::Plane { z: pos.z },
        };
        let refl = resolve(&format!("{p}.reflectance"), &s.reflectance, dir)?
            .bin_average(&grid)
            .map_err(|e| (format!("{p}.reflectance"), e))?;
        if let Some(r) = refl.iter().find(|r| **r > 1.0 + 1e-12) {
            return fail(
                format!("{p}.reflectance"),
                format!("reaches {r}: a reflectance must be in [0, 1]"),
            );
        }
        world.spawn((
            Name {
                section: "surface",
                name: name.clone(),
            },
            SurfacePlane(planar.clone()),
        ));
        surfaces.push(OpaqueSurface {
            name: name.clone(),
            planar,
            reflectance: refl,
            reflection: s.reflection,
            priority: s.priority,
        });
    }
    if let Some((s, b)) = entities::surfaces_inside_bodies(&world).first() {
        return fail(
            s.clone(),
            format!("lies inside {b}: opaque surfaces must be in the surrounding medium"),
        );
    }
    surfaces.sort_by(|a, b| b.priority.cmp(&a.priority).then(a.name.cmp(&b.name)));

    // Sources.
    let mut sources = Vec::new();
    for ((name, s), f) in c.source.iter().zip(&source_fns) {
        let p = format!("source.{name}");
        let pos = finite3(&format!("{p}.position_mm"), s.position_mm)?;
        let shape = match s.kind {
            SourceKind::Rectangle => {
                let sz = s.size_mm.ok_or((
                    format!("{p}.size_mm"),
                    "a rectangle source needs size_mm = [x, y]".to_string(),
                ))?;
                positive(&format!("{p}.size_mm"), sz[0].min(sz[1]))?;
                let normal = match s.normal {
                    None => DVec3::Z,
                    Some([x, y, z]) if x == 0.0 && y == 0.0 && z != 0.0 && z.is_finite() => {
                        DVec3::new(0.0, 0.0, z.signum())
                    }
                    Some(n) => {
                        return fail(
                            format!("{p}.normal"),
                            format!("= {n:?}: a rectangle lies in z = const, so its normal is [0, 0, 1] or [0, 0, -1]"),
                        )
                    }
                };
                SourceShape::Rectangle {
                    centre: pos,
                    half: [sz[0] / 2.0, sz[1] / 2.0],
                    normal,
                }
            }
            SourceKind::Pencil => {
                let d = finite3(
                    &format!("{p}.direction"),
                    s.direction.unwrap_or([0.0, 0.0, 1.0]),
                )?;
                if d.length() == 0.0 {
                    return fail(format!("{p}.direction"), "must not be zero");
                }
                SourceShape::Pencil {
                    origin: pos,
                    direction: d.normalize(),
                }
            }
            SourceKind::Point => SourceShape::Point { origin: pos },
        };
        let power_bins = f.bin_power(&grid);
        let total: f64 = power_bins.iter().sum();
        if !(total > 0.0) {
            return fail(
                format!("{p}.spectrum"),
                format!(
                    "has no power on the grid {:.1}-{:.1} nm",
                    grid.lo_nm, grid.hi_nm
                ),
            );
        }
        let spectrum: Vec<f64> = power_bins.iter().map(|x| x / total).collect();
        let power_w = match (s.power_w, s.luminous_flux_lm) {
            (Some(w), None) => positive(&format!("{p}.power_w"), w)?,
            (None, Some(lm)) => {
                positive(&format!("{p}.luminous_flux_lm"), lm)?;
                let lm_per_w = cmf.luminous_flux_lm(&spectrum);
                if !(lm_per_w > 0.0) {
                    return fail(
                        format!("{p}.luminous_flux_lm"),
                        "the spectrum is invisible (V = 0): give power_w",
                    );
                }
                lm / lm_per_w
            }
            _ => return fail(&p, "give exactly one of power_w and luminous_flux_lm"),
        };
        let mut acc = 0.0;
        let spectrum_cdf = spectrum
            .iter()
            .map(|x| {
                acc += x;
                acc
            })
            .collect();
        world.spawn((
            Name {
                section: "source",
                name: name.clone(),
            },
            EmitterOrigin(pos),
        ));
        sources.push(Source {
            name: name.clone(),
            shape,
            power_w,
            spectrum,
            spectrum_cdf,
            region: 0,
        });
    }
    let regions = entities::emitter_regions(&world).map_err(|e| (String::new(), e))?;
    for (name, region) in regions {
        let s = sources
            .iter_mut()
            .find(|s| s.name == name)
            .expect("spawned from sources");
        s.region = region.map_or(0, |b| b + 1);
    }
    let total_power_w: f64 = sources.iter().map(|s| s.power_w).sum();
    let mut acc = 0.0;
    let source_cdf = sources
        .iter()
        .map(|s| {
            acc += s.power_w / total_power_w;
            acc
        })
        .collect();

    // Detectors and figures.
    let mut specs = Vec::new();
    for (name, d) in &c.detector {
        specs.push((
            name.clone(),
            detector(&format!("detector.{name}"), d, &bodies)?,
        ));
    }
    let layout = TallyLayout::new(grid.bins, specs);
    let mut figures = FigureSet::new(layout.blocks);
    figures.add("escaped", std::iter::once(BLOCK_ESCAPED));
    figures.add("escaped_direct", std::iter::once(BLOCK_ESCAPED_DIRECT));
    figures.add("emitted", std::iter::once(BLOCK_EMITTED));
    for d in &layout.detectors {
        figures.add(&d.name, d.first_block..d.first_block + d.blocks);
        if let DetectorSpec::EscapeAngle { bins } = d.spec {
            for a in 0..bins {
                figures.add(
                    &format!("{}[{a}]", d.name),
                    std::iter::once(d.first_block + a),
                );
            }
        }
        if let DetectorSpec::EscapeHemisphere { .. } = d.spec {
            figures.add(
                &format!("{}.direct", d.name),
                std::iter::once(d.first_block),
            );
            figures.add(
                &format!("{}.diffuse", d.name),
                std::iter::once(d.first_block + 1),
            );
        }
    }
    let colour = match &c.colour {
        None => None,
        Some(cz) => {
            let (di, slot) = layout.detector(&cz.map).ok_or((
                "colour.map".to_string(),
                format!("= '{}': no such detector", cz.map),
            ))?;
            let DetectorSpec::SurfaceMap {
                nx,
                ny,
                x0,
                x1,
                y0,
                y1,
                ..
            } = slot.spec
            else {
                return fail(
                    "colour.map",
                    format!("= '{}': must name a surface_map detector", cz.map),
                );
            };
            positive(
                "colour.zone_size_mm",
                cz.zone_size_mm[0].min(cz.zone_size_mm[1]),
            )?;
            let (dx, dy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
            let inside: Vec<usize> = (0..ny)
                .flat_map(|iy| (0..nx).map(move |ix| (ix, iy)))
                .filter(|&(ix, iy)| {
                    let (cx, cy) = (x0 + (ix as f64 + 0.5) * dx, y0 + (iy as f64 + 0.5) * dy);
                    (cx - cz.zone_centre_mm[0]).abs() <= cz.zone_size_mm[0] / 2.0
                        && (cy - cz.zone_centre_mm[1]).abs() <= cz.zone_size_mm[1] / 2.0
                })
                .map(|(ix, iy)| slot.first_block + iy * nx + ix)
                .collect();
            if inside.is_empty() {
                return fail(
                    "colour.zone_size_mm",
                    "the central zone holds no pixel centre of the map",
                );
            }
            figures.add("central", inside.into_iter());
            Some(ColourZone {
                detector: di,
                centre_mm: cz.zone_centre_mm,
                size_mm: cz.zone_size_mm,
            })
        }
    };

    Ok(Scene {
        name: loaded.name.clone(),
        config_toml: loaded.resolved_toml.clone(),
        config_dir: loaded.dir.clone(),
        description: c.description.clone(),
        grid,
        lambda_nm,
        run,
        media,
        bodies,
        surfaces,
        sources,
        source_cdf,
        total_power_w,
        layout,
        figures,
        cmf,
        colour,
        entities: world,
    })
}

fn widen(range: &mut Option<(f64, f64)>, r: Option<(f64, f64)>) {
    if let Some((a, b)) = r {
        *range = Some(range.map_or((a, b), |(x, y)| (x.min(a), y.max(b))));
    }
}

fn run_settings(r: &RunConfig) -> Result<RunSettings, Fail> {
    if r.photons == 0 {
        return fail("run.photons", "= 0: trace at least one photon");
    }
    if r.batch_size == 0 || r.batch_size > 1 << 20 {
        return fail(
            "run.batch_size",
            format!("= {}: must be in 1..=1048576", r.batch_size),
        );
    }
    if !(r.roulette_weight >= 0.0 && r.roulette_weight < 1.0) {
        return fail(
            "run.roulette_weight",
            format!("= {}: must be in [0, 1)", r.roulette_weight),
        );
    }
    if !(r.roulette_survival > 0.0 && r.roulette_survival <= 1.0) {
        return fail(
            "run.roulette_survival",
            format!("= {}: must be in (0, 1]", r.roulette_survival),
        );
    }
    if r.max_bounces == 0 {
        return fail("run.max_bounces", "= 0: must be at least 1");
    }
    Ok(RunSettings {
        photons: r.photons,
        seed: r.seed,
        estimator: r.estimator,
        max_bounces: r.max_bounces,
        roulette_weight: r.roulette_weight,
        roulette_survival: r.roulette_survival,
        batch_size: r.batch_size,
    })
}

fn grid(g: Option<&GridConfig>, range: Option<(f64, f64)>) -> Result<SpectralGrid, Fail> {
    let (mut lo, mut hi) = range
        .map(|(a, b)| ((a / 5.0).floor() * 5.0, (b / 5.0).ceil() * 5.0))
        .unwrap_or((380.0, 780.0));
    lo = lo.max(1.0);
    let mut bins = DEFAULT_BINS;
    if let Some(g) = g {
        lo = g.lo_nm.unwrap_or(lo);
        hi = g.hi_nm.unwrap_or(hi);
        bins = g.bins.unwrap_or(bins);
    }
    SpectralGrid::new(lo, hi, bins).map_err(|e| ("grid".to_string(), e))
}

fn body_shape(p: &str, b: &BodyConfig) -> Result<Shape, Fail> {
    let (z0, z1) = (b.z_min_mm, b.z_max_mm);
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
    let [cx, cy] = b.centre_mm;
    Ok(match b.shape {
        ShapeKind::Box => {
            let s = b.size_mm.ok_or((
                format!("{p}.size_mm"),
                "a box needs size_mm = [x, y]".to_string(),
            ))?;
            positive(&format!("{p}.size_mm"), s[0].min(s[1]))?;
            Shape::Box {
                min: DVec3::new(cx - s[0] / 2.0, cy - s[1] / 2.0, z0),
                max: DVec3::new(cx + s[0] / 2.0, cy + s[1] / 2.0, z1),
            }
        }
        ShapeKind::Cylinder => {
            let r = b.radius_mm.ok_or((
                format!("{p}.radius_mm"),
                "a cylinder needs radius_mm".to_string(),
            ))?;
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

fn body_medium(p: &str, b: &BodyConfig, grid: &SpectralGrid, dir: &Path) -> Result<Medium, Fail> {
    let n = index(&format!("{p}.refractive_index"), b.refractive_index)?;
    let f = format!("{p}.absorption_per_mm");
    let mu_a_binder = resolve(&f, &b.absorption_per_mm, dir)?
        .bin_average(grid)
        .map_err(|e| (f, e))?;
    let nb = grid.bins;
    if let Some(sc) = &b.scattering {
        if b.phosphor.is_some() {
            return fail(
                format!("{p}.scattering"),
                "give the medium as phosphor grains or by coefficients, not both",
            );
        }
        return super::coefficients::coefficient_medium(
            &format!("{p}.scattering"),
            n,
            sc,
            mu_a_binder,
            grid,
            dir,
        );
    }
    let Some(ph) = &b.phosphor else {
        return Ok(Medium::from_coefficients(
            n,
            &vec![0.0; nb],
            &vec![0.0; nb],
            &mu_a_binder,
            PhaseModel::isotropic(),
            None,
        ));
    };
    let q = format!("{p}.phosphor");
    let grains = super::grains::grain_coefficients(&q, ph, n, grid, dir)?;
    let fluorescence = match &ph.fluorescence {
        None => None,
        Some(fl) => Some(fluorescence(&format!("{q}.fluorescence"), fl, grid, dir)?),
    };
    Ok(Medium::from_coefficients(
        n,
        &grains.mu_s_per_mm,
        &grains.mu_a_per_mm,
        &mu_a_binder,
        grains.phase,
        fluorescence,
    ))
}

/// The yield matrix of a fluorescence table at dotted path `r`.
pub(super) fn fluorescence(
    r: &str,
    fl: &FluorescenceConfig,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<YieldMatrix, Fail> {
    if !(0.0..=1.0).contains(&fl.quantum_yield) {
        return fail(
            format!("{r}.quantum_yield"),
            format!("= {}: must be in [0, 1]", fl.quantum_yield),
        );
    }
    let m = match &fl.yield_matrix {
        YieldConfig::Parametric { parametric } => {
            positive(
                &format!("{r}.yield_matrix.parametric.emission_fwhm_nm"),
                parametric.emission_fwhm_nm,
            )?;
            YieldMatrix::parametric(grid, parametric, fl.quantum_yield)
        }
        YieldConfig::Csv(path) => {
            let full = dir.join(path);
            let text = std::fs::read_to_string(&full).map_err(|e| {
                (
                    format!("{r}.yield_matrix"),
                    format!("{}: cannot read: {e}", full.display()),
                )
            })?;
            YieldMatrix::from_csv_text(
                grid,
                &text,
                &full.display().to_string(),
                fl.quantum_yield,
                fl.allow_anti_stokes,
            )
        }
    };
    m.map_err(|e| (format!("{r}.yield_matrix"), e))
}

fn detector(p: &str, d: &DetectorConfig, bodies: &[Body]) -> Result<DetectorSpec, Fail> {
    let body_of = || -> Result<(u16, &Body), Fail> {
        let name = d.body.as_ref().ok_or((
            format!("{p}.body"),
            "surface detectors name a body".to_string(),
        ))?;
        bodies
            .iter()
            .enumerate()
            .find(|(_, b)| &b.name == name)
            .map(|(i, b)| (i as u16, b))
            .ok_or((format!("{p}.body"), format!("= '{name}': no such body")))
    };
    let face_of = |b: &Body| -> Result<FaceName, Fail> {
        let f = d.face.ok_or((
            format!("{p}.face"),
            "surface detectors name a face: top, bottom or side".to_string(),
        ))?;
        if f == FaceName::Side && matches!(b.shape, Shape::Slab { .. }) {
            return fail(format!("{p}.face"), "a slab has no side face");
        }
        Ok(f)
    };
    Ok(match d.kind {
        DetectorKind::SurfaceMap => {
            let (bi, b) = body_of()?;
            let face = face_of(b)?;
            if face == FaceName::Side {
                return fail(format!("{p}.face"), "a map covers a top or bottom face");
            }
            let (lo, hi) = b.shape.bounds();
            if !(lo.x.is_finite() && hi.x.is_finite()) {
                return fail(
                    format!("{p}.body"),
                    "a slab is infinite: map a box or cylinder",
                );
            }
            let nx = d.nx.unwrap_or(64);
            let ny = d.ny.unwrap_or(nx);
            if !(1..=4096).contains(&nx) || !(1..=4096).contains(&ny) {
                return fail(
                    format!("{p}.nx"),
                    format!("= {nx} x {ny}: map sides must be in 1..=4096"),
                );
            }
            DetectorSpec::SurfaceMap {
                body: bi,
                face,
                nx,
                ny,
                x0: lo.x,
                x1: hi.x,
                y0: lo.y,
                y1: hi.y,
            }
        }
        DetectorKind::SurfaceSpectrum => {
            let (bi, b) = body_of()?;
            DetectorSpec::SurfaceSpectrum {
                body: bi,
                face: face_of(b)?,
            }
        }
        DetectorKind::EscapeAngle => {
            let bins = d.bins.unwrap_or(18);
            if !(1..=3600).contains(&bins) {
                return fail(
                    format!("{p}.bins"),
                    format!("= {bins}: must be in 1..=3600"),
                );
            }
            DetectorSpec::EscapeAngle { bins }
        }
        DetectorKind::EscapeHemisphere => {
            let hemisphere = d.hemisphere.ok_or((
                format!("{p}.hemisphere"),
                "an escape_hemisphere detector names its hemisphere: up or down".to_string(),
            ))?;
            DetectorSpec::EscapeHemisphere { hemisphere }
        }
    })
}
