//! Dispersion, n(lambda) per body (docs/model.md, "Dispersion"): every bin refracts with its
//! own index under each estimator (a right-angle prism's exit directions, a refracted beam's
//! Fresnel split per bin, the escape cone of a plate per bin), the estimators agree on a
//! dispersive scattering slab, tallies do not depend on the engine or the thread count, and
//! the new fields are refused with their dotted path and reason.

mod common;

use common::{run, scene_from_toml};
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::optics::fresnel::fresnel_unpolarised;
use fluoray::pipeline::RunResult;
use fluoray::scene::Scene;
use fluoray::tally::LedgerTerm;

const ESTIMATORS: [&str; 3] = ["monochromatic", "polychromatic", "hero"];

/// A fictitious glass of strong dispersion (Cauchy): n = 1.35 at 400 nm, 1.316 at 700 nm.
const CAUCHY: &str = "refractive_index = { cauchy = { a = 1.30, b_nm2 = 8000.0 } }";

/// A pencil beam at 70 degrees from the normal on the top of a tall box: it enters the top
/// and meets the +x side, a right-angle prism of the Cauchy glass.
const PRISM: &str = r#"
[run]
photons = 20000
seed = 11
estimator = "ESTIMATOR"
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 6
[source.beam]
kind = "pencil"
position_mm = [-1.5, 0.0, 10.2]
direction = [0.9396926207859083, 0.0, -0.3420201433256687]
power_w = 1.0
spectrum = 1.0
[body.prism]
shape = "box"
size_mm = [2.0, 2.0]
z_min_mm = 0.0
z_max_mm = 10.0
INDEX
[detector.angles]
kind = "escape_angle"
bins = 1800
"#;

fn scene(template: &str, estimator: &str, index: &str) -> Scene {
    scene_with(template, estimator, index, &[])
}

fn scene_with(template: &str, estimator: &str, index: &str, overrides: &[&str]) -> Scene {
    let text = template
        .replace("ESTIMATOR", estimator)
        .replace("INDEX", index);
    scene_from_toml(&text, overrides).expect("the test scene builds")
}

/// The source's power in bin `k`, W (the expectation every estimator's emission has).
fn source_power(s: &Scene, k: usize) -> f64 {
    s.sources[0].spectrum[k] * s.sources[0].power_w
}

/// The escape_angle bins (of `bins` over 0-180 degrees) that polar angle `theta` (radians)
/// may fall in: its own, and a neighbour where it lies within rounding of an edge.
fn angle_bins(theta: f64, bins: usize) -> Vec<usize> {
    let at = |t: f64| ((t / std::f64::consts::PI * bins as f64) as usize).min(bins - 1);
    let mut v = vec![at(theta - 1e-9), at(theta), at(theta + 1e-9)];
    v.dedup();
    v
}

/// Power per (angle bin, spectral bin) of an escape_angle detector.
fn angle_cells(scene: &Scene, r: &RunResult, name: &str) -> Vec<Vec<f64>> {
    let slot = scene.layout.detector(name).unwrap().1;
    (0..slot.blocks)
        .map(|b| r.tally.block(slot.first_block + b))
        .collect()
}

