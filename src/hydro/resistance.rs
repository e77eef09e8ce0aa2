//! The resistance problem: R = M∞⁻¹ + Σ(R2B − R2B∞) (Durlofsky, Brady & Bossis 1987; thesis
//! eqs 26–50, docs/MODEL.md §Near field) and the terminal velocities of the mobile spheres with the
//! fixed ones at rest, U0_m = u∞_m + R_mm⁻¹ (F_m + R_mf u∞_f) (thesis eq 52, docs/MODEL.md
//! §Fixed particles). Sphere indices in errors and explicit matrices: mobile first, then fixed.
//!
//! The fast path with fixed spheres (the Schur complement of their block of M∞) is in
//! `resistance/fixed.rs`; [`Hydro::solve_explicit`] is the naive path it is checked against.
use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::hydro::block_csr::Block;
use crate::hydro::config::{FarField, Gas, Hydrodynamics};
use crate::hydro::dense;
use crate::hydro::ewald::{Ewald, Spectral};
use crate::hydro::lubrication::{far_field_two_body, in_plane_block, Lubrication};
use crate::hydro::table::PairTable;
use crate::neighbors;
use crate::parameters as par;
use crate::parameters::{MAX_DENSE_SPHERES, MAX_SPHERES};

pub use crate::hydro::config::HydroConfig;

mod fixed;
mod krylov;
mod rotating;

pub use krylov::{SolveInfo, SolverState, MAX_ITERATIONS, RESTART};
pub use rotating::Rotating;

/// The implicit step's inertia (thesis eq 57 under backward Euler): the coefficient c = St/h and
/// the mobile spheres' velocities U at the start of the step.
#[derive(Clone, Copy, Debug)]
pub struct Inertia<'a> {
    pub coefficient: f64,
    pub velocities: &'a [[f64; 2]],
}

/// Absolute tolerance of the Ewald sums the pair table is built from (its interpolation error,
/// ~3e-7 at the default spacing, dominates).
pub const TABLE_EWALD_TOLERANCE: f64 = 1e-10;
pub use crate::parameters::{table_nodes, MAX_TABLE_NODES};
/// Centre distances below this make M∞ singular (coincident spheres).
pub const MIN_SEPARATION: f64 = 1e-9;

/// Stages of one evaluation, reported to the callback of [`Hydro::solve_timed`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// M∞ assembled (table or direct Ewald).
    FarField,
    /// Neighbour search and lubrication corrections assembled.
    Lubrication,
    /// Cholesky of M∞, K = I + C_Sᵀ L C_S and its Cholesky.
    Factorisation,
    /// Right-hand side and triangular solves.
    Solve,
}

/// Per-cell precomputation (Ewald sum or pair table, Jeffrey–Onishi tables, own-image term),
/// built once and reused while the particles move.
#[derive(Clone, Debug)]
pub struct Hydro {
    cell: Cell,
    config: HydroConfig,
    ewald: Option<Ewald>,
    table: Option<PairTable>,
    /// The matrix-free far field (with `ewald` at the same tolerance for the dense paths and the
    /// fixed spheres' block).
    spectral: Option<std::sync::Arc<Spectral>>,
    lub: Option<Lubrication>,
    own_image: [[f64; 2]; 2],
    /// The fixed spheres and the Cholesky factor of their block of M∞, summed once (the
    /// spectral far field's fixed-sphere block is a dense Ewald sum).
    fixed_factor: std::sync::OnceLock<(Vec<[f64; 2]>, Vec<f64>)>,
    /// The rotational couplings, built on the first FT solve (`resistance/rotating.rs`).
    rotation: std::sync::OnceLock<crate::hydro::rotation::Rotation>,
}

