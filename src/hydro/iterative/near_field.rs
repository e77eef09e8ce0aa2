//! The near-field preconditioner of the iterative solve (docs/MODEL.md §Iterative solve):
//! P = I + μ L̃, with L̃ the lubrication blocks of the mobile spheres (thesis eqs 32–50) and μ
//! the in-plane self-mobility, factored by sparse Cholesky (faer, fill-reducing ordering). On a
//! squeezed pair P acts as the far field times the lubrication does, so the preconditioned
//! operator stays well conditioned as gaps close.
//!
//! Weak pairs are pruned: an off-diagonal block whose entries, times μ, are all below
//! [`PRUNE_BELOW`] (the identity's scale) is left out, and its norm is added to both spheres'
//! diagonals, which keeps P ≥ I + μ L̃ > 0. In a packed bed this drops the second shell of
//! neighbours and halves the factor at the same iteration count (docs/MODEL.md §Iterative solve).
//!
//! The factor is single precision: its two triangular solves per iteration stream it from
//! memory, and P only steers the (flexible) GMRES, whose answer the true residual checks. With
//! I + μ L̃ ≥ I and its largest eigenvalue ≈ μ/ξ_min ≈ 2e4, the rounding leaves P⁻¹ within
//! ≈ 1e-3 of itself, which moves the iteration count by nothing measurable.
use crate::hydro::block_csr::BlockCsr;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};

/// Off-diagonal blocks with every |μ L̃ entry| below this are pruned from P (1: the identity's
/// scale; in a packed bed the first shell's entries exceed 10, the second shell's stay below 0.2).
pub const PRUNE_BELOW: f64 = 1.0;

/// Sparse Cholesky factor of I + μ L̃ (single precision).
pub struct NearField {
    llt: Llt<usize, f32>,
}

impl NearField {
    /// Factors I + μ L (lower triangle of `l`, 2n × 2n for n block rows), weak blocks pruned.
    /// `None` when the matrix is not numerically positive definite (NaN input, or lubrication
    /// blocks that make it indefinite) or too large to index.
    pub fn new(l: &BlockCsr, mu: f64) -> Option<NearField> {
        let n = 2 * l.rows();
        let mut diagonal = vec![1.0; n];
        let mut entries: Vec<Triplet<usize, usize, f32>> = Vec::new();
        for (i, j, b) in l.blocks() {
            if j > i {
                continue;
            }
            if j < i && b.iter().flatten().all(|v| (mu * v).abs() < PRUNE_BELOW) {
                // [[sI, −B], [−Bᵀ, sI]] ≥ 0 for s ≥ ‖B‖₂ (here the Frobenius norm bounds it).
                let s = mu * b.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
                [2 * i, 2 * i + 1, 2 * j, 2 * j + 1].iter().for_each(|&k| diagonal[k] += s);
                continue;
            }
            for (a, row) in b.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    let (r, col) = (2 * i + a, 2 * j + c);
                    if r >= col && *v != 0.0 {
                        entries.push(Triplet::new(r, col, (mu * v) as f32));
                    }
                }
            }
        }
        entries.extend(diagonal.iter().enumerate().map(|(k, &d)| Triplet::new(k, k, d as f32)));
        if entries.iter().any(|t| !t.val.is_finite()) {
            return None;
        }
        let mat = SparseColMat::<usize, f32>::try_new_from_triplets(n, n, &entries).ok()?;
        let symbolic = SymbolicLlt::try_new(mat.symbolic(), Side::Lower).ok()?;
        let llt = Llt::try_new_with_symbolic(symbolic, mat.as_ref(), Side::Lower).ok()?;
        Some(NearField { llt })
    }

    /// x ← P⁻¹ x (in single precision).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = x.len();
        let mut work: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        self.llt.solve_in_place(MatMut::from_column_major_slice_mut(&mut work, n, 1));
        x.iter_mut().zip(&work).for_each(|(v, &w)| *v = w as f64);
    }
}
