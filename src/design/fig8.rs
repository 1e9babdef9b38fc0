//! fig8 (the paper's Fig. 8): linear R, G, B of the central zone (left axis) and the
//! deviation from white d (eq. 7, right axis, with error bars of one jackknife standard
//! error) against the swept value, as PNG and SVG. R, G, B are the linear sRGB of the zone's
//! mean luminous exitance, so that 0.2126 R + 0.7152 G + 0.0722 B (the matrix's Y row) is
//! that exitance in lm/mm^2: the left axis's "lm/mm² scale".

use super::DesignPoint;
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (900, 560);

fn range_of(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12);
    (lo.min(0.0), hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    key: &str,
    points: &[DesignPoint],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let xs = range_of(points.iter().map(|p| p.value));
    let (x_lo, x_hi) = (
        xs.0.min(points[0].value),
        points.iter().map(|p| p.value).fold(f64::MIN, f64::max),
    );
    let x_range = x_lo..x_hi;
    let (_, rgb_hi) = range_of(points.iter().flat_map(|p| p.rgb));
    let rgb_lo = points
        .iter()
        .flat_map(|p| p.rgb)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min);
    let (_, d_hi) = range_of(
        points
            .iter()
            .filter_map(|p| Some(p.d? + p.d_std_error.filter(|e| e.is_finite()).unwrap_or(0.0))),
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Central zone: linear R, G, B and deviation from white d",
            (FAMILY, 22),
        )
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .right_y_label_area_size(60)
        .build_cartesian_2d(x_range.clone(), rgb_lo..rgb_hi)
        .map_err(err)?
        .set_secondary_coord(x_range, 0.0..d_hi);
    chart
        .configure_mesh()
        .x_desc(key)
        .y_desc("linear sRGB of the mean exitance (Y in lm/mm²)")
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .configure_secondary_axes()
        .y_desc("d (eq. 7) ± 1 s.e.")
        .label_style((FAMILY, 15))
        .axis_desc_style((FAMILY, 17))
        .draw()
        .map_err(err)?;
    const COLOURS: [(&str, RGBColor); 3] = [
        ("R", RGBColor(210, 30, 30)),
        ("G", RGBColor(30, 150, 40)),
        ("B", RGBColor(30, 60, 210)),
    ];
    for (c, &(name, col)) in COLOURS.iter().enumerate() {
        let line: Vec<(f64, f64)> = points.iter().map(|p| (p.value, p.rgb[c])).collect();
        chart
            .draw_series(LineSeries::new(line.clone(), col.stroke_width(2)))
            .map_err(err)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        chart
            .draw_series(line.iter().map(|&p| Circle::new(p, 3, col.filled())))
            .map_err(err)?;
    }
    let d: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.d.map(|d| (p.value, d)))
        .collect();
    chart
        .draw_secondary_series(LineSeries::new(d.clone(), BLACK.stroke_width(2)))
        .map_err(err)?
        .label("d (right axis)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    chart
        .draw_secondary_series(d.iter().map(|&p| TriangleMarker::new(p, 5, BLACK.filled())))
        .map_err(err)?;
    // error bars: d +- one standard error, with short caps
    let cap = 0.006 * (x_hi - x_lo);
    for p in points {
        let (Some(d), Some(se)) = (p.d, p.d_std_error.filter(|e| e.is_finite())) else {
            continue;
        };
        let (x, lo, hi) = (p.value, d - se, d + se);
        for seg in [
            vec![(x, lo), (x, hi)],
            vec![(x - cap, lo), (x + cap, lo)],
            vec![(x - cap, hi), (x + cap, hi)],
        ] {
            chart
                .draw_secondary_series(std::iter::once(PathElement::new(seg, BLACK)))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperMiddle)
        .label_font((FAMILY, 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Write fig8 as `png` and `svg`.
pub fn write_fig8(key: &str, points: &[DesignPoint], png: &Path, svg: &Path) -> Result<(), Error> {
    ensure_font();
    let fail = |p: &Path, e: String| Error::runtime(format!("{}: cannot draw: {e}", p.display()));
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        draw(root, key, points).map_err(|e| fail(png, e))?;
    }
    crate::io::write_atomic(png, &encode_rgb8(SIZE.0, SIZE.1, buf))?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        draw(root, key, points).map_err(|e| fail(svg, e))?;
    }
    crate::io::write_atomic(svg, text.as_bytes())
}
