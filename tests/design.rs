//! White-point design on the LED (the paper's section 4.3): a concentration sweep shows the
//! die's blue at zero and an interior minimum of d; bad ranges and keys are refused with exit
//! code 2 before any tracing; the sweep writes its table and figures.

use fluoray::design::sweep::{prepare, run_sweep};
use fluoray::design::SweepRange;
use fluoray::engine::Engine;
use indicatif::ProgressBar;
use std::path::PathBuf;
use std::process::Command;

fn led() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("configs/led_white.toml")
}

#[test]
fn volume_fraction_sweep_has_an_interior_minimum_of_d_and_starts_blue() {
    let range = SweepRange::parse("cap.phosphor.volume_fraction=0:0.3:7").unwrap();
    let values = range.values();
    let prepared = prepare(&led(), &["run.photons=20000".into()], &range.key, &values).unwrap();
    let points: Vec<_> = run_sweep(&prepared, Engine::Pipeline, 2, &ProgressBar::hidden())
        .into_iter()
        .map(|p| p.0)
        .collect();
    let d: Vec<f64> = points.iter().map(|p| p.d.unwrap()).collect();
    println!("d = {d:?}");
    let x0 = points[0].xy.unwrap()[0];
    assert!(
        x0 < 0.2,
        "at zero concentration the centre is blue: x = {x0}"
    );
    let best = (0..d.len()).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap();
    assert!(
        best > 0 && best < d.len() - 1,
        "minimum of d at an end: {d:?}"
    );
    assert!(
        d[best] < 0.5 * d[0] && d[best] < 0.5 * d[d.len() - 1],
        "{d:?}"
    );
    // Common random numbers: every point used the same seed.
    assert!(points.iter().all(|p| p.seed == points[0].seed));
    // Packaging efficiency falls as phosphor is added; the white point has a CCT and an Ra.
    assert!(points[0].efficiency.unwrap() > points[6].efficiency.unwrap());
    let t = points[best].total.as_ref().unwrap();
    assert!(t.cct_k.is_some() && t.ra.is_some(), "{t:?}");
}

fn fluoray(args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_ranges_and_keys_are_refused_before_tracing() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().join("sweep");
    let cfg = led();
    let cfg = cfg.to_str().unwrap();
    let d = dir.to_str().unwrap();
    for (range, needle) in [
        ("cap.phosphor.volume_fractio=0:0.3:3", "volume_fractio"),
        ("cap.phosphor.volume_fraction=0:0.9:3", "0.9"),
        ("cap.phosphor.volume_fraction=0:0.3:1", "at least 2"),
        ("cap.phosphor.volume_fraction=0:x:3", "not a finite number"),
        ("cap.phosphor=0:0.3:3", "table"),
    ] {
        let (code, err) = fluoray(&["sweep", cfg, "--set-range", range, "--out", d]);
        assert_eq!(code, 2, "{range}: {err}");
        assert!(err.contains(needle), "{range}: '{needle}' not in {err}");
        assert!(!dir.exists(), "{range}: nothing may be written");
    }
    for (vary, target) in [
        ("cap.phosphor.volume_fraction=0.3:0", "white"),
        ("cap.phosphor.volume_fractio=0:0.3", "white"),
        ("cap.phosphor.volume_fraction=0:0.3", "green"),
    ] {
        let (code, err) = fluoray(&[
            "optimise", cfg, "--vary", vary, "--target", target, "--out", d,
        ]);
        assert_eq!(code, 2, "{vary} {target}: {err}");
        assert!(!dir.exists());
    }
}

#[test]
fn sweep_writes_its_table_and_figures() {
    let out = tempfile::tempdir().unwrap();
    let (code, err) = fluoray(&[
        "sweep",
        led().to_str().unwrap(),
        "--set-range",
        "cap.phosphor.volume_fraction=0.05:0.2:3",
        "--photons",
        "5000",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.path().join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with(
        "value,r,g,b,d,x,y,cct_k,duv,flux_w,flux_lm,total_x,total_y,total_cct_k,ra,efficiency"
    ));
    assert_eq!(lines.count(), 3);
    for f in ["fig8.png", "fig8.svg", "fig7.png", "sweep.json"] {
        assert!(out.path().join(f).metadata().unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn optimise_states_its_photon_cost_and_an_unreachable_target() {
    // the LED's colour runs from blue to yellow well off the Planckian locus near 5000 K
    // (Duv above 0.01 at its closest), so cct=5000 cannot be met to 0.001 in u'v'
    let out = tempfile::tempdir().unwrap();
    let (code, err) = fluoray(&[
        "optimise",
        led().to_str().unwrap(),
        "--vary",
        "cap.phosphor.volume_fraction=0.02:0.2",
        "--target",
        "cct=5000",
        "--photons",
        "1000",
        "--seeds",
        "1",
        "--out",
        out.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let opt: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("optimum.json")).unwrap()).unwrap();
    assert_eq!(opt["reachable"], false, "{err}");
    assert!(opt["miss_uv"].as_f64().unwrap() > 0.001);
    assert!(err.contains("is not reachable"), "{err}");
    // the cost said up front is what was traced: the searches and the run at the optimum
    let said: u64 = err
        .split("about ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("a photon cost line");
    let traced: u64 = opt["searches"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["photons_traced"].as_u64().unwrap())
        .sum::<u64>()
        + opt["at_optimum"]["photons"].as_u64().unwrap();
    // exact when the scan's best point is inside it (else an upper bound: a minimum at an
    // end of the interval leaves a narrower bracket and fewer golden steps)
    let scan = opt["searches"][0]["scan"].as_array().unwrap();
    let best = (0..scan.len())
        .min_by(|&a, &b| {
            let o = |i: usize| scan[i][1].as_f64().unwrap_or(f64::INFINITY);
            o(a).total_cmp(&o(b))
        })
        .unwrap();
    if best > 0 && best + 1 < scan.len() {
        assert_eq!(said, traced, "{err}");
    } else {
        assert!(said >= traced, "{said} < {traced}: {err}");
    }
}
