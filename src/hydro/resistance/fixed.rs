//! Terminal velocities of the mobile spheres with the fixed ones held at rest (thesis eq 52,
//! docs/MODEL.md §Fixed particles): U0_m = u∞_m + R_mm⁻¹ (F_m + R_mf u∞_f), by the Schur
//! complement of the fixed block of M∞, without forming M∞⁻¹ or R.
//!
//! Fast path ([`Hydro::solve`]), full tier, with n = 2(N_m + N_f), m = 2N_m:
//! 1. M∞ for the order (fixed, mobile) and its Cholesky factor C (n³/3 flops). The trailing
//!    m × m block C_S of C is the Cholesky factor of the Schur complement
//!    S = M_mm − M_mf M_ff⁻¹ M_fm, and (M∞⁻¹)_mm = S⁻¹, so no inverse is ever formed.
//! 2. R_mm = S⁻¹ + L = C_S⁻ᵀ K C_S⁻¹ with K = I + C_Sᵀ L C_S: G = L C_S (L block-sparse,
//!    O(m² · nnz-per-row)), K = I + C_Sᵀ G, lower triangle only (m³/3), Cholesky of K (m³/3).
//! 3. U0_m = u∞_m + C_S K⁻¹ C_Sᵀ (F_m + L_mf u∞_f + (M∞⁻¹)_mf u∞_f) — triangular solves, O(n²).
//!
//! Dense work ≈ n³/3 + 2m³/3 flops (8.4 Mflop at N = 100 + 5) against 4n³/3 (12.3 Mflop) for
//! the naive Cholesky–inverse–Cholesky path ([`Hydro::solve_explicit`]). Both Cholesky
//! factorisations certify positive definiteness exactly: C exists iff M∞ ≻ 0, and K is congruent
//! to R_mm, so K ≻ 0 iff R_mm ≻ 0. (The LU of I + S L costs 2m³/3 but certifies nothing.)
//! The far-field tier needs no mobile factorisation: U0_m = u∞_m + M_mm F − M_mf M_ff⁻¹
//! (M_fm F + u∞_f), O(n²) plus the N_f-sized Cholesky.
use super::{Hydro, Stage};
use crate::error::{Error, Result};
use crate::hydro::block_csr::{Block, BlockCsr};
use crate::hydro::dense;

