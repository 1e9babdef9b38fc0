//! The spectral grid: from `[grid]` where given, else derived from where the sources'
//! spectra and the fluorescent emission carry power, rounded out to 5 nm. Its bins are
//! equal, or (`placement = "colour"`) placed where the spectra and the colour-matching
//! functions change fastest (docs/model.md, "A grid placed for colour").

use crate::colour::binning::{binning_error, weights_name, BinningError};
use crate::colour::{cmf_1nm, BinnedCmf};
use crate::config::{Config, GridConfig, GridPlacement};
use crate::scene::field::{fail, FieldError};
use crate::scene::source::Source;
use crate::scene::spectra::SpectralFn;
use crate::scene::yields::YieldInput;
use crate::spectrum::SpectralGrid;

const DEFAULT_BINS: usize = 64;
/// Samples of the placement density over the grid's span.
const DENSITY_SAMPLES: usize = 8192;
/// Share of the bins laid uniformly whatever the spectra, so that no region (where only a
/// coefficient varies, say) is left with a few wide bins. 0.35: the LED-like spectra of
/// the tests reach their best colour at 0.3-0.4 (docs/model.md, "A grid placed for colour").
const UNIFORM_SHARE: f64 = 0.35;

fn widen(range: &mut Option<(f64, f64)>, r: Option<(f64, f64)>) {
    if let Some((a, b)) = r {
        *range = Some(range.map_or((a, b), |(x, y)| (x.min(a), y.max(b))));
    }
}

/// Where the sources' spectra are significant (each paired with its source's name); a
/// constant spectrum needs the grid's bounds given.
pub fn source_range_nm(
    c: &Config,
    source_fns: &[(String, SpectralFn)],
) -> Result<Option<(f64, f64)>, FieldError> {
    let mut range: Option<(f64, f64)> = None;
    for (name, f) in source_fns {
        if f.is_zero() {
            return fail(
                format!("source.{name}.spectrum"),
                "is zero everywhere: a source must emit somewhere",
            );
        }
        if f.significant_range().is_none()
            && c.grid
                .as_ref()
                .is_none_or(|g| g.lo_nm.is_none() || g.hi_nm.is_none())
        {
            return fail(
                format!("source.{name}.spectrum"),
                "a constant spectrum has no range: set grid.lo_nm and grid.hi_nm",
            );
        }
        widen(&mut range, f.significant_range());
    }
    Ok(range)
}

/// The wavelength range the grid must cover: the sources' and the fluorescent emission.
pub fn light_range_nm(
    source_range: Option<(f64, f64)>,
    yields: &[Option<YieldInput>],
) -> Option<(f64, f64)> {
    let mut range = source_range;
    for y in yields.iter().flatten() {
        // emission cannot reach below the shortest exciting light (Stokes)
        let r = y.emission_range_nm();
        widen(
            &mut range,
            r.map(|(a, b)| (a.max(source_range.map_or(a, |s| s.0)), b)),
        );
    }
    range
}

/// The grid of `[grid]`, its unset fields filled from `range` (380-780 nm without one);
/// `shapes` (the sources' spectra and the fluorescent emission) place a colour grid's bins.
pub fn grid(
    g: Option<&GridConfig>,
    range: Option<(f64, f64)>,
    shapes: &[SpectralFn],
) -> Result<SpectralGrid, FieldError> {
    let (mut lo, mut hi) = range
        .map(|(a, b)| ((a / 5.0).floor() * 5.0, (b / 5.0).ceil() * 5.0))
        .unwrap_or((380.0, 780.0));
    lo = lo.max(1.0);
    let mut bins = DEFAULT_BINS;
    if let Some(g) = g {
        lo = g.lo_nm.unwrap_or(lo);
        hi = g.hi_nm.unwrap_or(hi);
        bins = g.bins.unwrap_or(bins);
    }
    let uniform = SpectralGrid::new(lo, hi, bins).map_err(FieldError::at("grid"))?;
    match g.map_or(GridPlacement::Uniform, |g| g.placement) {
        GridPlacement::Uniform => Ok(uniform),
        GridPlacement::Colour => SpectralGrid::from_edges(colour_edges(lo, hi, bins, shapes))
            .map_err(FieldError::at("grid.placement")),
    }
}

/// CIE 1931 x-bar + y-bar + z-bar slopes' magnitudes at `nm` (per nm; zero outside the table).
fn cmf_slope(nm: f64) -> f64 {
    let t = cmf_1nm();
    let i = (nm - t[0].0).floor();
    if i < 0.0 || i as usize + 1 >= t.len() {
        return 0.0;
    }
    let (a, b) = (t[i as usize].1, t[i as usize + 1].1);
    (0..3).map(|c| (b[c] - a[c]).abs()).sum()
}

