//! The built scene's objects as entities of one `hecs::World`, its single source of truth:
//! the world medium, bodies with their media, surfaces, sources and detectors, each with a
//! `Name` and the facts the diagnostics read. The build rooms spawn them, the cross-checks
//! are queries over them, and the flat tables the hot loop indexes (media by region,
//! bodies, surfaces, sources, detectors) are read out of the world by query (`Tables`).

use super::facts::{MediumFacts, SourceFacts};
use super::{Body, OpaqueSurface, Source, SourceShape};
use crate::medium::Medium;
use crate::tally::DetectorSpec;
use glam::DVec3;

/// The user's name of a scene object, with its config section.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub section: &'static str,
    pub name: String,
}

impl Name {
    pub fn new(section: &'static str, name: &str) -> Self {
        Self {
            section,
            name: name.to_string(),
        }
    }

    pub fn path(&self) -> String {
        format!("{}.{}", self.section, self.name)
    }
}

/// The region a medium fills: 0 the surrounding world, `i + 1` body `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Region(pub u16);

/// Position of a source or detector among its config section's entries (their order in
/// the tables and the tally layout).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Order(pub usize);

fn overlap_1d(a0: f64, a1: f64, b0: f64, b1: f64) -> bool {
    a0.max(b0) < a1.min(b1)
}

/// Bodies by region with their dotted names.
fn bodies(world: &hecs::World) -> Vec<(Region, String, Body)> {
    let mut out: Vec<_> = world
        .query::<(&Region, &Name, &Body)>()
        .iter()
        .map(|(r, n, b)| (*r, n.path(), b.clone()))
        .collect();
    out.sort_by_key(|b| b.0);
    out
}

/// Pairs of bodies whose bounds overlap with positive volume: the engine tracks one body at
/// a time, so it cannot trace nested or intersecting bodies.
pub fn overlapping_bodies(world: &hecs::World) -> Vec<(String, String)> {
    let bodies = bodies(world);
    let mut out = Vec::new();
    for (i, (_, na, a)) in bodies.iter().enumerate() {
        for (_, nb, b) in &bodies[i + 1..] {
            let ((a0, a1), (b0, b1)) = (a.shape.bounds(), b.shape.bounds());
            if (0..3).all(|ax| overlap_1d(a0[ax], a1[ax], b0[ax], b1[ax])) {
                out.push((na.clone(), nb.clone()));
            }
        }
    }
    out.sort();
    out
}

/// Surfaces that cut through a body's interior (the engine traces reflectors in the world
/// medium only).
pub fn surfaces_inside_bodies(world: &hecs::World) -> Vec<(String, String)> {
    let bodies = bodies(world);
    let mut out = Vec::new();
    for (sn, s) in world.query::<(&Name, &OpaqueSurface)>().iter() {
        let z = s.planar.z();
        let (lo, hi) = s.planar.xy_bounds();
        for (_, bn, b) in &bodies {
            let (b0, b1) = b.shape.bounds();
            if z > b0.z
                && z < b1.z
                && overlap_1d(lo[0], hi[0], b0.x, b1.x)
                && overlap_1d(lo[1], hi[1], b0.y, b1.y)
            {
                out.push((sn.path(), bn.clone()));
            }
        }
    }
    out.sort();
    out
}

fn origin(shape: &SourceShape) -> DVec3 {
    match *shape {
        SourceShape::Rectangle { centre, .. } | SourceShape::Collimated { centre, .. } => centre,
        SourceShape::Pencil { origin, .. } | SourceShape::Point { origin } => origin,
    }
}

/// The body (index) a point lies inside, or None for the world. Errors if it sits on a
/// body's boundary, where the starting medium is ambiguous.
fn region_of(p: DVec3, bodies: &[(Region, String, Body)]) -> Result<Option<u16>, String> {
    let mut region = None;
    for (r, bn, b) in bodies {
        if b.shape.contains(p) {
            region = Some(r.0 - 1);
            continue;
        }
        let (lo, hi) = b.shape.bounds();
        let on_face = (p.z == lo.z || p.z == hi.z) && {
            // a point inside, also for a semi-infinite slab
            let z = match (lo.z.is_finite(), hi.z.is_finite()) {
                (true, true) => 0.5 * (lo.z + hi.z),
                (true, false) => lo.z + 1.0,
                _ => hi.z - 1.0,
            };
            b.shape.contains(DVec3::new(p.x, p.y, z))
        };
        if on_face {
            return Err(format!(
                "starts on the boundary of {bn}; move it off the face"
            ));
        }
    }
    Ok(region)
}

/// Set each source's starting region from the bodies it starts in (in config order; the
/// first source on a boundary is refused with its dotted name).
pub fn place_sources(world: &mut hecs::World) -> Result<(), String> {
    let bodies = bodies(world);
    let mut sources: Vec<_> = world
        .query_mut::<(&Order, &Name, &mut Source)>()
        .into_iter()
        .collect();
    sources.sort_by_key(|(o, _, _)| **o);
    for (_, name, source) in sources {
        let body = region_of(origin(&source.shape), &bodies)
            .map_err(|e| format!("{}: {e}", name.path()))?;
        source.region = body.map_or(0, |b| b + 1);
    }
    Ok(())
}