impl Hydro {
    /// Far-field tier: U = M_mm F − M_mf M_ff⁻¹ (M_fm F + u∞_f) (fixed spheres held at rest).
    pub(super) fn far_field_velocity(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        f: Vec<f64>,
        u_f: Option<&[f64]>,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<f64>> {
        let (nf2, nm2) = (2 * fixed.len(), 2 * mobile.len());
        let n = nf2 + nm2;
        let pos: Vec<[f64; 2]> = fixed.iter().chain(mobile).copied().collect();
        let m = self.far_field(&pos)?;
        mark(Stage::FarField);
        // Row-major = column-major (symmetric): entry (r, c) at r * n + c.
        let mul = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>, x: &[f64]| -> Vec<f64> {
            rows.map(|r| m[r * n + cols.start..r * n + cols.end].iter().zip(x).map(|(a, b)| a * b).sum()).collect()
        };
        let mut u = mul(nf2..n, nf2..n, &f);
        if nf2 > 0 {
            let mut t = mul(0..nf2, nf2..n, &f);
            if let Some(uf) = u_f {
                t.iter_mut().zip(uf).for_each(|(a, b)| *a += b);
            }
            let mut mff: Vec<f64> = (0..nf2).flat_map(|r| m[r * n..r * n + nf2].to_vec()).collect();
            if !dense::cholesky(&mut mff, nf2) {
                return Err(self.not_pd(mobile, fixed));
            }
            dense::cholesky_solve(&mff, nf2, &mut t);
            let w = mul(nf2..n, 0..nf2, &t);
            u.iter_mut().zip(&w).for_each(|(a, b)| *a -= b);
        }
        mark(Stage::Solve);
        Ok(u)
    }

    /// Full tier, the congruence formulation of the module doc; `drag` (the implicit step's
    /// St/h, else 0) joins L on the mobile diagonal.
    pub(super) fn full_velocity(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        f: Vec<f64>,
        u_f: Option<&[f64]>,
        drag: f64,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<f64>> {
        let (nf, nm) = (fixed.len(), mobile.len());
        let (nf2, nm2, n) = (2 * nf, 2 * nm, 2 * (nf + nm));
        let pos: Vec<[f64; 2]> = fixed.iter().chain(mobile).copied().collect();
        let mut c = self.far_field(&pos)?;
        mark(Stage::FarField);
        let to_public = |k: usize| if k < nf { nm + k } else { k - nf };
        let blocks = self.near_field_blocks(&pos, |k| k >= nf, drag).map_err(|e| match e {
            Error::NotPositiveDefinite { closest: (i, j), distance } => {
                let (a, b) = (to_public(i), to_public(j));
                Error::NotPositiveDefinite { closest: (a.min(b), a.max(b)), distance }
            }
            e => e,
        })?;
        // L_mm as block CSR over mobile rows; L_mf u∞_f straight into the right-hand side.
        let mut rhs = f;
        let mut mm: Vec<Block> = Vec::with_capacity(blocks.len());
        for (i, j, b) in blocks {
            if i < nf {
                continue;
            } else if j >= nf {
                mm.push((i - nf, j - nf, b));
            } else if let Some(uf) = u_f {
                let (r, u) = (&mut rhs[2 * (i - nf)..2 * (i - nf) + 2], &uf[2 * j..2 * j + 2]);
                r[0] += b[0][0] * u[0] + b[0][1] * u[1];
                r[1] += b[1][0] * u[0] + b[1][1] * u[1];
            }
        }
        let l = BlockCsr::new(nm, mm);
        mark(Stage::Lubrication);
        if !dense::cholesky(&mut c, n) {
            return Err(self.not_pd(mobile, fixed));
        }
        let cs = dense::Lower::trailing(&c, n, nf2);
        let g = l.mul_lower(cs, take(nm2 * nm2));
        let mut k = take(nm2 * nm2);
        dense::identity_plus_ct_g(cs, &g, &mut k);
        give(g);
        if !dense::cholesky(&mut k, nm2) {
            give(k);
            return Err(self.not_pd(mobile, fixed));
        }
        mark(Stage::Factorisation);
        if let (Some(uf), true) = (u_f, nf > 0) {
            // (M∞⁻¹)_mf u∞_f: solve M∞ y = (u∞_f, 0) with the full factor, keep the mobile part.
            let mut y = vec![0.0; n];
            y[..nf2].copy_from_slice(uf);
            dense::cholesky_solve(&c, n, &mut y);
            rhs.iter_mut().zip(&y[nf2..]).for_each(|(a, b)| *a += b);
        }
        let mut w = dense::lower_t_mul(cs, &rhs);
        dense::cholesky_solve(&k, nm2, &mut w);
        give(k);
        let u = dense::lower_mul(cs, &w);
        mark(Stage::Solve);
        Ok(u)
    }
}

thread_local! {
    /// Reused m × m buffers: fresh multi-megabyte allocations cost a page fault per 4 KiB.
    static POOL: std::cell::RefCell<Vec<Vec<f64>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A zeroed buffer of `len` from the pool.
fn take(len: usize) -> Vec<f64> {
    let mut v = POOL.with(|p| p.borrow_mut().pop()).unwrap_or_default();
    v.clear();
    v.resize(len, 0.0);
    v
}

/// Returns a buffer to the pool (at most two are kept).
fn give(v: Vec<f64>) {
    POOL.with(|p| {
        let mut p = p.borrow_mut();
        if p.len() < 2 {
            p.push(v);
        }
    });
}
