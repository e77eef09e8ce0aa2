//! The triply periodic cell L1 × L2 × L3 (x horizontal, y thin, z up); centres move in the
//! x–z plane (docs/MODEL.md §Units and geometry).
use crate::error::{Error, Result};

/// Periodic cell; lengths in sphere radii.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    pub l: [f64; 3],
}

impl Cell {
    /// A cell with positive, finite sides.
    pub fn new(l: [f64; 3]) -> Result<Self> {
        for (i, &li) in l.iter().enumerate() {
            if !li.is_finite() || li <= 0.0 {
                return Err(Error::invalid(
                    format!("cell[{i}]"),
                    format!("must be a positive finite length, got {li}"),
                ));
            }
        }
        Ok(Cell { l })
    }

    pub fn width(&self) -> f64 {
        self.l[0]
    }

    pub fn height(&self) -> f64 {
        self.l[2]
    }

    /// Wraps an in-plane position into [0, L1) × [0, L3).
    pub fn wrap(&self, p: [f64; 2]) -> [f64; 2] {
        [p[0].rem_euclid(self.l[0]), p[1].rem_euclid(self.l[2])]
    }

    /// Minimum-image in-plane separation b − a (each component by [`min_image`]).
    pub fn separation(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        [min_image(b[0] - a[0], self.l[0]), min_image(b[1] - a[1], self.l[2])]
    }

    /// Minimum-image 3-D separation: each component of `d` reduced by [`min_image`].
    pub fn min_image_3d(&self, d: [f64; 3]) -> [f64; 3] {
        [min_image(d[0], self.l[0]), min_image(d[1], self.l[1]), min_image(d[2], self.l[2])]
    }

    /// Whether an in-plane point lies inside [0, L1] × [0, L3].
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[0] >= 0.0 && p[0] <= self.l[0] && p[1] >= 0.0 && p[1] <= self.l[2]
    }
}

/// The minimum-image rule of the periodic cell, for one component (every user shares it):
/// `d` reduced by a whole number of periods `l` into [−l/2, l/2]. A value already in
/// [−l/2, l/2] is returned unchanged, so a separation of exactly half a period keeps its sign.
/// Otherwise the result is `d − l·round(d/l)` bit for bit: for l/2 < |d| < 3l/2, round(d/l) = ±1
/// and `d ∓ l` is the same arithmetic without the `round` call (a libm call on baseline x86-64;
/// this path covers every separation of two wrapped positions). The two differ only at the ties
/// |d| = l/2 and |d| = 3l/2, where both results are minimum images, and for d = −0
/// (tests/core/neighbors.rs checks this).
#[inline]
pub fn min_image(d: f64, l: f64) -> f64 {
    let h = 0.5 * l;
    if d > h {
        if d <= 3.0 * h {
            d - l
        } else {
            d - l * (d / l).round()
        }
    } else if d < -h {
        if d >= -3.0 * h {
            d + l
        } else {
            d - l * (d / l).round()
        }
    } else {
        d
    }
}
