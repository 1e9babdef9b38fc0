//! Production runs under faults: tallies of other run settings refused by resume and merge,
//! empty shards, failed checkpoints, unwritable and locked output directories, partial
//! tallies' per-photon figures, stop signals inside a batch, merge onto its own input, one
//! digest for run, merge and report, and the report of a merged or interrupted shard.

use fluoray::tally::file::TallyFile;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::Duration;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fluoray"))
}

fn led() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: Output) -> String {
    let err = stderr(&o);
    assert!(o.status.success(), "failed ({:?}): {err}", o.status.code());
    err
}

/// Exit code 2 with `needle` in the message.
fn refused(o: Output, needle: &str) -> String {
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "'{needle}' not in: {err}");
    err
}

/// The digest printed on stderr.
fn digest(stderr: &str) -> String {
    let i = stderr.rfind("tally digest ").expect("a digest line") + "tally digest ".len();
    stderr[i..i + 16].to_string()
}

fn run_cmd(out: &Path, photons: u64, extra: &[&str]) -> Command {
    let mut c = bin();
    c.arg("run")
        .arg(led())
        .args(["--photons", &photons.to_string(), "--out"])
        .arg(out)
        .args(extra);
    c
}

fn run(out: &Path, photons: u64, extra: &[&str]) -> Output {
    run_cmd(out, photons, extra).output().unwrap()
}

fn merge(inputs: &[&Path], output: &Path) -> Output {
    bin()
        .arg("merge")
        .args(inputs)
        .arg("-o")
        .arg(output)
        .output()
        .unwrap()
}

fn report(tally: &Path, out: &Path) -> Output {
    bin()
        .arg("report")
        .arg(tally)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn shard_tally(dir: &Path, k: u64, n: u64) -> PathBuf {
    dir.join(format!("led_white.shard-{k}-of-{n}.tally"))
}

const SMALL: [&str; 4] = ["--set", "run.batch_size=256", "--threads", "1"];

#[test]
fn resume_and_merge_refuse_tallies_of_other_bounce_and_roulette_settings() {
    let d = tempfile::tempdir().unwrap();
    let photons = 2048;
    let plain = d.path().join("plain");
    ok(run(
        &plain,
        photons,
        &[&SMALL[..], &["--shard", "0/2"]].concat(),
    ));
    for (setting, name) in [
        ("run.max_bounces=1000", "run.max_bounces"),
        ("run.roulette_weight=0.01", "run.roulette_weight"),
        ("run.roulette_survival=0.5", "run.roulette_survival"),
    ] {
        let other = d.path().join(name);
        let args = [&SMALL[..], &["--set", setting]].concat();
        ok(run(
            &other,
            photons,
            &[&args[..], &["--shard", "1/2"]].concat(),
        ));
        let merged = d.path().join("merged.tally");
        refused(
            merge(
                &[&shard_tally(&plain, 0, 2), &shard_tally(&other, 1, 2)],
                &merged,
            ),
            name,
        );
        assert!(!merged.exists(), "nothing written");
        // the plain shard resumed under the other setting
        let resume = shard_tally(&plain, 0, 2);
        let o = run(
            &d.path().join("resumed"),
            photons,
            &[
                &args[..],
                &["--shard", "0/2", "--resume", resume.to_str().unwrap()],
            ]
            .concat(),
        );
        refused(o, name);
    }
}

#[test]
fn an_empty_shard_is_a_complete_empty_tally() {
    let d = tempfile::tempdir().unwrap();
    // 2000 photons are 2 batches of 1024: shard 0 of 4 is assigned none
    let single = digest(&ok(run(&d.path().join("single"), 2000, &[])));
    let shards = d.path().join("shards");
    for k in 0..4 {
        ok(run(&shards, 2000, &["--shard", &format!("{k}/4")]));
    }
    let empty = shard_tally(&shards, 0, 4);
    let f = TallyFile::read(&empty).unwrap();
    assert_eq!((f.tally.photons, f.header.assigned_batches), (0, (0, 0)));
    assert!(f.complete());
    // resuming it finds nothing to do and ends
    ok(run(
        &shards,
        2000,
        &["--shard", "0/4", "--resume", empty.to_str().unwrap()],
    ));
    let files: Vec<PathBuf> = (0..4).map(|k| shard_tally(&shards, k, 4)).collect();
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let merged = d.path().join("merged.tally");
    let err = ok(merge(&inputs, &merged));
    assert!(!err.contains("incomplete"), "{err}");
    assert_eq!(digest(&err), single);
}

#[cfg(unix)]
#[test]
fn a_failed_checkpoint_is_reported_and_the_run_still_finishes() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    // a directory where the tally goes: every write of the tally fails until it is removed
    let tally = out.join("led_white.tally");
    std::fs::create_dir_all(&tally).unwrap();
    let photons = 60_000u64;
    let mut child = run_cmd(
        &out,
        photons,
        &[&SMALL[..], &["--checkpoint-every", "0.001"]].concat(),
    )
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let mut log = String::new();
    for line in lines.by_ref() {
        let line = line.unwrap();
        log.push_str(&line);
        log.push('\n');
        if line.contains("checkpoint failed") {
            std::fs::remove_dir(&tally).unwrap();
            break;
        }
    }
    assert!(log.contains(&tally.display().to_string()), "{log}");
    for line in lines {
        log.push_str(&line.unwrap());
        log.push('\n');
    }
    let status = child.wait().unwrap();
    assert!(status.success(), "{log}");
    assert!(out.join("summary.json").exists(), "{log}");
    assert_eq!(TallyFile::read(&tally).unwrap().tally.photons, photons);
}

