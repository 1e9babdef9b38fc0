//! Detection: bin one batch's exit records into its statistical blocks' tallies (maps, face
//! spectra, escape by angle, by hemisphere and by far-field direction (direct and diffuse
//! apart), built-in escaped/direct/emitted spectra) and figures (power and XYZ per detector
//! and central zone), heat maps from the heat deposits, and convert each block to the run's
//! fixed point (`BatchSums`). Records are taken photon by photon, in event order, so every
//! floating-point sum runs in one order whichever engine or thread traced the batch.
//!
//! Runs on the thread that traced the batch, in any batch order: all that is left for the
//! run tally is integer additions (`RunTally::add_batch`), made in batch order by the
//! collecting thread.

use crate::photon::heat::HeatDeposit;
use crate::photon::{ExitBatch, ExitKind};
use crate::scene::Scene;
use crate::tally::layout::{
    box_face_index, Hemisphere, BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT,
};
use crate::tally::{BatchSums, BatchTally, DetectorSpec, HeatGrid, COMPONENTS};

/// Bin a whole batch (its records ordered by `ExitBatch::order_by_photon`) block by block
/// into the scratch `block`, and convert each block into `sums` (emptied first: it then
/// holds exactly this batch).
pub fn detect(exits: &ExitBatch, scene: &Scene, block: &mut BatchTally, sums: &mut BatchSums) {
    assert_eq!(exits.order.len(), exits.len(), "records ordered by photon");
    let k = exits.block_photons;
    debug_assert_eq!(exits.first_photon % k, 0, "batches start on a block");
    assert_eq!(exits.heat.order.len(), exits.heat.len(), "deposits ordered");
    sums.reset(exits.batch_id, scene.fixed_scale());
    let heat_maps = heat_maps(scene, block.bins);
    let (mut next, mut next_heat) = (0, 0);
    for b in 0..exits.blocks() {
        let photons = b as u64 * k..((b as u64 + 1) * k).min(exits.photons);
        block.reset();
        block.block_id = (exits.first_photon + photons.start) / k;
        block.photons = photons.end - photons.start;
        while next < exits.len() && (exits.photon[exits.order[next] as usize] as u64) < photons.end
        {
            bin_record(exits, exits.order[next] as usize, scene, block);
            next += 1;
        }
        let heat = &exits.heat;
        while next_heat < heat.len() && (heat.in_order(next_heat).photon as u64) < photons.end {
            bin_heat(heat.in_order(next_heat), &heat_maps, block);
            next_heat += 1;
        }
        close_block(exits, b, photons, scene, block);
        sums.add_block(block);
    }
}

/// Bin exit record `r` of `exits` into `tally` (adds).
fn bin_record(exits: &ExitBatch, r: usize, scene: &Scene, tally: &mut BatchTally) {
    let row = exits.row(r);
    match exits.kind[r] {
        ExitKind::Escape => {
            tally.add(BLOCK_ESCAPED, row);
            if !exits.diffuse[r] {
                tally.add(BLOCK_ESCAPED_DIRECT, row);
            }
            for d in &scene.layout.detectors {
                match d.spec {
                    DetectorSpec::EscapeAngle { bins } => {
                        let theta = exits.dir[r].z.clamp(-1.0, 1.0).acos();
                        let b =
                            ((theta / std::f64::consts::PI * bins as f64) as usize).min(bins - 1);
                        tally.add(d.first_block + b, row);
                    }
                    DetectorSpec::EscapeHemisphere { hemisphere } => {
                        let up = exits.dir[r].z >= 0.0;
                        if up == (hemisphere == Hemisphere::Up) {
                            tally.add(d.first_block + exits.diffuse[r] as usize, row);
                        }
                    }
                    DetectorSpec::FarField { .. } => {
                        let grid = d.spec.far_field_grid().expect("a far field");
                        tally.add(d.first_block + grid.cell_of(exits.dir[r]), row);
                    }
                    _ => {}
                }
            }
        }
        ExitKind::Face { body, face } => {
            for d in &scene.layout.detectors {
                match d.spec {
                    DetectorSpec::SurfaceSpectrum { body: b, face: f }
                        if b == body && f == face =>
                    {
                        tally.add(d.first_block, row)
                    }
                    DetectorSpec::SurfaceMap {
                        body: b, face: f, ..
                    } if b == body && f == face => {
                        let grid = d.spec.map_grid().expect("a map");
                        let p = exits.pos[r];
                        tally.add(d.first_block + grid.pixel_of(p.x, p.y), row);
                    }
                    DetectorSpec::BoxFaces {
                        body: b,
                        x0,
                        x1,
                        y0,
                        y1,
                    } if b == body => {
                        let p = exits.pos[r];
                        let f = box_face_index(face, p.x, p.y, [x0, x1, y0, y1]);
                        tally.add(d.first_block + 2 * f + exits.diffuse[r] as usize, row);
                    }
                    _ => {}
                }
            }
        }
    }
}

