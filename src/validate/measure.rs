//! Quantities a validation case measures, resolved against the built scene before tracing
//! (so a typo fails before any photon is traced) and evaluated on the run's tallies with
//! their standard errors. A quantity is a tallied value divided by the scene's known source
//! output, which is exact (not an estimate), so the ratio's error is the tally's error.

use crate::config::ExpectConfig;
use crate::constants::HC_W_S_NM;
use crate::pipeline::RunResult;
use crate::scene::Scene;
use crate::tally::moments::LEDGER_LEN;
use crate::tally::{Estimate, LedgerTerm, LEDGER_TERMS};

/// Ledger terms in storage order (`LEDGER_TERMS` names them).
const TERMS: [LedgerTerm; LEDGER_LEN] = LedgerTerm::ALL;

/// What is tallied.
#[derive(Clone, Debug, PartialEq)]
pub enum Tallied {
    /// Power of figure `figure` (jackknife error over batch groups).
    Figure { figure: usize },
    /// Power in one cell of the flat tally (per-batch moments).
    Cell { cell: usize },
    /// A ledger term (per-batch moments).
    Ledger { term: LedgerTerm },
}

/// A tallied value and what it is divided by.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    pub tallied: Tallied,
    /// The known source output it is a fraction of: W, W in one bin, photons/s, or photons.
    pub normaliser: f64,
}

/// Source power per bin, W (exact: the scene's sources).
pub fn source_power_per_bin(scene: &Scene) -> Vec<f64> {
    let mut p = vec![0.0; scene.grid.bins];
    for s in &scene.sources {
        for (a, x) in p.iter_mut().zip(&s.spectrum) {
            *a += s.power_w * x;
        }
    }
    p
}

/// Emitted photon rate, photons/s (exact: the scene's sources).
pub fn source_photon_rate(scene: &Scene) -> f64 {
    source_power_per_bin(scene)
        .iter()
        .zip(&scene.lambda_nm)
        .map(|(p, l)| p * l)
        .sum::<f64>()
        / HC_W_S_NM
}

/// Resolve `[expect.NAME]` against `scene`; the error names the field and the reason.
pub fn resolve(scene: &Scene, name: &str, e: &ExpectConfig) -> Result<Quantity, (String, String)> {
    let p = format!("expect.{name}");
    let nb = scene.grid.bins;
    let bin = match e.bin {
        Some(k) if k >= nb => {
            return Err((
                format!("{p}.bin"),
                format!("= {k}: the grid has bins 0..{nb}"),
            ))
        }
        b => b,
    };
    match (&e.figure, &e.ledger) {
        (Some(fig), None) => {
            let f = scene.figures.index(fig).ok_or_else(|| {
                (
                    format!("{p}.figure"),
                    format!(
                        "= '{fig}': no such figure (the scene has: {})",
                        scene.figures.names.join(", ")
                    ),
                )
            })?;
            let photons = scene.figures.photon_equivalent[f];
            let Some(k) = bin.filter(|_| !photons) else {
                // a photon figure holds photon-equivalent power (tally::figures::photons_per_s)
                let normaliser = if photons {
                    source_photon_rate(scene) * HC_W_S_NM / scene.grid.hi_nm
                } else {
                    scene.total_power_w
                };
                if photons && bin.is_some() {
                    return Err((
                        format!("{p}.bin"),
                        format!("figure '{fig}' counts photons over the whole spectrum"),
                    ));
                }
                return Ok(Quantity {
                    tallied: Tallied::Figure { figure: f },
                    normaliser,
                });
            };
            let blocks: Vec<usize> = (0..scene.figures.members.len())
                .filter(|&b| scene.figures.members[b].contains(&(f as u32)))
                .collect();
            let [block] = blocks[..] else {
                return Err((
                    format!("{p}.bin"),
                    format!(
                        "figure '{fig}' spans {} blocks: a single bin needs a one-block figure",
                        blocks.len()
                    ),
                ));
            };
            let normaliser = source_power_per_bin(scene)[k];
            if !(normaliser > 0.0) {
                return Err((
                    format!("{p}.bin"),
                    format!("= {k}: the sources emit nothing in this bin"),
                ));
            }
            Ok(Quantity {
                tallied: Tallied::Cell {
                    cell: block * nb + k,
                },
                normaliser,
            })
        }
        (None, Some(term)) => {
            if bin.is_some() {
                return Err((
                    format!("{p}.bin"),
                    "ledger terms are not spectral".to_string(),
                ));
            }
            let i = LEDGER_TERMS.iter().position(|t| t == term).ok_or_else(|| {
                (
                    format!("{p}.ledger"),
                    format!(
                        "= '{term}': no such ledger term (terms: {})",
                        LEDGER_TERMS.join(", ")
                    ),
                )
            })?;
            let t = TERMS[i];
            let normaliser = match t {
                LedgerTerm::EmittedPhotons | LedgerTerm::EscapedPhotons => {
                    source_photon_rate(scene)
                }
                LedgerTerm::Collisions | LedgerTerm::Segments => scene.run.photons as f64,
                _ => scene.total_power_w,
            };
            Ok(Quantity {
                tallied: Tallied::Ledger { term: t },
                normaliser,
            })
        }
        _ => Err((p, "give exactly one of figure and ledger".to_string())),
    }
}

/// The quantity's value and standard error in `result`.
pub fn evaluate(q: &Quantity, result: &RunResult) -> Estimate {
    let t = &result.tally;
    let raw = match q.tallied {
        Tallied::Figure { figure } => {
            let (value, std_error) = t
                .figures
                .derived(figure, |v| Some(v[0]))
                .unwrap_or((0.0, f64::NAN));
            Estimate { value, std_error }
        }
        Tallied::Cell { cell } => t.cell(cell),
        Tallied::Ledger { term } => t.ledger(term),
    };
    Estimate {
        value: raw.value / q.normaliser,
        std_error: raw.std_error / q.normaliser,
    }
}