#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_or_uncreatable_out_is_refused_as_bad_input() {
    // /proc/self exists and takes no files, even for root
    let o = run(Path::new("/proc/self"), 2000, &[]);
    let err = refused(o, "/proc/self");
    assert!(err.contains("cannot write files"), "{err}");
    let o = run(Path::new("/proc/self/fluoray-out"), 2000, &[]);
    let err = refused(o, "/proc/self/fluoray-out");
    assert!(err.contains("cannot create"), "{err}");
    let d = tempfile::tempdir().unwrap();
    let t = d.path().join("t");
    ok(run(&t, 2000, &[]));
    let o = report(&t.join("led_white.tally"), Path::new("/proc/self"));
    refused(o, "/proc/self");
}

#[test]
fn a_second_run_into_locked_outputs_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    std::fs::create_dir_all(&out).unwrap();
    // another run holds the whole-run outputs of this directory
    let lock = std::fs::File::create(out.join(".summary.json.lock")).unwrap();
    lock.lock().unwrap();
    let err = refused(run(&out, 2000, &[]), "another fluoray run");
    assert!(err.contains(&out.display().to_string()), "{err}");
    assert!(!out.join("led_white.tally").exists(), "nothing traced");
    let t = d.path().join("t");
    ok(run(&t, 2000, &[]));
    refused(
        report(&t.join("led_white.tally"), &out),
        "another fluoray run",
    );
    // a shard writes only its own files: shards of one run share a directory
    ok(run(&out, 2000, &["--shard", "1/2"]));
    drop(lock);
    ok(run(&out, 2000, &[]));
}

#[test]
fn a_partial_tally_counts_its_events_per_photon_of_the_whole_run() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    ok(run(&out, 32_768, &["--shard", "0/32"]));
    let s = json(&out.join("led_white.shard-0-of-32.summary.json"));
    let codes: Vec<&str> = s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert!(!codes.contains(&"trapping"), "{codes:?}");
    // two computations of the same ratio: scaled events over the run's photons, and over
    // the scaled tally's photons
    let (a, b) = (
        s["interactions_per_photon"].as_f64().unwrap(),
        s["profile"]["interactions_per_photon"].as_f64().unwrap(),
    );
    assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
}

