//! Production runs: shards merged equal one run bit for bit, merge refuses bad
//! inputs with exit code 2, SIGINT leaves a tally that `report` reads and `--resume`
//! finishes to the uninterrupted result, and `kill -9` loses at most one checkpoint interval.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fluoray"))
}

fn led() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml")
}

fn ok(o: Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "failed: {err}");
    err
}

/// The digest printed on stderr.
fn digest(stderr: &str) -> String {
    let i = stderr.rfind("tally digest ").expect("a digest line") + "tally digest ".len();
    stderr[i..i + 16].to_string()
}

fn run(out: &Path, photons: u64, extra: &[&str]) -> Output {
    bin()
        .arg("run")
        .arg(led())
        .args(["--photons", &photons.to_string(), "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn four_shards_merged_equal_the_single_run_and_bad_merges_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let single = digest(&ok(run(
        &d.path().join("single"),
        12_000,
        &["--set", "run.batch_size=256"],
    )));
    let shards = d.path().join("shards");
    for k in 0..4 {
        ok(run(
            &shards,
            12_000,
            &[
                "--set",
                "run.batch_size=256",
                "--shard",
                &format!("{k}/4"),
                "--threads",
                "1",
            ],
        ));
    }
    let files: Vec<PathBuf> = (0..4)
        .map(|k| shards.join(format!("led_white.shard-{k}-of-4.tally")))
        .collect();
    // merge in a scrambled order: fixed-point sums do not care
    let merged = d.path().join("merged.tally");
    let err = ok(bin()
        .arg("merge")
        .args([&files[2], &files[0], &files[3], &files[1]])
        .arg("-o")
        .arg(&merged)
        .output()
        .unwrap());
    assert_eq!(digest(&err), single, "merged shards == single run");
    let rep = ok(bin()
        .arg("report")
        .arg(&merged)
        .arg("--out")
        .arg(d.path().join("rep"))
        .output()
        .unwrap());
    assert_eq!(digest(&rep), single);
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("rep/summary.json")).unwrap()).unwrap();
    assert_eq!(s["complete"], true);
    assert_eq!(s["photons"], 12_000);

    let refused = |inputs: &[&Path], needle: &str| {
        let out = d.path().join("refused.tally");
        let o = bin()
            .arg("merge")
            .args(inputs)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "'{needle}' not in {err}");
        assert!(!out.exists(), "nothing written");
    };
    // a shard twice
    refused(&[&files[0], &files[1], &files[0]], "given twice");
    // a shard of another scene
    let other = d.path().join("other");
    ok(run(
        &other,
        12_000,
        &[
            "--set",
            "run.batch_size=256",
            "--shard",
            "1/4",
            "--set",
            "cap.phosphor.volume_fraction=0.2",
        ],
    ));
    refused(
        &[&files[0], &other.join("led_white.shard-1-of-4.tally")],
        "different scene",
    );
    // a truncated file
    let bytes = std::fs::read(&files[3]).unwrap();
    let cut = d.path().join("cut.tally");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    refused(&[&files[0], &cut], "truncated");
    // a flipped bit
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 3] ^= 0x10;
    let fl = d.path().join("flip.tally");
    std::fs::write(&fl, &flipped).unwrap();
    refused(&[&fl], "checksum");
    // wrong magic, newer version
    let mut magic = bytes.clone();
    magic[0] = b'X';
    let mg = d.path().join("magic.tally");
    std::fs::write(&mg, &magic).unwrap();
    refused(&[&mg], "wrong magic");
    let mut newer = bytes.clone();
    newer[8] = 9;
    let nv = d.path().join("newer.tally");
    std::fs::write(&nv, &newer).unwrap();
    refused(&[&nv], "newer");
    // missing shards are reported, and the result says it is incomplete
    let part = d.path().join("part.tally");
    let err = ok(bin()
        .arg("merge")
        .args([&files[0], &files[2]])
        .arg("-o")
        .arg(&part)
        .output()
        .unwrap());
    assert!(
        err.contains("incomplete") && err.contains("missing batches"),
        "{err}"
    );
}

#[cfg(unix)]
#[test]
fn sigint_leaves_a_readable_tally_and_resume_matches_the_uninterrupted_run() {
    let d = tempfile::tempdir().unwrap();
    let photons = 200_000u64;
    let args = ["--threads", "1", "--set", "run.batch_size=512"];
    let full = digest(&ok(run(&d.path().join("full"), photons, &args)));

    let out = d.path().join("cut");
    let child = bin()
        .arg("run")
        .arg(led())
        .args(["--photons", &photons.to_string(), "--out"])
        .arg(&out)
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    // SIGINT, as Ctrl-C sends
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    let tally = out.join("led_white.tally");
    assert!(
        !out.join("summary.json").exists(),
        "no complete-looking summary"
    );
    ok(bin()
        .arg("report")
        .arg(&tally)
        .arg("--out")
        .arg(d.path().join("rep"))
        .output()
        .unwrap());
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("rep/summary.json")).unwrap()).unwrap();
    let traced = s["photons"].as_u64().unwrap();
    assert!(
        traced > 0 && traced < photons,
        "partial tally of {traced} photons"
    );
    assert_eq!(s["complete"], false);

    let resumed = ok(run(
        &out,
        photons,
        &[&args[..], &["--resume", tally.to_str().unwrap()]].concat(),
    ));
    assert_eq!(digest(&resumed), full, "resume == uninterrupted");
}

#[cfg(unix)]
#[test]
fn kill_9_loses_at_most_one_checkpoint_interval() {
    let d = tempfile::tempdir().unwrap();
    let photons = 200_000u64;
    let args = [
        "--threads",
        "1",
        "--set",
        "run.batch_size=512",
        "--checkpoint-every",
        "0.2",
    ];
    let out = d.path().join("k");
    let mut child = bin()
        .arg("run")
        .arg(led())
        .args(["--photons", &photons.to_string(), "--out"])
        .arg(&out)
        .args(args)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    std::thread::sleep(Duration::from_millis(1200));
    child.kill().unwrap(); // SIGKILL: no handler runs
    let _ = child.wait();
    let killed_after = t0.elapsed().as_secs_f64();
    let tally = out.join("led_white.tally");
    let rep = d.path().join("rep");
    ok(bin()
        .arg("report")
        .arg(&tally)
        .arg("--out")
        .arg(&rep)
        .output()
        .unwrap());
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(rep.join("summary.json")).unwrap()).unwrap();
    let traced = s["photons"].as_u64().unwrap() as f64;
    let checkpoint_wall = s["wall_s"].as_f64().unwrap();
    // the checkpoint is at most one interval (plus a batch) behind the kill, counting start-up
    assert!(traced > 0.0);
    assert!(
        checkpoint_wall > killed_after - 0.2 - 0.6,
        "checkpoint at {checkpoint_wall} s, killed at {killed_after} s"
    );
    let full = digest(&ok(run(&d.path().join("full"), photons, &args[..4])));
    let resumed = ok(run(
        &out,
        photons,
        &[&args[..4], &["--resume", tally.to_str().unwrap()]].concat(),
    ));
    assert_eq!(digest(&resumed), full);
}
