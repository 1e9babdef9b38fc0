//! The study's tables: `study.csv` (one row per cell), `rungs.csv` (one row per method and
//! rung, over its seeds) and the markdown tables of figures of merit, winners and
//! systematic errors per method (`fom.md`, also printed). Columns follow the scene's
//! figures (`figure::select`).

use super::figure::FigureSpec;
use super::spread::Rung;
use super::{Bias, Candidates, Cell, MethodSummary, Winner};
use std::fmt::Write;

/// `study.csv`'s header for `specs`.
pub fn csv_header(specs: &[FigureSpec]) -> String {
    let mut h =
        vec!["method,estimator,phase,bins,rung,photons,seed,wall_s,photons_per_s".to_string()];
    for s in specs {
        for c in s.components() {
            h.push(format!("{c},{c}_se"));
        }
    }
    h.extend(specs.iter().map(|s| format!("err_{}", s.key)));
    h.extend(specs.iter().map(|s| format!("fom_{}", s.key)));
    h.push("warnings".into());
    h.join(",")
}

pub fn csv(specs: &[FigureSpec], cells: &[Cell]) -> String {
    let mut s = csv_header(specs);
    s.push('\n');
    for c in cells {
        let f = &c.figures;
        let _ = write!(
            s,
            "{},{:?},{},{},{},{},{},{:.4},{:.4e}",
            c.method,
            c.estimator,
            c.phase.label(),
            c.bins,
            c.rung,
            f.photons,
            c.seed,
            f.wall_s,
            f.photons as f64 / f.wall_s,
        );
        for v in f.values.iter().flat_map(|m| &m.components) {
            let _ = write!(s, ",{:.6e},{:.6e}", v.value, v.std_error);
        }
        for e in c.errors.error.iter().chain(&c.errors.fom) {
            let _ = write!(s, ",{e:.4e}");
        }
        let _ = writeln!(s, ",{}", f.warnings.join(";"));
    }
    s
}

/// `rungs.csv`'s header for `specs`.
pub fn rungs_header(specs: &[FigureSpec]) -> String {
    let mut h = vec!["method,spectral,phase,bins,photons,seeds,wall_s".to_string()];
    for prefix in ["rms", "sigma", "fom"] {
        h.extend(specs.iter().map(|s| format!("{prefix}_{}", s.key)));
    }
    h.join(",")
}

/// One row per method and rung.
pub fn rungs_csv(specs: &[FigureSpec], rungs: &[Rung]) -> String {
    let mut s = rungs_header(specs);
    s.push('\n');
    for r in rungs {
        let _ = write!(
            s,
            "{},{},{},{},{},{},{:.4}",
            r.method,
            r.spectral,
            r.phase.label(),
            r.bins,
            r.photons,
            r.seeds,
            r.wall_s,
        );
        for v in r.rms.iter().chain(&r.sigma).chain(&r.fom) {
            let _ = write!(s, ",{v:.4e}");
        }
        s.push('\n');
    }
    s
}

fn bias(b: &Bias, scale: f64, digits: usize) -> String {
    let mark = if b.significant() { " **" } else { "" };
    format!(
        "{:+.*} ± {:.*}{mark}",
        digits,
        b.value * scale,
        digits,
        b.std_error * scale
    )
}

/// A markdown row of `cells`.
fn row(cells: impl IntoIterator<Item = String>) -> String {
    let cells: Vec<String> = cells.into_iter().collect();
    format!("| {} |", cells.join(" | "))
}

fn ratio(r: f64) -> String {
    if r.is_finite() {
        format!("{r:.2}")
    } else {
        "-".into()
    }
}

/// FOMs and their ratios to the `baselines` (polychromatic, monochromatic).
fn fom_table(s: &mut String, specs: &[FigureSpec], summaries: &[MethodSummary]) {
    let keys = || specs.iter().map(|f| f.key.as_str());
    let mut head = vec!["method".to_string(), "photons/s".into()];
    head.extend(keys().map(|k| format!("FOM {k}")));
    head.extend(keys().map(|k| format!("{k} / poly")));
    head.extend(keys().map(|k| format!("{k} / mono")));
    head.push("warnings".into());
    let _ = writeln!(s, "{}", row(head));
    let n = specs.len();
    let rule = std::iter::once("---".to_string())
        .chain(std::iter::repeat_n("---:".to_string(), 1 + 3 * n))
        .chain(std::iter::once("---".to_string()));
    let _ = writeln!(s, "{}", row(rule));
    for m in summaries {
        let mut r = vec![m.method.clone(), format!("{:.3e}", m.photons_per_s)];
        r.extend(m.fom.iter().map(|f| format!("{f:.3e}")));
        r.extend(m.over_poly.iter().chain(&m.over_mono).map(|&x| ratio(x)));
        r.push(m.warnings.join(", "));
        let _ = writeln!(s, "{}", row(r));
    }
}

