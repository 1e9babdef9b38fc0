//! Faces of two bodies that coincide over an area (optical contact, docs/model.md,
//! interfaces). Bodies are z-aligned and convex, so two of them can share only plane faces:
//! a z face of one on the opposite z face of the other (any shapes whose cross-sections
//! overlap), or a side face of a box on the opposite side face of another box. A cylinder's
//! curved side meets another body along a line at most, which has no area. Faces coincide
//! when their planes are the same number: touching is exact, not within a tolerance.

use super::{Planar, Shape};
use glam::DVec3;

/// A body's cross-section in x-y (the same at every z for these shapes), or an opaque
/// surface's footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Section {
    Rect {
        lo: [f64; 2],
        hi: [f64; 2],
    },
    Disc {
        centre: [f64; 2],
        radius: f64,
    },
    /// The whole plane (a slab).
    All,
}

/// Open intervals overlap over a positive length.
fn overlap_1d(a0: f64, a1: f64, b0: f64, b1: f64) -> bool {
    a0.max(b0) < a1.min(b1)
}

impl Section {
    /// The closed section contains (x, y).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Section::Rect { lo, hi } => x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1],
            Section::Disc { centre, radius } => {
                (x - centre[0]).powi(2) + (y - centre[1]).powi(2) <= radius * radius
            }
            Section::All => true,
        }
    }

    /// The two sections overlap over a positive area.
    pub fn overlaps(&self, o: &Section) -> bool {
        match (*self, *o) {
            (Section::All, _) | (_, Section::All) => true,
            (Section::Rect { lo: a0, hi: a1 }, Section::Rect { lo: b0, hi: b1 }) => {
                overlap_1d(a0[0], a1[0], b0[0], b1[0]) && overlap_1d(a0[1], a1[1], b0[1], b1[1])
            }
            (
                Section::Disc {
                    centre: a,
                    radius: ra,
                },
                Section::Disc {
                    centre: b,
                    radius: rb,
                },
            ) => (a[0] - b[0]).hypot(a[1] - b[1]) < ra + rb,
            (Section::Rect { lo, hi }, Section::Disc { centre, radius })
            | (Section::Disc { centre, radius }, Section::Rect { lo, hi }) => {
                // the rectangle's nearest point to the centre is strictly inside the disc
                let dx = (lo[0] - centre[0]).max(0.0).max(centre[0] - hi[0]);
                let dy = (lo[1] - centre[1]).max(0.0).max(centre[1] - hi[1]);
                dx.hypot(dy) < radius
            }
        }
    }
}

impl Shape {
    /// The cross-section in x-y.
    pub fn section(&self) -> Section {
        match *self {
            Shape::Box { min, max } => Section::Rect {
                lo: [min.x, min.y],
                hi: [max.x, max.y],
            },
            Shape::Cylinder { cx, cy, radius, .. } => Section::Disc {
                centre: [cx, cy],
                radius,
            },
            Shape::Slab { .. } => Section::All,
        }
    }
}

impl Planar {
    /// The surface's footprint in x-y.
    pub fn section(&self) -> Section {
        match *self {
            Planar::Rectangle { centre, half } => Section::Rect {
                lo: [centre.x - half[0], centre.y - half[1]],
                hi: [centre.x + half[0], centre.y + half[1]],
            },
            Planar::Disc { centre, radius } => Section::Disc {
                centre: [centre.x, centre.y],
                radius,
            },
            Planar::Plane { .. } => Section::All,
        }
    }
}

/// The outward normals of the faces of `a` that coincide with a face of `b` over a positive
/// area (at most one per face, since both are convex).
pub fn touching_faces(a: &Shape, b: &Shape) -> Vec<DVec3> {
    let mut out = Vec::new();
    let ((a0, a1), (b0, b1)) = (a.z_range(), b.z_range());
    if a.section().overlaps(&b.section()) {
        if a1.is_finite() && a1 == b0 {
            out.push(DVec3::Z);
        }
        if a0.is_finite() && a0 == b1 {
            out.push(DVec3::NEG_Z);
        }
    }
    if let (Shape::Box { min: p0, max: p1 }, Shape::Box { min: q0, max: q1 }) = (a, b) {
        for (axis, n) in [(0usize, DVec3::X), (1, DVec3::Y)] {
            let other = 1 - axis;
            let across = overlap_1d(p0[other], p1[other], q0[other], q1[other])
                && overlap_1d(p0.z, p1.z, q0.z, q1.z);
            if across && p1[axis] == q0[axis] {
                out.push(n);
            }
            if across && p0[axis] == q1[axis] {
                out.push(-n);
            }
        }
    }
    out
}

