//! The two spectral estimators (docs/model.md, "The two estimators") estimate the same quantities, so on one
//! scene they must agree within their combined standard errors: every figure's power and
//! chromaticity, the central zone's xy and d, and the exit spectra bin by bin. A group of K
//! values (a spectrum) is judged at the false-alarm rate of one |z| <= max_abs_z test, by
//! the Sidak-corrected largest |z| and by the chi-square of all K z-scores.

use super::check::{z_score, Check};
use crate::pipeline::RunResult;
use crate::report::{summarise, Summary};
use crate::scene::Scene;
use crate::stats::chi2::chi2_upper_tail;
use crate::tally::layout::{BLOCK_EMITTED, BLOCK_ESCAPED, BLOCK_ESCAPED_DIRECT};
use crate::tally::DetectorSpec;
use std::path::Path;

/// A value enters a group only if both estimators saw at least this many photons' worth of
/// it, (value / se)^2: below that the error estimate itself is too rough (and a bin one
/// estimator never reached has a zero error bar that says nothing).
pub const MIN_EFFECTIVE_SAMPLES: f64 = 25.0;

/// One estimator's run of a scene.
pub struct Arm<'a> {
    pub label: &'static str,
    pub scene: &'a Scene,
    pub result: &'a RunResult,
}

/// A value with its error, or None where it is undefined (no light).
type Val = Option<(f64, f64)>;

fn effective(v: (f64, f64)) -> f64 {
    if v.1 > 0.0 {
        (v.0 / v.1).powi(2)
    } else if v.0 != 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// Collects z-scores of one group and turns them into a table row.
struct Group {
    name: String,
    zs: Vec<(String, f64)>,
    thin: usize,
}

impl Group {
    fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            zs: Vec::new(),
            thin: 0,
        }
    }

    /// Add the pair (reference arm, other arm); `weight` decides thinness (the power behind
    /// a chromaticity, or the value itself).
    fn add(&mut self, label: String, a: Val, b: Val, weight: Option<((f64, f64), (f64, f64))>) {
        let (Some(a), Some(b)) = (a, b) else {
            return;
        };
        let (wa, wb) = weight.unwrap_or((a, b));
        if wa.0 == 0.0 && wb.0 == 0.0 {
            return;
        }
        if effective(wa).min(effective(wb)) < MIN_EFFECTIVE_SAMPLES {
            self.thin += 1;
            return;
        }
        let z = z_score(b.0, b.1, a.0, a.1);
        // equal values with no error at all (both exact) agree
        let z = if z.is_nan() && a.0 == b.0 { 0.0 } else { z };
        self.zs.push((label, z));
    }

    fn row(self, case: &str, estimators: &str, max_abs_z: f64) -> Check {
        let alpha = chi2_upper_tail(max_abs_z * max_abs_z, 1.0);
        let k = self.zs.len();
        let rule = format!("Sidak max|z| and chi2, p > {alpha:.1e}");
        if k == 0 {
            return Check {
                case: case.into(),
                estimator: estimators.into(),
                quantity: self.name,
                reference: f64::NAN,
                reference_std_error: f64::NAN,
                measured: f64::NAN,
                std_error: f64::NAN,
                z: None,
                rule,
                // values too thin to carry an error bar are skipped one by one; a group made
                // only of them is skipped the same way (rerun with more photons to test it),
                // but a group with no values at all is a fault of the case
                pass: self.thin > 0,
                source: if self.thin > 0 {
                    format!("skipped: all {} values thin (under 25 photons' worth each); more photons test them", self.thin)
                } else {
                    "nothing to compare".to_string()
                },
            };
        }
        let (at, zmax) = self
            .zs
            .iter()
            .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
            .cloned()
            .expect("non-empty");
        let chi2: f64 = self.zs.iter().map(|(_, z)| z * z).sum();
        let p_chi2 = chi2_upper_tail(chi2, k as f64);
        let p_max = chi2_upper_tail(zmax * zmax, 1.0);
        // family p-value of the largest of k |z| (Sidak): 1 - (1 - p)^k
        let p_family = -((k as f64) * (-p_max).ln_1p()).exp_m1();
        let pass = zmax.is_finite() && p_family > alpha && p_chi2 > alpha;
        Check {
            case: case.into(),
            estimator: estimators.into(),
            quantity: format!("{} ({k})", self.name),
            reference: f64::NAN,
            reference_std_error: f64::NAN,
            measured: f64::NAN,
            std_error: f64::NAN,
            z: Some(zmax),
            rule,
            pass,
            source: format!(
                "max |z| at {at}, family p = {p_family:.3}; chi2 = {chi2:.1} / {k}, p = {p_chi2:.3}; {} thin left out",
                self.thin
            ),
        }
    }
}

fn scalar(case: &str, estimators: &str, quantity: &str, a: Val, b: Val, max_abs_z: f64) -> Check {
    let (a, b) = (
        a.unwrap_or((f64::NAN, f64::NAN)),
        b.unwrap_or((f64::NAN, f64::NAN)),
    );
    let z = z_score(b.0, b.1, a.0, a.1);
    Check {
        case: case.into(),
        estimator: estimators.into(),
        quantity: quantity.into(),
        reference: a.0,
        reference_std_error: a.1,
        measured: b.0,
        std_error: b.1,
        z: Some(z),
        rule: format!("|z| <= {max_abs_z}"),
        pass: z.abs() <= max_abs_z,
        source: "reference: the first estimator's value and error".into(),
    }
}

