//! Planar opaque surfaces (die, housing): a rectangle, a disc or a whole plane at z = const.

use glam::DVec3;

#[derive(Clone, Debug, PartialEq)]
pub enum Planar {
    Rectangle { centre: DVec3, half: [f64; 2] },
    Disc { centre: DVec3, radius: f64 },
    Plane { z: f64 },
}

impl Planar {
    #[inline]
    pub fn z(&self) -> f64 {
        match *self {
            Planar::Rectangle { centre, .. } | Planar::Disc { centre, .. } => centre.z,
            Planar::Plane { z } => z,
        }
    }

    /// Distance along the ray to the surface, if it is hit ahead.
    #[inline]
    pub fn hit(&self, p: DVec3, d: DVec3) -> Option<f64> {
        if d.z == 0.0 {
            return None;
        }
        let t = (self.z() - p.z) / d.z;
        if !(t > super::shape::T_EPS_MM) {
            return None;
        }
        let h = p + d * t;
        let inside = match *self {
            Planar::Rectangle { centre, half } => {
                (h.x - centre.x).abs() <= half[0] && (h.y - centre.y).abs() <= half[1]
            }
            Planar::Disc { centre, radius } => {
                (h.x - centre.x).powi(2) + (h.y - centre.y).powi(2) <= radius * radius
            }
            Planar::Plane { .. } => true,
        };
        inside.then_some(t)
    }

    /// Lateral bounds (for overlap checks).
    pub fn xy_bounds(&self) -> ([f64; 2], [f64; 2]) {
        match *self {
            Planar::Rectangle { centre, half } => (
                [centre.x - half[0], centre.y - half[1]],
                [centre.x + half[0], centre.y + half[1]],
            ),
            Planar::Disc { centre, radius } => (
                [centre.x - radius, centre.y - radius],
                [centre.x + radius, centre.y + radius],
            ),
            Planar::Plane { .. } => ([f64::NEG_INFINITY; 2], [f64::INFINITY; 2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_only_and_ahead_only() {
        let r = Planar::Rectangle {
            centre: DVec3::ZERO,
            half: [0.5, 0.5],
        };
        let p = DVec3::new(0.2, 0.2, 1.0);
        assert!((r.hit(p, DVec3::NEG_Z).unwrap() - 1.0).abs() < 1e-12);
        assert!(r.hit(p, DVec3::Z).is_none());
        assert!(r.hit(DVec3::new(0.7, 0.0, 1.0), DVec3::NEG_Z).is_none());
        // a ray leaving the surface is not re-hit
        assert!(r.hit(DVec3::new(0.0, 0.0, 0.0), DVec3::Z).is_none());
        let d = Planar::Disc {
            centre: DVec3::ZERO,
            radius: 2.0,
        };
        assert!(d.hit(DVec3::new(1.9, 0.0, 1.0), DVec3::NEG_Z).is_some());
    }
}