impl Hydro {
    /// Precomputes what `config` needs for `cell`: nothing (free-draining), the Ewald sum or
    /// pair table (far-field), plus the lubrication tables (full).
    pub fn new(cell: Cell, config: HydroConfig) -> Result<Hydro> {
        let cell = Cell::new(cell.l)?;
        // Accepted ranges: the scene parameters' (crate::parameters), named as here.
        for (l, p) in cell.l.iter().zip(&par::CELL) {
            p.check(*l)?;
        }
        par::LUBRICATION_CUTOFF.check_as("cutoff", config.cutoff)?;
        par::XI_MIN.check_as("xi_min", config.xi_min)?;
        par::SOLVER_TOLERANCE.check_as("solver_tolerance", config.solver_tolerance)?;
        par::RECYCLED_VECTORS.check_as("recycled_vectors", config.recycled_vectors as f64)?;
        let mut hydro = Hydro {
            cell,
            config,
            ewald: None,
            table: None,
            spectral: None,
            lub: None,
            own_image: [[0.0; 2]; 2],
            fixed_factor: Default::default(),
            rotation: Default::default(),
        };
        if config.tier == Hydrodynamics::FreeDraining {
            return Ok(hydro);
        }
        let bad_cell = |e: String| Error::invalid("cell", e);
        match config.far_field {
            FarField::Table { spacing } => {
                par::SPACING.check_as("spacing", spacing)?;
                let nodes = table_nodes(cell.l, spacing);
                if nodes > MAX_TABLE_NODES {
                    return Err(Error::invalid(
                        "spacing",
                        format!("the pair table would need {nodes:.0} nodes (at most {MAX_TABLE_NODES}); use a coarser spacing or the direct sum"),
                    ));
                }
                let ewald = Ewald::new_fast(cell, TABLE_EWALD_TOLERANCE).map_err(bad_cell)?;
                hydro.table = Some(PairTable::new(&ewald, spacing));
            }
            FarField::Direct { tolerance } => {
                par::TOLERANCE.check_as("tolerance", tolerance)?;
                hydro.ewald = Some(Ewald::new_fast(cell, tolerance).map_err(bad_cell)?);
            }
            FarField::Spectral { tolerance } => {
                par::SPECTRAL_TOLERANCE.check_as("tolerance", tolerance)?;
                hydro.spectral = Some(std::sync::Arc::new(Spectral::new(cell, tolerance).map_err(bad_cell)?));
                hydro.ewald = Some(Ewald::new_fast(cell, tolerance).map_err(bad_cell)?);
            }
        }
        if config.tier == Hydrodynamics::Full {
            let lub = Lubrication::new();
            if config.self_image_lubrication {
                hydro.own_image = own_image_block(&lub, &cell, config.cutoff);
            }
            hydro.lub = Some(lub);
        }
        Ok(hydro)
    }

    pub fn cell(&self) -> &Cell {
        &self.cell
    }

    pub fn config(&self) -> &HydroConfig {
        &self.config
    }

    /// The per-sphere own-image lubrication block added to each diagonal (zero when off).
    pub fn own_image_block(&self) -> [[f64; 2]; 2] {
        self.own_image
    }

    /// Terminal velocities U0 of the mobile spheres under `forces` (one per mobile sphere), with
    /// the fixed spheres at rest and gas velocity u∞ = (0, `gas`(x)) (thesis eq 52).
    pub fn solve(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
    ) -> Result<Vec<[f64; 2]>> {
        self.solve_timed(mobile, fixed, forces, gas, &mut SolverState::default(), &mut |_| {})
    }

    /// [`Hydro::solve`] warm-started from `state` (the previous solve's), which it updates.
    pub fn solve_with_state(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        state: &mut SolverState,
    ) -> Result<Vec<[f64; 2]>> {
        self.solve_timed(mobile, fixed, forces, gas, state, &mut |_| {})
    }

