//! The study's tables: `study.csv` (one row per cell), `rungs.csv` (one row per method and
//! rung, over its seeds) and the markdown tables of figures of merit and systematic errors
//! per method (`fom.md`, also printed).

use super::spread::Rung;
use super::{Bias, Cell, MethodSummary};
use std::fmt::Write;

pub const CSV_HEADER: &str = "method,estimator,phase,bins,rung,photons,seed,wall_s,photons_per_s,\
x,x_se,y,y_se,d,d_se,flux_lm,flux_lm_se,err_xy,err_d,err_flux_rel,fom_xy,fom_d,fom_flux,warnings";

pub fn csv(cells: &[Cell]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for c in cells {
        let f = &c.figures;
        let e = &c.errors;
        let _ = writeln!(
            s,
            "{},{:?},{},{},{},{},{},{:.4},{:.4e},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{}",
            c.method,
            c.estimator,
            c.phase.label(),
            c.bins,
            c.rung,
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

pub const RUNGS_HEADER: &str = "method,spectral,phase,bins,photons,seeds,wall_s,\
rms_xy,rms_d,rms_flux_rel,sigma_xy,sigma_d,sigma_flux_rel,fom_xy,fom_d,fom_flux";

/// One row per method and rung.
pub fn rungs_csv(rungs: &[Rung]) -> String {
    let mut s = String::from(RUNGS_HEADER);
    s.push('\n');
    for r in rungs {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{:.4},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e},{:.4e}",
            r.method,
            r.spectral,
            r.phase.label(),
            r.bins,
            r.photons,
            r.seeds,
            r.wall_s,
            r.rms_xy,
            r.rms_d,
            r.rms_flux_rel,
            r.sigma_xy,
            r.sigma_d,
            r.sigma_flux_rel,
            r.fom_xy,
            r.fom_d,
            r.fom_flux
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

/// FOMs and their ratios to the `baselines` (polychromatic, monochromatic), then
/// systematic errors against the reference.
pub fn markdown(summaries: &[MethodSummary], baselines: &[String; 2]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Figures of merit FOM = 1 / (sigma^2 t), 1/s (sigma: spread of the independent seeds \
         of a rung; t: mean wall time of one run; geometric mean over the ladder), for the \
         central zone's xy and d and the relative total flux, with ratios to the polychromatic \
         baseline `{}` and the monochromatic baseline `{}`:\n",
        baselines[0], baselines[1]
    );
    let _ = writeln!(
        s,
        "| method | photons/s | FOM xy | FOM d | FOM flux | xy / poly | d / poly | flux / poly \
         | xy / mono | d / mono | flux / mono | warnings |"
    );
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for m in summaries {
        let (p, q) = (m.over_poly, m.over_mono);
        let _ = writeln!(
            s,
            "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} |",
            m.method,
            m.photons_per_s,
            m.fom_xy,
            m.fom_d,
            m.fom_flux,
            p[0],
            p[1],
            p[2],
            q[0],
            q[1],
            q[2],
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
