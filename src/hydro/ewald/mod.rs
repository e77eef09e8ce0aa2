//! Far-field mobility: Beenakker's (1986) Ewald sum of the Rotne–Prager–Yamakawa tensor in a
//! triply periodic cell, thesis appendix 1.1 eqs 26–31, as checked in docs/MODEL.md §Far field.
//!
//! Units: sphere radius a = 1, mobility in 1/(6πμa) (an isolated sphere has mobility 1).
//! Cell L1 × L2 × L3 (x horizontal, y thin, z vertical). All centres lie in one plane y = const,
//! so by the mirror symmetry y → −y the in-plane (x, z) 2×2 blocks are exact. Matrices are
//! ordered x1, z1, x2, z2, … and stored dense, row-major.
//!
//! Structure of the sum (eq 26): real space Σ_γ M⁽¹⁾(r + r_γ) (eq 29) plus reciprocal space
//! (1/V) Σ_{k≠0} cos(k·r) M⁽²⁾(k) (eq 30), plus for the self block the constant
//! 1 − (6ξ − 40ξ³/3)/√π with γ = 0 excluded. An image closer than r = 2 uses the RPY overlap form
//! (1 − 9r/32) I + (3r/32) r̂r̂: the difference (overlap − far form) is added to its real-space
//! term, which is then evaluated as `overlap − (far − M⁽¹⁾)` with a series for the smooth
//! screened part `far − M⁽¹⁾`, so it is exact and stable down to r = 0.
//!
//! Per-cell work (cutoffs, reciprocal list, y-collapsed reciprocal coefficients, self block) is
//! done once in [`Ewald::new`]; moving particles only costs the per-pair sums.
//!
//! Files: `erfc` (eq 31), `real_space` (eq 29 and the real-space cutoff), `reciprocal`
//! (eq 30 and the reciprocal cutoff), `rpy` (the free-space RPY tensor the sum is of); this
//! file assembles them into the self block (eq 26a), pair blocks (eq 26c) and M∞. `spectral/`
//! applies the same M∞ matrix-free in O(N log N) (2-D spectral Ewald, [`Spectral`]).

mod erfc;
mod real_space;
mod reciprocal;
mod rpy;
mod spectral;

pub use erfc::{erf, erfc};
pub use rpy::rpy_block;
pub use spectral::{Spectral, SpectralMobility};

use crate::cell::{min_image, Cell};
use real_space::{real_ab, real_cutoff};
use reciprocal::Reciprocal;
use std::f64::consts::PI;

const SQRT_PI: f64 = 1.772_453_850_905_516;
const TWO_OVER_SQRT_PI: f64 = std::f64::consts::FRAC_2_SQRT_PI;

/// Beenakker Ewald sum of the RPY tensor (thesis eqs 26–31).
#[derive(Clone, Debug)]
pub struct Ewald {
    cell: Cell,
    vol: f64,
    xi: f64,
    tol: f64,
    /// Real-space cutoff radius (images with |r + r_γ| ≤ rc are summed).
    rc: f64,
    /// Wave vectors within the reciprocal cutoff and their coefficients (eq 30).
    recip: Reciprocal,
    self_in: [[f64; 2]; 2],
}

impl Ewald {
    /// Ewald sum for `cell` with the thesis default ξ = √π / V^(1/3); cutoffs chosen so the
    /// truncation error of each entry is below `tol` (absolute).
    pub fn new(cell: Cell, tol: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        let xi = PI.sqrt() / (cell.l[0] * cell.l[1] * cell.l[2]).cbrt();
        Ewald::with_xi(cell, tol, xi)
    }

