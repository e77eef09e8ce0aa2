//! `stokesbed map DIR`: the finished points of a sweep (DIR/sweep.json) aggregated per grid point
//! into DIR/map.json, map.csv and map.png (labels as colours, agreement as strength; two axes a
//! grid, one axis a strip).
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use stokesbed::stats::regime::Regime;
use stokesbed::sweep::{self, MapPoint, Point, SweepFile};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The label's colour ([`Regime::rgb`], the same on every map).
fn colour(label: Regime) -> RGBColor {
    let [red, green, blue] = label.rgb();
    RGBColor(red, green, blue)
}

/// The finished run of a point from DIR/points/ID (its summary.json and series.csv); `None`
/// while it has not finished.
fn finished_run(dir: &Path, until: f64, p: &Point) -> Result<Option<sweep::RunResult>, String> {
    let pdir = dir.join("points").join(&p.id);
    if !super::sweep::is_finished(&pdir, until) {
        return Ok(None);
    }
    let summary = std::fs::read_to_string(pdir.join("summary.json")).map_err(|e| e.to_string())?;
    let series = std::fs::read_to_string(pdir.join("series.csv")).ok();
    sweep::run_result(&summary, series.as_deref()).map(Some)
}

/// The colour faded towards white by the agreement (`regime::faded`).
fn faded(c: RGBColor, agreement: Option<f64>) -> RGBColor {
    let [r, g, b] = stokesbed::stats::regime::faded([c.0, c.1, c.2], agreement);
    RGBColor(r, g, b)
}

pub fn map(dir: &Path) -> Result<PathBuf, String> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let file: SweepFile = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let points = sweep::map_points(&file, |p| finished_run(dir, file.until, p))?;
    // What the points were run with, so a reader (the page) sets a point on the same scene.
    let json = serde_json::json!({
        "scene": file.scene, "sets": file.sets, "seeds": file.seeds, "until": file.until,
        "axes": file.axes, "points": points,
    });
    let write = |name: &str, text: &str| std::fs::write(dir.join(name), text).map_err(|e| format!("{name}: {e}"));
    write("map.json", &serde_json::to_string_pretty(&json).expect("json"))?;
    write("map.csv", &sweep::map_csv(&file.axes, &points))?;
    let finished: usize = points.iter().map(|p| p.seeds).sum();
    eprintln!("map: {} points, {finished} of {} runs finished", points.len(), file.points.len());
    if file.axes.len() <= 2 {
        png(&dir.join("map.png"), &file, &points)?;
    } else {
        eprintln!("map: no map.png for more than two axes (map.json and map.csv hold every point)");
    }
    Ok(dir.to_path_buf())
}

/// The grid (or strip) of labelled cells with a legend of the labels on the right.
fn png(path: &Path, file: &SweepFile, points: &[MapPoint]) -> Result<(), String> {
    let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let x = &file.axes[0];
    let y = file.axes.get(1);
    let (nx, ny) = (x.values.len(), y.map_or(1, |a| a.values.len()));
    let mut labels: Vec<Regime> = points.iter().filter_map(|p| p.label).collect();
    labels.sort();
    labels.dedup();
    let root = BitMapBackend::new(path, (1000, if y.is_some() { 700 } else { 320 })).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (plot, legend) = root.split_horizontally(800);
    let title = match y {
        Some(y) => format!("regime over {} × {} (strength: agreement)", x.key, y.key),
        None => format!("regime over {} (strength: agreement)", x.key),
    };
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(if y.is_some() { 70 } else { 10 })
        .build_cartesian_2d(0f64..nx as f64, 0f64..ny as f64)
        .map_err(e)?;
    let xv = x.values.clone();
    let yv = y.map(|a| a.values.clone()).unwrap_or_default();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx * 2 + 1)
        .y_labels(ny * 2 + 1)
        .x_label_formatter(&|v: &f64| cell_label(&xv, *v))
        .y_label_formatter(&|v: &f64| cell_label(&yv, *v))
        .x_desc(x.key.as_str())
        .y_desc(y.map_or("", |a| a.key.as_str()))
        .draw()
        .map_err(e)?;
    for p in points {
        let index = |key: &str, values: &[String]| {
            let v = p.params.get(key)?;
            values.iter().position(|s| sweep::json_value(s) == *v)
        };
        let Some(i) = index(&x.key, &x.values) else { continue };
        let j = match y {
            Some(y) => match index(&y.key, &y.values) {
                Some(j) => j,
                None => continue,
            },
            None => 0,
        };
        let fill = match p.label {
            Some(l) => faded(colour(l), p.agreement),
            None => WHITE,
        };
        let (x0, y0) = (i as f64, j as f64);
        chart
            .draw_series(std::iter::once(Rectangle::new([(x0, y0), (x0 + 1.0, y0 + 1.0)], fill.filled())))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Rectangle::new([(x0, y0), (x0 + 1.0, y0 + 1.0)], BLACK.mix(0.3))))
            .map_err(e)?;
    }
    for (k, &l) in labels.iter().enumerate() {
        let top = 40 + 30 * k as i32;
        legend.draw(&Rectangle::new([(10, top), (34, top + 20)], colour(l).filled())).map_err(e)?;
        legend.draw(&Text::new(l.name(), (42, top + 3), ("sans-serif", 16))).map_err(e)?;
    }
    let note = 40 + 30 * labels.len() as i32 + 10;
    legend.draw(&Text::new("faded: low agreement", (10, note), ("sans-serif", 13))).map_err(e)?;
    root.present().map_err(e)
}

/// The axis value at the centre of a cell (ticks at half-integers), nothing elsewhere.
fn cell_label(values: &[String], v: f64) -> String {
    let i = (v - 0.5).round();
    if (v - 0.5 - i).abs() < 1e-6 && i >= 0.0 {
        values.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}
