//! `[body.X.phosphor]` -> per-bin mu_s, mu_a of the grains and their phase model: the
//! loading (volume or weight fraction), the size distribution, the grain absorption (alpha
//! or k: alpha = 4 pi k / lambda), and the optics model (geometric large-sphere limit, or
//! Mie per bin with tables or Henyey-Greenstein). Every refusal names its dotted field.

use super::field::{fail, refractive_index, required, FieldError, MAX_VOLUME_FRACTION};
use super::spectra::per_bin;
use crate::config::{ParticleOptics, ParticlesConfig, PhaseChoice, SizeDistributionKind};
use crate::medium::{particles, HenyeyGreenstein, PhaseModel};
use crate::mie::{self, GrainSpec, SizeDistribution};
use crate::spectrum::SpectralGrid;
use std::f64::consts::PI;
use std::path::Path;

/// The grains' contribution to a medium.
pub struct GrainCoefficients {
    pub mu_s_per_mm: Vec<f64>,
    pub mu_a_per_mm: Vec<f64>,
    pub phase: PhaseModel,
    /// The grains' volume fraction (given, or converted from the weight fraction).
    pub volume_fraction: f64,
    pub particle_refractive_index: f64,
    /// The Mie optics behind them (shared with the process-wide cache), if optics = "mie".
    pub mie: Option<std::sync::Arc<mie::GrainOptics>>,
}

/// Resolve the suspension described at dotted path `q` in a binder of index `n_binder`.
pub fn grain_coefficients(
    q: &str,
    ph: &ParticlesConfig,
    n_binder: f64,
    grid: &SpectralGrid,
    dir: &Path,
) -> Result<GrainCoefficients, FieldError> {
    let n_particle = refractive_index(&format!("{q}.refractive_index"), ph.refractive_index)?;
    let vf = volume_fraction(q, ph)?;
    let dist = size_distribution(q, ph)?;
    let lambda_nm = grid.centres_nm();
    let (alpha, k_particle) = absorption(q, ph, grid, &lambda_nm, dir)?;
    match ph.optics {
        ParticleOptics::Geometric => geometric(q, ph, dist, vf, n_particle, &alpha),
        ParticleOptics::Mie => {
            let spec = GrainSpec {
                distribution: dist,
                n_particle,
                k_particle,
                n_host: n_binder,
                lambda_nm,
                phase_tables: ph.phase.unwrap_or(PhaseChoice::Table) == PhaseChoice::Table,
            };
            with_mie(q, ph, &spec, vf)
        }
    }
}

/// The geometric large-sphere limit: one diameter, a Henyey-Greenstein lobe of the given g.
fn geometric(
    q: &str,
    ph: &ParticlesConfig,
    dist: SizeDistribution,
    vf: f64,
    n_particle: f64,
    alpha_per_mm: &[f64],
) -> Result<GrainCoefficients, FieldError> {
    let SizeDistribution::Monodisperse { diameter_um } = dist else {
        return fail(
            format!("{q}.size_distribution"),
            "the geometric large-sphere model takes one diameter: use optics = \"mie\" \
             for a size distribution",
        );
    };
    if ph.phase == Some(PhaseChoice::Table) {
        return fail(
            format!("{q}.phase"),
            "= \"table\": phase tables come from Mie theory; use optics = \"mie\" or \
             phase = \"hg\"",
        );
    }
    let g = required(
        &format!("{q}.g"),
        ph.g,
        "missing: geometric optics needs the Henyey-Greenstein asymmetry g (or use \
         optics = \"mie\", which computes it)",
    )?;
    let hg = HenyeyGreenstein::new(g).map_err(FieldError::at(format!("{q}.g")))?;
    let radius_mm = diameter_um / 2000.0;
    let (mu_s, mu_a) = alpha_per_mm
        .iter()
        .map(|&a| particles::coefficients_per_mm(vf, radius_mm, a))
        .unzip();
    Ok(GrainCoefficients {
        mu_s_per_mm: mu_s,
        mu_a_per_mm: mu_a,
        phase: PhaseModel::Hg(hg),
        volume_fraction: vf,
        particle_refractive_index: n_particle,
        mie: None,
    })
}

