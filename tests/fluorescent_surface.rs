//! Fluorescent (bispectral) surfaces and `characterise` (docs/model.md, "Fluorescent
//! surfaces"): matrices that break the energy or Stokes bounds are refused at load with the
//! file, field and reason; an identity matrix is today's reflector; a film's reflected and
//! transmitted spectra match row-times-matrix with both estimators (|z| < 4, fixed seeds);
//! the ledger closes and its surface flows are the escaping light; characterise returns
//! R + T = 1 for a lossless film and the known optics of absorbing and scattering slabs.

mod common;
use common::*;
use fluoray::characterise::{characterise, CharacteriseRequest, Incidence};
use fluoray::report::summary::relative_imbalance;
use fluoray::scene::Scene;
use fluoray::tally::LedgerTerm;
use std::path::{Path, PathBuf};

/// Four 50 nm bins, 450-650 nm (centres 475, 525, 575, 625 nm).
const GRID: &str = "[grid]\nlo_nm = 450.0\nhi_nm = 650.0\nbins = 4\n";
const CENTRES: [f64; 4] = [475.0, 525.0, 575.0, 625.0];

/// A film: each bin reflects 0.3 and transmits 0.2 in itself and sends 0.1 reflected and
/// 0.1 transmitted to each of the next two bins (Stokes-obeying, 0.1 or more absorbed).
fn film_matrix() -> (Vec<f64>, Vec<f64>) {
    let n = 4;
    let (mut r, mut t) = (vec![0.0; n * n], vec![0.0; n * n]);
    for k in 0..n {
        r[k * n + k] = 0.3;
        t[k * n + k] = 0.2;
        for j in k + 1..n.min(k + 3) {
            r[k * n + j] = 0.1;
            t[k * n + j] = 0.1;
        }
    }
    (r, t)
}

fn csv(r: &[f64], t: Option<&[f64]>) -> String {
    fluoray::fluorescence::BinnedMatrix {
        centres_nm: CENTRES.to_vec(),
        reflected: r.to_vec(),
        transmitted: t.map(<[f64]>::to_vec),
    }
    .to_csv(&[])
}

/// Write `toml` and `matrix` (as m.csv) into a fresh directory; returns the config's path.
fn write_scene(dir: &Path, toml: &str, matrix: &str) -> PathBuf {
    std::fs::write(dir.join("m.csv"), matrix).unwrap();
    let p = dir.join("scene.toml");
    std::fs::write(&p, toml).unwrap();
    p
}

fn load(dir: &Path, toml: &str, matrix: &str, ov: &[&str]) -> Result<Scene, fluoray::Error> {
    let p = write_scene(dir, toml, matrix);
    let ov: Vec<String> = ov.iter().map(|s| s.to_string()).collect();
    fluoray::scene::load(&p, &ov)
}

/// A pencil beam straight down (flat spectrum, 1 W) onto a film disc at z = 0 and nothing
/// else: every photon meets the film once, then escapes up or down.
fn beam_on_film(photons: u64, estimator: &str) -> String {
    format!(
        "[run]\nphotons = {photons}\nseed = 5\nestimator = \"{estimator}\"\n{GRID}
[source.beam]
kind = \"pencil\"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[surface.film]
shape = \"disc\"
position_mm = [0.0, 0.0, 0.0]
radius_mm = 5.0
reflection = \"diffuse\"
[surface.film.bispectral]
matrix = \"m.csv\"
[detector.up]
kind = \"escape_hemisphere\"
hemisphere = \"up\"
[detector.down]
kind = \"escape_hemisphere\"
hemisphere = \"down\"
"
    )
}

/// Power per bin (and its standard error) escaping into hemisphere detector `name`: its
/// diffuse block (a diffuse surface makes every packet diffuse).
fn diffuse_cells(scene: &Scene, r: &fluoray::pipeline::RunResult, name: &str) -> Vec<(f64, f64)> {
    let nb = scene.grid.bins;
    let (_, d) = scene.layout.detector(name).unwrap();
    (0..nb)
        .map(|j| {
            let e = r.tally.cell((d.first_block + 1) * nb + j);
            (e.value, e.std_error)
        })
        .collect()
}