#[test]
fn a_right_angle_prism_sends_each_bin_out_along_snells_law() {
    // directions inside the box are (+-sin t, 0, +-cos t) with sin t = sin 70deg / n: light
    // leaves the top or bottom at 70 or 110 degrees from +z, a side at acos(+-sqrt(n^2 -
    // sin^2 70deg)); nothing else is possible, so each bin's power lies in those four
    // angle bins alone (deterministic: only rounding decides the bin)
    let sin_i = 70f64.to_radians().sin();
    for est in ESTIMATORS {
        let s = scene(PRISM, est, CAUCHY);
        let r = run(&s, 2);
        let cells = angle_cells(&s, &r, "angles");
        let bins = cells.len();
        let mut side_bins = Vec::new();
        for k in 0..s.grid.bins {
            let n = s.media[1].index_per_bin[k];
            let side = (n * n - sin_i * sin_i).sqrt();
            assert!(side < 1.0, "the side face must transmit in bin {k}");
            let mut allowed = Vec::new();
            for theta in [
                70f64.to_radians(),
                110f64.to_radians(),
                side.acos(),
                (-side).acos(),
            ] {
                allowed.extend(angle_bins(theta, bins));
            }
            for (b, row) in cells.iter().enumerate() {
                assert!(
                    row[k] == 0.0 || allowed.contains(&b),
                    "{est}, bin {k} (n = {n}): {} W at {:.2} deg, outside Snell's directions",
                    row[k],
                    (b as f64 + 0.5) * 180.0 / bins as f64
                );
            }
            // the refracted exit downwards through the side face carries power
            let down = angle_bins((-side).acos(), bins);
            let p: f64 = down.iter().map(|&b| cells[b][k]).sum();
            assert!(p > 0.0, "{est}: nothing left bin {k} through the side");
            side_bins.push(down[0]);
            if k == 0 {
                println!("{est}: prism exits (deg below the horizon, n):");
            }
            println!(
                "  {:.0} nm: n = {n:.5}, exit {:.3} deg, in angle bin {} ({:.3} W)",
                s.lambda_nm[k],
                90.0 - side.acos().to_degrees(),
                down[0],
                p
            );
        }
        // dispersion: the exit angle moves monotonically with wavelength across angle bins
        assert!(
            side_bins.windows(2).all(|w| w[1] < w[0]),
            "{est}: {side_bins:?}"
        );
    }
}

/// A pencil beam at 60 degrees onto a semi-infinite clear slab of N-BK7 (z < 0): the
/// refracted light travels to infinity along its refracted direction.
const HALF_SPACE: &str = r#"
[run]
photons = 60000
seed = 12
estimator = "ESTIMATOR"
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 6
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.8660254037844386, 0.0, -0.5]
power_w = 1.0
spectrum = 1.0
[body.glass]
shape = "slab"
z_min_mm = -inf
z_max_mm = 0.0
INDEX
[detector.angles]
kind = "escape_angle"
bins = 3600
"#;

/// SCHOTT N-BK7 Sellmeier coefficients (SCHOTT optical glass data sheet, N-BK7 517642).
const BK7: &str = "refractive_index = { sellmeier = { b = [1.03961212, 0.231792344, \
                   1.01046945], c_um2 = [0.00600069867, 0.0200179144, 103.560653] } }";

#[test]
fn a_refracted_beam_splits_by_fresnel_and_bends_by_snell_in_every_bin() {
    // per bin: the power at 180 deg - theta_t(lambda) is the Fresnel transmittance, that at
    // 60 deg the reflectance (|z| < 4 from the cells' standard errors), and nothing else
    let theta_i = 60f64.to_radians();
    let mut worst = 0.0f64;
    for est in ESTIMATORS {
        let s = scene(HALF_SPACE, est, BK7);
        let r = run(&s, 2);
        let slot = s.layout.detector("angles").unwrap().1;
        let bins = slot.blocks;
        let mut refracted_bins = Vec::new();
        for k in 0..s.grid.bins {
            let n = s.media[1].index_per_bin[k];
            let theta_t = (theta_i.sin() / n).asin();
            let rf = fresnel_unpolarised(theta_i.cos(), 1.0, n);
            let down = angle_bins(std::f64::consts::PI - theta_t, bins);
            let up = angle_bins(theta_i, bins);
            let mut seen = 0.0;
            for (angles, expect) in [(&down, 1.0 - rf), (&up, rf)] {
                let cell = |b: usize| r.tally.cell((slot.first_block + b) * s.grid.bins + k);
                let value: f64 = angles.iter().map(|&b| cell(b).value).sum();
                let se: f64 = angles
                    .iter()
                    .map(|&b| cell(b).std_error.powi(2))
                    .sum::<f64>()
                    .sqrt();
                let want = expect * source_power(&s, k);
                let z = (value - want) / se;
                worst = worst.max(z.abs());
                println!(
                    "{est} {:.0} nm: n = {n:.5}, theta_t = {:.4} deg, {:.5} vs {:.5}, z = {z:.2}",
                    s.lambda_nm[k],
                    theta_t.to_degrees(),
                    value / source_power(&s, k),
                    expect
                );
                assert!(z.abs() < 4.0, "{est}, bin {k}: z = {z}");
                seen += value;
            }
            let all: f64 = (0..bins)
                .map(|b| r.tally.block(slot.first_block + b)[k])
                .sum();
            assert!(
                (all - seen).abs() <= 1e-12 * all,
                "{est}, bin {k}: power off Snell's and the mirror's directions"
            );
            refracted_bins.push(down[0]);
        }
        // normal dispersion: shorter wavelengths bend more (nearer the normal, 180 deg);
        // N-BK7 bends 425 and 675 nm 0.28 degrees apart, so neighbours may share a cell
        assert!(
            refracted_bins.windows(2).all(|w| w[1] <= w[0])
                && refracted_bins[0] > refracted_bins[refracted_bins.len() - 1],
            "{refracted_bins:?}"
        );
    }
    println!("largest |z| = {worst:.2}");
}

