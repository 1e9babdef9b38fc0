//! Scene features the validation cases need, and their input errors: semi-infinite
//! slabs, rectangle sources facing -z, escape_hemisphere detectors with direct and diffuse
//! parts, media given by coefficients. Errors name the field and the reason.

mod common;
use common::*;

const BEAM_DOWN: &str = r#"
[run]
photons = 20000
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
"#;

fn input_error(text: &str) -> String {
    match scene_from_toml(text, &[]) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
    }
}

#[test]
fn semi_infinite_half_space_sends_the_rest_to_depth() {
    // clear n = 1.5 half-space: what is not reflected travels to z = -inf and escapes there
    let text = format!(
        "{BEAM_DOWN}
[body.glass]
shape = \"slab\"
z_min_mm = -inf
z_max_mm = 0.0
refractive_index = 1.5
[detector.up]
kind = \"escape_hemisphere\"
hemisphere = \"up\"
[detector.down]
kind = \"escape_hemisphere\"
hemisphere = \"down\"
"
    );
    let scene = scene_from_toml(&text, &[]).unwrap();
    let r = run(&scene, 2);
    let (up, se) = figure_power(&scene, &r, "up.direct");
    assert!(((up - 0.04) / se).abs() < 4.0, "R = {up} +- {se}");
    let (down, _) = figure_power(&scene, &r, "down.direct");
    assert!(
        (up + down - 1.0).abs() < 1e-12,
        "all light escapes: {up} + {down}"
    );
    assert_eq!(figure_power(&scene, &r, "up.diffuse").0, 0.0);
    assert_eq!(r.tally.ledger_value(fluoray::tally::LedgerTerm::Lost), 0.0);
}

#[test]
fn coefficient_medium_scatters_into_the_diffuse_part() {
    let text = format!(
        "{BEAM_DOWN}
[body.slab]
shape = \"slab\"
z_min_mm = 0.0
z_max_mm = 0.2
refractive_index = 1.0
[body.slab.scattering]
mu_s_per_mm = 10.0
g = 0.0
[detector.up]
kind = \"escape_hemisphere\"
hemisphere = \"up\"
[detector.down]
kind = \"escape_hemisphere\"
hemisphere = \"down\"
"
    );
    let scene = scene_from_toml(&text, &[]).unwrap();
    let r = run(&scene, 2);
    // no absorption: all light leaves; the unscattered part is exp(-mu_s d) = exp(-2)
    let total: f64 = ["up", "down"]
        .iter()
        .map(|d| figure_power(&scene, &r, d).0)
        .sum();
    assert!((total - 1.0).abs() < 1e-12, "{total}");
    let (t, se) = figure_power(&scene, &r, "down.direct");
    assert!(((t - (-2.0f64).exp()) / se).abs() < 4.0, "{t} +- {se}");
    assert!(figure_power(&scene, &r, "up.diffuse").0 > 0.1);
}

#[test]
fn input_errors_name_the_field() {
    let e = input_error(&BEAM_DOWN.replace(
        "kind = \"pencil\"",
        "kind = \"rectangle\"\nsize_mm = [1.0, 1.0]\nnormal = [1.0, 0.0, 0.0]",
    ));
    assert!(
        e.contains("source.beam.normal") && e.contains("[0, 0, -1]"),
        "{e}"
    );
    let e = input_error(&format!(
        "{BEAM_DOWN}[body.b]\nshape = \"box\"\nsize_mm = [1.0, 1.0]\nz_min_mm = -inf\nz_max_mm = 0.0\nrefractive_index = 1.5\n"
    ));
    assert!(
        e.contains("body.b.z_min_mm") && e.contains("only a slab"),
        "{e}"
    );
    let e = input_error(&format!(
        "{BEAM_DOWN}[body.b]\nshape = \"slab\"\nz_min_mm = -inf\nz_max_mm = inf\nrefractive_index = 1.5\n"
    ));
    assert!(e.contains("body.b.z_min_mm"), "{e}");
    let e = input_error(&format!(
        "{BEAM_DOWN}[detector.d]\nkind = \"escape_hemisphere\"\n"
    ));
    assert!(
        e.contains("detector.d.hemisphere") && e.contains("up or down"),
        "{e}"
    );
    let e = input_error(&format!(
        "{BEAM_DOWN}[body.s]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.0\n[body.s.scattering]\nmu_s_per_mm = 1.0\ng = 1.5\n"
    ));
    assert!(e.contains("body.s.scattering.g"), "{e}");
    let e = input_error(&format!(
        "{BEAM_DOWN}[body.s]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.0\n[body.s.scattering]\nmu_s_per_mm = 1.0\ng = 0.0\n[body.s.scattering.fluorescence]\nyield_matrix = {{ parametric = {{ emission_peak_nm = 560.0, emission_fwhm_nm = 80.0, reference_excitation_nm = 450.0 }} }}\n"
    ));
    assert!(
        e.contains("body.s.scattering.fluorophore_absorption_per_mm"),
        "{e}"
    );
    let e = input_error(&format!(
        "{BEAM_DOWN}[body.s]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.0\n[body.s.scattering]\nmu_s_per_mm = 1.0\ng = 0.0\n[body.s.phosphor]\ndiameter_um = 15.0\nrefractive_index = 2.0\nvolume_fraction = 0.1\ng = 0.8\n"
    ));
    assert!(
        e.contains("body.s.scattering") && e.contains("not both"),
        "{e}"
    );
    // a source on the face of a semi-infinite slab is ambiguous
    let e = input_error(&format!(
        "{}[body.g]\nshape = \"slab\"\nz_min_mm = -inf\nz_max_mm = 1.0\nrefractive_index = 1.5\n",
        BEAM_DOWN
    ));
    assert!(e.contains("boundary"), "{e}");
}