    /// [`Hydro::solve_with_state`], calling `mark` at the end of each [`Stage`] (for the benchmark).
    pub fn solve_timed(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        state: &mut SolverState,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<[f64; 2]>> {
        self.solve_general(mobile, fixed, forces, gas, None, state, mark)
    }

    /// One backward-Euler step of St dU/dt = −R_mm (U − U0) on the full R (thesis eq 57,
    /// docs/MODEL.md §Time integration): the velocities U' of (St I + h R_mm) U' = St U + h R_mm U0,
    /// with U0 of eq 52, solved as eq 52 itself with `inertia.coefficient` c = St/h added to every
    /// mobile sphere's diagonal block and c (U − u∞_m) to its force. One solve, the cost of one
    /// terminal-velocity solve, by the direct or the iterative path.
    pub fn solve_implicit(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        inertia: Inertia<'_>,
        state: &mut SolverState,
    ) -> Result<Vec<[f64; 2]>> {
        if !(inertia.coefficient.is_finite() && inertia.coefficient > 0.0) {
            return Err(Error::invalid("inertia", "St/h must be positive and finite"));
        }
        if inertia.velocities.len() != mobile.len() {
            return Err(Error::invalid("velocities", "needs one velocity per mobile sphere"));
        }
        if let Some(i) = inertia.velocities.iter().position(|u| !(u[0].is_finite() && u[1].is_finite())) {
            return Err(Error::invalid(format!("velocities[{i}]"), "must be finite"));
        }
        self.solve_general(mobile, fixed, forces, gas, Some(inertia), state, &mut |_| {})
    }

    /// Eq 52, with the implicit step's added drag when `inertia` is given.
    #[allow(clippy::too_many_arguments)] // solve_timed's arguments plus the implicit step's
    fn solve_general(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        inertia: Option<Inertia<'_>>,
        state: &mut SolverState,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<[f64; 2]>> {
        self.check(mobile, fixed, gas)?;
        if forces.len() != mobile.len() {
            return Err(Error::invalid("forces", "needs one force per mobile sphere"));
        }
        if let Some(i) = forces.iter().position(|f| !(f[0].is_finite() && f[1].is_finite())) {
            return Err(Error::invalid(format!("forces[{i}]"), "must be finite"));
        }
        let mut f: Vec<f64> = forces.iter().flatten().copied().collect();
        let u_f = self.gas_field(fixed, gas);
        let u_m = self.gas_field(mobile, gas);
        if mobile.is_empty() {
            return Ok(Vec::new());
        }
        // The implicit step: force F + c (U − u∞_m), drag c on each mobile diagonal.
        let drag = inertia.map_or(0.0, |i| i.coefficient);
        if let Some(i) = inertia {
            for (k, (fk, u)) in f.iter_mut().zip(i.velocities.iter().flatten()).enumerate() {
                *fk += drag * (u - u_m.as_ref().map_or(0.0, |g| g[k]));
            }
        }
        let near_field = self.config.tier == Hydrodynamics::Full || drag > 0.0;
        let mut u = match self.config.tier {
            Hydrodynamics::FreeDraining => f.into_iter().map(|v| v / (1.0 + drag)).collect(),
            _ if near_field && self.is_iterative(mobile.len() + fixed.len()) => {
                self.full_velocity_iterative(mobile, fixed, f, (u_m.as_deref(), u_f.as_deref()), drag, state, mark)?
            }
            _ if near_field => {
                state.last = Some(SolveInfo::Direct);
                self.full_velocity(mobile, fixed, f, u_f.as_deref(), drag, mark)?
            }
            _ if self.is_iterative(mobile.len() + fixed.len()) => {
                state.last = None;
                self.far_field_velocity_applied(mobile, fixed, f, u_f.as_deref(), mark)?
            }
            _ => self.far_field_velocity(mobile, fixed, f, u_f.as_deref(), mark)?,
        };
        if let Some(u_m) = &u_m {
            u.iter_mut().zip(u_m).for_each(|(a, b)| *a += b);
        }
        if u.iter().any(|v| !v.is_finite()) {
            return Err(self.not_pd(mobile, fixed));
        }
        Ok(u.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
    }

    /// Validates positions and gas; never panics.
    fn check(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]], gas: &Gas) -> Result<()> {
        for (name, pts) in [("particles", mobile), ("fixed", fixed)] {
            if let Some(i) = pts.iter().position(|p| !(p[0].is_finite() && p[1].is_finite())) {
                return Err(Error::invalid(format!("{name}[{i}]"), "must be finite"));
            }
        }
        if mobile.len() + fixed.len() > MAX_SPHERES {
            return Err(Error::invalid("particles", format!("at most {MAX_SPHERES} spheres in all")));
        }
        gas.check(self.cell.width())
    }

    /// Interleaved gas velocities (0, u(x)) at `pts`; `None` when there is no gas there.
    fn gas_field(&self, pts: &[[f64; 2]], gas: &Gas) -> Option<Vec<f64>> {
        if *gas == Gas::None {
            return None;
        }
        let u: Vec<f64> = pts.iter().flat_map(|p| [0.0, gas.velocity(self.cell.wrap(*p)[0], &self.cell)]).collect();
        u.iter().any(|&v| v != 0.0).then_some(u)
    }

    /// The error for a failed factorisation: names the closest pair (mobile first, then fixed).
    fn not_pd(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Error {
        let all: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let (i, j, distance) = neighbors::closest_pair(&self.cell, &all).unwrap_or((0, 0, f64::NAN));
        Error::NotPositiveDefinite { closest: (i, j), distance }
    }

    /// M∞ (2N × 2N, symmetric, x1, z1, x2, …) for `pos` in the given order; refused beyond
    /// [`MAX_DENSE_SPHERES`].
    fn far_field(&self, pos: &[[f64; 2]]) -> Result<Vec<f64>> {
        dense_fits(pos.len())?;
        Ok(match (&self.table, &self.ewald) {
            (Some(t), _) => t.mobility(pos),
            (None, Some(e)) => e.mobility(pos),
            (None, None) => identity(2 * pos.len()),
        })
    }

    /// The near-field blocks over pairs with at least one `active` sphere: lubrication (full
    /// tier; DBB: R2B − R2B∞ per pair image, s < cutoff, gap clamped at ξ_min) and the own-image
    /// block of each active sphere, plus `drag` I on each active sphere's diagonal (the implicit
    /// step's St/h; 0 otherwise).
    fn near_field_blocks(&self, pos: &[[f64; 2]], active: impl Fn(usize) -> bool, drag: f64) -> Result<Vec<Block>> {
        let mut out = match &self.lub {
            Some(lub) => self.lubrication(lub, pos, &active)?,
            None => Vec::new(),
        };
        if drag > 0.0 {
            out.extend((0..pos.len()).filter(|&k| active(k)).map(|k| (k, k, [[drag, 0.0], [0.0, drag]])));
        }
        Ok(out)
    }

    /// Lubrication blocks (DBB: R2B − R2B∞ per pair image, s < cutoff, gap clamped at ξ_min)
    /// over pairs with at least one `active` sphere, plus the own-image block of each active one.
    fn lubrication(&self, lub: &Lubrication, pos: &[[f64; 2]], active: &impl Fn(usize) -> bool) -> Result<Vec<Block>> {
        let pairs = neighbors::pairs_within(&self.cell, pos, self.config.cutoff)?;
        let s_min = 2.0 + self.config.xi_min;
        let mut out = Vec::with_capacity(4 * pairs.len() + pos.len());
        for p in pairs {
            if !(active(p.i) || active(p.j)) {
                continue;
            }
            let s = p.distance();
            if s < MIN_SEPARATION {
                return Err(Error::NotPositiveDefinite { closest: (p.i, p.j), distance: s });
            }
            let c = lub.correction(s.max(s_min));
            let e = p.d.map(|x| x / s);
            let b12 = in_plane_block(c.x12, c.y12, e);
            let b11 = in_plane_block(c.x11, c.y11, e);
            out.extend([(p.i, p.i, b11), (p.j, p.j, b11), (p.i, p.j, b12), (p.j, p.i, b12)]);
        }
        if self.config.self_image_lubrication {
            out.extend((0..pos.len()).filter(|&k| active(k)).map(|k| (k, k, self.own_image)));
        }
        Ok(out)
    }

    /// The vertical force the lubrication films between mobile and fixed spheres exert on the
    /// mobile ones, summed: for each such pair image, −B11 (V_m − u∞_m) + B12 u∞_f (the fixed
    /// sphere at rest) with the pair's blocks of R2B − R2B∞ (docs/MODEL.md §Near field) and `v`
    /// the mobile spheres' velocities over the step. The distributor's support through its
    /// squeeze films, which the pressure drop counts with the contacts (docs/MODEL.md
    /// §Fluidization curve); 0 without lubrication or fixed spheres.
    pub fn fixed_film_force(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]], v: &[[f64; 2]], gas: &Gas) -> Result<f64> {
        let Some(lub) = self.lub.as_ref().filter(|_| !fixed.is_empty()) else { return Ok(0.0) };
        let nm = mobile.len();
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let gas_at = |k: usize| gas.velocity(self.cell.wrap(pos[k])[0], &self.cell);
        let s_min = 2.0 + self.config.xi_min;
        let mut force = 0.0;
        for p in neighbors::pairs_within(&self.cell, &pos, self.config.cutoff)? {
            let (m, f) = match (p.i < nm, p.j < nm) {
                (true, false) => (p.i, p.j),
                (false, true) => (p.j, p.i),
                _ => continue,
            };
            let s = p.distance();
            let c = lub.correction(s.max(s_min));
            let e = p.d.map(|x| x / s);
            let (b11, b12) = (in_plane_block(c.x11, c.y11, e), in_plane_block(c.x12, c.y12, e));
            let (vm, um, uf) = (v[m], gas_at(m), gas_at(f));
            force += -(b11[1][0] * vm[0] + b11[1][1] * (vm[1] - um)) + b12[1][1] * uf;
        }
        Ok(force)
    }

