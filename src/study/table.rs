//! The study's tables: `study.csv` (one row per cell) and the markdown tables of figure-of-
//! merit ratios and systematic errors per method (`fom.md`, also printed).

use super::{Bias, Cell, MethodSummary};
use std::fmt::Write;

pub const CSV_HEADER: &str = "method,estimator,phase,bins,photons,seed,wall_s,photons_per_s,\
x,x_se,y,y_se,d,d_se,flux_lm,flux_lm_se,err_xy,err_d,err_flux_rel,fom_xy,fom_d,fom_flux,warnings";

pub fn csv(cells: &[Cell]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for c in cells {
        let f = &c.figures;
        let e = &c.errors;
        let _ = writeln!(
            s,
            "{},{:?},{},{},{},{},{:.4},{:.4e},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{}",
            c.method,
            c.estimator,
            c.phase.label(),
            c.bins,
            f.photons,
            c.seed,
            f.wall_s,
            f.photons as f64 / f.wall_s,
            f.x.value,
            f.x.std_error,
            f.y.value,
            f.y.std_error,
            f.d.value,
            f.d.std_error,
            f.flux_lm.value,
            f.flux_lm.std_error,
            e.xy,
            e.d,
            e.flux_rel,
            e.fom_xy,
            e.fom_d,
            e.fom_flux,
            f.warnings.join(";")
        );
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

/// FOM ratios against `baseline`, then systematic errors against the reference.
pub fn markdown(summaries: &[MethodSummary], baseline: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Figures of merit 1 / (se^2 t) (se: jackknife standard error; t: wall time; geometric \
         mean over the ladder), as ratios to `{baseline}`:\n"
    );
    let _ = writeln!(
        s,
        "| method | photons/s | FOM xy | xy ratio | d ratio | flux ratio | warnings |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---|");
    for m in summaries {
        let _ = writeln!(
            s,
            "| {} | {:.3e} | {:.3e} | {:.2} | {:.2} | {:.2} | {} |",
            m.method,
            m.photons_per_s,
            m.fom_xy,
            m.fom_xy_ratio,
            m.fom_d_ratio,
            m.fom_flux_ratio,
            m.warnings.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "\nSystematic error against the reference (inverse-variance mean over the ladder minus \
         the reference, ± its standard error; ** beyond 3 standard errors):\n"
    );
    let _ = writeln!(s, "| method | dx | dy | dd | dflux (%) |");
    let _ = writeln!(s, "|---|---:|---:|---:|---:|");
    for m in summaries {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            m.method,
            bias(&m.bias_x, 1.0, 5),
            bias(&m.bias_y, 1.0, 5),
            bias(&m.bias_d, 1.0, 4),
            bias(&m.bias_flux_rel, 100.0, 3),
        );
    }
    s
}
