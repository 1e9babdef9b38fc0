//! Z-aligned convex bodies. A photon knows which body it is in (its region), so a shape
//! answers two questions: where a ray from inside leaves it, and where a ray from outside
//! enters it. Faces are named as the detectors see them: top (+z), bottom (-z), side.

use glam::DVec3;

/// A face of a z-aligned body, as the detectors and exit records name it (the runtime
/// counterpart of the config's `Face`, converted in the scene build).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    /// +z.
    Top,
    /// -z.
    Bottom,
    /// Any face whose normal lies in the xy plane.
    Side,
}

/// Distances below this (mm) count as "on the surface already": a ray leaving a face is not
/// re-hit by it.
pub const T_EPS_MM: f64 = 1e-10;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box {
        min: DVec3,
        max: DVec3,
    },
    Cylinder {
        cx: f64,
        cy: f64,
        radius: f64,
        z0: f64,
        z1: f64,
    },
    Slab {
        z0: f64,
        z1: f64,
    },
}

/// A boundary crossing: distance along the ray, the face, and its outward unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceHit {
    pub t: f64,
    pub face: Face,
    pub normal: DVec3,
}

#[inline(always)]
fn z_face(dz: f64) -> (Face, DVec3) {
    if dz > 0.0 {
        (Face::Top, DVec3::Z)
    } else {
        (Face::Bottom, DVec3::NEG_Z)
    }
}

