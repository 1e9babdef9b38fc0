//! Bodies in optical contact (docs/model.md, interfaces): touching bodies share one interface,
//! Fresnel between their two indices and none between equal ones, with no world in between.
//! Whole runs against closed forms under both estimators, |z| < 4 from the estimator's own
//! standard errors with fixed seeds; a surface detector on a shared face counts what crosses
//! it outward from its body; an opaque surface on a shared face is refused.

mod common;
use common::*;
use fluoray::pipeline::RunResult;
use fluoray::scene::Scene;
use fluoray::tally::LedgerTerm;
use std::process::Command;

const ESTIMATORS: [&str; 2] = ["monochromatic", "polychromatic"];

/// An element of a stack at normal incidence as the incoherent (power) multiple-reflection
/// sum sees it: reflectance from the front and from the back, and transmittance (the same
/// both ways).
#[derive(Clone, Copy, Debug)]
struct Element {
    r_front: f64,
    r_back: f64,
    t: f64,
}

/// The interface from index `n1` to `n2` at normal incidence: R = ((n1 - n2) / (n1 + n2))^2.
fn interface(n1: f64, n2: f64) -> Element {
    let r = ((n1 - n2) / (n1 + n2)).powi(2);
    Element {
        r_front: r,
        r_back: r,
        t: 1.0 - r,
    }
}

/// A layer of `mu_per_mm` extinction and `thickness_mm`, crossed along its normal.
fn layer(mu_per_mm: f64, thickness_mm: f64) -> Element {
    Element {
        r_front: 0.0,
        r_back: 0.0,
        t: (-mu_per_mm * thickness_mm).exp(),
    }
}

/// `a` then `b`: the geometric series of the light bouncing between them, summed.
fn then(a: Element, b: Element) -> Element {
    let k = 1.0 / (1.0 - a.r_back * b.r_front);
    Element {
        r_front: a.r_front + a.t * a.t * b.r_front * k,
        r_back: b.r_back + b.t * b.t * a.r_back * k,
        t: a.t * b.t * k,
    }
}

fn stack(elements: &[Element]) -> Element {
    elements.iter().copied().reduce(then).unwrap()
}

/// Power (W) in bin `bin` of block `block` (a map's pixel) of detector `name`, and its
/// standard error.
fn cell(scene: &Scene, r: &RunResult, name: &str, block: usize, bin: usize) -> (f64, f64) {
    let (_, slot) = scene.layout.detector(name).unwrap();
    let e = r
        .tally
        .cell((slot.first_block + block) * scene.grid.bins + bin);
    (e.value, e.std_error)
}

/// Assert |measured - expected| < 4 standard errors (`expected_se`: of a second estimate).
fn agrees(what: &str, (v, se): (f64, f64), expected: f64, expected_se: f64) {
    let s = (se * se + expected_se * expected_se).sqrt();
    assert!(s > 0.0, "{what}: no error bar");
    let z = (v - expected) / s;
    println!("{what}: {v:.6} +- {se:.6} vs {expected:.6}, z = {z:+.2}");
    assert!(
        z.abs() < 4.0,
        "{what}: {v} +- {se}, expected {expected}, z = {z}"
    );
}

#[test]
fn the_stacking_rule_reproduces_the_closed_forms() {
    // a lossless slab: R = 2 R0 / (1 + R0); air | 1.5 | 1.7 | air: R / T adds over the
    // interfaces, (n_a - n_b)^2 / (4 n_a n_b) each: 1/24 + 1/255 + 49/680 = 2/17, T = 17/19
    let s = stack(&[interface(1.0, 1.5), interface(1.5, 1.0)]);
    assert!((s.r_front - 0.08 / 1.04).abs() < 1e-15);
    let s = stack(&[
        interface(1.0, 1.5),
        interface(1.5, 1.7),
        interface(1.7, 1.0),
    ]);
    assert!((s.t - 17.0 / 19.0).abs() < 1e-15 && (s.r_front - 2.0 / 19.0).abs() < 1e-15);
    // an absorbing slab: R = R0 + (1 - R0)^2 R0 tau^2 / (1 - R0^2 tau^2)
    let tau = (-0.5f64).exp();
    let s = stack(&[interface(1.0, 1.5), layer(0.5, 1.0), interface(1.5, 1.0)]);
    let r0: f64 = 0.04;
    let r = r0 + (1.0 - r0).powi(2) * r0 * tau * tau / (1.0 - r0 * r0 * tau * tau);
    assert!((s.r_front - r).abs() < 1e-15);
}

