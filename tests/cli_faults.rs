//! Faults of `validate`, `study` and `bench` at their edges: too few statistical blocks for
//! an error estimate, refusals that leave nothing behind, flags that must not be silently
//! bent, and the default scene found from any working directory.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `fluoray ARGS` in `dir`: (exit code, stdout, stderr).
fn fluoray_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn fluoray(args: &[&str]) -> (i32, String, String) {
    fluoray_in(&repo(), args)
}

#[test]
fn validate_refuses_too_few_blocks_for_a_standard_error() {
    // 1000 photons at 256 per block: 4 blocks, so a t with 3 degrees of freedom (or no
    // error at all below 257 photons) would be judged as a normal z
    for photons in ["1000", "200"] {
        let (code, out, err) = fluoray(&["validate", "--photons", photons, "--threads", "1"]);
        assert_eq!(code, 2, "--photons {photons}: stdout {out} stderr {err}");
        for n in [
            &format!("--photons {photons}") as &str,
            "8192",
            "32",
            ".toml",
        ] {
            assert!(err.contains(n), "'{n}' not in: {err}");
        }
        assert!(out.is_empty(), "nothing traced, nothing printed: {out}");
    }
}

#[test]
fn validate_at_the_stated_minimum_runs_and_its_errors_are_finite() {
    let (code, out, err) = fluoray(&[
        "validate",
        "--photons",
        "8192",
        "--threads",
        "1",
        "--json",
        "beer_lambert",
        "mcml_slab",
    ]);
    assert_eq!(code, 0, "{err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    for case in s["cases"].as_array().unwrap() {
        for c in case["checks"].as_array().unwrap() {
            // serde writes NaN as null (z is undefined for the exact checks only)
            assert!(c["std_error"].is_number(), "{c}");
            assert!(c["pass"] == true, "{c}");
        }
    }
}

#[test]
fn study_refusing_a_bad_config_leaves_no_output_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let cases: [&[&str]; 3] = [
        &["--set", "cap.phosphor.volume_fraction=0.9"],
        &["--bins", "0"],
        &["--reference-photons", "0"],
    ];
    for (i, extra) in cases.iter().enumerate() {
        let out = tmp.path().join(format!("s{i}"));
        let mut args = vec!["study", "--quick", "--threads", "1", "--out"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let (code, _, err) = fluoray(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(!out.exists(), "{extra:?}: {} was created", out.display());
    }
}

#[test]
fn bench_refuses_zero_repeats_and_zero_photons() {
    let (code, out, err) = fluoray(&["bench", "--repeat", "0", "--photons", "2048"]);
    assert_eq!(code, 2, "{out} {err}");
    assert!(err.contains("--repeat 0"), "{err}");
    let (code, _, err) = fluoray(&["bench", "--photons", "0", "--repeat", "1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--photons 0"), "{err}");
}

#[test]
fn bench_and_study_find_the_bundled_scene_from_another_directory() {
    let elsewhere = tempfile::tempdir().unwrap();
    let (code, out, err) = fluoray_in(
        elsewhere.path(),
        &[
            "bench",
            "--photons",
            "2048",
            "--repeat",
            "1",
            "--threads",
            "1",
            "--json",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["scene"], "led_white");
    let study_out = elsewhere.path().join("study");
    let (code, _, err) = fluoray_in(
        elsewhere.path(),
        &[
            "study",
            "--quick",
            "--bins",
            "16",
            "--base-photons",
            "512",
            "--rungs",
            "1",
            "--reference-photons",
            "2048",
            "--threads",
            "1",
            "--out",
            study_out.to_str().unwrap(),
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(study_out.join("study.json").is_file());
}
