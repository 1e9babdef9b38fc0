//! Scene objects as hecs entities: each has a `Name` and a role component. The build step
//! spawns them from the config and runs its cross-checks as queries over them (overlapping
//! bodies, surfaces inside bodies, sources inside bodies).

use crate::geometry::{Planar, Shape};
use glam::DVec3;

/// The user's name of a scene object, with its config section.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    pub section: &'static str,
    pub name: String,
}

impl Name {
    pub fn path(&self) -> String {
        format!("{}.{}", self.section, self.name)
    }
}

/// A body's shape and its index among bodies.
#[derive(Clone, Debug)]
pub struct BodyShape {
    pub index: u16,
    pub shape: Shape,
}

/// An opaque surface's plane and extent.
#[derive(Clone, Debug)]
pub struct SurfacePlane(pub Planar);

/// Where an emitter starts its photons.
#[derive(Clone, Debug)]
pub struct EmitterOrigin(pub DVec3);

fn overlap_1d(a0: f64, a1: f64, b0: f64, b1: f64) -> bool {
    a0.max(b0) < a1.min(b1)
}

/// Pairs of bodies whose bounds overlap with positive volume: the engine tracks one body at
/// a time, so it cannot trace nested or intersecting bodies.
pub fn overlapping_bodies(world: &hecs::World) -> Vec<(String, String)> {
    let bodies: Vec<(String, (DVec3, DVec3))> = world
        .query::<(&Name, &BodyShape)>()
        .iter()
        .map(|(n, b)| (n.path(), b.shape.bounds()))
        .collect();
    let mut out = Vec::new();
    for i in 0..bodies.len() {
        for j in i + 1..bodies.len() {
            let ((a0, a1), (b0, b1)) = (bodies[i].1, bodies[j].1);
            if (0..3).all(|ax| overlap_1d(a0[ax], a1[ax], b0[ax], b1[ax])) {
                out.push((bodies[i].0.clone(), bodies[j].0.clone()));
            }
        }
    }
    out.sort();
    out
}

/// Surfaces that cut through a body's interior (the engine traces reflectors in the world
/// medium only).
pub fn surfaces_inside_bodies(world: &hecs::World) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (sn, sp) in world.query::<(&Name, &SurfacePlane)>().iter() {
        let z = sp.0.z();
        let (lo, hi) = sp.0.xy_bounds();
        for (bn, b) in world.query::<(&Name, &BodyShape)>().iter() {
            let (b0, b1) = b.shape.bounds();
            if z > b0.z
                && z < b1.z
                && overlap_1d(lo[0], hi[0], b0.x, b1.x)
                && overlap_1d(lo[1], hi[1], b0.y, b1.y)
            {
                out.push((sn.path(), bn.path()));
            }
        }
    }
    out.sort();
    out
}

/// The body (index) an emitter starts inside, or None for the world. Errors if it sits on a
/// body's boundary, where the starting medium is ambiguous.
pub fn emitter_regions(world: &hecs::World) -> Result<Vec<(String, Option<u16>)>, String> {
    let mut out = Vec::new();
    for (n, o) in world.query::<(&Name, &EmitterOrigin)>().iter() {
        let mut region = None;
        for (bn, b) in world.query::<(&Name, &BodyShape)>().iter() {
            if b.shape.contains(o.0) {
                region = Some(b.index);
            } else {
                let (lo, hi) = b.shape.bounds();
                let on_face = (o.0.z == lo.z || o.0.z == hi.z) && {
                    // a point inside, also for a semi-infinite slab
                    let z = match (lo.z.is_finite(), hi.z.is_finite()) {
                        (true, true) => 0.5 * (lo.z + hi.z),
                        (true, false) => lo.z + 1.0,
                        _ => hi.z - 1.0,
                    };
                    let inner = DVec3::new(o.0.x, o.0.y, z);
                    b.shape.contains(inner)
                };
                if on_face {
                    return Err(format!(
                        "{}: starts on the boundary of {}; move it off the face",
                        n.path(),
                        bn.path()
                    ));
                }
            }
        }
        out.push((n.name.clone(), region));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_overlaps_and_surfaces_inside() {
        let mut w = hecs::World::new();
        let name = |n: &str| Name {
            section: "body",
            name: n.into(),
        };
        w.spawn((
            name("a"),
            BodyShape {
                index: 0,
                shape: Shape::Slab { z0: 0.0, z1: 1.0 },
            },
        ));
        w.spawn((
            name("b"),
            BodyShape {
                index: 1,
                shape: Shape::Cylinder {
                    cx: 0.0,
                    cy: 0.0,
                    radius: 1.0,
                    z0: 0.5,
                    z1: 2.0,
                },
            },
        ));
        w.spawn((
            name("c"),
            BodyShape {
                index: 2,
                shape: Shape::Cylinder {
                    cx: 0.0,
                    cy: 0.0,
                    radius: 1.0,
                    z0: 2.0,
                    z1: 3.0,
                },
            },
        ));
        let o = overlapping_bodies(&w);
        assert_eq!(o, vec![("body.a".to_string(), "body.b".to_string())]);
        w.spawn((
            Name {
                section: "surface",
                name: "s".into(),
            },
            SurfacePlane(Planar::Plane { z: 0.5 }),
        ));
        // inside the slab; on the cylinder's bottom face is not inside
        assert_eq!(
            surfaces_inside_bodies(&w),
            vec![("surface.s".to_string(), "body.a".to_string())]
        );
    }
}
