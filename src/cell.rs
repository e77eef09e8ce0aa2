//! The triply periodic cell L1 × L2 × L3 (x horizontal, y thin, z up); centres move in the
//! x–z plane (MODEL.md "Units and geometry").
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

    /// Minimum-image in-plane separation b − a.
    pub fn separation(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        let mut d = [b[0] - a[0], b[1] - a[1]];
        d[0] -= self.l[0] * (d[0] / self.l[0]).round();
        d[1] -= self.l[2] * (d[1] / self.l[2]).round();
        d
    }

    /// Whether an in-plane point lies inside [0, L1] × [0, L3].
    pub fn contains(&self, p: [f64; 2]) -> bool {
        p[0] >= 0.0 && p[0] <= self.l[0] && p[1] >= 0.0 && p[1] <= self.l[2]
    }
}