/// Per figure: the winner, its FOM and its ratios to the baselines.
fn winner_table(s: &mut String, winners: &[Winner]) {
    let _ = writeln!(
        s,
        "| figure | winner (highest FOM, no significant systematic error in any figure) | FOM | / poly | / mono |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|");
    for w in winners {
        let note = match w.among {
            Candidates::UnbiasedEverywhere => "",
            Candidates::UnbiasedInThisFigure => " (every method biased in some figure)",
            Candidates::All => " (every method biased in this figure)",
        };
        let _ = writeln!(
            s,
            "| {} | {}{note} | {:.3e} | {} | {} |",
            w.figure,
            w.method,
            w.fom,
            ratio(w.over_poly),
            ratio(w.over_mono)
        );
    }
}

/// The bias table's columns: one per component, `(header, scale, digits)`.
fn bias_columns(specs: &[FigureSpec]) -> Vec<(String, f64, usize)> {
    let mut cols = Vec::new();
    for s in specs {
        for c in s.components() {
            cols.push(if s.relative() {
                (format!("d{} (%)", s.key), 100.0, 3)
            } else if s.key == "d" {
                ("dd".to_string(), 1.0, 4)
            } else {
                (format!("d{c}"), 1.0, 5)
            });
        }
    }
    cols
}

/// FOMs, their ratios to the `baselines` (polychromatic, monochromatic), the winner per
/// figure, then systematic errors against the reference.
pub fn markdown(
    specs: &[FigureSpec],
    summaries: &[MethodSummary],
    winners: &[Winner],
    baselines: &[String; 2],
) -> String {
    let mut s = String::new();
    let names: Vec<String> = (specs.iter())
        .map(|f| format!("{} ({})", f.key, f.title))
        .collect();
    let _ = writeln!(
        s,
        "Figures of merit FOM = 1 / (sigma^2 t), 1/s (sigma: spread of the independent seeds \
         of a rung; t: mean wall time of one run; geometric mean over the ladder), for {}, \
         with ratios to the polychromatic baseline `{}` and the monochromatic baseline `{}`:\n",
        names.join(", "),
        baselines[0],
        baselines[1]
    );
    fom_table(&mut s, specs, summaries);
    s.push('\n');
    winner_table(&mut s, winners);
    let _ = writeln!(
        s,
        "\nSystematic error against the reference (inverse-variance mean over the ladder minus \
         the reference, ± its standard error; ** beyond 3 standard errors):\n"
    );
    let cols = bias_columns(specs);
    let head = std::iter::once("method".to_string()).chain(cols.iter().map(|c| c.0.clone()));
    let _ = writeln!(s, "{}", row(head));
    let rule = std::iter::once("---".to_string())
        .chain(std::iter::repeat_n("---:".to_string(), cols.len()));
    let _ = writeln!(s, "{}", row(rule));
    for m in summaries {
        let biases = m.bias.iter().flatten().zip(&cols);
        let r = std::iter::once(m.method.clone())
            .chain(biases.map(|(b, &(_, scale, digits))| bias(b, scale, digits)));
        let _ = writeln!(s, "{}", row(r));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::measure::tests::led_specs;

    #[test]
    fn headers_follow_the_figures() {
        let h = csv_header(&led_specs());
        assert!(h.starts_with("method,estimator,phase,bins,rung,photons,seed,wall_s,photons_per_s,x,x_se,y,y_se,d,d_se,flux_lm,flux_lm_se,err_xy,err_d,err_flux,fom_xy,fom_d,fom_flux,warnings"), "{h}");
        assert_eq!(
            rungs_header(&led_specs()),
            "method,spectral,phase,bins,photons,seeds,wall_s,rms_xy,rms_d,rms_flux,\
             sigma_xy,sigma_d,sigma_flux,fom_xy,fom_d,fom_flux"
        );
        let cols: Vec<String> = bias_columns(&led_specs())
            .into_iter()
            .map(|c| c.0)
            .collect();
        assert_eq!(cols, ["dx", "dy", "dd", "dflux (%)"]);
    }
}
