//! `NAME_polar.png` of a far field: on the left the polar intensity diagram (cd against the
//! vertical angle, 0 degrees = the LED axis, up): the ring average and the C0-C180 and
//! C90-C270 planes; on the right CCT and Delta u'v' from the mean over the vertical angles
//! of the beam, with the ENERGY STAR limit.

use super::far_field::FarField;
use crate::error::Error;
use crate::io::png::encode_rgb8;
use crate::report::font::{ensure_font, FAMILY};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (1240, 620);

/// A round step near `range / 4` (1, 2 or 5 times a power of ten).
fn nice_step(range: f64) -> f64 {
    let raw = range / 4.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// (x, y) of intensity `cd` at vertical angle `deg`, on the right (+1) or left (-1) side.
fn polar(cd: f64, deg: f64, side: f64) -> (f64, f64) {
    let t = deg.to_radians();
    (side * cd * t.sin(), cd * t.cos())
}

/// The curve of plane `k` (right) and its opposite `k2` (left), through the pole.
fn plane_curve(ff: &FarField, k: usize, k2: usize) -> Vec<(f64, f64)> {
    let v = &ff.vertical_angles_deg;
    let mut pts: Vec<(f64, f64)> = (0..v.len())
        .map(|j| polar(ff.candela[k][j], v[j], 1.0))
        .collect();
    pts.extend(
        (0..v.len())
            .rev()
            .map(|j| polar(ff.candela[k2][j], v[j], -1.0)),
    );
    pts.push(pts[0]);
    pts
}

fn draw_polar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ff: &FarField,
    name: &str,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let peak = ff.peak.candela.max(1e-300);
    let step = nice_step(peak);
    let r = (peak / step).ceil() * step;
    let lim = r * 1.12;
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{name}: luminous intensity (cd), 0° = LED axis"),
            (FAMILY, 20),
        )
        .margin(10)
        .build_cartesian_2d(-lim..lim, -lim..lim)
        .map_err(err)?;
    let grey = RGBColor(200, 200, 200);
    let mut level = step;
    while level <= r * 1.0001 {
        let circle: Vec<(f64, f64)> = (0..=180)
            .map(|i| polar(level, i as f64 * 2.0, 1.0))
            .collect();
        chart
            .draw_series(LineSeries::new(circle, grey))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                super::ies::significant(level, 3),
                (0.02 * r, level),
                (FAMILY, 13),
            )))
            .map_err(err)?;
        level += step;
    }
    for a in (0..360).step_by(30) {
        let (x, y) = polar(r, a as f64, 1.0);
        chart
            .draw_series(LineSeries::new(vec![(0.0, 0.0), (x, y)], grey))
            .map_err(err)?;
        let shown = if a <= 180 { a } else { 360 - a };
        let (tx, ty) = polar(r * 1.06, a as f64, 1.0);
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{shown}°"),
                (tx - 0.04 * r, ty + 0.02 * r),
                (FAMILY, 13),
            )))
            .map_err(err)?;
    }
    let m = ff.horizontal_angles_deg.len();
    let ring: Vec<f64> = ff.rings.iter().map(|r| r.candela).collect();
    let ring_ff = FarField {
        candela: vec![ring],
        ..ff.clone()
    };
    let mut curves = vec![(
        "ring average".to_string(),
        plane_curve(&ring_ff, 0, 0),
        RGBColor(0, 0, 0),
    )];
    if m >= 2 && m.is_multiple_of(2) {
        curves.push((
            "C0-C180".into(),
            plane_curve(ff, 0, m / 2),
            RGBColor(200, 40, 40),
        ));
        if m.is_multiple_of(4) {
            curves.push((
                "C90-C270".into(),
                plane_curve(ff, m / 4, 3 * m / 4),
                RGBColor(40, 80, 210),
            ));
        }
    }
    for (label, pts, col) in curves {
        chart
            .draw_series(LineSeries::new(pts, col.stroke_width(2)))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font((FAMILY, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// What the colour panel draws: CCT and (Delta u'v', its error) against the vertical angle
/// of the rings in the beam, the last vertical angle, the CCT span and the Delta u'v' top.
struct ColourSeries {
    cct: Vec<(f64, f64)>,
    du: Vec<(f64, f64, f64)>,
    x_hi: f64,
    c_range: (f64, f64),
    d_hi: f64,
}

fn colour_series(ff: &FarField) -> ColourSeries {
    let beam: Vec<_> = ff.rings.iter().filter(|r| r.in_beam).collect();
    let cct: Vec<(f64, f64)> = beam
        .iter()
        .filter_map(|r| Some((r.vertical_deg, r.cct_k?)))
        .collect();
    let du: Vec<(f64, f64, f64)> = beam
        .iter()
        .filter_map(|r| {
            Some((
                r.vertical_deg,
                r.delta_u_prime_v_prime?,
                r.delta_u_prime_v_prime_std_error.unwrap_or(0.0),
            ))
        })
        .collect();
    let x_hi = beam.iter().map(|r| r.vertical_deg).fold(10.0, f64::max);
    let (c_lo, c_hi) = cct
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (c_lo, c_hi) = if c_lo.is_finite() {
        let pad = ((c_hi - c_lo) * 0.1).max(50.0);
        (c_lo - pad, c_hi + pad)
    } else {
        (2000.0, 10000.0)
    };
    let d_hi = du
        .iter()
        .map(|p| p.1 + p.2)
        .fold(super::far_field::ENERGY_STAR_DELTA_UV, f64::max)
        * 1.15;
    ColourSeries {
        cct,
        du,
        x_hi,
        c_range: (c_lo, c_hi),
        d_hi,
    }
}

fn draw_colour<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ff: &FarField,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let ColourSeries {
        cct,
        du,
        x_hi,
        c_range: (c_lo, c_hi),
        d_hi,
    } = colour_series(ff);
    let mut chart = ChartBuilder::on(area)
        .caption(
            "Colour over angle (rings with I >= 10 % of the peak)",
            (FAMILY, 20),
        )
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..x_hi, c_lo..c_hi)
        .map_err(err)?
        .set_secondary_coord(0.0..x_hi, 0.0..d_hi);
    chart
        .configure_mesh()
        .x_desc("vertical angle from the LED axis (°)")
        .y_desc("CCT (K)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .configure_secondary_axes()
        .y_desc("Delta u'v' from the mean")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()
        .map_err(err)?;
    let orange = RGBColor(220, 120, 0);
    chart
        .draw_series(LineSeries::new(cct.clone(), orange.stroke_width(2)))
        .map_err(err)?
        .label("CCT (left)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], orange.stroke_width(2)));
    let blue = RGBColor(30, 60, 200);
    chart
        .draw_secondary_series(LineSeries::new(
            du.iter().map(|p| (p.0, p.1)),
            blue.stroke_width(2),
        ))
        .map_err(err)?
        .label("Delta u'v' ± 1 s.e. (right)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart
        .draw_secondary_series(
            du.iter()
                .map(|&(x, y, e)| PathElement::new(vec![(x, y - e), (x, y + e)], blue)),
        )
        .map_err(err)?;
    let lim = super::far_field::ENERGY_STAR_DELTA_UV;
    chart
        .draw_secondary_series(LineSeries::new(
            vec![(0.0, lim), (x_hi, lim)],
            RED.stroke_width(1),
        ))
        .map_err(err)?
        .label("ENERGY STAR limit 0.006 (right)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(1)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FAMILY, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// Write the polar figure of far field `name` as a PNG (atomically).
pub fn write_polar_png(ff: &FarField, name: &str, path: &Path) -> Result<(), Error> {
    ensure_font();
    let fail = |e: String| Error::runtime(format!("{}: cannot draw: {e}", path.display()));
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let (left, right) = root.split_horizontally(SIZE.1);
        draw_polar(&left, ff, name).map_err(fail)?;
        draw_colour(&right, ff).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    crate::io::write_atomic(path, &encode_rgb8(SIZE.0, SIZE.1, buf))
}
