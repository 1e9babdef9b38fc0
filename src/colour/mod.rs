//! Colorimetry: turning a binned emitted spectrum into CIE XYZ, chromaticity, luminous flux
//! and sRGB, plus the paper's "deviation from white" metric.
//!
//! The CIE tables (1931 2-degree colour-matching functions, illuminants D65 and A) are embedded
//! in the binary from `data/` (see `data/README.md` for their source) and parsed once.
//!
//! Files, one concept each:
//! - [`tables`]: the embedded 1 nm CIE tables and their validation.
//! - [`xyz`]: the [`Xyz`] tristimulus type and its chromaticity coordinates.
//! - [`cmf`]: [`BinnedCmf`], colour-matching functions averaged over an arbitrary spectral grid.
//! - [`srgb`]: XYZ to linear sRGB and the sRGB transfer function.
//! - [`white`]: [`deviation_from_white`], eq. 7 of the paper.

pub mod cmf;
pub mod srgb;
pub mod tables;
pub mod white;
pub mod xyz;

pub use cmf::{BinnedCmf, KM_LM_PER_W};
pub use srgb::{srgb8, srgb_encode, xyz_to_linear_srgb};
pub use tables::{cmf_1nm, illuminant_a, illuminant_d65};
pub use white::deviation_from_white;
pub use xyz::Xyz;
