//! A heat map's outputs (docs/model.md, "Heat deposition"): the heat density per voxel,
//! W/mm^3, with its standard error; `NAME.csv`, the cross-section as `NAME.png` (r across,
//! z up, a colour bar in W/mm^3), and for summary.json the map's total, its fraction of the
//! ledger's heat term, and the peak density and where it lies.

use super::map_figures::{write_scalar_map_on_axes, Palette};
use crate::error::Error;
use crate::tally::layout::MapGrid;
use crate::tally::{DetectorSlot, HeatGrid, LedgerTerm, RunTally};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// Heat density per voxel, W/mm^3, with standard errors (voxel order of `HeatGrid`).
pub struct HeatDensity {
    pub grid: HeatGrid,
    pub w_per_mm3: Vec<f64>,
    pub w_per_mm3_std_error: Vec<f64>,
    /// The map's total heat, W.
    pub total_w: f64,
    pub total_w_std_error: f64,
}

/// The heat-map figures of summary.json.
#[derive(Clone, Debug, Serialize)]
pub struct HeatMapFigures {
    /// Heat deposited in the map, W (the sum over voxels of W/mm^3 times the voxel volume).
    pub total_heat_w: f64,
    pub total_heat_w_std_error: f64,
    /// The total over the ledger's heat term (all volume heat of the scene): 1 when the map
    /// covers every absorbing body; none (null) where the scene deposits no heat.
    pub fraction_of_ledger_heat: Option<f64>,
    pub peak_w_per_mm3: f64,
    pub peak_w_per_mm3_std_error: f64,
    /// The peak voxel's centre: radius from the axis and height, mm.
    pub peak_r_mm: f64,
    pub peak_z_mm: f64,
    /// Rings and layers, and their steps (mm).
    pub nr: usize,
    pub nz: usize,
    pub dr_mm: f64,
    pub dz_mm: f64,
}

/// The densities of heat map `slot` (none for other detectors).
pub fn heat_density(tally: &RunTally, slot: &DetectorSlot) -> Option<HeatDensity> {
    let grid = slot.spec.heat_grid()?;
    let first = slot.first_block * tally.bins;
    let (mut v, mut se) = (Vec::new(), Vec::new());
    for c in 0..grid.voxels() {
        let e = tally.cell(first + c);
        let vol = grid.volume_mm3(c);
        v.push(e.value / vol);
        se.push(e.std_error / vol);
    }
    let total = tally.cell(first + grid.total_cell());
    Some(HeatDensity {
        grid,
        w_per_mm3: v,
        w_per_mm3_std_error: se,
        total_w: total.value,
        total_w_std_error: total.std_error,
    })
}

impl HeatDensity {
    /// Sum over voxels of density times volume, W: the map's integral.
    pub fn integral_w(&self) -> f64 {
        (0..self.grid.voxels())
            .map(|c| self.w_per_mm3[c] * self.grid.volume_mm3(c))
            .sum()
    }

    /// The voxel of the highest density.
    pub fn peak_voxel(&self) -> usize {
        (0..self.grid.voxels())
            .max_by(|&a, &b| self.w_per_mm3[a].total_cmp(&self.w_per_mm3[b]))
            .unwrap_or(0)
    }

    pub fn figures(&self, tally: &RunTally) -> HeatMapFigures {
        let p = self.peak_voxel();
        let (r, z) = self.grid.centre_mm(p);
        let (dr, dz) = self.grid.pitch_mm();
        HeatMapFigures {
            total_heat_w: self.total_w,
            total_heat_w_std_error: self.total_w_std_error,
            fraction_of_ledger_heat: Some(tally.ledger_value(LedgerTerm::Heat))
                .filter(|&h| h > 0.0)
                .map(|h| self.total_w / h),
            peak_w_per_mm3: self.w_per_mm3[p],
            peak_w_per_mm3_std_error: self.w_per_mm3_std_error[p],
            peak_r_mm: r,
            peak_z_mm: z,
            nr: self.grid.nr,
            nz: self.grid.nz,
            dr_mm: dr,
            dz_mm: dz,
        }
    }

    /// `NAME.csv`: per voxel its centre and bounds (mm), volume (mm^3), heat density
    /// (W/mm^3) and its standard error (empty where one block cannot give it).
    pub fn write_csv(&self, path: &Path) -> Result<(), Error> {
        let mut s = String::from(
            "r_mm,z_mm,r_lo_mm,r_hi_mm,z_lo_mm,z_hi_mm,volume_mm3,heat_w_per_mm3,heat_w_per_mm3_se\n",
        );
        let (dr, dz) = self.grid.pitch_mm();
        for c in 0..self.grid.voxels() {
            let (r, z) = self.grid.centre_mm(c);
            let se = self.w_per_mm3_std_error[c];
            let _ = writeln!(
                s,
                "{r:.5},{z:.5},{:.5},{:.5},{:.5},{:.5},{:.6e},{:.6e},{}",
                r - 0.5 * dr,
                r + 0.5 * dr,
                z - 0.5 * dz,
                z + 0.5 * dz,
                self.grid.volume_mm3(c),
                self.w_per_mm3[c],
                if se.is_finite() {
                    format!("{se:.3e}")
                } else {
                    String::new()
                }
            );
        }
        crate::io::write_atomic(path, s.as_bytes())
    }

    /// `NAME.png`: the (r, z) cross-section in W/mm^3 (viridis, full range), the peak in
    /// the title.
    pub fn write_png(&self, name: &str, path: &Path) -> Result<(), Error> {
        let g = &self.grid;
        let grid = MapGrid {
            nx: g.nr,
            ny: g.nz,
            x0_mm: 0.0,
            x1_mm: g.r_max_mm,
            y0_mm: g.z0_mm,
            y1_mm: g.z1_mm,
        };
        let p = self.peak_voxel();
        let (r, z) = g.centre_mm(p);
        let title = format!(
            "{name}: heat deposited, total {:.4} W; peak {:.3e} W/mm^3 at r {r:.3}, z {z:.3} mm",
            self.total_w, self.w_per_mm3[p]
        );
        let values: Vec<Option<f64>> = self.w_per_mm3.iter().map(|&v| Some(v)).collect();
        write_scalar_map_on_axes(
            &grid,
            &values,
            (
                &title,
                "heat density (W/mm^3)",
                ("r from the axis (mm)", "z (mm)"),
            ),
            (Palette::Viridis, false),
            path,
        )
    }
}
