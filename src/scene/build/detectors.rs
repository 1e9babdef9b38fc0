//! `[detector.*]` -> detector entities (checked against the bodies they name), and the
//! figures every run reports: escaped, escaped_direct, emitted, and each detector's.

use crate::config::{self, Config, DetectorConfig, DetectorKind};
use crate::geometry::{Face, Shape};
use crate::scene::entities::{Name, Order};
use crate::scene::field::{fail, required, FieldError};
use crate::scene::Body;
use crate::tally::far_field::{cell_figure, ring_figure};
use crate::tally::layout::{
    Hemisphere, BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT, BOX_EDGE_FACES, BOX_FACES,
};
use crate::tally::{DetectorSpec, FigureSet, TallyLayout};

/// Spawn one entity per detector; `bodies` is the built bodies table.
pub fn spawn(world: &mut hecs::World, c: &Config, bodies: &[Body]) -> Result<(), FieldError> {
    for (i, (name, d)) in c.detector.iter().enumerate() {
        let spec = detector(&format!("detector.{name}"), d, bodies)?;
        world.spawn((Name::new("detector", name), Order(i), spec));
    }
    Ok(())
}

/// The figures of a layout: the three scene-wide blocks, each detector, each escape-angle
/// bin, and the direct and diffuse halves of escape hemispheres.
pub fn figures(layout: &TallyLayout) -> FigureSet {
    let mut figures = FigureSet::new(layout.blocks);
    figures.add("escaped", std::iter::once(BLOCK_ESCAPED));
    figures.add("escaped_direct", std::iter::once(BLOCK_ESCAPED_DIRECT));
    figures.add("emitted", std::iter::once(BLOCK_EMITTED));
    for d in &layout.detectors {
        // a heat map's cells are voxels, not spectra: no power or colour figure
        if d.spec.heat_grid().is_some() {
            continue;
        }
        figures.add(&d.name, d.first_block..d.first_block + d.blocks);
        if let DetectorSpec::EscapeAngle { bins } = d.spec {
            for a in 0..bins {
                figures.add(
                    &format!("{}[{a}]", d.name),
                    std::iter::once(d.first_block + a),
                );
            }
        }
        if let DetectorSpec::BoxFaces { .. } = d.spec {
            box_face_figures(&mut figures, d.name.as_str(), d.first_block);
        }
        if let Some(g) = d.spec.far_field_grid() {
            // a figure per direction (intensity, colour) and per ring of vertical angle
            for j in 0..g.vertical_angles() {
                let ring = d.first_block + j * g.azimuth_steps;
                for k in 0..g.azimuth_steps {
                    figures.add(&cell_figure(&d.name, j, k), std::iter::once(ring + k));
                }
                figures.add(&ring_figure(&d.name, j), ring..ring + g.azimuth_steps);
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
    figures
}

/// The figures of a box_faces detector starting at block `first`: the whole box's photons;
/// per face its power, photons, direct and diffuse parts; the edges (the four sides); top
/// and bottom together; the escape cone (re-emitted or scattered light leaving top or bottom) and the unconverted
/// light (direct light leaving top or bottom), each in power and photons.
fn box_face_figures(figures: &mut FigureSet, name: &str, first: usize) {
    let faces =
        |fs: std::ops::Range<usize>| fs.flat_map(move |f| [first + 2 * f, first + 2 * f + 1]);
    figures.add_photons(&format!("{name}.photons"), faces(0..BOX_FACES.len()));
    for (f, label) in BOX_FACES.iter().enumerate() {
        let n = format!("{name}.{label}");
        figures.add(&n, faces(f..f + 1));
        figures.add_photons(&format!("{n}.photons"), faces(f..f + 1));
        figures.add(&format!("{n}.direct"), std::iter::once(first + 2 * f));
        figures.add(&format!("{n}.diffuse"), std::iter::once(first + 2 * f + 1));
    }
    let top_bottom = |diffuse: usize| [4, 5].into_iter().map(move |f| first + 2 * f + diffuse);
    let groups: [(&str, Vec<usize>); 4] = [
        ("edges", faces(BOX_EDGE_FACES).collect()),
        ("top_bottom", faces(4..6).collect()),
        ("escape_cone", top_bottom(1).collect()),
        ("unconverted", top_bottom(0).collect()),
    ];
    for (label, blocks) in groups {
        let n = format!("{name}.{label}");
        figures.add(&n, blocks.iter().copied());
        figures.add_photons(&format!("{n}.photons"), blocks.into_iter());
    }
}

impl From<config::FaceName> for Face {
    fn from(f: config::FaceName) -> Self {
        match f {
            config::FaceName::Top => Face::Top,
            config::FaceName::Bottom => Face::Bottom,
            config::FaceName::Side => Face::Side,
        }
    }
}

impl From<config::Hemisphere> for Hemisphere {
    fn from(h: config::Hemisphere) -> Self {
        match h {
            config::Hemisphere::Up => Hemisphere::Up,
            config::Hemisphere::Down => Hemisphere::Down,
        }
    }
}

/// The body a surface detector names, with its index.
pub(super) fn body_of<'a>(
    p: &str,
    d: &DetectorConfig,
    bodies: &'a [Body],
) -> Result<(u16, &'a Body), FieldError> {
    let f = format!("{p}.body");
    let name = required(&f, d.body.as_ref(), "surface detectors name a body")?;
    bodies
        .iter()
        .enumerate()
        .find(|(_, b)| &b.name == name)
        .map(|(i, b)| (i as u16, b))
        .ok_or_else(|| FieldError::new(f, format!("= '{name}': no such body")))
}

fn face_of(p: &str, d: &DetectorConfig, b: &Body) -> Result<Face, FieldError> {
    let f = format!("{p}.face");
    let face: Face = required(
        &f,
        d.face,
        "surface detectors name a face: top, bottom or side",
    )?
    .into();
    if face == Face::Side && matches!(b.shape, Shape::Slab { .. }) {
        return fail(f, "a slab has no side face");
    }
    Ok(face)
}

fn surface_map(p: &str, d: &DetectorConfig, bodies: &[Body]) -> Result<DetectorSpec, FieldError> {
    let (bi, b) = body_of(p, d, bodies)?;
    let face = face_of(p, d, b)?;
    if face == Face::Side {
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
    Ok(DetectorSpec::SurfaceMap {
        body: bi,
        face,
        nx,
        ny,
        x0: lo.x,
        x1: hi.x,
        y0: lo.y,
        y1: hi.y,
    })
}

/// A box_faces detector: the body must be a box; faces and map fields do not apply.
fn box_faces(p: &str, d: &DetectorConfig, bodies: &[Body]) -> Result<DetectorSpec, FieldError> {
    let (bi, b) = body_of(p, d, bodies)?;
    let Shape::Box { min, max } = b.shape else {
        return fail(
            format!("{p}.body"),
            format!(
                "= '{}': box_faces watches the six faces of a box; use surface_spectrum for this shape",
                b.name
            ),
        );
    };
    refuse_set_fields(
        p,
        &surface_fields(d),
        "does not apply to a box_faces detector (it watches every face)",
    )?;
    Ok(DetectorSpec::BoxFaces {
        body: bi,
        x0: min.x,
        x1: max.x,
        y0: min.y,
        y1: max.y,
    })
}

/// The surface and escape fields (face, map pixels, angle bins, hemisphere), with whether
/// each is written: detectors of a whole body refuse them.
pub(super) fn surface_fields(d: &DetectorConfig) -> [(&'static str, bool); 5] {
    [
        ("face", d.face.is_some()),
        ("nx", d.nx.is_some()),
        ("ny", d.ny.is_some()),
        ("bins", d.bins.is_some()),
        ("hemisphere", d.hemisphere.is_some()),
    ]
}

/// The number of steps of `step_deg` in `span_deg`, refused unless it divides the span.
fn steps(field: String, step_deg: f64, span_deg: f64, max_step: f64) -> Result<usize, FieldError> {
    let n = (span_deg / step_deg).round();
    if !(step_deg > 0.0 && step_deg <= max_step) || (n * step_deg - span_deg).abs() > 1e-9 {
        return fail(
            field,
            format!("= {step_deg}: must divide {span_deg} degrees into whole steps of at most {max_step}"),
        );
    }
    if n > 3600.0 {
        return fail(field, format!("= {step_deg}: at most 3600 steps"));
    }
    Ok(n as usize)
}

/// Most direction cells of a far field: each carries a figure (4 sums x 64 groups).
const MAX_FAR_FIELD_CELLS: usize = 20_000;

fn far_field(p: &str, d: &DetectorConfig) -> Result<DetectorSpec, FieldError> {
    let polar_step_deg = d.polar_step_deg.unwrap_or(5.0);
    let polar_steps = steps(format!("{p}.polar_step_deg"), polar_step_deg, 180.0, 90.0)?;
    let azimuth_steps = steps(
        format!("{p}.azimuth_step_deg"),
        d.azimuth_step_deg.unwrap_or(15.0),
        360.0,
        360.0,
    )?;
    if (polar_steps + 1) * azimuth_steps > MAX_FAR_FIELD_CELLS {
        return fail(
            format!("{p}.polar_step_deg"),
            format!(
                "= {polar_step_deg}: {} x {azimuth_steps} directions, more than \
                 {MAX_FAR_FIELD_CELLS}: use coarser steps",
                polar_steps + 1
            ),
        );
    }
    Ok(DetectorSpec::FarField {
        polar_steps,
        azimuth_steps,
        ies: d.ies.unwrap_or(false),
        ldt: d.ldt.unwrap_or(false),
    })
}

/// Refuse the far_field fields on other kinds, where they would be silently ignored.
fn far_field_fields_only_there(p: &str, d: &DetectorConfig) -> Result<(), FieldError> {
    let fields = [
        ("polar_step_deg", d.polar_step_deg.is_some()),
        ("azimuth_step_deg", d.azimuth_step_deg.is_some()),
        ("ies", d.ies.is_some()),
        ("ldt", d.ldt.is_some()),
    ];
    if d.kind == DetectorKind::FarField {
        return Ok(());
    }
    refuse_set_fields(p, &fields, "applies to far_field detectors only")
}

/// Refuse the first of `fields` (name, whether written) that is set, for `why`.
pub(super) fn refuse_set_fields(
    p: &str,
    fields: &[(&str, bool)],
    why: &str,
) -> Result<(), FieldError> {
    match fields.iter().find(|f| f.1) {
        Some((name, _)) => fail(format!("{p}.{name}"), why),
        None => Ok(()),
    }
}

fn detector(p: &str, d: &DetectorConfig, bodies: &[Body]) -> Result<DetectorSpec, FieldError> {
    far_field_fields_only_there(p, d)?;
    super::heat_map::heat_map_fields_only_there(p, d)?;
    Ok(match d.kind {
        DetectorKind::HeatMap => super::heat_map::heat_map(p, d, bodies)?,
        DetectorKind::FarField => far_field(p, d)?,
        DetectorKind::SurfaceMap => surface_map(p, d, bodies)?,
        DetectorKind::SurfaceSpectrum => {
            let (bi, b) = body_of(p, d, bodies)?;
            DetectorSpec::SurfaceSpectrum {
                body: bi,
                face: face_of(p, d, b)?,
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
        DetectorKind::BoxFaces => box_faces(p, d, bodies)?,
        DetectorKind::EscapeHemisphere => {
            let hemisphere = required(
                &format!("{p}.hemisphere"),
                d.hemisphere,
                "an escape_hemisphere detector names its hemisphere: up or down",
            )?;
            DetectorSpec::EscapeHemisphere {
                hemisphere: hemisphere.into(),
            }
        }
    })
}
