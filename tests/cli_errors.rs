//! Bad input is refused before any tracing: exit code 2, the file, the field and the reason
//! in the message, and no summary left behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn configs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs")
}

/// Run `fluoray run` on the LED config with extra args; returns (code, stderr, out dir).
fn run_led(args: &[&str]) -> (i32, String, tempfile::TempDir) {
    let out = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .arg("run")
        .arg(configs().join("led_white.toml"))
        .args(["--photons", "2000", "--out"])
        .arg(out.path())
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    )
}

fn refused(args: &[&str], needles: &[&str]) {
    let (code, err, out) = run_led(args);
    assert_eq!(code, 2, "args {args:?}: stderr {err}");
    for n in needles {
        assert!(err.contains(n), "args {args:?}: '{n}' not in: {err}");
    }
    assert!(!Path::new(&out.path().join("summary.json")).exists());
}

#[test]
fn the_led_runs_and_writes_its_outputs() {
    let (code, err, out) = run_led(&[]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "summary.json",
        "top_map.png",
        "top_map.csv",
        "spectra.csv",
        "escape.csv",
    ] {
        assert!(out.path().join(f).exists(), "{f} missing");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("summary.json")).unwrap())
            .unwrap();
    for k in ["photons", "seed", "threads", "wall_s", "photons_per_s"] {
        assert!(s[k].is_number(), "{k}");
    }
    for k in [
        "emitted_w",
        "escaped_w",
        "absorbed_w",
        "heat_w",
        "roulette_killed_w",
        "roulette_gained_w",
        "lost_w",
        "relative_imbalance",
    ] {
        assert!(s["ledger"][k].is_number(), "ledger.{k}");
    }
    assert!(s["colour"]["central"]["rgb_linear"].is_array());
    assert!(s["colour"]["central"]["d"].is_number());
    assert!(s["colour"]["total"]["xy"].is_array());
    assert!(s["detectors"]["top"]["power_w"].is_number());
    assert_eq!(s["complete"], true);
}

#[test]
fn impossible_values_are_refused_with_their_field() {
    refused(
        &["--set", "cap.radius_mm=-1"],
        &["led_white.toml", "body.cap.radius_mm", "-1"],
    );
    refused(
        &["--set", "cap.refractive_index=0.9"],
        &["body.cap.refractive_index", ">= 1"],
    );
    refused(
        &["--set", "cap.phosphor.volume_fraction=0.8"],
        &["body.cap.phosphor.volume_fraction", "0.74"],
    );
    refused(
        &["--set", "cap.phosphor.fluorescence.quantum_yield=1.2"],
        &["quantum_yield", "[0, 1]"],
    );
    refused(&["--set", "cap.z_max_mm=0.001"], &["body.cap.z_max_mm"]);
    refused(&["--set", "grid.lo_nm=250"], &["absorption_per_mm", "250"]);
    refused(
        &["--set", "cap.phosphor.volume_fractio=0.1"],
        &["volume_fractio"],
    );
    refused(&["--set", "run.batch_size=0"], &["run.batch_size"]);
    refused(
        &["--set", "run.roulette_survival=0"],
        &["run.roulette_survival"],
    );
    refused(&["--threads", "0"], &["--threads"]);
}

fn write_scene(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("bad.toml");
    std::fs::write(
        &p,
        text.replace("@CONFIGS@", &configs().display().to_string()),
    )
    .unwrap();
    p
}

fn refused_file(text: &str, needles: &[&str]) {
    let d = tempfile::tempdir().unwrap();
    let p = write_scene(d.path(), text);
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .arg("run")
        .arg(&p)
        .arg("--out")
        .arg(d.path().join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    assert!(!d.path().join("out/summary.json").exists());
}

const BEAM: &str = "[source.b]\nkind = \"pencil\"\nposition_mm = [0.0, 0.0, -1.0]\npower_w = 1.0\nspectrum = { gaussian = { peak_nm = 450.0, fwhm_nm = 20.0 } }\n";

#[test]
fn malformed_files_are_refused_with_line_and_reason() {
    refused_file("[source.b\nkind = 1\n", &["bad.toml", "line 1", "column"]);
    refused_file(
        &format!("{BEAM}\n[world]\nrefractive_index = 1.0\ncolour = 3\n"),
        &["bad.toml", "colour", "line"],
    );
    // overlapping bodies
    refused_file(
        &format!("{BEAM}[body.a]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.5\n[body.b]\nshape = \"slab\"\nz_min_mm = 0.5\nz_max_mm = 2.0\nrefractive_index = 1.5\n"),
        &["body.a", "overlaps body.b"],
    );
    // anti-Stokes yield matrix and a yield above one
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("anti.csv"), "ex,400,500\n450,0.01,0.0\n").unwrap();
    std::fs::write(d.path().join("qy.csv"), "ex,460,600\n450,0.01,0.01\n").unwrap();
    for (file, needle) in [("anti.csv", "anti-Stokes"), ("qy.csv", "> 1")] {
        let text = format!(
            "{BEAM}[grid]\nlo_nm = 400\nhi_nm = 600\nbins = 20\n[body.s]\nshape = \"slab\"\nz_min_mm = 0.0\nz_max_mm = 1.0\nrefractive_index = 1.5\n[body.s.phosphor]\ndiameter_um = 15\nrefractive_index = 2.0\nvolume_fraction = 0.1\ng = 0.8\nabsorption_per_mm = 10.0\n[body.s.phosphor.fluorescence]\nyield_matrix = \"{}\"\n",
            d.path().join(file).display()
        );
        refused_file(&text, &["yield_matrix", needle]);
    }
    // a spectrum file with a bad row
    std::fs::write(d.path().join("bad.csv"), "400,1\n500,x\n").unwrap();
    let text = format!(
        "[source.b]\nkind = \"pencil\"\npower_w = 1.0\nspectrum = \"{}\"\n",
        d.path().join("bad.csv").display()
    );
    refused_file(&text, &["bad.csv", "line 2", "source.b.spectrum"]);
}
