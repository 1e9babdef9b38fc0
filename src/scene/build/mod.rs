//! Config -> Scene: every check that can be made before tracing is made here, and every
//! error names the file, the field (dotted path), the value and the reason. The build runs
//! room by room (grid, bodies, surfaces, sources, detectors, colour zone), each spawning its
//! objects into the scene's `hecs::World`; the tables the tracing stages index are then
//! read out of that world (`entities::Tables`).

mod bispectral;
mod bodies;
mod colour;
mod detectors;
mod grid;
mod heat_map;
mod memory;
mod sources;
mod surfaces;

pub use super::field::MAX_VOLUME_FRACTION;
pub use memory::{tally_bytes, BYTES_PER_CELL, MAX_TALLY_BYTES};

use super::contact::{refuse_surfaces_on_shared_faces, Contacts};
use super::entities::{self, Tables};
use super::field::{fail, FieldError};
use super::names;
use super::{RunSettings, Scene};
use crate::config::{Absorption, Config, Estimator, LoadedConfig, RunConfig};
use crate::error::Error;
use crate::tally::TallyLayout;

/// Build the scene, or refuse with an input error.
pub fn build_scene(loaded: &LoadedConfig) -> Result<Scene, Error> {
    let file = loaded.path.display().to_string();
    build(loaded).map_err(|FieldError { field, message }| {
        Error::input(if field.is_empty() {
            format!("{file}: {message}")
        } else {
            format!("{file}: {field}: {message}")
        })
    })
}

fn build(loaded: &LoadedConfig) -> Result<Scene, FieldError> {
    let c = &loaded.config;
    let dir = loaded.dir.as_path();
    check_names(c, &loaded.name)?;
    let mut run = run_settings(&c.run)?;

    // Spectra first: the grid is derived from the sources and the fluorescence.
    let source_fns = sources::spectra(c, dir)?;
    let source_range = grid::source_range_nm(c, &source_fns)?;
    let yields = bodies::yield_inputs(c, dir)?;
    let range = grid::light_range_nm(source_range, &yields);
    let shapes: Vec<_> = source_fns
        .iter()
        .map(|(_, f)| f.clone())
        .chain(yields.iter().flatten().filter_map(|y| y.emission_shape()))
        .collect();
    let grid = grid::grid(c.grid.as_ref(), range, &shapes)?;
    let (cmf, shaped_cmf) = grid::colour_weights(c.grid.as_ref(), &grid, &shapes);

    let mut world = hecs::World::new();
    bodies::spawn(&mut world, c, &yields, &grid, dir)?;
    surfaces::spawn(&mut world, c, &grid, dir)?;
    sources::spawn(&mut world, c, &source_fns, &grid, &cmf)?;
    entities::place_sources(&mut world).map_err(FieldError::at(""))?;
    let Tables {
        media,
        bodies,
        surfaces,
        sources,
    } = Tables::from_world(&world);
    let contacts = Contacts::find(&bodies);
    refuse_surfaces_on_shared_faces(&bodies, &surfaces, &contacts)?;
    detectors::spawn(&mut world, c, &bodies)?;

    let colour_binning = grid::source_binning(&grid, &cmf, shaped_cmf, &source_fns, &sources);
    let total_power_w: f64 = sources.iter().map(|s| s.power_w).sum();
    let mut acc = 0.0;
    let source_cdf = sources
        .iter()
        .map(|s| {
            acc += s.power_w / total_power_w;
            acc
        })
        .collect();
    let layout = TallyLayout::new(grid.bins, entities::detector_specs(&world));
    memory::check(&layout)?;
    // the loss split is booked where an LSC report reads it
    run.loss_split = layout
        .detectors
        .iter()
        .any(|d| matches!(d.spec, crate::tally::DetectorSpec::BoxFaces { .. }));
    let mut figures = detectors::figures(&layout);
    let colour = c
        .colour
        .as_ref()
        .map(|cz| colour::zone(cz, &layout, &mut figures))
        .transpose()?;

    let exit_escapes = surfaces.is_empty()
        && bodies.len() == 1
        && matches!(bodies[0].shape, crate::geometry::Shape::Slab { .. });
    Ok(Scene {
        exit_escapes,
        name: loaded.name.clone(),
        config_toml: loaded.resolved_toml.clone(),
        config_dir: loaded.dir.clone(),
        description: c.description.clone(),
        lambda_nm: grid.centres_nm(),
        grid,
        run,
        media,
        bodies,
        contacts,
        surfaces,
        sources,
        source_cdf,
        total_power_w,
        layout,
        figures,
        cmf,
        colour,
        colour_binning,
        entities: world,
    })
}

/// Every named object's name is a plain identifier; detectors' names (their files' stems)
/// are none of the run's own output files. Checked first: nothing is read or traced
/// for a scene that would write outside its output directory.
fn check_names(c: &Config, scene_name: &str) -> Result<(), FieldError> {
    for name in c.source.keys() {
        names::check_name("source", name)?;
    }
    for name in c.body.keys() {
        names::check_name("body", name)?;
    }
    for name in c.surface.keys() {
        names::check_name("surface", name)?;
    }
    for name in c.detector.keys() {
        names::check_detector_name(name, scene_name)?;
    }
    Ok(())
}

fn run_settings(r: &RunConfig) -> Result<RunSettings, FieldError> {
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
    if r.hero_lanes != 4 && r.hero_lanes != 8 {
        return fail(
            "run.hero_lanes",
            format!("= {}: must be 4 or 8", r.hero_lanes),
        );
    }
    if r.absorption == Absorption::Weighted && r.estimator == Estimator::Hero {
        return fail(
            "run.absorption",
            "= \"weighted\": the hero estimator's lanes take absorption by the hero's analog \
             outcome; use it with the monochromatic estimator (polychromatic packets are always \
             weighted)",
        );
    }
    Ok(RunSettings {
        photons: r.photons,
        seed: r.seed,
        estimator: r.estimator,
        max_bounces: r.max_bounces,
        roulette_weight: r.roulette_weight,
        roulette_survival: r.roulette_survival,
        batch_size: r.batch_size,
        flight: r.flight,
        absorption: r.absorption,
        hero_lanes: r.hero_lanes as usize,
        loss_split: false,
    })
}
