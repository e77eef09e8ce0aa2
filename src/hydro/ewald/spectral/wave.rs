//! Wave-space part of the spectral Ewald sum (docs/MODEL.md §Far field, spectral summation):
//! the y-folded eq 30 coefficients deconvolved by the Gaussian on an (x, z) grid, Gaussian
//! spreading and gathering with one kernel (so the operator is symmetric), and the packed
//! complex 2-D FFT that transforms the x and z force fields at once.

use super::super::reciprocal::recip_scalar;
use super::params::Params;
use crate::cell::Cell;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

type C64 = Complex<f64>;

/// Per cell: grid, Gaussian, the wave multiplier and the FFT plans.
pub(super) struct Wave {
    mx: usize,
    mz: usize,
    h: [f64; 2],
    /// Gaussian exponent α (g ∝ exp(−α|x|²)) and truncation half-width per direction.
    alpha: f64,
    w: f64,
    p: [usize; 2],
    /// Multiplier of the packed field Z = Ĥx + iĤz on the transposed grid (index qz·mx + px):
    /// Ŵ(k) = a(k) Z(k) + b(k) conj Z(−k), a = (Txx + Tzz)/2, b = (Txx − Tzz)/2 + i Txz.
    a: Vec<f64>,
    b: Vec<C64>,
    fwd_z: Arc<dyn Fft<f64>>,
    inv_z: Arc<dyn Fft<f64>>,
    fwd_x: Arc<dyn Fft<f64>>,
    inv_x: Arc<dyn Fft<f64>>,
    scratch_len: usize,
}

/// The spreading stencil of a set of positions: per centre px x-nodes (as row offsets ix·(mz +
/// pz − 1) of the padded grid) with their 1-D Gaussian weights, and the first of its pz
/// consecutive z-nodes (in [0, mz); the padded rows run on past mz) with theirs.
pub(super) struct Stencil {
    rows: Vec<u32>,
    col: Vec<u32>,
    wx: Vec<f64>,
    wz: Vec<f64>,
}

/// Grid-sized work arrays of one operator (allocated once, in `prepare`).
pub(super) struct Scratch {
    /// The grid with each row extended by pz − 1 nodes that stand for its first ones, so every
    /// stencil is pz consecutive nodes of a row (folded back before, copied out after the FFT).
    padded: Vec<C64>,
    /// One centre's force times its z-weights (pz values).
    tile: Vec<C64>,
    grid: Vec<C64>,
    trans: Vec<C64>,
    fft: Vec<C64>,
}

/// Signed wave number index of grid index `i` of `n`; `None` at the Nyquist index of an even n.
fn signed_mode(i: usize, n: usize) -> Option<f64> {
    if 2 * i == n {
        None
    } else if 2 * i < n {
        Some(i as f64)
    } else {
        Some(i as f64 - n as f64)
    }
}

impl Wave {
    pub(super) fn new(cell: &Cell, par: &Params) -> Wave {
        let [l1, l2, l3] = cell.l;
        let (mx, mz, xi, eta) = (par.mx, par.mz, par.xi, par.eta);
        let vol = l1 * l2 * l3;
        let h = [l1 / mx as f64, l3 / mz as f64];
        let alpha = 2.0 * xi * xi / eta;
        // Spread and gather each carry the Gaussian's norm 2ξ²/(πη) and a quadrature weight hx·hz.
        let norm = h[0] * h[1] * alpha / PI;
        let scale = norm * norm;
        let by = 2.0 * PI / l2;
        let mut a = vec![0.0; mx * mz];
        let mut b = vec![C64::new(0.0, 0.0); mx * mz];
        for qz in 0..mz {
            let Some(m3) = signed_mode(qz, mz) else { continue };
            let k3 = 2.0 * PI * m3 / l3;
            for px in 0..mx {
                let Some(m1) = signed_mode(px, mx) else { continue };
                let k1 = 2.0 * PI * m1 / l1;
                let k2 = k1 * k1 + k3 * k3;
                // Eq 30 folded over the y-images: C = Σ_{m2} (M⁽²⁾/V)(δ − KK/K²), in-plane 2×2.
                let (mut txx, mut tzz, mut txz) = (0.0, 0.0, 0.0);
                for m2 in -(par.m2max as i64)..=par.m2max as i64 {
                    let ky = m2 as f64 * by;
                    let kk = k2 + ky * ky;
                    if kk == 0.0 {
                        continue;
                    }
                    let c = recip_scalar(xi, vol, kk);
                    txx += c * (1.0 - k1 * k1 / kk);
                    tzz += c * (1.0 - k3 * k3 / kk);
                    txz -= c * k1 * k3 / kk;
                }
                // Deconvolution by ĝ(k)² = exp(−ηk²/4ξ²).
                let s = scale * (eta * k2 / (4.0 * xi * xi)).exp();
                let i = qz * mx + px;
                a[i] = 0.5 * s * (txx + tzz);
                b[i] = C64::new(0.5 * s * (txx - tzz), s * txz);
            }
        }
        let mut planner = FftPlanner::<f64>::new();
        let fwd_z = planner.plan_fft_forward(mz);
        let inv_z = planner.plan_fft_inverse(mz);
        let fwd_x = planner.plan_fft_forward(mx);
        let inv_x = planner.plan_fft_inverse(mx);
        let scratch_len =
            [&fwd_z, &inv_z, &fwd_x, &inv_x].iter().map(|f| f.get_inplace_scratch_len()).max().unwrap_or(0);
        Wave { mx, mz, h, alpha, w: par.w, p: [par.px, par.pz], a, b, fwd_z, inv_z, fwd_x, inv_x, scratch_len }
    }

