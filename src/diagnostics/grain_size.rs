//! Grains large against the body they fill. The transport model treats a suspension as a
//! continuum: exponential free paths with one mu_s and mu_a per bin (independent
//! scattering, docs/model.md, the medium), which needs many grains across the body's
//! thinnest dimension. When a grain is a sizeable fraction of it, a few grains span the
//! layer, their positions are not random at that scale (they cannot overlap the walls),
//! and the layer's transmission depends on the individual grains, not on the mean
//! coefficients. The rule used here is ten grains across: the grain diameter must be at
//! most a tenth of the body's smallest dimension.

use super::Warning;
use crate::geometry::Shape;
use crate::scene::{entities, Scene};

/// Largest grain diameter per smallest body dimension before the check warns.
pub const MAX_GRAIN_PER_BODY_SIZE: f64 = 0.1;

/// A body's smallest dimension, mm (a slab's thickness, which may be infinite).
pub fn smallest_dimension_mm(shape: &Shape) -> f64 {
    match *shape {
        Shape::Box { min, max } => (max - min).min_element(),
        Shape::Cylinder { radius, z0, z1, .. } => (2.0 * radius).min(z1 - z0),
        Shape::Slab { z0, z1 } => z1 - z0,
    }
}

pub fn check(scene: &Scene) -> Vec<Warning> {
    let mut w = Vec::new();
    for (name, facts) in entities::medium_facts(&scene.entities) {
        let Some(d_um) = facts.grains.as_ref().and_then(|g| g.diameter_um) else {
            continue;
        };
        let Some(body) = scene.bodies.iter().find(|b| b.name == name) else {
            continue;
        };
        let size_mm = smallest_dimension_mm(&body.shape);
        let d_mm = d_um * 1e-3;
        if d_mm > MAX_GRAIN_PER_BODY_SIZE * size_mm {
            w.push(Warning::new(
                "grain_size",
                format!(
                    "body '{name}': grain diameter {d_um} um is {:.2} of the body's smallest \
                     dimension {size_mm:.4} mm (> {MAX_GRAIN_PER_BODY_SIZE}): fewer than {:.0} \
                     grains span it, so the continuum model of independent scattering \
                     (mean mu_s, mu_a per bin) is doubtful",
                    d_mm / size_mm,
                    1.0 / MAX_GRAIN_PER_BODY_SIZE
                ),
                Some(format!(
                    "grains of at most {:.0} um, or measured coefficients for this layer \
                     ([body.{name}.scattering])",
                    MAX_GRAIN_PER_BODY_SIZE * size_mm * 1e3
                )),
            ));
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn smallest_dimensions() {
        let b = Shape::Box {
            min: DVec3::new(-1.0, -2.0, 0.0),
            max: DVec3::new(1.0, 2.0, 0.5),
        };
        assert_eq!(smallest_dimension_mm(&b), 0.5);
        let c = Shape::Cylinder {
            cx: 0.0,
            cy: 0.0,
            radius: 0.1,
            z0: 0.0,
            z1: 1.0,
        };
        assert_eq!(smallest_dimension_mm(&c), 0.2);
        let s = Shape::Slab {
            z0: 0.0,
            z1: f64::INFINITY,
        };
        assert_eq!(smallest_dimension_mm(&s), f64::INFINITY);
    }
}
