//! `fluoray mie`: the optics of one sphere from its physical description (diameter, indices,
//! wavelength): x, m, Q_ext, Q_sca, Q_abs, Q_back, g and, with `--angles`, the phase function.

use crate::error::Error;
use crate::mie::SphereSolver;
use clap::Args;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

#[derive(Args, Debug, Clone)]
pub struct MieArgs {
    /// Sphere diameter, um.
    #[arg(long)]
    pub diameter_um: f64,
    /// Real refractive index of the sphere.
    #[arg(long)]
    pub n_particle: f64,
    /// Imaginary refractive index k of the sphere (absorption alpha = 4 pi k / lambda).
    #[arg(long, default_value_t = 0.0)]
    pub k_particle: f64,
    /// Refractive index of the (non-absorbing) medium around it.
    #[arg(long)]
    pub n_medium: f64,
    /// Vacuum wavelength, nm.
    #[arg(long)]
    pub wavelength_nm: f64,
    /// Print JSON (keys x, q_ext, q_sca, q_abs, q_back, g; and phase with --angles).
    #[arg(long)]
    pub json: bool,
    /// Also print the phase function from 0 to 180 degrees.
    #[arg(long)]
    pub angles: bool,
    /// Angle step of --angles, degrees.
    #[arg(long, default_value_t = 1.0)]
    pub angle_step_deg: f64,
}

/// The phase function at one angle.
#[derive(Serialize, Debug)]
pub struct PhaseRow {
    pub theta_deg: f64,
    /// Unpolarised phase function per steradian, (|S1|^2 + |S2|^2) / (2 pi x^2 Q_sca).
    pub phase_per_sr: f64,
    /// S11 = (|S1|^2 + |S2|^2) / 2.
    pub s11: f64,
    /// Degree of linear polarisation -S12 / S11 = (|S1|^2 - |S2|^2) / (|S1|^2 + |S2|^2).
    pub pol: f64,
}

#[derive(Serialize, Debug)]
pub struct MieReport {
    pub x: f64,
    pub q_ext: f64,
    pub q_sca: f64,
    pub q_abs: f64,
    pub q_back: f64,
    pub g: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase: Option<Vec<PhaseRow>>,
}

fn positive(flag: &str, v: f64, what: &str) -> Result<f64, Error> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::input(format!("{flag} {v}: {what} must be positive")))
    }
}

/// Compute the report (the library side of the command).
pub fn mie_report(a: &MieArgs) -> Result<(MieReport, Complex64), Error> {
    let d = positive("--diameter-um", a.diameter_um, "the diameter")?;
    let n_p = positive("--n-particle", a.n_particle, "the refractive index")?;
    let n_m = positive("--n-medium", a.n_medium, "the refractive index")?;
    let l = positive("--wavelength-nm", a.wavelength_nm, "the wavelength")?;
    if !(a.k_particle.is_finite() && a.k_particle >= 0.0) {
        return Err(Error::input(format!(
            "--k-particle {}: the imaginary index must be >= 0 (absorbing) or 0 (clear)",
            a.k_particle
        )));
    }
    // x = 2 pi a n_medium / lambda, m = (n + ik) / n_medium (physics.md section 5)
    let x = PI * d * 1e3 * n_m / l;
    let m = Complex64::new(n_p, a.k_particle) / n_m;
    let mut solver = SphereSolver::new();
    let theta: Vec<f64> = if a.angles {
        let step = positive("--angle-step-deg", a.angle_step_deg, "the angle step")?;
        let n = (180.0 / step).round().max(1.0) as usize;
        (0..=n).map(|i| 180.0 * i as f64 / n as f64).collect()
    } else {
        Vec::new()
    };
    let cos: Vec<f64> = theta
        .iter()
        .map(|t| {
            if *t == 90.0 {
                0.0
            } else {
                t.to_radians().cos()
            }
        })
        .collect();
    let (o, s1, s2) = solver
        .amplitudes(x, m, &cos)
        .map_err(|e| Error::input(e.to_string()))?;
    let phase = a.angles.then(|| {
        let norm = 1.0 / (2.0 * PI * x * x * o.q_sca);
        theta
            .iter()
            .zip(s1.iter().zip(&s2))
            .map(|(&t, (a, b))| {
                let (i1, i2) = (a.norm_sqr(), b.norm_sqr());
                PhaseRow {
                    theta_deg: t,
                    phase_per_sr: (i1 + i2) * norm,
                    s11: 0.5 * (i1 + i2),
                    pol: if i1 + i2 > 0.0 {
                        (i1 - i2) / (i1 + i2)
                    } else {
                        0.0
                    },
                }
            })
            .collect()
    });
    Ok((
        MieReport {
            x,
            q_ext: o.q_ext,
            q_sca: o.q_sca,
            q_abs: o.q_abs,
            q_back: o.q_back,
            g: o.g,
            phase,
        },
        m,
    ))
}

