//! Matrix-free O(N log N) far-field mobility M∞: the same Beenakker split as `Ewald`
//! (eq 29 real space, eq 30 wave space, eq 26a self term), summed by 2-D spectral Ewald
//! (docs/MODEL.md §Far field, spectral summation; Lindbo & Tornberg 2011, Fiore et al. 2017).
//!
//! Every centre lies in y = 0, so the 3-D wave sum is exactly a 2-D one whose coefficients are
//! folded over the y wave numbers; it is applied by Gaussian spreading on an (x, z) grid, one
//! packed complex FFT pair and gathering with the same Gaussian. The real-space part is a
//! sparse list of pair blocks from cell lists with the y-images folded in. The self term is
//! the position-independent 1 − (6ξ − 40ξ³/3)/√π plus the sphere's own real-space images; its
//! wave-space part comes out of spread–FFT–gather.
//!
//! Files: `params` (cutoffs, grid, Gaussian, the cost model for ξ), `wave` (wave multiplier,
//! spreading, FFTs), `table` (the y-folded real-space kernel vs ρ), `real` (real-space blocks);
//! this file the operator.

mod params;
mod real;
mod table;
mod wave;

use super::real_space::real_inplane_sum;
use super::{check_cell, SQRT_PI};
use crate::cell::Cell;
use params::Params;
use real::RealBlocks;
use table::RadialTable;
use wave::{Scratch, Stencil, Wave};

/// Candidate ξ of the cost model.
const XI_CANDIDATES: [f64; 9] = [0.3, 0.36, 0.43, 0.5, 0.6, 0.7, 0.85, 1.0, 1.2];

/// Spectral Ewald sum for one cell and tolerance: ξ, cutoffs, grid, Gaussian, the wave
/// multiplier, the self constant and the FFT plans.
pub struct Spectral {
    cell: Cell,
    par: Params,
    wave: Wave,
    radial: RadialTable,
    self_const: [f64; 3],
}

impl std::fmt::Debug for Spectral {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Spectral")
            .field("cell", &self.cell)
            .field("xi", &self.xi())
            .field("grid", &self.grid())
            .finish()
    }
}

impl Spectral {
    /// Spectral sum for `cell` at relative accuracy `tol` of M∞F, with ξ chosen by a cost
    /// model of one apply (real-space blocks against grid work, for a packed bed; `Params::apply_cost`).
    pub fn new(cell: Cell, tol: f64) -> Result<Spectral, String> {
        check_cell(cell)?;
        check_tol(tol)?;
        let (mut best, mut why): (Option<(f64, Params)>, String) = (None, String::new());
        for xi in XI_CANDIDATES {
            let p = match Params::new(&cell, tol, xi) {
                Ok(p) => p,
                Err(e) => {
                    why = e;
                    continue;
                }
            };
            let c = p.apply_cost(&cell);
            if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                best = Some((c, p));
            }
        }
        match best {
            Some((_, p)) => Ok(Spectral::from_params(cell, p)),
            None => Err(format!("no spectral Ewald parameters reach tolerance {tol:e} in cell {:?}: {why}", cell.l)),
        }
    }

    /// Spectral sum with a given splitting parameter ξ in [0.1, 3] (any ξ gives the same M∞
    /// to `tol`; outside that range the real-space or the wave-space work explodes).
    pub fn with_xi(cell: Cell, tol: f64, xi: f64) -> Result<Spectral, String> {
        check_cell(cell)?;
        check_tol(tol)?;
        if !(0.1..=3.0).contains(&xi) {
            return Err(format!("xi must be in [0.1, 3], got {xi}"));
        }
        Ok(Spectral::from_params(cell, Params::new(&cell, tol, xi)?))
    }

    fn from_params(cell: Cell, par: Params) -> Spectral {
        let xi = par.xi;
        let s = 1.0 - (6.0 * xi - 40.0 * xi * xi * xi / 3.0) / SQRT_PI;
        let own = real_inplane_sum(&cell, xi, par.rc, 0.0, 0.0, true);
        let wave = Wave::new(&cell, &par);
        let radial = RadialTable::new(xi, cell.l[1], par.rc);
        Spectral { cell, par, wave, radial, self_const: [s + own[0], own[1], s + own[2]] }
    }

    /// Splitting parameter ξ.
    pub fn xi(&self) -> f64 {
        self.par.xi
    }
    /// Grid nodes (x, z).
    pub fn grid(&self) -> (usize, usize) {
        self.wave.grid()
    }
    /// Gaussian support in nodes (x, z) and its shape parameter η.
    pub fn support(&self) -> ((usize, usize), f64) {
        ((self.par.px, self.par.pz), self.par.eta)
    }
    /// Real-space cutoff radius.
    pub fn real_cutoff(&self) -> f64 {
        self.par.rc
    }

    /// The operator for positions [[x, z]; N] (anywhere: wrapped into the cell), O(N): the
    /// real-space blocks, the spreading stencils and the grid work arrays.
    pub fn prepare(&self, pos: &[[f64; 2]]) -> Result<SpectralMobility<'_>, String> {
        if let Some(i) = pos.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(format!("position {i} is not finite: {:?}", pos[i]));
        }
        let wrapped: Vec<[f64; 2]> = pos.iter().map(|&p| self.cell.wrap(p)).collect();
        let real = RealBlocks::new(&self.cell, &self.radial, self.par.rc, &wrapped, self.par.single_real)?;
        let stencil = self.wave.stencil(&wrapped);
        Ok(SpectralMobility { spectral: self, n: pos.len(), real, stencil, scratch: self.wave.scratch() })
    }
}

fn check_tol(tol: f64) -> Result<(), String> {
    if tol.is_finite() && tol > 0.0 && tol < 1.0 {
        Ok(())
    } else {
        Err(format!("tolerance must be in (0, 1), got {tol}"))
    }
}

/// M∞ for one set of positions, applied matrix-free (order x1, z1, x2, z2, …).
pub struct SpectralMobility<'a> {
    spectral: &'a Spectral,
    n: usize,
    real: RealBlocks,
    stencil: Stencil,
    scratch: Scratch,
}

impl SpectralMobility<'_> {
    /// Size 2N of the operator.
    pub fn len(&self) -> usize {
        2 * self.n
    }
    /// Whether there are no spheres.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// y = M∞ x. Both slices must have length 2N; otherwise y is filled with NaN.
    pub fn apply(&mut self, x: &[f64], y: &mut [f64]) {
        if x.len() != self.len() || y.len() != self.len() {
            y.fill(f64::NAN);
            return;
        }
        let [sxx, sxz, szz] = self.spectral.self_const;
        for (u, f) in y.chunks_exact_mut(2).zip(x.chunks_exact(2)) {
            u[0] = sxx * f[0] + sxz * f[1];
            u[1] = sxz * f[0] + szz * f[1];
        }
        self.real.apply(x, y);
        self.spectral.wave.apply(&self.stencil, x, y, &mut self.scratch);
    }
}
