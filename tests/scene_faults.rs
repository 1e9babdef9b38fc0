//! Scene faults found by testing: names that become file paths, non-finite geometry, tallies
//! too large for memory, yield matrices that cover too little, grains too large for their
//! body, and NaN written into CSV outputs. Refusals exit 2 at scene build, name the file
//! and the field, and leave nothing written.

mod common;

use common::{configs, led, scene_from_toml};
use fluoray::diagnostics::{self, excitation};
use std::path::Path;
use std::process::Command;

/// A copy of the LED config and its data in a fresh directory (`<dir>/led.toml`,
/// `<dir>/data/`), with `extra` appended to the config.
fn led_copy(extra: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    std::fs::create_dir(&data).unwrap();
    for f in std::fs::read_dir(configs().join("data")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, data.join(f.file_name().unwrap())).unwrap();
    }
    let text = std::fs::read_to_string(configs().join("led_white.toml")).unwrap();
    std::fs::write(dir.path().join("led.toml"), format!("{text}\n{extra}\n")).unwrap();
    dir
}

/// `fluoray run <config> --photons 2000 --out <out>` with `args`: (exit code, stderr).
fn run(config: &Path, out: &Path, args: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_fluoray"))
        .arg("run")
        .arg(config)
        .args(["--photons", "2000", "--out"])
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The refusal of a scene with `extra` appended to a copy of the LED config: exit 2, the
/// file and `needles` in the message, no output directory, the data files untouched.
fn refused(extra: &str, args: &[&str], needles: &[&str]) {
    let dir = led_copy(extra);
    let die = dir.path().join("data/blue_die_455nm.csv");
    let before = std::fs::read(&die).unwrap();
    let out = dir.path().join("out");
    let (code, err) = run(&dir.path().join("led.toml"), &out, args);
    assert_eq!(code, 2, "{extra} {args:?}: {err}");
    assert!(err.contains("led.toml"), "{err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    assert!(!out.exists(), "{extra}: the output directory was created");
    assert_eq!(
        std::fs::read(&die).unwrap(),
        before,
        "{extra}: input overwritten"
    );
    let mut files: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|f| f.unwrap().file_name())
        .collect();
    files.sort();
    assert_eq!(files, ["data", "led.toml"], "{extra}: stray files");
}

#[test]
fn detector_names_that_are_paths_are_refused_before_anything_is_written() {
    for name in [
        r#""../data/blue_die_455nm""#,
        r#""/tmp/fluoray_abs_name""#,
        r#""maps/top""#,
        r#""a\u0000b""#,
        r#""""#,
        r#"".hidden""#,
    ] {
        refused(
            &format!("[detector.{name}]\nkind = \"escape_angle\"\n"),
            &[],
            &["detector.", "plain identifier"],
        );
    }
    assert!(!Path::new("/tmp/fluoray_abs_name.csv").exists());
}

#[test]
fn every_named_section_takes_plain_names_only() {
    let e = scene_from_toml(
        &format!(
            "{}\n[surface.\"x/y\"]\nshape = \"plane\"\nreflectance = 0.5\n",
            common::PENCIL_UP
        ),
        &[],
    )
    .err()
    .expect("refused");
    assert!(e.to_string().contains("surface.\"x/y\""), "{e}");
    let e = scene_from_toml(
        &common::PENCIL_UP.replace("[source.beam]", "[source.\"../beam\"]"),
        &[],
    )
    .err()
    .expect("refused");
    assert!(e.to_string().contains("source.\"../beam\""), "{e}");
}

#[test]
fn detector_names_of_the_runs_own_files_are_refused() {
    for name in ["spectra", "summary", "fig8", "led"] {
        refused(
            &format!("[detector.{name}]\nkind = \"escape_angle\"\n"),
            &[],
            &[&format!("detector.{name}:"), "output file"],
        );
    }
}

#[test]
fn non_finite_geometry_is_refused_against_its_own_field() {
    let cases = [
        ("source.die.size_mm=[nan,1.0]", "source.die.size_mm"),
        ("source.die.size_mm=[1.0,inf]", "source.die.size_mm"),
        (
            "source.die.position_mm=[0.0,nan,0.0]",
            "source.die.position_mm",
        ),
        ("surface.die.size_mm=[1.0,nan]", "surface.die.size_mm"),
        (
            "surface.housing.position_mm=[inf,0.0,0.0]",
            "surface.housing.position_mm",
        ),
        ("cap.centre_mm=[nan,0.0]", "body.cap.centre_mm"),
        ("cap.z_min_mm=nan", "body.cap.z_min_mm"),
        ("colour.zone_centre_mm=[nan,0.0]", "colour.zone_centre_mm"),
        ("colour.zone_size_mm=[1.0,nan]", "colour.zone_size_mm"),
    ];
    for (set, field) in cases {
        let ov = vec![set.to_string()];
        let e = fluoray::scene::load(&configs().join("led_white.toml"), &ov)
            .err()
            .unwrap_or_else(|| panic!("{set} accepted"));
        let msg = e.to_string();
        assert!(msg.contains(&format!("{field}:")), "{set}: {msg}");
        assert_eq!(e.exit_code(), 2);
    }
    // a box body's sides, each checked (f64::min would pass [nan, 1])
    let boxed = format!(
        "{}\n[body.b]\nshape = \"box\"\nsize_mm = [nan, 1.0]\nz_min_mm = 0.0\n\
         z_max_mm = 1.0\nrefractive_index = 1.5\n",
        common::PENCIL_UP
    );
    let e = scene_from_toml(&boxed, &[]).err().expect("refused");
    assert!(e.to_string().contains("body.b.size_mm:"), "{e}");
    // and on the command line: exit 2, nothing written
    let out = tempfile::tempdir().unwrap();
    let o = out.path().join("o");
    let (code, err) = run(
        &configs().join("led_white.toml"),
        &o,
        &["--set", "source.die.size_mm=[nan,1.0]"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("source.die.size_mm"), "{err}");
    assert!(!o.exists());
}

#[test]
fn a_tally_too_large_for_memory_is_refused_with_its_need() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().join("o");
    let (code, err) = run(
        &configs().join("led_white.toml"),
        &o,
        &["--set", "top_map.nx=4096", "--set", "top_map.ny=4096"],
    );
    assert_eq!(code, 2, "{err}");
    // (3 built-in + 4096^2 map + 1 + 1 + 18 angle + 8 heat map: 50 x 10 voxels and the
    // total packed 64 to a block) blocks x 64 bins
    let cells = (3 + 4096 * 4096 + 1 + 1 + 18 + 8) * 64u64;
    for n in [
        "led_white.toml",
        "detector.top_map.nx",
        &format!("{cells} cells"),
        "GiB",
    ] {
        assert!(err.contains(n), "'{n}' not in {err}");
    }
    assert!(!o.exists());
    // the default map is far inside the cap
    let scene = led(&[]);
    assert!(
        fluoray::scene::build::tally_bytes(&scene.layout)
            < fluoray::scene::build::MAX_TALLY_BYTES / 50
    );
}

fn one_row_matrix(dir: &Path) -> String {
    let p = dir.join("one_row.csv");
    std::fs::write(&p, "ex_nm,500,600\n450,0.002,0.002\n").unwrap();
    p.display().to_string()
}

#[test]
fn a_yield_matrix_with_one_excitation_row_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(configs().join("led_white.toml"))
        .unwrap()
        .replace("\"data/", "\"@CONFIGS@/data/")
        .replace(
            "@CONFIGS@/data/ceyag_like_eem.csv",
            &one_row_matrix(dir.path()),
        );
    let e = scene_from_toml(&text, &[]).err().expect("refused");
    let msg = e.to_string();
    assert!(
        msg.contains("body.cap.phosphor.fluorescence.yield_matrix:"),
        "{msg}"
    );
    assert!(msg.contains("one excitation row (450 nm)"), "{msg}");
}