/// A heat map as detection bins it: its body's region, its first cell and its grid.
type HeatSlot = (u16, usize, HeatGrid);

/// The scene's heat maps (none without one: nothing to allocate).
fn heat_maps(scene: &Scene, bins: usize) -> Vec<HeatSlot> {
    let maps = scene.layout.detectors.iter().filter_map(|d| match d.spec {
        DetectorSpec::HeatMap { body, grid } => Some((body + 1, d.first_block * bins, grid)),
        _ => None,
    });
    maps.collect()
}

/// Bin heat deposit `d` into the heat maps of its body: its voxel's cell and the map's
/// total (adds; a deposit beyond a map's radius is off that map).
#[inline]
fn bin_heat(d: &HeatDeposit, maps: &[HeatSlot], tally: &mut BatchTally) {
    for &(region, first, grid) in maps {
        if d.region != region {
            continue;
        }
        if let Some(v) = grid.voxel_of(d.pos) {
            tally.add_cell(first + v, d.heat_w);
            tally.add_cell(first + grid.total_cell(), d.heat_w);
        }
    }
}

/// Finish statistical block `b` of the batch (its `photons`, indices in the batch): the
/// photons' ledgers summed in photon order, its emitted spectrum, then the figures of every
/// touched tally block.
fn close_block(
    exits: &ExitBatch,
    b: usize,
    photons: std::ops::Range<u64>,
    scene: &Scene,
    tally: &mut BatchTally,
) {
    for l in &exits.ledgers[photons.start as usize..photons.end as usize] {
        tally.ledger += l;
    }
    let nb = exits.bins;
    tally.add(BLOCK_EMITTED, &exits.emitted[b * nb..(b + 1) * nb]);
    // figures: power and XYZ of each touched block, added to the figures holding it
    let cmf = &scene.cmf;
    let (touched, rows, figure_values) = tally.split_for_figures();
    for (row, &blk) in touched.iter().enumerate() {
        let members = &scene.figures.members[blk as usize];
        if members.is_empty() {
            continue;
        }
        let cells = &rows[row * nb..(row + 1) * nb];
        let mut v = [0.0; COMPONENTS];
        for k in 0..nb {
            let p = cells[k];
            v[0] += p;
            v[1] += p * cmf.xbar[k];
            v[2] += p * cmf.ybar[k];
            v[3] += p * cmf.zbar[k];
        }
        let photon_figures = &scene.figures.photon_equivalent;
        let mut v_photons = v;
        if members.iter().any(|&f| photon_figures[f as usize]) {
            let lambda_ref = scene.grid.hi_nm;
            v_photons[0] = (0..nb)
                .map(|k| cells[k] * (scene.lambda_nm[k] / lambda_ref))
                .sum();
        }
        for &f in members {
            let base = f as usize * COMPONENTS;
            let v = if photon_figures[f as usize] {
                &v_photons
            } else {
                &v
            };
            for c in 0..COMPONENTS {
                figure_values[base + c] += v[c];
            }
        }
    }
}
