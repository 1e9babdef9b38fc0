//! Stability where methods are pushed to their edges: quantum yield near 0 and exactly 1,
//! grazing incidence, rays aimed exactly at edges and corners of bodies. Whatever the
//! case: no NaN, no endless loop (each run has a deadline), no energy created (every
//! ledger term finite and non-negative, the books closed, escaped power no more than
//! emitted power plus the unbiased gains of roulette and reweighting).

mod common;

use common::{run, scene_from_toml};
use fluoray::tally::LedgerTerm;
use proptest::prelude::*;
use std::f64::consts::FRAC_1_SQRT_2;
use std::time::Duration;

#[allow(clippy::too_many_arguments)]
fn scene_toml(
    estimator: &str,
    shape: &str,
    origin: [f64; 3],
    dir: [f64; 3],
    n: f64,
    mu_s: f64,
    fluor_peak: f64,
    qy: f64,
) -> String {
    let extent = if shape == "box" {
        "size_mm = [2.0, 2.0]"
    } else {
        "radius_mm = 1.0"
    };
    format!(
        r#"
[run]
photons = 128
batch_size = 64
estimator = "{estimator}"
max_bounces = 5000
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 12
[source.beam]
kind = "pencil"
position_mm = [{}, {}, {}]
direction = [{}, {}, {}]
power_w = 1.0
spectrum = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 60.0 }} }}
[body.cap]
shape = "{shape}"
{extent}
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = {n}
[body.cap.scattering]
mu_s_per_mm = {mu_s}
g = 0.5
fluorophore_absorption_per_mm = {{ gaussian = {{ peak_nm = 450.0, fwhm_nm = 60.0, peak = {fluor_peak} }} }}
[body.cap.scattering.fluorescence]
quantum_yield = {qy}
yield_matrix = {{ parametric = {{ emission_peak_nm = 580.0, emission_fwhm_nm = 90.0, reference_excitation_nm = 450.0 }} }}
[detector.up]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.side]
kind = "surface_spectrum"
body = "cap"
face = "side"
"#,
        origin[0], origin[1], origin[2], dir[0], dir[1], dir[2]
    )
}

/// Run `text` with a deadline and check the books; returns (escaped, emitted) W.
fn check_run(text: String) -> (f64, f64) {
    let (tx, rx) = std::sync::mpsc::channel();
    let label = text.clone();
    std::thread::spawn(move || {
        let scene = scene_from_toml(&text, &[]).expect("scene builds");
        let r = run(&scene, 1);
        let s = fluoray::report::summarise(&scene, &r, std::path::Path::new("stability.toml"));
        let _ = tx.send((r.tally, s));
    });
    let (t, s) = rx
        .recv_timeout(Duration::from_secs(60))
        .unwrap_or_else(|_| panic!("no result within 60 s (endless loop or panic):\n{label}"));
    let l = |x| t.ledger_value(x);
    for term in [
        LedgerTerm::Emitted,
        LedgerTerm::Escaped,
        LedgerTerm::Absorbed,
        LedgerTerm::Heat,
        LedgerTerm::RouletteKilled,
        LedgerTerm::RouletteGained,
        LedgerTerm::Lost,
        LedgerTerm::ReweightGained,
        LedgerTerm::ReweightLost,
    ] {
        let v = l(term);
        assert!(v.is_finite() && v >= 0.0, "{term:?} = {v}\n{label}");
    }
    let imbalance = s.ledger["relative_imbalance"];
    assert!(imbalance.abs() < 1e-9, "imbalance {imbalance}\n{label}");
    let gains = l(LedgerTerm::RouletteGained) + l(LedgerTerm::ReweightGained);
    let (esc, emi) = (l(LedgerTerm::Escaped), l(LedgerTerm::Emitted));
    assert!(
        esc <= emi + gains + 1e-12,
        "escaped {esc} > emitted {emi} + gains {gains}\n{label}"
    );
    for (name, f) in &s.figures {
        assert!(
            f.power_w.is_finite() && f.power_w >= 0.0,
            "figure {name}: power {}\n{label}",
            f.power_w
        );
    }
    assert!(s.segments_per_photon.is_finite() && s.interactions_per_photon.is_finite());
    (esc, emi)
}

#[test]
fn quantum_yield_extremes_keep_the_books() {
    for est in ["polychromatic", "monochromatic"] {
        for qy in [0.0, 1e-12, 1e-6, 0.5, 1.0 - 1e-12, 1.0] {
            let (esc, emi) = check_run(scene_toml(
                est,
                "cylinder",
                [0.0, 0.0, 1.0],
                [0.0, 0.0, -1.0],
                1.5,
                5.0,
                20.0,
                qy,
            ));
            assert!(
                esc > 0.0 && esc <= emi * 1.05,
                "{est} qy {qy}: {esc} of {emi}"
            );
        }
    }
}

/// Points on edges and corners of the bodies (radius 1 / half side 1, z in 0..0.5).
const TARGETS: [[f64; 3]; 8] = [
    [1.0, 0.0, 0.5],                     // cylinder rim at the top / box top edge
    [1.0, 0.0, 0.0],                     // bottom rim / edge
    [1.0, 1.0, 0.5],                     // box top corner
    [1.0, 1.0, 0.0],                     // box bottom corner
    [0.0, 0.0, 0.5],                     // top face centre
    [0.0, -1.0, 0.25],                   // side wall
    [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.5], // rim at 45 degrees
    [1.0, 1.0, 0.25],                    // box vertical edge
];

fn unit(theta: f64, phi: f64) -> [f64; 3] {
    [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// A beam aimed exactly at an edge, a corner or a face, from any direction, including
    /// grazing ones (polar angle within 1e-9 of 90 degrees) and axis-aligned ones.
    #[test]
    fn rays_at_edges_and_grazing_incidence(
        target in 0usize..TARGETS.len(),
        box_shape in any::<bool>(),
        mono in any::<bool>(),
        kind in 0u8..4,
        theta in 0.0f64..std::f64::consts::PI,
        phi in 0.0f64..std::f64::consts::TAU,
        grazing in prop::sample::select(vec![0.0, 1e-12, 1e-9, 1e-6]),
        n in prop::sample::select(vec![1.0, 1.5, 2.4]),
        mu_s in prop::sample::select(vec![0.0, 1.0, 20.0]),
        qy in prop::sample::select(vec![0.0, 0.5, 1.0]),
    ) {
        // direction of travel: random, grazing (just below the horizontal), or along an axis
        let d = match kind {
            0 => unit(theta, phi),
            1 => unit(std::f64::consts::FRAC_PI_2 + grazing, phi),
            2 => unit(std::f64::consts::FRAC_PI_2 - grazing, phi),
            _ => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]]
                [(phi / std::f64::consts::FRAC_PI_2) as usize % 4],
        };
        let t = TARGETS[target];
        let origin = [t[0] - 3.0 * d[0], t[1] - 3.0 * d[1], t[2] - 3.0 * d[2]];
        let est = if mono { "monochromatic" } else { "polychromatic" };
        let shape = if box_shape { "box" } else { "cylinder" };
        check_run(scene_toml(est, shape, origin, d, n, mu_s, 5.0, qy));
    }
}