pub fn run(a: &MieArgs) -> Result<(), Error> {
    let (r, m) = mie_report(a)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(|e| Error::runtime(e.to_string()))?
        );
        return Ok(());
    }
    println!("x      = {:.6}", r.x);
    println!("m      = {:.6} + {:.6e}i", m.re, m.im);
    println!("Q_ext  = {:.7}", r.q_ext);
    println!("Q_sca  = {:.7}", r.q_sca);
    println!("Q_abs  = {:.7}", r.q_abs);
    println!("Q_back = {:.7}", r.q_back);
    println!("g      = {:.7}", r.g);
    if let Some(rows) = &r.phase {
        println!("theta_deg,phase_per_sr,s11,pol");
        for p in rows {
            println!(
                "{},{:.6e},{:.6e},{:.6}",
                p.theta_deg, p.phase_per_sr, p.s11, p.pol
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(d: f64, n: f64, k: f64, nm: f64, l: f64) -> MieArgs {
        MieArgs {
            diameter_um: d,
            n_particle: n,
            k_particle: k,
            n_medium: nm,
            wavelength_nm: l,
            json: true,
            angles: false,
            angle_step_deg: 1.0,
        }
    }

    #[test]
    fn bhmie_case_through_the_command() {
        // radius 0.525 um, lambda 632.8 nm in vacuum (n_medium = 1): x = 5.213
        let (r, _) = mie_report(&args(1.05, 1.55, 0.0, 1.0, 632.8)).unwrap();
        assert!((r.x - 5.21282).abs() < 1e-5);
        assert!((r.q_sca - 3.10543).abs() < 5e-6 && (r.q_back - 2.92534).abs() < 5e-6);
        let v = serde_json::to_value(&r).unwrap();
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(keys, ["g", "q_abs", "q_back", "q_ext", "q_sca", "x"]);
    }

    #[test]
    fn relative_index_and_host_wavelength() {
        // the same sphere in a host of index 1.5 at 1.5 times the wavelength: same x, m
        let (a, ma) = mie_report(&args(15.0, 2.0, 1e-3, 1.5, 450.0)).unwrap();
        let (b, mb) = mie_report(&args(15.0, 2.0 / 1.5, 1e-3 / 1.5, 1.0, 300.0)).unwrap();
        assert!((a.x - b.x).abs() < 1e-12 * a.x && (ma - mb).norm() < 1e-15);
        assert_eq!(a.q_sca, b.q_sca);
    }

    #[test]
    fn angles_and_refusals() {
        let mut a = args(1.05, 1.55, 0.0, 1.0, 632.8);
        a.angles = true;
        a.angle_step_deg = 9.0;
        let (r, _) = mie_report(&a).unwrap();
        let p = r.phase.unwrap();
        assert_eq!(p.len(), 21);
        // BHMIE's S11 at 90 deg, normalised to the forward value: 0.124601e-01
        assert!((p[10].s11 / p[0].s11 - 0.0124601).abs() < 1e-7);
        assert!(mie_report(&args(-1.0, 1.5, 0.0, 1.0, 500.0)).is_err());
        let e = mie_report(&args(1.0, 1.5, -0.1, 1.0, 500.0)).unwrap_err();
        assert!(e.to_string().contains("--k-particle"));
    }
}
