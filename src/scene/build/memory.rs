//! The tally's memory, computed from the layout before anything is allocated, so that a
//! layout too large for the machine is refused at build (naming its largest detector and
//! what it needs) rather than aborting mid-run.

use crate::scene::field::{fail, FieldError};
use crate::tally::{DetectorSpec, TallyLayout};

/// Bytes held at once per tally cell (one bin of one block): the run's sum and sum of
/// squares (i128 each, 32 B; `tally::moments::RunTally`), a block scratch (f64, 8 B;
/// `BatchTally`: one per tracing thread, which detects its own batches; each holds rows only
/// for the layout blocks its statistical block touched, so it is far below the layout where
/// the light reaches a few detectors, but this counts one, and a run whose every block
/// reaches the whole layout holds up to one per thread), the copy a tally
/// file or checkpoint is written from (32 B), and its encoded payload (bincode varints, at
/// most 17 B per i128, 34 B).
pub const BYTES_PER_CELL: u64 = 32 + 8 + 32 + 34;

/// Largest tally memory accepted, bytes (2 GiB). It also keeps every tally file this run
/// writes below the reader's decode limit (`tally::codec::DECODE_LIMIT`, 1 GiB): at most
/// 34 B of payload per cell is 0.66 GiB here.
pub const MAX_TALLY_BYTES: u64 = 2 << 30;

/// Bytes a run of `layout` holds for its tally.
pub fn tally_bytes(layout: &TallyLayout) -> u64 {
    (layout.cells() as u64).saturating_mul(BYTES_PER_CELL)
}

fn gib(bytes: u64) -> f64 {
    bytes as f64 / (1u64 << 30) as f64
}

/// Refuse a layout whose tally needs more than `MAX_TALLY_BYTES`, against the detector
/// with the most blocks (its field, or `grid.bins` if the built-in blocks dominate).
pub fn check(layout: &TallyLayout) -> Result<(), FieldError> {
    let need = tally_bytes(layout);
    if need <= MAX_TALLY_BYTES {
        return Ok(());
    }
    let field = match layout.detectors.iter().max_by_key(|d| d.blocks) {
        Some(d) if matches!(d.spec, DetectorSpec::SurfaceMap { .. }) => {
            format!("detector.{}.nx", d.name)
        }
        Some(d) if matches!(d.spec, DetectorSpec::EscapeAngle { .. }) => {
            format!("detector.{}.bins", d.name)
        }
        Some(d) if matches!(d.spec, DetectorSpec::FarField { .. }) => {
            format!("detector.{}.polar_step_deg", d.name)
        }
        _ => "grid.bins".to_string(),
    };
    fail(
        field,
        format!(
            "the tally needs {:.2} GiB ({} blocks x {} bins = {} cells x {BYTES_PER_CELL} B), \
             more than the {:.0} GiB cap: use fewer map pixels (nx, ny) or spectral bins",
            gib(need),
            layout.blocks,
            layout.bins,
            layout.cells(),
            gib(MAX_TALLY_BYTES)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Face;

    fn map(n: usize) -> (String, DetectorSpec) {
        let spec = DetectorSpec::SurfaceMap {
            body: 0,
            face: Face::Top,
            nx: n,
            ny: n,
            x0: -1.0,
            x1: 1.0,
            y0: -1.0,
            y1: 1.0,
        };
        ("m".to_string(), spec)
    }

    #[test]
    fn the_cap_refuses_what_does_not_fit_and_says_how_much() {
        // 3 built-in blocks + 64 x 64 pixels, 64 bins: 263,808 cells, 28 MB
        let small = TallyLayout::new(64, vec![map(64)]);
        assert_eq!(tally_bytes(&small), (3 + 64 * 64) * 64 * BYTES_PER_CELL);
        assert!(check(&small).is_ok());
        // 4096 x 4096 pixels: 1.07e9 cells
        let big = TallyLayout::new(64, vec![map(4096)]);
        let e = check(&big).unwrap_err();
        assert_eq!(e.field, "detector.m.nx");
        let cells = (3 + 4096 * 4096) * 64u64;
        assert!(
            e.message.contains(&format!("{cells} cells")),
            "{}",
            e.message
        );
        assert!(e.message.contains("106.00 GiB"), "{}", e.message);
        // the largest square map under the cap at 64 bins passes, one pixel more per side not
        let side = ((MAX_TALLY_BYTES / BYTES_PER_CELL / 64 - 3) as f64).sqrt() as usize;
        assert!(check(&TallyLayout::new(64, vec![map(side)])).is_ok());
        assert!(check(&TallyLayout::new(64, vec![map(side + 1)])).is_err());
    }
}
