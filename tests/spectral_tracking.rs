//! Spectral tracking (docs/model.md, "Spectral tracking") against the exact free flight: on
//! the LED and on the Beer-Lambert validation case the two agree within 4 standard errors,
//! the ledger closes, the validation expectations hold, and the tally does not depend on the
//! engine or the thread count.

mod common;
use common::*;
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::validate::compare::{compare, Arm};

const TRACKING: &str = "run.flight=spectral_tracking";

/// Every check of comparing the exact flight (seed 1) with spectral tracking (seed 2).
fn assert_flights_agree(
    scene_exact: &fluoray::scene::Scene,
    scene_tracked: &fluoray::scene::Scene,
) {
    let a = run(scene_exact, 2);
    let b = run(scene_tracked, 2);
    let checks = compare(
        "flights",
        &Arm {
            label: "exact",
            scene: scene_exact,
            result: &a,
        },
        &Arm {
            label: "tracking",
            scene: scene_tracked,
            result: &b,
        },
        4.0,
    );
    // a tally both arms leave empty (diffuse light of a pure absorber) has nothing to compare
    let checks: Vec<_> = checks
        .into_iter()
        .filter(|c| c.source != "nothing to compare")
        .collect();
    assert!(checks.len() > 3, "{} checks", checks.len());
    let worst = checks
        .iter()
        .filter_map(|c| c.z.map(|z| (z.abs(), &c.quantity)))
        .fold(
            (0.0, None),
            |a, (z, q)| if z > a.0 { (z, Some(q)) } else { a },
        );
    println!(
        "{} checks, largest |z| {:.2} ({:?})",
        checks.len(),
        worst.0,
        worst.1
    );
    let failed: Vec<_> = checks.iter().filter(|c| !c.pass).collect();
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn the_led_agrees_with_the_exact_flight() {
    let exact = led(&["run.photons=24000", "run.seed=1"]);
    let tracked = led(&["run.photons=24000", "run.seed=2", TRACKING]);
    assert_flights_agree(&exact, &tracked);
}

#[test]
fn ledger_closes_on_the_led() {
    let scene = led(&["run.photons=20000", TRACKING]);
    let imb = fluoray::report::summary::relative_imbalance(&run(&scene, 2).tally);
    assert!(imb.abs() < 1e-9, "relative imbalance {imb}");
}

#[test]
fn beer_lambert_holds_and_agrees_with_the_exact_flight() {
    use fluoray::validate::{check::judge, measure};
    let path = configs().join("validation/beer_lambert.toml");
    let load = |ov: &[&str]| {
        let ov: Vec<String> = ov.iter().map(|s| s.to_string()).collect();
        fluoray::scene::load(&path, &ov).expect("beer_lambert.toml")
    };
    let exact = load(&["run.photons=40000", "run.seed=1"]);
    let tracked = load(&["run.photons=40000", "run.seed=2", TRACKING]);
    let cfg = fluoray::config::load_config(&path, &[]).unwrap().config;
    let r = run(&tracked, 2);
    for (name, x) in &cfg.expect {
        let q = measure::resolve(&tracked, name, x).unwrap();
        let m = measure::evaluate(&q, &r);
        let (z, rule, pass) = judge(
            m.value,
            m.std_error,
            x.reference,
            x.reference_std_error,
            x.tolerance,
        );
        println!(
            "{name}: {} +- {} vs {}: z = {z:?} ({rule})",
            m.value, m.std_error, x.reference
        );
        assert!(pass, "{name}: z = {z:?}");
    }
    assert_flights_agree(&exact, &tracked);
}

#[test]
fn one_digest_for_every_engine_and_thread_count() {
    let mut digests = Vec::new();
    for batch_size in [256, 1024] {
        let bs = format!("run.batch_size={batch_size}");
        let scene = led(&["run.photons=4000", &bs, TRACKING]);
        for (engine, threads) in [
            (Engine::Pipeline, 1),
            (Engine::Pipeline, 3),
            (Engine::Scalar, 2),
        ] {
            let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
            digests.push(fluoray::tally::tally_digest(&t));
        }
    }
    assert!(digests.iter().all(|d| *d == digests[0]), "{digests:?}");
}