/// An isotropic emitter at the mid-plane of a wide clear plate of the Cauchy glass.
const PLATE: &str = r#"
[run]
photons = 120000
seed = 13
estimator = "ESTIMATOR"
max_bounces = 300
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 6
[source.point]
kind = "point"
position_mm = [0.0, 0.0, 1.0]
power_w = 1.0
spectrum = 1.0
[body.plate]
shape = "box"
size_mm = [20.0, 20.0]
z_min_mm = 0.0
z_max_mm = 2.0
INDEX
[detector.faces]
kind = "box_faces"
body = "plate"
"#;

#[test]
fn the_escape_cone_of_a_plate_follows_the_index_of_each_bin() {
    // top and bottom each send (1 - cos theta_c(lambda)) / 2 of bin lambda's power, with
    // sin theta_c = 1 / n(lambda) (configs/validation/lsc_plate_escape_cone.toml, per bin)
    let mut worst = 0.0f64;
    for est in ["monochromatic", "polychromatic"] {
        let s = scene(PLATE, est, CAUCHY);
        let r = run(&s, 2);
        let slot = s.layout.detector("faces").unwrap().1;
        for k in 0..s.grid.bins {
            let n = s.media[1].index_per_bin[k];
            let expect = (1.0 - (1.0 - 1.0 / (n * n)).sqrt()) / 2.0;
            // box_faces blocks: 2 f + diffuse, top f = 4, bottom f = 5 (no scattering: all
            // light is direct)
            for (face, f) in [("top", 4), ("bottom", 5)] {
                let c = r.tally.cell((slot.first_block + 2 * f) * s.grid.bins + k);
                let z = (c.value - expect * source_power(&s, k)) / c.std_error;
                worst = worst.max(z.abs());
                println!(
                    "{est} {:.0} nm {face}: n = {n:.5}, {:.5} vs {expect:.5}, z = {z:.2}",
                    s.lambda_nm[k],
                    c.value / source_power(&s, k)
                );
                assert!(z.abs() < 4.0, "{est}, bin {k}, {face}: z = {z}");
            }
        }
        let collapses = r.tally.ledger_value(LedgerTerm::DispersionCollapses);
        println!(
            "{est}: collapses per photon {}",
            collapses / r.tally.photons as f64
        );
    }
    println!("largest |z| = {worst:.2}");
}

/// A scattering, absorbing slab of N-BK7 under an oblique pencil beam.
const SLAB: &str = r#"
[run]
photons = 60000
seed = 14
estimator = "ESTIMATOR"
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 6
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.5, 0.0, -0.8660254037844386]
power_w = 1.0
spectrum = 1.0
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.5
INDEX
absorption_per_mm = { gaussian = { peak_nm = 520.0, fwhm_nm = 80.0, peak = 0.8 } }
[body.slab.scattering]
mu_s_per_mm = 3.0
g = 0.6
[detector.up]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.down]
kind = "escape_hemisphere"
hemisphere = "down"
"#;

/// Per bin, the power escaping into detector `name` (direct plus diffuse) and its standard
/// error.
fn hemisphere(s: &Scene, r: &RunResult, name: &str) -> Vec<(f64, f64)> {
    let slot = s.layout.detector(name).unwrap().1;
    (0..s.grid.bins)
        .map(|k| {
            let c = |b: usize| r.tally.cell((slot.first_block + b) * s.grid.bins + k);
            let (a, b) = (c(0), c(1));
            // direct and diffuse are each photon's one or the other: the errors add at most
            // in quadrature plus their covariance, which is negative; quadrature bounds it
            (
                a.value + b.value,
                (a.std_error.powi(2) + b.std_error.powi(2)).sqrt(),
            )
        })
        .collect()
}

