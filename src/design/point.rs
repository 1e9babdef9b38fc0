//! One value of the design parameter, traced: the figures that go into a row of sweep.csv
//! and into optimum.json, and the top-surface map for fig7.

use crate::colour::LightMetrics;
use crate::pipeline::RunResult;
use crate::scene::Scene;
use serde::Serialize;
use std::path::Path;

/// The figures of one traced value.
#[derive(Clone, Debug, Serialize)]
pub struct DesignPoint {
    /// The parameter's value.
    pub value: f64,
    /// Photon packets traced.
    pub photons: u64,
    /// Random seed (the same at every point of a sweep: common random numbers).
    pub seed: u64,
    /// Central zone: linear sRGB of its mean luminous exitance (as in summary.json).
    pub rgb: [f64; 3],
    /// Central zone: the paper's eq. 7 deviation from white.
    pub d: Option<f64>,
    /// Jackknife standard error of `d`.
    pub d_std_error: Option<f64>,
    /// Central zone: CIE 1931 xy.
    pub xy: Option<[f64; 2]>,
    /// Central zone: CIE 1976 u'v'.
    pub uv_prime: Option<[f64; 2]>,
    /// Central zone: CCT, K.
    pub cct_k: Option<f64>,
    /// Central zone: Duv.
    pub duv: Option<f64>,
    /// All escaping light: W, lm, lm/W, xy, CCT, Duv, Ra, blue/converted.
    pub total: Option<LightMetrics>,
    /// Packaging efficiency: escaped over emitted power.
    pub efficiency: Option<f64>,
    /// Seconds spent building the scene for this value.
    pub build_s: f64,
    /// Seconds spent tracing.
    pub trace_s: f64,
}

/// The linear sRGB map of the central zone's detector (row-major from the bottom), for fig7.
#[derive(Clone, Debug)]
pub struct MapImage {
    /// Pixels across.
    pub nx: usize,
    /// Pixels up.
    pub ny: usize,
    /// Linear sRGB per pixel.
    pub px: Vec<[f64; 3]>,
}

/// The figures of a traced scene at `value`.
pub fn design_point(value: f64, scene: &Scene, result: &RunResult, build_s: f64) -> DesignPoint {
    let s = crate::report::summarise(scene, result, Path::new(""));
    let lighting = s.colour.lighting.as_ref();
    let central = lighting.and_then(|l| l.central.as_ref());
    let zone = s.colour.central.as_ref();
    let finite = |v: f64| v.is_finite().then_some(v);
    DesignPoint {
        value,
        photons: result.tally.photons,
        seed: scene.run.seed,
        rgb: zone.map_or([f64::NAN; 3], |z| z.rgb_linear),
        d: zone.and_then(|z| finite(z.d)),
        d_std_error: zone.and_then(|z| finite(z.d_std_error)),
        xy: central.and_then(|c| c.xy),
        uv_prime: central.and_then(|c| c.uv_prime),
        cct_k: central.and_then(|c| c.cct_k),
        duv: central.and_then(|c| c.duv),
        total: lighting.and_then(|l| l.total.clone()),
        efficiency: lighting.and_then(|l| l.packaging_efficiency),
        build_s,
        trace_s: result.wall_s,
    }
}

/// The colour map of the scene's central zone, or `None` without a `[colour]` section.
pub fn map_image(scene: &Scene, result: &RunResult) -> Option<MapImage> {
    let zone = scene.colour.as_ref()?;
    let slot = &scene.layout.detectors[zone.detector];
    let (nx, ny, px) = crate::report::map_image::map_rgb(scene, &result.tally, slot);
    Some(MapImage { nx, ny, px })
}
