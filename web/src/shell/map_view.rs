//! Draws the map panel from a `&Page` (wasm only): the map's cells on a 2-D canvas (label colour
//! faded by agreement, as `stokesbed map` draws map.png), the legend, the operating point as a
//! ring, the hovered cell; the sweep's progress; the fluidization curve with plotters.
use crate::page::explore::JobState;
use crate::page::ids;
use crate::page::regime_map::{self, fluidization_curve, short_key, RegimeMap, MAP_LAYOUT};
use crate::page::Page;
use crate::shell::chart::LINE_COLOURS;
use crate::shell::dom::{by_id, set_text};
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use stokesbed::stats::regime::{faded, Regime};
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// Everything of the map panel.
pub fn show(page: &Page) {
    draw_map(page);
    set_text(ids::MAP_INFO, &page.map_info());
    set_text(ids::SWEEP_STATUS, &page.sweep_text());
    if let Some(p) = by_id(ids::SWEEP_PROGRESS).and_then(|e| e.dyn_into::<web_sys::HtmlProgressElement>().ok()) {
        p.set_value(page.panel.sweep.as_ref().map_or(0.0, |s| s.progress()));
    }
    if let Err(e) = draw_fluidization(page) {
        web_sys::console::warn_1(&format!("fluidization curve: {e}").into());
    }
}

fn rgb([r, g, b]: [u8; 3]) -> String {
    format!("rgb({r},{g},{b})")
}

fn context(id: &str) -> Option<(CanvasRenderingContext2d, f64, f64)> {
    let canvas = by_id(id)?.dyn_into::<HtmlCanvasElement>().ok()?;
    let ctx = canvas.get_context("2d").ok()??.dyn_into::<CanvasRenderingContext2d>().ok()?;
    Some((ctx, canvas.width() as f64, canvas.height() as f64))
}

fn draw_map(page: &Page) {
    let Some((ctx, w, h)) = context(ids::REGIME_MAP) else { return };
    ctx.set_fill_style_str("#fff");
    ctx.fill_rect(0.0, 0.0, w, h);
    let Some(map) = &page.panel.map else { return };
    let [x0, y0, pw, ph] = MAP_LAYOUT.plot(w, h);
    let (nx, ny) = map.size();
    let (cw, ch) = (pw / nx as f64, ph / ny as f64);
    // Cell (i, j): column i from the left, row j from the bottom.
    let rect = |i: usize, j: usize| (x0 + i as f64 * cw, y0 + ph - (j + 1) as f64 * ch);
    let failed = failed_cells(page, map);
    for p in &map.points {
        let Some((i, j)) = map.cell_of(p) else { continue };
        let (x, y) = rect(i, j);
        let fill = match p.label {
            Some(r) => rgb(faded(r.rgb(), p.agreement)),
            // Finished, but no window closed: unclassified.
            None if p.seeds > 0 => "#aaa".to_string(),
            None => "#f2f2f2".to_string(),
        };
        ctx.set_fill_style_str(&fill);
        ctx.fill_rect(x, y, cw, ch);
        ctx.set_stroke_style_str("rgba(0,0,0,0.25)");
        ctx.stroke_rect(x, y, cw, ch);
        if failed.contains(&(i, j)) {
            ctx.set_stroke_style_str("#777");
            ctx.begin_path();
            ctx.move_to(x + 4.0, y + 4.0);
            ctx.line_to(x + cw - 4.0, y + ch - 4.0);
            ctx.move_to(x + cw - 4.0, y + 4.0);
            ctx.line_to(x + 4.0, y + ch - 4.0);
            ctx.stroke();
        }
    }
    if let Some((i, j)) = page.panel.hover {
        let (x, y) = rect(i, j);
        ctx.set_line_width(2.5);
        ctx.set_stroke_style_str("#000");
        ctx.stroke_rect(x + 1.0, y + 1.0, cw - 2.0, ch - 2.0);
        ctx.set_line_width(1.0);
    }
    axes(&ctx, map, [x0, y0, pw, ph]);
    legend(&ctx, map, w, y0);
    if let Some(([ox, oy], inside)) = map.operating_point(&page.scene) {
        // The ring's place in cell units and the plot area in canvas pixels, for tests.
        if let Some(c) = by_id(ids::REGIME_MAP) {
            let _ = c.set_attribute("data-point", &format!("{ox:.3},{oy:.3}"));
            let _ = c.set_attribute("data-plot", &format!("{x0},{y0},{pw},{ph}"));
        }
        let (cx, cy) = (x0 + ox * cw, y0 + ph - oy * ch);
        ctx.begin_path();
        let _ = ctx.arc(cx, cy, 7.0, 0.0, std::f64::consts::TAU);
        ctx.set_line_width(3.0);
        ctx.set_stroke_style_str("#fff");
        ctx.stroke();
        ctx.set_line_width(1.8);
        ctx.set_stroke_style_str(if inside { "#000" } else { "#c00" });
        ctx.stroke();
        ctx.set_line_width(1.0);
    }
}