    /// Like [`Ewald::new`] but with the splitting parameter ξ chosen to minimise the estimated
    /// per-pair cost (real-space terms are ~30× dearer than y-collapsed reciprocal ones).
    /// Same matrix as any other ξ to within `tol`.
    pub fn new_fast(cell: Cell, tol: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        let xi0 = PI.sqrt() / (cell.l[0] * cell.l[1] * cell.l[2]).cbrt();
        let mut best: Option<(f64, Ewald)> = None;
        for f in [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0] {
            let e = Ewald::with_xi(cell, tol, f * xi0)?;
            let c = e.cost_estimate();
            if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                best = Some((c, e));
            }
        }
        Ok(best.expect("candidates").1)
    }

    /// Ewald sum with a given splitting parameter ξ > 0 (any ξ gives the same matrix to `tol`).
    pub fn with_xi(cell: Cell, tol: f64, xi: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        if !(tol.is_finite() && tol > 0.0) {
            return Err(format!("tolerance must be finite and > 0, got {tol}"));
        }
        if !(xi.is_finite() && xi > 0.0) {
            return Err(format!("xi must be finite and > 0, got {xi}"));
        }
        let [l1, l2, l3] = cell.l;
        let vol = l1 * l2 * l3;
        let rc = real_cutoff(&cell, xi, tol / 2.0);
        let recip = Reciprocal::new(&cell, xi, vol, tol / 2.0);
        let mut e = Ewald { cell, vol, xi, tol, rc, recip, self_in: [[0.0; 2]; 2] };
        // Self block, eq 26a: 1 − (6ξ − 40ξ³/3)/√π + Σ_{γ≠0} M⁽¹⁾(r_γ) + (1/V) Σ_{k≠0} M⁽²⁾(k).
        let s = 1.0 - (6.0 * xi - 40.0 * xi * xi * xi / 3.0) / SQRT_PI;
        let mut buf = Vec::new();
        let re = e.real_inplane(0.0, 0.0, true);
        let rk = e.recip.inplane(&cell, 0.0, 0.0, &mut buf);
        e.self_in = [[s + re[0] + rk[0], re[1] + rk[1]], [re[1] + rk[1], s + re[2] + rk[2]]];
        Ok(e)
    }

    /// Splitting parameter ξ.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// The periodic cell.
    pub fn cell(&self) -> Cell {
        self.cell
    }
    /// Requested absolute tolerance.
    pub fn tol(&self) -> f64 {
        self.tol
    }
    /// Real-space cutoff radius rc and reciprocal cutoff kc.
    pub fn cutoffs(&self) -> (f64, f64) {
        (self.rc, self.recip.kc)
    }
    /// Number of stored half-space reciprocal vectors.
    pub fn n_kvecs(&self) -> usize {
        self.recip.kvecs.len()
    }

    /// Estimated per-pair cost in units of one y-collapsed reciprocal term.
    fn cost_estimate(&self) -> f64 {
        let real = 4.0 * PI / 3.0 * self.rc.powi(3) / self.vol / 2.0;
        let recip: usize = self.recip.m3len.iter().sum();
        30.0 * real + recip as f64 + 2.0 * (self.recip.m3len.len() + self.recip.m3max) as f64
    }

    /// In-plane self mobility [[xx, xz], [zx, zz]] (eq 26a): self term
    /// 1 − (6ξ − 40ξ³/3)/√π, the sphere's own images and the reciprocal sum.
    pub fn self_block(&self) -> [[f64; 2]; 2] {
        self.self_in
    }

    /// In-plane pair block for separation (dx, dz) between two distinct spheres in the plane
    /// y = 0 (eq 26c, all images; overlapping images use the RPY overlap form).
    pub fn pair_block(&self, dx: f64, dz: f64) -> [[f64; 2]; 2] {
        let mut buf = Vec::new();
        self.pair_block_buf(dx, dz, &mut buf)
    }

    fn pair_block_buf(&self, dx: f64, dz: f64, buf: &mut Vec<f64>) -> [[f64; 2]; 2] {
        let dx = min_image(dx, self.cell.l[0]);
        let dz = min_image(dz, self.cell.l[2]);
        let re = self.real_inplane(dx, dz, false);
        let rk = self.recip.inplane(&self.cell, dx, dz, buf);
        let xz = re[1] + rk[1];
        [[re[0] + rk[0], xz], [xz, re[2] + rk[2]]]
    }

    /// Full 2N × 2N in-plane mobility for positions [[x, z]; N], row-major, order x1, z1, x2, …
    pub fn mobility(&self, pos: &[[f64; 2]]) -> Vec<f64> {
        let mut buf = Vec::new();
        assemble(pos, self.self_in, |dx, dz| self.pair_block_buf(dx, dz, &mut buf))
    }

    /// Full 3 × 3 Ewald pair block for a general 3-D separation d (eq 26c; brute-force sums
    /// over the 3-D image and half-space reciprocal lists). For testing the y-decoupling and
    /// the in-plane fast path.
    pub fn pair_block_3d(&self, d: [f64; 3]) -> [[f64; 3]; 3] {
        let [l1, l2, l3] = self.cell.l;
        let d = self.cell.min_image_3d(d);
        let rc = self.rc;
        let mut m = [[0.0; 3]; 3];
        let range = |c: f64, l: f64, w: f64| ((-w - c) / l).ceil() as i64..=((w - c) / l).floor() as i64;
        for n1 in range(d[0], l1, rc) {
            let x = d[0] + n1 as f64 * l1;
            for n2 in range(d[1], l2, rc) {
                let y = d[1] + n2 as f64 * l2;
                for n3 in range(d[2], l3, rc) {
                    let z = d[2] + n3 as f64 * l3;
                    let r2 = x * x + y * y + z * z;
                    if r2 > rc * rc {
                        continue;
                    }
                    let r = r2.sqrt();
                    let (a, b) = real_ab(self.xi, r);
                    let v = [x, y, z];
                    for (i, row) in m.iter_mut().enumerate() {
                        row[i] += a;
                        if r2 > 0.0 {
                            for (j, e) in row.iter_mut().enumerate() {
                                *e += b * v[i] * v[j] / r2;
                            }
                        }
                    }
                }
            }
        }
        for kv in &self.recip.kvecs {
            let k2 = kv[0] * kv[0] + kv[1] * kv[1] + kv[2] * kv[2];
            let c = 2.0 * kv[3] * (kv[0] * d[0] + kv[1] * d[1] + kv[2] * d[2]).cos();
            for (i, row) in m.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    let delta = if i == j { 1.0 } else { 0.0 };
                    *e += c * (delta - kv[i] * kv[j] / k2);
                }
            }
        }
        m
    }
}

