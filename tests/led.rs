//! The white LED (docs/model.md, the white LED): the ledger closes, photon number is
//! conserved when nothing absorbs, the bare die shows its blue square, phosphor moves the
//! colour to yellow, and results do not depend on the engine, the thread count or the batch
//! size.

mod common;
use common::*;
use fluoray::tally::LedgerTerm;

fn relative_imbalance(r: &fluoray::pipeline::RunResult) -> f64 {
    fluoray::report::summary::relative_imbalance(&r.tally)
}

#[test]
fn ledger_closes_on_the_led() {
    let scene = led(&["run.photons=20000"]);
    let r = run(&scene, 2);
    let imb = relative_imbalance(&r);
    assert!(imb.abs() < 1e-9, "relative imbalance {imb}");
    // every fate is present in this scene
    for t in [LedgerTerm::Escaped, LedgerTerm::Absorbed, LedgerTerm::Heat] {
        assert!(r.tally.ledger_value(t) > 0.0, "{t:?} is empty");
    }
}

#[test]
fn photon_number_is_conserved_with_qy_one_and_no_losses() {
    let scene = led(&[
        "run.photons=40000",
        "surface.die.reflectance=1.0",
        "surface.housing.reflectance=1.0",
    ]);
    let r = run(&scene, 2);
    let l = |t: LedgerTerm| r.tally.ledger_value(t);
    assert!(l(LedgerTerm::Absorbed) < 1e-12 * l(LedgerTerm::Emitted));
    let emitted = l(LedgerTerm::EmittedPhotons);
    let escaped = r.tally.ledger(LedgerTerm::EscapedPhotons);
    let z = (escaped.value - emitted) / escaped.std_error;
    assert!(
        z.abs() < 4.0,
        "photons out {} +- {} vs in {emitted}: z = {z}",
        escaped.value,
        escaped.std_error
    );
    // while the power falls by the Stokes loss, which is heat
    assert!(l(LedgerTerm::Heat) > 0.05 * l(LedgerTerm::Emitted));
    assert!(relative_imbalance(&r).abs() < 1e-9);
}

#[test]
fn bare_die_shows_its_square_and_its_spectrum() {
    // the polychromatic packet carries the die's spectrum exactly (a monochromatic photon
    // only on average)
    let scene = led(&[
        "run.photons=40000",
        "cap.phosphor.volume_fraction=0",
        "run.estimator=\"polychromatic\"",
    ]);
    let r = run(&scene, 2);
    // the spectrum leaving the cap is the source's, scaled (Fresnel and the housing are grey)
    let src = emitted_spectrum(&scene, &r);
    let (_, top) = scene.layout.detector("top").unwrap();
    let out = block(&scene, &r, top.first_block);
    let (ss, so): (f64, f64) = (src.iter().sum(), out.iter().sum());
    for k in 0..scene.grid.bins {
        assert!((src[k] / ss - out[k] / so).abs() < 1e-12, "bin {k}");
    }
    // and lies over the die: the exitance above the die's centre is far above the rim's
    let (_, map) = scene.layout.detector("top_map").unwrap();
    let (mut centre, mut nc, mut rim, mut nr) = (0.0, 0, 0.0, 0);
    for iy in 0..64 {
        for ix in 0..64 {
            let (x, y) = (
                -1.25 + (ix as f64 + 0.5) * 2.5 / 64.0,
                -1.25 + (iy as f64 + 0.5) * 2.5 / 64.0,
            );
            let b = map.first_block + iy * 64 + ix;
            let p: f64 = r.tally.block(b).iter().sum();
            if x.abs() < 0.3 && y.abs() < 0.3 {
                centre += p;
                nc += 1;
            } else if (x * x + y * y).sqrt() > 1.0 && (x * x + y * y).sqrt() < 1.25 {
                rim += p;
                nr += 1;
            }
        }
    }
    let ratio = (centre / nc as f64) / (rim / nr as f64);
    assert!(ratio > 10.0, "centre/rim exitance {ratio}");
}

#[test]
fn phosphor_moves_the_colour_towards_yellow() {
    let xy = |vf: &str| {
        let scene = led(&[
            "run.photons=20000",
            &format!("cap.phosphor.volume_fraction={vf}"),
        ]);
        let r = run(&scene, 2);
        let f = scene.figures.index("central").unwrap();
        let x = r
            .tally
            .figures
            .derived(f, |v| Some(v[1] / (v[1] + v[2] + v[3])))
            .unwrap();
        let y = r
            .tally
            .figures
            .derived(f, |v| Some(v[2] / (v[1] + v[2] + v[3])))
            .unwrap();
        (x, y)
    };
    let ((x0, _), (y0, _)) = xy("0");
    assert!(x0 < 0.2, "bare die is blue: x = {x0}");
    let ((x1, sx1), (y1, sy1)) = xy("0.12");
    let ((x2, sx2), (y2, sy2)) = xy("0.2");
    assert!(x1 - x0 > 4.0 * sx1 && y1 - y0 > 4.0 * sy1);
    assert!((x2 - x1) > 4.0 * (sx1.hypot(sx2)) && (y2 - y1) > 4.0 * (sy1.hypot(sy2)));
}

#[test]
fn tallies_do_not_depend_on_the_thread_count() {
    let scene = led(&["run.photons=6000", "run.batch_size=256"]);
    let a = run(&scene, 1);
    let b = run(&scene, 3);
    assert_eq!(a.tally, b.tally, "bit-identical tallies");
}

#[test]
fn led_yield_keeps_qy_one_on_the_grid() {
    // the CSV matrix has QY = 1 per row; resampling onto bins and the bin-level Stokes cut
    // must not lose photons where the grains absorb
    let scene = led(&[]);
    let m = &scene.media[1];
    let fl = m.fluorescence.as_ref().unwrap();
    for k in 0..scene.grid.bins {
        if m.phosphor_albedo[k] > 1e-3 * m.phosphor_albedo.iter().cloned().fold(0.0, f64::max)
            && scene.lambda_nm[k] < 560.0
        {
            let qy = fl.quantum_yield[k];
            assert!(
                (qy - 1.0).abs() < 2e-3,
                "QY at {:.1} nm = {qy}",
                scene.lambda_nm[k]
            );
        }
    }
}

#[test]
fn one_digest_for_every_engine_thread_count_and_batch_size() {
    // photon i draws from stream (seed, i) and the tally blocks photons by index, so the
    // engine, the thread count and the batch size (multiples of 256) change nothing
    use fluoray::engine::{trace, Engine, TraceOptions};
    let mut digests = Vec::new();
    for batch_size in [256, 4096] {
        let bs = format!("run.batch_size={batch_size}");
        let scene = led(&["run.photons=6000", &bs]);
        for engine in [Engine::Pipeline, Engine::Scalar] {
            for threads in [1, 2, 8] {
                let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
                assert_eq!(t.photons, 6000);
                let d = fluoray::tally::tally_digest(&t);
                digests.push((
                    format!("{engine:?} {threads} threads, batch {batch_size}"),
                    d,
                ));
            }
        }
    }
    let first = &digests[0].1;
    assert!(
        digests.iter().all(|(_, d)| d == first),
        "digests differ: {digests:#?}"
    );
}
