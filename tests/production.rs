//! Production runs: shards merged equal one run bit for bit, merge refuses bad inputs with
//! exit code 2, SIGINT leaves a tally that `report` reads and `--resume` finishes to the
//! uninterrupted result, and `kill -9` keeps the last checkpoint written before it.
//!
//! The signal tests never compare clocks or sleep a fixed time: they watch the run's own
//! checkpoint tally and signal once it shows photons traced, so a loaded machine only makes
//! them slower. A deadline guards against a hang only.

use fluoray::tally::file::TallyFile;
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

/// Photons and batches of the whole signal-test run: 400 batches, many checkpoints.
const SIGNAL_PHOTONS: u64 = 204_800;
const SIGNAL_BATCH: u64 = 512;

/// Generous bound on waiting for a checkpoint: only a hang reaches it.
const HANG_GUARD: Duration = Duration::from_secs(300);

/// The checkpoint at `path` once it reads back (written atomically, so a read never sees a
/// torn file) with more than `after` photons. Panics if the child exits first or the hang
/// guard passes.
#[cfg(unix)]
fn wait_for_checkpoint(path: &Path, after: u64, child: &mut std::process::Child) -> TallyFile {
    let t0 = Instant::now();
    loop {
        if let Ok(f) = TallyFile::read(path) {
            if f.tally.photons > after {
                return f;
            }
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "the run exited ({status}) before its checkpoint at {} held more than {after} photons",
                path.display()
            );
        }
        assert!(
            t0.elapsed() < HANG_GUARD,
            "no checkpoint with more than {after} photons at {} after {HANG_GUARD:?}: the run hangs",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// A partial tally: batches 0..k of the run, k * batch photons, fewer than the whole run.
#[cfg(unix)]
fn assert_partial(f: &TallyFile) -> u64 {
    let photons = f.tally.photons;
    assert!(
        photons > 0 && photons < SIGNAL_PHOTONS,
        "partial tally of {photons} photons"
    );
    assert!(!f.complete(), "a partial tally says so");
    let k = photons / SIGNAL_BATCH;
    assert_eq!(
        f.tally.batch_ranges,
        [(0, k)],
        "whole batches from the start"
    );
    assert_eq!(photons, k * SIGNAL_BATCH);
    photons
}

#[cfg(unix)]
fn spawn_signal_run(out: &Path, args: &[&str], stderr: std::process::Stdio) -> std::process::Child {
    bin()
        .arg("run")
        .arg(led())
        .args(["--photons", &SIGNAL_PHOTONS.to_string(), "--out"])
        .arg(out)
        .args(args)
        .stderr(stderr)
        .spawn()
        .unwrap()
}

#[cfg(unix)]
const SIGNAL_ARGS: [&str; 4] = ["--threads", "1", "--set", "run.batch_size=512"];

#[cfg(unix)]
#[test]
fn sigint_leaves_a_readable_tally_and_resume_matches_the_uninterrupted_run() {
    let d = tempfile::tempdir().unwrap();
    let full = digest(&ok(run(
        &d.path().join("full"),
        SIGNAL_PHOTONS,
        &SIGNAL_ARGS,
    )));

    let out = d.path().join("cut");
    let tally = out.join("led_white.tally");
    let mut child = spawn_signal_run(
        &out,
        &[&SIGNAL_ARGS[..], &["--checkpoint-every", "0.01"]].concat(),
        std::process::Stdio::piped(),
    );
    // signal once the run has traced photons, as its checkpoint shows
    let seen = wait_for_checkpoint(&tally, 0, &mut child).tally.photons;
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
    assert!(
        !out.join("summary.json").exists(),
        "no complete-looking summary"
    );
    let f = TallyFile::read(&tally).unwrap();
    let traced = assert_partial(&f);
    assert!(traced >= seen, "{traced} photons kept, {seen} seen before");
    ok(bin()
        .arg("report")
        .arg(&tally)
        .arg("--out")
        .arg(d.path().join("rep"))
        .output()
        .unwrap());
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("rep/summary.json")).unwrap()).unwrap();
    assert_eq!(s["photons"].as_u64(), Some(traced));
    assert_eq!(s["complete"], false);

    let resumed = ok(run(
        &out,
        SIGNAL_PHOTONS,
        &[&SIGNAL_ARGS[..], &["--resume", tally.to_str().unwrap()]].concat(),
    ));
    assert_eq!(digest(&resumed), full, "resume == uninterrupted");
}

#[cfg(unix)]
#[test]
fn kill_9_keeps_the_last_checkpoint_and_resume_matches_the_uninterrupted_run() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("k");
    let tally = out.join("led_white.tally");
    let mut child = spawn_signal_run(
        &out,
        &[&SIGNAL_ARGS[..], &["--checkpoint-every", "0.01"]].concat(),
        std::process::Stdio::null(),
    );
    // two checkpoints with photons: the run checkpoints repeatedly, not only once
    let first = wait_for_checkpoint(&tally, 0, &mut child).tally.photons;
    let seen = wait_for_checkpoint(&tally, first, &mut child).tally.photons;
    child.kill().unwrap(); // SIGKILL: no handler runs
    let _ = child.wait();
    // what the run had checkpointed survives the kill, whole and readable
    let f = TallyFile::read(&tally).unwrap();
    let traced = assert_partial(&f);
    assert!(
        traced >= seen,
        "{traced} photons kept, {seen} seen before the kill"
    );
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
    assert_eq!(s["photons"].as_u64(), Some(traced));
    assert_eq!(s["complete"], false);

    let full = digest(&ok(run(
        &d.path().join("full"),
        SIGNAL_PHOTONS,
        &SIGNAL_ARGS,
    )));
    let resumed = ok(run(
        &out,
        SIGNAL_PHOTONS,
        &[&SIGNAL_ARGS[..], &["--resume", tally.to_str().unwrap()]].concat(),
    ));
    assert_eq!(digest(&resumed), full, "resume == uninterrupted");
}
