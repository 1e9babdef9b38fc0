//! The cells of the phase tables as the inverse-CDF sampler reads them: one 32-byte record
//! per (bin, cell), bin-major, holding the cell's lower cosine, its width and the density at
//! its ends, so the solve for a sampled cosine touches one cache line.
//!
//! The node-major densities of [`super::PhaseTableSet`] stay for the mixture reweighting,
//! which reads every bin at one node; read per bin, they lie a whole row of bins apart
//! (512 bytes for 64 bins), and a sample then touched two lines for them and one more for the
//! cosines. The record holds the differences the solve forms (`cos[j + 1] - cos[j]`,
//! `p[j + 1] - p[j]`) already formed, from the same numbers, so the sample keeps its bits.

use std::f64::consts::PI;

/// Cell j of one bin: cosines `cos0 .. cos0 + h`, density `p0 + t d` at fraction t.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub(super) struct PhaseCell {
    pub cos0: f64,
    pub h: f64,
    pub p0: f64,
    pub d: f64,
}

impl PhaseCell {
    /// The cell from its end nodes: cosines `c0 < c1`, densities `p0`, `p1` per steradian.
    pub fn new(c0: f64, c1: f64, p0: f64, p1: f64) -> Self {
        Self {
            cos0: c0,
            h: c1 - c0,
            p0,
            d: p1 - p0,
        }
    }

    /// The cosine and the fraction t in the cell at which the CDF, `f0` at the cell's
    /// lower end, reaches `u`: 2 pi h (p0 t + d t^2 / 2) = u - f0, solved without
    /// cancellation.
    #[inline]
    pub fn invert(&self, f0: f64, u: f64) -> (f64, f64) {
        let rho = (u - f0).max(0.0) / (2.0 * PI * self.h);
        let (p0, d) = (self.p0, self.d);
        let disc = (p0 * p0 + 2.0 * d * rho).max(0.0);
        let den = p0 + disc.sqrt();
        let t = if den > 0.0 {
            (2.0 * rho / den).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ((self.cos0 + self.h * t).clamp(-1.0, 1.0), t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_is_half_a_cache_line() {
        assert_eq!(std::mem::size_of::<PhaseCell>(), 32);
        assert_eq!(std::mem::align_of::<PhaseCell>(), 32);
    }

    #[test]
    fn invert_spans_the_cell() {
        let c = PhaseCell::new(0.25, 0.5, 1.0, 3.0);
        // the cell's probability: 2 pi h (p0 + d / 2)
        let mass = 2.0 * PI * 0.25 * 2.0;
        assert_eq!(c.invert(0.1, 0.1), (0.25, 0.0));
        let (cos, t) = c.invert(0.1, 0.1 + mass);
        assert!((t - 1.0).abs() < 1e-15 && (cos - 0.5).abs() < 1e-15);
        // a flat cell inverts linearly
        let flat = PhaseCell::new(-1.0, 1.0, 0.5, 0.5);
        let (cos, t) = flat.invert(0.0, 0.5 * 2.0 * PI);
        assert!((t - 0.5).abs() < 1e-15 && cos.abs() < 1e-15);
    }
}
