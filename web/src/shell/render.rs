//! Draws the periodic cell and its spheres on a 2-D canvas: colour by role or by speed, ghost
//! images of the neighbouring cells (dashed outlines), velocity arrows, short trails, the gas and
//! its spout band, axes in radii and the gas's direction and speed.
use stokesbed::scene::Gas;
use web_sys::CanvasRenderingContext2d;

use crate::page::cell_colours::colour_batches;
pub use crate::page::cell_colours::{
    speed_colour, spin_mark, View, COHESIVE, FIXED, MOBILE, SPEED_LEVELS, SPEED_SCALE,
};

use crate::page::cell_fit::{self, PAD};

/// The projector profile's outline of the spheres.
const OUTLINE: &str = "#111111";

/// Draws `view` scaled into `width × height` (CSS px; the caller scales the context to the
/// canvas's device pixels), z up, with its axes in radii and the gas caption.
/// Spheres (radius 1) wrap across the periodic edges: a sphere crossing an edge is drawn on both
/// sides, in full colour, inside the cell; with ghosts, the neighbouring cells' copies around it
/// are drawn as dashed outlines, so no copy looks like the gas's tint.
/// The view shows the cell from its floor up to `view.shown_height` (the bed and some room above
/// it); a cut top edge is dashed and says where the cell ends.
pub fn draw_cell(ctx: &CanvasRenderingContext2d, width: f64, height: f64, view: &View) {
    let (l1, l3) = (view.cell[0], view.cell[2]);
    // The top of the drawn part: the cell's own top unless the view is fitted to the bed.
    let h = view.shown_height.min(l3);
    let [left, right, top, bottom] = PAD;
    // With ghosts, show this many radii of the neighbouring cells around the cell.
    let margin = cell_fit::ghost_margin(l1, view.ghosts);
    let scale = cell_fit::scale(l1, h, margin, [width, height]);
    let ox = left + 0.5 * (width - left - right - scale * l1);
    let oy = top + 0.5 * (height - top - bottom - scale * h);
    let px = |x: f64| ox + scale * x;
    let py = |z: f64| oy + scale * (h - z);
    ctx.set_fill_style_str("#ffffff");
    ctx.fill_rect(0.0, 0.0, width, height);
    let images: &[f64] = &[-1.0, 0.0, 1.0];
    // Every image of sphere i whose disk reaches the region [−m, L + m].
    let copies = |m: f64| {
        view.positions.chunks_exact(2).enumerate().flat_map(move |(i, p)| {
            images.iter().flat_map(move |&sx| {
                images.iter().filter_map(move |&sz| {
                    let (cx, cz) = (p[0] as f64 + sx * l1, p[1] as f64 + sz * l3);
                    let reaches = cx >= -1.0 - m && cx <= l1 + 1.0 + m && cz >= -1.0 - m && cz <= l3 + 1.0 + m;
                    reaches.then_some((i, cx, cz))
                })
            })
        })
    };
    if view.ghosts {
        ctx.save();
        ctx.begin_path();
        ctx.rect(px(-margin), py(h + margin), scale * (l1 + 2.0 * margin), scale * (h + 2.0 * margin));
        ctx.clip();
        let dash = js_sys::Array::of2(&3.0.into(), &2.0.into());
        let _ = ctx.set_line_dash(&dash);
        ctx.set_line_width(1.2);
        for (colour, centres) in colour_batches(view, copies(margin)) {
            ctx.set_stroke_style_str(&colour);
            ctx.begin_path();
            for [cx, cz] in centres {
                ctx.move_to(px(cx) + scale - 0.6, py(cz));
                let _ = ctx.arc(px(cx), py(cz), scale - 0.6, 0.0, std::f64::consts::TAU);
            }
            ctx.stroke();
        }
        let _ = ctx.set_line_dash(&js_sys::Array::new());
        ctx.restore();
    }
    ctx.save();
    ctx.begin_path();
    ctx.rect(px(0.0), py(h), scale * l1, scale * h);
    ctx.clip();
    ctx.set_fill_style_str("#ffffff");
    ctx.fill_rect(px(0.0), py(h), scale * l1, scale * h);
    draw_gas(ctx, view, h, scale, &px, &py);
    if !view.trails.is_empty() {
        draw_trails(ctx, view, &px, &py);
    }
    // The projector profile outlines every disk in near-black, so that touching spheres stay
    // apart and no colour relies on its contrast with the white ground.
    ctx.set_stroke_style_str(OUTLINE);
    ctx.set_line_width((0.12 * scale).clamp(0.8, 2.5));
    for (colour, centres) in colour_batches(view, copies(0.0)) {
        ctx.set_fill_style_str(&colour);
        ctx.begin_path();
        for [cx, cz] in centres {
            ctx.move_to(px(cx) + scale, py(cz));
            let _ = ctx.arc(px(cx), py(cz), scale, 0.0, std::f64::consts::TAU);
        }
        ctx.fill();
        if view.projector {
            ctx.stroke();
        }
    }
    if let Some(spin) = view.spin {
        draw_spin(ctx, view, spin, scale, &px, &py, copies(0.0));
    }
    if view.arrows {
        draw_arrows(ctx, view, scale, &px, &py);
    }
    ctx.restore();
    ctx.set_stroke_style_str("#222222");
    ctx.set_line_width(if view.projector { 3.0 } else { 1.5 });
    if h < l3 {
        // Walls and floor solid, the cut top dashed, and where the cell goes on.
        ctx.begin_path();
        ctx.move_to(px(0.0), py(h));
        ctx.line_to(px(0.0), py(0.0));
        ctx.line_to(px(l1), py(0.0));
        ctx.line_to(px(l1), py(h));
        ctx.stroke();
        let _ = ctx.set_line_dash(&js_sys::Array::of2(&6.0.into(), &4.0.into()));
        ctx.begin_path();
        ctx.move_to(px(0.0), py(h));
        ctx.line_to(px(l1), py(h));
        ctx.stroke();
        let _ = ctx.set_line_dash(&js_sys::Array::new());
        ctx.set_fill_style_str(if view.projector { "#000000" } else { "#444444" });
        ctx.set_font(if view.projector { "bold 11px sans-serif" } else { "10px sans-serif" });
        ctx.set_text_align("center");
        let caption = format!("↑ cell goes on to z = {}", stokesbed::parameters::fmt(l3));
        let _ = ctx.fill_text(&caption, px(0.5 * l1), py(h) + 12.0);
        ctx.set_text_align("left");
    } else {
        ctx.stroke_rect(px(0.0), py(l3), scale * l1, scale * l3);
    }
    draw_axes(ctx, view, h, &px, &py, [width, height]);
}

