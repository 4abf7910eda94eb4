//! SVG figures (plotters, no fonts needed): time histories, spectra with marked lines, grouped
//! bars and polar histograms.

use plotters::prelude::*;
use std::path::Path;

/// A named curve.
pub struct Curve<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("figure {path}: {message}")]
pub struct FigureError {
    pub path: String,
    pub message: String,
}

fn fail(path: &Path, e: impl std::fmt::Display) -> FigureError {
    FigureError {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(90, 90, 90),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-300 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Line plot of curves; `markers` are (x, y) points drawn as circles (e.g. detected peaks) and
/// `vlines` vertical lines with labels (e.g. axle-passing frequencies).
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    markers: &[(f64, f64)],
    vlines: &[(f64, String)],
) -> Result<(), FigureError> {
    let root = SVGBackend::new(path, (960, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(path, e))?;
    let (x0, x1) = range(curves.iter().flat_map(|c| c.x.iter().copied()));
    let (y0, y1) = range(curves.iter().flat_map(|c| c.y.iter().copied()));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| fail(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .light_line_style(WHITE)
        .draw()
        .map_err(|e| fail(path, e))?;
    for (f, label) in vlines {
        chart
            .draw_series(LineSeries::new(
                vec![(*f, y0), (*f, y1)],
                BLACK.mix(0.35).stroke_width(1),
            ))
            .map_err(|e| fail(path, e))?;
        chart
            .draw_series(std::iter::once(Text::new(
                label.clone(),
                (*f, y1),
                ("sans-serif", 12),
            )))
            .map_err(|e| fail(path, e))?;
    }
    for (i, c) in curves.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                c.x.iter().copied().zip(c.y.iter().copied()),
                color.stroke_width(1),
            ))
            .map_err(|e| fail(path, e))?
            .label(c.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    if !markers.is_empty() {
        chart
            .draw_series(
                markers
                    .iter()
                    .map(|&(x, y)| Circle::new((x, y), 3, BLACK.stroke_width(1))),
            )
            .map_err(|e| fail(path, e))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| fail(path, e))?;
    root.present().map_err(|e| fail(path, e))
}

/// Grouped bars: one group per category, one bar per series.
pub fn grouped_bars(
    path: &Path,
    title: &str,
    y_label: &str,
    categories: &[String],
    series: &[(String, Vec<f64>)],
) -> Result<(), FigureError> {
    let root = SVGBackend::new(path, (720, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(path, e))?;
    let max = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .fold(0.0, f64::max)
        * 1.15;
    let groups = categories.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..groups, 0.0..max.max(1e-12))
        .map_err(|e| fail(path, e))?;
    let labels = categories.to_vec();
    chart
        .configure_mesh()
        .y_desc(y_label)
        .x_labels(categories.len() * 2 + 1)
        .x_label_formatter(&move |x| {
            let i = (*x - 0.5).round();
            if (x - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                labels[i as usize].clone()
            } else {
                String::new()
            }
        })
        .light_line_style(WHITE)
        .draw()
        .map_err(|e| fail(path, e))?;
    let width = 0.8 / series.len().max(1) as f64;
    for (s, (label, values)) in series.iter().enumerate() {
        let color = PALETTE[s % PALETTE.len()];
        chart
            .draw_series(values.iter().enumerate().map(|(g, &v)| {
                let x = g as f64 + 0.1 + s as f64 * width;
                Rectangle::new([(x, 0.0), (x + width * 0.92, v)], color.filled())
            }))
            .map_err(|e| fail(path, e))?
            .label(label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| fail(path, e))?;
    root.present().map_err(|e| fail(path, e))
}

/// Polar histogram (rose) of values by direction angle (radians, 0 = +x, π/2 = up), one bar per
/// bin of width `2π / values.len()`; the radius of each bar is proportional to its value.
pub fn rose(path: &Path, title: &str, values: &[f64]) -> Result<(), FigureError> {
    let root = SVGBackend::new(path, (460, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(path, e))?;
    let root = root
        .titled(title, ("sans-serif", 16))
        .map_err(|e| fail(path, e))?;
    let max = values.iter().copied().fold(0.0, f64::max).max(1e-300);
    let mut chart = ChartBuilder::on(&root)
        .margin(10)
        .build_cartesian_2d(-1.1f64..1.1f64, -1.1f64..1.1f64)
        .map_err(|e| fail(path, e))?;
    let n = values.len().max(1);
    let dtheta = 2.0 * std::f64::consts::PI / n as f64;
    for (i, &v) in values.iter().enumerate() {
        let r = v / max;
        let a0 = (i as f64 - 0.5) * dtheta;
        let mut poly = vec![(0.0, 0.0)];
        for k in 0..=8 {
            let a = a0 + dtheta * k as f64 / 8.0;
            poly.push((r * a.cos(), r * a.sin()));
        }
        let shade = RGBColor((50.0 + 200.0 * r) as u8, 80, (230.0 - 180.0 * r) as u8);
        chart
            .draw_series(std::iter::once(Polygon::new(poly, shade.filled())))
            .map_err(|e| fail(path, e))?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            (0..=64)
                .map(|k| {
                    let a = k as f64 / 64.0 * 2.0 * std::f64::consts::PI;
                    (a.cos(), a.sin())
                })
                .collect::<Vec<_>>(),
            BLACK.mix(0.3),
        )))
        .map_err(|e| fail(path, e))?;
    root.present().map_err(|e| fail(path, e))
}