/// The sides must be finite and positive (a `Cell` built by hand may not be).
fn check_cell(cell: Cell) -> Result<(), String> {
    if cell.l.iter().all(|l| l.is_finite() && *l > 0.0) {
        Ok(())
    } else {
        Err(format!("cell sides must be finite and > 0, got {:?}", cell.l))
    }
}

/// Assemble the symmetric 2N × 2N in-plane mobility from a self block and a pair function.
pub(crate) fn assemble(
    pos: &[[f64; 2]],
    self_b: [[f64; 2]; 2],
    mut pair: impl FnMut(f64, f64) -> [[f64; 2]; 2],
) -> Vec<f64> {
    let n = pos.len();
    let w = 2 * n;
    let mut m = vec![0.0; w * w];
    for i in 0..n {
        for (a, row) in self_b.iter().enumerate() {
            for (b, v) in row.iter().enumerate() {
                m[(2 * i + a) * w + 2 * i + b] = *v;
            }
        }
        for j in i + 1..n {
            let p = pair(pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]);
            for (a, row) in p.iter().enumerate() {
                for (b, v) in row.iter().enumerate() {
                    m[(2 * i + a) * w + 2 * j + b] = *v;
                    m[(2 * j + b) * w + 2 * i + a] = *v;
                }
            }
        }
    }
    m
}
