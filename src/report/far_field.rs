//! A far_field detector as a lighting engineer reads it (docs/model.md, "Far field"):
//! luminous intensity (cd) per direction with its standard error, the luminous flux
//! recovered by integrating it over the sphere, the peak, and colour over angle: u'v' per
//! direction and per ring of vertical angle, CCT per ring, and the largest Delta u'v' from
//! the flux-weighted mean (the "yellow ring" figure).

use crate::colour::uv_spread::{delta_uv_prime, weighted_mean_uv_prime};
use crate::colour::{cct_duv, Xyz, KM_LM_PER_W};
use crate::scene::Scene;
use crate::tally::far_field::{cell_figure, ring_figure, FarFieldGrid};
use crate::tally::{DetectorSlot, RunTally, COMPONENTS};
use serde::Serialize;
use std::collections::HashMap;

/// Directions counted in colour over angle: intensity at least this fraction of the peak
/// (the field-angle criterion of IES LM-79 photometry, 10 % of the peak), so that dim
/// directions, whose colour is mostly noise, do not set the spread.
pub const BEAM_FRACTION: f64 = 0.1;
/// ENERGY STAR Lamps V2.1, colour angular uniformity: every direction within 0.006 of the
/// weighted mean on the CIE 1976 u'v' diagram.
pub const ENERGY_STAR_DELTA_UV: f64 = 0.006;

/// The far field of one detector.
#[derive(Clone, Debug, Serialize)]
pub struct FarField {
    pub polar_step_deg: f64,
    pub azimuth_step_deg: f64,
    /// Vertical angles from +z (the LED's axis), degrees.
    pub vertical_angles_deg: Vec<f64>,
    /// Horizontal angles from +x towards +y, degrees.
    pub horizontal_angles_deg: Vec<f64>,
    /// Mean luminous intensity about each direction, cd: `[horizontal][vertical]`.
    pub candela: Vec<Vec<f64>>,
    pub candela_std_error: Vec<Vec<f64>>,
    /// CIE 1976 u'v' per direction (null where no light arrived): `[horizontal][vertical]`.
    pub u_prime_v_prime: Vec<Vec<Option<[f64; 2]>>>,
    /// Per vertical angle, averaged over the horizontal angles.
    pub rings: Vec<Ring>,
    /// Luminous flux from the intensities: sum of I times the cells' solid angles, lm.
    pub flux_lm: f64,
    pub flux_lm_std_error: f64,
    /// Luminous flux of all light leaving the scene (the same photons by another sum), lm.
    pub escaped_flux_lm: f64,
    pub peak: Peak,
    pub colour_over_angle: ColourOverAngle,
}

#[derive(Clone, Debug, Serialize)]
pub struct Ring {
    pub vertical_deg: f64,
    pub candela: f64,
    pub candela_std_error: f64,
    pub flux_lm: f64,
    pub u_prime_v_prime: Option<[f64; 2]>,
    pub u_prime_v_prime_std_error: Option<[f64; 2]>,
    pub cct_k: Option<f64>,
    /// Distance from the flux-weighted mean u'v' (`ColourOverAngle`), with its jackknife
    /// standard error (the mean held fixed).
    pub delta_u_prime_v_prime: Option<f64>,
    pub delta_u_prime_v_prime_std_error: Option<f64>,
    /// Whether the ring counts in colour over angle (intensity >= BEAM_FRACTION of the peak).
    pub in_beam: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct Peak {
    pub candela: f64,
    pub candela_std_error: f64,
    pub vertical_deg: f64,
    pub horizontal_deg: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct ColourOverAngle {
    pub beam_fraction: f64,
    /// Luminous-flux-weighted mean u'v' of the rings in the beam.
    pub mean_u_prime_v_prime: Option<[f64; 2]>,
    /// The largest ring Delta u'v', its standard error and vertical angle.
    pub max_delta_u_prime_v_prime: Option<f64>,
    pub max_delta_u_prime_v_prime_std_error: Option<f64>,
    pub max_delta_at_vertical_deg: Option<f64>,
    /// The largest Delta u'v' of single directions in the beam (noisier: fewer photons).
    pub max_delta_u_prime_v_prime_direction: Option<f64>,
    pub max_delta_u_prime_v_prime_direction_std_error: Option<f64>,
    pub energy_star_limit: f64,
    /// Whether the largest ring Delta u'v' is within the ENERGY STAR limit.
    pub rings_within_limit: Option<bool>,
}

fn xyz_of(v: [f64; COMPONENTS]) -> Xyz {
    Xyz {
        x: v[1],
        y: v[2],
        z: v[3],
    }
}

fn finite(v: (f64, f64)) -> (f64, f64) {
    (v.0, if v.1.is_finite() { v.1 } else { f64::NAN })
}

/// Looks figures up by name once (a far field has one per direction).
struct Figures<'a> {
    tally: &'a RunTally,
    index: HashMap<&'a str, usize>,
}

fn name_index(scene: &Scene) -> HashMap<&str, usize> {
    scene
        .figures
        .names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect()
}

impl<'a> Figures<'a> {
    fn new(scene: &'a Scene, tally: &'a RunTally) -> Self {
        Self {
            tally,
            index: name_index(scene),
        }
    }

