//! The direction grid of a far_field detector: vertical angles 0, dθ, ..., 180 degrees from
//! +z and horizontal angles 0, dφ, ..., 360 - dφ degrees from +x towards +y, as a
//! goniophotometer samples them. Each grid angle owns the zone of directions nearest to it
//! (half a step either side; the poles own caps of half a step), so a cell's power over its
//! solid angle is the mean intensity about that angle, and the cells tile the sphere: their
//! fluxes add up to all escaping light. Detection, the layout and the report take their
//! geometry from here.

use glam::DVec3;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FarFieldGrid {
    /// Vertical steps from 0 to 180 degrees (vertical angles: `polar_steps + 1`).
    pub polar_steps: usize,
    /// Horizontal angles over the full circle.
    pub azimuth_steps: usize,
}

impl FarFieldGrid {
    pub fn vertical_angles(&self) -> usize {
        self.polar_steps + 1
    }

    pub fn cells(&self) -> usize {
        self.vertical_angles() * self.azimuth_steps
    }

    pub fn polar_step_deg(&self) -> f64 {
        180.0 / self.polar_steps as f64
    }

    pub fn azimuth_step_deg(&self) -> f64 {
        360.0 / self.azimuth_steps as f64
    }

    /// Vertical angle `j` (degrees from +z).
    pub fn vertical_deg(&self, j: usize) -> f64 {
        j as f64 * self.polar_step_deg()
    }

    /// Horizontal angle `k` (degrees from +x towards +y).
    pub fn horizontal_deg(&self, k: usize) -> f64 {
        k as f64 * self.azimuth_step_deg()
    }

    /// Cell index (vertical-major: `j * azimuth_steps + k`) of a unit direction.
    #[inline]
    pub fn cell_of(&self, dir: DVec3) -> usize {
        let theta_deg = dir.z.clamp(-1.0, 1.0).acos().to_degrees();
        let j = ((theta_deg / self.polar_step_deg() + 0.5).floor() as usize).min(self.polar_steps);
        let phi_deg = dir.y.atan2(dir.x).to_degrees().rem_euclid(360.0);
        let k = (phi_deg / self.azimuth_step_deg() + 0.5).floor() as usize % self.azimuth_steps;
        j * self.azimuth_steps + k
    }

    /// The polar zone of vertical angle `j`: (lower, upper) angle in radians.
    pub fn zone_rad(&self, j: usize) -> (f64, f64) {
        let half = 0.5 * self.polar_step_deg();
        let c = self.vertical_deg(j);
        (
            (c - half).max(0.0).to_radians(),
            (c + half).min(180.0).to_radians(),
        )
    }

    /// Solid angle of one cell at vertical angle `j` (sr).
    pub fn cell_solid_angle_sr(&self, j: usize) -> f64 {
        let (lo, hi) = self.zone_rad(j);
        (lo.cos() - hi.cos()) * 2.0 * PI / self.azimuth_steps as f64
    }
}

/// Figure name of cell (j, k) of far_field detector `det`.
pub fn cell_figure(det: &str, j: usize, k: usize) -> String {
    format!("{det}[{j},{k}]")
}

/// Figure name of the ring at vertical angle `j` (all horizontal angles) of `det`.
pub fn ring_figure(det: &str, j: usize) -> String {
    format!("{det}.ring[{j}]")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_tile_the_sphere_and_grid_directions_fall_in_their_cells() {
        let g = FarFieldGrid {
            polar_steps: 36,
            azimuth_steps: 24,
        };
        let total: f64 = (0..g.vertical_angles())
            .map(|j| g.cell_solid_angle_sr(j) * g.azimuth_steps as f64)
            .sum();
        assert!((total - 4.0 * PI).abs() < 1e-12, "{total}");
        for j in 0..g.vertical_angles() {
            for k in 0..g.azimuth_steps {
                let (t, p) = (
                    g.vertical_deg(j).to_radians(),
                    g.horizontal_deg(k).to_radians(),
                );
                let d = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
                let cell = g.cell_of(d);
                // at the poles every azimuth is the same direction: only j is defined
                if j == 0 || j == g.polar_steps {
                    assert_eq!(cell / g.azimuth_steps, j);
                } else {
                    assert_eq!(cell, j * g.azimuth_steps + k, "j {j} k {k}");
                }
            }
        }
        // just below 360 degrees of azimuth wraps to the 0 plane
        let d = DVec3::new(1.0, -1e-6, 0.0).normalize();
        assert_eq!(g.cell_of(d), 18 * 24);
    }
}