fn input_error(dir: &Path, toml: &str, matrix: &str) -> String {
    match load(dir, toml, matrix, &[]) {
        Ok(_) => panic!("accepted:\n{matrix}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
    }
}

#[test]
fn matrices_beyond_the_bounds_are_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let toml = beam_on_film(10, "polychromatic");
    let field = "surface.film.bispectral.matrix";
    let (r, t) = film_matrix();
    // more out than in: incident 525 nm reflects 0.7 more in place
    let mut gain = r.clone();
    gain[5] += 0.7;
    let e = input_error(dir.path(), &toml, &csv(&gain, Some(&t)));
    assert!(
        e.contains("scene.toml") && e.contains(field) && e.contains("m.csv"),
        "{e}"
    );
    assert!(e.contains("525.00 nm") && e.contains("more than 1"), "{e}");
    // anti-Stokes: incident 575 nm sent to 525 nm
    let mut anti = r.clone();
    anti[2 * 4 + 1] = 0.05;
    let e = input_error(dir.path(), &toml, &csv(&anti, Some(&t)));
    assert!(e.contains("anti-Stokes") && e.contains(field), "{e}");
    // ... unless the material says so
    let allowed = toml.replace(
        "matrix = \"m.csv\"",
        "matrix = \"m.csv\"\nallow_anti_stokes = true",
    );
    assert!(load(dir.path(), &allowed, &csv(&anti, Some(&t)), &[]).is_ok());
    let mut neg = r.clone();
    neg[0] = -0.01;
    let e = input_error(dir.path(), &toml, &csv(&neg, Some(&t)));
    assert!(e.contains("negative") && e.contains(field), "{e}");
    // a grid the file does not cover
    let wide = toml.replace("lo_nm = 450.0", "lo_nm = 400.0");
    let e = input_error(dir.path(), &wide, &csv(&r, Some(&t)));
    assert!(e.contains("cover") && e.contains(field), "{e}");
    // both a reflectance and a matrix, or neither
    let both = toml.replace(
        "reflection = \"diffuse\"",
        "reflection = \"diffuse\"\nreflectance = 0.5",
    );
    let e = input_error(dir.path(), &both, &csv(&r, Some(&t)));
    assert!(
        e.contains("surface.film.bispectral") && e.contains("not both"),
        "{e}"
    );
    // a malformed file names its line
    let e = input_error(
        dir.path(),
        &toml,
        "way,in_nm,475,525,575,625\nQ,475,0,0,0,0\n",
    );
    assert!(e.contains("m.csv: line 2") && e.contains(field), "{e}");
}

#[test]
fn film_spectra_are_the_row_times_the_matrix_with_both_estimators() {
    let (r, t) = film_matrix();
    let matrix = csv(&r, Some(&t));
    let n = 40_000;
    // expected power per outgoing bin: 1 W spread evenly over the 4 incident bins
    let expect = |m: &[f64], j: usize| (0..4).map(|k| 0.25 * m[k * 4 + j]).sum::<f64>();
    // 2 estimators x 2 detectors x 4 bins, Sidak-corrected to a 4-sigma-like level overall
    let mut cells = Vec::new();
    for est in ["polychromatic", "monochromatic"] {
        let dir = tempfile::tempdir().unwrap();
        let scene = load(dir.path(), &beam_on_film(n, est), &matrix, &[]).unwrap();
        let res = run(&scene, 2);
        for (name, m) in [("up", &r), ("down", &t)] {
            for (j, (v, se)) in diffuse_cells(&scene, &res, name).into_iter().enumerate() {
                let z = (v - expect(m, j)) / se;
                println!(
                    "{est} {name} bin {j}: {v:.5} +- {se:.5}, expected {:.5}, z = {z:.2}",
                    expect(m, j)
                );
                assert!(z.abs() < 4.0, "{est} {name} bin {j}: z = {z}");
                cells.push((est, name, j, v, se));
            }
        }
        // the books close, and the surface's flows are the escaping light (each photon meets
        // the film once); what it does not return is absorbed by it
        let l = |x| res.tally.ledger_value(x);
        assert!(relative_imbalance(&res.tally).abs() < 1e-9);
        let (up, _) = figure_power(&scene, &res, "up");
        let (down, _) = figure_power(&scene, &res, "down");
        assert!((l(LedgerTerm::SurfaceReflected) - up).abs() < 1e-12);
        assert!((l(LedgerTerm::SurfaceTransmitted) - down).abs() < 1e-12);
        assert!((l(LedgerTerm::Absorbed) - (1.0 - up - down)).abs() < 1e-12);
    }
    // and the two estimators agree with each other bin by bin
    for c in 0..8 {
        let (p, m) = (cells[c], cells[c + 8]);
        let z = (p.3 - m.3) / (p.4 * p.4 + m.4 * m.4).sqrt();
        assert!(
            z.abs() < 4.0,
            "{} bin {}: poly {} mono {}",
            p.1,
            p.2,
            p.3,
            m.3
        );
    }
}