/// Whether the face of `b` opposite to a face of outward normal `normal` (one that
/// `touching_faces` found) covers the point `p` of that plane. The closed face: a point on
/// its rim counts as inside (a set of measure zero either way).
#[inline]
pub fn face_covers(b: &Shape, normal: DVec3, p: DVec3) -> bool {
    if normal.z != 0.0 {
        return b.section().contains(p.x, p.y);
    }
    let (lo, hi) = b.bounds();
    // a box's side face: the coordinates across it, the lateral one and z
    let across = if normal.x != 0.0 { 1 } else { 0 };
    p[across] >= lo[across] && p[across] <= hi[across] && p.z >= lo.z && p.z <= hi.z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(x0: f64, y0: f64, z0: f64, x1: f64, y1: f64, z1: f64) -> Shape {
        Shape::Box {
            min: DVec3::new(x0, y0, z0),
            max: DVec3::new(x1, y1, z1),
        }
    }

    fn cyl(cx: f64, radius: f64, z0: f64, z1: f64) -> Shape {
        Shape::Cylinder {
            cx,
            cy: 0.0,
            radius,
            z0,
            z1,
        }
    }

    #[test]
    fn stacked_faces_touch_where_the_sections_overlap() {
        let lower = Shape::Slab { z0: 0.0, z1: 0.5 };
        let upper = Shape::Slab { z0: 0.5, z1: 1.0 };
        assert_eq!(touching_faces(&lower, &upper), vec![DVec3::Z]);
        assert_eq!(touching_faces(&upper, &lower), vec![DVec3::NEG_Z]);
        // a gap, however small, is not contact
        let above = Shape::Slab {
            z0: 0.5 + 1e-12,
            z1: 1.0,
        };
        assert!(touching_faces(&lower, &above).is_empty());
        // a cylinder standing on a box: contact; beside it (sections only touching): none
        let b = boxed(-1.0, -1.0, 0.0, 1.0, 1.0, 0.5);
        assert_eq!(touching_faces(&b, &cyl(1.5, 0.6, 0.5, 1.0)), vec![DVec3::Z]);
        assert!(touching_faces(&b, &cyl(1.6, 0.6, 0.5, 1.0)).is_empty());
        // discs touching at one point have no common area
        assert!(touching_faces(&cyl(0.0, 1.0, 0.0, 0.5), &cyl(2.0, 1.0, 0.5, 1.0)).is_empty());
        assert_eq!(
            touching_faces(&cyl(0.0, 1.0, 0.0, 0.5), &cyl(1.9, 1.0, 0.5, 1.0)),
            vec![DVec3::Z]
        );
        // a semi-infinite slab has no face at infinity
        let deep = Shape::Slab {
            z0: f64::NEG_INFINITY,
            z1: 0.0,
        };
        assert_eq!(touching_faces(&deep, &lower), vec![DVec3::Z]);
    }

    #[test]
    fn box_sides_touch_over_an_area_only() {
        let a = boxed(0.0, 0.0, 0.0, 1.0, 1.0, 1.0);
        let right = boxed(1.0, 0.5, 0.5, 2.0, 2.0, 2.0);
        assert_eq!(touching_faces(&a, &right), vec![DVec3::X]);
        assert_eq!(touching_faces(&right, &a), vec![DVec3::NEG_X]);
        let front = boxed(0.2, -1.0, 0.0, 0.8, 0.0, 1.0);
        assert_eq!(touching_faces(&a, &front), vec![DVec3::NEG_Y]);
        // along an edge only
        assert!(touching_faces(&a, &boxed(1.0, 1.0, 0.0, 2.0, 2.0, 1.0)).is_empty());
        // side by side but one above the other's height
        assert!(touching_faces(&a, &boxed(1.0, 0.0, 1.0, 2.0, 1.0, 2.0)).is_empty());
        // a cylinder's side meets a box along a line
        assert!(touching_faces(&a, &cyl(1.5, 0.5, 0.0, 1.0)).is_empty());
    }

    #[test]
    fn a_face_covers_the_points_of_its_area() {
        let c = cyl(0.0, 1.0, 0.5, 1.0);
        assert!(face_covers(&c, DVec3::Z, DVec3::new(0.6, 0.7, 0.5)));
        assert!(!face_covers(&c, DVec3::Z, DVec3::new(0.8, 0.7, 0.5)));
        let right = boxed(1.0, 0.5, 0.5, 2.0, 2.0, 2.0);
        assert!(face_covers(&right, DVec3::X, DVec3::new(1.0, 0.7, 0.9)));
        assert!(!face_covers(&right, DVec3::X, DVec3::new(1.0, 0.4, 0.9)));
        assert!(!face_covers(&right, DVec3::X, DVec3::new(1.0, 0.7, 0.4)));
        let front = boxed(0.2, -1.0, 0.0, 0.8, 0.0, 1.0);
        assert!(face_covers(&front, DVec3::NEG_Y, DVec3::new(0.5, 0.0, 0.5)));
        assert!(!face_covers(
            &front,
            DVec3::NEG_Y,
            DVec3::new(0.9, 0.0, 0.5)
        ));
        let s = Section::Rect {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
        };
        let d = Section::Disc {
            centre: [1.5, 1.5],
            radius: 0.75,
        };
        // nearest corner at 0.707 from the centre
        assert!(s.overlaps(&d) && d.overlaps(&s));
        let far = Section::Disc {
            centre: [1.5, 1.5],
            radius: 0.7,
        };
        assert!(!s.overlaps(&far));
    }
}
