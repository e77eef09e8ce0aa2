//! How large the cell is drawn: the canvas takes the largest box the window gives it, with one
//! uniform scale (the cell's aspect kept) and its pixels at the screen's devicePixelRatio, so the
//! spheres stay round and crisp on a projector and a phone alike (PhET's layout bounds scaled
//! uniformly to the window). Plain numbers, tested natively; the shell measures and applies.

/// Room around the cell in CSS pixels: the z ticks on the left, the x ticks below, the gas
/// caption above (left, right, top, bottom). The renderer draws with the same.
pub const PAD: [f64; 4] = [26.0, 14.0, 18.0, 18.0];

/// Window width (CSS px) at and below which the page is one column (a phone): the breakpoint of
/// web/style.css's narrowest media query.
pub const ONE_COLUMN: f64 = 700.0;

/// The share of the window's width the cell column may take beside the side panels.
pub const WIDE_SHARE: f64 = 0.5;
/// Space kept below the cell (CSS px) so that its bottom edge is on the screen.
pub const BOTTOM_GAP: f64 = 12.0;
/// The smallest box the cell is fitted into (CSS px), however small the window.
pub const MIN_BOX: [f64; 2] = [160.0, 240.0];
/// Page padding at one column (CSS px; `main`'s padding there).
pub const PHONE_PADDING: f64 = 8.0;

/// The ghost images' margin around the cell (radii), shown when they are on.
pub fn ghost_margin(l1: f64, ghosts: bool) -> f64 {
    if ghosts {
        (0.25 * l1).min(6.0)
    } else {
        0.0
    }
}

/// Pixels per radius when a cell of `l1 × l3` radii with `margin` radii around it is drawn into
/// `[width, height]` CSS px.
pub fn scale(l1: f64, l3: f64, margin: f64, [width, height]: [f64; 2]) -> f64 {
    let [left, right, top, bottom] = PAD;
    ((width - left - right) / (l1 + 2.0 * margin)).min((height - top - bottom) / (l3 + 2.0 * margin)).max(0.0)
}

/// What the page gives the cell view, in CSS px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub width: f64,
    pub height: f64,
    /// Where the cell canvas starts on the page (its top, document coordinates).
    pub top: f64,
    /// Two cells side by side (a comparison).
    pub comparing: bool,
}

/// The box the cell canvas may fill: at one column the page's width (the cell fills it; taller
/// cells scroll), else its share of the width beside the panels and the height from its top to
/// the window's bottom edge; a comparison halves the width.
pub fn available(w: Window) -> [f64; 2] {
    let share = if w.width <= ONE_COLUMN { 1.0 } else { WIDE_SHARE };
    let pad = if w.width <= ONE_COLUMN { 2.0 * PHONE_PADDING } else { 0.0 };
    let mut width = share * w.width - pad;
    if w.comparing {
        width = 0.5 * (width - 6.0);
    }
    let height = if w.width <= ONE_COLUMN { f64::INFINITY } else { w.height - w.top - BOTTOM_GAP };
    [width.max(MIN_BOX[0]), height.max(MIN_BOX[1])]
}

/// The canvas's CSS size for a cell of `l1 × l3` radii (with `margin` radii of ghosts) in the
/// box `avail`: the box's width or height, whichever binds, the other from the aspect. An
/// unbounded height (one column) is set by the width.
pub fn canvas_size(l1: f64, l3: f64, margin: f64, avail: [f64; 2]) -> [f64; 2] {
    let [left, right, top, bottom] = PAD;
    let s = scale(l1, l3, margin, avail);
    [(s * (l1 + 2.0 * margin) + left + right).floor(), (s * (l3 + 2.0 * margin) + top + bottom).floor()]
}

/// The canvas's pixel size for a CSS size at `dpr` device pixels per CSS pixel (at least 1 × 1).
pub fn pixels([w, h]: [f64; 2], dpr: f64) -> [u32; 2] {
    let dpr = if dpr.is_finite() && dpr > 0.0 { dpr.min(4.0) } else { 1.0 };
    [((w * dpr).round() as u32).max(1), ((h * dpr).round() as u32).max(1)]
}

/// Room kept above the highest sphere when the view is fitted to the bed (radii).
pub const BED_HEADROOM: f64 = 6.0;
/// The fitted view's height moves in steps of this many radii (the z ticks' spacing).
pub const BED_STEP: f64 = 10.0;
/// A fitted view that would show this share of the cell or more shows all of it.
pub const WHOLE_SHARE: f64 = 0.8;
/// How long (ms) the bed must stay a step lower before the view shrinks to it.
pub const SHRINK_AFTER_MS: f64 = 2000.0;

/// The highest sphere centre of a frame's x, z pairs (mobile and fixed), or `None` without one.
pub fn z_top(positions: &[f32]) -> Option<f64> {
    positions.chunks_exact(2).map(|p| p[1] as f64).filter(|z| z.is_finite()).reduce(f64::max)
}

/// The height of the cell (radii from its floor) that holds a bed whose highest sphere centre is
/// at `z_top`, with [`BED_HEADROOM`] above it, rounded up to a [`BED_STEP`]: the whole cell `l3`
/// when that is [`WHOLE_SHARE`] of it or more (a bed that fills the cell, a riser's spheres that
/// wrap through the top) or when there is no sphere.
pub fn bed_height(l3: f64, z_top: Option<f64>) -> f64 {
    match z_top {
        Some(z) => {
            let h = ((z + 1.0 + BED_HEADROOM) / BED_STEP).ceil() * BED_STEP;
            if h >= WHOLE_SHARE * l3 {
                l3
            } else {
                h.max(BED_STEP)
            }
        }
        None => l3,
    }
}

/// The view fitted to the bed: the part of the cell from its floor up to the bed's top and some
/// room above, so that a bed in a tall cell is drawn large (the bubbling preset's 80-tall cell
/// holds its bed in the lower 40 %). It grows at once when the bed rises and shrinks a step only
/// after the bed has stayed lower for [`SHRINK_AFTER_MS`], so it does not breathe with each bubble.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BedView {
    shown: Option<f64>,
    lower_since: Option<f64>,
}

impl BedView {
    /// Follows a new frame of a cell `l3` tall whose highest sphere is at `z_top`, at time `now`
    /// (ms); without `may_shrink` (a clip being recorded keeps its size) it only grows. Returns
    /// the height now shown.
    pub fn follow(&mut self, l3: f64, z_top: Option<f64>, now: f64, may_shrink: bool) -> f64 {
        let target = bed_height(l3, z_top);
        match self.shown {
            Some(shown) if target < shown && !may_shrink => self.lower_since = None,
            Some(shown) if target < shown => {
                let since = *self.lower_since.get_or_insert(now);
                if now - since >= SHRINK_AFTER_MS {
                    self.shown = Some(target);
                    self.lower_since = None;
                }
            }
            _ => {
                self.shown = Some(target);
                self.lower_since = None;
            }
        }
        self.height(l3, z_top)
    }

    /// The height to draw a frame of a cell `l3` tall whose highest sphere is at `z_top` (a live
    /// frame or a replayed one): the followed height, never so low that a sphere is cut off.
    pub fn height(&self, l3: f64, z_top: Option<f64>) -> f64 {
        self.shown.unwrap_or(l3).max(bed_height(l3, z_top)).min(l3)
    }

    /// Forgets the bed (a new run): the next frame sets the view.
    pub fn reset(&mut self) {
        *self = BedView::default();
    }
}