/// A point source between two discs (a diffuse floor and a grey specular ceiling) that
/// light bounces between before it escapes past their rims.
fn two_discs(estimator: &str, floor: &str) -> String {
    format!(
        "[run]\nphotons = 30000\nseed = 9\nestimator = \"{estimator}\"\n{GRID}
[source.lamp]
kind = \"point\"
position_mm = [0.0, 0.0, 0.5]
power_w = 1.0
spectrum = 1.0
[surface.floor]
shape = \"disc\"
position_mm = [0.0, 0.0, 0.0]
radius_mm = 2.0
reflection = \"diffuse\"
{floor}
[surface.ceiling]
shape = \"disc\"
position_mm = [0.0, 0.0, 1.0]
radius_mm = 2.0
reflectance = 0.5
reflection = \"specular\"
[detector.escape]
kind = \"escape_angle\"
bins = 6
"
    )
}

#[test]
fn an_identity_matrix_is_the_diffuse_reflector() {
    let eye: Vec<f64> = (0..16)
        .map(|i| if i % 5 == 0 { 1.0 } else { 0.0 })
        .collect();
    let grey: Vec<f64> = eye.iter().map(|x| 0.6 * x).collect();
    let bisp = "[surface.floor.bispectral]\nmatrix = \"m.csv\"";
    for (value, m) in [(1.0, &eye), (0.6, &grey)] {
        for est in ["polychromatic", "monochromatic"] {
            let dir = tempfile::tempdir().unwrap();
            let plain = load(
                dir.path(),
                &two_discs(est, &format!("reflectance = {value}")),
                "",
                &[],
            )
            .unwrap();
            let a = run(&plain, 2);
            let fl = load(dir.path(), &two_discs(est, bisp), &csv(m, None), &[]).unwrap();
            let b = run(&fl, 2);
            assert!(relative_imbalance(&b.tally).abs() < 1e-9);
            let cells = plain.layout.cells();
            for c in 0..cells {
                let (x, y) = (a.tally.cell(c), b.tally.cell(c));
                if est == "polychromatic" {
                    // same random numbers, same arithmetic: the same tally to rounding
                    assert!(
                        (x.value - y.value).abs() <= 1e-12 * x.value.abs().max(1e-300),
                        "cell {c}: {} vs {}",
                        x.value,
                        y.value
                    );
                } else if x.std_error > 0.0 {
                    // the matrix draws its outgoing bin: other streams, equal within errors
                    let z = (x.value - y.value) / x.std_error.hypot(y.std_error);
                    assert!(z.abs() < 4.5, "r = {value}, cell {c}: z = {z}");
                }
            }
            for term in [LedgerTerm::Escaped, LedgerTerm::Absorbed] {
                let (x, y) = (a.tally.ledger(term), b.tally.ledger(term));
                let z = (x.value - y.value) / x.std_error.hypot(y.std_error).max(1e-300);
                assert!(z.abs() < 4.0, "{est} r = {value} {term:?}: z = {z}");
            }
        }
    }
}

