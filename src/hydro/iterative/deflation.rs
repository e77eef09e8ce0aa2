//! Recycled deflation of the iterative solve (docs/MODEL.md §Iterative solve, recycling).
//!
//! The near-field preconditioned operator B = A P⁻¹ has its spectrum in about [0.03, 4] but for
//! the far field's long-wave modes, which μ I does not see: their eigenvalues grow with the
//! cell, to hundreds in a bed of 1000 spheres, and GMRES needs an iteration for each few of
//! them. A second right preconditioner Q = I + U (σ Θ⁻¹ − I) Uᵀ moves them to σ = 1
//! (eigenvalue translation: Kharchenko & Yeremin 1995; Erhel, Burrage & Pohl 1996), U being
//! orthonormal approximate eigenvectors of B and Θ their eigenvalues, so that B Q u = σ u.
//!
//! U and Θ come from earlier solves: the largest converged Ritz pairs of each solve's first
//! Arnoldi cycle join U (a Ritz vector of B Q orthogonal to U is one of B with the same value),
//! and every solve re-measures a few of them against its own operator, dropping those that are
//! no longer near-invariant. Positions move little per time step, so the operator does too.
//! Any nonsingular Q leaves the answer exact (GMRES checks the true residual); how well U fits
//! decides only the iteration count. So each u is held as 16-bit integers times a scale of its
//! own (its largest entry over 32767): applying Q streams U every iteration, from memory once U
//! exceeds the cache, and a quarter of the bytes of double precision is that much less to
//! stream (docs/BENCHMARKS.md), while the rounding (≈ 1e-5 of ‖u‖) moves an outlier θ to σ
//! within ≈ 1e-5 θ, well inside the bulk of the spectrum.
use super::gmres::{dot, Arnoldi};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};

/// Ritz values above this are outliers worth deflating (the bulk of B's spectrum is O(1)).
pub const OUTLIER: f64 = 2.0;
/// Where the deflated eigenvalues go.
pub const SIGMA: f64 = 1.0;
/// Ritz pairs learnt per solve, at most.
pub const LEARN: usize = 32;
/// Vectors re-measured per solve (one operator application each).
pub const REFRESH: usize = 2;
/// A pair (θ, u) is kept while ‖B u − θ u‖ ≤ RESIDUAL · θ.
pub const RESIDUAL: f64 = 0.3;

/// The recycled deflation space of one system size.
#[derive(Clone, Debug, Default)]
pub struct Deflation {
    /// Vectors held at most; 0 turns the deflation off.
    capacity: usize,
    /// System size the vectors belong to.
    n: usize,
    /// Orthonormal vectors u_i, one after another, as 16-bit integers q: u_i = scale_i q_i.
    u: Vec<i16>,
    scale: Vec<f64>,
    /// Their eigenvalue estimates θ_i (> [`OUTLIER`]).
    theta: Vec<f64>,
    /// The next vector [`Deflation::refresh`] re-measures.
    next: usize,
}

/// Ritz pairs of one solve, orthogonal to the space they were computed against.
pub struct Learnt {
    n: usize,
    u: Vec<f64>,
    theta: Vec<f64>,
}

/// Largest integer of a held vector.
const LEVELS: f64 = i16::MAX as f64;

