//! The resistance problem: R = M∞⁻¹ + Σ(R2B − R2B∞) (Durlofsky, Brady & Bossis 1987; thesis
//! eqs 26–50, MODEL.md "Near field") and the terminal velocities of the mobile spheres with the
//! fixed ones at rest, U0_m = u∞_m + R_mm⁻¹ (F_m + R_mf u∞_f) (thesis eq 52, MODEL.md "Fixed
//! particles"). Sphere indices in errors and explicit matrices: mobile first, then fixed.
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
use crate::cell::Cell;
use crate::error::{Error, Result};
use crate::hydro::dense;
use crate::hydro::ewald::Ewald;
use crate::hydro::lubrication::{far_field_two_body, in_plane_block, Lubrication};
use crate::hydro::table::PairTable;
use crate::neighbors;
use crate::parameters as par;
use crate::scene::{FarField, Fidelity, Gas, Hydrodynamics, MAX_SPHERES};

/// Absolute tolerance of the Ewald sums the pair table is built from (its interpolation error,
/// ~3e-7 at the default spacing, dominates).
pub const TABLE_EWALD_TOLERANCE: f64 = 1e-10;
/// Pair table grid nodes allowed (bounds build time and memory for large cells).
pub const MAX_TABLE_NODES: f64 = 250_000.0;
/// Centre distances below this make M∞ singular (coincident spheres).
pub const MIN_SEPARATION: f64 = 1e-9;

/// Everything that selects the model and its accuracy (MODEL.md; defaults as the thesis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroConfig {
    pub tier: Hydrodynamics,
    pub far_field: FarField,
    /// Lubrication pairs: centre distance s < cutoff (default 4).
    pub cutoff: f64,
    /// Gap clamp: s is replaced by max(s, 2 + ξ_min) in the lubrication functions (default 1e-4).
    pub xi_min: f64,
    /// Lubrication of each sphere with its own periodic images (default off).
    pub self_image_lubrication: bool,
}

impl Default for HydroConfig {
    fn default() -> Self {
        HydroConfig::from(&Fidelity::default())
    }
}

impl From<&Fidelity> for HydroConfig {
    fn from(f: &Fidelity) -> Self {
        HydroConfig {
            tier: f.hydrodynamics,
            far_field: f.far_field,
            cutoff: f.lubrication_cutoff,
            xi_min: f.xi_min,
            self_image_lubrication: f.self_image_lubrication,
        }
    }
}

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

/// One 2×2 in-plane block of a block-sparse matrix: (row sphere, column sphere, block).
type Block = (usize, usize, [[f64; 2]; 2]);

