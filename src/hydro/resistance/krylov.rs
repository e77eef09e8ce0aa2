//! The iterative path of [`Hydro::solve`] for the full tier (docs/MODEL.md §Iterative solve):
//! the mobility form of thesis eq 52 solved by GMRES (`hydro::iterative`), warm-started from the
//! previous solves' answers kept in a [`SolverState`]. Sphere order here: mobile, then fixed.
use super::{Hydro, Stage};
use crate::error::{Error, Result};
use crate::hydro::block_csr::{Block, BlockCsr};
use crate::hydro::config::Solver;
use crate::hydro::dense;
use crate::hydro::ewald::SpectralMobility;
use crate::hydro::iterative::deflation::Deflation;
use crate::hydro::iterative::{self, gmres, Failure, Problem};
use crate::parameters as par;
use serde::{Deserialize, Serialize};

/// Krylov vectors kept before GMRES restarts.
pub const RESTART: usize = 100;
/// Operator applications allowed per solve before it is reported as not converged.
pub const MAX_ITERATIONS: usize = 1000;

/// Which solver answered a solve and, when iterative, how it went.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum SolveInfo {
    Direct,
    Iterative { iterations: usize, residual: f64 },
}

/// What one solve hands the next: its unknowns (U_m, λ_f) and the previous solve's, from which
/// the next warm start is extrapolated, the recycled deflation, and how it went.
#[derive(Clone, Debug, Default)]
pub struct SolverState {
    guess: Vec<f64>,
    before: Vec<f64>,
    deflation: Deflation,
    pub last: Option<SolveInfo>,
}

impl SolverState {
    /// Forgets the trend of the answers, not the answers: after a parameter changes mid-run
    /// the last two solves no longer lie on one curve, so the next starts from the last answer.
    pub fn forget_trend(&mut self) {
        self.before.clear();
    }

    /// The initial guess for a system of size `n`: the linear extrapolation 2 x_k − x_{k−1} of
    /// the last two answers (the unknowns are smooth in the positions, which move O(dt) a
    /// step, so this is O(dt²) off where the last answer is O(dt) off), else the last answer,
    /// else zero.
    fn initial_guess(&self, n: usize) -> Vec<f64> {
        match (self.guess.len() == n, self.before.len() == n) {
            (true, true) => self.guess.iter().zip(&self.before).map(|(x, b)| 2.0 * x - b).collect(),
            (true, false) => self.guess.clone(),
            (false, _) => vec![0.0; n],
        }
    }

    /// Keeps `x`, the answer of the solve just made, and the one before it.
    fn keep(&mut self, x: Vec<f64>) {
        self.before = std::mem::replace(&mut self.guess, x);
    }
}

impl Hydro {
    /// Whether a solve over `spheres` spheres (mobile + fixed) takes the iterative path: under
    /// `auto`, with the spectral far field from [`par::ITERATIVE_FROM`] spheres (with a far field
    /// held as a matrix the direct solve is as fast or faster at every size it allows).
    pub fn is_iterative(&self, spheres: usize) -> bool {
        match self.config.solver {
            Solver::Direct => false,
            Solver::Iterative => true,
            Solver::Auto => self.spectral.is_some() && spheres >= par::ITERATIVE_FROM,
        }
    }

    /// In-plane self-mobility μ (the mean of the self block's diagonal; 1 without a far field).
    pub fn self_mobility(&self) -> f64 {
        let b = match (&self.table, &self.ewald) {
            (Some(t), _) => t.self_block(),
            (None, Some(e)) => e.self_block(),
            (None, None) => [[1.0, 0.0], [0.0, 1.0]],
        };
        0.5 * (b[0][0] + b[1][1])
    }

    /// Full tier by GMRES: V_m = U0_m − u∞_m from `f` (F_m) and the gas at the mobile
    /// (`u_m`) and fixed (`u_f`) spheres; `drag` (the implicit step's St/h, else 0) joins L_mm.
    #[allow(clippy::too_many_arguments)] // the direct path's arguments plus the warm start
    pub(super) fn full_velocity_iterative(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        f: Vec<f64>,
        (u_m, u_f): (Option<&[f64]>, Option<&[f64]>),
        drag: f64,
        state: &mut SolverState,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<f64>> {
        let (nm, nm2, nf2) = (mobile.len(), 2 * mobile.len(), 2 * fixed.len());
        let n = nm2 + nf2;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let mut m = self.mobility_operator(&pos)?;
        mark(Stage::FarField);
        let (l, force) = split_lubrication(self.near_field_blocks(&pos, |k| k < nm, drag)?, nm, f, u_f);
        mark(Stage::Lubrication);
        let fixed_factor = self.fixed_factor(&m, fixed, nm).ok_or_else(|| self.not_pd(mobile, fixed))?;
        mark(Stage::Factorisation);
        let zeros = vec![0.0; n];
        let mut mobility = |x: &[f64], y: &mut [f64]| m.apply(x, y);
        let problem = Problem {
            mobility: &mut mobility,
            fixed_factor: &fixed_factor,
            lubrication: &l,
            force: &force,
            gas_mobile: u_m.unwrap_or(&zeros[..nm2]),
            gas_fixed: u_f.unwrap_or(&zeros[..nf2]),
        };
        let settings = gmres::Settings {
            tolerance: self.config.solver_tolerance,
            restart: RESTART,
            max_iterations: MAX_ITERATIONS,
        };
        let mut x = state.initial_guess(n);
        state.deflation.set_capacity(self.config.recycled_vectors);
        let result = iterative::solve(problem, self.self_mobility(), settings, &mut x, &mut state.deflation);
        mark(Stage::Solve);
        match result {
            Ok(report) => {
                state.last = Some(SolveInfo::Iterative { iterations: report.iterations, residual: report.residual });
                let mut v = x[..nm2].to_vec();
                if let Some(u) = u_m {
                    v.iter_mut().zip(u).for_each(|(v, u)| *v -= u);
                }
                state.keep(x);
                Ok(v)
            }
            Err(Failure::Preconditioner) => Err(self.not_pd(mobile, fixed)),
            Err(Failure::NotConverged(r)) => Err(Error::NotConverged {
                iterations: r.iterations,
                residual: r.residual,
                tolerance: settings.tolerance,
            }),
        }
    }
}

/// M∞ for one solve: the dense matrix or the spectral operator.
pub(super) enum Mobility<'a> {
    Dense(Vec<f64>),
    Spectral(Box<SpectralMobility<'a>>),
}

impl Mobility<'_> {
    /// y = M∞ x.
    pub(super) fn apply(&mut self, x: &[f64], y: &mut [f64]) {
        match self {
            Mobility::Dense(m) => {
                let n = x.len();
                for (r, y) in y.iter_mut().enumerate() {
                    *y = m[r * n..(r + 1) * n].iter().zip(x).map(|(a, b)| a * b).sum();
                }
            }
            Mobility::Spectral(op) => op.apply(x, y),
        }
    }
}