/// Start a run of 2 batches of 32768 photons on one thread, checkpointing after every
/// batch; once the first checkpoint is on disk (the second batch is being traced), send
/// `signal`, and return what the run printed and its exit code.
#[cfg(unix)]
fn signalled_in_a_batch(out: &Path, photons: u64, extra: &[&str], signal: &str) -> Output {
    let args = [
        "--threads",
        "1",
        "--set",
        "run.batch_size=32768",
        "--checkpoint-every",
        "0.001",
    ];
    let mut child: Child = run_cmd(out, photons, &[&args[..], extra].concat())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = |out: &Path| {
        std::fs::read_dir(out).ok().is_some_and(|mut r| {
            r.any(|e| {
                let n = e.unwrap().file_name().to_string_lossy().into_owned();
                n.ends_with(".tally") && !n.starts_with('.')
            })
        })
    };
    while !checkpoint(out) {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    child.wait_with_output().unwrap()
}

#[cfg(unix)]
#[test]
fn sigterm_inside_a_batch_discards_it_and_resume_stays_exact() {
    let d = tempfile::tempdir().unwrap();
    // 4 batches: the streaming pipeline starts batch b + 1 while b's tail runs, so the
    // batches done at the signal are a whole prefix, not always exactly the first
    let photons = 131_072u64;
    let out = d.path().join("cut");
    let o = signalled_in_a_batch(&out, photons, &[], "-TERM");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    let tally = out.join("led_white.tally");
    let f = TallyFile::read(&tally).unwrap();
    let done = f.tally.photons;
    assert!(
        done.is_multiple_of(32_768) && (32_768..photons).contains(&done),
        "whole batches, not all: {done}"
    );
    assert!(
        err.contains(&format!("{done} of {photons} photons")),
        "{err}"
    );
    assert_eq!(f.tally.batch_ranges, vec![(0, done / 32_768)]);
    let args = ["--threads", "1", "--set", "run.batch_size=32768"];
    let full = digest(&ok(run(&d.path().join("full"), photons, &args)));
    let resumed = ok(run(
        &out,
        photons,
        &[&args[..], &["--resume", tally.to_str().unwrap()]].concat(),
    ));
    assert_eq!(digest(&resumed), full, "resume == uninterrupted");
}

#[cfg(unix)]
#[test]
fn sighup_stops_a_scalar_shard_inside_a_batch_and_names_its_share() {
    let d = tempfile::tempdir().unwrap();
    // 4 batches; shard 0 of 2 is batches 0 and 1
    let photons = 131_072u64;
    let out = d.path().join("cut");
    let o = signalled_in_a_batch(
        &out,
        photons,
        &["--engine", "scalar", "--shard", "0/2"],
        "-HUP",
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(
        err.contains("32768 of its 65536 (shard 0 of 2 of a run of 131072) photons"),
        "{err}"
    );
    let tally = shard_tally(&out, 0, 2);
    assert_eq!(TallyFile::read(&tally).unwrap().tally.photons, 32_768);
    let rep = ok(report(&tally, &d.path().join("rep")));
    assert!(
        rep.contains("partial: 32768 of its 65536 (shard 0 of 2"),
        "{rep}"
    );
}

#[test]
fn merge_refuses_to_write_over_one_of_its_inputs() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    for k in 0..2 {
        ok(run(
            &out,
            2048,
            &[&SMALL[..], &["--shard", &format!("{k}/2")]].concat(),
        ));
    }
    let (a, b) = (shard_tally(&out, 0, 2), shard_tally(&out, 1, 2));
    let before = std::fs::read(&a).unwrap();
    refused(merge(&[&a, &b], &a), "is the input");
    // the same file by another spelling
    let other = out.join(".").join(a.file_name().unwrap());
    refused(merge(&[&a, &b], &other), "is the input");
    assert_eq!(std::fs::read(&a).unwrap(), before, "input untouched");
    ok(merge(&[&a, &b], &out.join("led_white.tally")));
}

#[test]
fn run_merge_and_report_print_one_digest_of_a_partial_tally() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    let ran = digest(&ok(run(
        &out,
        4096,
        &[&SMALL[..], &["--shard", "1/4"]].concat(),
    )));
    let shard = shard_tally(&out, 1, 4);
    let merged = d.path().join("m.tally");
    let err = ok(merge(&[&shard], &merged));
    assert!(err.contains("incomplete"), "{err}");
    assert_eq!(digest(&err), ran);
    let rep = d.path().join("rep");
    assert_eq!(digest(&ok(report(&shard, &rep))), ran);
    assert_eq!(
        json(&rep.join("summary.json"))["tally_digest"],
        ran.as_str()
    );
    assert_eq!(digest(&ok(report(&merged, &d.path().join("rep2")))), ran);
}

#[test]
fn the_report_of_merged_shards_names_shards_threads_and_wall_times() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("o");
    let mut walls = Vec::new();
    for k in 0..2 {
        let args = ["--set", "run.batch_size=256", "--threads", "2"];
        ok(run(
            &out,
            4096,
            &[&args[..], &["--shard", &format!("{k}/2")]].concat(),
        ));
        let s = json(&out.join(format!("led_white.shard-{k}-of-2.summary.json")));
        assert_eq!(s["threads"], 2);
        walls.push(s["wall_s"].as_f64().unwrap());
    }
    let merged = out.join("led_white.tally");
    ok(merge(
        &[&shard_tally(&out, 0, 2), &shard_tally(&out, 1, 2)],
        &merged,
    ));
    let err = ok(report(&merged, &out));
    assert!(err.contains("2 shards, 2 threads each"), "{err}");
    assert!(!err.contains("0 threads"), "{err}");
    let s = json(&out.join("summary.json"));
    assert_eq!(
        (s["shards"].as_u64(), s["threads"].as_u64()),
        (Some(2), Some(2))
    );
    assert_eq!(s["wall_s"].as_f64().unwrap(), walls[0].max(walls[1]));
    let total = s["shard_wall_total_s"].as_f64().unwrap();
    assert!(
        (total - (walls[0] + walls[1])).abs() <= 1e-12 * total,
        "{total} vs {walls:?}"
    );
}
