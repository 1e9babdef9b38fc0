//! The far_field detector (docs/model.md, "Far field"): a bare Lambertian source gives
//! I = I0 cos(theta) ring by ring; on the white LED the intensity integral recovers the
//! run's lumens, and the IES LM-63 and EULUMDAT files read back (with parsers of our own,
//! written from the formats' descriptions, sharing no code with the writers) give the same
//! lumens and peak candela.

mod common;
use common::*;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

const FAR_FIELD: &str = r#"
[detector.far]
kind = "far_field"
polar_step_deg = 5.0
azimuth_step_deg = 15.0
ies = true
ldt = true
"#;

/// The white LED with a far field (data paths made absolute).
fn led_with_far_field(photons: u64) -> fluoray::scene::Scene {
    let text = std::fs::read_to_string(configs().join("led_white.toml")).unwrap();
    let text = text.replace("\"data/", "\"@CONFIGS@/data/") + FAR_FIELD;
    scene_from_toml(&text, &[&format!("run.photons={photons}")]).expect("LED + far field")
}

#[test]
fn a_lambertian_source_gives_a_cosine_far_field() {
    let text = r#"
[run]
photons = 40000
seed = 5
[grid]
lo_nm = 550.0
hi_nm = 560.0
bins = 1
[source.lamp]
kind = "rectangle"
position_mm = [0.0, 0.0, 0.0]
size_mm = [1.0, 1.0]
power_w = 1.0
spectrum = 1.0
"#
    .to_string()
        + FAR_FIELD;
    let scene = scene_from_toml(&text, &[]).unwrap();
    let r = run(&scene, 2);
    let (_, slot) = scene.layout.detector("far").unwrap();
    let ff = fluoray::report::far_field::far_field(&scene, &r.tally, slot).unwrap();
    // one spectral bin: every packet carries the same lumens, so the total is exact
    assert!((ff.flux_lm / ff.escaped_flux_lm - 1.0).abs() < 1e-12);
    let rings = ff.rings.len() as f64;
    for ring in &ff.rings {
        // the ring's zone [lo, hi]; Lambertian: [a, b] = its part above the source plane
        // holds sin^2 b - sin^2 a of the flux
        let (lo, hi) = (
            (ring.vertical_deg - 2.5).max(0.0).to_radians(),
            (ring.vertical_deg + 2.5).min(180.0).to_radians(),
        );
        let (a, b) = (lo.min(FRAC_PI_2), hi.min(FRAC_PI_2));
        let fraction = b.sin().powi(2) - a.sin().powi(2);
        let omega = 2.0 * PI * (lo.cos() - hi.cos());
        if fraction == 0.0 {
            assert_eq!(ring.candela, 0.0, "ring {}", ring.vertical_deg);
            continue;
        }
        let expect = ff.flux_lm * fraction / omega;
        let z = (ring.candela - expect) / ring.candela_std_error;
        // Sidak over the rings: |z| < 4 at 1 ring is p ~ 6e-5; 37 rings keep p < 0.3 %
        assert!(
            z.abs() < 4.0,
            "ring {} deg: {} +- {} cd vs {expect}: z = {z} ({rings} rings)",
            ring.vertical_deg,
            ring.candela,
            ring.candela_std_error
        );
    }
    // the cosine law's peak I0 = flux / pi lies on the axis
    let axis = &ff.rings[0];
    assert!(((axis.candela - ff.flux_lm / PI) / axis.candela_std_error).abs() < 4.0);
}

/// An IES LM-63 type C file: (vertical angles, horizontal angles, candela[h][v]) with the
/// multiplier applied.
fn parse_ies(text: &str) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    assert!(text.starts_with("IES:LM-63-2019"), "format line");
    let after = text.split_once("TILT=NONE").expect("TILT=NONE line").1;
    let nums: Vec<f64> = after
        .split_whitespace()
        .map(|t| t.parse().expect("a number"))
        .collect();
    let (multiplier, nv, nh) = (nums[2], nums[3] as usize, nums[4] as usize);
    assert_eq!(nums[5], 1.0, "type C photometry");
    let data = &nums[13..];
    assert_eq!(data.len(), nv + nh + nv * nh, "angle and candela counts");
    let v = data[..nv].to_vec();
    let h = data[nv..nv + nh].to_vec();
    let cd = (0..nh)
        .map(|i| {
            data[nv + nh + i * nv..nv + nh + (i + 1) * nv]
                .iter()
                .map(|c| c * multiplier)
                .collect()
        })
        .collect();
    (v, h, cd)
}

/// Zonal lumens of a type C distribution: each value stands for the directions between
/// the midpoints to its neighbouring angles (a 360 plane repeating the 0 plane dropped).
fn zonal_lumens(v: &[f64], h: &[f64], cd: &[Vec<f64>]) -> f64 {
    let mut planes: Vec<f64> = h.to_vec();
    if planes.len() > 1 && (planes[planes.len() - 1] - 360.0).abs() < 1e-9 {
        planes.pop();
    }
    let np = planes.len();
    let mut lm = 0.0;
    for i in 0..np {
        let width_deg = if np == 1 {
            360.0
        } else {
            let next = if i + 1 < np { planes[i + 1] } else { 360.0 };
            let prev = if i > 0 {
                planes[i - 1]
            } else {
                planes[np - 1] - 360.0
            };
            0.5 * (next - prev)
        };
        for j in 0..v.len() {
            let lo = if j == 0 {
                v[0]
            } else {
                0.5 * (v[j - 1] + v[j])
            };
            let hi = if j + 1 == v.len() {
                v[j]
            } else {
                0.5 * (v[j] + v[j + 1])
            };
            let band = lo.to_radians().cos() - hi.to_radians().cos();
            lm += cd[i][j] * band * width_deg.to_radians();
        }
    }
    lm
}

