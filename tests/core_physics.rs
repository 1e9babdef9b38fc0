//! Whole runs against known answers: Beer-Lambert, Fresnel, the critical angle,
//! Lambert's law of the emitter, isotropic re-emission, and what the LED must show.
//! Tolerances are |z| < 4 from the estimator's own standard error, with fixed seeds.

mod common;
use common::*;
use fluoray::stats::chi2::chi2_test;

#[test]
fn beer_lambert_transmission_of_a_pure_absorber() {
    let text = format!(
        "{PENCIL_UP}
[run]
photons = 40000
[body.slab]
shape = \"slab\"
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.0
absorption_per_mm = 2.0
[detector.top]
kind = \"surface_spectrum\"
body = \"slab\"
face = \"top\"
"
    );
    let scene = scene_from_toml(&text, &[]).unwrap();
    let r = run(&scene, 2);
    let (t, se) = figure_power(&scene, &r, "top");
    let expect = (-2.0f64 * 0.5).exp();
    // binomial error of an analog estimate, checked against the tally's own
    let binom = (expect * (1.0 - expect) / 40000.0).sqrt();
    assert!(
        (se / binom - 1.0).abs() < 0.3,
        "se {se} vs binomial {binom}"
    );
    let z = (t - expect) / se;
    assert!(z.abs() < 4.0, "T = {t} +- {se}, expected {expect}, z = {z}");
}

#[test]
fn fresnel_reflectance_at_normal_incidence_is_four_percent() {
    // light entering a thick, strongly absorbing n = 1.5 slab never returns: all that
    // escapes upward is the front-face reflection R = ((1.5-1)/(1.5+1))^2 = 0.04
    let text = r#"
[run]
photons = 50000
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 500.0, fwhm_nm = 20.0 } }
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 1.0
refractive_index = 1.5
absorption_per_mm = 100.0
"#;
    let scene = scene_from_toml(text, &[]).unwrap();
    let r = run(&scene, 2);
    let (rf, se) = figure_power(&scene, &r, "escaped");
    let z = (rf - 0.04) / se;
    assert!(z.abs() < 4.0, "R = {rf} +- {se}, z = {z}");
}

#[test]
fn no_light_escapes_past_the_critical_angle() {
    // isotropic point emitter in a clear n = 1.5 slab: only the escape cones get out, and
    // all of them eventually do, whatever the Fresnel reflections: 1 - cos(theta_c)
    let text = r#"
[run]
photons = 40000
max_bounces = 200
[source.point]
kind = "point"
position_mm = [0.0, 0.0, 0.3]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 500.0, fwhm_nm = 20.0 } }
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 1.0
refractive_index = 1.5
"#;
    let scene = scene_from_toml(text, &[]).unwrap();
    let r = run(&scene, 2);
    let (esc, se) = figure_power(&scene, &r, "escaped");
    let expect = 1.0 - (1.0f64 - 1.0 / 2.25).sqrt();
    assert!((expect - 0.254644).abs() < 1e-6);
    let z = (esc - expect) / se;
    assert!(
        z.abs() < 4.0,
        "escaped {esc} +- {se}, expected {expect}, z = {z}"
    );
    // the trapped rest is cut at the bounce limit and booked, so the ledger still closes
    let lost = r.tally.ledger_value(fluoray::tally::LedgerTerm::Lost);
    assert!((esc + lost - 1.0).abs() < 1e-9);
}

#[test]
fn rectangle_emitter_obeys_lamberts_cosine_law() {
    let text = r#"
[run]
photons = 100000
[source.die]
kind = "rectangle"
size_mm = [1.0, 1.0]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 455.0, fwhm_nm = 22.0 } }
[detector.escape]
kind = "escape_angle"
bins = 36
"#;
    let scene = scene_from_toml(text, &[]).unwrap();
    let r = run(&scene, 2);
    let (_, slot) = scene.layout.detector("escape").unwrap();
    let n = scene.run.photons as f64;
    let w = 1.0 / n;
    let mut observed = Vec::new();
    let mut expected = Vec::new();
    for a in 0..18 {
        let b = slot.first_block + a;
        let p: f64 = r.tally.block(b).iter().sum();
        observed.push((p / w).round());
        let (lo, hi) = (
            (a as f64 * 5.0).to_radians(),
            ((a + 1) as f64 * 5.0).to_radians(),
        );
        // Lambertian: P(theta < t) = sin^2 t
        expected.push(n * (hi.sin().powi(2) - lo.sin().powi(2)));
    }
    let res = chi2_test(&observed, &expected, 5.0, 0.01, 1);
    assert!(res.passed, "p = {}\n{}", res.p_value, res.table);
}

#[test]
fn re_emission_is_isotropic() {
    use fluoray::medium::{HenyeyGreenstein, Medium};
    use fluoray::photon::{ExitBatch, Fate, PhotonBatch};
    // polychromatic rows on the uniform grid (the bundled LED runs monochromatic on a colour
    // grid): bin 5 is blue, bins 0..5 bluer still
    let mut scene = led(&[
        "run.photons=1",
        "run.estimator=\"polychromatic\"",
        "grid.placement=\"uniform\"",
    ]);
    // a medium that only absorbs into the phosphor: every collision re-emits
    let nb = scene.grid.bins;
    let fl = scene.media[1].fluorescence.clone();
    scene.media[1] = Medium::from_coefficients(
        1.5,
        &vec![0.0; nb],
        &vec![1.0; nb],
        &vec![0.0; nb],
        fluoray::medium::PhaseModel::Hg(HenyeyGreenstein::new(0.9).unwrap()),
        fl,
    );
    let mut batch = PhotonBatch::new(nb);
    let n = 100_000;
    for p in 0..n {
        let rng = fluoray::rng::BatchRng::for_photon(5, p as u64);
        let pos = glam::DVec3::new(0.0, 0.0, 0.1);
        let i = batch.push(pos, glam::DVec3::Z, 1.0, 0, 1, p as u32, rng);
        let row = batch.row_mut(i);
        row[5] = 1.0; // blue, absorbed
        batch.fate[i] = Fate::Collided;
    }
    let mut exits = ExitBatch::default();
    exits.reset(nb, 0, n as u64, 256);
    let mut scratch = Vec::new();
    fluoray::systems::interact::interact(&mut batch, &scene, &mut exits, &mut scratch);
    let edges: Vec<f64> = (0..=20).map(|i| -1.0 + 0.1 * i as f64).collect();
    let cos = fluoray::stats::chi2::histogram(batch.dir.iter().map(|d| d.z), &edges);
    let phi_edges: Vec<f64> = (0..=20)
        .map(|i| -std::f64::consts::PI + 0.1 * std::f64::consts::PI * i as f64)
        .collect();
    let phi = fluoray::stats::chi2::histogram(batch.dir.iter().map(|d| d.y.atan2(d.x)), &phi_edges);
    let flat = vec![n as f64 / 20.0; 20];
    for (name, obs) in [("cos theta", cos), ("azimuth", phi)] {
        let res = chi2_test(&obs, &flat, 5.0, 0.01, 2);
        assert!(res.passed, "{name}: p = {}\n{}", res.p_value, res.table);
    }
    // and every packet left the blue: the Stokes rule
    assert!(batch
        .spectrum
        .chunks(nb)
        .all(|row| row[..5].iter().all(|&s| s == 0.0)));
}
