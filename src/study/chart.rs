//! `speed_accuracy.png` / `.svg`: root-mean-square error over the seeds against mean wall
//! time, log-log, one panel per figure of the scene (the LED: central-zone xy, d, relative
//! total flux; a slab: Rd, Tt and their colour), three to a row. One colour per
//! spectral method, one line style per phase model, one marker per bin count, so the legend
//! (outside the panels) stays short however many methods there are. A grey dashed guide
//! falls as t^-1/2, the noise-limited slope; a method's systematic error, where it is
//! significant, is drawn as a thin horizontal line in its colour: its bias floor.

use super::figure::FigureSpec;
use super::spread::Rung;
use super::{spectral_axis, MethodSummary, Phase};
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One panel's size, and the title band above the panels.
const PANEL: (u32, u32) = (550, 560);
const TITLE_H: u32 = 60;
/// Width of the legend column at the right.
const LEGEND_W: u32 = 250;
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];
const GREY: RGBColor = RGBColor(120, 120, 120);

/// What a panel plots: figure `index` of `spec`, a rung's RMS error and a method's bias
/// floor (the Euclidean length of its biased components, if any is significant).
struct Quantity<'a> {
    spec: &'a FigureSpec,
    index: usize,
}

impl Quantity<'_> {
    fn title(&self) -> String {
        let (k, rel) = (&self.spec.key, self.spec.relative());
        let what = if rel {
            format!("|{k} - {k}_ref| / {k}_ref")
        } else {
            format!("|{k} - {k}_ref|")
        };
        format!("{}: RMS {what}", self.spec.title)
    }

    fn rms(&self, r: &Rung) -> f64 {
        r.rms[self.index]
    }

    fn bias(&self, m: &MethodSummary) -> Option<f64> {
        let b = &m.bias[self.index];
        (!m.unbiased_in(self.index))
            .then(|| b.iter().map(|b| b.value * b.value).sum::<f64>().sqrt())
    }
}

/// Panels per row and rows for `n` figures: three to a row, four as two by two.
fn grid(n: usize) -> (usize, usize) {
    let cols = if n == 4 { 2 } else { n.clamp(1, 3) };
    (cols, n.max(1).div_ceil(cols))
}

/// The chart's size in pixels for `n` figures.
fn size(n: usize) -> (u32, u32) {
    let (cols, rows) = grid(n);
    (
        cols as u32 * PANEL.0 + LEGEND_W,
        rows as u32 * PANEL.1 + TITLE_H,
    )
}

/// Floor for errors of exactly zero on a log axis.
const FLOOR: f64 = 1e-7;

fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    if !(lo.is_finite() && hi > 0.0) {
        return (1e-6, 1.0);
    }
    (lo / 1.5, hi * 1.5)
}

/// `v` where its leading digit is 1, 2 or 5 (the ticks that keep a log axis readable; the
/// others keep their grid line and lose their label), else `None`.
fn one_two_five(v: f64) -> Option<f64> {
    let m = v / 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .any(|d| (m - d).abs() < 1e-6 * d)
        .then_some(v)
}

/// A tick label in seconds with its first significant digit (0.004, 0.02, 0.5, 3.0).
fn seconds(v: f64) -> String {
    let digits = if v > 0.0 && v < 1.0 {
        (-v.log10()).ceil() as usize
    } else {
        1
    };
    format!("{v:.digits$}")
}

/// How every series is told apart: colour by spectral method, dash by phase, marker by bins.
struct Style {
    spectral: Vec<&'static str>,
    bins: Vec<usize>,
}

impl Style {
    fn new(rungs: &[Rung]) -> Self {
        let mut bins: Vec<usize> = rungs.iter().map(|r| r.bins).collect();
        bins.sort_unstable();
        bins.dedup();
        Style {
            spectral: spectral_axis().iter().map(|s| s.label).collect(),
            bins,
        }
    }

    fn colour(&self, spectral: &str) -> RGBColor {
        let i = self
            .spectral
            .iter()
            .position(|s| *s == spectral)
            .unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    }

    fn marker(&self, bins: usize) -> usize {
        self.bins.iter().position(|b| *b == bins).unwrap_or(0)
    }
}

