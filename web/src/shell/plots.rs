//! Draws the page's cell and live plots from a `&Page` (wasm only): the cell with `render`, the
//! plots with `chart`.
use crate::page::cell_fit;
use crate::page::controls::fmt;
use crate::page::history::History;
use crate::page::ids::{self, Chart};
use crate::page::Page;
use crate::shell::chart::{self, Line, PlotStyle};
use crate::shell::dom::by_id;
use crate::shell::render::{self, View};
use stokesbed::Sample;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// Points drawn per line (the series is decimated for drawing only).
const PLOT_POINTS: usize = 600;

/// The cell (the frame shown), and run B's beside it while comparing.
pub fn draw_cell(page: &Page) {
    if let Some(f) = page.shown_frame() {
        let live = !page.scrubbing();
        draw_cell_on(ids::CELL, page, f, &page.history, live);
    }
    if let Some((c, f)) = page.compare.as_ref().and_then(|c| c.frame.as_ref().map(|f| (c, f))) {
        draw_cell_on(ids::CELL_B, page, f, &c.history, true);
    }
}

fn draw_cell_on(id: &str, page: &Page, f: &crate::page::Frame, history: &History, live: bool) {
    let Some(canvas) = by_id(id).and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok()) else { return };
    let Ok(Some(ctx)) = canvas.get_context("2d") else { return };
    let Ok(ctx) = ctx.dyn_into::<CanvasRenderingContext2d>() else { return };
    let d = &page.display;
    let trails: Vec<Vec<f32>> = match d.trails && live {
        true => history.trails.iter().cloned().collect(),
        false => Vec::new(),
    };
    // Run B draws only while comparing, when both cells are drawn whole.
    let shown_height = page.shown_height(f);
    let view = View {
        cell: f.header.cell,
        shown_height,
        positions: &f.positions,
        velocities: &f.velocities,
        n_mobile: f.header.n_mobile,
        cohesive: &history.cohesive,
        gas: f.header.params.gas,
        by_speed: d.by_speed,
        ghosts: d.ghosts,
        arrows: d.arrows,
        projector: d.projector,
        trails: &trails,
        spin: f.header.spin.as_deref(),
    };
    let [l1, _, _] = f.header.cell;
    let [w, h] = fit(&canvas, &ctx, [l1, shown_height], d.ghosts, page.compare.is_some());
    render::draw_cell(&ctx, w, h, &view);
}

/// Sizes the canvas of a cell `l1` wide drawn `l3` high to the window (`cell_fit`): its CSS
/// size, its pixels at the screen's devicePixelRatio, and `ctx` scaled to draw in CSS px; the
/// canvas and its style are written only when they change. Returns the CSS size.
fn fit(
    canvas: &HtmlCanvasElement,
    ctx: &CanvasRenderingContext2d,
    [l1, l3]: [f64; 2],
    ghosts: bool,
    comparing: bool,
) -> [f64; 2] {
    let Some(window) = web_sys::window() else { return [canvas.width() as f64, canvas.height() as f64] };
    let read = |v: Result<wasm_bindgen::JsValue, wasm_bindgen::JsValue>, or: f64| {
        v.ok().and_then(|v| v.as_f64()).unwrap_or(or)
    };
    let top = canvas.get_bounding_client_rect().top() + window.scroll_y().unwrap_or(0.0);
    let space = cell_fit::Window {
        width: read(window.inner_width(), 1280.0),
        height: read(window.inner_height(), 800.0),
        top,
        comparing,
    };
    let margin = cell_fit::ghost_margin(l1, ghosts);
    let css = cell_fit::canvas_size(l1, l3, margin, cell_fit::available(space));
    let [pw, ph] = cell_fit::pixels(css, window.device_pixel_ratio());
    if canvas.width() != pw || canvas.height() != ph {
        canvas.set_width(pw);
        canvas.set_height(ph);
    }
    let style = canvas.style();
    for (key, px) in [("width", css[0]), ("height", css[1])] {
        let value = format!("{px}px");
        if style.get_property_value(key).ok().as_deref() != Some(value.as_str()) {
            let _ = style.set_property(key, &value);
        }
    }
    let _ = ctx.set_transform(pw as f64 / css[0], 0.0, 0.0, ph as f64 / css[1], 0.0, 0.0);
    css
}

fn series(history: &History, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    let all: Vec<(f64, f64)> = history.series.iter().map(|s| (s.t, f(s))).collect();
    chart::decimate(&all, PLOT_POINTS)
}