/// Compare two runs of the same scene (same grid, layout and figures) by different
/// estimators: scalar rows for the central zone and all escaping light, group rows for
/// figures and spectra.
pub fn compare(case: &str, a: &Arm, b: &Arm, max_abs_z: f64) -> Vec<Check> {
    let est = format!("{} vs {}", a.label, b.label);
    let sa = summarise(a.scene, a.result, Path::new(case));
    let sb = summarise(b.scene, b.result, Path::new(case));
    let mut out = Vec::new();
    central_rows(case, &est, &sa, &sb, max_abs_z, &mut out);
    let fig = |s: &Summary, n: &str, c: usize| -> Val {
        let f = s.figures.get(n)?;
        let v = match c {
            0 => (f.power_w, f.power_w_std_error),
            1 => (f.xy[0], f.xy_std_error[0]),
            _ => (f.xy[1], f.xy_std_error[1]),
        };
        v.0.is_finite().then_some(v)
    };
    out.push(scalar(
        case,
        &est,
        "escaped power (W)",
        fig(&sa, "escaped", 0),
        fig(&sb, "escaped", 0),
        max_abs_z,
    ));
    // figures that tally the same light (a face's spectrum and its map, `escaped` and an
    // all-angle escape detector) are one quantity: count it once, or the chi-square
    // double-counts it
    let same = |t: &[f64; 4], u: &[f64; 4]| {
        t.iter()
            .zip(u)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()))
    };
    let mut seen: Vec<[[f64; 4]; 2]> = Vec::new();
    let mut distinct = Vec::new();
    for (f, n) in a.scene.figures.names.iter().enumerate() {
        let t = [
            a.result.tally.figures.total(f),
            b.result.tally.figures.total(f),
        ];
        if !seen
            .iter()
            .any(|s| same(&s[0], &t[0]) && same(&s[1], &t[1]))
        {
            seen.push(t);
            distinct.push(n);
        }
    }
    for (c, what) in ["power", "x", "y"].iter().enumerate() {
        let mut g = Group::new(format!("every figure's {what}"));
        for &n in &distinct {
            let w = fig(&sa, n, 0).zip(fig(&sb, n, 0));
            g.add(n.clone(), fig(&sa, n, c), fig(&sb, n, c), w);
        }
        out.push(g.row(case, &est, max_abs_z));
    }
    let nb = a.scene.grid.bins;
    let mut spectra: Vec<(String, Vec<usize>)> = vec![
        ("escaped".into(), vec![BLOCK_ESCAPED]),
        ("escaped_direct".into(), vec![BLOCK_ESCAPED_DIRECT]),
        ("emitted".into(), vec![BLOCK_EMITTED]),
    ];
    for d in &a.scene.layout.detectors {
        let blocks: Vec<usize> = (d.first_block..d.first_block + d.blocks).collect();
        match d.spec {
            DetectorSpec::SurfaceSpectrum { .. } | DetectorSpec::EscapeAngle { .. } => {
                spectra.push((d.name.clone(), blocks))
            }
            DetectorSpec::EscapeHemisphere { .. } => {
                spectra.push((format!("{}.direct", d.name), vec![blocks[0]]));
                spectra.push((format!("{}.diffuse", d.name), vec![blocks[1]]));
            }
            DetectorSpec::BoxFaces { .. } => spectra.push((d.name.clone(), blocks)),
            // maps and far fields: pixels (directions) x bins are too thin to compare cell by cell; their totals are
            // figures
            // heat maps: voxels, not spectra (their total is compared as the ledger's heat)
            DetectorSpec::SurfaceMap { .. }
            | DetectorSpec::FarField { .. }
            | DetectorSpec::HeatMap { .. } => {}
        }
    }
    for (name, blocks) in spectra {
        let mut g = Group::new(format!("spectrum {name} per bin"));
        for (i, &blk) in blocks.iter().enumerate() {
            for k in 0..nb {
                let cell = blk * nb + k;
                let (ea, eb) = (a.result.tally.cell(cell), b.result.tally.cell(cell));
                let label = if blocks.len() > 1 {
                    format!("[{i}] {:.0} nm", a.scene.lambda_nm[k])
                } else {
                    format!("{:.0} nm", a.scene.lambda_nm[k])
                };
                g.add(
                    label,
                    Some((ea.value, ea.std_error)),
                    Some((eb.value, eb.std_error)),
                    None,
                );
            }
        }
        out.push(g.row(case, &est, max_abs_z));
    }
    out
}

fn central_rows(
    case: &str,
    est: &str,
    sa: &Summary,
    sb: &Summary,
    max_abs_z: f64,
    out: &mut Vec<Check>,
) {
    let (Some(ca), Some(cb)) = (&sa.colour.central, &sb.colour.central) else {
        return;
    };
    for (i, n) in ["central zone x", "central zone y"].iter().enumerate() {
        out.push(scalar(
            case,
            est,
            n,
            Some((ca.xy[i], ca.xy_std_error[i])),
            Some((cb.xy[i], cb.xy_std_error[i])),
            max_abs_z,
        ));
    }
    out.push(scalar(
        case,
        est,
        "central zone d (eq. 7)",
        Some((ca.d, ca.d_std_error)),
        Some((cb.d, cb.d_std_error)),
        max_abs_z,
    ));
}