/// Dash and gap in pixels of a phase model's line (0: solid).
fn dash(phase: Phase) -> (u32, u32) {
    match phase {
        Phase::MieTable | Phase::Config => (0, 0),
        Phase::MieHg => (10, 6),
    }
}

/// The markers of one series, by kind (a bin count's index).
fn markers<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    pts: &[(f64, f64)],
    kind: usize,
    col: RGBColor,
) -> Result<(), String> {
    let (f, line) = (col.filled(), col.stroke_width(2));
    let at = |p: &(f64, f64)| EmptyElement::at(*p);
    let r = match kind % 4 {
        0 => chart
            .draw_series(pts.iter().map(|p| at(p) + Circle::new((0, 0), 5, f)))
            .map(|_| ()),
        1 => chart
            .draw_series(
                pts.iter()
                    .map(|p| at(p) + TriangleMarker::new((0, 0), 6, f)),
            )
            .map(|_| ()),
        2 => chart
            .draw_series(
                pts.iter()
                    .map(|p| at(p) + Rectangle::new([(-4, -4), (4, 4)], f)),
            )
            .map(|_| ()),
        _ => chart
            .draw_series(pts.iter().map(|p| at(p) + Cross::new((0, 0), 5, line)))
            .map(|_| ()),
    };
    r.map_err(|e| e.to_string())
}

