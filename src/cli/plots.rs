//! PNG plots of a run for the CLI (plotters bitmap backend, DejaVu Sans from assets/fonts).
use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font once; plotters' text needs a registered face.
fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Okabe–Ito colours for up to four lines.
const LINES: [RGBColor; 4] =
    [RGBColor(0, 114, 178), RGBColor(213, 94, 0), RGBColor(0, 158, 115), RGBColor(204, 121, 167)];

/// One PNG with one or more named lines y(x).
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, Vec<(f64, f64)>)],
) -> Result<(), String> {
    ensure_font();
    let root = BitMapBackend::new(path, (900, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let all = series.iter().flat_map(|(_, p)| p.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 - x0 < 1e-12 {
        x1 = x0 + 1.0;
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(|e| e.to_string())?;
    for (i, (name, points)) in series.iter().enumerate() {
        let colour = LINES[i % LINES.len()];
        chart
            .draw_series(LineSeries::new(points.iter().copied(), colour.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    if series.len() > 1 {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| format!("{}: {e}", path.display()))
}

/// One labelled point of a scatter plot; `front` points are drawn filled and joined by a line.
pub struct Point {
    pub label: String,
    pub x: f64,
    pub y: f64,
    pub front: bool,
}

/// A log–log scatter PNG of labelled points (the Pareto plot of `stokesbed study`).
pub fn scatter(path: &Path, title: &str, x_label: &str, y_label: &str, points: &[Point]) -> Result<(), String> {
    ensure_font();
    let root = BitMapBackend::new(path, (1000, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let ok: Vec<&Point> =
        points.iter().filter(|p| p.x > 0.0 && p.y > 0.0 && p.x.is_finite() && p.y.is_finite()).collect();
    let range = |f: fn(&Point) -> f64| {
        let (lo, hi) = ok.iter().map(|p| f(p)).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        if lo.is_finite() {
            (lo / 2.0, hi * 2.0)
        } else {
            (0.1, 10.0)
        }
    };
    let ((x0, x1), (y0, y1)) = (range(|p| p.x), range(|p| p.y));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(|e| e.to_string())?;
    let mut front: Vec<(f64, f64)> = ok.iter().filter(|p| p.front).map(|p| (p.x, p.y)).collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart.draw_series(LineSeries::new(front, LINES[1].stroke_width(2))).map_err(|e| e.to_string())?;
    let font: TextStyle = ("sans-serif", 14).into();
    let mut anchors = Vec::with_capacity(ok.len());
    let mut sizes = Vec::with_capacity(ok.len());
    for p in &ok {
        let colour = if p.front { LINES[1] } else { LINES[0] };
        let style = if p.front { colour.filled() } else { colour.stroke_width(2) };
        chart.draw_series(std::iter::once(Circle::new((p.x, p.y), 5, style))).map_err(|e| e.to_string())?;
        anchors.push(chart.backend_coord(&(p.x, p.y)));
        let (w, h) = root.estimate_text_size(&p.label, &font).map_err(|e| e.to_string())?;
        sizes.push((w as i32, h as i32));
    }
    for (((p, &(ax, ay)), &(w, h)), (lx, ly)) in ok.iter().zip(&anchors).zip(&sizes).zip(place_labels(&anchors, &sizes))
    {
        if (ly + h / 2 - ay).abs() > h / 2 {
            // moved off its point's line: a leader to the label's near edge
            let ex = if lx > ax { lx } else { lx + w };
            root.draw(&PathElement::new(vec![(ax, ay), (ex, ly + h / 2)], RGBColor(150, 150, 150)))
                .map_err(|e| e.to_string())?;
        }
        root.draw(&Text::new(p.label.clone(), (lx, ly), font.clone())).map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| format!("{}: {e}", path.display()))
}

/// Where to draw each label (top-left corner, pixels) so that no two overlap, nor a label a
/// marker (`MARK` px around each anchor): beside its point to the right, else to the left, else
/// a line lower or higher, up to four lines away; a label with no free place stays to the right.
fn place_labels(anchors: &[(i32, i32)], sizes: &[(i32, i32)]) -> Vec<(i32, i32)> {
    const GAP: i32 = 8;
    const MARK: i32 = 6;
    let overlaps = |a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)| {
        a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
    };
    let marks: Vec<_> = anchors.iter().map(|&(x, y)| (x - MARK, y - MARK, 2 * MARK, 2 * MARK)).collect();
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::with_capacity(anchors.len());
    for (&(x, y), &(w, h)) in anchors.iter().zip(sizes) {
        let top = y - h / 2;
        let mut candidates = [0, 1, -1, 2, -2, 3, -3, 4, -4]
            .into_iter()
            .flat_map(|k| [(x + GAP, top + k * (h + 2)), (x - GAP - w, top + k * (h + 2))]);
        let free = |&(cx, cy): &(i32, i32)| !placed.iter().chain(&marks).any(|&r| overlaps(r, (cx, cy, w, h)));
        let (cx, cy) = candidates.find(free).unwrap_or((x + GAP, top));
        placed.push((cx, cy, w, h));
    }
    placed.into_iter().map(|(x, y, _, _)| (x, y)).collect()
}

#[cfg(test)]
mod tests {
    use super::place_labels;

    #[test]
    fn labels_of_nearby_points_do_not_overlap() {
        // three points 10 px apart on a line (default, table 0.1, table 0.5 in the Pareto plot)
        let anchors = [(100, 200), (110, 200), (120, 200), (400, 50)];
        let sizes = [(60, 14), (60, 14), (60, 14), (40, 14)];
        let at = place_labels(&anchors, &sizes);
        assert_eq!(at[0], (32, 193), "the first goes left of its neighbours' markers");
        assert_eq!(at[3], (408, 43), "a lone point keeps its place");
        for i in 0..at.len() {
            for j in 0..i {
                let (a, b) = ((at[i], sizes[i]), (at[j], sizes[j]));
                let apart = a.0 .0 >= b.0 .0 + b.1 .0
                    || b.0 .0 >= a.0 .0 + a.1 .0
                    || a.0 .1 >= b.0 .1 + b.1 .1
                    || b.0 .1 >= a.0 .1 + a.1 .1;
                assert!(apart, "labels {i} and {j} overlap: {at:?}");
            }
            for (k, &(mx, my)) in anchors.iter().enumerate() {
                let ((x, y), (w, h)) = (at[i], sizes[i]);
                let clear = x >= mx + 6 || mx - 6 >= x + w || y >= my + 6 || my - 6 >= y + h;
                assert!(clear, "label {i} covers marker {k}: {at:?}");
            }
        }
    }
}
