//! Survival weighting of monochromatic collisions (`run.absorption = "weighted"`) as a whole:
//! every validation case's expectations hold under it; both engines give one tally at any
//! thread count and batch size; on an absorbing slab it agrees with the analog game within
//! 4 standard errors at a lower variance per photon, and its ledger closes; the hero
//! estimator refuses it by name.

mod common;
use fluoray::config::Estimator;
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::report::summary::relative_imbalance;
use fluoray::tally::LedgerTerm;
use fluoray::validate::{run_case_with, select_cases, table, SuiteResult};

const WEIGHTED: &str = "run.absorption=\"weighted\"";

#[test]
fn every_validation_case_passes_with_weighted_monochromatic_collisions() {
    let dir = common::configs().join("validation");
    let paths = select_cases(&dir, &[]).expect("the cases");
    let cases: Vec<_> = paths
        .iter()
        .map(|p| {
            run_case_with(
                p,
                Some(40_000),
                2,
                Engine::Pipeline,
                Some(&[Estimator::Monochromatic]),
                &[WEIGHTED.to_string()],
            )
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        })
        .collect();
    let s = SuiteResult::of(cases, 0.0);
    let text = table::render(&s);
    println!("{text}");
    assert!(s.checks >= 40, "only {} checks ran\n{text}", s.checks);
    assert!(s.failed == 0, "{text}");
}

#[test]
fn weighted_collisions_give_one_digest_for_both_engines() {
    let dir = common::configs().join("validation");
    for case in select_cases(&dir, &[]).expect("the cases") {
        let mut digests = Vec::new();
        for batch_size in [256, 1024] {
            let ov = vec![
                "run.photons=3000".to_string(),
                format!("run.batch_size={batch_size}"),
                "run.estimator=\"monochromatic\"".to_string(),
                WEIGHTED.to_string(),
            ];
            let scene = fluoray::scene::load(&case, &ov)
                .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
            for (engine, threads) in [(Engine::Pipeline, 2), (Engine::Scalar, 1)] {
                let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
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

/// A slab that absorbs as much as it scatters (single-scattering albedo 1/2), with a
/// fluorophore that re-emits half of what it absorbs, lit by a pencil beam.
const ABSORBING_SLAB: &str = r#"
[run]
estimator = "monochromatic"
photons = 200000
seed = 5
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 12
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = { gaussian = { peak_nm = 450.0, fwhm_nm = 20.0 } }
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.0
absorption_per_mm = 1.0
[body.slab.scattering]
mu_s_per_mm = 3.0
g = 0.5
fluorophore_absorption_per_mm = 2.0
[body.slab.scattering.fluorescence]
quantum_yield = 0.5
yield_matrix = { parametric = { emission_peak_nm = 560.0, emission_fwhm_nm = 80.0, reference_excitation_nm = 450.0, peak_shift_per_nm = 0.3 } }
[detector.up]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.down]
kind = "escape_hemisphere"
hemisphere = "down"
"#;

#[test]
fn weighting_agrees_with_the_analog_game_at_a_lower_variance() {
    let analog = common::scene_from_toml(ABSORBING_SLAB, &[]).expect("the slab");
    let weighted = common::scene_from_toml(ABSORBING_SLAB, &[WEIGHTED]).expect("the slab");
    let (ra, rw) = (common::run(&analog, 2), common::run(&weighted, 2));
    for t in [&ra.tally, &rw.tally] {
        let imbalance = relative_imbalance(t);
        assert!(imbalance.abs() < 1e-12, "ledger imbalance {imbalance:e}");
    }
    // the escaping power against the heat: what the absorb-or-survive draw decides
    for term in [LedgerTerm::Escaped, LedgerTerm::Heat] {
        let (a, w) = (ra.tally.ledger(term), rw.tally.ledger(term));
        let (sa, sw) = (a.std_error, w.std_error);
        let z = (w.value - a.value) / (sa * sa + sw * sw).sqrt();
        println!(
            "{term:?}: analog {:.5} +- {sa:.2e}, weighted {:.5} +- {sw:.2e}, z {z:+.2}",
            a.value, w.value
        );
        assert!(z.abs() < 4.0, "{term:?}: z = {z}");
        // measured: 0.69 of the analog variance at this seed; each variance is known to
        // about 5 % (block moments over 781 blocks), so 0.85 lies some 2 standard errors
        // above the measured ratio and below the 1 of an unweighted game
        assert!(
            sw * sw < 0.85 * sa * sa,
            "{term:?}: weighted variance {:.3} of the analog one",
            (sw / sa).powi(2)
        );
    }
    // each hemisphere agrees too (jackknife errors over 64 block groups)
    for name in ["up", "down"] {
        let (a, sa) = common::figure_power(&analog, &ra, name);
        let (w, sw) = common::figure_power(&weighted, &rw, name);
        let z = (w - a) / (sa * sa + sw * sw).sqrt();
        println!("{name}: analog {a:.5} +- {sa:.2e}, weighted {w:.5} +- {sw:.2e}, z {z:+.2}");
        assert!(z.abs() < 4.0, "{name}: z = {z}");
    }
}

#[test]
fn the_hero_estimator_refuses_weighted_collisions_by_name() {
    let ov = ["run.estimator=\"hero\"", WEIGHTED];
    let err = match common::scene_from_toml(ABSORBING_SLAB, &ov) {
        Ok(_) => panic!("hero with weighted collisions was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("run.absorption"), "{err}");
    // a polychromatic packet is weighted already: the option is accepted and changes nothing
    let poly = ["run.estimator=\"polychromatic\"", "run.photons=3000"];
    let plain = common::scene_from_toml(ABSORBING_SLAB, &poly).expect("poly");
    let with =
        common::scene_from_toml(ABSORBING_SLAB, &[poly[0], poly[1], WEIGHTED]).expect("poly");
    let digest = |s| fluoray::tally::tally_digest(&common::run(s, 1).tally);
    assert_eq!(digest(&plain), digest(&with));
}