    /// The tier's far-field mobility of all spheres (mobile first, then fixed), 2N × 2N
    /// row-major: M∞, or I for free-draining.
    pub fn mobility_matrix(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check(mobile, fixed, &Gas::None)?;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        self.far_field(&pos)
    }

    /// The tier's resistance of all spheres (mobile first, then fixed), explicitly: I,
    /// M∞⁻¹, or M∞⁻¹ + Σ(R2B − R2B∞) over every pair (fixed–fixed included).
    pub fn resistance_matrix(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check(mobile, fixed, &Gas::None)?;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let n = 2 * pos.len();
        if self.config.tier == Hydrodynamics::FreeDraining {
            return Ok(identity(n));
        }
        let mut r = dense::spd_inverse(&self.far_field(&pos)?, n).ok_or_else(|| self.not_pd(mobile, fixed))?;
        if let Some(lub) = &self.lub {
            for (i, j, b) in self.lubrication(lub, &pos, &|_| true)? {
                for (a, row) in b.iter().enumerate() {
                    for (c, v) in row.iter().enumerate() {
                        r[(2 * i + a) * n + 2 * j + c] += v;
                    }
                }
            }
        }
        Ok(r)
    }

    /// The naive path: the explicit resistance, then [`Hydro::solve_with_resistance`].
    pub fn solve_explicit(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
    ) -> Result<Vec<[f64; 2]>> {
        let r = self.resistance_matrix(mobile, fixed)?;
        self.solve_with_resistance(&r, mobile, fixed, forces, gas)
    }

