//! Figures: power and XYZ summed over sets of blocks (a detector, the central zone), kept
//! per group of statistical blocks so that derived quantities (xy, d, ratios) get standard
//! errors by the jackknife over groups. Group of a block = block_id mod FIGURE_GROUPS:
//! deterministic, and independent of the engine's batches.

use serde::Serialize;

pub const FIGURE_GROUPS: usize = 64;
/// Components of a figure: power (W), then CIE X, Y, Z (W-weighted, unnormalised).
pub const COMPONENTS: usize = 4;

#[derive(Clone, Debug, Serialize)]
pub struct FigureSet {
    pub names: Vec<String>,
    /// For each block, the figures it belongs to.
    #[serde(skip)]
    pub members: Vec<Vec<u32>>,
    /// Per figure: whether it counts photons rather than power (`add_photons`).
    #[serde(skip)]
    pub photon_equivalent: Vec<bool>,
}

/// A photon figure's power component holds the photon-equivalent power
/// `sum_k P_k lambda_k / lambda_ref` with `lambda_ref` the grid's upper edge: proportional to
/// the photon rate, and never above the power, so the run's fixed-point units hold it.
/// This turns it back into photons/s.
pub fn photons_per_s(photon_equivalent_w: f64, lambda_ref_nm: f64) -> f64 {
    photon_equivalent_w * lambda_ref_nm / crate::constants::HC_W_S_NM
}

impl FigureSet {
    pub fn new(blocks: usize) -> Self {
        Self {
            names: Vec::new(),
            members: vec![Vec::new(); blocks],
            photon_equivalent: Vec::new(),
        }
    }

    /// Add a figure over `blocks`; returns its index.
    pub fn add(&mut self, name: &str, blocks: impl Iterator<Item = usize>) -> usize {
        self.add_kind(name, blocks, false)
    }

    /// Add a figure counting the photons of `blocks` (see `photons_per_s`).
    pub fn add_photons(&mut self, name: &str, blocks: impl Iterator<Item = usize>) -> usize {
        self.add_kind(name, blocks, true)
    }

    fn add_kind(
        &mut self,
        name: &str,
        blocks: impl Iterator<Item = usize>,
        photons: bool,
    ) -> usize {
        let f = self.names.len();
        self.names.push(name.to_string());
        self.photon_equivalent.push(photons);
        for b in blocks {
            self.members[b].push(f as u32);
        }
        f
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

/// Per-group figure sums, in fixed point of the run's power unit (exact merges).
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct FigureGroups {
    pub figures: usize,
    pub photons: Vec<u64>,
    /// `[group][figure][component]`
    pub values: Vec<i128>,
    /// Value of one integer step, W.
    pub unit: f64,
}

impl FigureGroups {
    pub fn new(figures: usize) -> Self {
        Self {
            figures,
            photons: vec![0; FIGURE_GROUPS],
            values: vec![0; FIGURE_GROUPS * figures * COMPONENTS],
            unit: 0.0,
        }
    }

    pub fn add(&mut self, block_id: u64, photons: u64, block_values: &[f64], unit: f64) {
        let group = self.group_of(block_id, photons, unit);
        for (a, b) in group.iter_mut().zip(block_values) {
            *a += super::fixed::to_fixed(*b, unit);
        }
    }

    /// As `add`, with the block's values already in fixed point of `unit`.
    pub fn add_fixed(&mut self, block_id: u64, photons: u64, block_values: &[i128], unit: f64) {
        let group = self.group_of(block_id, photons, unit);
        for (a, b) in group.iter_mut().zip(block_values) {
            *a += b;
        }
    }

    /// The values of block `block_id`'s group, after counting its `photons` there and
    /// setting the fixed-point `unit`.
    fn group_of(&mut self, block_id: u64, photons: u64, unit: f64) -> &mut [i128] {
        self.unit = unit;
        let g = (block_id % FIGURE_GROUPS as u64) as usize;
        self.photons[g] += photons;
        let w = self.figures * COMPONENTS;
        &mut self.values[g * w..(g + 1) * w]
    }

    fn value(&self, g: usize, f: usize, c: usize) -> f64 {
        super::fixed::from_fixed(
            self.values[(g * self.figures + f) * COMPONENTS + c],
            self.unit,
        )
    }

    pub fn merge(&mut self, o: &FigureGroups) {
        if self.unit == 0.0 {
            self.unit = o.unit;
        }
        for (a, b) in self.photons.iter_mut().zip(&o.photons) {
            *a += b;
        }
        for (a, b) in self.values.iter_mut().zip(&o.values) {
            *a += b;
        }
    }

    /// Totals of one figure over all groups: [W, X, Y, Z].
    pub fn total(&self, f: usize) -> [f64; COMPONENTS] {
        let mut t = [0i128; COMPONENTS];
        for g in 0..FIGURE_GROUPS {
            for (c, v) in t.iter_mut().enumerate() {
                *v += self.values[(g * self.figures + f) * COMPONENTS + c];
            }
        }
        t.map(|v| super::fixed::from_fixed(v, self.unit))
    }

    /// A derived quantity of one figure's totals and its jackknife standard error (groups
    /// left out one at a time, totals rescaled to the full photon count).
    pub fn derived(
        &self,
        f: usize,
        q: impl Fn([f64; COMPONENTS]) -> Option<f64>,
    ) -> Option<(f64, f64)> {
        let total = self.total(f);
        let value = q(total)?;
        let n: u64 = self.photons.iter().sum();
        let used: Vec<usize> = (0..FIGURE_GROUPS)
            .filter(|&g| self.photons[g] > 0)
            .collect();
        if used.len() < 2 {
            return Some((value, f64::NAN));
        }
        let mut loo = Vec::with_capacity(used.len());
        for &g in &used {
            let scale = n as f64 / (n - self.photons[g]) as f64;
            let mut t = total;
            for (c, v) in t.iter_mut().enumerate() {
                *v = (*v - self.value(g, f, c)) * scale;
            }
            loo.push(q(t).unwrap_or(f64::NAN));
        }
        let m = loo.len() as f64;
        let mean = loo.iter().sum::<f64>() / m;
        let var = (m - 1.0) / m * loo.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
        Some((value, var.sqrt()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jackknife_of_a_mean_matches_the_classic_error() {
        // figure W = sum of per-photon values u ~ U(0,1): SE of the total = sqrt(N/12)
        let mut rng = crate::rng::BatchRng::from_seed(11);
        let mut g = FigureGroups::new(1);
        let per_batch = 500;
        for b in 0..640u64 {
            let s: f64 = (0..per_batch).map(|_| rng.uniform()).sum();
            g.add(b, per_batch, &[s, 0.0, 0.0, 0.0], 1e-20);
        }
        let (v, se) = g.derived(0, |t| Some(t[0])).unwrap();
        let n = 640.0 * per_batch as f64;
        let expect = (n / 12.0).sqrt();
        // 64 groups: the SE estimate is good to ~ 1/sqrt(128) ~ 9 %
        assert!((se / expect - 1.0).abs() < 0.36, "{se} vs {expect}");
        assert!(((v - n / 2.0) / expect).abs() < 4.0);
    }
}