/// Parametric interval of a ray inside `lo <= p + t d <= hi` along one axis, with the
/// faces at either end (entering, leaving). `None` if parallel and outside.
#[inline(always)]
fn axis_interval(p: f64, d: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    if d == 0.0 {
        return (p >= lo && p <= hi).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (a, b) = ((lo - p) / d, (hi - p) / d);
    Some(if a < b { (a, b) } else { (b, a) })
}

impl Shape {
    #[inline(always)]
    pub fn z_range(&self) -> (f64, f64) {
        match *self {
            Shape::Box { min, max } => (min.z, max.z),
            Shape::Cylinder { z0, z1, .. } | Shape::Slab { z0, z1 } => (z0, z1),
        }
    }

    /// Axis-aligned bounds (x and y infinite for a slab).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match *self {
            Shape::Box { min, max } => (min, max),
            Shape::Cylinder {
                cx,
                cy,
                radius,
                z0,
                z1,
            } => (
                DVec3::new(cx - radius, cy - radius, z0),
                DVec3::new(cx + radius, cy + radius, z1),
            ),
            Shape::Slab { z0, z1 } => (
                DVec3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, z0),
                DVec3::new(f64::INFINITY, f64::INFINITY, z1),
            ),
        }
    }

    /// Strictly inside (used to place sources; boundaries are tracked, not tested).
    pub fn contains(&self, p: DVec3) -> bool {
        let (z0, z1) = self.z_range();
        if !(p.z > z0 && p.z < z1) {
            return false;
        }
        match *self {
            Shape::Box { min, max } => p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y,
            Shape::Cylinder { cx, cy, radius, .. } => {
                (p.x - cx).powi(2) + (p.y - cy).powi(2) < radius * radius
            }
            Shape::Slab { .. } => true,
        }
    }

    /// Where a ray from inside leaves. Never negative: a point that rounding put just
    /// outside leaves at t = 0. Always inlined: returned through memory, the hit costs a
    /// store and a reload of its pieces on every segment.
    #[inline(always)]
    pub fn exit(&self, p: DVec3, d: DVec3) -> FaceHit {
        let (z0, z1) = self.z_range();
        let (face, normal) = z_face(d.z);
        let mut best = FaceHit {
            t: if d.z > 0.0 {
                (z1 - p.z) / d.z
            } else if d.z < 0.0 {
                (z0 - p.z) / d.z
            } else {
                f64::INFINITY
            },
            face,
            normal,
        };
        match *self {
            Shape::Box { min, max } => {
                for (axis, n) in [(0usize, DVec3::X), (1, DVec3::Y)] {
                    let (pa, da, lo, hi) = (p[axis], d[axis], min[axis], max[axis]);
                    let cand = if da > 0.0 {
                        Some(((hi - pa) / da, n))
                    } else if da < 0.0 {
                        Some(((lo - pa) / da, -n))
                    } else {
                        None
                    };
                    if let Some((t, n)) = cand {
                        if t < best.t {
                            best = FaceHit {
                                t,
                                face: Face::Side,
                                normal: n,
                            };
                        }
                    }
                }
            }
            Shape::Cylinder { cx, cy, radius, .. } => {
                let (ox, oy) = (p.x - cx, p.y - cy);
                let a = d.x * d.x + d.y * d.y;
                if a > 0.0 {
                    let b = ox * d.x + oy * d.y;
                    let c = ox * ox + oy * oy - radius * radius;
                    let disc = (b * b - a * c).max(0.0);
                    // the far root is the exit; written to avoid cancellation
                    let t = if b <= 0.0 {
                        (-b + disc.sqrt()) / a
                    } else {
                        let q = -b - disc.sqrt();
                        if q != 0.0 {
                            c / q
                        } else {
                            0.0
                        }
                    };
                    if t < best.t {
                        let hit = p + d * t;
                        let n = DVec3::new(hit.x - cx, hit.y - cy, 0.0).normalize_or(DVec3::X);
                        best = FaceHit {
                            t,
                            face: Face::Side,
                            normal: n,
                        };
                    }
                }
            }
            Shape::Slab { .. } => {}
        }
        best.t = best.t.max(0.0);
        best
    }

    /// Whether `q` lies inside by a margin that rounding cannot cross: then a ray from inside
    /// that ends at `q = p + d t` (as `p + d * t` rounds it) has not reached the exit, i.e.
    /// `t < self.exit(p, d).t` in floating point, and the caller may skip `exit`. The margins
    /// (1e-9 of the coordinates' scale, squared for the curved side) exceed by ~10^6 the
    /// rounding of both the end point and the exit distance (a few ulps of the scale); false
    /// for a non-finite `q`.
    #[inline(always)]
    pub fn surely_inside(&self, q: DVec3) -> bool {
        const MARGIN: f64 = 1e-9;
        let within = |v: f64, lo: f64, hi: f64| {
            let m = MARGIN * lo.abs().max(hi.abs());
            v > lo + m && v < hi - m
        };
        match *self {
            Shape::Box { min, max } => {
                within(q.z, min.z, max.z) && within(q.x, min.x, max.x) && within(q.y, min.y, max.y)
            }
            Shape::Cylinder {
                cx,
                cy,
                radius,
                z0,
                z1,
            } => {
                let (ox, oy) = (q.x - cx, q.y - cy);
                let scale = radius + cx.abs() + cy.abs();
                within(q.z, z0, z1) && ox * ox + oy * oy < radius * radius - MARGIN * scale * scale
            }
            Shape::Slab { z0, z1 } => within(q.z, z0, z1),
        }
    }

    /// Where a ray from outside enters, if it does.
    ///
    /// A slab's answer is inlined; a box's and a cylinder's are calls, so that the
    /// world's search over bodies (`next_boundary`) does not hoist their invariants (the
    /// direction's side normals) ahead of its loop, where a slab scene would pay for them.
    #[inline(always)]
    pub fn entry(&self, p: DVec3, d: DVec3) -> Option<FaceHit> {
        let (z0, z1) = self.z_range();
        let (near, far) = axis_interval(p.z, d.z, z0, z1)?;
        let (face, _) = z_face(-d.z);
        let normal = if d.z > 0.0 { DVec3::NEG_Z } else { DVec3::Z };
        let z_entry = (near, far, (face, normal));
        let (near, far, hit_face) = match *self {
            Shape::Box { min, max } => box_sides_entry(p, d, min, max, z_entry)?,
            Shape::Cylinder { cx, cy, radius, .. } => {
                cylinder_side_entry(p, d, cx, cy, radius, z_entry)?
            }
            Shape::Slab { .. } => z_entry,
        };
        if far <= T_EPS_MM || near >= far || near < -1e-9 {
            return None;
        }
        Some(FaceHit {
            t: near.max(0.0),
            face: hit_face.0,
            normal: hit_face.1,
        })
    }
}

