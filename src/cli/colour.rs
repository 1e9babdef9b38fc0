//! `fluoray colour SPECTRUM.csv`: flags -> `colour::spectrum_colour` (xy, u'v', CCT, Duv, Ra,
//! R9-R14, Rf, Rg, lm/W and the ANSI C78.377 bin of a tabulated spectrum) -> printed.

use crate::colour::spectrum_colour;
use crate::error::Error;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct ColourArgs {
    /// Two-column CSV: wavelength (nm), spectral power density (any unit per nm).
    pub spectrum: PathBuf,
    /// Print JSON (the keys of summary.json's colour.lighting.total).
    #[arg(long)]
    pub json: bool,
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".to_string(), |v| format!("{v:.digits$}"))
}

pub fn run(a: &ColourArgs) -> Result<(), Error> {
    let m = spectrum_colour(&a.spectrum)?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&m).map_err(|e| Error::runtime(e.to_string()))?
        );
        return Ok(());
    }
    let pair =
        |p: Option<[f64; 2]>| p.map_or("-".to_string(), |p| format!("{:.5} {:.5}", p[0], p[1]));
    println!("xy        = {}", pair(m.xy));
    println!("u'v'      = {}", pair(m.uv_prime));
    println!("CCT_K     = {}", opt(m.cct_k, 1));
    println!("Duv       = {}", opt(m.duv, 5));
    println!("Ra        = {}", opt(m.ra, 1));
    println!("R9        = {}", opt(m.r9, 1));
    let r = m
        .r9_r14
        .map_or("-".to_string(), |r| r.map(|v| format!("{v:.1}")).join(" "));
    println!("R9-R14    = {r}");
    println!("Rf        = {}", opt(m.rf, 1));
    println!("Rg        = {}", opt(m.rg, 1));
    println!("LER_lm/W  = {}", opt(m.ler_lm_per_w, 1));
    let bin = m
        .ansi_bin_k
        .map_or("none".to_string(), |k| format!("{k} K"));
    println!("ANSI_bin  = {bin}");
    Ok(())
}