/// Cells whose sweep point failed (not cancelled): the sweep map's points are its jobs, in order.
fn failed_cells(page: &Page, map: &RegimeMap) -> Vec<(usize, usize)> {
    let Some(sweep) = page.panel.sweep.as_ref().filter(|_| map.source == regime_map::Source::Sweep) else {
        return Vec::new();
    };
    sweep
        .jobs
        .iter()
        .zip(&map.points)
        .filter(|(j, _)| matches!(j.state, JobState::Failed(_)))
        .filter_map(|(_, p)| map.cell_of(p))
        .collect()
}

fn axes(ctx: &CanvasRenderingContext2d, map: &RegimeMap, [x0, y0, pw, ph]: [f64; 4]) {
    let (nx, ny) = map.size();
    ctx.set_fill_style_str("#222");
    ctx.set_font("11px sans-serif");
    ctx.set_text_align("center");
    let xa = &map.axes[0];
    for (i, v) in xa.values.iter().enumerate() {
        let _ = ctx.fill_text(v, x0 + (i as f64 + 0.5) * pw / nx as f64, y0 + ph + 14.0);
    }
    ctx.set_font("12px sans-serif");
    let _ = ctx.fill_text(short_key(&xa.key), x0 + pw / 2.0, y0 + ph + 32.0);
    if let Some(ya) = map.axes.get(1) {
        ctx.set_text_align("right");
        ctx.set_font("11px sans-serif");
        for (j, v) in ya.values.iter().enumerate() {
            let _ = ctx.fill_text(v, x0 - 5.0, y0 + ph - (j as f64 + 0.5) * ph / ny as f64 + 4.0);
        }
        ctx.set_text_align("left");
        ctx.set_font("12px sans-serif");
        let _ = ctx.fill_text(short_key(&ya.key), 4.0, y0 - 8.0);
    }
    ctx.set_text_align("left");
}

fn legend(ctx: &CanvasRenderingContext2d, map: &RegimeMap, w: f64, y0: f64) {
    let mut labels: Vec<Regime> = map.points.iter().filter_map(|p| p.label).collect();
    labels.sort();
    labels.dedup();
    let x = w - MAP_LAYOUT.right + 10.0;
    ctx.set_font("11px sans-serif");
    for (k, r) in labels.iter().enumerate() {
        let y = y0 + 16.0 * k as f64;
        ctx.set_fill_style_str(&rgb(r.rgb()));
        ctx.fill_rect(x, y, 12.0, 12.0);
        ctx.set_fill_style_str("#222");
        let _ = ctx.fill_text(r.name(), x + 16.0, y + 10.0);
    }
    let y = y0 + 16.0 * labels.len() as f64 + 8.0;
    for (k, line) in ["faded: low agreement", "ring: this run", "✕: failed"].iter().enumerate() {
        let _ = ctx.fill_text(line, x, y + 14.0 * k as f64 + 10.0);
    }
}