    fn get(&self, name: &str) -> usize {
        *self.index.get(name).expect("far-field figures exist")
    }

    fn total(&self, f: usize) -> [f64; COMPONENTS] {
        self.tally.figures.total(f)
    }

    /// Value and jackknife standard error of `q` of figure `f` (NaN error: one group).
    fn derived(
        &self,
        f: usize,
        q: impl Fn([f64; COMPONENTS]) -> Option<f64>,
    ) -> Option<(f64, f64)> {
        self.tally.figures.derived(f, q).map(finite)
    }
}

/// The figures of every far field's directions and rings (summary.json lists them in its
/// far_field section, not among the figures).
pub fn cell_and_ring_figures(scene: &Scene) -> std::collections::HashSet<usize> {
    let index = name_index(scene);
    let mut out = std::collections::HashSet::new();
    for d in &scene.layout.detectors {
        let Some(g) = d.spec.far_field_grid() else {
            continue;
        };
        for j in 0..g.vertical_angles() {
            for k in 0..g.azimuth_steps {
                out.extend(index.get(cell_figure(&d.name, j, k).as_str()));
            }
            out.extend(index.get(ring_figure(&d.name, j).as_str()));
        }
    }
    out
}

/// Intensities (and their colour) of every direction of `slot`, which must be a far_field.
pub fn far_field(scene: &Scene, tally: &RunTally, slot: &DetectorSlot) -> Option<FarField> {
    let g = slot.spec.far_field_grid()?;
    let figs = Figures::new(scene, tally);
    let nv = g.vertical_angles();
    let (mut cd, mut cd_se, mut uv) = (
        vec![vec![0.0; nv]; g.azimuth_steps],
        vec![vec![0.0; nv]; g.azimuth_steps],
        vec![vec![None; nv]; g.azimuth_steps],
    );
    let mut peak = Peak {
        candela: 0.0,
        candela_std_error: f64::NAN,
        vertical_deg: 0.0,
        horizontal_deg: 0.0,
    };
    let mut flux_lm = 0.0;
    for j in 0..nv {
        // at a pole every horizontal angle is the same direction: the whole cap is the cell
        let pole = j == 0 || j == g.polar_steps;
        let omega = g.cell_solid_angle_sr(j) * if pole { g.azimuth_steps as f64 } else { 1.0 };
        for k in 0..g.azimuth_steps {
            let f = if pole {
                figs.get(&ring_figure(&slot.name, j))
            } else {
                figs.get(&cell_figure(&slot.name, j, k))
            };
            let (i, se) = figs
                .derived(f, |v| Some(KM_LM_PER_W * v[2] / omega))
                .unwrap_or((0.0, f64::NAN));
            (cd[k][j], cd_se[k][j]) = (i, se);
            uv[k][j] = xyz_of(figs.total(f)).uv_prime();
            flux_lm += i * omega / if pole { g.azimuth_steps as f64 } else { 1.0 };
            if i > peak.candela {
                peak = Peak {
                    candela: i,
                    candela_std_error: se,
                    vertical_deg: g.vertical_deg(j),
                    horizontal_deg: g.horizontal_deg(k),
                };
            }
        }
    }
    let whole = figs.get(&slot.name);
    let flux_lm_std_error = figs
        .derived(whole, |v| Some(KM_LM_PER_W * v[2]))
        .map_or(f64::NAN, |x| x.1);
    let escaped_flux_lm = scene
        .figures
        .index("escaped")
        .map_or(f64::NAN, |f| KM_LM_PER_W * tally.figures.total(f)[2]);
    let (rings, colour_over_angle) = rings(&figs, &g, &slot.name, &cd, &uv);
    Some(FarField {
        polar_step_deg: g.polar_step_deg(),
        azimuth_step_deg: g.azimuth_step_deg(),
        vertical_angles_deg: (0..nv).map(|j| g.vertical_deg(j)).collect(),
        horizontal_angles_deg: (0..g.azimuth_steps).map(|k| g.horizontal_deg(k)).collect(),
        candela: cd,
        candela_std_error: cd_se,
        u_prime_v_prime: uv,
        rings,
        flux_lm,
        flux_lm_std_error,
        escaped_flux_lm,
        peak,
        colour_over_angle,
    })
}

/// The rings of vertical angle and colour over angle: the flux-weighted mean u'v' of the
/// rings in the beam, each ring's and each beam direction's distance from it.
fn rings(
    figs: &Figures,
    g: &FarFieldGrid,
    det: &str,
    cd: &[Vec<f64>],
    uv: &[Vec<Option<[f64; 2]>>],
) -> (Vec<Ring>, ColourOverAngle) {
    let nv = g.vertical_angles();
    let ring_f: Vec<usize> = (0..nv).map(|j| figs.get(&ring_figure(det, j))).collect();
    let omega = |j: usize| g.cell_solid_angle_sr(j) * g.azimuth_steps as f64;
    let ring_cd: Vec<f64> = (0..nv)
        .map(|j| KM_LM_PER_W * figs.total(ring_f[j])[2] / omega(j))
        .collect();
    let ring_peak = ring_cd.iter().copied().fold(0.0, f64::max);
    let in_beam = |i: f64| ring_peak > 0.0 && i >= BEAM_FRACTION * ring_peak;
    let ring_uv: Vec<Option<[f64; 2]>> = ring_f
        .iter()
        .map(|&f| xyz_of(figs.total(f)).uv_prime())
        .collect();
    let mean = weighted_mean_uv_prime(
        (0..nv)
            .filter(|&j| in_beam(ring_cd[j]))
            .filter_map(|j| ring_uv[j].map(|uv| (uv, ring_cd[j] * omega(j)))),
    );
    let delta = |f: usize| {
        mean.and_then(|m| figs.derived(f, |v| xyz_of(v).uv_prime().map(|uv| delta_uv_prime(uv, m))))
    };
    let mut rings = Vec::with_capacity(nv);
    for j in 0..nv {
        let f = ring_f[j];
        let comp = |c: usize| figs.derived(f, |v| xyz_of(v).uv_prime().map(|uv| uv[c]));
        let d = delta(f);
        rings.push(Ring {
            vertical_deg: g.vertical_deg(j),
            candela: ring_cd[j],
            candela_std_error: figs
                .derived(f, |v| Some(KM_LM_PER_W * v[2] / omega(j)))
                .map_or(f64::NAN, |x| x.1),
            flux_lm: ring_cd[j] * omega(j),
            u_prime_v_prime: ring_uv[j],
            u_prime_v_prime_std_error: comp(0).zip(comp(1)).map(|(a, b)| [a.1, b.1]),
            cct_k: ring_uv[j]
                .and_then(|[u, v]| cct_duv([u, v * 2.0 / 3.0]))
                .map(|c| c.cct_k),
            delta_u_prime_v_prime: d.map(|x| x.0),
            delta_u_prime_v_prime_std_error: d.map(|x| x.1),
            in_beam: in_beam(ring_cd[j]),
        });
    }
    let worst = rings
        .iter()
        .filter(|r| r.in_beam)
        .filter_map(|r| Some((r.delta_u_prime_v_prime?, r)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    // single directions in the beam (by their own intensity against the direction peak)
    let dir_peak = cd.iter().flatten().copied().fold(0.0, f64::max);
    let worst_dir = mean.and_then(|m| {
        let mut best: Option<(f64, usize, usize)> = None;
        for (k, row) in cd.iter().enumerate() {
            for (j, &i) in row.iter().enumerate() {
                if i < BEAM_FRACTION * dir_peak {
                    continue;
                }
                if let Some(d) = uv[k][j].map(|p| delta_uv_prime(p, m)) {
                    if best.is_none_or(|b| d > b.0) {
                        best = Some((d, j, k));
                    }
                }
            }
        }
        best
    });
    let dir_se =
        worst_dir.and_then(|(_, j, k)| delta(figs.get(&cell_figure(det, j, k))).map(|x| x.1));
    let colour = ColourOverAngle {
        beam_fraction: BEAM_FRACTION,
        mean_u_prime_v_prime: mean,
        max_delta_u_prime_v_prime: worst.map(|w| w.0),
        max_delta_u_prime_v_prime_std_error: worst
            .and_then(|w| w.1.delta_u_prime_v_prime_std_error),
        max_delta_at_vertical_deg: worst.map(|w| w.1.vertical_deg),
        max_delta_u_prime_v_prime_direction: worst_dir.map(|w| w.0),
        max_delta_u_prime_v_prime_direction_std_error: dir_se,
        energy_star_limit: ENERGY_STAR_DELTA_UV,
        rings_within_limit: worst.map(|w| w.0 <= ENERGY_STAR_DELTA_UV),
    };
    (rings, colour)
}
