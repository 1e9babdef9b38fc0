//! `speed_accuracy.png` / `.svg`: error against wall time, log-log, one line per method, in
//! three panels (central-zone xy, d, relative total flux). Lines falling as t^-1/2 are
//! noise-limited; a line that flattens has met its method's systematic error.

use super::Cell;
use crate::config::Estimator;
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (1650, 600);
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// What a panel plots of a cell.
type Quantity = (&'static str, fn(&Cell) -> f64);

const PANELS: [Quantity; 3] = [
    ("central zone |xy - xy_ref|", |c| c.errors.xy),
    ("central zone |d - d_ref|", |c| c.errors.d),
    ("total flux |F - F_ref| / F_ref", |c| c.errors.flux_rel),
];

fn bounds(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(x), b.max(x)));
    if !(lo.is_finite() && hi > 0.0) {
        return (1e-6, 1.0);
    }
    (lo / 1.5, hi * 1.5)
}

/// Floor for errors of exactly zero on a log axis.
const FLOOR: f64 = 1e-7;

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cells: &[Cell],
    methods: &[String],
    (title, q): Quantity,
    legend: bool,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (t0, t1) = bounds(cells.iter().map(|c| c.figures.wall_s));
    let (e0, e1) = bounds(cells.iter().map(|c| q(c).max(FLOOR)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 20))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("wall time (s)")
        .y_desc("error against the reference")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .x_labels(6)
        .y_labels(6)
        .max_light_lines(2)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .x_label_formatter(&|v| format!("{v:.2}"))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(err)?;
    for (i, m) in methods.iter().enumerate() {
        let mut pts: Vec<(f64, f64, bool)> = cells
            .iter()
            .filter(|c| &c.method == m)
            .map(|c| {
                (
                    c.figures.wall_s,
                    q(c).max(FLOOR),
                    c.estimator == Estimator::Monochromatic,
                )
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mono = pts.first().is_some_and(|p| p.2);
        let col = PALETTE[i % PALETTE.len()];
        let width = if i >= PALETTE.len() { 1 } else { 2 };
        let line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
        let s = chart
            .draw_series(LineSeries::new(line.clone(), col.stroke_width(width)))
            .map_err(err)?;
        if legend {
            s.label(m.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
            });
        }
        if mono {
            chart
                .draw_series(
                    line.iter()
                        .map(|&p| TriangleMarker::new(p, 5, col.filled()).into_dyn()),
                )
                .map_err(err)?;
        } else {
            chart
                .draw_series(
                    line.iter()
                        .map(|&p| Circle::new(p, 4, col.filled()).into_dyn()),
                )
                .map_err(err)?;
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    cells: &[Cell],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FAMILY, 22)).map_err(err)?;
    let mut methods: Vec<String> = Vec::new();
    for c in cells {
        if !methods.contains(&c.method) {
            methods.push(c.method.clone());
        }
    }
    let areas = root.split_evenly((1, 3));
    for (i, (a, p)) in areas.iter().zip(PANELS).enumerate() {
        panel(a, cells, &methods, p, i == 2)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Write the chart as `png` and `svg`.
pub fn write_chart(title: &str, cells: &[Cell], png: &Path, svg: &Path) -> Result<(), Error> {
    ensure_font();
    let fail = |p: &Path, e: String| Error::runtime(format!("{}: cannot draw: {e}", p.display()));
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        draw(root, title, cells).map_err(|e| fail(png, e))?;
    }
    crate::io::write_atomic(png, &encode_rgb8(SIZE.0, SIZE.1, buf))?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        draw(root, title, cells).map_err(|e| fail(svg, e))?;
    }
    crate::io::write_atomic(svg, text.as_bytes())
}
