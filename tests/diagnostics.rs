//! Each warning of `fluoray::diagnostics` fires on a scene built to trigger it and stays
//! quiet on the default LED; the polychromatic estimator, where its reweighting spreads,
//! still agrees with the monochromatic one (unbiased), and the warning names the latter.

mod common;

use common::{figure_power, led, run, scene_from_toml};
use fluoray::diagnostics::{self, Warning};

fn codes(w: &[Warning]) -> Vec<&'static str> {
    w.iter().map(|w| w.code).collect()
}

#[test]
fn default_led_is_quiet() {
    let scene = led(&["run.photons=20000"]);
    assert!(diagnostics::scene_warnings(&scene).is_empty());
    let r = run(&scene, 2);
    let w = diagnostics::all(&scene, &r.tally);
    assert!(w.is_empty(), "{w:?}");
    // and the monochromatic estimator on it
    let scene = led(&["run.photons=20000", "run.estimator=\"monochromatic\""]);
    let r = run(&scene, 2);
    assert!(diagnostics::all(&scene, &r.tally).is_empty());
}

#[test]
fn dense_packing_warns_above_0_3() {
    let w = diagnostics::scene_warnings(&led(&["cap.phosphor.volume_fraction=0.45"]));
    assert_eq!(codes(&w), ["dense_packing"], "{w:?}");
    assert!(w[0].message.contains("0.450") && w[0].safer_method.is_some());
    assert!(diagnostics::scene_warnings(&led(&["cap.phosphor.volume_fraction=0.25"])).is_empty());
}

#[test]
fn close_clearance_warns_for_small_grains() {
    // 0.3 um grains at 0.2: clearance 0.3 * (0.905 / 0.2^(1/3) - 1) = 0.16 um, ~0.3 lambda
    let w = diagnostics::scene_warnings(&led(&[
        "cap.phosphor.volume_fraction=0.2",
        "cap.phosphor.diameter_um=0.3",
    ]));
    // with Mie optics such small grains are also strongly non-grey (Rayleigh-like): that
    // warning is right too
    assert!(codes(&w).contains(&"close_clearance"), "{w:?}");
    assert!(
        codes(&w)
            .iter()
            .all(|c| ["close_clearance", "non_grey_extinction"].contains(c)),
        "{w:?}"
    );
}

#[test]
fn narrow_lines_warn_with_coarse_bins() {
    // the die's 22 nm FWHM is narrower than two 24 nm bins of a 16-bin grid
    let w = diagnostics::scene_warnings(&led(&["grid.bins=16", "grid.placement=\"uniform\""]));
    assert_eq!(codes(&w), ["narrow_line"], "{w:?}");
    assert!(w[0].message.contains("die") && w[0].safer_method.as_ref().unwrap().contains("36"));
    // a parametric emission line of 5 nm under 64 bins (6.1 nm)
    let w = diagnostics::scene_warnings(
        &scene_from_toml(&slab_toml("polychromatic", 5.0), &[]).unwrap(),
    );
    assert!(codes(&w).contains(&"narrow_line"), "{w:?}");
}

#[test]
fn narrow_lines_are_judged_by_the_bins_at_the_line() {
    // 16 bins placed for colour: the mean bin is 24 nm as above, but the die's 22 nm FWHM
    // spans 1.94 of the narrow bins at 455 nm (0.92 uniform ones), so 17 bins would do (36)
    let w = diagnostics::scene_warnings(&led(&["grid.bins=16", "grid.placement=\"colour\""]));
    assert_eq!(codes(&w), ["narrow_line"], "{w:?}");
    assert!(
        w[0].message.contains("at 455.0 nm, spanning 1.94 bins"),
        "{w:?}"
    );
    assert!(
        w[0].safer_method.as_ref().unwrap().contains(">= 17"),
        "{w:?}"
    );
    let w = diagnostics::scene_warnings(&led(&["grid.bins=24", "grid.placement=\"colour\""]));
    assert!(w.is_empty(), "{w:?}");
}

#[test]
fn bounce_limit_cut_weight_is_warned() {
    let scene = led(&["run.photons=4000", "run.max_bounces=5"]);
    let r = run(&scene, 2);
    let lost = diagnostics::trapping::lost_fraction(&r.tally);
    assert!(lost > 1e-2, "{lost}");
    let w = diagnostics::run_warnings(&scene, &r.tally);
    assert_eq!(codes(&w), ["bounce_limit"], "{w:?}");
    assert!(w[0].safer_method.as_ref().unwrap().contains("max_bounces"));
}

