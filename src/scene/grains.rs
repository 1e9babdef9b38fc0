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
    let nb = grid.bins;
    match ph.optics {
        ParticleOptics::Geometric => {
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
            let (mut mu_s, mut mu_a) = (vec![0.0; nb], vec![0.0; nb]);
            for k in 0..nb {
                (mu_s[k], mu_a[k]) = particles::coefficients_per_mm(vf, radius_mm, alpha[k]);
            }
            Ok(GrainCoefficients {
                mu_s_per_mm: mu_s,
                mu_a_per_mm: mu_a,
                phase: PhaseModel::Hg(hg),
                volume_fraction: vf,
                particle_refractive_index: n_particle,
                mie: None,
            })
        }
        ParticleOptics::Mie => {
            let phase = ph.phase.unwrap_or(PhaseChoice::Table);
            if phase == PhaseChoice::Table && ph.g.is_some() {
                return fail(
                    format!("{q}.g"),
                    "Mie tables carry their own angular distribution: g applies only with \
                     phase = \"hg\" (where it overrides Mie's g)",
                );
            }
            let spec = GrainSpec {
                distribution: dist,
                n_particle,
                k_particle,
                n_host: n_binder,
                lambda_nm,
                phase_tables: phase == PhaseChoice::Table,
            };
            let optics = mie::grain_optics(&spec).map_err(|e| FieldError::new(q, e.0))?;
            let (mu_s, mu_a) = optics.coefficients_per_mm(vf);
            let model = match phase {
                PhaseChoice::Table => {
                    PhaseModel::Table(optics.phase.clone().expect("tables were asked for"))
                }
                // Mie's g per bin (the lobe changes with absorption: 0.84 to 0.91 across
                // the LED's grid), or one g for all bins where the config gives it
                PhaseChoice::Hg => match ph.g {
                    Some(g) => {
                        PhaseModel::Hg(HenyeyGreenstein::new(g).map_err(FieldError::at(format!("{q}.g")))?)
                    }
                    None => PhaseModel::HgPerBin(std::sync::Arc::new(
                        optics
                            .g
                            .iter()
                            .map(|&g| HenyeyGreenstein::new(g))
                            .collect::<Result<_, _>>()
                            .map_err(FieldError::at(q))?,
                    )),
                },
            };
            Ok(GrainCoefficients {
                mu_s_per_mm: mu_s,
                mu_a_per_mm: mu_a,
                phase: model,
                volume_fraction: vf,
                particle_refractive_index: n_particle,
                mie: Some(optics),
            })
        }
    }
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
    let err = |field: &'static str| move |e: mie::MieError| FieldError::new(format!("{q}.{field}"), e.0);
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
mod tests {
    use super::*;
    use crate::config::{load_config, LoadedConfig};
    use crate::pipeline::run_pipeline;
    use crate::scene::build_scene;
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;

    fn led(overrides: &[&str]) -> LoadedConfig {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml");
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        load_config(&path, &o).unwrap()
    }

    fn cap_phosphor(c: &mut LoadedConfig) -> &mut crate::config::ParticlesConfig {
        c.config
            .body
            .get_mut("cap")
            .unwrap()
            .phosphor
            .as_mut()
            .unwrap()
    }

    fn cap_grains(c: &LoadedConfig) -> Result<GrainCoefficients, FieldError> {
        let b = &c.config.body["cap"];
        let scene = build_scene(c).unwrap();
        grain_coefficients(
            "body.cap.phosphor",
            b.phosphor.as_ref().unwrap(),
            b.refractive_index,
            &scene.grid,
            &c.dir,
        )
    }