#[test]
fn the_estimators_agree_on_a_dispersive_scattering_slab() {
    // each estimator on its own seed: with one seed, a monochromatic photon and a
    // polychromatic packet draw their bin from the same uniform and share much of a path,
    // and the independent errors below would overstate the spread of the difference
    let runs: Vec<(Scene, RunResult)> = ESTIMATORS
        .iter()
        .zip(["run.seed=14", "run.seed=15", "run.seed=16"])
        .map(|(est, seed)| {
            let s = scene_with(SLAB, est, BK7, &[seed]);
            let r = run(&s, 2);
            (s, r)
        })
        .collect();
    let mut worst = 0.0f64;
    for det in ["up", "down"] {
        let mono = hemisphere(&runs[0].0, &runs[0].1, det);
        for (est, (s, r)) in ESTIMATORS.iter().zip(&runs).skip(1) {
            let other = hemisphere(s, r, det);
            for k in 0..s.grid.bins {
                let (a, ea) = mono[k];
                let (b, eb) = other[k];
                let z = (b - a) / (ea * ea + eb * eb).sqrt();
                worst = worst.max(z.abs());
                println!(
                    "{det} {:.0} nm: mono {a:.5} +- {ea:.5}, {est} {b:.5} +- {eb:.5}, z = {z:.2}",
                    s.lambda_nm[k]
                );
                assert!(z.abs() < 4.0, "{det}, bin {k}, {est} against mono: z = {z}");
            }
        }
    }
    for (est, (_, r)) in ESTIMATORS.iter().zip(&runs) {
        let c = r.tally.ledger_value(LedgerTerm::DispersionCollapses) / r.tally.photons as f64;
        println!("{est}: collapses per photon {c:.4}");
        if *est == "monochromatic" {
            assert_eq!(c, 0.0, "a one-bin photon never collapses");
        } else {
            // once, at the slab's top: it then carries one bin and never needs to again
            assert!((c - 1.0).abs() < 1e-12, "{est}: {c} collapses per photon");
        }
    }
    println!("largest |z| = {worst:.2}");
}

#[test]
fn dispersive_tallies_do_not_depend_on_the_engine_or_threads() {
    for est in ESTIMATORS {
        let mut digests = Vec::new();
        for batch_size in ["256", "1024"] {
            let ov = [
                "run.photons=5000".to_string(),
                format!("run.batch_size={batch_size}"),
            ];
            let ov: Vec<&str> = ov.iter().map(String::as_str).collect();
            let s = scene_with(SLAB, est, BK7, &ov);
            for (engine, threads) in [
                (Engine::Pipeline, 1),
                (Engine::Pipeline, 3),
                (Engine::Scalar, 2),
            ] {
                let t = trace(&s, TraceOptions::new(engine, threads)).tally;
                assert_eq!(t.photons, 5000);
                digests.push(fluoray::tally::tally_digest(&t));
            }
        }
        assert!(
            digests.iter().all(|d| *d == digests[0]),
            "{est}: {digests:?}"
        );
    }
}

#[test]
fn without_dispersion_nothing_collapses_and_the_index_is_one_number() {
    // the same slab with a plain index, and with a CSV that is flat: no collapse is drawn
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("flat.csv");
    std::fs::write(&csv, "nm,n\n380,1.5\n720,1.5\n").unwrap();
    for index in [
        "refractive_index = 1.5".to_string(),
        format!("refractive_index = \"{}\"", csv.display()),
    ] {
        let s = scene(SLAB, "polychromatic", &index);
        assert!(!s.media[1].dispersive && s.media[1].refractive_index == 1.5);
        let r = run(&s, 2);
        assert_eq!(r.tally.ledger_value(LedgerTerm::DispersionCollapses), 0.0);
    }
}

/// The slab with its index line replaced by `index` is refused (exit code 2) naming `field`
/// and `reason`; returns the message.
fn refused(index: &str, field: &str, reason: &str) -> String {
    let text = SLAB
        .replace("ESTIMATOR", "polychromatic")
        .replace("INDEX", index);
    let Err(e) = scene_from_toml(&text, &[]) else {
        panic!("{index} is refused");
    };
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2, "{msg}");
    assert!(msg.contains(field), "'{field}' not in: {msg}");
    assert!(msg.contains(reason), "'{reason}' not in: {msg}");
    println!("{index}\n  -> {msg}");
    msg
}