/// A spin mark on every drawn copy of a mobile sphere (`cell_colours::spin_mark`), one path.
fn draw_spin(
    ctx: &CanvasRenderingContext2d,
    view: &View,
    spin: &[f32],
    scale: f64,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
    copies: impl Iterator<Item = (usize, f64, f64)>,
) {
    ctx.set_stroke_style_str(if view.projector { OUTLINE } else { "#ffffff" });
    ctx.set_line_width((0.18 * scale).clamp(1.0, 3.0));
    ctx.begin_path();
    for (i, cx, cz) in copies.filter(|c| c.0 < view.n_mobile) {
        let Some(&theta) = spin.get(i) else { continue };
        let [a, b] = spin_mark([cx, cz], theta as f64);
        ctx.move_to(px(a[0]), py(a[1]));
        ctx.line_to(px(b[0]), py(b[1]));
    }
    ctx.stroke();
}

/// Ticks in radii (z every 10, x at both walls of the cell) and the gas's direction and speed.
fn draw_axes(
    ctx: &CanvasRenderingContext2d,
    view: &View,
    h: f64,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
    [width, height]: [f64; 2],
) {
    let l1 = view.cell[0];
    let fmt = stokesbed::parameters::fmt;
    ctx.set_fill_style_str(if view.projector { "#000000" } else { "#222222" });
    ctx.set_font(if view.projector { "bold 11px sans-serif" } else { "10px sans-serif" });
    ctx.set_text_align("right");
    let mut z = 0.0;
    while z <= h + 1e-9 {
        // In the left pad, clear of the ghost images.
        let _ = ctx.fill_text(&fmt(z), PAD[0] - 4.0, py(z) + 3.5);
        z += 10.0;
    }
    ctx.set_text_align("center");
    let below = height - 5.0;
    let _ = ctx.fill_text("0", px(0.0), below);
    let _ = ctx.fill_text(&fmt(l1), px(l1), below);
    let _ = ctx.fill_text("x, z in radii", px(0.5 * l1), below);
    let gas = match view.gas {
        Gas::Uniform { u } if u > 0.0 => format!("gas ↑ u* {} (tint: where it blows)", fmt(u)),
        Gas::Spout { u, width } if u > 0.0 => format!("spout ↑ u* {}, {} wide", fmt(u), fmt(width)),
        _ => "no gas".to_string(),
    };
    ctx.set_font(if view.projector { "bold 12px sans-serif" } else { "11px sans-serif" });
    let _ = ctx.fill_text(&gas, 0.5 * width, 12.0);
    ctx.set_text_align("left");
}

