//! Bodies in optical contact (docs/model.md, interfaces): found once at scene build, looked
//! up by the refraction stage. Each body keeps, per face that touches another body, the
//! face's outward normal and the neighbour; a photon leaving the body through that face at a
//! point the neighbour's face covers goes straight into the neighbour.

use super::{Body, OpaqueSurface};
use crate::geometry::contact::{face_covers, touching_faces};
use crate::geometry::Shape;
use crate::scene::field::{fail, FieldError};
use glam::DVec3;

/// A face of a body that touches body `neighbour`.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Outward unit normal of the body's face (an axis: the face is a plane).
    pub normal: DVec3,
    /// The neighbour's index among the bodies, and its shape.
    pub neighbour: u16,
    shape: Shape,
}

/// Every body's contacts, by body index; empty where no bodies touch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Contacts(Vec<Vec<Contact>>);

impl Contacts {
    /// The faces shared by any two of `bodies` (which do not overlap: the build refuses that).
    pub fn find(bodies: &[Body]) -> Self {
        let per_body = bodies
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let mut list = Vec::new();
                for (j, b) in bodies.iter().enumerate().filter(|(j, _)| *j != i) {
                    for normal in touching_faces(&a.shape, &b.shape) {
                        list.push(Contact {
                            normal,
                            neighbour: j as u16,
                            shape: b.shape.clone(),
                        });
                    }
                }
                list
            })
            .collect();
        Self(per_body)
    }

    /// Contacts of body `body`.
    pub fn of(&self, body: u16) -> &[Contact] {
        self.0.get(body as usize).map_or(&[], Vec::as_slice)
    }

    /// The body a photon enters when it leaves `body` at `p` through the face of outward
    /// `normal`, if a touching body's face covers `p`; `None`: it leaves into the world.
    #[inline]
    pub fn neighbour(&self, body: u16, normal: DVec3, p: DVec3) -> Option<u16> {
        self.of(body)
            .iter()
            .find(|c| c.normal == normal && face_covers(&c.shape, normal, p))
            .map(|c| c.neighbour)
    }

    /// Every touching pair once (lower index first), with the normal of the lower one's face.
    pub fn pairs(&self) -> Vec<(u16, u16, DVec3)> {
        let mut out = Vec::new();
        for (i, list) in self.0.iter().enumerate() {
            for c in list.iter().filter(|c| c.neighbour as usize > i) {
                out.push((i as u16, c.neighbour, c.normal));
            }
        }
        out
    }
}

/// Refuse an opaque surface lying on a face two bodies share: a photon crossing from one
/// body into the other never passes through the world, where surfaces are traced. Judged on
/// the footprints pairwise (the surface overlaps both bodies' sections), which can refuse a
/// surface that only comes near the shared area; move it off the plane then.
pub fn refuse_surfaces_on_shared_faces(
    bodies: &[Body],
    surfaces: &[OpaqueSurface],
    contacts: &Contacts,
) -> Result<(), FieldError> {
    for (a, b, normal) in contacts.pairs() {
        if normal.z == 0.0 {
            continue; // a side face is vertical; surfaces are horizontal
        }
        let (sa, sb) = (&bodies[a as usize].shape, &bodies[b as usize].shape);
        let (z0, z1) = sa.z_range();
        let plane_z = if normal.z > 0.0 { z1 } else { z0 };
        for s in surfaces {
            let f = s.planar.section();
            if s.planar.z() == plane_z && f.overlaps(&sa.section()) && f.overlaps(&sb.section()) {
                let (na, nb) = (&bodies[a as usize].name, &bodies[b as usize].name);
                return fail(
                    format!("surface.{}", s.name),
                    format!(
                        "lies at z = {plane_z} mm on the face body.{na} and body.{nb} share \
                         (optical contact): opaque surfaces must be in the surrounding medium"
                    ),
                );
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ReflectionKind;
    use crate::geometry::Planar;

    fn body(name: &str, shape: Shape) -> Body {
        Body {
            name: name.into(),
            shape,
        }
    }

    fn cyl(cx: f64, z0: f64, z1: f64) -> Shape {
        Shape::Cylinder {
            cx,
            cy: 0.0,
            radius: 1.0,
            z0,
            z1,
        }
    }

    #[test]
    fn neighbours_by_face_and_point() {
        let bodies = [
            body("base", Shape::Slab { z0: 0.0, z1: 0.5 }),
            body("left", cyl(-1.0, 0.5, 1.0)),
            body("right", cyl(1.0, 0.5, 1.0)),
            body("apart", cyl(5.0, 2.0, 3.0)),
        ];
        let c = Contacts::find(&bodies);
        assert_eq!(c.of(0).len(), 2);
        assert_eq!(c.of(3).len(), 0);
        let up = |x: f64| DVec3::new(x, 0.0, 0.5);
        assert_eq!(c.neighbour(0, DVec3::Z, up(-1.5)), Some(1));
        assert_eq!(c.neighbour(0, DVec3::Z, up(0.5)), Some(2));
        assert_eq!(c.neighbour(0, DVec3::Z, up(3.0)), None);
        // the bottom face of the slab touches nothing
        assert_eq!(
            c.neighbour(0, DVec3::NEG_Z, DVec3::new(0.5, 0.0, 0.0)),
            None
        );
        // the cylinders' bottoms lie wholly on the slab
        assert_eq!(c.neighbour(2, DVec3::NEG_Z, up(1.9)), Some(0));
        // a cylinder's curved side touches nothing
        assert_eq!(c.neighbour(1, DVec3::X, DVec3::new(0.0, 0.0, 0.7)), None);
        assert_eq!(c.pairs(), vec![(0, 1, DVec3::Z), (0, 2, DVec3::Z)]);
    }

    #[test]
    fn a_surface_on_a_shared_face_is_refused() {
        let bodies = [
            body("lower", Shape::Slab { z0: 0.0, z1: 0.5 }),
            body("upper", cyl(0.0, 0.5, 1.0)),
        ];
        let c = Contacts::find(&bodies);
        let surface = |x: f64, z: f64| OpaqueSurface {
            name: "mirror".into(),
            planar: Planar::Disc {
                centre: DVec3::new(x, 0.0, z),
                radius: 0.5,
            },
            reflectance: vec![1.0],
            reflection: ReflectionKind::Specular,
            priority: 0,
            bispectral: None,
            bispectral_back: None,
        };
        let e = refuse_surfaces_on_shared_faces(&bodies, &[surface(0.0, 0.5)], &c).unwrap_err();
        assert_eq!(e.field, "surface.mirror");
        assert!(
            e.message.contains("body.lower and body.upper share"),
            "{}",
            e.message
        );
        // on the slab's top beside the cylinder: a face of one body only, allowed
        refuse_surfaces_on_shared_faces(&bodies, &[surface(3.0, 0.5)], &c).unwrap();
        refuse_surfaces_on_shared_faces(&bodies, &[surface(0.0, 0.0)], &c).unwrap();
    }
}