    /// Grid size (mx, mz).
    pub(super) fn grid(&self) -> (usize, usize) {
        (self.mx, self.mz)
    }

    /// Stencils of wrapped positions: the nodes n h with |n h − x| ≤ w (periodic images of a
    /// node counted separately, which is the periodic Gaussian when the support exceeds the cell).
    pub(super) fn stencil(&self, wrapped: &[[f64; 2]]) -> Stencil {
        let [px, pz] = self.p;
        let n = wrapped.len();
        let mut st = Stencil {
            rows: Vec::with_capacity(n * px),
            col: Vec::with_capacity(n),
            wx: Vec::with_capacity(n * px),
            wz: Vec::with_capacity(n * pz),
        };
        let stride = self.padded_stride();
        for q in wrapped {
            self.nodes(q[0], self.h[0], self.mx, px, |_, node, wgt| {
                st.rows.push((node * stride) as u32);
                st.wx.push(wgt);
            });
            self.nodes(q[1], self.h[1], self.mz, pz, |j, node, wgt| {
                if j == 0 {
                    st.col.push(node as u32);
                }
                st.wz.push(wgt);
            });
        }
        st
    }

    /// The `p` nodes from the first one at or after x − w (`put(j, node mod m, weight)`), with
    /// weights exp(−α d²).
    fn nodes(&self, x: f64, h: f64, m: usize, p: usize, mut put: impl FnMut(usize, usize, f64)) {
        let first = ((x - self.w) / h).ceil() as i64;
        for j in 0..p {
            let node = first + j as i64;
            let d = node as f64 * h - x;
            put(j, node.rem_euclid(m as i64) as usize, (-self.alpha * d * d).exp());
        }
    }

    /// Row length of the padded grid.
    fn padded_stride(&self) -> usize {
        self.mz + self.p[1] - 1
    }

    pub(super) fn scratch(&self) -> Scratch {
        let g = self.mx * self.mz;
        let zero = C64::new(0.0, 0.0);
        Scratch {
            padded: vec![zero; self.mx * self.padded_stride()],
            tile: vec![zero; self.p[1]],
            grid: vec![zero; g],
            trans: vec![zero; g],
            fft: vec![zero; self.scratch_len],
        }
    }