/// Three 100 nm bins with mu_a 0.5, 1.5, 2.5 per mm (bin averages of a linear table).
const MU_A_PER_MM: [f64; 3] = [0.5, 1.5, 2.5];

/// A pencil beam straight down onto `bodies`, on three bins of equal power.
fn pencil_down(bodies: &str, photons: u64, seed: u64) -> String {
    format!(
        r#"
[run]
photons = {photons}
seed = {seed}
[grid]
lo_nm = 400.0
hi_nm = 700.0
bins = 3
[source.beam]
kind = "pencil"
position_mm = [0.0, 0.0, 2.0]
direction = [0.0, 0.0, -1.0]
power_w = 1.0
spectrum = 1.0
[detector.reflect]
kind = "escape_hemisphere"
hemisphere = "up"
[detector.transmit]
kind = "escape_hemisphere"
hemisphere = "down"
{bodies}
"#
    )
}

fn slab(name: &str, z0: f64, z1: f64, n: f64, absorption: &str) -> String {
    format!(
        "[body.{name}]\nshape = \"slab\"\nz_min_mm = {z0:?}\nz_max_mm = {z1:?}\n\
         refractive_index = {n}\nabsorption_per_mm = {absorption}\n"
    )
}

const LINEAR: &str = "\"@CONFIGS@/validation/data/linear_absorption.csv\"";

#[test]
fn two_touching_matched_slabs_reflect_and_transmit_as_one() {
    let stacked = format!(
        "{}{}",
        slab("lower", 0.0, 0.5, 1.5, LINEAR),
        slab("upper", 0.5, 1.0, 1.5, LINEAR)
    );
    let single = slab("whole", 0.0, 1.0, 1.5, LINEAR);
    for est in ESTIMATORS {
        let ov = [&format!("run.estimator={est}")[..]];
        let a = scene_from_toml(&pencil_down(&stacked, 40_000, 11), &ov).unwrap();
        assert_eq!(a.contacts.pairs().len(), 1, "the slabs touch");
        let b = scene_from_toml(&pencil_down(&single, 40_000, 12), &ov).unwrap();
        let (ra, rb) = (run(&a, 2), run(&b, 2));
        // every crossing keeps the weight: the books close to rounding
        let imbalance = fluoray::report::summary::relative_imbalance(&ra.tally);
        assert!(imbalance.abs() < 1e-9, "relative imbalance {imbalance}");
        for (k, mu) in MU_A_PER_MM.iter().enumerate() {
            let s = stack(&[interface(1.0, 1.5), layer(*mu, 1.0), interface(1.5, 1.0)]);
            // a third of the power in each bin
            let frac = |(v, se): (f64, f64)| (3.0 * v, 3.0 * se);
            for (det, expect) in [("reflect", s.r_front), ("transmit", s.t)] {
                let (x, y) = (
                    frac(cell(&a, &ra, det, 0, k)),
                    frac(cell(&b, &rb, det, 0, k)),
                );
                agrees(&format!("{est} stack {det} bin {k}"), x, expect, 0.0);
                agrees(&format!("{est} stack vs slab {det} bin {k}"), x, y.0, y.1);
            }
        }
    }
}

