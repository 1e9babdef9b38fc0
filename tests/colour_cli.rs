//! `fluoray colour SPECTRUM.csv`: the colour of a tabulated spectrum, no scene needed; bad
//! files are refused with exit code 2, naming the file and the reason.

use std::path::PathBuf;
use std::process::Command;

fn colour(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .arg("colour")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn d65_and_a_as_published() {
    let (code, out, err) = colour(&["src/colour/data/cie_d65_1nm.csv", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap();
    // CIE 15: D65 at (0.3127, 0.3290), CCT 6504 K; its own reference renders it perfectly
    assert!((v["xy"][0].as_f64().unwrap() - 0.3127).abs() < 1e-4, "{v}");
    assert!((v["xy"][1].as_f64().unwrap() - 0.3290).abs() < 1e-4, "{v}");
    assert!((f("cct_k") - 6504.0).abs() < 2.0, "{v}");
    assert!(f("ra") > 99.5 && f("r9") > 99.0 && f("rf") > 99.9, "{v}");
    assert!((f("rg") - 100.0).abs() < 0.1, "{v}");
    assert_eq!(v["ansi_bin_k"], 6500);
    let (code, out, err) = colour(&["src/colour/data/cie_a_1nm.csv"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("CCT_K     = 2855.6") && out.contains("ANSI_bin  = 2700 K"),
        "{out}"
    );
}

#[test]
fn bad_spectra_are_refused_naming_file_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| -> PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let cases = [
        (
            write("text.csv", "nm,value\n400,1\n500,x\n"),
            "expected a number",
        ),
        (write("neg.csv", "400,1\n500,-1\n"), ">= 0"),
        (write("down.csv", "500,1\n400,1\n"), "ascending"),
        (write("ir.csv", "900,1\n1000,1\n"), "no power between"),
        (dir.path().join("missing.csv"), "missing.csv"),
    ];
    for (path, reason) in cases {
        let (code, out, err) = colour(&[path.to_str().unwrap()]);
        let name = path.file_name().unwrap().to_str().unwrap();
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name) && err.contains(reason), "{name}: {err}");
        assert!(out.is_empty(), "{name}: {out}");
    }
}

/// `fluoray run` on the bundled LED with `--set grid.placement=<placement>`.
fn led_summary(placement: &str) -> serde_json::Value {
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "run",
            "configs/led_white.toml",
            "--photons",
            "2000",
            "--set",
        ])
        .arg(format!("grid.placement={placement}"))
        .arg("--out")
        .arg(out.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.path().join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_led_summary_has_colour_quality_and_the_binning_error_both_ways() {
    let (u, c) = (led_summary("uniform"), led_summary("colour"));
    assert!(
        u["grid"].get("edges").is_none(),
        "uniform grids keep their old form"
    );
    assert_eq!(c["grid"]["edges"].as_array().unwrap().len(), 65);
    for s in [&u, &c] {
        let total = &s["colour"]["lighting"]["total"];
        for k in ["r9", "rf", "rg"] {
            assert!(total[k].as_f64().is_some(), "{k}: {total}");
        }
        assert_eq!(total["r9_r14"].as_array().unwrap().len(), 6);
        assert!(s["colour"]["lighting"]["central"]["rf"].as_f64().is_some());
    }
    // the die's y on the grid against 0.2 nm bins: 2.3e-4 uniform, 1.1e-5 placed with
    // emitted-shape weights (the phosphor's tail under the die shapes its weights too),
    // 2.0e-5 with the placed edges and bin means
    let b = |s: &serde_json::Value, k: &str| s["colour"]["binning"][k][1].as_f64().unwrap().abs();
    assert!(b(&u, "dxy") > 1e-4 && b(&c, "dxy") < 1.5e-5, "{u} {c}");
    assert_eq!(b(&u, "dxy"), b(&u, "bin_mean_dxy"));
    assert!(b(&c, "bin_mean_dxy") < 3e-5 && b(&c, "bin_mean_dxy") > b(&c, "dxy"));
    let weights = |s: &serde_json::Value| s["colour"]["binning"]["cmf_weights"].clone();
    assert_eq!(
        (weights(&u), weights(&c)),
        ("bin_mean".into(), "emitted_shape".into())
    );
    for s in [&u, &c] {
        assert_eq!(s["colour"]["binning"]["fine_bin_nm"].as_f64(), Some(0.2));
    }
}

#[test]
fn a_bad_grid_placement_is_refused_naming_the_field() {
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "configs/led_white.toml", "--photons", "100"])
        .args(["--set", "grid.placement=bogus", "--out"])
        .arg(out.path().join("o"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("grid.placement") && err.contains("uniform"),
        "{err}"
    );
    assert!(!out.path().join("o").exists());
}
