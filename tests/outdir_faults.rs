//! `sweep`, `optimise` and `study` claim their output directory the way `run` does
//! (crate::io::outdir): an `--out` that cannot be created or written is refused with exit 2
//! naming the directory, after the flags are checked and before any photon is traced.

use std::path::{Path, PathBuf};
use std::process::Command;

fn led() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml")
}

/// `fluoray ARGS`: (exit code, stdout, stderr).
fn fluoray(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Output directories no command can use: one under a regular file (cannot be created) and,
/// on Linux, one that exists but takes no files.
fn unusable_outs(tmp: &Path) -> Vec<(PathBuf, &'static str)> {
    let file = tmp.join("plain-file");
    std::fs::write(&file, b"not a directory").unwrap();
    let mut outs = vec![(file.join("out"), "cannot create the directory")];
    if cfg!(target_os = "linux") {
        outs.push((
            PathBuf::from("/proc/self"),
            "cannot write files in the directory",
        ));
    }
    outs
}

/// Exit 2, the claim's reason naming the directory, and no tracing output.
fn assert_refused(
    what: &str,
    out: &Path,
    why: &str,
    (code, stdout, stderr): (i32, String, String),
) {
    let dir = out.display().to_string();
    assert_eq!(code, 2, "{what} {dir}: {stderr}");
    assert!(
        stderr.contains(&format!("--out {dir}")) && stderr.contains(why),
        "{what} {dir}: '{why}' naming the directory not in {stderr}"
    );
    assert!(stdout.is_empty(), "{what} {dir}: printed results: {stdout}");
}

#[test]
fn sweep_refuses_an_unusable_out_before_tracing() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = led();
    for (out, why) in unusable_outs(tmp.path()) {
        let r = fluoray(&[
            "sweep",
            cfg.to_str().unwrap(),
            "--set-range",
            "cap.phosphor.volume_fraction=0.05:0.2:2",
            "--photons",
            "500",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_refused("sweep", &out, why, r);
    }
}

#[test]
fn optimise_refuses_an_unusable_out_before_tracing() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = led();
    for (out, why) in unusable_outs(tmp.path()) {
        let r = fluoray(&[
            "optimise",
            cfg.to_str().unwrap(),
            "--vary",
            "cap.phosphor.volume_fraction=0.05:0.2",
            "--target",
            "white",
            "--photons",
            "200",
            "--seeds",
            "1",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_refused("optimise", &out, why, r);
    }
}

#[test]
fn optimise_with_a_bad_vary_key_leaves_no_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let (code, _, err) = fluoray(&[
        "optimise",
        led().to_str().unwrap(),
        "--vary",
        "cap.phosphor.volume_fractio=0.05:0.2",
        "--target",
        "white",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--vary"), "{err}");
    assert!(
        !out.exists(),
        "a refused optimise created {}",
        out.display()
    );
}

/// The full (not quick) study traces an 8-million-photon reference first, so a refusal that
/// came after tracing would not come back as the claim's message with nothing printed.
#[test]
fn study_refuses_an_unusable_out_before_the_reference_is_traced() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = led();
    for (out, why) in unusable_outs(tmp.path()) {
        let r = fluoray(&[
            "study",
            cfg.to_str().unwrap(),
            "--bins",
            "16",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_refused("study", &out, why, r);
    }
}

#[test]
fn study_refuses_rungs_whose_photon_count_overflows() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    for (base, rungs) in [("1", "65"), ("32000", "64"), ("32000", "51")] {
        let (code, _, err) = fluoray(&[
            "study",
            led().to_str().unwrap(),
            "--bins",
            "16",
            "--base-photons",
            base,
            "--rungs",
            rungs,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "--base-photons {base} --rungs {rungs}: {err}");
        assert!(
            err.contains(&format!("--rungs {rungs}")) && err.contains("overflows"),
            "{err}"
        );
        assert!(!out.exists(), "a refused study created {}", out.display());
    }
}