/// The in-bin shape of the scene's emitted light: the sum of `shapes`, each scaled to unit
/// area over `[lo, hi]` (trapezoid rule, `DENSITY_SAMPLES` steps; a shape with no area there
/// is left out).
pub fn emitted_shape(shapes: &[SpectralFn], lo: f64, hi: f64) -> impl Fn(f64) -> f64 + '_ {
    let h = (hi - lo) / DENSITY_SAMPLES as f64;
    let scales: Vec<f64> = shapes
        .iter()
        .map(|f| {
            let v: Vec<f64> = (0..=DENSITY_SAMPLES)
                .map(|i| f.value_at(lo + i as f64 * h))
                .collect();
            let area = h * (v.iter().sum::<f64>() - 0.5 * (v[0] + v[DENSITY_SAMPLES]));
            if area > 0.0 {
                1.0 / area
            } else {
                0.0
            }
        })
        .collect();
    move |w| {
        shapes
            .iter()
            .zip(&scales)
            .map(|(f, k)| k * f.value_at(w))
            .sum()
    }
}

/// The colour weights of `grid`'s bins: bin means of the colour-matching functions on a
/// uniform grid; on a grid placed for colour, their means against the emitted in-bin shape
/// (docs/model.md, "A grid placed for colour"). Also says whether they are shaped.
pub fn colour_weights(
    g: Option<&GridConfig>,
    grid: &SpectralGrid,
    shapes: &[SpectralFn],
) -> (BinnedCmf, bool) {
    let edges = grid.edges_nm();
    match g.map_or(GridPlacement::Uniform, |g| g.placement) {
        GridPlacement::Uniform => (BinnedCmf::new(&edges), false),
        GridPlacement::Colour => (
            BinnedCmf::weighted(&edges, emitted_shape(shapes, grid.lo_nm, grid.hi_nm)),
            true,
        ),
    }
}

/// Edges of `bins` bins from `lo` to `hi`, of equal area under a density of bins made of a
/// uniform share and (|dS/dlambda| sum_c |dc/dlambda|)^(1/3): a bin of width w whose
/// spectrum S and colour-matching function c are locally linear has a colour error
/// w^3 S' c' / 12, and equal shares of that error total least with bins so spread.
pub fn colour_edges(lo: f64, hi: f64, bins: usize, shapes: &[SpectralFn]) -> Vec<f64> {
    let n = DENSITY_SAMPLES;
    let h = (hi - lo) / n as f64;
    let x: Vec<f64> = (0..=n).map(|i| lo + i as f64 * h).collect();
    let shape = emitted_shape(shapes, lo, hi);
    let s: Vec<f64> = x.iter().map(|&w| shape(w)).collect();
    let g: Vec<f64> = (0..=n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n));
            let ds = (s[b] - s[a]).abs() / (x[b] - x[a]);
            (ds * cmf_slope(x[i])).cbrt()
        })
        .collect();
    let area = h * (g.iter().sum::<f64>() - 0.5 * (g[0] + g[n]));
    let span = hi - lo;
    let density = |v: f64| {
        let shaped = if area > 0.0 { v / area } else { 1.0 / span };
        UNIFORM_SHARE / span + (1.0 - UNIFORM_SHARE) * shaped
    };
    let mut cum = vec![0.0; n + 1];
    for i in 1..=n {
        cum[i] = cum[i - 1] + 0.5 * (density(g[i - 1]) + density(g[i])) * h;
    }
    let mut edges = vec![lo];
    let mut i = 0;
    for k in 1..bins {
        let target = cum[n] * k as f64 / bins as f64;
        while cum[i + 1] < target {
            i += 1;
        }
        edges.push(x[i] + h * (target - cum[i]) / (cum[i + 1] - cum[i]));
    }
    edges.push(hi);
    edges
}

/// Width of the bins of the fine grid the binning error is measured against, nm: its own
/// error is (0.2 / 3.75)^3 ~ 1.5e-4 of that of 3.75 nm bins (the narrow-red test's uniform).
pub const FINE_BIN_NM: f64 = 0.2;
/// The most bins of that fine grid (a grid spanning more than 4000 nm gets wider ones).
const MAX_FINE_BINS: usize = 20_000;

