//! `fluoray characterise`: the bispectral reflectance and transmittance of a thin film
//! (docs/model.md, "Fluorescent surfaces"), measured by tracing it. The film is a scene file
//! holding one laterally infinite slab (binder and grains, or given coefficients) and no
//! sources, surfaces or detectors; characterise lights its top face from air, diffusely
//! (a Lambertian emitter) or at normal incidence, one grid bin at a time, and tallies the
//! light escaping up (reflected) and down (transmitted) per outgoing bin. Power fractions of
//! the incident bin, so each column of the result is what a fluorescent surface reads.

use crate::config::load_config_text;
use crate::engine::{trace, Engine, TraceOptions};
use crate::error::Error;
use crate::fluorescence::BinnedMatrix;
use crate::scene::{build_scene, Scene};
use crate::tally::RunTally;
use std::path::Path;

/// How the film is lit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Incidence {
    /// Lambertian (cosine-weighted) light over the hemisphere: a diffuse surface's input.
    Diffuse,
    /// A collimated beam along the normal.
    Normal,
}

impl Incidence {
    pub fn name(self) -> &'static str {
        match self {
            Incidence::Diffuse => "diffuse",
            Incidence::Normal => "normal",
        }
    }
}

#[derive(Clone, Debug)]
pub struct CharacteriseRequest {
    pub film: std::path::PathBuf,
    pub incidence: Incidence,
    /// Photons per incident bin (default: the film's `run.photons`).
    pub photons_per_bin: Option<u64>,
    /// Seed of bin 0; bin k traces with seed + k (default: the film's `run.seed`).
    pub seed: Option<u64>,
    pub threads: usize,
}

/// The measured matrices with the standard error of every entry (same layout).
#[derive(Clone, Debug)]
pub struct Characterised {
    pub matrix: BinnedMatrix,
    pub reflected_se: Vec<f64>,
    pub transmitted_se: Vec<f64>,
    pub photons_per_bin: u64,
    /// The seed of bin 0 (bin k used seed + k).
    pub seed: u64,
    pub wall_s: f64,
    /// Photons traced per second over all bins.
    pub photons_per_s: f64,
}

/// Names of the source and detectors characterise adds.
const SOURCE: &str = "characterise_light";
const REFLECTED: &str = "characterise_reflected";
const TRANSMITTED: &str = "characterise_transmitted";
/// Height of the light above the film's top face, mm (in air; the slab is infinite, so the
/// height changes nothing but must put the light outside the slab).
const LIGHT_HEIGHT_MM: f64 = 0.01;

/// Trace the film and return its matrices.
pub fn characterise(req: &CharacteriseRequest) -> Result<Characterised, Error> {
    let mut scene = film_scene(req)?;
    let nb = scene.grid.bins;
    let photons = scene.run.photons;
    let seed0 = scene.run.seed;
    let mut r = vec![0.0; nb * nb];
    let mut t = vec![0.0; nb * nb];
    let mut r_se = vec![0.0; nb * nb];
    let mut t_se = vec![0.0; nb * nb];
    let mut wall_s = 0.0;
    for k in 0..nb {
        light_one_bin(&mut scene, k);
        scene.run.seed = seed0.wrapping_add(k as u64);
        let result = trace(&scene, TraceOptions::new(Engine::Pipeline, req.threads));
        wall_s += result.wall_s;
        let p = scene.total_power_w;
        for (name, m, se) in [
            (REFLECTED, &mut r, &mut r_se),
            (TRANSMITTED, &mut t, &mut t_se),
        ] {
            let (v, e) = hemisphere(&scene, &result.tally, name);
            for j in 0..nb {
                m[k * nb + j] = v[j] / p;
                se[k * nb + j] = e[j] / p;
            }
        }
    }
    Ok(Characterised {
        matrix: BinnedMatrix {
            centres_nm: scene.grid.centres_nm(),
            reflected: r,
            transmitted: Some(t),
        },
        reflected_se: r_se,
        transmitted_se: t_se,
        photons_per_bin: photons,
        seed: seed0,
        wall_s,
        photons_per_s: (photons * nb as u64) as f64 / wall_s.max(1e-9),
    })
}

/// Characterise and write the CSV to `out` atomically, with how it was made as comments.
pub fn characterise_to_file(req: &CharacteriseRequest, out: &Path) -> Result<Characterised, Error> {
    let c = characterise(req)?;
    let film = req
        .film
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let comment = vec![
        format!(
            "bispectral reflectance (R) and transmittance (T) of {film}, by fluoray characterise {}",
            env!("CARGO_PKG_VERSION")
        ),
        format!(
            "{} incidence from air, {} photons per incident bin, seed {} + bin index",
            req.incidence.name(),
            c.photons_per_bin,
            c.seed
        ),
        "rows: incident bin centre (nm); columns: outgoing bin centres; entries: power fraction".into(),
    ];
    crate::io::write_atomic(out, c.matrix.to_csv(&comment).as_bytes())?;
    Ok(c)
}

