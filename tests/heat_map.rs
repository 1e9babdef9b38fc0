//! The heat map (docs/model.md, "Heat deposition"): its integral is the ledger's heat term
//! on the LED under every estimator; a collimated beam into a purely absorbing slab
//! deposits P mu_a exp(-mu_a z) per depth after the Fresnel entry (with the reflections
//! between the faces, in closed form); and the map is one tally bit for bit whatever the
//! engine, thread count or batch size.

mod common;
use fluoray::engine::{trace, Engine, TraceOptions};
use fluoray::report::heat_map::heat_density;
use fluoray::scene::Scene;
use fluoray::tally::{LedgerTerm, RunTally};

/// The LED with an (r, z) heat map over its cap.
fn led_with_heat_map(overrides: &[&str]) -> Scene {
    let text = std::fs::read_to_string(common::configs().join("led_white.toml"))
        .unwrap()
        .replace("\"data/", "\"@CONFIGS@/data/")
        + "\n[detector.heat]\nkind = \"heat_map\"\nbody = \"cap\"\nnr = 25\nnz = 5\n";
    common::scene_from_toml(&text, overrides).expect("the LED with a heat map builds")
}

/// The heat map's cells, as bits (sums and sums of squares).
fn heat_cells(scene: &Scene, t: &RunTally) -> Vec<(i128, i128)> {
    let (_, d) = scene.layout.detector("heat").expect("a heat map");
    let g = d.spec.heat_grid().unwrap();
    let first = d.first_block * t.bins;
    (first..first + g.cells())
        .map(|c| (t.sum[c], t.sum_sq_per_n[c]))
        .collect()
}

#[test]
fn the_map_integral_is_the_ledger_heat_under_every_estimator() {
    for (estimator, flight) in [
        ("polychromatic", "exact"),
        ("polychromatic", "spectral_tracking"),
        ("monochromatic", "exact"),
        ("hero", "exact"),
    ] {
        let e = format!("run.estimator=\"{estimator}\"");
        let f = format!("run.flight=\"{flight}\"");
        let scene = led_with_heat_map(&["run.photons=20000", &e, &f]);
        let r = common::run(&scene, 2);
        let (_, d) = scene.layout.detector("heat").unwrap();
        let h = heat_density(&r.tally, d).unwrap();
        let ledger = r.tally.ledger_value(LedgerTerm::Heat);
        let integral = h.integral_w();
        println!(
            "{estimator} {flight}: map {integral:.9e} W (total cell {:.9e} +- {:.2e}), \
             ledger heat {ledger:.9e} W",
            h.total_w, h.total_w_std_error
        );
        // the cap is the only absorbing body and every ring lies in it: the same deposits
        // summed in another order (and through fixed point per block)
        assert!(ledger > 0.0, "{estimator}: no heat");
        for (what, v) in [("integral", integral), ("total cell", h.total_w)] {
            let rel = (v - ledger).abs() / ledger;
            assert!(
                rel < 1e-12,
                "{estimator} {flight}: {what} {v} vs {ledger} ({rel:e})"
            );
        }
    }
}

const SLAB: &str = r#"
[run]
photons = 200000
seed = 23
roulette_weight = 0.0

