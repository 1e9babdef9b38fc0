//! Runs to a target precision: `fluoray run --until` stops at the first batch whose tally
//! meets the targets (the same batch for any thread count or engine), and its outputs equal
//! those of a fixed run of as many photons; a target the cap cannot reach is a warning on a
//! complete run; bad targets are refused with exit 2 and nothing written. `fluoray plan`
//! sizes a run from a pilot.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fluoray"))
}

fn config(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn run(out: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("run")
        .arg(config("configs/led_white.toml"))
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("fluoray runs")
}

fn ok(o: Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "failed: {err}");
    err
}

fn summary(out: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).expect("summary.json"))
        .expect("valid json")
}

fn digest(stderr: &str) -> String {
    let i = stderr.rfind("tally digest ").expect("a digest line") + "tally digest ".len();
    stderr[i..i + 16].to_string()
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn an_until_run_stops_at_the_same_batch_on_every_engine_and_equals_a_fixed_run() {
    let dir = tempfile::tempdir().unwrap();
    // at 16384 photons (the 64 blocks needed first) the central xy error is about 2.5e-3
    let target = 3e-3;
    let until = ["--photons", "400000", "--until", "xy=3e-3", "--seed", "3"];
    let a = dir.path().join("a");
    let da = digest(&ok(run(&a, &[&until[..], &["--threads", "1"]].concat())));
    let b = dir.path().join("b");
    let db = digest(&ok(run(&b, &[&until[..], &["--threads", "2"]].concat())));
    let c = dir.path().join("c");
    let dc = digest(&ok(run(
        &c,
        &[&until[..], &["--engine", "scalar"]].concat(),
    )));
    assert_eq!(da, db);
    assert_eq!(da, dc);
    let s = summary(&a);
    let photons = s["photons"].as_u64().unwrap();
    assert!(s["until"]["met"].as_bool().unwrap());
    assert!(
        photons < 400_000 && photons.is_multiple_of(1024),
        "{photons}"
    );
    assert_eq!(s["photons_total"].as_u64().unwrap(), photons);
    assert!(s["complete"].as_bool().unwrap());
    let reached = num(&s["until"]["reached"]["xy_std_error"]);
    assert!(reached <= target, "{reached}");
    let xy_se = &s["colour"]["central"]["xy_std_error"];
    assert!(num(&xy_se[0]).max(num(&xy_se[1])) <= target);

    // the fixed run of as many photons: the same figures (weights differ in the last bits)
    let f = dir.path().join("f");
    ok(run(
        &f,
        &[
            "--photons",
            &photons.to_string(),
            "--seed",
            "3",
            "--threads",
            "1",
        ],
    ));
    let fixed = summary(&f);
    let rel = |p: &[&str]| {
        let get = |s: &Value| p.iter().fold(s.clone(), |v, k| v[*k].clone());
        let (x, y) = (num(&get(&s)), num(&get(&fixed)));
        ((x - y) / y).abs()
    };
    for path in [
        &["colour", "central", "power_w"][..],
        &["colour", "central", "d"],
        &["colour", "central", "d_std_error"],
        &["colour", "total", "flux_lm"],
        &["ledger", "escaped_w"],
        &["ledger", "heat_w"],
    ] {
        assert!(rel(path) < 1e-9, "{path:?}: {}", rel(path));
    }
    for c in 0..2 {
        let (x, y) = (
            num(&s["colour"]["central"]["xy"][c]),
            num(&fixed["colour"]["central"]["xy"][c]),
        );
        assert!((x - y).abs() < 1e-12, "xy[{c}]: {x} vs {y}");
    }

    // and it reads back as a complete run
    let r = dir.path().join("r");
    let o = bin()
        .arg("report")
        .arg(a.join("led_white.tally"))
        .arg("--out")
        .arg(&r)
        .output()
        .unwrap();
    assert_eq!(digest(&ok(o)), da);
    assert!(summary(&r)["complete"].as_bool().unwrap());
}

#[test]
fn a_target_beyond_the_cap_leaves_a_complete_run_and_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let err = ok(run(&out, &["--photons", "16384", "--until", "xy=1e-5"]));
    assert!(err.contains("targets NOT met"), "{err}");
    let s = summary(&out);
    assert_eq!(s["photons"].as_u64().unwrap(), 16384);
    assert!(!s["until"]["met"].as_bool().unwrap());
    assert!(s["complete"].as_bool().unwrap());
    let w = s["warnings"].as_array().unwrap();
    assert!(w.iter().any(|w| w["code"] == "until_not_met"), "{w:?}");
}

#[test]
fn bad_targets_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str], &str); 4] = [
        (
            "configs/led_white.toml",
            &["--until", "xy=abc"],
            "--until xy=abc",
        ),
        (
            "configs/led_white.toml",
            &["--until", "q=1"],
            "unknown figure",
        ),
        (
            "configs/led_white.toml",
            &["--until", "xy=1e-3", "--shard", "0/2"],
            "--until with --shard",
        ),
        (
            "configs/validation/beer_lambert.toml",
            &["--until", "xy=1e-3"],
            "no central figure",
        ),
    ];
    for (i, (cfg, flags, says)) in cases.iter().enumerate() {
        let out = dir.path().join(format!("o{i}"));
        let o = bin()
            .arg("run")
            .arg(config(cfg))
            .arg("--out")
            .arg(&out)
            .args(*flags)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {err}");
        assert!(err.contains(says), "{flags:?}: {err}");
        assert!(!out.exists(), "{flags:?} wrote {}", out.display());
    }
}

#[test]
fn plan_sizes_a_run_that_meets_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .arg("plan")
        .arg(config("configs/led_white.toml"))
        .args(["--until", "xy=2e-3", "--pilot-photons", "16384", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p: Value = serde_json::from_slice(&o.stdout).unwrap();
    let photons = p["photons"].as_u64().unwrap();
    let range = p["photons_range"].as_array().unwrap();
    assert!(range[0].as_u64().unwrap() <= photons && photons <= range[1].as_u64().unwrap());
    assert!(photons.is_multiple_of(1024) && p["shards"].as_u64().unwrap() >= 1);
    // the planned run reaches the target to within the errors of both error estimates
    // (each from 64 jackknife groups: 1/sqrt(2 x 63) = 8.9 % relative; together 12.6 %)
    let out = dir.path().join("o");
    ok(run(&out, &["--photons", &photons.to_string()]));
    let se = &summary(&out)["colour"]["central"]["xy_std_error"];
    let reached = num(&se[0]).max(num(&se[1]));
    let z = (reached / 2e-3 - 1.0) / 0.126;
    assert!(
        z.abs() < 4.0,
        "xy error {reached} at {photons} photons: z = {z}"
    );
}