/// The film's scene with characterise's light and detectors, checked.
fn film_scene(req: &CharacteriseRequest) -> Result<Scene, Error> {
    let path = &req.film;
    let file = path.display().to_string();
    let text = crate::io::read_config_text(path).map_err(Error::input)?;
    let mut tree: toml::Table =
        toml::from_str(&text).map_err(|e| Error::input(format!("{file}: invalid TOML: {e}")))?;
    for section in ["source", "surface", "detector", "colour"] {
        if tree.contains_key(section) {
            return Err(Error::input(format!(
                "{file}: {section}: a film for characterise has no {section}; characterise adds its own light and detectors"
            )));
        }
    }
    let z_top = film_top_mm(&tree, &file)?;
    let light = match req.incidence {
        Incidence::Diffuse => format!(
            "kind = \"rectangle\"\nposition_mm = [0.0, 0.0, {}]\nsize_mm = [1.0, 1.0]\nnormal = [0.0, 0.0, -1.0]\n",
            z_top + LIGHT_HEIGHT_MM
        ),
        Incidence::Normal => format!(
            "kind = \"pencil\"\nposition_mm = [0.0, 0.0, {}]\ndirection = [0.0, 0.0, -1.0]\n",
            z_top + LIGHT_HEIGHT_MM
        ),
    };
    let extra = format!(
        "[source.{SOURCE}]\n{light}power_w = 1.0\nspectrum = 1.0\n\
         [detector.{REFLECTED}]\nkind = \"escape_hemisphere\"\nhemisphere = \"up\"\n\
         [detector.{TRANSMITTED}]\nkind = \"escape_hemisphere\"\nhemisphere = \"down\"\n"
    );
    let extra: toml::Table = toml::from_str(&extra).expect("characterise's own sections parse");
    tree.extend(extra);
    let mut overrides = Vec::new();
    if let Some(n) = req.photons_per_bin {
        overrides.push(format!("run.photons={n}"));
    }
    if let Some(s) = req.seed {
        overrides.push(format!("run.seed={s}"));
    }
    let full = toml::to_string(&tree).map_err(|e| Error::runtime(e.to_string()))?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let loaded = load_config_text(&full, path, &dir, "characterise", &overrides)?;
    build_scene(&loaded)
}

/// The top face of the film's one slab, mm; refuses anything else.
fn film_top_mm(tree: &toml::Table, file: &str) -> Result<f64, Error> {
    let bodies = tree.get("body").and_then(|b| b.as_table());
    let body = match bodies {
        Some(b) if b.len() == 1 => b.iter().next().expect("one body"),
        _ => {
            return Err(Error::input(format!(
                "{file}: body: a film for characterise is exactly one [body.NAME] of shape \"slab\""
            )))
        }
    };
    let (name, b) = body;
    let field = |f: &str| {
        b.get(f)
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
    };
    if b.get("shape").and_then(|s| s.as_str()) != Some("slab") {
        return Err(Error::input(format!(
            "{file}: body.{name}.shape: must be \"slab\" (laterally infinite) for characterise"
        )));
    }
    match (field("z_min_mm"), field("z_max_mm")) {
        (Some(lo), Some(hi)) if lo.is_finite() && hi.is_finite() && hi > lo => Ok(hi),
        _ => Err(Error::input(format!(
            "{file}: body.{name}: a film needs finite z_min_mm < z_max_mm"
        ))),
    }
}

/// Make the light emit all its power in bin `k`.
fn light_one_bin(scene: &mut Scene, k: usize) {
    let src = &mut scene.sources[0];
    for (j, (s, c)) in src
        .spectrum
        .iter_mut()
        .zip(&mut src.spectrum_cdf)
        .enumerate()
    {
        *s = if j == k { 1.0 } else { 0.0 };
        *c = if j >= k { 1.0 } else { 0.0 };
    }
}

/// Power per bin escaping into a hemisphere detector (direct and diffuse blocks added) and
/// its standard error. The two blocks' errors are added in quadrature: a photon lands in
/// one of them only, so their covariance is negative and the error is an upper bound.
fn hemisphere(scene: &Scene, t: &RunTally, name: &str) -> (Vec<f64>, Vec<f64>) {
    let nb = scene.grid.bins;
    let (_, d) = scene
        .layout
        .detector(name)
        .expect("characterise adds its detectors");
    let mut v = vec![0.0; nb];
    let mut se = vec![0.0; nb];
    for b in 0..d.blocks {
        for j in 0..nb {
            let e = t.cell((d.first_block + b) * nb + j);
            v[j] += e.value;
            se[j] += e.std_error * e.std_error;
        }
    }
    se.iter_mut().for_each(|s| *s = s.sqrt());
    (v, se)
}