/// Per-cell precomputation (Ewald sum or pair table, Jeffrey–Onishi tables, own-image term),
/// built once and reused while the particles move.
#[derive(Clone, Debug)]
pub struct Hydro {
    cell: Cell,
    config: HydroConfig,
    ewald: Option<Ewald>,
    table: Option<PairTable>,
    lub: Option<Lubrication>,
    own_image: [[f64; 2]; 2],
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
        let mut hydro = Hydro { cell, config, ewald: None, table: None, lub: None, own_image: [[0.0; 2]; 2] };
        if config.tier == Hydrodynamics::FreeDraining {
            return Ok(hydro);
        }
        let bad_cell = |e: String| Error::invalid("cell", e);
        match config.far_field {
            FarField::Table { spacing } => {
                par::SPACING.check_as("spacing", spacing)?;
                let nodes = (0.5 * cell.l[0] / spacing + 4.0) * (0.5 * cell.l[2] / spacing + 4.0);
                if nodes > MAX_TABLE_NODES {
                    return Err(Error::invalid(
                        "spacing",
                        format!("the pair table would need {nodes:.0} nodes (at most {MAX_TABLE_NODES}); use a coarser spacing or the direct sum"),
                    ));
                }
                let ewald = Ewald::new_fast(cell.l, TABLE_EWALD_TOLERANCE).map_err(bad_cell)?;
                hydro.table = Some(PairTable::new(&ewald, spacing));
            }
            FarField::Direct { tolerance } => {
                par::TOLERANCE.check_as("tolerance", tolerance)?;
                hydro.ewald = Some(Ewald::new_fast(cell.l, tolerance).map_err(bad_cell)?);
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
        self.solve_timed(mobile, fixed, forces, gas, &mut |_| {})
    }

    /// [`Hydro::solve`], calling `mark` at the end of each [`Stage`] (for the benchmark).
    pub fn solve_timed(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<[f64; 2]>> {
        self.check(mobile, fixed, gas)?;
        if forces.len() != mobile.len() {
            return Err(Error::invalid("forces", "needs one force per mobile sphere"));
        }
        if let Some(i) = forces.iter().position(|f| !(f[0].is_finite() && f[1].is_finite())) {
            return Err(Error::invalid(format!("forces[{i}]"), "must be finite"));
        }
        let f: Vec<f64> = forces.iter().flatten().copied().collect();
        let u_f = self.gas_field(fixed, gas);
        if mobile.is_empty() {
            return Ok(Vec::new());
        }
        let mut u = match (self.config.tier, &self.lub) {
            (Hydrodynamics::FreeDraining, _) => f,
            (Hydrodynamics::Full, Some(lub)) => self.full_velocity(lub, mobile, fixed, f, u_f.as_deref(), mark)?,
            _ => self.far_field_velocity(mobile, fixed, f, u_f.as_deref(), mark)?,
        };
        if let Some(u_m) = self.gas_field(mobile, gas) {
            u.iter_mut().zip(&u_m).for_each(|(a, b)| *a += b);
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
        check_gas(gas)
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

    /// M∞ (2N × 2N, symmetric, x1, z1, x2, …) for `pos` in the given order.
    fn far_field(&self, pos: &[[f64; 2]]) -> Vec<f64> {
        match (&self.table, &self.ewald) {
            (Some(t), _) => t.mobility(pos),
            (None, Some(e)) => e.mobility(pos),
            (None, None) => identity(2 * pos.len()),
        }
    }

    /// Lubrication blocks (DBB: R2B − R2B∞ per pair image, s < cutoff, gap clamped at ξ_min)
    /// over pairs with at least one `active` sphere, plus the own-image block of each active one.
    fn lubrication(&self, lub: &Lubrication, pos: &[[f64; 2]], active: impl Fn(usize) -> bool) -> Result<Vec<Block>> {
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

    /// Far-field tier: U = M_mm F − M_mf M_ff⁻¹ (M_fm F + u∞_f) (fixed spheres held at rest).
    fn far_field_velocity(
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
        let m = self.far_field(&pos);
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

    /// Full tier, the congruence formulation of the module doc.
    fn full_velocity(
        &self,
        lub: &Lubrication,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        f: Vec<f64>,
        u_f: Option<&[f64]>,
        mark: &mut dyn FnMut(Stage),
    ) -> Result<Vec<f64>> {
        let (nf, nm) = (fixed.len(), mobile.len());
        let (nf2, nm2, n) = (2 * nf, 2 * nm, 2 * (nf + nm));
        let pos: Vec<[f64; 2]> = fixed.iter().chain(mobile).copied().collect();
        let mut c = self.far_field(&pos);
        mark(Stage::FarField);
        let to_public = |k: usize| if k < nf { nm + k } else { k - nf };
        let blocks = self.lubrication(lub, &pos, |k| k >= nf).map_err(|e| match e {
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

    /// The tier's far-field mobility of all spheres (mobile first, then fixed), 2N × 2N
    /// row-major: M∞, or I for free-draining.
    pub fn mobility_matrix(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check(mobile, fixed, &Gas::None)?;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        Ok(self.far_field(&pos))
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
        let mut r = dense::spd_inverse(&self.far_field(&pos), n).ok_or_else(|| self.not_pd(mobile, fixed))?;
        if let Some(lub) = &self.lub {
            for (i, j, b) in self.lubrication(lub, &pos, |_| true)? {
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

/// Gas parameters in range (`parameters::GAS_U`, `parameters::GAS_WIDTH`).
pub(crate) fn check_gas(gas: &Gas) -> Result<()> {
    match *gas {
        Gas::None => Ok(()),
        Gas::Uniform { u } => par::GAS_U.check(u).map(drop),
        Gas::Spout { u, width } => par::GAS_U.check(u).and(par::GAS_WIDTH.check(width)).map(drop),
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
    let [l1, l2, l3] = cell.l;
    let k = |l: f64| (cutoff / l).floor() as i64;
    let mut out = [[0.0; 2]; 2];
    for n1 in -k(l1)..=k(l1) {
        for n2 in -k(l2)..=k(l2) {
            for n3 in -k(l3)..=k(l3) {
                let g = [n1 as f64 * l1, n2 as f64 * l2, n3 as f64 * l3];
                let r = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                if r == 0.0 || r >= cutoff {
                    continue;
                }
                let s = r.max(2.0);
                let (x, y) = lub.pair_sums(s);
                let ff = far_field_two_body(s);
                let b = in_plane_block(x - ff.x11 - ff.x12, y - ff.y11 - ff.y12, g.map(|v| v / r));
                (0..2).for_each(|a| (0..2).for_each(|c| out[a][c] += b[a][c]));
            }
        }
    }
    out
}

/// Block-sparse symmetric matrix (2×2 blocks) in compressed rows.
struct BlockCsr {
    start: Vec<usize>,
    col: Vec<usize>,
    val: Vec<[[f64; 2]; 2]>,
}

impl BlockCsr {
    /// From (row, column, block) entries over `n` spheres: bucketed by row, sorted by column
    /// within each row, duplicates (y-images, diagonal sums) added up.
    fn new(n: usize, entries: Vec<Block>) -> BlockCsr {
        let mut count = vec![0usize; n + 1];
        entries.iter().for_each(|e| count[e.0 + 1] += 1);
        (0..n).for_each(|i| count[i + 1] += count[i]);
        let mut fill = count.clone();
        let mut rows: Vec<(usize, [[f64; 2]; 2])> = vec![(0, [[0.0; 2]; 2]); entries.len()];
        for (i, j, b) in entries {
            rows[fill[i]] = (j, b);
            fill[i] += 1;
        }
        let (mut start, mut col, mut val): (Vec<usize>, Vec<usize>, Vec<[[f64; 2]; 2]>) =
            (vec![0; n + 1], Vec::new(), Vec::new());
        for i in 0..n {
            let row = &mut rows[count[i]..count[i + 1]];
            row.sort_unstable_by_key(|e| e.0);
            for &(j, b) in row.iter() {
                match val.last_mut() {
                    Some(v) if col.len() > start[i] && col.last() == Some(&j) => {
                        (0..2).for_each(|a| (0..2).for_each(|c| v[a][c] += b[a][c]))
                    }
                    _ => {
                        col.push(j);
                        val.push(b);
                    }
                }
            }
            start[i + 1] = col.len();
        }
        BlockCsr { start, col, val }
    }

    /// G = L C into `g` (m × m column-major, m = 2n) for C lower triangular (zero above the
    /// diagonal). Block columns j with 2j + 1 < k meet zeros of column k; a per-row cursor over
    /// the column-sorted entries skips them. Four columns at a time share each block load.
    fn mul_lower(&self, c: dense::Lower<'_>, mut g: Vec<f64>) -> Vec<f64> {
        let m = c.n;
        let mut first = self.start[..self.start.len() - 1].to_vec();
        let mut k = 0;
        while k < m {
            let w = (m - k).min(4);
            // Columns from row k down (rows above k are zero in all four).
            let x: [&[f64]; 4] = std::array::from_fn(|q| {
                let col = k + q.min(w - 1);
                &c.data[col * c.ld + k..col * c.ld + m]
            });
            for (i, f) in first.iter_mut().enumerate() {
                let end = self.start[i + 1];
                while *f < end && 2 * self.col[*f] + 1 < k {
                    *f += 1;
                }
                let mut y = [[0.0; 2]; 4];
                for (&j, b) in self.col[*f..end].iter().zip(&self.val[*f..end]) {
                    // k is a multiple of 4, so the cursor left 2j ≥ k: rows 2j − k, 2j + 1 − k.
                    let r = 2 * j - k;
                    for (yq, xq) in y.iter_mut().zip(&x) {
                        let (x0, x1) = (xq[r], xq[r + 1]);
                        yq[0] += b[0][0] * x0 + b[0][1] * x1;
                        yq[1] += b[1][0] * x0 + b[1][1] * x1;
                    }
                }
                for (q, yq) in y.iter().enumerate().take(w) {
                    g[(k + q) * m + 2 * i..(k + q) * m + 2 * i + 2].copy_from_slice(yq);
                }
            }
            k += w;
        }
        g
    }
}
