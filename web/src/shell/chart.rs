//! Live plots drawn with plotters on a page canvas (plotters cannot run in a worker).
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;

/// Okabe–Ito colours for up to four lines (colour-blind safe).
pub const LINE_COLOURS: [RGBColor; 4] =
    [RGBColor(0xD5, 0x5E, 0x00), RGBColor(0x00, 0x72, 0xB2), RGBColor(0x00, 0x9E, 0x73), RGBColor(0xCC, 0x79, 0xA7)];

/// One named line of points.
pub struct Line<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
}

/// Axis range covering every point, padded; a flat or empty range gets a unit span.
fn range(lines: &[Line], y: bool) -> (f64, f64) {
    let (mut lo, mut hi) = lines
        .iter()
        .flat_map(|l| l.points.iter())
        .map(|p| if y { p.1 } else { p.0 })
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let pad = if y { 0.05 * (hi - lo) } else { 0.0 };
    (lo - pad, hi + pad)
}

/// A coloured span [t0, t1] along the bottom of a chart (the regime strip under h(t)).
pub type Band = (f64, f64, [u8; 3]);

/// How a plot is drawn: `font` scales the text (large mode, the projector profile); the
/// projector profile draws heavier lines and black axes.
#[derive(Clone, Copy, Debug)]
pub struct PlotStyle {
    pub font: f64,
    pub projector: bool,
}

/// Line chart on the canvas with the given id, in `style`.
pub fn draw_lines(
    canvas_id: &str,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[Line],
    style: PlotStyle,
) -> Result<(), String> {
    draw_lines_over(canvas_id, title, x_desc, y_desc, lines, &[], style)
}

/// [`draw_lines`] with `bands` as a strip over the bottom tenth of the plot, clipped to its x range.
pub fn draw_lines_over(
    canvas_id: &str,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[Line],
    bands: &[Band],
    style: PlotStyle,
) -> Result<(), String> {
    let backend = CanvasBackend::new(canvas_id).ok_or_else(|| format!("no canvas #{canvas_id}"))?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (x0, x1) = range(lines, false);
    let (y0, y1) = range(lines, true);
    let size = |px: f64| (px * style.font).round() as u32;
    let (stroke, axis) = if style.projector { (4, 3) } else { (2, 1) };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", size(15.0)))
        .margin(size(6.0))
        .margin_right(size(20.0))
        .x_label_area_size(size(34.0))
        .y_label_area_size(size(52.0))
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(6)
        .y_labels(5)
        .label_style(("sans-serif", size(12.0)).into_font().color(&BLACK))
        .axis_style(BLACK.stroke_width(axis))
        .draw()
        .map_err(|e| e.to_string())?;
    let strip = (y0, y0 + 0.1 * (y1 - y0));
    let spans = bands.iter().map(|&(a, b, c)| (a.max(x0), b.min(x1), c)).filter(|(a, b, _)| a < b);
    chart
        .draw_series(
            spans.map(|(a, b, [r, g, bl])| Rectangle::new([(a, strip.0), (b, strip.1)], RGBColor(r, g, bl).filled())),
        )
        .map_err(|e| e.to_string())?;
    for (i, line) in lines.iter().enumerate() {
        let colour = LINE_COLOURS[i % LINE_COLOURS.len()];
        let series = chart
            .draw_series(LineSeries::new(
                line.points.iter().copied().filter(|p| p.1.is_finite()),
                colour.stroke_width(stroke),
            ))
            .map_err(|e| e.to_string())?;
        if lines.len() > 1 {
            series
                .label(line.name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(stroke)));
        }
    }
    if lines.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", size(12.0)))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Line chart of one series against time (kept for the skeleton's callers and tests).
pub fn draw_series(canvas_id: &str, title: &str, y_label: &str, points: &[(f64, f64)]) -> Result<(), String> {
    draw_lines(
        canvas_id,
        title,
        "t (a/u_t)",
        y_label,
        &[Line { name: title, points }],
        PlotStyle { font: 1.0, projector: false },
    )
}

/// At most `max` points, evenly picked (the last one kept), so a long series stays cheap to draw.
pub fn decimate(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max || max < 2 {
        return points.to_vec();
    }
    let stride = points.len().div_ceil(max);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(stride).copied().collect();
    if let Some(last) = points.last() {
        out.push(*last);
    }
    out
}
