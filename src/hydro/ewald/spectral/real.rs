//! Real-space part of the spectral Ewald sum: the screened eq 29 kernel (with the RPY overlap
//! form below r = 2, `real_ab`) of every in-plane pair image within the cutoff, its y-images
//! folded in (the radial table), stored for one set of positions as the upper triangle of a
//! block-sparse matrix by rows. At tolerances from [`SINGLE_FROM`] up the blocks are held in
//! single precision: every apply streams them, and rounding them (relative 6e-8) perturbs M∞
//! by a few hundredths of the tolerance while it stays a fixed, symmetric linear operator.

use super::table::RadialTable;
use crate::cell::Cell;
use crate::neighbors::{visit_pairs_in_plane, Pair};

/// The finest spectral tolerance whose real-space blocks are held in single
/// precision (their rounding, ≤ 6e-8 of each block, is then ≤ 0.06 of the tolerance).
pub(super) const SINGLE_FROM: f64 = 1e-6;

/// Pair blocks [xx, xz, zz] of pairs (i, j), i < j, row i's from `start[i]` to `start[i + 1]`;
/// a pair has one entry per in-plane image within the cutoff (several only in a cell narrower
/// than twice the cutoff).
pub(super) struct RealBlocks {
    start: Vec<u32>,
    cols: Vec<u32>,
    blocks: Blocks,
}

enum Blocks {
    Single(Vec<[f32; 3]>),
    Double(Vec<[f64; 3]>),
}

impl RealBlocks {
    /// Blocks for `pos` (finite; wrapped or not) by cell lists with cutoff `rc`, in single
    /// precision if `single`.
    pub(super) fn new(
        cell: &Cell,
        table: &RadialTable,
        rc: f64,
        pos: &[[f64; 2]],
        single: bool,
    ) -> Result<RealBlocks, String> {
        if u32::try_from(pos.len()).is_err() {
            return Err(format!("{} spheres exceed the spectral Ewald index range", pos.len()));
        }
        let block = |p: &Pair| {
            let [dx, _, dz] = p.d;
            let rho2 = dx * dx + dz * dz;
            let (a, b) = table.eval(rho2.sqrt());
            // b(ρ) ρ̂ρ̂ vanishes at ρ = 0 (coincident centres), where ρ̂ is undefined.
            let c = if rho2 > 0.0 { b / rho2 } else { 0.0 };
            [a + c * dx * dx, c * dx * dz, a + c * dz * dz]
        };
        // The search hands the pairs over by increasing i: rows fill as they come.
        let mut start = vec![0u32; pos.len() + 1];
        let mut cols = Vec::new();
        let (mut single_blocks, mut double_blocks) = (Vec::new(), Vec::new());
        let mut overflow = false;
        visit_pairs_in_plane(cell, pos, rc, |p| {
            overflow |= cols.len() >= u32::MAX as usize;
            cols.push(p.j as u32);
            start[p.i + 1] = cols.len() as u32;
            let b = block(&p);
            if single {
                single_blocks.push(b.map(|v| v as f32));
            } else {
                double_blocks.push(b);
            }
        })
        .map_err(|e| e.to_string())?;
        if overflow {
            return Err(format!("{} real-space pairs exceed the spectral Ewald index range", cols.len()));
        }
        // Rows without pairs end where the row before them does.
        for i in 0..pos.len() {
            start[i + 1] = start[i + 1].max(start[i]);
        }
        let blocks = if single { Blocks::Single(single_blocks) } else { Blocks::Double(double_blocks) };
        Ok(RealBlocks { start, cols, blocks })
    }

    /// y += R x (both triangles).
    pub(super) fn apply(&self, x: &[f64], y: &mut [f64]) {
        // At the CPU's vector width (pulp: AVX2 where present).
        pulp::Arch::new().dispatch(
            #[inline(always)]
            || match &self.blocks {
                Blocks::Single(b) => self.apply_rows(b, x, y),
                Blocks::Double(b) => self.apply_rows(b, x, y),
            },
        );
    }

    #[inline(always)]
    fn apply_rows<T: Copy + Into<f64>>(&self, blocks: &[[T; 3]], x: &[f64], y: &mut [f64]) {
        for (i, row) in self.start.windows(2).enumerate() {
            let range = row[0] as usize..row[1] as usize;
            let (xi0, xi1) = (x[2 * i], x[2 * i + 1]);
            let (mut yi0, mut yi1) = (0.0, 0.0);
            for (&j, b) in self.cols[range.clone()].iter().zip(&blocks[range]) {
                let j = 2 * j as usize;
                let [b0, b1, b2] = b.map(Into::into);
                let (xj0, xj1) = (x[j], x[j + 1]);
                yi0 += b0 * xj0 + b1 * xj1;
                yi1 += b1 * xj0 + b2 * xj1;
                y[j] += b0 * xi0 + b1 * xi1;
                y[j + 1] += b1 * xi0 + b2 * xi1;
            }
            y[2 * i] += yi0;
            y[2 * i + 1] += yi1;
        }
    }
}
