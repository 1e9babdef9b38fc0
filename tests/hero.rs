//! The hero-wavelength estimator as a whole: every validation case's expectations hold under
//! it, and on the cases that compare estimators it agrees with both the polychromatic and the
//! monochromatic estimator (central xy, d, flux, every figure and exit spectrum, within 4
//! combined standard errors, Sidak-corrected); the ledger closes on the LED with 4 and 8
//! lanes; a bad lane count is refused by name.

mod common;
use fluoray::config::Estimator;
use fluoray::engine::Engine;
use fluoray::validate::{run_case_as, select_cases, table, SuiteResult};

#[test]
fn every_validation_case_passes_under_hero_and_agrees_with_both_estimators() {
    let dir = common::configs().join("validation");
    let paths = select_cases(&dir, &[]).expect("the cases");
    let cases: Vec<_> = paths
        .iter()
        .map(|p| {
            run_case_as(
                p,
                Some(40_000),
                2,
                Engine::Pipeline,
                Some(&[Estimator::Hero]),
            )
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        })
        .collect();
    // every comparison counts, the dye plate's poly against hero included: its far-red
    // disagreement was hero's bins of negligible weight reading as exact (docs/
    // architecture.md, "Decision: the LSC estimator comparison")
    let s = SuiteResult::of(cases, 0.0);
    let text = table::render(&s);
    println!("{text}");
    assert!(s.failed == 0, "{text}");
    // the hero arm ran everywhere, and was compared with both others on the LED cases
    for c in &s.cases {
        assert!(
            c.checks.iter().any(|k| k.estimator.contains("hero")),
            "{}: no hero check",
            c.case
        );
    }
    for est in ["poly vs hero", "mono vs hero"] {
        assert!(
            s.cases
                .iter()
                .flat_map(|c| &c.checks)
                .any(|k| k.estimator == est && k.quantity == "central zone d (eq. 7)"),
            "no {est} comparison of d"
        );
    }
}

#[test]
fn the_ledger_closes_on_the_led_with_four_and_eight_lanes() {
    for lanes in ["4", "8"] {
        let scene = common::led(&[
            "run.estimator=\"hero\"",
            &format!("run.hero_lanes={lanes}"),
            "run.photons=4096",
        ]);
        let r = common::run(&scene, 2);
        let imb = fluoray::report::summary::relative_imbalance(&r.tally);
        println!("{lanes} lanes: relative imbalance {imb:e}");
        assert!(imb.abs() < 1e-9, "{lanes} lanes: {imb:e}");
    }
}

#[test]
fn a_lane_count_other_than_four_or_eight_is_refused() {
    let path = common::configs().join("led_white.toml");
    for bad in ["run.hero_lanes=3", "run.hero_lanes=0", "run.hero_lanes=16"] {
        let e = fluoray::scene::load(&path, &[bad.to_string()])
            .err()
            .expect("refused");
        let msg = e.to_string();
        assert!(
            msg.contains("run.hero_lanes") && msg.contains("4 or 8"),
            "{msg}"
        );
    }
}