/// A film file for characterise: one slab from z 0 to `d_mm` and a fixed grid of `bins`.
fn film_file(dir: &Path, body: &str, photons: u64) -> PathBuf {
    let p = dir.join("film.toml");
    std::fs::write(
        &p,
        format!(
            "[run]\nphotons = {photons}\nseed = 21\n[grid]\nlo_nm = 500.0\nhi_nm = 520.0\nbins = 2\n{body}"
        ),
    )
    .unwrap();
    p
}

fn request(film: PathBuf, incidence: Incidence) -> CharacteriseRequest {
    CharacteriseRequest {
        film,
        incidence,
        photons_per_bin: None,
        seed: None,
        threads: 2,
    }
}

#[test]
fn a_lossless_film_returns_everything() {
    // clear scattering binder, n = 1.5, no absorption anywhere: each packet escapes up or
    // down with its whole weight, so R + T = 1 in every column to rounding
    let dir = tempfile::tempdir().unwrap();
    let film = film_file(
        dir.path(),
        "[body.f]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 0.2\nrefractive_index = 1.5\n[body.f.scattering]\nmu_s_per_mm = 20.0\ng = 0.8\n",
        4000,
    );
    let c = characterise(&request(film, Incidence::Diffuse)).unwrap();
    let m = &c.matrix;
    let t = m.transmitted.as_ref().unwrap();
    for k in 0..2 {
        let total: f64 = (0..2).map(|j| m.reflected[k * 2 + j] + t[k * 2 + j]).sum();
        assert!((total - 1.0).abs() < 1e-9, "column {k}: R + T = {total}");
        // nothing changes colour: the off-diagonal entries are exactly zero
        assert_eq!(m.reflected[k * 2 + (1 - k)], 0.0);
        // diffuse light onto n = 1.5 reflects at least its Fresnel part, 0.0918
        assert!(m.reflected[k * 3] > 0.0918);
    }
}

#[test]
fn an_absorbing_film_transmits_two_e3() {
    // matched index, pure absorber mu_a d = 0.5: diffuse transmission 2 E3(0.5), nothing
    // reflected; E3 by Simpson's rule on 2 E3(x) = 2 int_0^1 mu exp(-x / mu) dmu
    let dir = tempfile::tempdir().unwrap();
    let film = film_file(
        dir.path(),
        "[body.f]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 0.25\nrefractive_index = 1.0\nabsorption_per_mm = 2.0\n",
        40_000,
    );
    let c = characterise(&request(film, Incidence::Diffuse)).unwrap();
    let n = 20_000;
    let h = 1.0 / n as f64;
    let f = |mu: f64| {
        if mu > 0.0 {
            mu * (-0.5 / mu).exp()
        } else {
            0.0
        }
    };
    let simpson: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f(i as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0;
    let expect = 2.0 * simpson;
    let t = c.matrix.transmitted.as_ref().unwrap();
    for k in 0..2 {
        let (v, se) = (t[k * 2 + k], c.transmitted_se[k * 2 + k]);
        let z = (v - expect) / se;
        println!("bin {k}: T = {v:.5} +- {se:.5}, 2 E3(0.5) = {expect:.6}, z = {z:.2}");
        assert!(z.abs() < 4.0, "bin {k}: z = {z}");
        assert_eq!(c.matrix.reflected[k * 2 + k], 0.0);
    }
}

#[test]
fn the_mcml_slab_at_normal_incidence() {
    // van de Hulst's slab as quoted by MCML (configs/validation/mcml_slab.toml): mu_a = 1,
    // mu_s = 9 /mm, g = 0.75, 0.2 mm, matched: R = 0.09739, T = 0.66096
    let dir = tempfile::tempdir().unwrap();
    let film = film_file(
        dir.path(),
        "[body.f]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 0.2\nrefractive_index = 1.0\nabsorption_per_mm = 1.0\n[body.f.scattering]\nmu_s_per_mm = 9.0\ng = 0.75\n",
        100_000,
    );
    let c = characterise(&request(film, Incidence::Normal)).unwrap();
    let t = c.matrix.transmitted.as_ref().unwrap();
    for (what, v, se, reference) in [
        ("R", c.matrix.reflected[0], c.reflected_se[0], 0.09739),
        ("T", t[0], c.transmitted_se[0], 0.66096),
    ] {
        let z = (v - reference) / se;
        println!("{what} = {v:.5} +- {se:.5} (reference {reference}), z = {z:.2}");
        assert!(z.abs() < 4.0, "{what}: z = {z}");
    }
}

#[test]
fn characterise_refuses_what_is_not_a_film() {
    let dir = tempfile::tempdir().unwrap();
    let with_source = film_file(
        dir.path(),
        "[source.s]\nkind = \"point\"\npower_w = 1.0\nspectrum = 1.0\n[body.f]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 0.2\n",
        10,
    );
    let e = characterise(&request(with_source, Incidence::Diffuse)).unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("film.toml: source"), "{e}");
    let a_box = film_file(
        dir.path(),
        "[body.f]\nshape = \"box\"\nsize_mm = [1.0, 1.0]\nz_min_mm = 0.0\nz_max_mm = 0.2\n",
        10,
    );
    let e = characterise(&request(a_box, Incidence::Diffuse)).unwrap_err();
    assert!(e.to_string().contains("body.f.shape"), "{e}");
}