/// The flat tables the tracing stages index, read out of the world.
pub struct Tables {
    /// Media by region.
    pub media: Vec<Medium>,
    pub bodies: Vec<Body>,
    /// Sorted by descending priority, then name (the first hit among coplanar surfaces wins).
    pub surfaces: Vec<OpaqueSurface>,
    /// In config order.
    pub sources: Vec<Source>,
}

impl Tables {
    pub fn from_world(world: &hecs::World) -> Self {
        let mut media: Vec<(Region, Medium)> = world
            .query::<(&Region, &Medium)>()
            .iter()
            .map(|(r, m)| (*r, m.clone()))
            .collect();
        media.sort_by_key(|m| m.0);
        let mut surfaces: Vec<OpaqueSurface> =
            world.query::<&OpaqueSurface>().iter().cloned().collect();
        surfaces.sort_by(|a, b| b.priority.cmp(&a.priority).then(a.name.cmp(&b.name)));
        Self {
            media: media.into_iter().map(|m| m.1).collect(),
            bodies: bodies(world).into_iter().map(|b| b.2).collect(),
            surfaces,
            sources: sources(world),
        }
    }
}

fn sources(world: &hecs::World) -> Vec<Source> {
    let mut s: Vec<(Order, Source)> = world
        .query::<(&Order, &Source)>()
        .iter()
        .map(|(o, s)| (*o, s.clone()))
        .collect();
    s.sort_by_key(|s| s.0);
    s.into_iter().map(|s| s.1).collect()
}

/// Detectors in config order, as the tally layout takes them.
pub fn detector_specs(world: &hecs::World) -> Vec<(String, DetectorSpec)> {
    let mut d: Vec<(Order, String, DetectorSpec)> = world
        .query::<(&Order, &Name, &DetectorSpec)>()
        .iter()
        .map(|(o, n, d)| (*o, n.name.clone(), d.clone()))
        .collect();
    d.sort_by_key(|d| d.0);
    d.into_iter().map(|d| (d.1, d.2)).collect()
}

/// Bodies' medium facts by region, with the bodies' names.
pub fn medium_facts(world: &hecs::World) -> Vec<(String, MediumFacts)> {
    let mut f: Vec<(Region, String, MediumFacts)> = world
        .query::<(&Region, &Name, &MediumFacts)>()
        .iter()
        .map(|(r, n, f)| (*r, n.name.clone(), f.clone()))
        .collect();
    f.sort_by_key(|f| f.0);
    f.into_iter().map(|f| (f.1, f.2)).collect()
}

/// Sources' facts in config order, with the sources' names.
pub fn source_facts(world: &hecs::World) -> Vec<(String, SourceFacts)> {
    let mut f: Vec<(Order, String, SourceFacts)> = world
        .query::<(&Order, &Name, &SourceFacts)>()
        .iter()
        .map(|(o, n, f)| (*o, n.name.clone(), f.clone()))
        .collect();
    f.sort_by_key(|f| f.0);
    f.into_iter().map(|f| (f.1, f.2)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ReflectionKind;
    use crate::geometry::{Planar, Shape};

    fn body(w: &mut hecs::World, i: u16, name: &str, shape: Shape) {
        let b = Body {
            name: name.into(),
            shape,
        };
        w.spawn((Region(i + 1), Name::new("body", name), b));
    }

    fn cylinder(z0: f64, z1: f64) -> Shape {
        Shape::Cylinder {
            cx: 0.0,
            cy: 0.0,
            radius: 1.0,
            z0,
            z1,
        }
    }

    #[test]
    fn finds_overlaps_surfaces_inside_and_source_regions() {
        let mut w = hecs::World::new();
        body(&mut w, 0, "a", Shape::Slab { z0: 0.0, z1: 1.0 });
        body(&mut w, 1, "b", cylinder(0.5, 2.0));
        body(&mut w, 2, "c", cylinder(2.0, 3.0));
        let o = overlapping_bodies(&w);
        assert_eq!(o, vec![("body.a".to_string(), "body.b".to_string())]);
        let surface = OpaqueSurface {
            name: "s".into(),
            planar: Planar::Plane { z: 0.5 },
            reflectance: vec![],
            reflection: ReflectionKind::Specular,
            priority: 0,
            bispectral: None,
            bispectral_back: None,
        };
        w.spawn((Name::new("surface", "s"), surface));
        // inside the slab; on the cylinder's bottom face is not inside
        assert_eq!(
            surfaces_inside_bodies(&w),
            vec![("surface.s".to_string(), "body.a".to_string())]
        );
        let source = |z: f64| Source {
            name: "p".into(),
            shape: SourceShape::Point {
                origin: DVec3::new(0.0, 0.0, z),
            },
            power_w: 1.0,
            spectrum: vec![],
            spectrum_cdf: vec![],
            region: 0,
        };
        let e = w.spawn((Order(0), Name::new("source", "p"), source(2.5)));
        place_sources(&mut w).unwrap();
        assert_eq!(w.get::<&Source>(e).unwrap().region, 3);
        *w.get::<&mut Source>(e).unwrap() = source(3.0);
        let err = place_sources(&mut w).unwrap_err();
        assert_eq!(
            err,
            "source.p: starts on the boundary of body.c; move it off the face"
        );
    }
}
