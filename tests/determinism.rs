//! Per-photon random streams: on every validation case the scalar and pipeline engines give
//! one tally, bit for bit, at a cheap photon count (two batch sizes, two thread counts),
//! under either free flight (`run.flight`).

mod common;
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::scene::load as load_scene;

#[test]
fn both_engines_give_one_digest_on_every_validation_case() {
    let dir = common::configs().join("validation");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .expect("configs/validation")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 10, "{} cases", cases.len());
    for (case, flight) in cases
        .iter()
        .flat_map(|c| ["exact", "spectral_tracking"].map(|f| (c, f)))
    {
        let mut digests = Vec::new();
        for batch_size in [256, 1024] {
            let ov = vec![
                "run.photons=3000".to_string(),
                format!("run.batch_size={batch_size}"),
                format!("run.flight={flight}"),
            ];
            let scene = load_scene(case, &ov).unwrap_or_else(|e| panic!("{}: {e}", case.display()));
            for (engine, threads) in [(Engine::Pipeline, 2), (Engine::Scalar, 1)] {
                let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
                assert_eq!(t.photons, 3000, "{}", case.display());
                digests.push(fluoray::tally::tally_digest(&t));
            }
        }
        assert!(
            digests.iter().all(|d| *d == digests[0]),
            "{} ({flight}): {digests:?}",
            case.display()
        );
    }
}

#[test]
fn hero_packets_give_one_digest_on_every_validation_case() {
    // the hero estimator: scalar and pipeline engines, 1 and 2 threads, two batch sizes
    let dir = common::configs().join("validation");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .expect("configs/validation")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    cases.sort();
    for case in &cases {
        let mut digests = Vec::new();
        for batch_size in [256, 1024] {
            let ov = vec![
                "run.photons=3000".to_string(),
                format!("run.batch_size={batch_size}"),
                "run.estimator=\"hero\"".to_string(),
            ];
            let scene = load_scene(case, &ov).unwrap_or_else(|e| panic!("{}: {e}", case.display()));
            for (engine, threads) in [
                (Engine::Pipeline, 2),
                (Engine::Pipeline, 1),
                (Engine::Scalar, 2),
            ] {
                let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
                assert_eq!(t.photons, 3000, "{}", case.display());
                digests.push(fluoray::tally::tally_digest(&t));
            }
        }
        assert!(
            digests.iter().all(|d| *d == digests[0]),
            "{}: {digests:?}",
            case.display()
        );
    }
}