#[test]
fn the_bundled_remote_phosphor_twins_close_their_books() {
    for (name, fluorescent) in [
        ("remote_phosphor.toml", false),
        ("remote_phosphor_surface.toml", true),
    ] {
        let scene = fluoray::scene::load(&configs().join(name), &["run.photons=3000".into()])
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let res = run(&scene, 2);
        assert!(relative_imbalance(&res.tally).abs() < 1e-9, "{name}");
        let flows = res.tally.ledger_value(LedgerTerm::SurfaceReflected)
            + res.tally.ledger_value(LedgerTerm::SurfaceTransmitted);
        assert_eq!(flows > 0.0, fluorescent, "{name}: surface flows {flows}");
    }
}

#[test]
fn one_digest_for_every_engine_and_thread_count() {
    let scene = fluoray::scene::load(
        &configs().join("remote_phosphor_surface.toml"),
        &["run.photons=4096".into(), "run.batch_size=256".into()],
    )
    .unwrap();
    let mut digests = Vec::new();
    for engine in fluoray::engine::Engine::ALL {
        for threads in [1, 2] {
            let r =
                fluoray::engine::trace(&scene, fluoray::engine::TraceOptions::new(engine, threads));
            digests.push(fluoray::tally::tally_digest(&r.tally));
        }
    }
    assert!(digests.iter().all(|d| *d == digests[0]), "{digests:?}");
}

#[test]
fn the_characterise_command_writes_a_matrix_a_surface_reads_or_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let film = film_file(
        dir.path(),
        "[body.f]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 0.1\nrefractive_index = 1.5\n[body.f.scattering]\nmu_s_per_mm = 5.0\ng = 0.5\nfluorophore_absorption_per_mm = 1.0\n",
        500,
    );
    let out = dir.path().join("film.csv");
    let cmd = |film: &Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_fluoray"))
            .arg("characterise")
            .arg(film)
            .arg("-o")
            .arg(&out)
            .args(["--threads", "1"])
            .output()
            .unwrap()
    };
    let o = cmd(&film);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("# bispectral"), "{text}");
    let m = fluoray::fluorescence::BinnedMatrix::parse(&text, "film.csv").unwrap();
    let grid = fluoray::spectrum::SpectralGrid::new(500.0, 520.0, 2).unwrap();
    let b = m.on_grid(&grid, false).unwrap();
    assert!(b.film && b.total.iter().all(|t| *t > 0.0 && *t <= 1.0));
    // a bad film: exit 2, naming the file, and nothing written
    std::fs::remove_file(&out).unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[body.f]\nshape = \"cylinder\"\n").unwrap();
    let o = cmd(&bad);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.toml"));
    assert!(!out.exists());
}