#[test]
fn every_dispersion_field_is_refused_with_its_path_and_reason() {
    let f = "body.slab.refractive_index";
    refused("refractive_index = 0.9", f, "must be >= 1");
    refused(
        "refractive_index = { cauchy = { a = 0.95, b_nm2 = 4000.0 } }",
        f,
        "cauchy gives n = 0.97",
    );
    refused(
        "refractive_index = { cauchy = { a = nan, b_nm2 = 4000.0 } }",
        "body.slab.refractive_index.cauchy",
        "must be finite",
    );
    refused(
        "refractive_index = { sellmeier = { b = [1.0], c_um2 = [0.25] } }",
        "body.slab.refractive_index.sellmeier.c_um2",
        "pole at 500.0 nm",
    );
    refused(
        "refractive_index = { sellmeier = { b = [1.0, 0.2], c_um2 = [0.01] } }",
        "body.slab.refractive_index.sellmeier",
        "give 1 to 3 terms",
    );
    refused(
        "refractive_index = { sellmeier = { b = [1.0], c_um2 = [-0.01] } }",
        "body.slab.refractive_index.sellmeier",
        "c_um2 finite and >= 0",
    );
    // between two poles n^2 < 0: no real index
    refused(
        "refractive_index = { sellmeier = { b = [-2.0], c_um2 = [0.01] } }",
        f,
        "sellmeier gives n = NaN",
    );
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.csv");
    std::fs::write(&short, "nm,n\n450,1.5\n700,1.49\n").unwrap();
    refused(
        &format!("refractive_index = \"{}\"", short.display()),
        f,
        "short.csv: covers 450-700 nm but the spectral grid spans 400-700 nm",
    );
    let low = dir.path().join("low.csv");
    std::fs::write(&low, "nm,n\n400,1.2\n700,0.8\n").unwrap();
    refused(
        &format!("refractive_index = \"{}\"", low.display()),
        f,
        "low.csv gives n = 0.966",
    );
    refused(
        &format!(
            "refractive_index = \"{}\"",
            dir.path().join("none.csv").display()
        ),
        f,
        "none.csv",
    );
    // the world's index is read the same way
    let text = SLAB
        .replace("ESTIMATOR", "polychromatic")
        .replace("INDEX", "refractive_index = 1.5")
        .replace(
            "[run]",
            "[world]\nrefractive_index = { cauchy = { a = 0.9, b_nm2 = 1.0 } }\n[run]",
        );
    let Err(e) = scene_from_toml(&text, &[]) else {
        panic!("a world index below 1 is refused");
    };
    let msg = e.to_string();
    assert!(
        msg.contains("world.refractive_index: cauchy gives n = 0.9"),
        "{msg}"
    );
}

#[test]
fn a_dispersive_world_bends_each_bin_too() {
    // a dispersive surrounding medium around a plain slab: its dispersion alone makes
    // packets collapse, and each bin bends by its own relative index
    let text = HALF_SPACE
        .replace("ESTIMATOR", "polychromatic")
        .replace("INDEX", "refractive_index = 1.5")
        .replace(
            "[run]",
            "[world]\nrefractive_index = { cauchy = { a = 1.30, b_nm2 = 8000.0 } }\n[run]",
        );
    let s = scene_from_toml(&text, &[]).unwrap();
    assert!(s.media[0].dispersive && !s.media[1].dispersive);
    let r = run(&s, 2);
    let slot = s.layout.detector("angles").unwrap().1;
    let cells = angle_cells(&s, &r, "angles");
    let sin_i = 60f64.to_radians().sin();
    for k in 0..s.grid.bins {
        let n0 = s.media[0].index_per_bin[k];
        let theta_t = (n0 * sin_i / 1.5).asin();
        let down = angle_bins(std::f64::consts::PI - theta_t, slot.blocks);
        let there: f64 = down.iter().map(|&b| cells[b][k]).sum();
        let below: f64 = cells[slot.blocks / 2..].iter().map(|row| row[k]).sum();
        assert!(
            there > 0.0 && (there - below).abs() <= 1e-12 * below,
            "bin {k}"
        );
    }
    assert!(r.tally.ledger_value(LedgerTerm::DispersionCollapses) >= r.tally.photons as f64);
}
