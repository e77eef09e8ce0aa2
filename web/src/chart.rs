//! Live plots drawn with plotters on a page canvas (plotters cannot run in a worker).
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;

/// Line chart of `points` (t, y) on the canvas with the given id.
pub fn draw_series(canvas_id: &str, title: &str, y_label: &str, points: &[(f64, f64)]) -> Result<(), String> {
    let backend = CanvasBackend::new(canvas_id).ok_or_else(|| format!("no canvas #{canvas_id}"))?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (t0, t1) = match (points.first(), points.last()) {
        (Some(a), Some(b)) if b.0 > a.0 => (a.0, b.0),
        (Some(a), _) => (a.0, a.0 + 1.0),
        _ => (0.0, 1.0),
    };
    let (mut y0, mut y1) =
        points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    if !(y0.is_finite() && y1.is_finite()) {
        (y0, y1) = (0.0, 1.0);
    }
    if y1 - y0 < 1e-9 {
        (y0, y1) = (y0 - 0.5, y1 + 0.5);
    }
    let margin = 0.05 * (y1 - y0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(t0..t1, (y0 - margin)..(y1 + margin))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("t (a/u_t)")
        .y_desc(y_label)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(points.iter().copied(), &RGBColor(0xD5, 0x5E, 0x00)))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}
