//! Tests of `grains`: the LED's grains against closed forms, equivalent inputs, refusals.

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
        scene.media[1].refractive_index,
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
    println!("Mie g over the grid: {lo:.4} to {hi:.4}; scattering-weighted (phase = hg): {hg:.4}");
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
