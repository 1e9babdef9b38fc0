//! Optical properties of a medium per spectral bin: extinction and how a collision splits
//! into scattering, phosphor absorption and binder absorption (docs/model.md, "Medium coefficients"), plus
//! the phase function and the grains' optics.

pub mod particles;
pub mod phase_hg;
pub mod phase_model;

use crate::fluorescence::YieldMatrix;
pub use phase_hg::HenyeyGreenstein;
pub use phase_model::PhaseModel;

/// A homogeneous medium on the scene's grid.
#[derive(Clone, Debug)]
pub struct Medium {
    /// The index where one number is needed (grain optics, diagnostics): with dispersion,
    /// the mean of `index_per_bin`.
    pub refractive_index: f64,
    /// n per bin: what interfaces refract with (docs/model.md, "Dispersion").
    pub index_per_bin: Vec<f64>,
    /// The index differs between bins (a packet meeting this medium may have to collapse
    /// to one bin before it refracts).
    pub dispersive: bool,
    /// Extinction mu_t per bin, 1/mm.
    pub mu_t_per_mm: Vec<f64>,
    /// a_k = mu_s / mu_t: scattered fraction of a collision.
    pub scatter_albedo: Vec<f64>,
    /// b_k = mu_a,phosphor / mu_t: absorbed by the grains (excites fluorescence).
    pub phosphor_albedo: Vec<f64>,
    /// c_k = mu_a,binder / mu_t: absorbed by the binder (heat).
    pub binder_albedo: Vec<f64>,
    /// b_k E_k: power re-emitted per unit power collided in bin k (E_k the yield matrix's
    /// energy row sum; zero without fluorescence).
    pub reemitted_albedo: Vec<f64>,
    /// b_k QY_k: photons re-emitted per photon collided in bin k (the loss split parts the
    /// absorbed power into quantum-yield loss and Stokes heat with it).
    pub quantum_yield_albedo: Vec<f64>,
    /// The largest mu_t over the bins, 1/mm: the majorant of spectral tracking.
    pub mu_majorant_per_mm: f64,
    /// mu_maj - mu_t per bin, 1/mm (>= 0): the null-collision coefficient.
    pub mu_null_per_mm: Vec<f64>,
    /// mu_t is the same in every bin: free-flight reweighting is the identity.
    pub grey: bool,
    /// No extinction at all: photons fly straight to the next boundary.
    pub clear: bool,
    /// Scattering phase function: one Henyey-Greenstein lobe, or per-bin Mie tables.
    pub phase: PhaseModel,
    pub fluorescence: Option<YieldMatrix>,
}

impl Medium {
    /// A non-scattering, non-absorbing medium of index `n` on `bins` bins.
    pub fn clear(refractive_index: f64, bins: usize) -> Self {
        Self {
            refractive_index,
            index_per_bin: vec![refractive_index; bins],
            dispersive: false,
            mu_t_per_mm: vec![0.0; bins],
            mu_majorant_per_mm: 0.0,
            mu_null_per_mm: vec![0.0; bins],
            scatter_albedo: vec![0.0; bins],
            phosphor_albedo: vec![0.0; bins],
            binder_albedo: vec![0.0; bins],
            reemitted_albedo: vec![0.0; bins],
            quantum_yield_albedo: vec![0.0; bins],
            grey: true,
            clear: true,
            phase: PhaseModel::isotropic(),
            fluorescence: None,
        }
    }

    /// Combine binder absorption and particle scattering/absorption coefficients (1/mm).
    pub fn from_coefficients(
        refractive_index: f64,
        mu_s: &[f64],
        mu_a_phosphor: &[f64],
        mu_a_binder: &[f64],
        phase: PhaseModel,
        fluorescence: Option<YieldMatrix>,
    ) -> Self {
        let bins = mu_s.len();
        let mut m = Self::clear(refractive_index, bins);
        for k in 0..bins {
            let mu_t = mu_s[k] + mu_a_phosphor[k] + mu_a_binder[k];
            m.mu_t_per_mm[k] = mu_t;
            if mu_t > 0.0 {
                m.scatter_albedo[k] = mu_s[k] / mu_t;
                m.phosphor_albedo[k] = mu_a_phosphor[k] / mu_t;
                m.binder_albedo[k] = mu_a_binder[k] / mu_t;
            }
        }
        m.mu_majorant_per_mm = m.mu_t_per_mm.iter().fold(0.0, |a: f64, &v| a.max(v));
        for (n, &v) in m.mu_null_per_mm.iter_mut().zip(&m.mu_t_per_mm) {
            *n = m.mu_majorant_per_mm - v;
        }
        let first = m.mu_t_per_mm[0];
        m.grey = m
            .mu_t_per_mm
            .iter()
            .all(|&v| (v - first).abs() <= 1e-12 * first.abs().max(1e-300));
        m.clear = m.mu_t_per_mm.iter().all(|&v| v == 0.0);
        if let Some(f) = &fluorescence {
            for k in 0..bins {
                m.reemitted_albedo[k] = m.phosphor_albedo[k] * f.energy_total[k];
                m.quantum_yield_albedo[k] = m.phosphor_albedo[k] * f.quantum_yield[k];
            }
        }
        m.phase = phase;
        m.fluorescence = fluorescence;
        m
    }

    /// This medium with index `n` per bin (one per bin of its grid); dispersive where the
    /// bins differ.
    pub fn with_index_per_bin(mut self, n: Vec<f64>) -> Self {
        assert_eq!(n.len(), self.mu_t_per_mm.len(), "one index per bin");
        self.dispersive = n.iter().any(|&v| v != n[0]);
        self.refractive_index = mean_index(&n);
        self.index_per_bin = n;
        self
    }
}

/// The one number for an index per bin: the value itself without dispersion, else the mean.
pub fn mean_index(n: &[f64]) -> f64 {
    if n.iter().all(|&v| v == n[0]) {
        return n[0];
    }
    n.iter().sum::<f64>() / n.len() as f64
}