/// A time series of run A, and of run B while comparing, for one chart.
/// Points of one line.
type Points = Vec<(f64, f64)>;

fn series_ab(page: &Page, f: impl Fn(&Sample) -> f64 + Copy) -> (Points, Option<Points>) {
    (series(&page.history, f), page.compare.as_ref().map(|c| series(&c.history, f)))
}

/// Draws every shown plot; a plot that fails is reported on the console.
pub fn draw_charts(page: &Page) {
    let d = &page.display;
    let font = match (d.large, d.projector) {
        (true, _) => 1.5,
        (false, true) => 1.3,
        (false, false) => 1.0,
    };
    let style = PlotStyle { font, projector: d.projector };
    for &chart in &page.display.charts {
        if let Err(e) = draw_chart(page, chart, style) {
            web_sys::console::warn_1(&e.into());
        }
    }
}

fn draw_chart(page: &Page, chart: Chart, font: PlotStyle) -> Result<(), String> {
    let t = "t (a/u_t)";
    let id = &chart.canvas();
    match chart {
        Chart::Com => {
            let (p, b) = series_ab(page, |s| s.com_height);
            let (title, bands) = ("h(t), regime strip at the foot", page.regimes.bands());
            chart::draw_lines_over(id, title, t, "h (a)", &ab_lines("h", &p, &b), &bands, font)
        }
        Chart::Ke => {
            let (p, b) = series_ab(page, |s| s.kinetic_energy);
            let title = "kinetic energy per sphere E(t)";
            chart::draw_lines(id, title, t, "E (u_t²)", &ab_lines("E", &p, &b), font)
        }
        Chart::Spread if page.compare.is_some() => {
            let (p, b) = series_ab(page, |s| s.std_speed);
            chart::draw_lines(id, "velocity spread", t, "std |u| (u_t)", &ab_lines("std |u|", &p, &b), font)
        }
        Chart::Spread => {
            let h = &page.history;
            let (a, b, c) = (series(h, |s| s.std_ux), series(h, |s| s.std_uz), series(h, |s| s.std_speed));
            let lines = [
                Line { name: "std u_x", points: &a },
                Line { name: "std u_z", points: &b },
                Line { name: "std |u|", points: &c },
            ];
            chart::draw_lines(id, "velocity spread", t, "std (u_t)", &lines, font)
        }
        Chart::Profile => {
            let Some(stats) = page.stats() else { return Ok(()) };
            let prof = &stats.profile;
            let h = prof.heights();
            let mean: Vec<(f64, f64)> = prof.mean().iter().zip(&h).map(|(v, z)| (*v, *z)).collect();
            let last: Vec<(f64, f64)> = prof.last().iter().zip(&h).map(|(v, z)| (*v, *z)).collect();
            let lines = [Line { name: "time average", points: &mean }, Line { name: "now", points: &last }];
            chart::draw_lines(id, "volume fraction against height", "volume fraction", "h (a)", &lines, font)
        }
        Chart::Hist => {
            let Some(stats) = page.stats() else { return Ok(()) };
            let vd = &stats.velocities;
            let pdf =
                |k: usize| -> Vec<(f64, f64)> { vd.mean[k].centres().into_iter().zip(vd.mean[k].density()).collect() };
            let (a, b, c) = (pdf(0), pdf(1), pdf(2));
            let lines =
                [Line { name: "u_x", points: &a }, Line { name: "u_z", points: &b }, Line { name: "|u|", points: &c }];
            chart::draw_lines(id, "velocity distributions (time average)", "u (u_t)", "pdf (1/u_t)", &lines, font)
        }
        Chart::Probe => {
            let all: Vec<(f64, f64)> = page.history.probe.iter().copied().collect();
            let p = chart::decimate(&all, PLOT_POINTS);
            let title = format!("volume fraction at h = {}", fmt(page.history.probe_height));
            chart::draw_lines(id, &title, t, "volume fraction", &[Line { name: "vf", points: &p }], font)
        }
    }
}

/// One line, or run A's and run B's while comparing.
fn ab_lines<'a>(name: &'a str, a: &'a [(f64, f64)], b: &'a Option<Points>) -> Vec<Line<'a>> {
    match b {
        Some(b) => vec![Line { name: "A", points: a }, Line { name: "B", points: b }],
        None => vec![Line { name, points: a }],
    }
}
