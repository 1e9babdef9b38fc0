//! `fluoray characterise FILM.toml -o film.csv`: flags -> `characterise::characterise_to_file`
//! (the film's bispectral reflectance and transmittance, traced bin by bin) -> printed.

use super::flags::threads_of;
use crate::characterise::{characterise_to_file, CharacteriseRequest, Incidence};
use crate::error::Error;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum IncidenceFlag {
    Diffuse,
    Normal,
}

#[derive(Args, Debug, Clone)]
pub struct CharacteriseArgs {
    /// The film: one [body.NAME] of shape "slab", a fixed [grid], no sources or detectors.
    pub film: PathBuf,
    /// The CSV to write (the matrix a [surface.X.bispectral] reads).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// How the film is lit: Lambertian over the hemisphere, or a beam along the normal.
    #[arg(long, value_enum, default_value = "diffuse")]
    pub incidence: IncidenceFlag,
    /// Photons per incident bin (default: the film's run.photons).
    #[arg(long)]
    pub photons: Option<u64>,
    /// Seed of the first bin; bin k uses seed + k (default: the film's run.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Transport worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

pub fn characterise(a: &CharacteriseArgs) -> Result<(), Error> {
    let req = CharacteriseRequest {
        film: a.film.clone(),
        incidence: match a.incidence {
            IncidenceFlag::Diffuse => Incidence::Diffuse,
            IncidenceFlag::Normal => Incidence::Normal,
        },
        photons_per_bin: a.photons,
        seed: a.seed,
        threads: threads_of(a.threads)?,
    };
    let c = characterise_to_file(&req, &a.output)?;
    let nb = c.matrix.centres_nm.len();
    println!(
        "{}: {nb} incident bins x {} photons in {:.2} s = {:.3e} photons/s; wrote {}",
        a.film.display(),
        c.photons_per_bin,
        c.wall_s,
        c.photons_per_s,
        a.output.display()
    );
    Ok(())
}
