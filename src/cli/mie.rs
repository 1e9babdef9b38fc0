//! `fluoray mie`: flags -> `mie::report::sphere_report` (the optics of one sphere: x, m,
//! Q_ext, Q_sca, Q_abs, Q_back, g and, with `--angles`, the phase function) -> printed.

use crate::error::Error;
use crate::mie::report::{sphere_report, SphereQuery};
use clap::Args;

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

pub fn run(a: &MieArgs) -> Result<(), Error> {
    let (r, m) = sphere_report(&SphereQuery {
        diameter_um: a.diameter_um,
        n_particle: a.n_particle,
        k_particle: a.k_particle,
        n_medium: a.n_medium,
        wavelength_nm: a.wavelength_nm,
        angle_step_deg: a.angles.then_some(a.angle_step_deg),
    })?;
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