/// A cube of strongly scattering, non-absorbing grains: a long random walk per photon.
const TRAP: &str = r#"
[run]
photons = 256
batch_size = 64
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[body.cube]
shape = "box"
size_mm = [1.0, 1.0]
z_min_mm = 0.0
z_max_mm = 1.0
refractive_index = 1.5
[body.cube.scattering]
mu_s_per_mm = 600.0
g = 0.0
"#;

#[test]
fn trapping_scene_warns_about_interactions() {
    let scene = scene_from_toml(TRAP, &[]).unwrap();
    let r = run(&scene, 2);
    let n = r.tally.photons as f64;
    let collisions = r.tally.ledger_value(fluoray::tally::LedgerTerm::Collisions) / n;
    eprintln!("{collisions} collisions per photon");
    let w = diagnostics::run_warnings(&scene, &r.tally);
    // the walk's long tail also reaches the default bounce limit (1e5 events): one photon
    // of 256 here, lost_w = 1/256 of the emitted power
    assert_eq!(codes(&w), ["bounce_limit", "trapping"], "{w:?}");
}

/// A slab whose scattering is a 40 nm band (30/mm at the peak) on 0.5/mm of binder
/// absorption: extinction varies 60-fold over the source's flat spectrum. A fluorescent
/// emission band of `fwhm` nm.
fn slab_toml(estimator: &str, fwhm: f64) -> String {
    format!(
        r#"
[run]
photons = 20000
batch_size = 256
estimator = "{estimator}"
[grid]
lo_nm = 420.0
hi_nm = 680.0
bins = 40
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[body.slab]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.0
absorption_per_mm = 0.5
[body.slab.scattering]
mu_s_per_mm = {{ gaussian = {{ peak_nm = 550.0, fwhm_nm = 40.0, peak = 30.0 }} }}
g = 0.0
fluorophore_absorption_per_mm = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 30.0, peak = 2.0 }} }}
[body.slab.scattering.fluorescence]
quantum_yield = 0.9
yield_matrix = {{ parametric = {{ emission_peak_nm = 600.0, emission_fwhm_nm = {fwhm}, reference_excitation_nm = 450.0 }} }}
[detector.reflect]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.transmit]
kind = "escape_hemisphere"
hemisphere = "down"
"#
    )
}

#[test]
fn non_grey_extinction_warns_and_estimators_agree() {
    let poly = scene_from_toml(&slab_toml("polychromatic", 60.0), &[]).unwrap();
    let w = diagnostics::scene_warnings(&poly);
    assert_eq!(codes(&w), ["non_grey_extinction"], "{w:?}");
    assert!(w[0]
        .safer_method
        .as_ref()
        .unwrap()
        .contains("monochromatic"));
    let rp = run(&poly, 2);
    let spread = diagnostics::extinction::reweight_spread(&rp.tally);
    assert!(
        spread > diagnostics::extinction::MAX_REWEIGHT_SPREAD,
        "{spread}"
    );
    assert!(codes(&diagnostics::run_warnings(&poly, &rp.tally)).contains(&"reweight_spread"));

    let mono = scene_from_toml(&slab_toml("monochromatic", 60.0), &[]).unwrap();
    assert!(diagnostics::scene_warnings(&mono).is_empty());
    let rm = run(&mono, 2);
    assert!(diagnostics::run_warnings(&mono, &rm.tally).is_empty());
    // unbiased all the same: the two estimators agree within their errors
    for name in ["reflect", "transmit"] {
        let (p, ps) = figure_power(&poly, &rp, name);
        let (m, ms) = figure_power(&mono, &rm, name);
        let z = (p - m) / ps.hypot(ms);
        eprintln!(
            "{name}: poly {p:.5} +- {ps:.5}, mono {m:.5} +- {ms:.5}, z {z:.2}; spread {spread:.3}"
        );
        assert!(z.abs() < 4.0, "{name}: z = {z}");
        if name == "transmit" {
            // where the weights spread, the polychromatic error bar is the wider (x4 here)
            assert!(ps > 2.0 * ms, "poly se {ps} vs mono se {ms}");
        }
    }
}