/// q · v of a held vector's integers and a double-precision vector, in double (four partial
/// sums, so it vectorises).
#[inline(always)]
fn dot_mixed(u: &[i16], v: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (uc, vc) = (u.chunks_exact(4), v.chunks_exact(4));
    let tail: f64 = uc.remainder().iter().zip(vc.remainder()).map(|(&u, v)| u as f64 * v).sum();
    for (u, v) in uc.zip(vc) {
        for l in 0..4 {
            acc[l] += u[l] as f64 * v[l];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// v += a q, q a held vector's integers.
#[inline(always)]
fn axpy_mixed(a: f64, u: &[i16], v: &mut [f64]) {
    v.iter_mut().zip(u).for_each(|(v, &u)| *v += a * u as f64);
}

/// v (n × c) += scale · a w, with a n × k and w k × c.
fn combine(a: &[f64], n: usize, w: &[f64], v: &mut [f64], scale: f64) {
    let (k, c) = (a.len() / n, v.len() / n);
    matmul(
        MatMut::from_column_major_slice_mut(v, n, c),
        Accum::Add,
        MatRef::from_column_major_slice(a, n, k),
        MatRef::from_column_major_slice(w, k, c),
        scale,
        Par::Seq,
    );
}

/// Rows of U converted to double precision at a time in [`orthogonalise`].
const BLOCK_ROWS: usize = 2048;

/// w (n × c) −= U (Uᵀ w), U the n × k held columns `u` times `scale`, in blocks of rows (each
/// converted to double once per product) so that no double copy of U is held.
fn orthogonalise(u: &[i16], scale: &[f64], n: usize, w: &mut [f64]) {
    let (k, c) = (u.len() / n, w.len() / n);
    let mut proj = vec![0.0; k * c];
    let mut block = vec![0.0; BLOCK_ROWS.min(n) * k];
    let fill = |r0: usize, m: usize, block: &mut [f64]| {
        for ((dst, src), &sc) in block.chunks_exact_mut(m).zip(u.chunks_exact(n)).zip(scale) {
            dst.iter_mut().zip(&src[r0..r0 + m]).for_each(|(d, &s)| *d = sc * s as f64);
        }
    };
    for r0 in (0..n).step_by(BLOCK_ROWS) {
        let m = BLOCK_ROWS.min(n - r0);
        fill(r0, m, &mut block[..m * k]);
        matmul(
            MatMut::from_column_major_slice_mut(&mut proj, k, c),
            Accum::Add,
            MatRef::from_column_major_slice(&block[..m * k], m, k).transpose(),
            MatRef::from_column_major_slice(w, n, c).subrows(r0, m),
            1.0,
            Par::Seq,
        );
    }
    for r0 in (0..n).step_by(BLOCK_ROWS) {
        let m = BLOCK_ROWS.min(n - r0);
        fill(r0, m, &mut block[..m * k]);
        matmul(
            MatMut::from_column_major_slice_mut(w, n, c).subrows_mut(r0, m),
            Accum::Add,
            MatRef::from_column_major_slice(&block[..m * k], m, k),
            MatRef::from_column_major_slice(&proj, k, c),
            -1.0,
            Par::Seq,
        );
    }
}

impl Deflation {
    /// An empty space holding at most `capacity` vectors.
    pub fn new(capacity: usize) -> Deflation {
        Deflation { capacity, ..Deflation::default() }
    }

    /// Vectors held.
    pub fn len(&self) -> usize {
        self.theta.len()
    }
    pub fn is_empty(&self) -> bool {
        self.theta.is_empty()
    }
    /// The eigenvalue estimates held.
    pub fn values(&self) -> &[f64] {
        &self.theta
    }

    /// Holds at most `capacity` vectors from now on (the smallest values go first).
    pub fn set_capacity(&mut self, capacity: usize) {
        self.capacity = capacity;
        self.shrink();
    }

    /// out = Q v = v + Σ u_i (σ/θ_i − 1)(u_i · v). The identity for a v of another size.
    pub fn apply(&self, v: &[f64], out: &mut [f64]) {
        out.copy_from_slice(v);
        let k = self.theta.len();
        if self.n != v.len() || k == 0 {
            return;
        }
        // At the CPU's vector width (pulp: AVX2 where present; the crate targets baseline x86-64).
        pulp::Arch::new().dispatch(
            #[inline(always)]
            || {
                for ((u, t), s) in self.u.chunks_exact(self.n).zip(&self.theta).zip(&self.scale) {
                    let c = dot_mixed(u, v) * s * s * (SIGMA / t - 1.0);
                    axpy_mixed(c, u, out);
                }
            },
        );
    }

    /// Re-measures up to [`REFRESH`] vectors in turn against the current operator (`b(u, out)`
    /// sets out = B u): θ ← u·Bu, and u is dropped when ‖Bu − θu‖ > [`RESIDUAL`]·θ or θ is no
    /// longer an outlier. Returns the operator applications made.
    pub fn refresh(&mut self, b: &mut dyn FnMut(&[f64], &mut [f64])) -> usize {
        let n = self.n;
        let (mut z, mut u) = (vec![0.0; n], vec![0.0; n]); // u: the held vector in double
        let mut applied = 0;
        while applied < REFRESH.min(self.theta.len()) {
            let j = self.next % self.theta.len();
            let sc = self.scale[j];
            u.iter_mut().zip(&self.u[j * n..(j + 1) * n]).for_each(|(u, &s)| *u = sc * s as f64);
            b(&u, &mut z);
            applied += 1;
            let t = dot(&u, &z);
            let r = z.iter().zip(&u).map(|(z, u)| (z - t * u).powi(2)).sum::<f64>().sqrt();
            if t.is_finite() && t > OUTLIER && r <= RESIDUAL * t {
                self.theta[j] = t;
                self.next = j + 1;
            } else {
                self.remove(j);
                self.next = j;
            }
        }
        applied
    }

    /// The largest converged outlying Ritz pairs of `a`, an Arnoldi relation of B Q with this
    /// Q, made orthogonal to U: the candidates [`Deflation::absorb`] adds.
    pub fn ritz(&self, a: Arnoldi<'_>) -> Learnt {
        let k = a.k;
        let n = a.basis.len().checked_div(k).unwrap_or(0);
        let none = Learnt { n, u: Vec::new(), theta: Vec::new() };
        if self.capacity == 0 || k < 2 || n == 0 {
            return none;
        }
        let h = faer::Mat::<f64>::from_fn(k, k, |i, j| a.hessenberg[j * k + i]);
        let Ok(evd) = h.eigen() else { return none };
        let (s, vecs) = (evd.S(), evd.U());
        // ‖B Q w − θ w‖ = |h_{k+1,k}| |s_k| for w = V s, ‖s‖ = 1: keep converged outliers.
        let norm = |i: usize| (0..k).map(|j| vecs[(j, i)].norm_sqr()).sum::<f64>().sqrt();
        let mut order: Vec<usize> = (0..k)
            .filter(|&i| {
                let t = s[i].re;
                t.is_finite() && t > OUTLIER && a.next.abs() * vecs[(k - 1, i)].norm() <= RESIDUAL * t * norm(i)
            })
            .collect();
        order.sort_by(|&i, &j| s[j].re.total_cmp(&s[i].re));
        // A complex pair gives one real vector (the real part).
        order.dedup_by(|i, j| (s[*i].re - s[*j].re).abs() <= 1e-12 * s[*j].re);
        order.truncate(LEARN);
        let c = order.len();
        if c == 0 {
            return none;
        }
        let coef: Vec<f64> = order.iter().flat_map(|&i| (0..k).map(move |j| vecs[(j, i)].re)).collect();
        let mut w = vec![0.0; n * c];
        combine(a.basis, n, &coef, &mut w, 1.0);
        let held = if self.n == n { self.theta.len() } else { 0 };
        if held > 0 {
            // Twice against U (block Gram–Schmidt), then among themselves.
            for _ in 0..2 {
                orthogonalise(&self.u, &self.scale, n, &mut w);
            }
        }
        let mut learnt = none;
        for (col, &i) in order.iter().enumerate() {
            let before = (0..k).map(|j| vecs[(j, i)].re.powi(2)).sum::<f64>().sqrt();
            let mut v = w[col * n..(col + 1) * n].to_vec();
            for _ in 0..2 {
                for u in learnt.u.chunks_exact(n) {
                    let d = dot(u, &v);
                    v.iter_mut().zip(u).for_each(|(v, u)| *v -= d * u);
                }
            }
            let after = dot(&v, &v).sqrt();
            // Mostly inside the space already (or not finite): nothing new.
            if after.is_nan() || after <= 0.5 * before {
                continue;
            }
            v.iter_mut().for_each(|v| *v /= after);
            learnt.u.extend_from_slice(&v);
            learnt.theta.push(s[i].re);
        }
        learnt
    }

    /// Adds `learnt` (from [`Deflation::ritz`] on this space), then drops the smallest values
    /// beyond the capacity. A system of another size starts the space afresh.
    pub fn absorb(&mut self, learnt: Learnt) {
        if learnt.n == 0 {
            return;
        }
        if learnt.n != self.n {
            *self = Deflation { n: learnt.n, ..Deflation::new(self.capacity) };
        }
        for v in learnt.u.chunks_exact(learnt.n) {
            let top = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let sc = if top > 0.0 { top / LEVELS } else { 1.0 };
            self.u.extend(v.iter().map(|x| (x / sc).round() as i16));
            self.scale.push(sc);
        }
        self.theta.extend_from_slice(&learnt.theta);
        self.shrink();
    }

    fn shrink(&mut self) {
        while self.theta.len() > self.capacity {
            let smallest = (0..self.theta.len()).min_by(|&a, &b| self.theta[a].total_cmp(&self.theta[b]));
            self.remove(smallest.unwrap_or(0));
        }
    }

    fn remove(&mut self, j: usize) {
        self.theta.remove(j);
        self.u.drain(j * self.n..(j + 1) * self.n);
        self.scale.remove(j);
    }
}