/// The parametric interval of a ray inside a body along z, with the face it enters by:
/// `(near, far, (face, outward normal))`.
type EntryInterval = (f64, f64, (Face, DVec3));

/// A box's entry interval: `z` (along z) narrowed by its x and y sides.
#[inline(never)]
fn box_sides_entry(
    p: DVec3,
    d: DVec3,
    min: DVec3,
    max: DVec3,
    z: EntryInterval,
) -> Option<EntryInterval> {
    let (mut near, mut far, mut hit_face) = z;
    for (axis, n) in [(0usize, DVec3::X), (1, DVec3::Y)] {
        let (a, b) = axis_interval(p[axis], d[axis], min[axis], max[axis])?;
        if a > near {
            near = a;
            hit_face = (Face::Side, if d[axis] > 0.0 { -n } else { n });
        }
        far = far.min(b);
    }
    Some((near, far, hit_face))
}

/// A cylinder's entry interval: `z` (along z) narrowed by its curved side.
#[inline(never)]
fn cylinder_side_entry(
    p: DVec3,
    d: DVec3,
    cx: f64,
    cy: f64,
    radius: f64,
    z: EntryInterval,
) -> Option<EntryInterval> {
    let (mut near, mut far, mut hit_face) = z;
    let (ox, oy) = (p.x - cx, p.y - cy);
    let a = d.x * d.x + d.y * d.y;
    let c = ox * ox + oy * oy - radius * radius;
    if a == 0.0 {
        if c >= 0.0 {
            return None;
        }
    } else {
        let b = ox * d.x + oy * d.y;
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        let q = if b > 0.0 { -b - s } else { -b + s };
        let (mut r0, mut r1) = (q / a, if q != 0.0 { c / q } else { 0.0 });
        if r0 > r1 {
            std::mem::swap(&mut r0, &mut r1);
        }
        if r0 > near {
            near = r0;
            let h = p + d * r0;
            let n = DVec3::new(h.x - cx, h.y - cy, 0.0).normalize_or(DVec3::X);
            hit_face = (Face::Side, n);
        }
        far = far.min(r1);
    }
    Some((near, far, hit_face))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cyl() -> Shape {
        Shape::Cylinder {
            cx: 0.0,
            cy: 0.0,
            radius: 1.25,
            z0: 0.005,
            z1: 0.255,
        }
    }

    #[test]
    fn cylinder_entry_and_exit() {
        let s = cyl();
        let h = s.entry(DVec3::new(0.3, 0.2, 0.0), DVec3::Z).unwrap();
        assert!((h.t - 0.005).abs() < 1e-12);
        assert_eq!(h.face, Face::Bottom);
        assert_eq!(h.normal, DVec3::NEG_Z);
        let e = s.exit(DVec3::new(0.3, 0.2, 0.1), DVec3::Z);
        assert_eq!(e.face, Face::Top);
        assert!((e.t - 0.155).abs() < 1e-12);
        let e = s.exit(DVec3::new(0.0, 0.0, 0.1), DVec3::X);
        assert_eq!(e.face, Face::Side);
        assert!((e.t - 1.25).abs() < 1e-12);
        assert!((e.normal - DVec3::X).length() < 1e-12);
        // from the side, outside
        let h = s.entry(DVec3::new(-3.0, 0.0, 0.1), DVec3::X).unwrap();
        assert_eq!(h.face, Face::Side);
        assert!((h.t - 1.75).abs() < 1e-12);
        // misses above
        assert!(s.entry(DVec3::new(-3.0, 0.0, 0.3), DVec3::X).is_none());
        // a ray leaving the top face does not re-enter
        assert!(s.entry(DVec3::new(0.0, 0.0, 0.255), DVec3::Z).is_none());
    }

    #[test]
    fn surely_inside_implies_the_exit_is_further() {
        // rays from inside every shape (some on a face, some nearly grazing), free paths
        // around the exit distance: wherever the end point is surely inside, the rounded
        // exit distance exceeds the path, so `hop` may skip it
        let shapes = [
            cyl(),
            Shape::Cylinder {
                cx: 40.0,
                cy: -7.0,
                radius: 0.3,
                z0: -2.0,
                z1: 5.0,
            },
            Shape::Box {
                min: DVec3::new(-1.0, -0.5, 0.0),
                max: DVec3::new(1.0, 0.5, 0.2),
            },
            Shape::Slab { z0: 0.0, z1: 0.2 },
        ];
        let mut rng = crate::rng::BatchRng::from_seed(5);
        let mut u = || rng.uniform();
        for s in &shapes {
            let (lo, hi) = s.bounds();
            // a slab's x and y to a few mm
            let (lo, hi) = (lo.max(DVec3::splat(-3.0e3)), hi.min(DVec3::splat(3.0e3)));
            let (mut inside, mut tried) = (0, 0);
            while tried < 200_000 {
                let mut p = lo + (hi - lo) * DVec3::new(u(), u(), u());
                if tried % 7 == 0 {
                    p.z = if u() < 0.5 { lo.z } else { hi.z };
                }
                if !s.contains(p) && tried % 7 != 0 {
                    continue;
                }
                tried += 1;
                let mut d = DVec3::new(u() - 0.5, u() - 0.5, u() - 0.5);
                if tried % 5 == 0 {
                    d.z *= 1e-12;
                }
                let d = d.normalize();
                let exit = s.exit(p, d).t;
                let t = exit * (1.0 + 1e-6 * (u() - 0.9)) * if tried % 3 == 0 { u() } else { 1.0 };
                if s.surely_inside(p + d * t) {
                    inside += 1;
                    assert!(t < exit, "{s:?}: p {p}, d {d}, t {t} vs exit {exit}");
                }
            }
            assert!(inside > 30_000, "{s:?}: only {inside} inside");
        }
        assert!(!cyl().surely_inside(DVec3::new(f64::NAN, 0.0, 0.1)));
        assert!(!cyl().surely_inside(DVec3::new(0.0, 0.0, f64::INFINITY)));
    }

    #[test]
    fn box_and_slab() {
        let b = Shape::Box {
            min: DVec3::new(-1.0, -1.0, 0.0),
            max: DVec3::new(1.0, 1.0, 1.0),
        };
        let d = DVec3::new(1.0, 0.0, 0.2).normalize();
        let h = b.entry(DVec3::new(-2.0, 0.0, 0.1), d).unwrap();
        assert_eq!(h.face, Face::Side);
        assert_eq!(h.normal, DVec3::NEG_X);
        let e = b.exit(
            DVec3::new(0.0, 0.0, 0.5),
            DVec3::new(0.2, 0.0, 1.0).normalize(),
        );
        assert_eq!(e.face, Face::Top);
        let s = Shape::Slab { z0: 0.0, z1: 0.2 };
        assert!(s.entry(DVec3::new(5.0, 5.0, -1.0), DVec3::X).is_none());
        let h = s.entry(DVec3::new(5.0, 5.0, -1.0), DVec3::Z).unwrap();
        assert!((h.t - 1.0).abs() < 1e-12);
        assert!(s.contains(DVec3::new(1e6, 0.0, 0.1)));
    }
}