[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 3

[source.beam]
kind = "collimated"
position_mm = [0.0, 0.0, 1.0]
direction = [0.0, 0.0, -1.0]
radius_mm = 0.5
power_w = 1.0
spectrum = 1.0

[body.absorber]
shape = "slab"
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.5
absorption_per_mm = 2.0

[detector.heat]
kind = "heat_map"
body = "absorber"
nr = 1
nz = 10
radius_mm = 1.0
"#;

#[test]
fn a_collimated_beam_heats_an_absorbing_slab_as_beer_lambert_says() {
    let (p_w, mu, l_mm, n): (f64, f64, f64, f64) = (1.0, 2.0, 0.5, 1.5);
    // normal incidence: R = ((n - 1) / (n + 1))^2 at both faces; the beam entering,
    // P (1 - R), and what each face reflects back, summed as a geometric series: D runs
    // down from the top face, U up from the bottom one
    let r = ((n - 1.0) / (n + 1.0)) * ((n - 1.0) / (n + 1.0));
    let t0 = (-mu * l_mm).exp();
    let down = p_w * (1.0 - r) / (1.0 - r * r * t0 * t0);
    let up = r * t0 * down;
    // heat in depth x_a..x_b below the top face: int mu (D e^(-mu x) + U e^(-mu (L - x))) dx
    let layer = |xa: f64, xb: f64| {
        down * ((-mu * xa).exp() - (-mu * xb).exp())
            + up * ((-mu * (l_mm - xb)).exp() - (-mu * (l_mm - xa)).exp())
    };
    for estimator in ["polychromatic", "monochromatic", "hero"] {
        let e = format!("run.estimator=\"{estimator}\"");
        let scene = common::scene_from_toml(SLAB, &[&e]).unwrap();
        let res = common::run(&scene, 2);
        let (_, d) = scene.layout.detector("heat").unwrap();
        let h = heat_density(&res.tally, d).unwrap();
        let g = h.grid;
        let mut worst: f64 = 0.0;
        for v in 0..g.voxels() {
            let (_, z) = g.centre_mm(v);
            let dz = g.pitch_mm().1;
            let x = l_mm - z; // depth of the layer's centre below the top face
            let want = layer(x - 0.5 * dz, x + 0.5 * dz);
            let vol = g.volume_mm3(v);
            let (got, se) = (h.w_per_mm3[v] * vol, h.w_per_mm3_std_error[v] * vol);
            let zs = (got - want) / se;
            println!(
                "{estimator}: depth {x:.3} mm: {got:.6} +- {se:.6} W vs {want:.6} W, z = {zs:+.2}"
            );
            worst = worst.max(zs.abs());
            assert!(zs.abs() < 4.0, "{estimator}, depth {x}: z = {zs}");
        }
        let total = (down + up) * (1.0 - t0);
        let zt = (h.total_w - total) / h.total_w_std_error;
        println!(
            "{estimator}: total {:.6} vs {total:.6} W, z = {zt:+.2}; worst layer |z| {worst:.2}",
            h.total_w
        );
        assert!(zt.abs() < 4.0, "{estimator}: total z = {zt}");
    }
}

#[test]
fn the_map_is_one_tally_whatever_the_engine_threads_or_batch_size() {
    for (estimator, flight) in [
        ("polychromatic", "exact"),
        ("polychromatic", "spectral_tracking"),
        ("hero", "exact"),
    ] {
        let mut cells = Vec::new();
        let mut digests = Vec::new();
        for batch_size in [256, 1024] {
            let ov = [
                "run.photons=3000".to_string(),
                format!("run.batch_size={batch_size}"),
                format!("run.estimator=\"{estimator}\""),
                format!("run.flight=\"{flight}\""),
            ];
            let ov: Vec<&str> = ov.iter().map(String::as_str).collect();
            let scene = led_with_heat_map(&ov);
            for (engine, threads) in [
                (Engine::Pipeline, 2),
                (Engine::Pipeline, 1),
                (Engine::Scalar, 2),
            ] {
                let t = trace(&scene, TraceOptions::new(engine, threads)).tally;
                cells.push(heat_cells(&scene, &t));
                digests.push(fluoray::tally::tally_digest(&t));
            }
        }
        assert!(
            cells[0].iter().any(|c| c.0 != 0),
            "{estimator}: an empty map"
        );
        assert!(
            cells.iter().all(|c| *c == cells[0]),
            "{estimator} {flight}: heat maps differ"
        );
        assert!(
            digests.iter().all(|d| *d == digests[0]),
            "{estimator} {flight}: {digests:?}"
        );
    }
}
