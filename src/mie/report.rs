//! The optics of one sphere from its physical description (diameter, indices, wavelength):
//! x, m, Q_ext, Q_sca, Q_abs, Q_back, g and, optionally, the phase function.

use super::SphereSolver;
use crate::error::Error;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

/// One sphere in a non-absorbing host, at one wavelength.
#[derive(Clone, Copy, Debug)]
pub struct SphereQuery {
    /// Sphere diameter, um.
    pub diameter_um: f64,
    /// Real refractive index of the sphere.
    pub n_particle: f64,
    /// Imaginary refractive index k of the sphere (absorption alpha = 4 pi k / lambda).
    pub k_particle: f64,
    /// Refractive index of the (non-absorbing) medium around it.
    pub n_medium: f64,
    /// Vacuum wavelength, nm.
    pub wavelength_nm: f64,
    /// With a step (degrees), also the phase function from 0 to 180 degrees.
    pub angle_step_deg: Option<f64>,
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

/// The optics of the sphere `a` describes, and its relative index m. Errors name the
/// `fluoray mie` flag of the bad value.
pub fn sphere_report(a: &SphereQuery) -> Result<(MieReport, Complex64), Error> {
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
    // x = 2 pi a n_medium / lambda, m = (n + ik) / n_medium (docs/model.md, Mie optics)
    let x = PI * d * 1e3 * n_m / l;
    let m = Complex64::new(n_p, a.k_particle) / n_m;
    let mut solver = SphereSolver::new();
    let theta: Vec<f64> = if let Some(step) = a.angle_step_deg {
        let step = positive("--angle-step-deg", step, "the angle step")?;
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
    let phase = a.angle_step_deg.is_some().then(|| {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn args(d: f64, n: f64, k: f64, nm: f64, l: f64) -> SphereQuery {
        SphereQuery {
            diameter_um: d,
            n_particle: n,
            k_particle: k,
            n_medium: nm,
            wavelength_nm: l,
            angle_step_deg: None,
        }
    }

    #[test]
    fn bhmie_case_through_the_command() {
        // radius 0.525 um, lambda 632.8 nm in vacuum (n_medium = 1): x = 5.213
        let (r, _) = sphere_report(&args(1.05, 1.55, 0.0, 1.0, 632.8)).unwrap();
        assert!((r.x - 5.21282).abs() < 1e-5);
        assert!((r.q_sca - 3.10543).abs() < 5e-6 && (r.q_back - 2.92534).abs() < 5e-6);
        let v = serde_json::to_value(&r).unwrap();
        let keys: Vec<&String> = v.as_object().unwrap().keys().collect();
        assert_eq!(keys, ["g", "q_abs", "q_back", "q_ext", "q_sca", "x"]);
    }

    #[test]
    fn relative_index_and_host_wavelength() {
        // the same sphere in a host of index 1.5 at 1.5 times the wavelength: same x, m
        let (a, ma) = sphere_report(&args(15.0, 2.0, 1e-3, 1.5, 450.0)).unwrap();
        let (b, mb) = sphere_report(&args(15.0, 2.0 / 1.5, 1e-3 / 1.5, 1.0, 300.0)).unwrap();
        assert!((a.x - b.x).abs() < 1e-12 * a.x && (ma - mb).norm() < 1e-15);
        assert_eq!(a.q_sca, b.q_sca);
    }

    #[test]
    fn angles_and_refusals() {
        let mut a = args(1.05, 1.55, 0.0, 1.0, 632.8);
        a.angle_step_deg = Some(9.0);
        let (r, _) = sphere_report(&a).unwrap();
        let p = r.phase.unwrap();
        assert_eq!(p.len(), 21);
        // BHMIE's S11 at 90 deg, normalised to the forward value: 0.124601e-01
        assert!((p[10].s11 / p[0].s11 - 0.0124601).abs() < 1e-7);
        assert!(sphere_report(&args(-1.0, 1.5, 0.0, 1.0, 500.0)).is_err());
        let e = sphere_report(&args(1.0, 1.5, -0.1, 1.0, 500.0)).unwrap_err();
        assert!(e.to_string().contains("--k-particle"));
    }
}
