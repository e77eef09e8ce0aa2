//! Terminal velocities (thesis eq 52) without forming M∞⁻¹: the mobility form of the resistance
//! problem solved by GMRES, docs/MODEL.md §Iterative solve.
//!
//! With V = U − u∞, G = M∞⁻¹ V the far-field force on each sphere and L the lubrication blocks,
//! a mobile sphere balances F_m = G_m + L_mm V_m + L_mf V_f and a fixed one is held (U_f = 0)
//! by an unknown force λ_f = G_f. Eliminating G with V = M∞ G gives, for the unknowns (U_m, λ_f)
//! and g = F_m + L_mf u∞_f + L_mm u∞_m,
//!
//!   U_m + [M∞ (L_mm U_m; −λ_f)]_m = [M∞ (g; 0)]_m + u∞_m,
//!         [M∞ (L_mm U_m; −λ_f)]_f = [M∞ (g; 0)]_f + u∞_f,
//!
//! one M∞ application per iteration; without fixed spheres or gas it is (I + M∞ L) U = M∞ F.
//! It is exact: eliminating λ_f gives R_mm (U_m − u∞_m) = F_m + R_mf u∞_f with R = M∞⁻¹ + L.
//! The unknown is U itself, not U − u∞: a bed held up by the gas has U ≈ 0 while u∞ is not, and
//! the residual must measure U. The right preconditioner is diag(I + μ L_mm, −M_ff)
//! ([`near_field::NearField`] and a dense Cholesky of the fixed spheres' block of M∞), then a
//! second right preconditioner [`deflation::Deflation`] recycled from earlier solves moves the
//! far field's long-wave eigenvalues, which μ I does not see, to 1.
pub mod deflation;
pub mod gmres;
pub mod near_field;

use crate::hydro::block_csr::BlockCsr;
use crate::hydro::dense;
use deflation::Deflation;
use near_field::NearField;

/// One solve's data. Vectors interleave x and z per sphere, mobile spheres first, then fixed.
pub struct Problem<'a> {
    /// out = M∞ x over all spheres.
    pub mobility: &'a mut dyn FnMut(&[f64], &mut [f64]),
    /// Cholesky factor (lower, column-major) of the fixed spheres' block of M∞, 2N_f × 2N_f.
    pub fixed_factor: &'a [f64],
    /// Lubrication blocks among the mobile spheres.
    pub lubrication: &'a BlockCsr,
    /// F_m + L_mf u∞_f.
    pub force: &'a [f64],
    /// Gas velocity at the mobile spheres (zeros without gas), 2N_m.
    pub gas_mobile: &'a [f64],
    /// Gas velocity at the fixed spheres (zeros without gas), 2N_f.
    pub gas_fixed: &'a [f64],
}

/// Why an iterative solve gave no answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Failure {
    /// I + μ L_mm has no Cholesky factor (NaN, or lubrication making it indefinite).
    Preconditioner,
    /// GMRES stopped at its iteration limit or met a non-finite value.
    NotConverged(gmres::Report),
}

/// Solves for (U_m, λ_f) in `x` (its content is the initial guess: warm start) with the
/// near-field preconditioner at self-mobility `mu` and the recycled `deflation`, which learns
/// from this solve for the next. Returns the GMRES report (its iterations include the
/// deflation's re-measurements).
pub fn solve(
    problem: Problem<'_>,
    mu: f64,
    settings: gmres::Settings,
    x: &mut [f64],
    deflation: &mut Deflation,
) -> Result<gmres::Report, Failure> {
    let Problem { mobility, fixed_factor, lubrication, force, gas_mobile, gas_fixed } = problem;
    let nm2 = force.len();
    let n = nm2 + gas_fixed.len();
    let near = NearField::new(lubrication, mu).ok_or(Failure::Preconditioner)?;
    // Right-hand side: M∞ (g; 0) + u∞.
    let mut g = vec![0.0; n];
    g[..nm2].copy_from_slice(force);
    lubrication.mul_add(1.0, gas_mobile, &mut g[..nm2]);
    let mut b = vec![0.0; n];
    mobility(&g, &mut b);
    b.iter_mut().zip(gas_mobile.iter().chain(gas_fixed)).for_each(|(b, u)| *b += u);
    let mut apply = |v: &[f64], out: &mut [f64]| {
        g.iter_mut().for_each(|x| *x = 0.0);
        lubrication.mul_add(1.0, &v[..nm2], &mut g[..nm2]);
        g[nm2..].iter_mut().zip(&v[nm2..]).for_each(|(g, l)| *g = -l);
        mobility(&g, out);
        out[..nm2].iter_mut().zip(&v[..nm2]).for_each(|(o, v)| *o += v);
    };
    let nf2 = gas_fixed.len();
    let near_field = |out: &mut [f64]| {
        near.solve_in_place(&mut out[..nm2]);
        if nf2 > 0 {
            dense::cholesky_solve(fixed_factor, nf2, &mut out[nm2..]);
            out[nm2..].iter_mut().for_each(|v| *v = -*v);
        }
    };
    // B u = A P⁻¹ u for the deflation's re-measurements.
    let mut z = vec![0.0; n];
    let remeasured = deflation.refresh(&mut |u, out| {
        z.copy_from_slice(u);
        near_field(&mut z);
        apply(&z, out);
    });
    let mut learnt = None;
    let mut precondition = |v: &[f64], out: &mut [f64]| {
        deflation.apply(v, out);
        near_field(out);
    };
    let mut report = gmres::solve_observed(&mut apply, &mut precondition, &b, x, settings, &mut |a| {
        learnt = Some(deflation.ritz(a));
    });
    if let Some(l) = learnt {
        deflation.absorb(l);
    }
    report.iterations += remeasured;
    if report.converged {
        Ok(report)
    } else {
        Err(Failure::NotConverged(report))
    }
}
