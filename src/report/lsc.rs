//! The figures of a box_faces detector as a luminescent solar concentrator (LSC) engineer
//! reads them (docs/model.md, "Luminescent solar concentrators"): per face the power and
//! photon rate with the fraction of the incident photons; the optical efficiency (edge
//! photons per incident photon), the geometric gain and the concentration ratio; and where
//! the rest of the photons went. Each value carries its jackknife standard error.

use crate::constants::HC_W_S_NM;
use crate::scene::Scene;
use crate::tally::figures::photons_per_s;
use crate::tally::layout::{BOX_EDGE_FACES, BOX_FACES};
use crate::tally::{DetectorSlot, DetectorSpec, Estimate, LedgerTerm, RunTally};
use serde::Serialize;
use std::collections::BTreeMap;

/// A value and its standard error.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct WithError {
    pub value: f64,
    pub std_error: f64,
}

impl From<Estimate> for WithError {
    fn from(e: Estimate) -> Self {
        WithError {
            value: e.value,
            std_error: e.std_error,
        }
    }
}

/// What leaves one face (or a group of faces).
#[derive(Clone, Debug, Serialize)]
pub struct FaceFigures {
    pub power_w: WithError,
    pub photons_per_s: WithError,
    /// Photons leaving per photon the sources emit.
    pub photon_fraction: WithError,
}

/// Where the incident photons went, each as a fraction of them.
#[derive(Clone, Debug, Serialize)]
pub struct PhotonFates {
    /// Out of the four edges (the optical efficiency).
    pub edges: WithError,
    /// Re-emitted (or scattered) light leaving top or bottom: the escape-cone loss.
    pub escape_cone: WithError,
    /// Light leaving top or bottom never absorbed or scattered: transmitted through the
    /// plate, or back out of the top after reflections inside.
    pub unconverted: WithError,
    /// The rest: reflected at the top before entering, absorbed by the host, lost to a
    /// quantum yield below one, or missing the plate (1 minus the faces' sum); `losses`
    /// gives these parts apart, in power.
    pub reflected_or_absorbed: WithError,
}

#[derive(Clone, Debug, Serialize)]
pub struct LscFigures {
    /// The body watched.
    pub body: String,
    /// Photons per second the sources emit (exact: the scene's sources).
    pub incident_photons_per_s: f64,
    /// Edge photons per incident photon.
    pub optical_efficiency: WithError,
    /// Top area over the four edges' area.
    pub geometric_gain: f64,
    /// Optical efficiency times geometric gain: the photon flux density at the edges over
    /// the incident one on the top.
    pub concentration_ratio: WithError,
    pub faces: BTreeMap<String, FaceFigures>,
    pub fates: PhotonFates,
    /// Where the incident power went, every loss apart (report/lsc_losses.rs).
    pub losses: super::lsc_losses::LossSplit,
    /// Power turned into heat in the scene (host and dye absorption not re-emitted, Stokes
    /// shift, quantum yield), per emitted power.
    pub heat_fraction: WithError,
}

/// Photons per second the sources emit, at the bin centres as every photon count is taken.
pub fn source_photons_per_s(scene: &Scene) -> f64 {
    scene
        .sources
        .iter()
        .map(|s| {
            let l: f64 = s
                .spectrum
                .iter()
                .zip(&scene.lambda_nm)
                .map(|(f, l)| f * l)
                .sum();
            s.power_w * l / HC_W_S_NM
        })
        .sum()
}

/// The figure `name` of `t`: its value and jackknife error (zero where it holds nothing).
pub(super) fn figure(scene: &Scene, t: &RunTally, name: &str) -> WithError {
    let f = scene.figures.index(name).expect("box_faces figures exist");
    let (value, std_error) = t.figures.derived(f, |v| Some(v[0])).unwrap_or((0.0, 0.0));
    WithError { value, std_error }
}

fn scaled(v: WithError, by: f64) -> WithError {
    WithError {
        value: v.value * by,
        std_error: v.std_error * by,
    }
}

/// The LSC figures of every box_faces detector, by name.
pub fn lsc_figures(scene: &Scene, t: &RunTally) -> BTreeMap<String, LscFigures> {
    scene
        .layout
        .detectors
        .iter()
        .filter_map(|d| Some((d.name.clone(), one(scene, t, d)?)))
        .collect()
}

fn one(scene: &Scene, t: &RunTally, d: &DetectorSlot) -> Option<LscFigures> {
    let DetectorSpec::BoxFaces { body, .. } = d.spec else {
        return None;
    };
    let incident = source_photons_per_s(scene);
    let lambda_ref = scene.grid.hi_nm;
    // photon fraction per unit of photon-equivalent power
    let per_incident = photons_per_s(1.0, lambda_ref) / incident;
    let group = |label: &str| {
        let name = format!("{}.{label}", d.name);
        let photons = figure(scene, t, &format!("{name}.photons"));
        FaceFigures {
            power_w: figure(scene, t, &name),
            photons_per_s: scaled(photons, photons_per_s(1.0, lambda_ref)),
            photon_fraction: scaled(photons, per_incident),
        }
    };
    let faces: BTreeMap<String, FaceFigures> = BOX_FACES
        .iter()
        .map(|f| (f.to_string(), group(f)))
        .collect();
    let edges = group("edges").photon_fraction;
    let all = scaled(
        figure(scene, t, &format!("{}.photons", d.name)),
        per_incident,
    );
    let b = &scene.bodies[body as usize];
    let (lo, hi) = b.shape.bounds();
    let side = hi - lo;
    let geometric_gain = side.x * side.y / (2.0 * (side.x + side.y) * side.z);
    debug_assert_eq!(BOX_EDGE_FACES.len(), 4);
    let heat = t.ledger(LedgerTerm::Heat);
    let emitted = scene.total_power_w;
    Some(LscFigures {
        body: b.name.clone(),
        incident_photons_per_s: incident,
        optical_efficiency: edges,
        geometric_gain,
        concentration_ratio: scaled(edges, geometric_gain),
        faces,
        fates: PhotonFates {
            edges,
            escape_cone: group("escape_cone").photon_fraction,
            unconverted: group("unconverted").photon_fraction,
            reflected_or_absorbed: WithError {
                value: 1.0 - all.value,
                std_error: all.std_error,
            },
        },
        losses: super::lsc_losses::loss_split(scene, t, &d.name),
        heat_fraction: WithError {
            value: heat.value / emitted,
            std_error: heat.std_error / emitted,
        },
    })
}

/// Lines for the run's printout: optical efficiency, concentration, and the photon fates.
pub fn describe(name: &str, l: &LscFigures) -> Vec<String> {
    let pct = |v: WithError| format!("{:.2} +- {:.2} %", 100.0 * v.value, 100.0 * v.std_error);
    let mut out = vec![
        format!(
            "{name} ({}): optical efficiency {} of incident photons, concentration ratio {:.3} +- {:.3} (geometric gain {:.3})",
            l.body,
            pct(l.optical_efficiency),
            l.concentration_ratio.value,
            l.concentration_ratio.std_error,
            l.geometric_gain
        ),
        format!(
            "  photons out: edges {}, escape cone {}, unconverted {}, reflected or absorbed {}",
            pct(l.fates.edges),
            pct(l.fates.escape_cone),
            pct(l.fates.unconverted),
            pct(l.fates.reflected_or_absorbed)
        ),
    ];
    let faces: Vec<String> = BOX_FACES
        .iter()
        .map(|f| format!("{f} {}", pct(l.faces[*f].photon_fraction)))
        .collect();
    out.push(format!("  per face: {}", faces.join(", ")));
    out.extend(l.losses.describe());
    out
}