/// The colour binning error of the sources' light: xy and CCT of their summed spectrum on
/// `grid` with its colour weights `cmf` (`shaped`: emitted-shape weights) against the same
/// on bins of [`FINE_BIN_NM`] spanning it.
pub fn source_binning(
    grid: &SpectralGrid,
    cmf: &BinnedCmf,
    shaped: bool,
    source_fns: &[(String, SpectralFn)],
    sources: &[Source],
) -> Option<BinningError> {
    let span = grid.hi_nm - grid.lo_nm;
    let fine = SpectralGrid {
        lo_nm: grid.lo_nm,
        hi_nm: grid.hi_nm,
        bins: ((span / FINE_BIN_NM).ceil() as usize).clamp(1, MAX_FINE_BINS),
        edges: None,
    };
    let mut power = vec![0.0; grid.bins];
    let mut fine_power = vec![0.0; fine.bins];
    for s in sources {
        let (_, f) = source_fns.iter().find(|(n, _)| *n == s.name)?;
        let on_grid: f64 = f.bin_power(grid).iter().sum();
        for (p, q) in power.iter_mut().zip(&s.spectrum) {
            *p += s.power_w * q;
        }
        for (p, q) in fine_power.iter_mut().zip(f.bin_power(&fine)) {
            *p += s.power_w * q / on_grid;
        }
    }
    binning_error(
        cmf,
        weights_name(shaped),
        &grid.edges_nm(),
        &power,
        &fine.edges_nm(),
        &fine_power,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Tabulated;

    /// Gaussian bands (peak nm, FWHM nm, weight) tabulated every 0.05 nm, 300-900 nm.
    fn bands(b: &[(f64, f64, f64)]) -> SpectralFn {
        filtered(b, 0.0)
    }

    /// `bands(b)` through a filter of optical depth `depth` * a Gaussian of 40 nm FWHM at
    /// 450 nm: light that a phosphor-like absorption band has reshaped across the die's bins.
    fn filtered(b: &[(f64, f64, f64)], depth: f64) -> SpectralFn {
        let g = |w: f64, p: f64, f: f64| {
            let s = f / (8.0 * std::f64::consts::LN_2).sqrt();
            (-0.5 * ((w - p) / s).powi(2)).exp()
        };
        let nm: Vec<f64> = (0..=12_000).map(|i| 300.0 + 0.05 * i as f64).collect();
        let v = nm
            .iter()
            .map(|&w| {
                let t = (-depth * g(w, 450.0, 40.0)).exp();
                t * b.iter().map(|&(p, f, k)| k * g(w, p, f)).sum::<f64>()
            })
            .collect();
        SpectralFn::Table(Tabulated::new(nm, v).unwrap())
    }

    /// The binning error of a bare source with spectrum `f` on a derived 64-bin grid.
    fn error_of(f: &SpectralFn, placement: GridPlacement) -> BinningError {
        let cfg = GridConfig {
            lo_nm: None,
            hi_nm: None,
            bins: Some(64),
            placement,
        };
        let shapes = std::slice::from_ref(f);
        let g = grid(Some(&cfg), f.significant_range(), shapes).unwrap();
        let (cmf, shaped) = colour_weights(Some(&cfg), &g, shapes);
        let p = f.bin_power(&g);
        let total: f64 = p.iter().sum();
        let source = Source {
            name: "s".into(),
            shape: crate::scene::source::SourceShape::Point {
                origin: glam::DVec3::ZERO,
            },
            power_w: 2.0,
            spectrum: p.iter().map(|v| v / total).collect(),
            spectrum_cdf: vec![],
            region: 0,
        };
        source_binning(&g, &cmf, shaped, &[("s".into(), f.clone())], &[source]).unwrap()
    }

    fn show(label: &str, e: &BinningError) {
        println!(
            "{label}: dxy {:+.1e} {:+.1e} dCCT {:+.3} K; bin means dxy {:+.1e} {:+.1e} dCCT {:+.2} K",
            e.dxy[0],
            e.dxy[1],
            e.dcct_k.unwrap(),
            e.bin_mean_dxy[0],
            e.bin_mean_dxy[1],
            e.bin_mean_dcct_k.unwrap()
        );
    }

    /// Narrow dies (FWHM 18-22 nm at 445-455 nm) under broad phosphors, and a 12 nm FWHM
    /// red line at 631 nm (a KSF-like red) beside a die and a green band.
    const LEDS: [&[(f64, f64, f64)]; 5] = [
        &[(455.0, 20.0, 1.0), (565.0, 110.0, 0.75)],
        &[
            (450.0, 18.0, 1.0),
            (545.0, 100.0, 0.45),
            (630.0, 80.0, 0.35),
        ],
        &[(445.0, 22.0, 1.0), (590.0, 130.0, 0.9)],
        &[(455.0, 20.0, 1.0), (560.0, 115.0, 0.6)],
        &[(455.0, 20.0, 0.5), (535.0, 60.0, 0.3), (631.0, 12.0, 0.9)],
    ];

    #[test]
    fn colour_grid_meets_1e_4_in_xy_and_2_k_at_64_bins() {
        for b in LEDS {
            let f = bands(b);
            let (u, c) = (
                error_of(&f, GridPlacement::Uniform),
                error_of(&f, GridPlacement::Colour),
            );
            show(&format!("{b:?} uniform"), &u);
            show(&format!("{b:?} colour"), &c);
            assert_eq!(
                (u.cmf_weights, c.cmf_weights),
                ("bin_mean", "emitted_shape")
            );
            assert_eq!((u.dxy, u.dcct_k), (u.bin_mean_dxy, u.bin_mean_dcct_k));
            // emitted-shape weights leave the two quadratures' error (0.025 nm steps against
            // 0.2 nm bins of the reference): below 1e-6 in xy and 0.05 K
            assert!(c.dxy.iter().all(|d| d.abs() < 1e-6), "{c:?}");
            assert!(c.dcct_k.unwrap().abs() < 0.05, "{c:?}");
            // the placed edges alone (bin means) still beat uniform bins in y
            assert!(c.bin_mean_dxy[1].abs() < u.dxy[1].abs(), "{u:?} {c:?}");
        }
    }

    #[test]
    fn placed_edges_alone_leave_the_red_line_beyond_2_k() {
        // with bin-mean weights, i.e. whatever the in-bin shape: the broad-phosphor LEDs are
        // within 1e-4 in xy (their CCT within 0.31 K but for 445/590 nm, 2.0 K); the 12 nm
        // red line is improved on uniform bins (8.7 K) but stays beyond 2 K (5.8 K)
        for b in &LEDS[..4] {
            let c = error_of(&bands(b), GridPlacement::Colour);
            assert!(c.bin_mean_dxy.iter().all(|d| d.abs() < 1e-4), "{c:?}");
        }
        let f = bands(LEDS[4]);
        let (u, c) = (
            error_of(&f, GridPlacement::Uniform),
            error_of(&f, GridPlacement::Colour),
        );
        let (du, dc) = (u.bin_mean_dcct_k.unwrap(), c.bin_mean_dcct_k.unwrap());
        assert!(dc.abs() < du.abs() && dc.abs() > 2.0, "{u:?} {c:?}");
    }

    #[test]
    fn emitted_shape_weights_hold_after_a_filter_reshapes_the_die() {
        // weights from the emitted spectra, light through a filter of depth 2 at 450 nm (its
        // transmission falls from 0.6 to 0.14 across the die's 20 nm): no longer exact, but
        // within 1e-4 and 2 K, where bin means miss 2 K for the red line
        let cfg = GridConfig {
            lo_nm: None,
            hi_nm: None,
            bins: Some(64),
            placement: GridPlacement::Colour,
        };
        for b in LEDS {
            let (f, seen) = (bands(b), filtered(b, 2.0));
            let shapes = std::slice::from_ref(&f);
            let g = grid(Some(&cfg), f.significant_range(), shapes).unwrap();
            let (cmf, _) = colour_weights(Some(&cfg), &g, shapes);
            let fine = SpectralGrid {
                bins: ((g.hi_nm - g.lo_nm) / FINE_BIN_NM).ceil() as usize,
                edges: None,
                ..g.clone()
            };
            let e = binning_error(
                &cmf,
                "emitted_shape",
                &g.edges_nm(),
                &seen.bin_power(&g),
                &fine.edges_nm(),
                &seen.bin_power(&fine),
            )
            .unwrap();
            show(&format!("{b:?} filtered"), &e);
            assert!(e.dxy.iter().all(|d| d.abs() < 1e-4), "{e:?}");
            assert!(e.dcct_k.unwrap().abs() < 2.0, "{e:?}");
            if b == LEDS[4] {
                assert!(e.bin_mean_dcct_k.unwrap().abs() > 2.0, "{e:?}");
            }
        }
    }

    #[test]
    fn colour_edges_span_the_grid_and_narrow_at_the_die() {
        let f = bands(&[(455.0, 20.0, 1.0), (565.0, 110.0, 0.75)]);
        let e = colour_edges(400.0, 780.0, 64, std::slice::from_ref(&f));
        assert_eq!((e.len(), e[0], e[64]), (65, 400.0, 780.0));
        assert!(e.windows(2).all(|w| w[1] > w[0]));
        let width_at = |nm: f64| {
            let k = e.partition_point(|&x| x <= nm) - 1;
            e[k + 1] - e[k]
        };
        // the die's flanks (445, 465 nm) get bins narrower than the uniform 5.9 nm; the
        // share laid uniformly keeps every bin below 1 / UNIFORM_SHARE times that
        assert!(width_at(445.0) < 5.9 && width_at(465.0) < 5.9, "{e:?}");
        let widest = e.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        assert!(widest <= 380.0 / 64.0 / UNIFORM_SHARE + 1e-9, "{widest}");
        // no spectra: a uniform grid
        let u = colour_edges(400.0, 500.0, 4, &[]);
        assert!(
            u.iter()
                .zip([400.0, 425.0, 450.0, 475.0, 500.0])
                .all(|(a, b)| (a - b).abs() < 1e-9),
            "{u:?}"
        );
    }
}