#[test]
fn an_index_step_in_contact_is_one_fresnel_interface() {
    // air | 1.5 | 1.7 | air at normal incidence, nothing absorbing: R = 2/19, T = 17/19
    let bodies = format!(
        "{}{}",
        slab("low_index", 0.5, 1.0, 1.5, "0.0"),
        slab("high_index", 0.0, 0.5, 1.7, "0.0")
    );
    let s = stack(&[
        interface(1.0, 1.5),
        interface(1.5, 1.7),
        interface(1.7, 1.0),
    ]);
    for est in ESTIMATORS {
        let ov = [&format!("run.estimator={est}")[..]];
        let scene = scene_from_toml(&pencil_down(&bodies, 40_000, 13), &ov).unwrap();
        let r = run(&scene, 2);
        let (rf, se) = figure_power(&scene, &r, "reflect.direct");
        agrees(&format!("{est} R"), (rf, se), s.r_front, 0.0);
        let (t, se) = figure_power(&scene, &r, "transmit.direct");
        agrees(&format!("{est} T"), (t, se), s.t, 0.0);
    }
}

/// An isotropic point emitter at z = 0.2 in a clear n = 1.7 slab (z 0-0.5) under a clear
/// n = 1.5 cover from z = 0.5 to `cover_top` (air below and, for a finite cover, above).
fn emitter_under_cover(cover_top_mm: f64, est: &str) -> String {
    format!(
        r#"
[run]
photons = 40000
seed = 17
max_bounces = 100
estimator = "{est}"
[grid]
lo_nm = 500.0
hi_nm = 510.0
bins = 1
[source.point]
kind = "point"
position_mm = [0.0, 0.0, 0.2]
power_w = 1.0
spectrum = 1.0
{}{}"#,
        slab("slab", 0.0, 0.5, 1.7, "0.0"),
        slab("cover", 0.5, cover_top_mm, 1.5, "0.0")
    )
}

#[test]
fn light_escapes_by_the_critical_cones_of_the_contact_and_of_the_air() {
    // n sin(theta) is the same in every layer between parallel faces (Snell), so light in the
    // 1.7 slab at sin(theta) >= 1.5/1.7 is totally reflected at the shared face and also at
    // the bottom face to air (1/1.7 is smaller): trapped, cut at the bounce limit. Below the
    // 1.7 -> 1.5 critical angle it enters the cover; an infinite cover carries it away, so
    // all of it escapes whatever the Fresnel reflections: 1 - cos(theta_c), with
    // cos(theta_c) = sqrt(1.7^2 - 1.5^2) / 1.7 = 0.8 / 1.7, i.e. 9/17. A finite cover adds
    // its own critical angle to air, 1.5 sin(theta') < 1, which is the same invariant
    // 1.7 sin(theta) < 1: the 1.7 -> air cone, 1 - sqrt(1 - 1/1.7^2) = 0.19131, escapes and
    // light between the two cones is trapped in both layers. (The bounce limit's cut of
    // in-cone light is 3e-6 of the power: quadrature of the faces' Fresnel chain.)
    let air_cone = 1.0 - (1.0 - 1.0 / (1.7f64 * 1.7)).sqrt();
    for est in ESTIMATORS {
        for (top, expect) in [(f64::INFINITY, 9.0 / 17.0), (1.0, air_cone)] {
            let scene = scene_from_toml(&emitter_under_cover(top, est), &[]).unwrap();
            let r = run(&scene, 2);
            let (esc, se) = figure_power(&scene, &r, "escaped");
            agrees(
                &format!("{est} cover to {top}: escaped"),
                (esc, se),
                expect,
                0.0,
            );
            let lost = r.tally.ledger(LedgerTerm::Lost);
            agrees(
                &format!("{est} cover to {top}: trapped"),
                (lost.value, lost.std_error),
                1.0 - expect,
                0.0,
            );
            // nothing else takes power: the ledger closes on the two
            assert!((esc + lost.value - 1.0).abs() < 1e-9);
        }
    }
}