/// The LED's matrix with only the excitation rows in [lo, hi] nm.
fn truncated_matrix(dir: &Path, lo: f64, hi: f64) -> String {
    let text = std::fs::read_to_string(configs().join("data/ceyag_like_eem.csv")).unwrap();
    let mut header = true;
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| {
            if l.starts_with('#') || l.trim().is_empty() {
                return true;
            }
            if std::mem::take(&mut header) {
                return true;
            }
            let ex: f64 = l.split(',').next().unwrap().trim().parse().unwrap();
            (lo..=hi).contains(&ex)
        })
        .collect();
    let p = dir.join("narrow.csv");
    std::fs::write(&p, kept.join("\n")).unwrap();
    p.display().to_string()
}

#[test]
fn absorption_outside_the_yield_matrix_is_warned_with_its_share() {
    let dir = tempfile::tempdir().unwrap();
    let led_text = std::fs::read_to_string(configs().join("led_white.toml"))
        .unwrap()
        .replace("\"data/", "\"@CONFIGS@/data/");
    // the full matrix covers the die: no warning (the default LED stays quiet)
    let full = scene_from_toml(&led_text, &[]).unwrap();
    assert!(diagnostics::scene_warnings(&full).is_empty());
    let text = led_text.replace(
        "@CONFIGS@/data/ceyag_like_eem.csv",
        &truncated_matrix(dir.path(), 440.0, 465.0),
    );
    let scene = scene_from_toml(&text, &[]).unwrap();
    let w = diagnostics::scene_warnings(&scene);
    let cov: Vec<_> = w
        .iter()
        .filter(|w| w.code == "excitation_coverage")
        .collect();
    assert_eq!(cov.len(), 1, "{w:?}");
    assert!(cov[0].message.contains("440-465 nm"), "{}", cov[0].message);
    // the share: the die's power in bins whose centres lie outside 440-465 nm (the grains
    // absorb in every bin the die lights)
    let die = &scene.sources[0].spectrum;
    let outside: f64 = (0..scene.grid.bins)
        .filter(|&k| {
            let c = scene.grid.centre_nm(k);
            die[k] > 0.0 && !(440.0..=465.0).contains(&c)
        })
        .map(|k| die[k])
        .sum();
    let (f, _, _) = excitation::uncovered_fraction(&scene, 1, 440.0, 465.0);
    assert!((f - outside).abs() < 1e-12, "{f} vs {outside}");
    assert!(f > 0.05, "{f}");
    assert!(
        cov[0]
            .message
            .contains(&format!("{:.1} %", 100.0 * outside)),
        "{}",
        cov[0].message
    );
}

