//! The LSC loss split (docs/model.md, "The LSC loss split"): its parts add up to the
//! incident power to rounding under every estimator, and on a plate whose parts have closed
//! forms (a source wider than the plate, a dye absorbing every photon that enters and
//! re-emitting with quantum yield 0.5 one line where it does not absorb) each part is its
//! closed form within |z| < 4.

mod common;

use common::{configs, run, scene_from_toml};
use fluoray::report::lsc::lsc_figures;
use fluoray::report::lsc_losses::{LossPart, LossSplit};
use fluoray::tally::LedgerTerm;

/// A 48 x 18 x 2.6 mm plate (n = 1.49, no host absorption) under a 60 x 30 mm collimated
/// beam at 450 nm on a grid of three 100 nm bins: the dye absorbs about 9.6/mm in the
/// 400-500 nm bin (single-pass transmittance e^-25) and nothing in the 600-700 nm bin,
/// where it emits with quantum yield 0.5. Light trapped for ever by total internal
/// reflection ends at the bounce limit, lowered to keep the test short.
fn blue_dye(estimator: &str) -> String {
    format!(
        r#"
[run]
photons = 20000
seed = 11
estimator = "{estimator}"
max_bounces = 2000
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 3
[source.sun]
kind = "collimated"
position_mm = [0.0, 0.0, 2.7]
size_mm = [60.0, 30.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 10.0 }} }}
[body.plate]
shape = "box"
size_mm = [48.0, 18.0]
z_min_mm = 0.0
z_max_mm = 2.6
refractive_index = 1.49
absorption_per_mm = 0.0
[body.plate.dye]
absorption_per_mm = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 30.0, peak = 30.0 }} }}
emission = {{ gaussian = {{ peak_nm = 650.0, fwhm_nm = 10.0 }} }}
quantum_yield = 0.5
[detector.faces]
kind = "box_faces"
body = "plate"
"#
    )
}

fn split_of(toml: &str) -> (LossSplit, fluoray::pipeline::RunResult) {
    let scene = scene_from_toml(toml, &[]).expect("the plate builds");
    let r = run(&scene, 2);
    let l = lsc_figures(&scene, &r.tally);
    (l["faces"].losses.clone(), r)
}

/// The split adds up to the incident power, and its heat parts to heat_w, to rounding.
fn assert_closes(s: &LossSplit, r: &fluoray::pipeline::RunResult, what: &str) {
    let sum: f64 = s.parts().iter().map(|(_, p)| p.power_w.value).sum();
    assert!(
        (s.incident_w - sum).abs() <= 1e-9 * s.incident_w
            && s.unaccounted_w.abs() <= 1e-9 * s.incident_w,
        "{what}: incident {} W, parts {sum} W, unaccounted {}",
        s.incident_w,
        s.unaccounted_w
    );
    let heat = r.tally.ledger_value(LedgerTerm::Heat);
    let parts = s.host_absorbed.power_w.value
        + s.quantum_yield_loss.power_w.value
        + s.stokes_heat.power_w.value;
    assert!(
        (heat - parts).abs() <= 1e-9 * s.incident_w,
        "{what}: heat {heat} W, parts {parts} W"
    );
}

fn z(p: LossPart, expect: f64) -> f64 {
    (p.fraction.value - expect) / p.fraction.std_error
}

#[test]
fn every_part_has_its_closed_form_and_the_split_closes() {
    let r_fresnel = (0.49f64 / 2.49).powi(2); // normal incidence, air to n = 1.49
    let on_plate = 48.0 * 18.0 / (60.0 * 30.0);
    let absorbed = on_plate * (1.0 - r_fresnel);
    for est in ["monochromatic", "polychromatic", "hero"] {
        let (s, r) = split_of(&blue_dye(est));
        assert_closes(&s, &r, est);
        let checks = [
            ("missed", s.missed, 1.0 - on_plate),
            (
                "reflected",
                s.reflected_before_entering,
                on_plate * r_fresnel,
            ),
            ("quantum yield", s.quantum_yield_loss, 0.5 * absorbed),
            (
                "stokes",
                s.stokes_heat,
                0.5 * absorbed * (1.0 - 450.0 / 650.0),
            ),
        ];
        for (name, part, expect) in checks {
            let z = z(part, expect);
            println!(
                "{est} {name}: {:.6} vs {expect:.6}, z = {z:.2}",
                part.fraction.value
            );
            assert!(
                z.abs() < 4.0,
                "{est} {name}: {} vs {expect}, z = {z}",
                part.fraction.value
            );
        }
        assert_eq!(
            s.host_absorbed.power_w.value, 0.0,
            "{est}: no host absorption"
        );
        // every re-emission books Stokes heat 0.5 w (1 - 450/650) and keeps 0.5 w 450/650,
        // which leaves by the faces or, trapped for ever by total internal reflection in
        // the cuboid, ends at the bounce limit: per photon, to rounding
        let out = s.edges.power_w.value
            + s.escape_cone_top.power_w.value
            + s.escape_cone_bottom.power_w.value
            + s.roulette_and_reweighting.power_w.value;
        let reemitted = s.stokes_heat.power_w.value * 450.0 / 200.0;
        assert!(
            out > 0.0 && (out - reemitted).abs() < 1e-9 * s.incident_w,
            "{est}: {out} vs {reemitted}"
        );
    }
}

#[test]
fn the_lsc_plate_split_closes_and_is_in_summary_json() {
    let text = std::fs::read_to_string(configs().join("lsc_plate.toml"))
        .unwrap()
        .replace("\"data/", &format!("\"{}/data/", configs().display()));
    for est in ["monochromatic", "polychromatic"] {
        // no roulette: where it plays on a packet as it leaves the plate, the face tally and
        // the roulette term differ by that packet (poly, 20 000 photons: 2.5e-8 of the
        // incident power), zero only in expectation
        let toml = text
            .replace(
                "estimator = \"monochromatic\"",
                &format!("estimator = \"{est}\"\nphotons = 20000\nroulette_weight = 0.0"),
            )
            .replace("photons = 200000\n", "");
        let (s, r) = split_of(&toml);
        assert_closes(&s, &r, est);
        for (name, p) in s.parts() {
            assert!(p.fraction.value.abs() <= 1.0, "{est} {name}");
        }
        // host absorption (1/m) and the dye's losses are there, each beyond 4 errors
        for p in [
            s.host_absorbed,
            s.quantum_yield_loss,
            s.stokes_heat,
            s.reflected_before_entering,
        ] {
            assert!(p.power_w.value > 4.0 * p.power_w.std_error, "{est}: {p:?}");
        }
    }
    let scene = scene_from_toml(&blue_dye("monochromatic"), &[]).unwrap();
    let r = run(&scene, 2);
    let dir = tempfile::tempdir().unwrap();
    fluoray::report::write_outputs(&scene, &r, dir.path(), &configs()).unwrap();
    let json = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    for key in [
        "\"losses\"",
        "\"quantum_yield_loss\"",
        "\"reflected_before_entering\"",
        "\"heat_stokes_w\"",
    ] {
        assert!(json.contains(key), "{key} not in summary.json");
    }
}
