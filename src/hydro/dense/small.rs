//! The dense path's two cubic kernels on two-lane vectors, for the orders where they beat faer's
//! in wasm (`SMALL_MAX`): the Cholesky factorisation (step 1 and the Cholesky of K of
//! docs/BENCHMARKS.md §Formulation and flop count) and the lower triangle of K = I + Cᵀ G
//! (step 2). Measured in docs/BENCHMARKS.md §wasm against native at N = 100 + 5: the SIMD options. faer reaches these orders through
//! small unblocked leaves and 16³ products that run scalar in wasm; here every flop but O(n²)
//! goes through one register tile of eight accumulators, which V8 keeps in registers.
use super::two_lane::F64x2;
use super::Lower;

/// The largest order sent here on wasm32: above it faer's cache-blocked kernels win (the
/// Cholesky's crossover is near 750, the product's near 450; one bound for both).
pub const SMALL_MAX: usize = 448;

/// Σ_{p<k} A[i0 .. i0+2V, p] · A[j0 .. j0+C, p]ᵀ for a column-major A with stride `ld`.
#[inline(always)]
fn outer_tile<const V: usize, const C: usize>(a: &[f64], ld: usize, i0: usize, j0: usize, k: usize) -> [[F64x2; V]; C] {
    let mut acc = [[F64x2::zero(); V]; C];
    for p in 0..k {
        let col = &a[p * ld..p * ld + ld];
        let x: [F64x2; V] = core::array::from_fn(|v| F64x2::load(col, i0 + 2 * v));
        for (q, acc_q) in acc.iter_mut().enumerate() {
            let b = F64x2::splat(col[j0 + q]);
            for (acc_qv, &xv) in acc_q.iter_mut().zip(&x) {
                *acc_qv = acc_qv.mul_add(xv, b);
            }
        }
    }
    acc
}

/// A[i0 .., j0 ..] −= the tile above, over the factor's first `k` columns.
#[inline(always)]
fn subtract_tile<const V: usize, const C: usize>(a: &mut [f64], ld: usize, i0: usize, j0: usize, k: usize) {
    let acc = outer_tile::<V, C>(a, ld, i0, j0, k);
    for (q, acc_q) in acc.iter().enumerate() {
        for (v, acc_qv) in acc_q.iter().enumerate() {
            let at = (j0 + q) * ld + i0 + 2 * v;
            let [u0, u1] = acc_qv.lanes();
            a[at] -= u0;
            a[at + 1] -= u1;
        }
    }
}

/// In-place Cholesky A = C Cᵀ of an n × n column-major array, left-looking in blocks of four
/// columns; the same contract as `dense::cholesky` (strict upper triangle zeroed, false unless
/// every pivot is positive and finite). `a.len() == n * n` is the caller's.
pub fn cholesky(a: &mut [f64], n: usize) -> bool {
    let ld = n;
    for j0 in (0..n).step_by(4) {
        let jb = 4.min(n - j0);
        // Columns j0 .. j0+jb, rows j0 .. n: subtract the factor's first j0 columns (none at j0 = 0).
        for i0 in (j0..n).step_by(4) {
            match (4.min(n - i0), jb) {
                (4, 4) => subtract_tile::<2, 4>(a, ld, i0, j0, j0),
                (2, 4) => subtract_tile::<1, 4>(a, ld, i0, j0, j0),
                (4, 2) => subtract_tile::<2, 2>(a, ld, i0, j0, j0),
                (2, 2) => subtract_tile::<1, 2>(a, ld, i0, j0, j0),
                (ib, _) => {
                    for q in j0..j0 + jb {
                        for i in i0.max(q)..i0 + ib {
                            let s: f64 = (0..j0).map(|p| a[p * ld + i] * a[p * ld + q]).sum();
                            a[q * ld + i] -= s;
                        }
                    }
                }
            }
        }
        // The block's own columns, unblocked.
        for j in j0..j0 + jb {
            let d = a[j * ld + j];
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            let d = d.sqrt();
            a[j * ld + j] = d;
            a[j * ld + j + 1..j * ld + n].iter_mut().for_each(|v| *v /= d);
            for jj in j + 1..j0 + jb {
                let (left, right) = a.split_at_mut(jj * ld);
                let f = left[j * ld + jj];
                let src = &left[j * ld + jj..j * ld + n];
                right[jj..n].iter_mut().zip(src).for_each(|(t, s)| *t -= s * f);
            }
        }
    }
    for j in 1..n {
        a[j * ld..j * ld + j].iter_mut().for_each(|v| *v = 0.0);
    }
    true
}

/// The lower triangle of K = I + Cᵀ G into `k` (n × n), C lower triangular, G dense n × n
/// column-major: K_ij = δ_ij + Σ_{p ≥ i} C_pi G_pj for i ≥ j (n³/3 flops), as dot products of
/// columns in tiles of four rows of K by two columns. The strict upper triangle of `k` is left
/// unspecified; C's strict upper triangle is never read.
pub fn identity_plus_ct_g(c: Lower<'_>, g: &[f64], k: &mut [f64]) {
    let (n, ld) = (c.n, c.ld);
    let c_col = |r: usize| &c.data[r * ld..r * ld + n];
    for i0 in (0..n).step_by(4) {
        let ib = 4.min(n - i0);
        for j0 in (0..(i0 + ib).min(n)).step_by(2) {
            let jb = 2.min(n - j0);
            if ib == 4 && jb == 2 {
                let cs: [&[f64]; 4] = core::array::from_fn(|r| c_col(i0 + r));
                let gs: [&[f64]; 2] = core::array::from_fn(|q| &g[(j0 + q) * n..(j0 + q) * n + n]);
                // The tile's first four rows of C hold its upper corner: scalar, from the diagonal.
                let mut head = [[0.0; 2]; 4];
                for (r, head_r) in head.iter_mut().enumerate() {
                    for (q, h) in head_r.iter_mut().enumerate() {
                        *h = (i0 + r..i0 + 4).map(|p| cs[r][p] * gs[q][p]).sum();
                    }
                }
                let mut acc = [[F64x2::zero(); 2]; 4];
                let mut p = i0 + 4;
                while p + 2 <= n {
                    let g_p = [F64x2::load(gs[0], p), F64x2::load(gs[1], p)];
                    for (acc_r, cs_r) in acc.iter_mut().zip(&cs) {
                        let x = F64x2::load(cs_r, p);
                        acc_r[0] = acc_r[0].mul_add(x, g_p[0]);
                        acc_r[1] = acc_r[1].mul_add(x, g_p[1]);
                    }
                    p += 2;
                }
                for r in 0..4 {
                    for q in 0..2 {
                        let [s0, s1] = acc[r][q].lanes();
                        let tail = if p < n { cs[r][p] * gs[q][p] } else { 0.0 };
                        k[(j0 + q) * n + i0 + r] = head[r][q] + s0 + s1 + tail;
                    }
                }
            } else {
                for r in i0..i0 + ib {
                    for q in j0..j0 + jb {
                        k[q * n + r] = (r..n).map(|p| c_col(r)[p] * g[q * n + p]).sum();
                    }
                }
            }
        }
    }
    for i in 0..n {
        k[i * n + i] += 1.0;
    }
}
