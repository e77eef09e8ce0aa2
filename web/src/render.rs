//! Draws the periodic cell and its spheres on a 2-D canvas.
use web_sys::CanvasRenderingContext2d;

/// Colour-blind-safe palette (Okabe–Ito).
pub const MOBILE: &str = "#0072B2";
pub const FIXED: &str = "#7f7f7f";

/// Draws the cell `[L1, L2, L3]` scaled into the canvas, z up, with spheres of radius 1 wrapped
/// across the periodic edges. `positions` holds x, z of the mobile spheres then the fixed ones.
pub fn draw_cell(
    ctx: &CanvasRenderingContext2d,
    width: f64,
    height: f64,
    cell: [f64; 3],
    positions: &[f32],
    n_mobile: usize,
) {
    let (l1, l3) = (cell[0], cell[2]);
    let pad = 8.0;
    let scale = ((width - 2.0 * pad) / l1).min((height - 2.0 * pad) / l3);
    let (ox, oy) = ((width - scale * l1) / 2.0, (height - scale * l3) / 2.0);
    ctx.set_fill_style_str("#ffffff");
    ctx.fill_rect(0.0, 0.0, width, height);
    ctx.save();
    ctx.begin_path();
    ctx.rect(ox, oy, scale * l1, scale * l3);
    ctx.clip();
    for (i, p) in positions.chunks_exact(2).enumerate() {
        ctx.set_fill_style_str(if i < n_mobile { MOBILE } else { FIXED });
        let (x, z) = (p[0] as f64, p[1] as f64);
        for sx in [-l1, 0.0, l1] {
            for sz in [-l3, 0.0, l3] {
                let (cx, cz) = (x + sx, z + sz);
                if cx < -1.0 || cx > l1 + 1.0 || cz < -1.0 || cz > l3 + 1.0 {
                    continue;
                }
                ctx.begin_path();
                let _ = ctx.arc(ox + scale * cx, oy + scale * (l3 - cz), scale, 0.0, std::f64::consts::TAU);
                ctx.fill();
            }
        }
    }
    ctx.restore();
    ctx.set_stroke_style_str("#222222");
    ctx.set_line_width(1.5);
    ctx.stroke_rect(ox, oy, scale * l1, scale * l3);
}