    fn err(overrides: &[&str]) -> String {
        let c = led(overrides);
        match build_scene(&c) {
            Ok(_) => panic!("{overrides:?} was accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn led_white_grains_with_mie() {
        // The LED's grains per bin: independent scattering mu = c C / V with C = Q pi d^2/4,
        // V = pi d^3 / 6 (mu = 1.5 c Q / d), and the efficiencies of large spheres.
        let c = led(&[]);
        let scene = build_scene(&c).unwrap();
        let g = cap_grains(&c).unwrap();
        let optics = g.mie.as_ref().unwrap();
        assert!(matches!(scene.media[1].phase, PhaseModel::Table(_)));
        let lambda = scene.grid.centres_nm();
        for nm in [450.0, 560.0] {
            let k = scene.grid.bin_of(nm).unwrap();
            let (q_sca, q_abs) = (optics.q_sca[k], optics.q_abs[k]);
            println!(
                "LED grain, bin {k} ({:.1} nm): x = {:.2}, m = {:.4}+{:.3e}i, Q_sca = {q_sca:.4}, \
                 Q_abs = {q_abs:.4}, g = {:.4}; at 12 %: mu_s = {:.3}/mm, mu_a = {:.3}/mm",
                lambda[k],
                optics.x_median[k],
                optics.spec.m(k).re,
                optics.spec.m(k).im,
                optics.g[k],
                g.mu_s_per_mm[k],
                g.mu_a_per_mm[k]
            );
            assert!((g.mu_s_per_mm[k] / (1.5 * 0.12 * q_sca / 0.015) - 1.0).abs() < 1e-12);
            assert!(
                (2.0..2.2).contains(&(q_sca + q_abs)),
                "large spheres: Q_ext ~ 2"
            );
            assert!((0.85..0.95).contains(&optics.g[k]), "forward scattering");
        }
        let hg = scattering_weighted_g(&optics.g, &optics.c_sca_mm2);
        let (lo, hi) = optics
            .g
            .iter()
            .fold((1.0f64, -1.0f64), |(a, b), &g| (a.min(g), b.max(g)));
        println!(
            "Mie g over the grid: {lo:.4} to {hi:.4}; scattering-weighted (phase = hg): {hg:.4}"
        );
        // blue is absorbed (the phosphor's excitation band), yellow is not
        let (kb, ky) = (
            scene.grid.bin_of(450.0).unwrap(),
            scene.grid.bin_of(560.0).unwrap(),
        );
        assert!(optics.q_abs[kb] > 0.2 && optics.q_abs[ky] < 1e-3);
    }

    #[test]
    fn concentration_sweep_reuses_the_tables() {
        let a = cap_grains(&led(&["cap.phosphor.volume_fraction=0.06"])).unwrap();
        let b = cap_grains(&led(&["cap.phosphor.volume_fraction=0.18"])).unwrap();
        assert!(Arc::ptr_eq(
            a.mie.as_ref().unwrap(),
            b.mie.as_ref().unwrap()
        ));
        let (PhaseModel::Table(ta), PhaseModel::Table(tb)) = (&a.phase, &b.phase) else {
            panic!("tables expected")
        };
        assert!(Arc::ptr_eq(ta, tb));
        for k in 0..a.mu_s_per_mm.len() {
            assert!((b.mu_s_per_mm[k] / a.mu_s_per_mm[k] - 3.0).abs() < 1e-12);
        }
    }

    #[test]
    fn weight_fraction_and_extinction_index_are_equivalent_inputs() {
        // 12 % by volume of YAG (4.55) in silicone (1.1) is w = 0.12*4.55 / (0.12*4.55 + 0.88*1.1)
        let w = 0.12 * 4.55 / (0.12 * 4.55 + 0.88 * 1.1);
        let by_volume = cap_grains(&led(&[])).unwrap();
        let mut c = led(&[]);
        let ph = cap_phosphor(&mut c);
        ph.volume_fraction = None;
        ph.weight_fraction = Some(w);
        ph.density_g_per_cm3 = Some(4.55);
        ph.binder_density_g_per_cm3 = Some(1.1);
        let by_weight = cap_grains(&c).unwrap();
        for k in 0..by_volume.mu_s_per_mm.len() {
            assert!((by_weight.mu_s_per_mm[k] / by_volume.mu_s_per_mm[k] - 1.0).abs() < 1e-12);
        }
        // the same absorption as k = alpha lambda / (4 pi), written per bin as a constant
        let scene = build_scene(&led(&[])).unwrap();
        let kb = scene.grid.bin_of(450.0).unwrap();
        let mut c = led(&[]);
        let ph = cap_phosphor(&mut c);
        let alpha = by_volume.mie.as_ref().unwrap().spec.k_particle[kb]
            / (scene.grid.centre_nm(kb) * 1e-6 / (4.0 * PI));
        ph.absorption_per_mm = Some(crate::config::SpectrumConfig::Constant(alpha));
        let a = cap_grains(&c).unwrap();
        let ph = cap_phosphor(&mut c);
        ph.absorption_per_mm = None;
        let k450 = alpha * 450e-6 / (4.0 * PI);
        ph.extinction_index = Some(crate::config::SpectrumConfig::Constant(k450));
        let b = cap_grains(&c).unwrap();
        // equal at the bin whose centre is where k was converted (450 nm if it is a centre)
        let kc = scene.grid.centre_nm(kb);
        println!("bin centre {kc} nm");
        let ka = a.mie.as_ref().unwrap().spec.k_particle[kb];
        let kk = b.mie.as_ref().unwrap().spec.k_particle[kb];
        assert!((ka * 450.0 / kc - kk).abs() < 1e-12 * kk, "{ka} vs {kk}");
    }

    #[test]
    fn refusals_name_the_field() {
        let e = err(&["cap.phosphor.g=0.8"]);
        assert!(
            e.contains("body.cap.phosphor.g") && e.contains("phase = \"hg\""),
            "{e}"
        );
        let e = err(&["cap.phosphor.weight_fraction=0.3"]);
        assert!(
            e.contains("body.cap.phosphor.weight_fraction") && e.contains("exactly one"),
            "{e}"
        );
        let e = err(&["cap.phosphor.optics=\"geometric\""]);
        assert!(e.contains("body.cap.phosphor.phase"), "{e}");
        let e = err(&[
            "cap.phosphor.optics=\"geometric\"",
            "cap.phosphor.phase=\"hg\"",
        ]);
        assert!(
            e.contains("body.cap.phosphor.g") && e.contains("missing"),
            "{e}"
        );
        let e = err(&[
            "cap.phosphor.geometric_std=1.3",
            "cap.phosphor.size_distribution=\"monodisperse\"",
        ]);
        assert!(e.contains("body.cap.phosphor.size_distribution"), "{e}");
        let e = err(&["cap.phosphor.span=1.0"]);
        assert!(e.contains("log-normal is given by"), "{e}");
        let e = err(&["cap.phosphor.extinction_index=1e-3"]);
        assert!(
            e.contains("body.cap.phosphor.extinction_index") && e.contains("at most one"),
            "{e}"
        );
        let e = err(&["cap.phosphor.diameter_um=1e5"]);
        assert!(e.contains("body.cap.phosphor.diameter_um"), "{e}");
        let e = err(&["cap.phosphor.geometric_std=0.9"]);
        assert!(
            e.contains("body.cap.phosphor.geometric_std") && e.contains("sigma_g"),
            "{e}"
        );
    }

    #[test]
    fn lognormal_powder_by_d50_and_span_builds() {
        let mut c = led(&[]);
        let ph = cap_phosphor(&mut c);
        ph.diameter_um = None;
        ph.d50_um = Some(15.0);
        ph.span = Some(0.8);
        let start = std::time::Instant::now();
        let g = cap_grains(&c).unwrap();
        println!(
            "log-normal LED grains with tables: {:.2} s, {} angles",
            start.elapsed().as_secs_f64(),
            match &g.phase {
                PhaseModel::Table(t) => t.cos_grid().len(),
                _ => 0,
            }
        );
        let o = g.mie.as_ref().unwrap();
        assert!(matches!(
            o.spec.distribution,
            SizeDistribution::LogNormal { .. }
        ));
        // a spread of sizes keeps g near the monodisperse one of the same d50
        let mono = cap_grains(&led(&[])).unwrap();
        let mo = mono.mie.as_ref().unwrap();
        for k in (0..o.g.len()).step_by(8) {
            assert!(
                (o.g[k] - mo.g[k]).abs() < 0.03,
                "bin {k}: {} vs {}",
                o.g[k],
                mo.g[k]
            );
        }
    }

    #[test]
    fn led_with_mie_tables_keeps_the_books() {
        // A whole (small) run of the LED with per-bin phase tables: the mixture reweighting
        // is booked, so the ledger closes to rounding.
        for estimator in ["polychromatic", "monochromatic"] {
            let c = led(&[
                "run.photons=4096",
                &format!("run.estimator=\"{estimator}\""),
            ]);
            let scene = build_scene(&c).unwrap();
            let stop = AtomicBool::new(false);
            let r = run_pipeline(&scene, 2, 0..4, &stop, &|_| {});
            let imb = crate::report::summary::relative_imbalance(&r.tally);
            println!("{estimator}: relative imbalance {imb:e}");
            assert!(imb.abs() < 1e-9, "{estimator}: {imb:e}");
        }
    }
}
