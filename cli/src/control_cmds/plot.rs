//! SVG figures in the style of the paper's Figs. 4–9: one panel per joint.

use std::path::Path;

use plotters::prelude::*;

use super::ControlCmdError;

/// One curve drawn in every joint's panel.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// Times (s).
    pub t: &'a [f64],
    /// Values, one row per time, one column per joint.
    pub y: Vec<Vec<f64>>,
}

/// Distinct colours (blue, orange, green, red, purple), as in the paper's figures.
pub const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
];

fn plot_err(e: impl std::fmt::Display) -> ControlCmdError {
    ControlCmdError::Plot(e.to_string())
}

/// One panel per joint, up to seven (4 × 2 grid, the eighth holds the legend), of `series`
/// against time.
pub fn joint_panels(
    path: &Path,
    title: &str,
    ylabel: &str,
    joint_names: &[&str],
    series: &[Series<'_>],
) -> Result<(), ControlCmdError> {
    let root = SVGBackend::new(path, (1200, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(plot_err)?;
    let areas = root.split_evenly((4, 2));
    let t_max = series
        .iter()
        .flat_map(|s| s.t.last().copied())
        .fold(0.0_f64, f64::max)
        .max(1e-3);
    for (j, area) in areas.iter().enumerate().take(joint_names.len().min(7)) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in series {
            for row in &s.y {
                if row[j].is_finite() {
                    lo = lo.min(row[j]);
                    hi = hi.max(row[j]);
                }
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = ((hi - lo) * 0.08).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("({}) {}", (b'a' + j as u8) as char, joint_names[j]),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, (lo - pad)..(hi + pad))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(ylabel)
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(plot_err)?;
        for s in series {
            chart
                .draw_series(LineSeries::new(
                    s.t.iter()
                        .zip(&s.y)
                        .filter(|(_, r)| r[j].is_finite())
                        .map(|(&t, r)| (t, r[j])),
                    s.color.stroke_width(2),
                ))
                .map_err(plot_err)?;
        }
    }
    // Legend in the eighth cell.
    let legend = &areas[7];
    for (i, s) in series.iter().enumerate() {
        let y = 40 + 30 * i as i32;
        legend
            .draw(&PathElement::new(
                vec![(40, y), (90, y)],
                s.color.stroke_width(3),
            ))
            .map_err(plot_err)?;
        legend
            .draw(&Text::new(
                s.label.clone(),
                (100, y - 8),
                ("sans-serif", 16).into_font(),
            ))
            .map_err(plot_err)?;
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

/// One curve of an x–y figure.
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// A single x–y figure with a logarithmic y axis (values clamped to `[y_min, y_max]`).
pub fn log_figure(
    path: &Path,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    (y_min, y_max): (f64, f64),
    curves: &[Curve],
) -> Result<(), ControlCmdError> {
    // Extend the floor below the smallest positive value, so that no curve hides on the axis.
    let smallest = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .filter(|y| y.is_finite() && *y > 0.0)
        .fold(f64::INFINITY, f64::min);
    let y_min = if smallest.is_finite() {
        y_min.min(10f64.powf(smallest.log10().floor()))
    } else {
        y_min
    };
    let root = SVGBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let x_max = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .fold(0.0_f64, f64::max)
        .max(1e-3);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_max, (y_min..y_max).log_scale())
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        // Powers of ten as 1e-5, not 9.999999999e-6.
        .y_label_formatter(&|v| format!("{:.0e}", v))
        .draw()
        .map_err(plot_err)?;
    for c in curves {
        let color = c.color;
        chart
            .draw_series(LineSeries::new(
                c.points.iter().map(|&(x, y)| {
                    (
                        x,
                        if y.is_finite() {
                            y.clamp(y_min, y_max)
                        } else {
                            y_max
                        },
                    )
                }),
                color.stroke_width(2),
            ))
            .map_err(plot_err)?
            .label(c.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)?;
    Ok(())
}
