//! The validation suite as a test: every case of configs/validation/ at reduced
//! photon counts. Tolerances come from each run's own standard errors (|z| <= 4) or are
//! exact to rounding, so fewer photons widen the error bars, not the rules. Also: a wrong
//! reference fails the command (exit 1), a bad case or expectation is bad input (exit 2).

use fluoray::engine::Engine;
use fluoray::validate::{run_suite, table};
use std::path::{Path, PathBuf};

fn cases() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/validation")
}

#[test]
fn every_validation_case_passes_at_reduced_photons() {
    let s = run_suite(&cases(), &[], Some(100_000), 2, Engine::Pipeline).expect("the suite runs");
    let text = table::render(&s);
    println!("{text}");
    assert!(s.passed, "{text}");
    assert!(s.cases.len() >= 10, "{} cases", s.cases.len());
    // every quantity the issue names is checked
    for q in [
        "diffuse_reflectance",
        "total_transmittance",
        "escape_both_faces",
        "transmission_to_air",
        "specular_reflectance",
        "transmittance_550nm",
        "escaped_photons",
        "escaped_power",
        "central zone d (eq. 7)",
    ] {
        assert!(
            s.cases
                .iter()
                .flat_map(|c| &c.checks)
                .any(|c| c.quantity == q),
            "no check named {q}"
        );
    }
}

fn fluoray(args: &[&str]) -> i32 {
    let mut v = vec!["fluoray".to_string()];
    v.extend(args.iter().map(|s| s.to_string()));
    fluoray::cli::main_with_args(v.into_iter().map(std::ffi::OsString::from))
}

fn case_dir(reference: f64, figure: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    // 40000 photons: R = 0.04 has standard error 0.001, so the wrong reference 0.05 is
    // about 10 standard errors away and fails for any seed
    let text = format!(
        r#"
[run]
photons = 40000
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
[body.glass]
shape = "slab"
z_min_mm = -inf
z_max_mm = 0.0
refractive_index = 1.5
[detector.reflect]
kind = "escape_hemisphere"
hemisphere = "up"
[expect.r]
figure = "{figure}"
reference = {reference}
source = "test"
tolerance = {{ max_abs_z = 4.0 }}
"#
    );
    std::fs::write(dir.path().join("glass.toml"), text).unwrap();
    dir
}

#[test]
fn a_wrong_reference_fails_and_bad_input_is_exit_2() {
    let good = case_dir(0.04, "reflect.direct");
    let d = good.path().to_str().unwrap();
    assert_eq!(fluoray(&["validate", "--dir", d, "--json"]), 0);
    let wrong = case_dir(0.05, "reflect.direct");
    let d = wrong.path().to_str().unwrap();
    assert_eq!(fluoray(&["validate", "--dir", d]), 1);
    assert_eq!(fluoray(&["validate", "--dir", d, "no_such_case"]), 2);
    let typo = case_dir(0.04, "reflect.drect");
    let d = typo.path().to_str().unwrap();
    assert_eq!(fluoray(&["validate", "--dir", d, "glass"]), 2);
    let e = run_suite(Path::new(d), &[], None, 1, Engine::Pipeline)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("glass.toml") && e.contains("expect.r.figure") && e.contains("reflect.drect"),
        "{e}"
    );
}
