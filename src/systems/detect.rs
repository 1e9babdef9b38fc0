//! Detection: bin one batch's exit records into its batch tally (maps, face spectra,
//! escape by angle and by hemisphere (direct and diffuse apart), built-in escaped/direct/emitted spectra) and its figures (power and
//! XYZ per detector and central zone). Runs on the collecting thread in batch order.

use crate::config::Hemisphere;
use crate::photon::{ExitBatch, ExitKind};
use crate::scene::Scene;
use crate::tally::layout::{BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT};
use crate::tally::{BatchTally, DetectorSpec, COMPONENTS};

/// Bin a whole batch: reset `tally`, bin the records, close the batch.
pub fn detect(exits: &ExitBatch, scene: &Scene, tally: &mut BatchTally) {
    tally.reset();
    tally.batch_id = exits.batch_id;
    tally.photons = exits.photons;
    bin_records(exits, scene, tally);
    close_batch(exits, scene, tally);
}

/// Bin the exit records of `exits` into `tally` (adds; no reset).
pub fn bin_records(exits: &ExitBatch, scene: &Scene, tally: &mut BatchTally) {
    for r in 0..exits.len() {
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
                            let b = ((theta / std::f64::consts::PI * bins as f64) as usize)
                                .min(bins - 1);
                            tally.add(d.first_block + b, row);
                        }
                        DetectorSpec::EscapeHemisphere { hemisphere } => {
                            let up = exits.dir[r].z >= 0.0;
                            if up == (hemisphere == Hemisphere::Up) {
                                tally.add(d.first_block + exits.diffuse[r] as usize, row);
                            }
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
                        _ => {}
                    }
                }
            }
        }
    }
}

/// Finish a batch: its ledger and emitted spectrum, then the figures of every touched block.
pub fn close_batch(exits: &ExitBatch, scene: &Scene, tally: &mut BatchTally) {
    tally.ledger = exits.ledger;
    tally.add(BLOCK_EMITTED, &exits.emitted);
    // figures: power and XYZ of each touched block, added to the figures holding it
    let nb = scene.grid.bins;
    let cmf = &scene.cmf;
    let (touched, cells_all, figure_values) = tally.split_for_figures();
    for &blk in touched {
        let blk = blk as usize;
        let members = &scene.figures.members[blk];
        if members.is_empty() {
            continue;
        }
        let cells = &cells_all[blk * nb..(blk + 1) * nb];
        let mut v = [0.0; COMPONENTS];
        for k in 0..nb {
            let p = cells[k];
            v[0] += p;
            v[1] += p * cmf.xbar[k];
            v[2] += p * cmf.ybar[k];
            v[3] += p * cmf.zbar[k];
        }
        for &f in members {
            let base = f as usize * COMPONENTS;
            for c in 0..COMPONENTS {
                figure_values[base + c] += v[c];
            }
        }
    }
}