impl Hydro {
    /// M∞ of `pos` as an operator: the spectral one when the far field is spectral, else the
    /// dense matrix.
    pub(super) fn mobility_operator(&self, pos: &[[f64; 2]]) -> Result<Mobility<'_>> {
        match &self.spectral {
            Some(s) => {
                s.prepare(pos).map(|op| Mobility::Spectral(Box::new(op))).map_err(|e| Error::invalid("particles", e))
            }
            None => self.far_field(pos).map(Mobility::Dense),
        }
    }

    /// Cholesky factor of the fixed spheres' block of M∞ (the last `fixed.len()` of the
    /// operator's spheres, after `nm` mobile ones): read from the dense matrix, or summed by the
    /// Ewald sum at the spectral tolerance, once for the fixed spheres the first solve met.
    /// `None` if not positive definite.
    pub(super) fn fixed_factor(&self, m: &Mobility<'_>, fixed: &[[f64; 2]], nm: usize) -> Option<Vec<f64>> {
        let nf2 = 2 * fixed.len();
        let factor = |mut mff: Vec<f64>| (nf2 == 0 || dense::cholesky(&mut mff, nf2)).then_some(mff);
        match (m, &self.ewald) {
            (Mobility::Dense(m), _) => {
                let (nm2, n) = (2 * nm, 2 * nm + nf2);
                factor((nm2..n).flat_map(|r| m[r * n + nm2..(r + 1) * n].to_vec()).collect())
            }
            (Mobility::Spectral(_), Some(e)) => {
                if let Some((at, f)) = self.fixed_factor.get() {
                    if at.as_slice() == fixed {
                        return Some(f.clone());
                    }
                }
                let f = factor(e.mobility(fixed))?;
                let _ = self.fixed_factor.set((fixed.to_vec(), f.clone()));
                Some(f)
            }
            (Mobility::Spectral(_), None) => None,
        }
    }

    /// Far-field tier, matrix-free: U = [M∞ (F; 0)]_m − [M∞ (0; λ)]_m with
    /// M_ff λ = [M∞ (F; 0)]_f + u∞_f (fixed spheres at rest), two applications.
    pub(super) fn far_field_velocity_applied(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        f: Vec<f64>,
        u_f: Option<&[f64]>,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<f64>> {
        let (nm2, n) = (2 * mobile.len(), 2 * (mobile.len() + fixed.len()));
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let mut m = self.mobility_operator(&pos)?;
        mark(Stage::FarField);
        let mut x = f;
        x.resize(n, 0.0);
        let mut y = vec![0.0; n];
        m.apply(&x, &mut y);
        if n > nm2 {
            let factor = self.fixed_factor(&m, fixed, mobile.len()).ok_or_else(|| self.not_pd(mobile, fixed))?;
            let mut lambda = y[nm2..].to_vec();
            if let Some(uf) = u_f {
                lambda.iter_mut().zip(uf).for_each(|(a, b)| *a += b);
            }
            dense::cholesky_solve(&factor, n - nm2, &mut lambda);
            x.iter_mut().for_each(|v| *v = 0.0);
            x[nm2..].copy_from_slice(&lambda);
            let mut w = vec![0.0; n];
            m.apply(&x, &mut w);
            y.iter_mut().zip(&w).for_each(|(a, b)| *a -= b);
        }
        mark(Stage::Solve);
        y.truncate(nm2);
        Ok(y)
    }
}

/// L_mm as block CSR over the mobile spheres, and g0 = F_m + L_mf u∞_f (`blocks` over pairs
/// with a mobile sphere, indices mobile first).
fn split_lubrication(blocks: Vec<Block>, nm: usize, mut force: Vec<f64>, u_f: Option<&[f64]>) -> (BlockCsr, Vec<f64>) {
    let mut mm: Vec<Block> = Vec::with_capacity(blocks.len());
    for (i, j, b) in blocks {
        if i >= nm {
            continue;
        } else if j < nm {
            mm.push((i, j, b));
        } else if let Some(uf) = u_f {
            let (r, u) = (&mut force[2 * i..2 * i + 2], &uf[2 * (j - nm)..2 * (j - nm) + 2]);
            r[0] += b[0][0] * u[0] + b[0][1] * u[1];
            r[1] += b[1][0] * u[0] + b[1][1] * u[1];
        }
    }
    (BlockCsr::new(nm, mm), force)
}