/// Mie theory per bin (`spec`), with its phase tables or Henyey-Greenstein lobes.
fn with_mie(
    q: &str,
    ph: &ParticlesConfig,
    spec: &GrainSpec,
    vf: f64,
) -> Result<GrainCoefficients, FieldError> {
    if spec.phase_tables && ph.g.is_some() {
        return fail(
            format!("{q}.g"),
            "Mie tables carry their own angular distribution: g applies only with \
             phase = \"hg\" (where it overrides Mie's g)",
        );
    }
    let optics = mie::grain_optics(spec).map_err(|e| FieldError::new(q, e.0))?;
    let (mu_s, mu_a) = optics.coefficients_per_mm(vf);
    let model = match (spec.phase_tables, ph.g) {
        (true, _) => PhaseModel::Table(optics.phase.clone().expect("tables were asked for")),
        // Mie's g per bin (the lobe changes with absorption: 0.84 to 0.91 across the LED's
        // grid), or one g for all bins where the config gives it
        (false, Some(g)) => {
            PhaseModel::Hg(HenyeyGreenstein::new(g).map_err(FieldError::at(format!("{q}.g")))?)
        }
        (false, None) => PhaseModel::HgPerBin(std::sync::Arc::new(
            optics
                .g
                .iter()
                .map(|&g| HenyeyGreenstein::new(g))
                .collect::<Result<_, _>>()
                .map_err(FieldError::at(q))?,
        )),
    };
    Ok(GrainCoefficients {
        mu_s_per_mm: mu_s,
        mu_a_per_mm: mu_a,
        phase: model,
        volume_fraction: vf,
        particle_refractive_index: spec.n_particle,
        mie: Some(optics),
    })
}

/// One g for all bins from per-bin Mie g: the mean weighted by the scattering cross
/// section, i.e. over the bins where scattering happens (a grid-uniform spectrum).
pub fn scattering_weighted_g(g: &[f64], c_sca: &[f64]) -> f64 {
    let total: f64 = c_sca.iter().sum();
    if total > 0.0 {
        g.iter().zip(c_sca).map(|(g, c)| g * c).sum::<f64>() / total
    } else {
        0.0
    }
}

fn volume_fraction(q: &str, ph: &ParticlesConfig) -> Result<f64, FieldError> {
    let vf = match (ph.volume_fraction, ph.weight_fraction) {
        (Some(v), None) => {
            for (name, v) in [
                ("density_g_per_cm3", ph.density_g_per_cm3),
                ("binder_density_g_per_cm3", ph.binder_density_g_per_cm3),
            ] {
                if v.is_some() {
                    return fail(
                        format!("{q}.{name}"),
                        "densities convert a weight_fraction; with volume_fraction they are \
                         not used: remove one",
                    );
                }
            }
            v
        }
        (None, Some(w)) => {
            let need = |name: &str, v: Option<f64>| {
                required(
                    &format!("{q}.{name}"),
                    v,
                    "missing: weight_fraction needs the densities of grain and binder \
                     (density_g_per_cm3, binder_density_g_per_cm3; e.g. YAG 4.55, silicone 1.1)",
                )
            };
            let rho_p = need("density_g_per_cm3", ph.density_g_per_cm3)?;
            let rho_b = need("binder_density_g_per_cm3", ph.binder_density_g_per_cm3)?;
            mie::volume_fraction_from_weight(w, rho_p, rho_b)
                .map_err(|e| FieldError::new(format!("{q}.weight_fraction"), e.0))?
        }
        (Some(_), Some(_)) => {
            return fail(
                format!("{q}.weight_fraction"),
                "give exactly one of volume_fraction and weight_fraction",
            )
        }
        (None, None) => {
            return fail(
                format!("{q}.volume_fraction"),
                "missing: give volume_fraction, or weight_fraction with density_g_per_cm3 and \
                 binder_density_g_per_cm3",
            )
        }
    };
    if !(vf.is_finite() && (0.0..=MAX_VOLUME_FRACTION).contains(&vf)) {
        return fail(
            format!("{q}.volume_fraction"),
            format!(
                "= {vf}: must be in [0, {MAX_VOLUME_FRACTION}] (the densest packing of spheres)"
            ),
        );
    }
    Ok(vf)
}

