//! Luminescent solar concentrators: every new field (collimated sources, box_faces
//! detectors, dissolved dyes) refused with its dotted path and reason; the LSC figures of
//! summary.json consistent with the tallied face spectra.

mod common;

use common::{configs, run, scene_from_toml};
use fluoray::constants::HC_W_S_NM;

/// A small LSC plate: collimated light on a dye-doped box, box_faces detector.
const PLATE: &str = r#"
[run]
photons = 20000
seed = 3
estimator = "monochromatic"
[grid]
lo_nm = 400.0
hi_nm = 800.0
bins = 40
[source.sun]
kind = "collimated"
position_mm = [0.0, 0.0, 2.7]
size_mm = [48.0, 18.0]
direction = [0.0, 0.0, -1.0]
power_w = 0.864
spectrum = 1.0
[body.plate]
shape = "box"
size_mm = [48.0, 18.0]
z_min_mm = 0.0
z_max_mm = 2.6
refractive_index = 1.49
absorption_per_mm = 0.001
[body.plate.dye]
molar_absorptivity_l_per_mol_cm = "@CONFIGS@/data/perylene_red_like_absorptivity.csv"
concentration_mol_per_l = 5e-5
emission = "@CONFIGS@/data/perylene_red_like_emission.csv"
quantum_yield = 0.95
[detector.faces]
kind = "box_faces"
body = "plate"
"#;

/// The plate with `from` replaced by `to` is refused: exit code 2, the field and the reason
/// in the message.
fn refused(from: &str, to: &str, field: &str, reason: &str) {
    assert!(PLATE.contains(from), "{from}");
    let text = PLATE.replacen(from, to, 1);
    let Err(e) = scene_from_toml(&text, &[]) else {
        panic!("{to} is refused");
    };
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2, "{msg}");
    assert!(msg.contains(field), "'{field}' not in: {msg}");
    assert!(msg.contains(reason), "'{reason}' not in: {msg}");
}

#[test]
fn collimated_source_fields_are_checked() {
    let dir = "direction = [0.0, 0.0, -1.0]\n";
    refused(dir, "", "source.sun.direction", "needs its direction");
    refused(
        dir,
        "direction = [0.0, 0.0, 0.0]\n",
        "source.sun.direction",
        "zero",
    );
    refused(
        "size_mm = [48.0, 18.0]\ndirection",
        "size_mm = [48.0, 18.0]\nradius_mm = 3.0\ndirection",
        "source.sun.size_mm",
        "exactly one",
    );
    refused(
        dir,
        "radius_mm = -1.0\ndirection = [0.0, 0.0, -1.0]\n",
        "source.sun.size_mm",
        "exactly one",
    );
    refused(
        "size_mm = [48.0, 18.0]\ndirection",
        "radius_mm = -1.0\ndirection",
        "source.sun.radius_mm",
        "",
    );
    refused(
        dir,
        &format!("{dir}spread_deg = 95.0\n"),
        "source.sun.spread_deg",
        "[0, 90)",
    );
    refused(
        dir,
        "direction = [1.0, 0.0, -0.2]\nspread_deg = 20.0\n",
        "source.sun.spread_deg",
        "clear of the source plane",
    );
    refused(
        dir,
        &format!("{dir}normal = [0.0, 0.0, -1.0]\n"),
        "source.sun.normal",
        "does not apply",
    );
    refused(
        "power_w = 0.864",
        "photon_flux_per_s = -1.0",
        "source.sun.photon_flux_per_s",
        "",
    );
    refused(
        "power_w = 0.864",
        "power_w = 0.864\nphoton_flux_per_s = 1e18",
        "source.sun",
        "exactly one of power_w, luminous_flux_lm and photon_flux_per_s",
    );
    refused(
        "kind = \"collimated\"",
        "kind = \"point\"\nspread_deg = 1.0",
        "source.sun.spread_deg",
        "does not apply to a source of kind point",
    );
}

#[test]
fn box_faces_fields_are_checked() {
    refused(
        "body = \"plate\"",
        "body = \"plate\"\nface = \"top\"",
        "detector.faces.face",
        "does not apply to a box_faces detector",
    );
    refused(
        "body = \"plate\"",
        "body = \"slab\"",
        "detector.faces.body",
        "no such body",
    );
    refused(
        "shape = \"box\"\nsize_mm = [48.0, 18.0]",
        "shape = \"cylinder\"\nradius_mm = 9.0",
        "detector.faces.body",
        "six faces of a box",
    );
}