/// The beam on a parametric film: unconverted R 0.1 and T 0.3, absorptance 0.5, a flat
/// emission (power per nm) with quantum yield 0.8, a quarter of it re-emitted back up;
/// `extra` follows the table.
fn parametric_film(estimator: &str, extra: &str) -> String {
    beam_on_film(20_000, estimator).replace(
        "[surface.film.bispectral]\nmatrix = \"m.csv\"",
        &format!(
            "[surface.film.bispectral.parametric]\nreflectance = 0.1\ntransmittance = 0.3\n\
             absorptance = 0.5\nemission = 1.0\nquantum_yield = 0.8\n\
             emitted_reflected_fraction = 0.25\n{extra}"
        ),
    )
}

/// The parametric film's matrices by hand: a flat emission has photons per bin in
/// proportion to the bin centre, so excitation in bin k re-emits the power
/// 0.8 * 0.5 * lambda_k / (sum of the centres from k on) into each bin j >= k.
fn parametric_film_by_hand() -> (Vec<f64>, Vec<f64>) {
    let n = 4;
    let (mut r, mut t) = (vec![0.0; n * n], vec![0.0; n * n]);
    for k in 0..n {
        let photons: f64 = CENTRES[k..].iter().sum();
        r[k * n + k] = 0.1;
        t[k * n + k] = 0.3;
        for j in k..n {
            let e = 0.8 * CENTRES[k] / photons * 0.5;
            r[k * n + j] += 0.25 * e;
            t[k * n + j] += 0.75 * e;
        }
    }
    (r, t)
}

#[test]
fn a_parametric_film_is_its_csv_and_runs_as_it() {
    let dir = tempfile::tempdir().unwrap();
    let (r, t) = parametric_film_by_hand();
    let by_hand = load(
        dir.path(),
        &beam_on_film(20_000, "monochromatic"),
        &csv(&r, Some(&t)),
        &[],
    )
    .unwrap();
    let param = load(dir.path(), &parametric_film("monochromatic", ""), "", &[]).unwrap();
    let (a, b) = (
        by_hand.surfaces[0].bispectral.as_deref().unwrap(),
        param.surfaces[0].bispectral.as_deref().unwrap(),
    );
    for (x, y) in a
        .reflected
        .iter()
        .chain(&a.transmitted)
        .zip(b.reflected.iter().chain(&b.transmitted))
    {
        assert!((x - y).abs() <= 1e-15, "{x} vs {y}");
    }
    for est in ["monochromatic", "polychromatic"] {
        let param = load(dir.path(), &parametric_film(est, ""), "", &[]).unwrap();
        let m = param.surfaces[0].bispectral.as_deref().unwrap();
        // the parametric matrix written as a CSV: the same scene, the same run bit for bit
        let written = fluoray::fluorescence::BinnedMatrix {
            centres_nm: CENTRES.to_vec(),
            reflected: m.reflected.clone(),
            transmitted: Some(m.transmitted.clone()),
        }
        .to_csv(&[]);
        let from_csv = load(dir.path(), &beam_on_film(20_000, est), &written, &[]).unwrap();
        let (p, c) = (run(&param, 2), run(&from_csv, 2));
        assert_eq!(
            fluoray::tally::tally_digest(&p.tally),
            fluoray::tally::tally_digest(&c.tally),
            "{est}"
        );
        assert!(relative_imbalance(&p.tally).abs() < 1e-9, "{est}");
        // and the hand-made CSV's run agrees with it (|z| < 4 on what leaves each way)
        let h = run(
            &load(
                dir.path(),
                &beam_on_film(20_000, est),
                &csv(&r, Some(&t)),
                &[],
            )
            .unwrap(),
            2,
        );
        for name in ["up", "down"] {
            let (vp, sp) = figure_power(&param, &p, name);
            let (vh, sh) = figure_power(&param, &h, name);
            let z = (vp - vh) / (sp * sp + sh * sh).sqrt().max(f64::MIN_POSITIVE);
            println!("{est} {name}: parametric {vp:.5} +- {sp:.5}, by hand {vh:.5} +- {sh:.5}");
            assert!(vp == vh || z.abs() < 4.0, "{est} {name}: z = {z}");
        }
    }
}

