//! `fluoray study` on the two slabs (a few thousand photons, 2 seeds, 2 rungs): the figures
//! come from the scenes' detectors, methods that make no sense are left out with a note, and
//! the tables, chart and JSON are written with one column per figure.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `fluoray study CONFIG ...` into `out`: (exit code, stdout, stderr).
fn study(config: &str, out: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "study",
        config,
        "--seeds",
        "2",
        "--rungs",
        "2",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .current_dir(repo())
        .args(&args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap()
}

fn keys(j: &serde_json::Value) -> Vec<String> {
    (j["plan"]["figures"].as_array().unwrap().iter())
        .map(|f| f["key"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn the_mcml_slab_is_studied_by_its_reflectance_and_transmittance() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("mcml");
    let (code, stdout, err) = study(
        "configs/validation/mcml_slab.toml",
        &out,
        &["--base-photons", "2000", "--reference-photons", "200000"],
    );
    assert_eq!(code, 0, "{err}");
    // one bin, no grains: neither the bin axis nor Mie phase functions apply
    assert!(err.contains("bin axis: 1 only"), "{err}");
    assert!(err.contains("no body has [phosphor] grains"), "{err}");
    let j = json(&out);
    assert_eq!(keys(&j), ["Rd", "Tt"]);
    let methods: Vec<&str> = (j["methods"].as_array().unwrap().iter())
        .map(|m| m["method"].as_str().unwrap())
        .collect();
    assert_eq!(
        methods,
        [
            "poly-hg-1",
            "poly-st-hg-1",
            "mono-hg-1",
            "mono-wt-hg-1",
            "hero-hg-1"
        ]
    );
    // the reference against van de Hulst's Rd = 0.09739 and Tt = 0.66096 (its standard
    // error is the jackknife's; the published values carry 5e-6)
    for (i, published) in [0.09739, 0.66096].into_iter().enumerate() {
        let v = &j["reference"]["values"][i]["components"][0];
        let (value, se) = (
            v["value"].as_f64().unwrap(),
            v["std_error"].as_f64().unwrap(),
        );
        let z = (value - published) / se.hypot(5e-6);
        assert!(
            z.abs() < 4.0,
            "figure {i}: {value} +- {se} against {published}: z = {z}"
        );
    }
    // FOM ratios are against the one-bin baselines, which are 1 against themselves
    let poly = &j["methods"][0];
    assert_eq!(poly["over_poly"][0].as_f64(), Some(1.0));
    assert_eq!(j["winners"].as_array().unwrap().len(), 2);
    let md = std::fs::read_to_string(out.join("fom.md")).unwrap();
    assert!(
        md.contains("| method | photons/s | FOM Rd | FOM Tt | Rd / poly |"),
        "{md}"
    );
    assert!(md.contains("| method | dRd | dTt |"), "{md}");
    assert!(stdout.contains("winner for Tt"), "{stdout}");
    let rungs = std::fs::read_to_string(out.join("rungs.csv")).unwrap();
    assert!(rungs.starts_with("method,spectral,phase,bins,photons,seeds,wall_s,rms_Rd,rms_Tt,"));
    // 5 methods x 2 rungs
    assert_eq!(rungs.lines().count(), 1 + 10);
    for f in ["study.csv", "speed_accuracy.png", "speed_accuracy.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

#[test]
fn the_fluorescent_slab_adds_the_colour_of_each_side() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("phosphor");
    let (code, _, err) = study(
        "configs/phosphor_slab.toml",
        &out,
        &[
            "--bins",
            "8",
            "--base-photons",
            "500",
            "--reference-photons",
            "4000",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let j = json(&out);
    assert_eq!(keys(&j), ["Rd", "xy_r", "Tt", "xy_t"]);
    // grains: Mie tables and HG at Mie's g, 5 spectral methods each, one bin count
    assert_eq!(j["methods"].as_array().unwrap().len(), 10);
    // the reflected light is yellower (larger x) than the transmitted: the beam's blue goes
    // mostly straight through, the re-emitted yellow leaves both faces
    let x = |i: usize| {
        let c = &j["reference"]["values"][i]["components"][0];
        (
            c["value"].as_f64().unwrap(),
            c["std_error"].as_f64().unwrap(),
        )
    };
    let ((x_r, se_r), (x_t, se_t)) = (x(1), x(3));
    let z = (x_r - x_t) / se_r.hypot(se_t);
    assert!(
        z > 4.0,
        "x reflected {x_r} +- {se_r}, transmitted {x_t} +- {se_t}"
    );
    let csv = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .contains(",x_r,x_r_se,y_r,y_r_se,Tt,Tt_se,"));
}
