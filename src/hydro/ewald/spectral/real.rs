//! Real-space part of the spectral Ewald sum: the screened eq 29 kernel (with the RPY overlap
//! form below r = 2, `real_ab`) of every in-plane pair image within the cutoff, its y-images
//! folded in (the radial table), stored as a symmetric list of 2×2 blocks for one set of
//! positions.

use super::table::RadialTable;
use crate::cell::Cell;
use crate::neighbors::pairs_in_plane;

/// Pair blocks [xx, xz, zz] of pairs (i, j), i < j; a pair has one entry per in-plane image
/// within the cutoff (several only in a cell narrower than twice the cutoff).
pub(super) struct RealBlocks {
    pairs: Vec<[u32; 2]>,
    blocks: Vec<[f64; 3]>,
}

impl RealBlocks {
    /// Blocks for `pos` (finite; wrapped or not) by cell lists with cutoff `rc`.
    pub(super) fn new(cell: &Cell, table: &RadialTable, rc: f64, pos: &[[f64; 2]]) -> Result<RealBlocks, String> {
        if u32::try_from(pos.len()).is_err() {
            return Err(format!("{} spheres exceed the spectral Ewald index range", pos.len()));
        }
        let found = pairs_in_plane(cell, pos, rc).map_err(|e| e.to_string())?;
        let mut pairs = Vec::with_capacity(found.len());
        let mut blocks = Vec::with_capacity(found.len());
        for p in &found {
            let [dx, _, dz] = p.d;
            let rho2 = dx * dx + dz * dz;
            let (a, b) = table.eval(rho2.sqrt());
            // b(ρ) ρ̂ρ̂ vanishes at ρ = 0 (coincident centres), where ρ̂ is undefined.
            let c = if rho2 > 0.0 { b / rho2 } else { 0.0 };
            pairs.push([p.i as u32, p.j as u32]);
            blocks.push([a + c * dx * dx, c * dx * dz, a + c * dz * dz]);
        }
        Ok(RealBlocks { pairs, blocks })
    }

    /// y += R x (both triangles).
    pub(super) fn apply(&self, x: &[f64], y: &mut [f64]) {
        for (&[i, j], b) in self.pairs.iter().zip(&self.blocks) {
            let (i, j) = (2 * i as usize, 2 * j as usize);
            let (xi0, xi1, xj0, xj1) = (x[i], x[i + 1], x[j], x[j + 1]);
            y[i] += b[0] * xj0 + b[1] * xj1;
            y[i + 1] += b[1] * xj0 + b[2] * xj1;
            y[j] += b[0] * xi0 + b[1] * xi1;
            y[j + 1] += b[1] * xi0 + b[2] * xi1;
        }
    }
}