#[test]
fn a_parametric_film_is_refused_where_it_breaks_a_rule() {
    let dir = tempfile::tempdir().unwrap();
    let f = "surface.film.bispectral.parametric";
    let e = input_error(
        dir.path(),
        &parametric_film("monochromatic", "").replace("absorptance = 0.5", "absorptance = 0.7"),
        "",
    );
    assert!(
        e.contains(f) && e.contains("475.00 nm") && e.contains("more than 1"),
        "{e}"
    );
    let e = input_error(
        dir.path(),
        &parametric_film("monochromatic", "").replace("quantum_yield = 0.8", "quantum_yield = 1.5"),
        "",
    );
    assert!(
        e.contains(&format!("{f}.quantum_yield")) && e.contains("[0, 1]"),
        "{e}"
    );
    let e = input_error(
        dir.path(),
        &parametric_film("monochromatic", "").replace("reflectance = 0.1", "reflectance = 1.5"),
        "",
    );
    assert!(
        e.contains(&format!("{f}.reflectance")) && e.contains("[0, 1]"),
        "{e}"
    );
    let opaque = parametric_film("monochromatic", "").replace("transmittance = 0.3\n", "");
    let e = input_error(dir.path(), &opaque, "");
    assert!(
        e.contains(&format!("{f}.emitted_reflected_fraction")) && e.contains("opaque"),
        "{e}"
    );
    let both = parametric_film("monochromatic", "").replace(
        "[surface.film.bispectral.parametric]",
        "[surface.film.bispectral]\nmatrix = \"m.csv\"\n[surface.film.bispectral.parametric]",
    );
    let e = input_error(dir.path(), &both, "");
    assert!(
        e.contains("surface.film.bispectral.matrix") && e.contains("exactly one"),
        "{e}"
    );
}

#[test]
fn a_film_with_a_back_side_returns_each_side_its_own() {
    // the back: grey, reflecting 0.6 and transmitting 0.1 in place, no fluorophore
    let back =
        "[surface.film.bispectral.back.parametric]\nreflectance = 0.6\ntransmittance = 0.1\n\
                absorptance = 0.0\nemission = 1.0\nquantum_yield = 0.0\n";
    let dir = tempfile::tempdir().unwrap();
    for est in ["monochromatic", "polychromatic"] {
        // from above the front is met; from below (the beam turned up) the back
        let down = parametric_film(est, back);
        let up = down
            .replace(
                "position_mm = [0.0, 0.0, 1.0]",
                "position_mm = [0.0, 0.0, -1.0]",
            )
            .replace(
                "direction = [0.0, 0.0, -1.0]",
                "direction = [0.0, 0.0, 1.0]",
            );
        for (toml, hemisphere, expect) in [
            (&up, "down", 0.6),
            (&up, "up", 0.1),
            // the front: 0.1 unconverted plus a quarter of the re-emission, all bins alike
            (&down, "up", 0.1 + 0.25 * front_reemitted()),
        ] {
            let scene = load(dir.path(), toml, "", &[]).unwrap();
            let r = run(&scene, 2);
            let (v, se) = figure_power(&scene, &r, hemisphere);
            let z = (v - expect) / se.max(f64::MIN_POSITIVE);
            println!("{est} {hemisphere}: {v:.5} +- {se:.5} against {expect:.5}, z = {z:.2}");
            assert!(
                z.abs() < 4.0 || (v - expect).abs() < 1e-12,
                "{est} {hemisphere}: {v} vs {expect}"
            );
        }
    }
    let mismatched = parametric_film("monochromatic", &back.replace("transmittance = 0.1\n", ""));
    let e = input_error(dir.path(), &mismatched, "");
    assert!(
        e.contains("surface.film.bispectral.back") && e.contains("both"),
        "{e}"
    );
}

/// The front film's re-emitted power per watt incident, the 1 W spread evenly over its bins.
fn front_reemitted() -> f64 {
    (0..4)
        .map(|k| {
            let photons: f64 = CENTRES[k..].iter().sum();
            0.25 * 0.8 * 0.5 * CENTRES[k] / photons * (4 - k) as f64
        })
        .sum()
}
