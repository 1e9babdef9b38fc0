//! The voxels of a heat map: an (r, z) grid about a vertical axis, each voxel a ring of
//! `nr` equal radial steps out to `r_max_mm` times one of `nz` equal depth steps over
//! [z0, z1] mm (docs/model.md, "Heat deposition"). The azimuth is averaged: the rings of
//! a cylinder's cap (or a slab) lie wholly inside the body, so each voxel's volume is the
//! exact annulus pi (r1^2 - r0^2) dz.
//!
//! Its cells are packed, one per voxel, in voxel order (ring-major: v = iz * nr + ir), and
//! one last cell holds the map's total, so its standard error comes from the same moments.
//! They fill `cells().div_ceil(bins)` tally blocks; the cells past the last are unused.

use glam::DVec3;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HeatGrid {
    pub nr: usize,
    pub nz: usize,
    /// The axis (x, y), mm.
    pub axis_mm: [f64; 2],
    pub r_max_mm: f64,
    pub z0_mm: f64,
    pub z1_mm: f64,
}

impl HeatGrid {
    pub fn voxels(&self) -> usize {
        self.nr * self.nz
    }

    /// Cells the map takes: a voxel each and its total.
    pub fn cells(&self) -> usize {
        self.voxels() + 1
    }

    /// The cell (offset from the map's first) holding the total.
    pub fn total_cell(&self) -> usize {
        self.voxels()
    }

    /// Tally blocks of `bins` cells the map fills.
    pub fn blocks(&self, bins: usize) -> usize {
        self.cells().div_ceil(bins)
    }

    /// Ring and depth steps (mm).
    pub fn pitch_mm(&self) -> (f64, f64) {
        (
            self.r_max_mm / self.nr as f64,
            (self.z1_mm - self.z0_mm) / self.nz as f64,
        )
    }

    /// The voxel holding `p`, none beyond `r_max_mm`; a depth on or past a face goes to
    /// the face's layer (a collision lies inside its body up to rounding).
    #[inline]
    pub fn voxel_of(&self, p: DVec3) -> Option<usize> {
        let (dx, dy) = (p.x - self.axis_mm[0], p.y - self.axis_mm[1]);
        // no hypot: a cap's radius is far from overflow, and this runs per deposit
        let r = (dx * dx + dy * dy).sqrt();
        if r > self.r_max_mm {
            return None;
        }
        let (dr, dz) = self.pitch_mm();
        let ir = ((r / dr) as usize).min(self.nr - 1);
        let iz = (((p.z - self.z0_mm) / dz).floor().max(0.0) as usize).min(self.nz - 1);
        Some(iz * self.nr + ir)
    }

    /// Centre (r, z) mm of voxel `v`: the ring's mid radius and the layer's mid depth.
    pub fn centre_mm(&self, v: usize) -> (f64, f64) {
        let (ir, iz) = (v % self.nr, v / self.nr);
        let (dr, dz) = self.pitch_mm();
        ((ir as f64 + 0.5) * dr, self.z0_mm + (iz as f64 + 0.5) * dz)
    }

    /// Volume of voxel `v` (mm^3): its annulus times its depth step.
    pub fn volume_mm3(&self, v: usize) -> f64 {
        let ir = v % self.nr;
        let (dr, dz) = self.pitch_mm();
        let (r0, r1) = (ir as f64 * dr, (ir + 1) as f64 * dr);
        std::f64::consts::PI * (r1 * r1 - r0 * r0) * dz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> HeatGrid {
        HeatGrid {
            nr: 5,
            nz: 4,
            axis_mm: [0.3, -0.2],
            r_max_mm: 1.25,
            z0_mm: 0.005,
            z1_mm: 0.255,
        }
    }

    #[test]
    fn voxel_centres_map_back_to_their_voxels() {
        let g = grid();
        for v in 0..g.voxels() {
            let (r, z) = g.centre_mm(v);
            // any azimuth
            for phi in [0.0f64, 1.0, 2.5, 4.0] {
                let p = DVec3::new(
                    g.axis_mm[0] + r * phi.cos(),
                    g.axis_mm[1] + r * phi.sin(),
                    z,
                );
                assert_eq!(g.voxel_of(p), Some(v));
            }
        }
        // the faces clamp to their layers; beyond the outer radius is off the map
        assert_eq!(g.voxel_of(DVec3::new(0.3, -0.2, 0.005)), Some(0));
        assert_eq!(g.voxel_of(DVec3::new(0.3 + 1.25, -0.2, 0.255)), Some(19));
        assert_eq!(g.voxel_of(DVec3::new(0.3 + 1.26, -0.2, 0.1)), None);
    }

    #[test]
    fn voxel_volumes_add_up_to_the_cylinder() {
        let g = grid();
        let total: f64 = (0..g.voxels()).map(|v| g.volume_mm3(v)).sum();
        let want = std::f64::consts::PI * 1.25 * 1.25 * 0.25;
        assert!((total - want).abs() < 1e-14 * want, "{total} vs {want}");
        // 21 cells (20 voxels and the total) in blocks of 8 bins: 3 blocks
        assert_eq!((g.cells(), g.blocks(8), g.total_cell()), (21, 3, 20));
    }
}