    /// U0_m = u∞_m + R_mm⁻¹ (F_m + R_mf u∞_f) for a given resistance `r` of all spheres (mobile
    /// first, row-major, symmetric), by Cholesky of R_mm (thesis eq 52).
    pub fn solve_with_resistance(
        &self,
        r: &[f64],
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
    ) -> Result<Vec<[f64; 2]>> {
        self.check(mobile, fixed, gas)?;
        let (nm2, n) = (2 * mobile.len(), 2 * (mobile.len() + fixed.len()));
        if r.len() != n * n || forces.len() != mobile.len() {
            return Err(Error::invalid("resistance", "size does not match the spheres"));
        }
        let mut b: Vec<f64> = forces.iter().flatten().copied().collect();
        if let Some(uf) = self.gas_field(fixed, gas) {
            for (row, bi) in b.iter_mut().enumerate() {
                *bi += r[row * n + nm2..(row + 1) * n].iter().zip(&uf).map(|(a, u)| a * u).sum::<f64>();
            }
        }
        let mut rmm: Vec<f64> = (0..nm2).flat_map(|row| r[row * n..row * n + nm2].to_vec()).collect();
        if !dense::cholesky(&mut rmm, nm2) {
            return Err(self.not_pd(mobile, fixed));
        }
        dense::cholesky_solve(&rmm, nm2, &mut b);
        if let Some(um) = self.gas_field(mobile, gas) {
            b.iter_mut().zip(&um).for_each(|(a, u)| *a += u);
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(self.not_pd(mobile, fixed));
        }
        Ok(b.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
    }
}

/// The dense paths hold 2N × 2N matrices: refused beyond [`MAX_DENSE_SPHERES`] spheres.
pub(crate) fn dense_fits(spheres: usize) -> Result<()> {
    if spheres > MAX_DENSE_SPHERES {
        return Err(Error::invalid(
            "particles",
            format!("{spheres} spheres need the spectral far field and the iterative solver (dense matrices at most {MAX_DENSE_SPHERES})"),
        ));
    }
    Ok(())
}

fn identity(n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    (0..n).for_each(|i| m[i * n + i] = 1.0);
    m
}

/// Own-image lubrication of one sphere: Σ over lattice vectors g ≠ 0, |g| < cutoff, of the
/// in-plane block of [(11 + 12) − (11∞ + 12∞)](|g|) along ĝ (the image moves with the sphere).
/// Only y-images in the thesis cell, where it equals [`Lubrication::own_image_diagonal`]
/// (0.058018 at L2 = 2); images closer than contact are evaluated at contact.
fn own_image_block(lub: &Lubrication, cell: &Cell, cutoff: f64) -> [[f64; 2]; 2] {
    let mut out = [[0.0; 2]; 2];
    for (g, r) in own_images(cell, cutoff) {
        let s = r.max(2.0);
        let (x, y) = lub.pair_sums(s);
        let ff = far_field_two_body(s);
        let b = in_plane_block(x - ff.x11 - ff.x12, y - ff.y11 - ff.y12, g.map(|v| v / r));
        (0..2).for_each(|a| (0..2).for_each(|c| out[a][c] += b[a][c]));
    }
    out
}

/// A sphere's own periodic images within `cutoff`: the lattice vectors g ≠ 0, |g| < cutoff, and |g|.
pub(crate) fn own_images(cell: &Cell, cutoff: f64) -> Vec<([f64; 3], f64)> {
    let [l1, l2, l3] = cell.l;
    let k = |l: f64| (cutoff / l).floor() as i64;
    let mut out = Vec::new();
    for n1 in -k(l1)..=k(l1) {
        for n2 in -k(l2)..=k(l2) {
            for n3 in -k(l3)..=k(l3) {
                let g = [n1 as f64 * l1, n2 as f64 * l2, n3 as f64 * l3];
                let r = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                if r > 0.0 && r < cutoff {
                    out.push((g, r));
                }
            }
        }
    }
    out
}
