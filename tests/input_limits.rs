//! Input at the edges of its types and sizes: a u64 seed beyond TOML's integers runs end to
//! end; refusals name the flag the user typed; sweeps, config files and tally files have
//! bounds, and devices, FIFOs and corrupt lengths are refused at once (exit 2, the file and
//! the reason named, nothing written). Commands that would grow without bound on a broken
//! build run under an address-space limit, so that such a build fails instead of swapping.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn led() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml")
}

fn fluoray(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .args(args)
        .output()
        .unwrap()
}

/// `fluoray args` with at most 1 GiB of address space.
fn fluoray_bounded(args: &[&str]) -> Output {
    Command::new("sh")
        .args(["-c", "ulimit -v 1048576 && exec \"$0\" \"$@\""])
        .arg(env!("CARGO_BIN_EXE_fluoray"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn refused(o: &Output, needles: &[&str]) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for n in needles {
        assert!(e.contains(n), "'{n}' not in: {e}");
    }
    e
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

const MAX_SEED: &str = "18446744073709551615";

#[test]
fn the_largest_seed_runs_reports_and_sweeps() {
    let out = tempfile::tempdir().unwrap();
    let run = out.path().join("run");
    let o = fluoray(&[
        "run",
        led().to_str().unwrap(),
        "--photons",
        "2000",
        "--seed",
        MAX_SEED,
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&run);
    assert_eq!(s["seed"].as_u64(), Some(u64::MAX));
    // the tally stores the resolved config; a report rebuilds the scene from it
    let rep = out.path().join("report");
    let o = fluoray(&[
        "report",
        run.join("led_white.tally").to_str().unwrap(),
        "--out",
        rep.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = summary(&rep);
    assert_eq!(r["seed"].as_u64(), Some(u64::MAX));
    assert_eq!(r["tally_digest"], s["tally_digest"]);
    let o = fluoray(&[
        "sweep",
        led().to_str().unwrap(),
        "--set-range",
        "cap.phosphor.volume_fraction=0.1:0.12:2",
        "--photons",
        "500",
        "--seed",
        MAX_SEED,
        "--out",
        out.path().join("sweep").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_refused_flag_value_names_the_flag_and_writes_nothing() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("run");
    let o = fluoray(&[
        "run",
        led().to_str().unwrap(),
        "--photons",
        MAX_SEED,
        "--out",
        dir.to_str().unwrap(),
    ]);
    let e = refused(
        &o,
        &[
            "led_white.toml",
            "--photons 18446744073709551615",
            "run.photons",
        ],
    );
    assert!(!e.contains("--set"), "{e}");
    assert!(!dir.exists());
    let o = fluoray(&[
        "run",
        led().to_str().unwrap(),
        "--estimator",
        "fast",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let e = refused(&o, &["led_white.toml", "--estimator fast", "run.estimator"]);
    assert!(!e.contains("--set"), "{e}");
    assert!(!dir.exists());
}

#[test]
fn a_sweep_of_too_many_steps_is_refused_before_building_anything() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("sweep");
    let o = fluoray_bounded(&[
        "sweep",
        led().to_str().unwrap(),
        "--set-range",
        "cap.phosphor.volume_fraction=0:0.2:100000000",
        "--out",
        dir.to_str().unwrap(),
    ]);
    refused(&o, &["--set-range", "STEPS", "at most 10000"]);
    assert!(!dir.exists());
}

#[test]
fn a_device_as_config_or_tally_is_refused_without_reading_it() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let out = tempfile::tempdir().unwrap();
    let o = fluoray_bounded(&["run", "/dev/zero", "--out", out.path().to_str().unwrap()]);
    refused(&o, &["/dev/zero", "character device", "regular files"]);
    let o = fluoray_bounded(&["report", "/dev/zero", "--out", out.path().to_str().unwrap()]);
    refused(&o, &["/dev/zero", "tally", "regular files"]);
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

#[test]
fn a_fifo_as_config_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("scene.toml");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo here
    }
    // A writer that opens as soon as a reader does, so that a build that reads the FIFO
    // gets an empty config and fails this test instead of blocking.
    let path = fifo.clone();
    let writer = std::thread::spawn(move || {
        let _ = std::fs::OpenOptions::new().write(true).open(path);
    });
    let o = fluoray(&["run", fifo.to_str().unwrap()]);
    // release the writer if fluoray never opened the FIFO (O_RDWR never blocks on Linux)
    let _both = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(&fifo)
        .unwrap();
    writer.join().unwrap();
    refused(&o, &["scene.toml", "a FIFO", "regular files"]);
}

#[test]
fn a_config_over_the_size_limit_is_refused_naming_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len((16 << 20) + 1).unwrap(); // sparse: costs no disk
    let o = fluoray_bounded(&["run", big.to_str().unwrap()]);
    refused(
        &o,
        &["big.toml", "config", "16777217 bytes", "limit of 16 MiB"],
    );
}

#[test]
fn a_tally_length_near_2_pow_64_reads_as_truncated() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.tally");
    let mut b = Vec::new();
    b.extend_from_slice(b"FLUORAYT");
    b.extend_from_slice(&fluoray::tally::file::FORMAT_VERSION.to_le_bytes());
    b.extend_from_slice(&u64::MAX.to_le_bytes());
    b.resize(3011421, 0);
    std::fs::write(&path, &b).unwrap();
    let out = dir.path().join("report");
    let o = fluoray(&[
        "report",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = refused(
        &o,
        &[
            "huge.tally",
            "truncated: the header claims 18446744073709551615 bytes",
            "the file has 3011421 bytes",
        ],
    );
    assert!(!e.contains("after the end"), "{e}");
    assert!(!out.join("summary.json").exists());
    // one byte past the claim is still trailing data, at the other end of the range
    let mut b = b.clone();
    b[12..20].copy_from_slice(&((3011421 - 28 - 1) as u64).to_le_bytes());
    std::fs::write(&path, &b).unwrap();
    let o = fluoray(&[
        "report",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&o, &["huge.tally", "1 bytes after the end"]);
}