/// The gas: a tinted band where it blows (the spout, or the whole width) and upward chevrons, up
/// to the drawn height `h`.
fn draw_gas(
    ctx: &CanvasRenderingContext2d,
    view: &View,
    h: f64,
    scale: f64,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
) {
    let l1 = view.cell[0];
    let (u, lo, hi) = match view.gas {
        Gas::None => return,
        Gas::Uniform { u } => (u, 0.0, l1),
        Gas::Spout { u, width } => (u, 0.5 * (l1 - width), 0.5 * (l1 + width)),
    };
    if u <= 0.0 {
        return;
    }
    // No pale colour on white in the projector profile: a stronger tint and solid chevrons.
    let (tint, chevron) = match view.projector {
        true => ("rgba(86, 180, 233, 0.32)", "rgb(0, 90, 150)"),
        false => ("rgba(86, 180, 233, 0.18)", "rgba(0, 114, 178, 0.55)"),
    };
    ctx.set_fill_style_str(tint);
    ctx.fill_rect(px(lo), py(h), scale * (hi - lo), scale * h);
    ctx.set_stroke_style_str(chevron);
    ctx.set_line_width(if view.projector { 2.5 } else { 1.5 });
    let x = 0.5 * (lo + hi);
    let mut z = 4.0;
    while z < h {
        ctx.begin_path();
        ctx.move_to(px(x - 0.8), py(z - 0.6));
        ctx.line_to(px(x), py(z));
        ctx.line_to(px(x + 0.8), py(z - 0.6));
        ctx.stroke();
        z += 8.0;
    }
}

/// Short trails: the mobile spheres' recent path, broken where a sphere wrapped around.
fn draw_trails(ctx: &CanvasRenderingContext2d, view: &View, px: &dyn Fn(f64) -> f64, py: &dyn Fn(f64) -> f64) {
    let (l1, l3) = (view.cell[0], view.cell[2]);
    ctx.set_stroke_style_str("rgba(0, 0, 0, 0.28)");
    ctx.set_line_width(1.0);
    ctx.begin_path();
    for i in 0..view.n_mobile {
        let mut prev: Option<(f64, f64)> = None;
        for frame in view.trails.iter().map(|f| f.as_slice()).chain(std::iter::once(view.positions)) {
            let Some(p) = frame.get(2 * i..2 * i + 2) else {
                prev = None;
                continue;
            };
            let (x, z) = (p[0] as f64, p[1] as f64);
            match prev {
                Some((x0, z0)) if (x - x0).abs() < 0.5 * l1 && (z - z0).abs() < 0.5 * l3 => ctx.line_to(px(x), py(z)),
                _ => ctx.move_to(px(x), py(z)),
            }
            prev = Some((x, z));
        }
    }
    ctx.stroke();
}

/// Velocity arrows: one radius of length per u_t, dark on a light halo (visible on every colour).
fn draw_arrows(
    ctx: &CanvasRenderingContext2d,
    view: &View,
    scale: f64,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
) {
    ctx.begin_path();
    for (p, v) in view.positions.chunks_exact(2).zip(view.velocities.chunks_exact(2)).take(view.n_mobile) {
        let (x, z, ux, uz) = (p[0] as f64, p[1] as f64, v[0] as f64, v[1] as f64);
        let speed = ux.hypot(uz);
        if speed < 1e-3 {
            continue;
        }
        let (x1, z1) = (x + ux, z + uz);
        ctx.move_to(px(x), py(z));
        ctx.line_to(px(x1), py(z1));
        let head = (0.35 * scale).clamp(2.0, 8.0) / scale;
        let (dx, dz) = (ux / speed, uz / speed);
        ctx.move_to(px(x1 - head * (dx + 0.6 * dz)), py(z1 - head * (dz - 0.6 * dx)));
        ctx.line_to(px(x1), py(z1));
        ctx.line_to(px(x1 - head * (dx - 0.6 * dz)), py(z1 - head * (dz + 0.6 * dx)));
    }
    ctx.set_stroke_style_str("rgba(255, 255, 255, 0.85)");
    ctx.set_line_width(3.0);
    ctx.stroke();
    ctx.set_stroke_style_str("#111111");
    ctx.set_line_width(1.2);
    ctx.stroke();
}