#[test]
fn a_face_detector_counts_crossings_outward_from_its_body() {
    // a lossless 1 mm slab of n = 1.5 in two touching halves, beam from above: inside, the
    // downward flux is (1 - R0)(1 + R0^2 + R0^4 + ...) = 1 / (1 + R0) at every depth and the
    // upward flux R0 / (1 + R0); a detector on a shared face counts the light that crosses
    // it out of its own body, into the neighbour, as a face to air counts what leaves
    let mut bodies = format!(
        "{}{}",
        slab("lower", 0.0, 0.5, 1.5, "0.0"),
        slab("upper", 0.5, 1.0, 1.5, "0.0")
    );
    for (body, face) in [
        ("lower", "top"),
        ("upper", "bottom"),
        ("upper", "top"),
        ("lower", "bottom"),
    ] {
        bodies += &format!(
            "[detector.{body}_{face}]\nkind = \"surface_spectrum\"\nbody = \"{body}\"\nface = \"{face}\"\n"
        );
    }
    let r0: f64 = 0.04;
    for est in ESTIMATORS {
        let ov = [&format!("run.estimator={est}")[..]];
        let scene = scene_from_toml(&pencil_down(&bodies, 40_000, 19), &ov).unwrap();
        let r = run(&scene, 2);
        for (name, expect) in [
            ("lower_top", r0 / (1.0 + r0)),
            ("upper_bottom", 1.0 / (1.0 + r0)),
            // out to the air: the inside fluxes times 1 - R0 (the top's specular reflection
            // R0 never enters, so it is no exit of the upper slab)
            ("upper_top", (1.0 - r0) * r0 / (1.0 + r0)),
            ("lower_bottom", (1.0 - r0) / (1.0 + r0)),
        ] {
            agrees(
                &format!("{est} {name}"),
                figure_power(&scene, &r, name),
                expect,
                0.0,
            );
        }
    }
}

#[test]
fn a_cylinder_on_a_box_is_in_contact_over_its_footprint_only() {
    // a 1 mm column where the beam meets the cylinder (radius 0.5) standing on the box, the
    // box's 0.5 mm alone beside it: R of one absorbing slab of either thickness
    let bodies = "
[body.base]
shape = \"box\"
size_mm = [3.0, 3.0]
z_min_mm = 0.0
z_max_mm = 0.5
refractive_index = 1.5
absorption_per_mm = 1.0
[body.post]
shape = \"cylinder\"
radius_mm = 0.5
z_min_mm = 0.5
z_max_mm = 1.0
refractive_index = 1.5
absorption_per_mm = 1.0
";
    for est in ESTIMATORS {
        for (x, thickness) in [(0.2, 1.0), (0.8, 0.5)] {
            let text = pencil_down(bodies, 40_000, 23)
                .replace("[0.0, 0.0, 2.0]", &format!("[{x}, 0.0, 2.0]"));
            let ov = [&format!("run.estimator={est}")[..]];
            let scene = scene_from_toml(&text, &ov).unwrap();
            let r = run(&scene, 2);
            let s = stack(&[
                interface(1.0, 1.5),
                layer(1.0, thickness),
                interface(1.5, 1.0),
            ]);
            let what = format!("{est} beam at x = {x}");
            agrees(
                &format!("{what}: R"),
                figure_power(&scene, &r, "reflect"),
                s.r_front,
                0.0,
            );
            agrees(
                &format!("{what}: T"),
                figure_power(&scene, &r, "transmit"),
                s.t,
                0.0,
            );
        }
    }
}

/// A pencil beam straight down at x = -0.3 onto a scattering, absorbing n = 1.5 medium
/// filling x in [-1, 1], as `bodies`, on one bin.
fn onto_scatterer(bodies: &str, seed: u64) -> String {
    pencil_down(bodies, 20_000, seed)
        .replace("[0.0, 0.0, 2.0]", "[-0.3, 0.0, 2.0]")
        .replace("bins = 3", "bins = 1")
}