fn size_distribution(q: &str, ph: &ParticlesConfig) -> Result<SizeDistribution, FieldError> {
    let lognormal_fields = ph.geometric_std.is_some() || ph.d50_um.is_some() || ph.span.is_some();
    let kind = ph.size_distribution.unwrap_or(if lognormal_fields {
        SizeDistributionKind::Lognormal
    } else {
        SizeDistributionKind::Monodisperse
    });
    let err =
        |field: &'static str| move |e: mie::MieError| FieldError::new(format!("{q}.{field}"), e.0);
    match kind {
        SizeDistributionKind::Monodisperse => {
            if lognormal_fields {
                return fail(
                    format!("{q}.size_distribution"),
                    "= \"monodisperse\": geometric_std, d50_um and span describe a log-normal; \
                     set size_distribution = \"lognormal\" or remove them",
                );
            }
            let d = required(
                &format!("{q}.diameter_um"),
                ph.diameter_um,
                "missing: the grain diameter, um",
            )?;
            SizeDistribution::monodisperse(d).map_err(err("diameter_um"))
        }
        SizeDistributionKind::Lognormal => match (
            ph.diameter_um,
            ph.geometric_std,
            ph.d50_um,
            ph.span,
        ) {
            (Some(d), Some(s), None, None) => {
                SizeDistribution::lognormal(d, s).map_err(err("geometric_std"))
            }
            (None, None, Some(d50), Some(span)) => {
                SizeDistribution::from_d50_span(d50, span).map_err(err("span"))
            }
            _ => fail(
                format!("{q}.size_distribution"),
                "a log-normal is given by diameter_um (number median) and geometric_std, or by \
                 a powder's d50_um (volume median) and span, not by a mixture of them",
            ),
        },
    }
}

/// Grain absorption per bin as (alpha in 1/mm, k), from whichever the config gives.
fn absorption(
    q: &str,
    ph: &ParticlesConfig,
    grid: &SpectralGrid,
    lambda_nm: &[f64],
    dir: &Path,
) -> Result<(Vec<f64>, Vec<f64>), FieldError> {
    let per_bin = |name: &str, s| per_bin(&format!("{q}.{name}"), s, grid, dir);
    // alpha = 4 pi k / lambda with lambda in mm
    let to_k = |alpha: f64, l_nm: f64| alpha * l_nm * 1e-6 / (4.0 * PI);
    match (&ph.absorption_per_mm, &ph.extinction_index) {
        (Some(a), None) => {
            let alpha = per_bin("absorption_per_mm", a)?;
            let k = alpha
                .iter()
                .zip(lambda_nm)
                .map(|(&a, &l)| to_k(a, l))
                .collect();
            Ok((alpha, k))
        }
        (None, Some(k)) => {
            let k = per_bin("extinction_index", k)?;
            let alpha = k
                .iter()
                .zip(lambda_nm)
                .map(|(&k, &l)| k / to_k(1.0, l))
                .collect();
            Ok((alpha, k))
        }
        (None, None) => Ok((vec![0.0; grid.bins], vec![0.0; grid.bins])),
        (Some(_), Some(_)) => fail(
            format!("{q}.extinction_index"),
            "give at most one of absorption_per_mm (alpha) and extinction_index (k): they are \
             the same absorption, alpha = 4 pi k / lambda",
        ),
    }
}

#[cfg(test)]
#[path = "grains_tests.rs"]
mod tests;