#[test]
fn dye_fields_are_checked() {
    let molar = "molar_absorptivity_l_per_mol_cm = \"@CONFIGS@/data/perylene_red_like_absorptivity.csv\"\nconcentration_mol_per_l = 5e-5\n";
    let f = "body.plate.dye";
    refused(
        molar,
        "",
        &format!("{f}.absorption_per_mm"),
        "give the dye's absorption",
    );
    refused(
        molar,
        &format!("{molar}absorption_per_mm = 1.0\n"),
        &format!("{f}.absorption_per_mm"),
        "one of the two",
    );
    refused(
        "concentration_mol_per_l = 5e-5\n",
        "",
        &format!("{f}.concentration_mol_per_l"),
        "needs the dye's concentration",
    );
    refused(
        molar,
        "concentration_mol_per_l = 5e-5\n",
        &format!("{f}.molar_absorptivity_l_per_mol_cm"),
        "needs the dye's molar absorptivity",
    );
    refused(
        "= 5e-5",
        "= -5e-5",
        &format!("{f}.concentration_mol_per_l"),
        "",
    );
    refused(
        "= 5e-5",
        "= 50.0",
        &format!("{f}.concentration_mol_per_l"),
        "above 10 mol/L",
    );
    refused(
        molar,
        "absorption_per_mm = 0.0\n",
        &format!("{f}.absorption_per_mm"),
        "never be excited",
    );
    refused(
        molar,
        "absorption_per_mm = -0.5\n",
        &format!("{f}.absorption_per_mm"),
        "must be finite and >= 0",
    );
    refused(
        "perylene_red_like_absorptivity.csv",
        "no_such_file.csv",
        &format!("{f}.molar_absorptivity_l_per_mol_cm"),
        "no_such_file.csv",
    );
    let em = "emission = \"@CONFIGS@/data/perylene_red_like_emission.csv\"\n";
    refused(em, "", &format!("{f}.emission"), "exactly one of emission");
    refused(
        em,
        "emission = { gaussian = { peak_nm = 950.0, fwhm_nm = 10.0 } }\n",
        &format!("{f}.emission"),
        "of its power on the grid 400.0-800.0 nm: widen the grid",
    );
    refused(
        "perylene_red_like_emission.csv",
        "missing_emission.csv",
        &format!("{f}.emission"),
        "missing_emission.csv",
    );
    refused(
        "quantum_yield = 0.95",
        "quantum_yield = 1.2",
        &format!("{f}.quantum_yield"),
        "[0, 1]",
    );
    refused(
        "[body.plate.dye]",
        "[body.plate.scattering]\nmu_s_per_mm = 0.0\ng = 0.0\n[body.plate.dye]",
        f,
        "one of them",
    );
    refused(
        "quantum_yield = 0.95",
        "quantum_yield = 0.95\ncolour = 1",
        "colour",
        "unknown field",
    );
}

/// Photons/s of a spectrum of powers per bin at the bin centres.
fn photons_per_s(power_w: &[f64], lambda_nm: &[f64]) -> f64 {
    power_w
        .iter()
        .zip(lambda_nm)
        .map(|(p, l)| p * l)
        .sum::<f64>()
        / HC_W_S_NM
}

#[test]
fn lsc_figures_agree_with_the_face_spectra() {
    let scene = scene_from_toml(PLATE, &[]).expect("the plate builds");
    let r = run(&scene, 2);
    let dir = tempfile::tempdir().unwrap();
    let summary = fluoray::report::write_outputs(&scene, &r, dir.path(), &configs())
        .expect("outputs are written");
    let l = &summary.lsc["faces"];
    let incident = photons_per_s(
        &scene.sources[0]
            .spectrum
            .iter()
            .map(|f| f * scene.sources[0].power_w)
            .collect::<Vec<_>>(),
        &scene.lambda_nm,
    );
    assert!((l.incident_photons_per_s / incident - 1.0).abs() < 1e-12);
    // each face's photon rate is the photon count of its two tallied spectra (direct and
    // diffuse), to the rounding of fixed-point sums
    let slot = scene.layout.detector("faces").unwrap().1;
    let mut sum = 0.0;
    for (f, face) in fluoray::tally::layout::BOX_FACES.iter().enumerate() {
        let b = slot.first_block + 2 * f;
        let cells: Vec<f64> = r
            .tally
            .block(b)
            .iter()
            .zip(r.tally.block(b + 1))
            .map(|(a, b)| a + b)
            .collect();
        let expect = photons_per_s(&cells, &scene.lambda_nm);
        let got = &l.faces[*face];
        assert!(
            (got.photons_per_s.value / expect - 1.0).abs() < 1e-9,
            "{face}: {} vs {expect}",
            got.photons_per_s.value
        );
        assert!((got.photon_fraction.value - expect / incident).abs() < 1e-12);
        sum += got.photon_fraction.value;
    }
    assert!((sum + l.fates.reflected_or_absorbed.value - 1.0).abs() < 1e-9);
    let edges: f64 = ["+x", "-x", "+y", "-y"]
        .iter()
        .map(|f| l.faces[*f].photon_fraction.value)
        .sum();
    assert!((l.optical_efficiency.value - edges).abs() < 1e-9);
    let gain = 48.0 * 18.0 / (2.0 * (48.0 + 18.0) * 2.6);
    assert!((l.geometric_gain - gain).abs() < 1e-12);
    assert!((l.concentration_ratio.value - gain * edges).abs() < 1e-9);
    // a red dye under a flat spectrum: the edges see light, the escape cone takes part of it
    assert!(l.optical_efficiency.value > 4.0 * l.optical_efficiency.std_error);
    assert!(l.fates.escape_cone.value > 4.0 * l.fates.escape_cone.std_error);
    let spectra = std::fs::read_to_string(dir.path().join("spectra.csv")).unwrap();
    let header = spectra.lines().next().unwrap();
    for face in fluoray::tally::layout::BOX_FACES {
        assert!(
            header.contains(&format!("faces_{face}_diffuse_w,")),
            "{header}"
        );
    }
    let json = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert!(json.contains("\"optical_efficiency\""), "{json}");
    assert!(
        !json.contains("faces.edges.photons"),
        "photon figures stay out of figures"
    );
}