fn grain_scene(diameter_um: f64) -> fluoray::scene::Scene {
    scene_from_toml(
        &format!(
            "{}\n[body.cap]\nshape = \"cylinder\"\nradius_mm = 1.25\nz_min_mm = 0.0\n\
             z_max_mm = 0.25\nrefractive_index = 1.5\n[body.cap.phosphor]\n\
             diameter_um = {diameter_um}\nrefractive_index = 1.8\nabsorption_per_mm = 1.0\n\
             volume_fraction = 0.1\noptics = \"geometric\"\nphase = \"hg\"\ng = 0.8\n",
            common::PENCIL_UP
        ),
        &[],
    )
    .unwrap()
}

#[test]
fn grains_large_against_their_body_are_warned() {
    let w = diagnostics::scene_warnings(&grain_scene(1500.0));
    let g: Vec<_> = w.iter().filter(|w| w.code == "grain_size").collect();
    assert_eq!(g.len(), 1, "{w:?}");
    assert!(g[0].message.contains("1500 um"), "{}", g[0].message);
    assert!(g[0].message.contains("0.2500 mm"), "{}", g[0].message);
    // a tenth of the 0.25 mm thickness is 25 um: 30 um warns, 20 um does not
    let codes = |d| -> Vec<&str> {
        diagnostics::scene_warnings(&grain_scene(d))
            .iter()
            .map(|w| w.code)
            .collect()
    };
    assert!(codes(30.0).contains(&"grain_size"));
    assert!(!codes(20.0).contains(&"grain_size"));
}

#[test]
fn csv_outputs_hold_no_nan() {
    let out = tempfile::tempdir().unwrap();
    let (code, err) = run(&configs().join("led_white.toml"), out.path(), &[]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(out.path().join("escape.csv")).unwrap();
    let mut empty_bins = 0;
    for row in text.lines().skip(1) {
        assert!(!row.to_ascii_lowercase().contains("nan"), "{row}");
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), 7, "{row}");
        let power: f64 = cells[2].parse().unwrap();
        // no light, no chromaticity: empty fields
        if power == 0.0 {
            assert_eq!(&cells[5..], ["", ""], "{row}");
            empty_bins += 1;
        } else {
            assert!(cells[5].parse::<f64>().unwrap() > 0.0, "{row}");
        }
    }
    // the housing hides the lower hemisphere: some bins hold no light at 2000 photons
    assert!(empty_bins > 0, "{text}");
}

/// The data reader is strict: a spectrum row with extra columns, a wavelength of zero or
/// below, and a spectrum that is zero everywhere are each refused with the file and the
/// reason (not silently read, nor reported as "a constant spectrum has no range").
#[test]
fn lenient_spectrum_files_are_refused_with_their_reason() {
    let cases: [(&str, &str); 4] = [
        ("nm,value\n400,0,9\n500,1,9\n", "two columns"),
        ("nm,value\n-10,0\n500,1\n", "must be positive"),
        ("nm,value\n0,0\n500,1\n", "must be positive"),
        ("nm,value\n400,0\n500,0\n600,0\n", "zero everywhere"),
    ];
    for (csv, needle) in cases {
        let dir = led_copy("");
        std::fs::write(dir.path().join("data/blue_die_455nm.csv"), csv).unwrap();
        let out = dir.path().join("out");
        let (code, err) = run(&dir.path().join("led.toml"), &out, &[]);
        assert_eq!(code, 2, "{csv:?}: {err}");
        assert!(
            err.contains("blue_die_455nm.csv") || err.contains("source.die"),
            "{err}"
        );
        assert!(err.contains(needle), "'{needle}' not in: {err}");
        assert!(!out.exists(), "{csv:?}: the output directory was created");
    }
}
