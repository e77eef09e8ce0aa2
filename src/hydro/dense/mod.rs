//! Dense kernels on square matrices stored as `Vec<f64>` in column-major order (for the
//! symmetric matrices of this crate this is also row-major). Thin wrappers over faer's
//! single-thread blocked kernels (chosen by measurement, docs/BENCHMARKS.md), except that in
//! wasm the Cholesky and K = I + Cᵀ G of order ≤ `small::SMALL_MAX` run the two-lane kernels
//! of small.rs; none panics for consistent sizes, and every failure is reported as `false` /
//! `None`.
pub mod small;
mod two_lane;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::triangular::BlockStructure;
use faer::{Accum, MatMut, MatRef, Par};

/// Whether order n goes to small.rs: in wasm with SIMD up to `small::SMALL_MAX`, never natively
/// (faer's AVX2 kernels are ≈ 3× faster there).
fn runs_small(n: usize) -> bool {
    cfg!(all(target_arch = "wasm32", target_feature = "simd128")) && n <= small::SMALL_MAX
}

fn view(a: &[f64], n: usize) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(a, n, n)
}

/// An n × n lower-triangular block of a column-major array with leading dimension `ld`
/// (e.g. the trailing block of a larger Cholesky factor), starting at `data[0]`.
#[derive(Clone, Copy, Debug)]
pub struct Lower<'a> {
    pub data: &'a [f64],
    pub n: usize,
    pub ld: usize,
}

impl<'a> Lower<'a> {
    /// The trailing (n − k) × (n − k) block of an n × n array.
    pub fn trailing(a: &'a [f64], n: usize, k: usize) -> Lower<'a> {
        Lower { data: &a[(k * n + k).min(a.len())..], n: n - k.min(n), ld: n }
    }

    fn view(&self) -> MatRef<'a, f64> {
        let len = if self.n == 0 { 0 } else { (self.n - 1) * self.ld + self.n };
        MatRef::from_column_major_slice_with_stride(&self.data[..len], self.n, self.n, self.ld.max(1))
    }

    /// Column k from the diagonal down.
    pub fn column(&self, k: usize) -> &'a [f64] {
        &self.data[k * self.ld + k..k * self.ld + self.n]
    }
}

fn view_mut(a: &mut [f64], n: usize) -> MatMut<'_, f64> {
    MatMut::from_column_major_slice_mut(a, n, n)
}

fn col_mut(b: &mut [f64]) -> MatMut<'_, f64> {
    let n = b.len();
    MatMut::from_column_major_slice_mut(b, n, 1)
}

/// In-place Cholesky A = C Cᵀ (n³/3 flops); C overwrites the lower triangle and the strict upper
/// triangle is zeroed. False unless A is numerically positive definite with a finite factor.
pub fn cholesky(a: &mut [f64], n: usize) -> bool {
    use faer::linalg::cholesky::llt::factor;
    if a.len() != n * n {
        return false;
    }
    if runs_small(n) {
        return small::cholesky(a, n);
    }
    let mut buf = MemBuffer::new(factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()));
    let ok = factor::cholesky_in_place(
        view_mut(a, n),
        Default::default(),
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .is_ok();
    if !(ok && (0..n).all(|i| a[i * n + i].is_finite())) {
        return false;
    }
    for j in 1..n {
        a[j * n..j * n + j].iter_mut().for_each(|v| *v = 0.0);
    }
    true
}

/// Solves C Cᵀ x = b in place from a Cholesky factor (lower triangle of `c`).
pub fn cholesky_solve(c: &[f64], n: usize, b: &mut [f64]) {
    lower_solve(c, n, b);
    lower_t_solve(c, n, b);
}

/// b ← C⁻¹ b (lower triangle of `c`).
pub fn lower_solve(c: &[f64], n: usize, b: &mut [f64]) {
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(view(c, n), col_mut(b), Par::Seq);
}

/// b ← C⁻ᵀ b (lower triangle of `c`).
pub fn lower_t_solve(c: &[f64], n: usize, b: &mut [f64]) {
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(view(c, n).transpose(), col_mut(b), Par::Seq);
}

/// C x.
pub fn lower_mul(c: Lower<'_>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; c.n];
    for (j, &xj) in x.iter().enumerate().take(c.n) {
        y[j..].iter_mut().zip(c.column(j)).for_each(|(yi, cij)| *yi += cij * xj);
    }
    y
}

/// Cᵀ x.
pub fn lower_t_mul(c: Lower<'_>, x: &[f64]) -> Vec<f64> {
    (0..c.n).map(|j| c.column(j).iter().zip(&x[j..]).map(|(a, b)| a * b).sum()).collect()
}

/// Lower triangle of K = I + Cᵀ G into `k` (G dense n × n column-major); the caller guarantees
/// Cᵀ G is symmetric. n³/3 flops. The strict upper triangle of `k` is left unspecified.
pub fn identity_plus_ct_g(c: Lower<'_>, g: &[f64], k: &mut [f64]) {
    let n = c.n;
    if runs_small(n) {
        return small::identity_plus_ct_g(c, g, k);
    }
    faer::linalg::matmul::triangular::matmul(
        view_mut(k, n),
        BlockStructure::TriangularLower,
        Accum::Replace,
        c.view().transpose(),
        BlockStructure::TriangularUpper,
        view(g, n),
        BlockStructure::Rectangular,
        1.0,
        Par::Seq,
    );
    for i in 0..n {
        k[i * n + i] += 1.0;
    }
}

/// Inverse of a symmetric positive-definite matrix (full storage), n³ flops; `None` if not
/// positive definite.
pub fn spd_inverse(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut c = a.to_vec();
    if !cholesky(&mut c, n) {
        return None;
    }
    let mut inv = vec![0.0; n * n];
    let req = faer::linalg::cholesky::llt::inverse::inverse_scratch::<f64>(n, Par::Seq);
    let mut buf = MemBuffer::new(req);
    faer::linalg::cholesky::llt::inverse::inverse(
        view_mut(&mut inv, n),
        view(&c, n),
        Par::Seq,
        MemStack::new(&mut buf),
    );
    // Only the lower triangle is written: mirror it.
    for j in 0..n {
        for i in j + 1..n {
            inv[i * n + j] = inv[j * n + i];
        }
    }
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}

/// Dense C = A B (n × n, single thread), for the peak-throughput measurement of the benchmark.
pub fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    faer::linalg::matmul::matmul(view_mut(&mut c, n), Accum::Replace, view(a, n), view(b, n), 1.0, Par::Seq);
    c
}