    /// y += (wave-space part of M∞) x for the centres of `st` (x, y ordered x1, z1, x2, …).
    pub(super) fn apply(&self, st: &Stencil, x: &[f64], y: &mut [f64], s: &mut Scratch) {
        let [px, pz] = self.p;
        let (mx, mz) = (self.mx, self.mz);
        let stride = self.padded_stride();
        // Spreading and gathering at the CPU's vector width (pulp: AVX2 where present).
        let arch = pulp::Arch::new();
        arch.dispatch(
            #[inline(always)]
            || Self::spread(st, [px, pz], x, s),
        );
        // Fold the padding back: padded column c is grid column c mod mz.
        for (row, pad) in s.grid.chunks_exact_mut(mz).zip(s.padded.chunks_exact(stride)) {
            row.copy_from_slice(&pad[..mz]);
            for (c, &v) in pad.iter().enumerate().skip(mz) {
                row[c % mz] += v;
            }
        }
        self.fwd_z.process_with_scratch(&mut s.grid, &mut s.fft);
        transpose::transpose(&s.grid, &mut s.trans, mz, mx);
        self.fwd_x.process_with_scratch(&mut s.trans, &mut s.fft);
        self.multiply(&mut s.trans);
        self.inv_x.process_with_scratch(&mut s.trans, &mut s.fft);
        transpose::transpose(&s.trans, &mut s.grid, mx, mz);
        self.inv_z.process_with_scratch(&mut s.grid, &mut s.fft);
        for (row, pad) in s.grid.chunks_exact(mz).zip(s.padded.chunks_exact_mut(stride)) {
            pad[..mz].copy_from_slice(row);
            for c in mz..stride {
                pad[c] = row[c % mz];
            }
        }
        arch.dispatch(
            #[inline(always)]
            || Self::gather(st, [px, pz], &s.padded, y),
        );
    }

    /// The padded grid ← Σ_i F_i g(x − x_i) over the stencils (x and z packed as re and im).
    #[inline(always)]
    fn spread(st: &Stencil, [px, pz]: [usize; 2], x: &[f64], s: &mut Scratch) {
        s.padded.fill(C64::new(0.0, 0.0));
        for (i, f) in x.chunks_exact(2).enumerate() {
            let f = C64::new(f[0], f[1]);
            let (rows, wx) = (&st.rows[i * px..(i + 1) * px], &st.wx[i * px..(i + 1) * px]);
            s.tile.iter_mut().zip(&st.wz[i * pz..(i + 1) * pz]).for_each(|(t, &v)| *t = f * v);
            let c = st.col[i] as usize;
            for (&r, &u) in rows.iter().zip(wx) {
                let start = r as usize + c;
                s.padded[start..start + pz].iter_mut().zip(&s.tile).for_each(|(g, &t)| *g += t * u);
            }
        }
    }

    /// y += the padded grid interpolated at each stencil's centre with the same weights.
    #[inline(always)]
    fn gather(st: &Stencil, [px, pz]: [usize; 2], padded: &[C64], y: &mut [f64]) {
        for (i, u) in y.chunks_exact_mut(2).enumerate() {
            let (rows, wx) = (&st.rows[i * px..(i + 1) * px], &st.wx[i * px..(i + 1) * px]);
            let wz = &st.wz[i * pz..(i + 1) * pz];
            let c = st.col[i] as usize;
            let mut acc = C64::new(0.0, 0.0);
            for (&r, &wu) in rows.iter().zip(wx) {
                let start = r as usize + c;
                acc += dot_real(&padded[start..start + pz], wz) * wu;
            }
            u[0] += acc.re;
            u[1] += acc.im;
        }
    }

    /// Ŵ(k) = a Z(k) + b conj Z(−k) on the transposed grid, each ±k pair once (the x and z
    /// fields are real, so Ĥx = [Z(k) + conj Z(−k)]/2 and Ĥz = [Z(k) − conj Z(−k)]/2i).
    fn multiply(&self, t: &mut [C64]) {
        let (mx, mz) = (self.mx, self.mz);
        for qz in 0..=mz / 2 {
            let qn = (mz - qz) % mz;
            for px in 0..mx {
                let pn = (mx - px) % mx;
                if qz == qn && pn < px {
                    continue;
                }
                let (i, j) = (qz * mx + px, qn * mx + pn);
                let (zi, zj) = (t[i], t[j]);
                t[i] = zi * self.a[i] + self.b[i] * zj.conj();
                t[j] = zj * self.a[j] + self.b[j] * zi.conj();
            }
        }
    }
}

/// Σ g_k v_k of a complex and a real sequence, in two interleaved partial sums (a shorter
/// dependency chain).
#[inline(always)]
fn dot_real(g: &[C64], v: &[f64]) -> C64 {
    let (mut a, mut b) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
    let (gp, vp) = (g.chunks_exact(2), v.chunks_exact(2));
    let tail = gp.remainder().iter().zip(vp.remainder()).map(|(g, &v)| g * v).sum::<C64>();
    for (g, v) in gp.zip(vp) {
        a += g[0] * v[0];
        b += g[1] * v[1];
    }
    a + b + tail
}