/// A EULUMDAT file: (C angles, gamma angles, candela[c][gamma], lamp flux).
fn parse_ldt(text: &str) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>, f64) {
    let l: Vec<&str> = text.lines().collect();
    let num = |i: usize| -> f64 {
        l[i].trim()
            .parse()
            .unwrap_or_else(|_| panic!("line {}: {:?}", i + 1, l[i]))
    };
    let (isym, mc, ng) = (num(2) as usize, num(3) as usize, num(5) as usize);
    let conversion = num(23);
    let sets = num(25) as usize;
    let lamp_flux: f64 = (0..sets).map(|s| num(26 + 6 * s + 2)).sum();
    let mut i = 26 + 6 * sets + 10; // after the lamp sets and the 10 direct ratios
    let c: Vec<f64> = (0..mc).map(|k| num(i + k)).collect();
    i += mc;
    let g: Vec<f64> = (0..ng).map(|k| num(i + k)).collect();
    i += ng;
    let planes = if isym == 1 { 1 } else { mc };
    assert!(isym == 0 || isym == 1, "no other symmetry written");
    let cd = (0..planes)
        .map(|p| {
            (0..ng)
                .map(|k| num(i + p * ng + k) * conversion * lamp_flux / 1000.0)
                .collect()
        })
        .collect();
    assert_eq!(l.len(), i + planes * ng, "nothing after the intensities");
    (c, g, cd, lamp_flux)
}

#[test]
fn led_far_field_files_read_back_to_the_run_lumens_and_peak() {
    let scene = led_with_far_field(20_000);
    let r = run(&scene, 2);
    let dir = tempfile::tempdir().unwrap();
    let summary =
        fluoray::report::write_outputs(&scene, &r, dir.path(), Path::new("led_far.toml")).unwrap();
    let run_lm = summary
        .colour
        .lighting
        .as_ref()
        .and_then(|l| l.total.as_ref())
        .unwrap()
        .flux_lm;
    let ff = &summary.far_field["far"];
    // the intensity integral recovers the run's flux (the cells tile the sphere)
    assert!(
        (ff.flux_lm / run_lm - 1.0).abs() < 0.005,
        "{} vs {run_lm} lm",
        ff.flux_lm
    );

    let ies = std::fs::read_to_string(dir.path().join("far.ies")).unwrap();
    let (v, h, cd) = parse_ies(&ies);
    assert_eq!((v.len(), h.len()), (37, 25));
    assert_eq!((v[0], v[36], h[0], h[24]), (0.0, 180.0, 0.0, 360.0));
    let lm = zonal_lumens(&v, &h, &cd);
    assert!(
        (lm / run_lm - 1.0).abs() < 0.005,
        "IES: {lm} vs {run_lm} lm"
    );
    let peak = cd.iter().flatten().copied().fold(0.0, f64::max);
    // six significant digits in the file
    assert!(
        (peak / ff.peak.candela - 1.0).abs() < 1e-5,
        "IES peak {peak} vs {}",
        ff.peak.candela
    );

    let ldt = std::fs::read_to_string(dir.path().join("far.ldt")).unwrap();
    let (c, g, cd, lamp_lm) = parse_ldt(&ldt);
    assert_eq!((c.len(), g.len()), (24, 37));
    assert!(
        (lamp_lm / run_lm - 1.0).abs() < 1e-6,
        "lamp flux {lamp_lm} vs {run_lm}"
    );
    let lm = zonal_lumens(&g, &c, &cd);
    assert!(
        (lm / run_lm - 1.0).abs() < 0.005,
        "LDT: {lm} vs {run_lm} lm"
    );
    let peak = cd.iter().flatten().copied().fold(0.0, f64::max);
    assert!(
        (peak / ff.peak.candela - 1.0).abs() < 2e-5,
        "LDT peak {peak} vs {}",
        ff.peak.candela
    );
    for f in ["far.csv", "far_polar.png"] {
        assert!(dir.path().join(f).is_file(), "{f}");
    }
}

#[test]
fn far_field_fields_are_checked_at_load() {
    let text = std::fs::read_to_string(configs().join("led_white.toml")).unwrap();
    let text = text.replace("\"data/", "\"@CONFIGS@/data/");
    for (extra, field) in [
        (
            FAR_FIELD.replace("5.0", "7.0"),
            "detector.far.polar_step_deg",
        ),
        (
            FAR_FIELD.replace("15.0", "0.0"),
            "detector.far.azimuth_step_deg",
        ),
        (
            FAR_FIELD
                .replace("polar_step_deg = 5.0", "polar_step_deg = 0.5")
                .replace("azimuth_step_deg = 15.0", "azimuth_step_deg = 1.0"),
            "detector.far.polar_step_deg",
        ),
    ] {
        let e = scene_from_toml(&(text.clone() + &extra), &[])
            .err()
            .expect("refused");
        assert!(e.to_string().contains(field), "{e}");
    }
    let e = scene_from_toml(&text, &["detector.escape.ies=true"])
        .err()
        .expect("refused");
    assert!(e.to_string().contains("detector.escape.ies"), "{e}");
}
