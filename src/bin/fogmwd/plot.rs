//! PNG line plots for the CLI (error-versus-time, Allan deviation, well paths).
//! Rendering is an edge concern: the numerical core hands over plain series.

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// One curve.
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// A chart with one or more curves on shared axes.
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TTF shipped by the crate; failure would be a build defect.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        );
    });
}

/// Axis range covering every finite (and, on a log axis, positive) value, padded a little.
fn range(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return None;
    }
    if log {
        Some((lo / 1.5, hi * 1.5))
    } else {
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            lo.abs().max(1.0) * 0.05
        };
        Some((lo - pad, hi + pad))
    }
}

/// Draws the figure into a PNG file of `width × height` pixels.
pub fn write_png(fig: &Figure, path: &Path, width: u32, height: u32) -> Result<(), String> {
    register_font();
    let err = |e: &dyn std::fmt::Display| format!("plotting {}: {e}", path.display());
    let xr = range(
        fig.series.iter().flat_map(|s| s.x.iter().copied()),
        fig.log_x,
    )
    .ok_or_else(|| err(&"no finite x values"))?;
    let yr = range(
        fig.series.iter().flat_map(|s| s.y.iter().copied()),
        fig.log_y,
    )
    .ok_or_else(|| err(&"no finite y values"))?;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(&fig.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80);
    // The four axis combinations have different coordinate types, hence the macro.
    macro_rules! draw {
        ($x:expr, $y:expr) => {{
            let mut chart = builder.build_cartesian_2d($x, $y).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(fig.x_label.as_str())
                .y_desc(fig.y_label.as_str())
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(|e| err(&e))?;
            // A series without a label continues the previous labelled one (same colour, no
            // legend entry): several curves of one kind, such as uncertainty ellipses.
            let mut colour_index = 0usize;
            for (i, s) in fig.series.iter().enumerate() {
                if i > 0 && !s.label.is_empty() {
                    colour_index += 1;
                }
                let colour = COLOURS[colour_index % COLOURS.len()];
                let points = s.x.iter().zip(&s.y).filter_map(|(&x, &y)| {
                    let ok = x.is_finite()
                        && y.is_finite()
                        && (!fig.log_x || x > 0.0)
                        && (!fig.log_y || y > 0.0);
                    ok.then_some((x, y))
                });
                let drawn = chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                    .map_err(|e| err(&e))?;
                if !s.label.is_empty() {
                    drawn.label(s.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(|e| err(&e))?;
        }};
    }
    match (fig.log_x, fig.log_y) {
        (false, false) => draw!(xr.0..xr.1, yr.0..yr.1),
        (true, false) => draw!((xr.0..xr.1).log_scale(), yr.0..yr.1),
        (false, true) => draw!(xr.0..xr.1, (yr.0..yr.1).log_scale()),
        (true, true) => draw!((xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale()),
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