/// A polyline, dashed where `d` says.
fn polyline<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    pts: Vec<(f64, f64)>,
    style: ShapeStyle,
    (size, gap): (u32, u32),
) -> Result<(), String> {
    let r = if size == 0 {
        chart.draw_series(LineSeries::new(pts, style)).map(|_| ())
    } else {
        chart
            .draw_series(DashedLineSeries::new(pts, size, gap, style))
            .map(|_| ())
    };
    r.map_err(|e| e.to_string())
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rungs: &[Rung],
    methods: &[MethodSummary],
    style: &Style,
    q: &Quantity,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (t0, t1) = bounds(rungs.iter().map(|r| r.wall_s));
    let biases: Vec<f64> = methods.iter().filter_map(|m| q.bias(m)).collect();
    let errs = rungs.iter().map(|r| q.rms(r).max(FLOOR));
    let (e0, e1) = bounds(errs.chain(biases.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(q.title(), (FAMILY, 17))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("mean wall time of one run (s)")
        .y_desc("RMS error over the seeds")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .x_labels(12)
        .y_labels(12)
        .max_light_lines(2)
        .y_label_formatter(&|v| one_two_five(*v).map_or(String::new(), |_| format!("{v:.0e}")))
        .x_label_formatter(&|v| one_two_five(*v).map_or(String::new(), seconds))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(err)?;
    // the t^-1/2 guide through the geometric mean of err * sqrt(t) over the cheapest rungs
    let first = rungs.iter().map(|r| r.photons).min().unwrap_or(0);
    let k: Vec<f64> = (rungs.iter().filter(|r| r.photons == first))
        .map(|r| (q.rms(r) * r.wall_s.sqrt()).ln())
        .filter(|x| x.is_finite())
        .collect();
    if !k.is_empty() {
        let k = (k.iter().sum::<f64>() / k.len() as f64).exp();
        let guide = (0..=20)
            .map(|i| t0 * (t1 / t0).powf(i as f64 / 20.0))
            .map(|t| (t, (k / t.sqrt()).clamp(e0, e1)))
            .collect();
        polyline(&mut chart, guide, GREY.stroke_width(2), (6, 6))?;
    }
    for m in methods {
        let col = style.colour(&m.spectral);
        let mut pts: Vec<(f64, f64)> = (rungs.iter().filter(|r| r.method == m.method))
            .map(|r| (r.wall_s, q.rms(r).max(FLOOR)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        polyline(&mut chart, pts.clone(), col.stroke_width(2), dash(m.phase))?;
        markers(&mut chart, &pts, style.marker(m.bins), col)?;
        if let Some(b) = q.bias(m) {
            let floor = vec![(t0, b), (t1, b)];
            polyline(
                &mut chart,
                floor,
                col.mix(0.6).stroke_width(1),
                dash(m.phase),
            )?;
        }
    }
    Ok(())
}

/// The legend column: colours, line styles, markers, guide and bias floor.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &Style,
    phases: &[Phase],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let font = (FAMILY, 15).into_font();
    let mut y = 60;
    let text = |s: String, x: i32, y: i32| {
        area.draw(&Text::new(s, (x, y - 8), font.clone()))
            .map_err(err)
    };
    text("colour: spectral method".into(), 10, y)?;
    for s in &style.spectral {
        y += 22;
        let c = style.colour(s);
        area.draw(&PathElement::new(vec![(20, y), (50, y)], c.stroke_width(3)))
            .map_err(err)?;
        text((*s).into(), 60, y)?;
    }
    y += 34;
    text("line: phase model".into(), 10, y)?;
    for &p in phases {
        y += 22;
        let (size, _) = dash(p);
        let line = if size == 0 { "solid" } else { "dashed" };
        text(format!("{line}: {}", p.label()), 20, y)?;
    }
    y += 34;
    text("marker: spectral bins".into(), 10, y)?;
    for (i, b) in style.bins.iter().enumerate() {
        y += 22;
        let (f, at) = (BLACK.filled(), EmptyElement::at((35, y)));
        match i % 4 {
            0 => area.draw(&(at + Circle::new((0, 0), 5, f))),
            1 => area.draw(&(at + TriangleMarker::new((0, 0), 6, f))),
            2 => area.draw(&(at + Rectangle::new([(-4, -4), (4, 4)], f))),
            _ => area.draw(&(at + Cross::new((0, 0), 5, BLACK.stroke_width(2)))),
        }
        .map_err(err)?;
        text(format!("{b} bins"), 60, y)?;
    }
    y += 34;
    area.draw(&PathElement::new(
        vec![(20, y), (50, y)],
        GREY.stroke_width(2),
    ))
    .map_err(err)?;
    text("t^-1/2 (noise only)".into(), 60, y)?;
    y += 22;
    area.draw(&PathElement::new(
        vec![(20, y), (50, y)],
        BLACK.stroke_width(1),
    ))
    .map_err(err)?;
    text("bias floor (|z| > 3)".into(), 60, y)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    specs: &[FigureSpec],
    rungs: &[Rung],
    methods: &[MethodSummary],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FAMILY, 22)).map_err(err)?;
    let style = Style::new(rungs);
    let mut phases: Vec<Phase> = methods.iter().map(|m| m.phase).collect();
    phases.dedup();
    let (cols, rows) = grid(specs.len());
    let (plots, side) = root.split_horizontally(cols as u32 * PANEL.0);
    let areas = plots.split_evenly((rows, cols));
    for (index, (a, spec)) in areas.iter().zip(specs).enumerate() {
        panel(a, rungs, methods, &style, &Quantity { spec, index })?;
    }
    legend(&side, &style, &phases)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Write the chart as `png` and `svg`.
pub fn write_chart(
    title: &str,
    specs: &[FigureSpec],
    rungs: &[Rung],
    methods: &[MethodSummary],
    png: &Path,
    svg: &Path,
) -> Result<(), Error> {
    ensure_font();
    let fail = |p: &Path, e: String| Error::runtime(format!("{}: cannot draw: {e}", p.display()));
    let size = size(specs.len());
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        draw(root, title, specs, rungs, methods).map_err(|e| fail(png, e))?;
    }
    crate::io::write_atomic(png, &encode_rgb8(size.0, size.1, buf))?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        draw(root, title, specs, rungs, methods).map_err(|e| fail(svg, e))?;
    }
    crate::io::write_atomic(svg, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_go_three_to_a_row_and_four_two_by_two() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(2), (2, 1));
        assert_eq!(grid(3), (3, 1));
        assert_eq!(grid(4), (2, 2));
        assert_eq!(grid(5), (3, 2));
        assert_eq!(size(3), (3 * PANEL.0 + LEGEND_W, PANEL.1 + TITLE_H));
        assert_eq!(seconds(0.0043), "0.004");
        assert_eq!(seconds(0.02), "0.02");
        assert_eq!(seconds(0.5), "0.5");
        assert_eq!(seconds(3.0), "3.0");
        assert_eq!(one_two_five(0.05), Some(0.05));
        assert_eq!(one_two_five(2e-3), Some(2e-3));
        assert_eq!(one_two_five(7.0), None);
        assert_eq!(one_two_five(0.3), None);
    }
}