fn scattering_box(name: &str, x0: f64, x1: f64) -> String {
    format!(
        "[body.{name}]\nshape = \"box\"\ncentre_mm = [{}, 0.0]\nsize_mm = [{}, 2.0]\n\
         z_min_mm = 0.0\nz_max_mm = 0.5\nrefractive_index = 1.5\nabsorption_per_mm = 0.5\n\
         [body.{name}.scattering]\nmu_s_per_mm = 5.0\ng = 0.75\n",
        0.5 * (x0 + x1),
        x1 - x0
    )
}

fn detector(name: &str, kind: &str, body: &str, face: &str) -> String {
    format!("[detector.{name}]\nkind = \"{kind}\"\nbody = \"{body}\"\nface = \"{face}\"\n")
}

#[test]
fn boxes_touching_side_by_side_act_as_one_box() {
    // scattered light crosses the shared side face at every angle: in contact with a matched
    // index nothing is there, so the pair must agree with the single box they fill (two
    // independent runs, combined errors), in what leaves the top of either half as in R, T
    // and heat. An air gap would send most of it back by total internal reflection: a
    // mirror that keeps R and T (the image of a laterally infinite layer) but not where the
    // light comes out.
    let pair = format!(
        "{}{}{}{}",
        scattering_box("left", -1.0, 0.0),
        scattering_box("right", 0.0, 1.0),
        detector("left_top", "surface_spectrum", "left", "top"),
        detector("right_top", "surface_spectrum", "right", "top"),
    );
    let whole = format!(
        "{}{}nx = 2\nny = 1\n",
        scattering_box("whole", -1.0, 1.0),
        detector("top_map", "surface_map", "whole", "top"),
    );
    for est in ESTIMATORS {
        let ov = [&format!("run.estimator={est}")[..]];
        let a = scene_from_toml(&onto_scatterer(&pair, 29), &ov).unwrap();
        assert_eq!(a.contacts.pairs().len(), 1, "the boxes touch");
        let b = scene_from_toml(&onto_scatterer(&whole, 31), &ov).unwrap();
        let (ra, rb) = (run(&a, 2), run(&b, 2));
        for (half, pixel) in [("left_top", 0), ("right_top", 1)] {
            let y = cell(&b, &rb, "top_map", pixel, 0);
            agrees(
                &format!("{est} pair vs box: {half}"),
                cell(&a, &ra, half, 0, 0),
                y.0,
                y.1,
            );
        }
        for fig in ["reflect", "transmit"] {
            let y = figure_power(&b, &rb, fig);
            agrees(
                &format!("{est} pair vs box: {fig}"),
                figure_power(&a, &ra, fig),
                y.0,
                y.1,
            );
        }
        let (ha, hb) = (
            ra.tally.ledger(LedgerTerm::Heat),
            rb.tally.ledger(LedgerTerm::Heat),
        );
        agrees(
            &format!("{est} pair vs box: heat"),
            (ha.value, ha.std_error),
            hb.value,
            hb.std_error,
        );
    }
}

#[test]
fn the_led_has_no_touching_bodies() {
    assert!(led(&["run.photons=1"]).contacts.pairs().is_empty());
}

#[test]
fn an_opaque_surface_on_a_shared_face_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stack.toml");
    let text = pencil_down(
        &format!(
            "{}{}[surface.mirror]\nshape = \"disc\"\nposition_mm = [0.0, 0.0, 0.5]\n\
             radius_mm = 0.5\nreflectance = 1.0\n",
            slab("lower", 0.0, 0.5, 1.5, "0.0"),
            slab("upper", 0.5, 1.0, 1.5, "0.0")
        ),
        1000,
        1,
    );
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .arg("run")
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for needle in [
        "stack.toml",
        "surface.mirror",
        "body.lower and body.upper share",
    ] {
        assert!(err.contains(needle), "'{needle}' not in: {err}");
    }
    assert!(!out.exists(), "nothing written");
}
