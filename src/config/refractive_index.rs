//! A refractive index as written: one number for every wavelength, or n(lambda) from a
//! dispersion formula (Cauchy, Sellmeier) or a table (CSV of nm, n). The scene build puts
//! it on the grid and checks it (`scene::refractive_index`).

use serde::{Deserialize, Serialize};

/// `refractive_index = 1.5`, `refractive_index = "n.csv"`,
/// `refractive_index = { cauchy = { a = 1.5046, b_nm2 = 4200.0 } }` or
/// `refractive_index = { sellmeier = { b = [..], c_um2 = [..] } }`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum RefractiveIndexConfig {
    /// The same index at every wavelength (no dispersion).
    Constant(f64),
    /// A CSV of wavelength (nm) and index, relative to the config's directory; averaged
    /// over each bin, and it must cover the grid.
    Csv(String),
    Cauchy {
        cauchy: CauchyIndex,
    },
    Sellmeier {
        sellmeier: SellmeierIndex,
    },
}

impl Default for RefractiveIndexConfig {
    fn default() -> Self {
        Self::Constant(1.0)
    }
}

impl From<f64> for RefractiveIndexConfig {
    fn from(n: f64) -> Self {
        Self::Constant(n)
    }
}

/// Cauchy's formula n = a + b / lambda^2 + c / lambda^4, lambda in nm.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CauchyIndex {
    pub a: f64,
    /// nm^2.
    pub b_nm2: f64,
    /// nm^4 (default 0).
    #[serde(default)]
    pub c_nm4: f64,
}

/// Sellmeier's formula n^2 = 1 + sum_i b_i lambda^2 / (lambda^2 - c_i), lambda in um and
/// c_i in um^2 (the convention of glass catalogues), up to three terms.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SellmeierIndex {
    /// Dimensionless strengths B1, B2, B3.
    pub b: Vec<f64>,
    /// Resonance wavelengths squared C1, C2, C3, um^2 (a pole at lambda = sqrt(c_i) um).
    pub c_um2: Vec<f64>,
}
