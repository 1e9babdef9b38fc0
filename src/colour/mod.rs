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
//! - [`spd`]: [`Spd1nm`], spectra on the 1 nm CIE grid (from tables or from binned power).
//! - [`planck`]: Planck's law (c2 = 1.4388e-2 m K) and the Planckian locus.
//! - [`golden`]: golden-section minimisation (CCT here, the white-point optimum in `design`).
//! - [`cct`]: correlated colour temperature and Duv (CIE 15:2018 sec. 9.5).
//! - [`tables_5nm`]: the 5 nm CIE tables (CIE 13.3 test colours, daylight basis, F series).
//! - [`daylight`]: CIE daylight illuminants at any CCT.
//! - [`cri`]: the CIE 13.3 colour rendering index Ra.
//! - [`cam02`]: CIECAM02 and CAM02-UCS, the space of the fidelity index.
//! - [`tm30`]: the CIE 224:2017 / IES TM-30 fidelity index Rf and gamut index Rg.
//! - [`binning`]: the binning error of colour, a coarse grid against a fine one.
//! - [`ansi`]: the ANSI C78.377 quadrangles of white light (nominal CCT bins).
//! - [`quality`]: [`spectrum_colour`], every figure of a spectrum given as a CSV table.
//! - [`metrics`]: [`LightMetrics`]: lm, lm/W, xy, u'v', CCT, Duv, Ra, blue/converted.

pub mod ansi;
pub mod binning;
pub mod bracketed_root;
pub mod cam02;
pub mod cct;
pub mod cmf;
pub mod cri;
pub mod daylight;
pub mod golden;
pub mod locus_table;
pub mod metrics;
pub mod planck;
pub mod quality;
pub mod spd;
pub mod srgb;
pub mod tables;
pub mod tables_5nm;
pub mod tm30;
pub mod uv_spread;
pub mod white;
pub mod xyz;

pub use cct::{cct_duv, CctDuv};
pub use cmf::{BinnedCmf, KM_LM_PER_W};
pub use cri::{colour_rendering, ColourRendering};
pub use metrics::{light_metrics, LightMetrics};
pub use quality::spectrum_colour;
pub use spd::Spd1nm;
pub use srgb::{srgb8, srgb_encode, xyz_to_linear_srgb};
pub use tables::{cmf_1nm, illuminant_a, illuminant_d65};
pub use white::deviation_from_white;
pub use xyz::Xyz;