/// Bed expansion, the moving bed's pressure drop and the frozen-bed drag over weight against u*,
/// the weight line and u_mf; points where the bed is held from above are ringed.
fn draw_fluidization(page: &Page) -> Result<(), String> {
    let backend = CanvasBackend::new(ids::FLUIDIZATION).ok_or("no fluidization canvas")?;
    let root = backend.into_drawing_area();
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let curve = page.panel.map.as_ref().and_then(|m| fluidization_curve(m, &page.scene));
    let Some(c) = curve else {
        root.draw(&Text::new("no u* axis on this map: press Fluidization curve", (10, 20), ("sans-serif", 13)))
            .map_err(e)?;
        return root.present().map_err(e);
    };
    let pts =
        |ys: &[Option<f64>]| -> Vec<(f64, f64)> { c.u.iter().zip(ys).filter_map(|(&u, y)| Some((u, (*y)?))).collect() };
    let (expansion, pressure, drag) = (pts(&c.expansion), pts(&c.pressure), pts(&c.drag));
    // Headroom above the data for the legend.
    let y_max = expansion.iter().chain(&pressure).chain(&drag).map(|p| p.1).fold(1.2f64, f64::max) * 1.4;
    let x_max = c.u.iter().copied().fold(0.1f64, f64::max);
    let row = c.row.as_ref().map_or(String::new(), |(k, v)| format!(" at {} {v}", short_key(k)));
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("fluidization curve{row}"), ("sans-serif", 14))
        .margin(6)
        .margin_right(16)
        .x_label_area_size(32)
        .y_label_area_size(40)
        .build_cartesian_2d(0f64..x_max, 0f64..y_max)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("u*")
        .y_desc("over packed / over weight")
        .x_labels(6)
        .y_labels(5)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(e)?;
    chart.draw_series(LineSeries::new([(0.0, 1.0), (x_max, 1.0)], BLACK.mix(0.45))).map_err(e)?;
    chart
        .draw_series(std::iter::once(Text::new("weight", (0.86 * x_max, 1.0 + 0.015 * y_max), ("sans-serif", 11))))
        .map_err(e)?;
    let series = [
        ("bed expansion h/h(0)", &expansion, LINE_COLOURS[1]),
        ("pressure drop / weight", &pressure, LINE_COLOURS[0]),
        ("frozen-bed drag / weight", &drag, LINE_COLOURS[3]),
    ];
    for (name, points, colour) in series {
        if points.is_empty() {
            continue;
        }
        chart
            .draw_series(LineSeries::new(points.iter().copied(), colour.stroke_width(2)))
            .map_err(e)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2)));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled()))).map_err(e)?;
    }
    if let Some(u) = c.u_mf {
        chart.draw_series(LineSeries::new([(u, 0.0), (u, y_max)], LINE_COLOURS[2].stroke_width(2))).map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("u_mf ≈ {u:.3}"),
                (u + 0.01 * x_max, 0.5 * y_max),
                ("sans-serif", 12).into_font().color(&LINE_COLOURS[2]),
            )))
            .map_err(e)?;
    }
    let held: Vec<(f64, f64)> =
        c.u.iter()
            .zip(&c.pressure)
            .zip(&c.held)
            .filter(|(_, h)| **h)
            .filter_map(|((&u, p), _)| Some((u, (*p)?)))
            .collect();
    if !held.is_empty() {
        chart.draw_series(held.iter().map(|&p| Circle::new(p, 7, BLACK.stroke_width(1)))).map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                "ringed: held from above by the distributor's periodic image".to_string(),
                (0.02 * x_max, 0.16 * y_max),
                ("sans-serif", 11),
            )))
            .map_err(e)?;
    }
    if pressure.is_empty() && drag.is_empty() {
        chart
            .draw_series(std::iter::once(Text::new(
                "pressure drop: press Fluidization curve".to_string(),
                (0.02 * x_max, 0.08 * y_max),
                ("sans-serif", 11),
            )))
            .map_err(e)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 11))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}
