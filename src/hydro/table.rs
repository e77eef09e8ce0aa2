//! Tabulated periodic in-plane pair tensor (docs/MODEL.md §Far field, the pair table).
//!
//! The Ewald pair block M(d) of [`Ewald::pair_block`] (thesis eq 26c) depends only on the
//! in-plane separation d = (dx, dz). We split M(d) = N(d) + S(d), where the near part N is the
//! free-space RPY tensor of the minimum image (x and z) and of its y-images n2 = −ny…ny
//! (overlap form for r < 2), and S is the smooth rest. S is tabulated once per cell on a grid
//! over the fundamental quadrant 0 ≤ dx ≤ L1/2, 0 ≤ dz ≤ L3/2 (S_xx, S_zz are even in dx and
//! in dz, S_xz odd in each) with values and 6th-order finite-difference derivatives, and
//! interpolated by bicubic Hermite; N is added back exactly at evaluation.

use super::ewald::{assemble, rpy_block, Ewald};
use crate::cell::{min_image, Cell};

/// Padding nodes beyond the quadrant for the 7-point derivative stencils.
const PAD: usize = 3;
/// 6th-order central first-derivative weights for offsets 1, 2, 3 (antisymmetric).
const FD: [f64; 3] = [0.75, -0.15, 1.0 / 60.0];

/// Default grid spacing (radii), the scene's (`parameters::SPACING`): max abs error ≈ 3e-7 in
/// the 17.5 × 2 × 50 cell (measured against the direct sum at 1e-12; 0.5 → 5e-6, 0.1 → 8e-9),
/// ~4000 Ewald evaluations.
pub const DEFAULT_SPACING: f64 = crate::parameters::SPACING.default;

/// Periodic pair tensor table for one cell geometry (see module doc).
#[derive(Clone, Debug)]
pub struct PairTable {
    cell: Cell,
    ny: i64,
    n1: usize,
    n3: usize,
    h1: f64,
    h3: f64,
    /// Per grid cell (i, k), i-major: for comp in [xx, xz, zz] the 16 monomial coefficients
    /// A[m][n] of the bicubic Hermite interpolant S ≈ Σ A[m][n] tᵐ sⁿ on the unit cell.
    coef: Vec<[f64; 48]>,
    self_b: [[f64; 2]; 2],
}

/// Near part N(d): RPY of the given (minimum-image) in-plane separation and of its y-images
/// n2 = −ny…ny, as [xx, xz, zz].
fn near(dx: f64, dz: f64, l2: f64, ny: i64) -> [f64; 3] {
    let b = rpy_block(dx, 0.0, dz);
    let mut s = [b[0][0], b[0][1], b[1][1]];
    for n in 1..=ny {
        let b = rpy_block(dx, n as f64 * l2, dz);
        s[0] += 2.0 * b[0][0];
        s[1] += 2.0 * b[0][1];
        s[2] += 2.0 * b[1][1];
    }
    s
}

/// Default number of y-image layers in the near part: all images with |n2 L2| < 4.
fn default_ny(l2: f64) -> i64 {
    ((4.0 / l2).ceil() as i64 - 1).clamp(0, 8)
}

impl PairTable {
    /// Build the table from `ewald` with grid spacing ≤ `spacing` (in radii), default near
    /// part (y-images with |n2 L2| < 4). Cost: one Ewald pair sum per grid node.
    pub fn new(ewald: &Ewald, spacing: f64) -> PairTable {
        let ny = default_ny(ewald.cell().l[1]);
        PairTable::with_y_images(ewald, spacing, ny)
    }

