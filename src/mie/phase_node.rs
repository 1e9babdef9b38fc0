//! The phase tables' nodes as the inverse-CDF sampler reads them: per bin and node the CDF
//! and the density side by side (16 bytes, bin-major), so that the search within a guide
//! entry and the solve in the cell found read the same one or two cache lines.
//!
//! The node-major densities of [`super::PhaseTableSet`] stay for the mixture reweighting,
//! which reads every bin at one node. Read for one bin they lie a row of bins apart (512
//! bytes for 64 bins), and the sampler then waited on three dependent misses: the guide
//! entry, the CDF row, then two density lines. The cosines are shared by every bin (12 kB)
//! and stay in cache. Same numbers, same operations: the sample keeps its bits.

use std::f64::consts::PI;

/// One node of one bin's table: the CDF of cos theta up to the node and the density per
/// steradian at it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub(super) struct BinNode {
    pub cdf: f64,
    pub pdf: f64,
}

/// The cosine and the fraction t in the cell from node `lo` (cosine `c0`) to node `hi`
/// (cosine `c1`) at which the CDF reaches `u`: 2 pi h (p0 t + d t^2 / 2) = u - f0, solved
/// without cancellation.
#[inline]
pub(super) fn invert_cell(lo: BinNode, hi: BinNode, (c0, c1): (f64, f64), u: f64) -> (f64, f64) {
    let h = c1 - c0;
    let rho = (u - lo.cdf).max(0.0) / (2.0 * PI * h);
    let p0 = lo.pdf;
    let d = hi.pdf - p0;
    let disc = (p0 * p0 + 2.0 * d * rho).max(0.0);
    let den = p0 + disc.sqrt();
    let t = if den > 0.0 {
        (2.0 * rho / den).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((c0 + h * t).clamp(-1.0, 1.0), t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_node_never_straddles_a_cache_line() {
        assert_eq!(std::mem::size_of::<BinNode>(), 16);
        assert_eq!(std::mem::align_of::<BinNode>(), 16);
    }

    #[test]
    fn inversion_spans_the_cell() {
        // the cell's probability: 2 pi h (p0 + d / 2)
        let mass = 2.0 * PI * 0.25 * 2.0;
        let node = |cdf, pdf| BinNode { cdf, pdf };
        let (lo, hi) = (node(0.1, 1.0), node(0.1 + mass, 3.0));
        assert_eq!(invert_cell(lo, hi, (0.25, 0.5), 0.1), (0.25, 0.0));
        let (c, t) = invert_cell(lo, hi, (0.25, 0.5), 0.1 + mass);
        assert!((t - 1.0).abs() < 1e-15 && (c - 0.5).abs() < 1e-15);
        // a flat cell inverts linearly
        let (c, t) = invert_cell(node(0.0, 0.5), node(1.0, 0.5), (-1.0, 1.0), PI);
        assert!((t - 0.5).abs() < 1e-15 && c.abs() < 1e-15);
    }
}