    /// As [`PairTable::new`] with an explicit number `ny` of y-image layers in the near part
    /// (ny = 0: nearest image only).
    pub fn with_y_images(ewald: &Ewald, spacing: f64, ny: i64) -> PairTable {
        let cell = ewald.cell();
        let [l1, l2, l3] = cell.l;
        let spacing = if spacing.is_finite() && spacing > 0.0 { spacing } else { 0.1 };
        let n1 = ((0.5 * l1 / spacing).ceil() as usize).max(1);
        let n3 = ((0.5 * l3 / spacing).ceil() as usize).max(1);
        let (h1, h3) = (0.5 * l1 / n1 as f64, 0.5 * l3 / n3 as f64);
        let ny = ny.max(0);
        // Smooth part on the padded grid ix, iz in 0..=n+PAD (negative side by symmetry).
        let (w1, w3) = (n1 + PAD + 1, n3 + PAD + 1);
        let mut s = vec![[0.0; 3]; w1 * w3];
        for ix in 0..w1 {
            for iz in 0..w3 {
                let (dx, dz) = (ix as f64 * h1, iz as f64 * h3);
                let m = ewald.pair_block(dx, dz);
                let nr = near(dx, dz, l2, ny);
                s[ix * w3 + iz] = [m[0][0] - nr[0], m[0][1] - nr[1], m[1][1] - nr[2]];
            }
        }
        // Value at signed grid offsets, using S_xx, S_zz even and S_xz odd in dx and dz.
        let at = |ix: i64, iz: i64, c: usize| -> f64 {
            let v = s[ix.unsigned_abs() as usize * w3 + iz.unsigned_abs() as usize][c];
            if c == 1 && (ix < 0) != (iz < 0) {
                -v
            } else {
                v
            }
        };
        let mut data = vec![[0.0; 12]; (n1 + 1) * (n3 + 1)];
        for ix in 0..=n1 as i64 {
            for iz in 0..=n3 as i64 {
                let node = &mut data[ix as usize * (n3 + 1) + iz as usize];
                for c in 0..3 {
                    let (mut fx, mut fz, mut fxz) = (0.0, 0.0, 0.0);
                    for (o, wo) in (1..=PAD as i64).zip(FD) {
                        fx += wo * (at(ix + o, iz, c) - at(ix - o, iz, c));
                        fz += wo * (at(ix, iz + o, c) - at(ix, iz - o, c));
                        for (p, wp) in (1..=PAD as i64).zip(FD) {
                            fxz += wo
                                * wp
                                * (at(ix + o, iz + p, c) - at(ix - o, iz + p, c) - at(ix + o, iz - p, c)
                                    + at(ix - o, iz - p, c));
                        }
                    }
                    node[4 * c] = at(ix, iz, c);
                    node[4 * c + 1] = fx;
                    node[4 * c + 2] = fz;
                    node[4 * c + 3] = fxz;
                }
            }
        }
        // Hermite → monomial: (p0, p1, d0, d1) ↦ (a0, a1, a2, a3).
        const HM: [[f64; 4]; 4] =
            [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [-3.0, 3.0, -2.0, -1.0], [2.0, -2.0, 1.0, 1.0]];
        let mut coef = vec![[0.0; 48]; n1 * n3];
        for i in 0..n1 {
            for k in 0..n3 {
                let nd = |a: usize, b: usize| &data[(i + a) * (n3 + 1) + k + b];
                for c in 0..3 {
                    // F[x-role][z-role], roles (p0, p1, d0, d1).
                    let mut f = [[0.0; 4]; 4];
                    for a in 0..2 {
                        for b in 0..2 {
                            let v = &nd(a, b)[4 * c..4 * c + 4];
                            f[a][b] = v[0];
                            f[2 + a][b] = v[1];
                            f[a][2 + b] = v[2];
                            f[2 + a][2 + b] = v[3];
                        }
                    }
                    let out = &mut coef[i * n3 + k][16 * c..16 * c + 16];
                    for m in 0..4 {
                        for n in 0..4 {
                            let mut acc = 0.0;
                            for (a, fa) in f.iter().enumerate() {
                                for (b, fab) in fa.iter().enumerate() {
                                    acc += HM[m][a] * fab * HM[n][b];
                                }
                            }
                            out[4 * m + n] = acc;
                        }
                    }
                }
            }
        }
        PairTable { cell, ny, n1, n3, h1, h3, coef, self_b: ewald.self_block() }
    }

    /// Grid spacings (h1, h3) actually used.
    pub fn spacing(&self) -> (f64, f64) {
        (self.h1, self.h3)
    }

    /// Memory held by the table, in bytes.
    pub fn bytes(&self) -> usize {
        self.coef.len() * std::mem::size_of::<[f64; 48]>()
    }

    /// In-plane self block (exact, from the Ewald sum).
    pub fn self_block(&self) -> [[f64; 2]; 2] {
        self.self_b
    }

    /// Interpolated in-plane pair block for separation (dx, dz) (any values; reduced to the
    /// minimum image), exact near part added back.
    pub fn pair_block(&self, dx: f64, dz: f64) -> [[f64; 2]; 2] {
        let [l1, l2, l3] = self.cell.l;
        let dx = min_image(dx, l1);
        let dz = min_image(dz, l3);
        let nr = near(dx, dz, l2, self.ny);
        let (u, v) = (dx.abs() / self.h1, dz.abs() / self.h3);
        let i = (u as usize).min(self.n1 - 1);
        let k = (v as usize).min(self.n3 - 1);
        let (t, s) = (u - i as f64, v - k as f64);
        let a = &self.coef[i * self.n3 + k];
        let mut out = [0.0; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let q = |m: usize| {
                let r = &a[16 * c + 4 * m..16 * c + 4 * m + 4];
                ((r[3] * s + r[2]) * s + r[1]) * s + r[0]
            };
            *o = ((q(3) * t + q(2)) * t + q(1)) * t + q(0);
        }
        let s = out;
        let sign = if (dx < 0.0) != (dz < 0.0) { -1.0 } else { 1.0 };
        let xz = nr[1] + sign * s[1];
        [[nr[0] + s[0], xz], [xz, nr[2] + s[2]]]
    }

    /// Full 2N × 2N in-plane mobility for positions [[x, z]; N] (order x1, z1, x2, …).
    pub fn mobility(&self, pos: &[[f64; 2]]) -> Vec<f64> {
        assemble(pos, self.self_b, |dx, dz| self.pair_block(dx, dz))
    }

    /// Maximum absolute entry error of the table against the direct sum `ewald` over `n`
    /// pseudo-random separations (half uniform over the cell, half with |d| < 4), seeded.
    pub fn max_error_vs(&self, ewald: &Ewald, n: usize, seed: u64) -> f64 {
        let [l1, _, l3] = self.cell.l;
        let mut rng = seed;
        let mut next = move || {
            // SplitMix64 → uniform [0, 1)
            rng = rng.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = rng;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as f64 / 18_446_744_073_709_551_616.0
        };
        let mut err: f64 = 0.0;
        for j in 0..n {
            let (dx, dz) = if j % 2 == 0 {
                ((next() - 0.5) * l1, (next() - 0.5) * l3)
            } else {
                ((next() - 0.5) * 8.0, (next() - 0.5) * 8.0)
            };
            let a = self.pair_block(dx, dz);
            let b = ewald.pair_block(dx, dz);
            for r in 0..2 {
                for c in 0..2 {
                    err = err.max((a[r][c] - b[r][c]).abs());
                }
            }
        }
        err
    }
}
