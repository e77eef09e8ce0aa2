//! Far-field mobility: Beenakker's (1986) Ewald sum of the Rotne–Prager–Yamakawa tensor in a
//! triply periodic cell, thesis appendix 1.1 eqs 26–31, as checked in `MODEL.md` ("Far field").
//!
//! Units: sphere radius a = 1, mobility in 1/(6πμa) (an isolated sphere has mobility 1).
//! Cell L1 × L2 × L3 (x horizontal, y thin, z vertical). All centres lie in one plane y = const,
//! so by the mirror symmetry y → −y the in-plane (x, z) 2×2 blocks are exact. Matrices are
//! ordered x1, z1, x2, z2, … and stored dense, row-major.
//!
//! Structure of the sum (eq 26): real space Σ_γ M⁽¹⁾(r + r_γ) (eq 29) plus reciprocal space
//! (1/V) Σ_{k≠0} cos(k·r) M⁽²⁾(k) (eq 30), plus for the self block the constant
//! 1 − (6ξ − 40ξ³/3)/√π with γ = 0 excluded. An image closer than r = 2 uses the RPY overlap form
//! (1 − 9r/32) I + (3r/32) r̂r̂: the difference (overlap − far form) is added to its real-space
//! term, which is then evaluated as `overlap − (far − M⁽¹⁾)` with a series for the smooth
//! screened part `far − M⁽¹⁾`, so it is exact and stable down to r = 0.
//!
//! Per-cell work (cutoffs, reciprocal list, y-collapsed reciprocal coefficients, self block) is
//! done once in [`Ewald::new`]; moving particles only costs the per-pair sums.

use std::f64::consts::PI;

/// Cell side lengths [L1, L2, L3] (x, y, z), in sphere radii.
pub type Cell = [f64; 3];

const SQRT_PI: f64 = 1.772_453_850_905_516;
const TWO_OVER_SQRT_PI: f64 = std::f64::consts::FRAC_2_SQRT_PI;

// ---------------------------------------------------------------------------------------------
// Error function (thesis eq 31)
// ---------------------------------------------------------------------------------------------

/// (erfc(c), exp(−c²)) at the Taylor centres c = 0.625 + 0.25 j, j = 0…9 (40-digit reference).
const ERFC_CENTRES: [(f64, f64); 10] = [
    (0.376759117811582, 0.676633846161729),
    (0.21592493894014034, 0.4650431881340563),
    (0.11161176829829224, 0.28206295169381546),
    (0.051829927217909674, 0.1509774184559146),
    (0.021556266760016336, 0.07131668269775804),
    (0.00800994232988003, 0.02972921638615875),
    (0.0026540293594823415, 0.010936767510604966),
    (0.0007829382178911192, 0.003550648557242539),
    (0.00020537573614121745, 0.0010172778436147007),
    (4.785483974377341e-05, 0.00025720811880066503),
];

/// erf(x)/x by its Maclaurin series, for |x| < 0.5 (terms fall by > 4 each).
fn erf_over_x_series(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = 1.0; // (−1)^n x^{2n} / n!
    let mut sum = 1.0;
    for n in 1..40 {
        term *= -x2 / n as f64;
        let t = term / (2 * n + 1) as f64;
        sum += t;
        if t.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    TWO_OVER_SQRT_PI * sum
}

/// erfc(x) for x ≥ 3 by the even contraction of Laplace's continued fraction
/// erfc x = (2x/√π) e^{−x²} / (2x²+1 − 1·2/(2x²+5 − 3·4/(2x²+9 − …))), depth chosen so the
/// truncation is below 2e-17 relative (checked against 40-digit values). `emx2` = exp(−x²).
fn erfc_cf(x: f64, emx2: f64) -> f64 {
    let depth = if x < 3.5 {
        16
    } else if x < 4.0 {
        13
    } else if x < 5.0 {
        11
    } else if x < 6.0 {
        8
    } else if x < 8.0 {
        7
    } else {
        5
    };
    let b = 2.0 * x * x + 1.0;
    let mut t = 0.0;
    for n in (1..=depth).rev() {
        let nf = n as f64;
        t = ((2.0 * nf - 1.0) * (2.0 * nf)) / (b + 4.0 * nf - t);
    }
    TWO_OVER_SQRT_PI * x * emx2 / (b - t)
}

/// erfc(c + h) for x in [0.5, 3): Taylor series about the nearest centre, using
/// dⁿ erfc/dxⁿ = (−1)ⁿ (2/√π) H_{n−1}(x) e^{−x²} (Hermite polynomials), |h| ≤ 1/8.
fn erfc_taylor(x: f64) -> f64 {
    let j = (((x - 0.5) * 4.0) as usize).min(9);
    let c = 0.625 + 0.25 * j as f64;
    let (ec, emc2) = ERFC_CENTRES[j];
    let h = x - c;
    let mut hm2 = 0.0; // H_{n-2}
    let mut hm1 = 1.0; // H_{n-1}, starting with H_0
    let mut p = 1.0; // (−h)^n / n!
    let mut sum = 0.0;
    for n in 1..40 {
        p *= -h / n as f64;
        let t = p * hm1;
        sum += t;
        if t.abs() < 1e-18 && n > 2 {
            break;
        }
        // H_n = 2c H_{n−1} − 2(n−1) H_{n−2}
        let hn = 2.0 * c * hm1 - 2.0 * (n - 1) as f64 * hm2;
        hm2 = hm1;
        hm1 = hn;
    }
    ec + TWO_OVER_SQRT_PI * emc2 * sum
}

/// exp(−x²) to full relative accuracy (x² split exactly: x = hi + lo with a 26-bit hi).
fn exp_mx2(x: f64) -> f64 {
    let hi = f64::from_bits(x.to_bits() & 0xffff_ffff_f800_0000);
    let lo = x - hi;
    (-hi * hi).exp() * (-lo * (x + hi)).exp()
}

/// Complementary error function erfc x = (2/√π) ∫ₓ^∞ e^{−t²} dt (thesis eq 31).
/// Relative error ≲ 1e-15 for all finite x (until underflow near x = 27.3).
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        x
    } else if x < 0.0 {
        2.0 - erfc(-x)
    } else if x < 0.5 {
        1.0 - x * erf_over_x_series(x)
    } else if x < 3.0 {
        erfc_taylor(x)
    } else if x < 27.3 {
        erfc_cf(x, exp_mx2(x))
    } else {
        0.0
    }
}

/// Error function erf x = 1 − erfc x (series near 0 for full relative accuracy).
pub fn erf(x: f64) -> f64 {
    if x.abs() < 0.5 {
        x * erf_over_x_series(x)
    } else {
        1.0 - erfc(x)
    }
}

/// erfc for the Ewald hot path, given exp(−x²) (absolute accuracy ~1e-16 is all that is needed).
#[inline]
fn erfc_fast(x: f64, emx2: f64) -> f64 {
    if x >= 3.0 {
        if x < 27.3 {
            erfc_cf(x, emx2)
        } else {
            0.0
        }
    } else {
        erfc(x)
    }
}

// ---------------------------------------------------------------------------------------------
// Real-space kernel (eq 29) and free-space RPY
// ---------------------------------------------------------------------------------------------

/// P(x) = (erf x − 2x e^{−x²}/√π)/(2x³) = (2/√π) Σ (−1)ⁿ x²ⁿ/(n!(2n+3)).
fn p_fun(x: f64) -> f64 {
    if x < 1.0 {
        let x2 = x * x;
        let mut term = 1.0;
        let mut sum = 1.0 / 3.0;
        for n in 1..60 {
            term *= -x2 / n as f64;
            let t = term / (2 * n + 3) as f64;
            sum += t;
            if t.abs() < 1e-18 {
                break;
            }
        }
        TWO_OVER_SQRT_PI * sum
    } else {
        (erf(x) - TWO_OVER_SQRT_PI * x * (-x * x).exp()) / (2.0 * x * x * x)
    }
}

/// Screened part D = (far RPY) − M⁽¹⁾ as (δ, r̂r̂) coefficients; regular at r = 0 where
/// D = (6ξ − 40ξ³/3)/√π I (the eq 26a self constant).
fn screened(xi: f64, r: f64) -> (f64, f64) {
    let x = xi * r;
    let x2 = x * x;
    let g = (-x2).exp() / SQRT_PI;
    let eox = if x < 0.5 { erf_over_x_series(x) } else { erf(x) / x };
    let p = p_fun(x);
    let xi3 = xi * xi * xi;
    let da = xi * (0.75 * eox - g * (3.0 * x2 - 4.5)) + xi3 * (p - g * (4.0 * x2 * x2 - 20.0 * x2 + 14.0));
    let db = xi * (0.75 * eox - g * (1.5 - 3.0 * x2)) + xi3 * (-3.0 * p - g * (16.0 * x2 - 4.0 * x2 * x2 - 2.0));
    (da, db)
}

/// Real-space term for one image at distance r: coefficients (A, B) of A δᵢⱼ + B r̂ᵢr̂ⱼ.
/// r ≥ 2: M⁽¹⁾ of eq 29. r < 2: overlap RPY − D (eq 29 plus the MODEL.md overlap correction).
#[inline]
fn real_ab(xi: f64, r: f64) -> (f64, f64) {
    if r < 2.0 {
        let (da, db) = screened(xi, r);
        (1.0 - 9.0 * r / 32.0 - da, 3.0 * r / 32.0 - db)
    } else {
        let x = xi * r;
        let e = (-x * x).exp();
        let ec = erfc_fast(x, e);
        let r2 = r * r;
        let ir = 1.0 / r;
        let ir3 = ir * ir * ir;
        let xi2 = xi * xi;
        let xi3 = xi2 * xi;
        let xi5 = xi3 * xi2;
        let xi7 = xi5 * xi2;
        let g = e / SQRT_PI;
        let q4 = 4.0 * xi7 * r2 * r2;
        let a = ec * (0.75 * ir + 0.5 * ir3)
            + g * (q4 + 3.0 * xi3 * r2 - 20.0 * xi5 * r2 - 4.5 * xi + 14.0 * xi3 + xi / r2);
        let b = ec * (0.75 * ir - 1.5 * ir3)
            + g * (-q4 - 3.0 * xi3 * r2 + 16.0 * xi5 * r2 + 1.5 * xi - 2.0 * xi3 - 3.0 * xi / r2);
        (a, b)
    }
}

/// Envelope of |M⁽¹⁾ᵢⱼ(r)| (sum of absolute values of all terms of eq 29), for cutoff choice.
fn real_envelope(xi: f64, r: f64) -> f64 {
    let x = xi * r;
    let (xi2, ir) = (xi * xi, 1.0 / r);
    let (xi3, r2) = (xi2 * xi, r * r);
    let (xi5, xi7) = (xi3 * xi2, xi3 * xi2 * xi2);
    let poly = 8.0 * xi7 * r2 * r2 + 6.0 * xi3 * r2 + 36.0 * xi5 * r2 + 6.0 * xi + 16.0 * xi3 + 4.0 * xi / r2;
    erfc(x) * (1.5 * ir + 2.0 * ir * ir * ir) + (-x * x).exp() / SQRT_PI * poly
}

/// RPY (δ, r̂r̂) coefficients at distance r > 0: far form for r ≥ 2, overlap form for r < 2.
#[inline]
fn rpy_ab(r: f64) -> (f64, f64) {
    if r < 2.0 {
        (1.0 - 9.0 * r / 32.0, 3.0 * r / 32.0)
    } else {
        let ir = 1.0 / r;
        let ir3 = ir * ir * ir;
        (0.75 * ir + 0.5 * ir3, 0.75 * ir - 1.5 * ir3)
    }
}

/// Free-space RPY in-plane block [[xx, xz], [zx, zz]] for separation (dx, dy, dz): far form
/// (3/4r + 1/2r³) I + (3/4r − 3/2r³) r̂r̂ for r ≥ 2, overlap form (1 − 9r/32) I + (3r/32) r̂r̂
/// for r < 2 (MODEL.md), I at r = 0.
pub fn rpy_block(dx: f64, dy: f64, dz: f64) -> [[f64; 2]; 2] {
    let r2 = dx * dx + dy * dy + dz * dz;
    if r2 == 0.0 {
        return [[1.0, 0.0], [0.0, 1.0]];
    }
    let (a, b) = rpy_ab(r2.sqrt());
    let c = b / r2;
    let xz = c * dx * dz;
    [[a + c * dx * dx, xz], [xz, a + c * dz * dz]]
}

// ---------------------------------------------------------------------------------------------
// Ewald sum
// ---------------------------------------------------------------------------------------------

/// Beenakker Ewald sum of the RPY tensor (thesis eqs 26–31).
#[derive(Clone, Debug)]
pub struct Ewald {
    cell: Cell,
    vol: f64,
    xi: f64,
    tol: f64,
    /// Real-space cutoff radius (images with |r + r_γ| ≤ rc are summed).
    rc: f64,
    /// Reciprocal cutoff (|k| ≤ kc).
    kc: f64,
    /// Half-space reciprocal list (kx, ky, kz, c), c = M⁽²⁾ scalar / V (eq 30), k ≠ 0, |k| ≤ kc.
    kvecs: Vec<[f64; 4]>,
    /// y-collapsed in-plane reciprocal coefficients on (|m1|, |m3|), row length m3len[m1]:
    /// xx, zz multiply cos(k1 dx) cos(k3 dz); xz multiplies sin(k1 dx) sin(k3 dz).
    m3max: usize,
    m3len: Vec<usize>,
    cxx: Vec<f64>,
    czz: Vec<f64>,
    cxz: Vec<f64>,
    self_in: [[f64; 2]; 2],
}

/// Reciprocal envelope: |M⁽²⁾ᵢⱼ(k)|/V ≤ (6π/Vk²)(1 + k²/3)(1 + k²/4ξ² + k⁴/8ξ⁴) e^{−k²/4ξ²}.
fn recip_envelope(xi: f64, vol: f64, k: f64) -> f64 {
    let k2 = k * k;
    let y = k2 / (4.0 * xi * xi);
    6.0 * PI / (vol * k2) * (1.0 + k2 / 3.0) * (1.0 + y + 2.0 * y * y) * (-y).exp()
}

/// M⁽²⁾ scalar of eq 30 divided by V: (6π/Vk²)(1 − k²/3)(1 + k²/4ξ² + k⁴/8ξ⁴) e^{−k²/4ξ²}.
fn recip_scalar(xi: f64, vol: f64, k2: f64) -> f64 {
    let y = k2 / (4.0 * xi * xi);
    6.0 * PI / (vol * k2) * (1.0 - k2 / 3.0) * (1.0 + y + 2.0 * y * y) * (-y).exp()
}

/// Smallest cutoff R such that Σ of `env` over the points beyond R is below `budget`, given
/// the points as (distance, envelope) pairs. Returns 0 if all points can be dropped.
fn tail_cutoff(mut pts: Vec<(f64, f64)>, budget: f64) -> f64 {
    pts.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut acc = 0.0;
    for &(r, g) in &pts {
        acc += g;
        if acc >= budget {
            return r;
        }
    }
    0.0
}

impl Ewald {
    /// Ewald sum for `cell` with the thesis default ξ = √π / V^(1/3); cutoffs chosen so the
    /// truncation error of each entry is below `tol` (absolute).
    pub fn new(cell: Cell, tol: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        let xi = PI.sqrt() / (cell[0] * cell[1] * cell[2]).cbrt();
        Ewald::with_xi(cell, tol, xi)
    }

    /// Like [`Ewald::new`] but with the splitting parameter ξ chosen to minimise the estimated
    /// per-pair cost (real-space terms are ~30× dearer than y-collapsed reciprocal ones).
    /// Same matrix as any other ξ to within `tol`.
    pub fn new_fast(cell: Cell, tol: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        let xi0 = PI.sqrt() / (cell[0] * cell[1] * cell[2]).cbrt();
        let mut best: Option<(f64, Ewald)> = None;
        for f in [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0] {
            let e = Ewald::with_xi(cell, tol, f * xi0)?;
            let c = e.cost_estimate();
            if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                best = Some((c, e));
            }
        }
        Ok(best.expect("candidates").1)
    }

    /// Ewald sum with a given splitting parameter ξ > 0 (any ξ gives the same matrix to `tol`).
    pub fn with_xi(cell: Cell, tol: f64, xi: f64) -> Result<Ewald, String> {
        check_cell(cell)?;
        if !(tol.is_finite() && tol > 0.0) {
            return Err(format!("tolerance must be finite and > 0, got {tol}"));
        }
        if !(xi.is_finite() && xi > 0.0) {
            return Err(format!("xi must be finite and > 0, got {xi}"));
        }
        let [l1, l2, l3] = cell;
        let vol = l1 * l2 * l3;
        let rc = real_cutoff(cell, xi, tol / 2.0);
        let (kc, kall) = recip_cutoff(cell, xi, vol, tol / 2.0);

        // Half-space list for the general 3-D block; y-collapsed coefficients for in-plane use.
        let mut kvecs = Vec::new();
        let (mut m1max, mut m3max) = (0usize, 0usize);
        for &(m, _) in &kall {
            m1max = m1max.max(m[0].unsigned_abs() as usize);
            m3max = m3max.max(m[2].unsigned_abs() as usize);
        }
        let w = m3max + 1;
        let mut cxx = vec![0.0; (m1max + 1) * w];
        let mut czz = vec![0.0; (m1max + 1) * w];
        let mut cxz = vec![0.0; (m1max + 1) * w];
        let mut m3len = vec![0usize; m1max + 1];
        for &(m, _) in &kall {
            let k = [2.0 * PI * m[0] as f64 / l1, 2.0 * PI * m[1] as f64 / l2, 2.0 * PI * m[2] as f64 / l3];
            let k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
            let c = recip_scalar(xi, vol, k2);
            if m[0] > 0 || (m[0] == 0 && (m[1] > 0 || (m[1] == 0 && m[2] > 0))) {
                kvecs.push([k[0], k[1], k[2], c]);
            }
            let (a1, a3) = (m[0].unsigned_abs() as usize, m[2].unsigned_abs() as usize);
            let i = a1 * w + a3;
            cxx[i] += c * (1.0 - k[0] * k[0] / k2);
            czz[i] += c * (1.0 - k[2] * k[2] / k2);
            cxz[i] += c * (k[0] * k[2]).abs() / k2;
            m3len[a1] = m3len[a1].max(a3 + 1);
        }
        let mut e = Ewald { cell, vol, xi, tol, rc, kc, kvecs, m3max, m3len, cxx, czz, cxz, self_in: [[0.0; 2]; 2] };
        // Self block, eq 26a: 1 − (6ξ − 40ξ³/3)/√π + Σ_{γ≠0} M⁽¹⁾(r_γ) + (1/V) Σ_{k≠0} M⁽²⁾(k).
        let s = 1.0 - (6.0 * xi - 40.0 * xi * xi * xi / 3.0) / SQRT_PI;
        let mut buf = Vec::new();
        let re = e.real_inplane(0.0, 0.0, true);
        let rk = e.recip_inplane(0.0, 0.0, &mut buf);
        e.self_in = [[s + re[0] + rk[0], re[1] + rk[1]], [re[1] + rk[1], s + re[2] + rk[2]]];
        Ok(e)
    }

    /// Splitting parameter ξ.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// Cell [L1, L2, L3].
    pub fn cell(&self) -> Cell {
        self.cell
    }
    /// Requested absolute tolerance.
    pub fn tol(&self) -> f64 {
        self.tol
    }
    /// Real-space cutoff radius rc and reciprocal cutoff kc.
    pub fn cutoffs(&self) -> (f64, f64) {
        (self.rc, self.kc)
    }
    /// Number of stored half-space reciprocal vectors.
    pub fn n_kvecs(&self) -> usize {
        self.kvecs.len()
    }

    /// Estimated per-pair cost in units of one y-collapsed reciprocal term.
    fn cost_estimate(&self) -> f64 {
        let real = 4.0 * PI / 3.0 * self.rc.powi(3) / self.vol / 2.0;
        let recip: usize = self.m3len.iter().sum();
        30.0 * real + recip as f64 + 2.0 * (self.m3len.len() + self.m3max) as f64
    }

    /// In-plane self mobility [[xx, xz], [zx, zz]] (eq 26a): self term
    /// 1 − (6ξ − 40ξ³/3)/√π, the sphere's own images and the reciprocal sum.
    pub fn self_block(&self) -> [[f64; 2]; 2] {
        self.self_in
    }

    /// In-plane pair block for separation (dx, dz) between two distinct spheres in the plane
    /// y = 0 (eq 26c, all images; overlapping images use the RPY overlap form).
    pub fn pair_block(&self, dx: f64, dz: f64) -> [[f64; 2]; 2] {
        let mut buf = Vec::new();
        self.pair_block_buf(dx, dz, &mut buf)
    }

    fn pair_block_buf(&self, dx: f64, dz: f64, buf: &mut Vec<f64>) -> [[f64; 2]; 2] {
        let dx = min_image(dx, self.cell[0]);
        let dz = min_image(dz, self.cell[2]);
        let re = self.real_inplane(dx, dz, false);
        let rk = self.recip_inplane(dx, dz, buf);
        let xz = re[1] + rk[1];
        [[re[0] + rk[0], xz], [xz, re[2] + rk[2]]]
    }

    /// Full 2N × 2N in-plane mobility for positions [[x, z]; N], row-major, order x1, z1, x2, …
    pub fn mobility(&self, pos: &[[f64; 2]]) -> Vec<f64> {
        let mut buf = Vec::new();
        assemble(pos, self.self_in, |dx, dz| self.pair_block_buf(dx, dz, &mut buf))
    }

    /// Full 3 × 3 Ewald pair block for a general 3-D separation d (eq 26c; brute-force sums
    /// over the 3-D image and half-space reciprocal lists). For testing the y-decoupling and
    /// the in-plane fast path.
    pub fn pair_block_3d(&self, d: [f64; 3]) -> [[f64; 3]; 3] {
        let [l1, l2, l3] = self.cell;
        let d = [d[0] - l1 * (d[0] / l1).round(), d[1] - l2 * (d[1] / l2).round(), d[2] - l3 * (d[2] / l3).round()];
        let rc = self.rc;
        let mut m = [[0.0; 3]; 3];
        let range = |c: f64, l: f64, w: f64| ((-w - c) / l).ceil() as i64..=((w - c) / l).floor() as i64;
        for n1 in range(d[0], l1, rc) {
            let x = d[0] + n1 as f64 * l1;
            for n2 in range(d[1], l2, rc) {
                let y = d[1] + n2 as f64 * l2;
                for n3 in range(d[2], l3, rc) {
                    let z = d[2] + n3 as f64 * l3;
                    let r2 = x * x + y * y + z * z;
                    if r2 > rc * rc {
                        continue;
                    }
                    let r = r2.sqrt();
                    let (a, b) = real_ab(self.xi, r);
                    let v = [x, y, z];
                    for (i, row) in m.iter_mut().enumerate() {
                        row[i] += a;
                        if r2 > 0.0 {
                            for (j, e) in row.iter_mut().enumerate() {
                                *e += b * v[i] * v[j] / r2;
                            }
                        }
                    }
                }
            }
        }
        for kv in &self.kvecs {
            let k2 = kv[0] * kv[0] + kv[1] * kv[1] + kv[2] * kv[2];
            let c = 2.0 * kv[3] * (kv[0] * d[0] + kv[1] * d[1] + kv[2] * d[2]).cos();
            for (i, row) in m.iter_mut().enumerate() {
                for (j, e) in row.iter_mut().enumerate() {
                    let delta = if i == j { 1.0 } else { 0.0 };
                    *e += c * (delta - kv[i] * kv[j] / k2);
                }
            }
        }
        m
    }

    /// Real-space sum (eq 29 + overlap correction) over images of the in-plane separation
    /// (dx, 0, dz), grouped in y-columns (n2 and −n2 give the same in-plane block).
    /// Returns [xx, xz, zz].
    fn real_inplane(&self, dx: f64, dz: f64, skip_origin: bool) -> [f64; 3] {
        let [l1, l2, l3] = self.cell;
        let rc2 = self.rc * self.rc;
        let (mut xx, mut xz, mut zz) = (0.0, 0.0, 0.0);
        let n1lo = ((-self.rc - dx) / l1).ceil() as i64;
        let n1hi = ((self.rc - dx) / l1).floor() as i64;
        for n1 in n1lo..=n1hi {
            let x = dx + n1 as f64 * l1;
            let rem = rc2 - x * x;
            if rem < 0.0 {
                continue;
            }
            let w = rem.sqrt();
            let n3lo = ((-w - dz) / l3).ceil() as i64;
            let n3hi = ((w - dz) / l3).floor() as i64;
            for n3 in n3lo..=n3hi {
                let z = dz + n3 as f64 * l3;
                let rho2 = x * x + z * z;
                if rho2 > rc2 {
                    continue;
                }
                let nmax = ((rc2 - rho2).sqrt() / l2).floor() as i64;
                let (mut sa, mut sb) = (0.0, 0.0);
                for n2 in 0..=nmax {
                    let y = n2 as f64 * l2;
                    let r2 = rho2 + y * y;
                    let wgt = if n2 == 0 { 1.0 } else { 2.0 };
                    if r2 == 0.0 {
                        if !skip_origin {
                            sa += real_ab(self.xi, 0.0).0;
                        }
                        continue;
                    }
                    let (a, b) = real_ab(self.xi, r2.sqrt());
                    sa += wgt * a;
                    sb += wgt * b / r2;
                }
                xx += sa + sb * x * x;
                zz += sa + sb * z * z;
                xz += sb * x * z;
            }
        }
        [xx, xz, zz]
    }

    /// Reciprocal sum (1/V) Σ_{k≠0} cos(k·d) M⁽²⁾(k) (eq 30) for d = (dx, 0, dz), using the
    /// y-collapsed coefficients. Returns [xx, xz, zz].
    fn recip_inplane(&self, dx: f64, dz: f64, buf: &mut Vec<f64>) -> [f64; 3] {
        let n3 = self.m3max + 1;
        buf.clear();
        buf.resize(2 * n3, 0.0);
        let (cz, sz) = buf.split_at_mut(n3);
        let (s3, c3) = (2.0 * PI * dz / self.cell[2]).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        for m in 0..n3 {
            cz[m] = c;
            sz[m] = s;
            (c, s) = (c * c3 - s * s3, s * c3 + c * s3);
        }
        let (s1, c1) = (2.0 * PI * dx / self.cell[0]).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let (mut xx, mut xz, mut zz) = (0.0, 0.0, 0.0);
        for (m1, &len) in self.m3len.iter().enumerate() {
            let row = m1 * n3;
            let (mut axx, mut azz, mut axz) = (0.0, 0.0, 0.0);
            for m3 in 0..len {
                axx += self.cxx[row + m3] * cz[m3];
                azz += self.czz[row + m3] * cz[m3];
                axz += self.cxz[row + m3] * sz[m3];
            }
            xx += c * axx;
            zz += c * azz;
            xz += s * axz;
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        [xx, xz, zz]
    }
}

/// Minimum-image reduction of a separation component to [−L/2, L/2] (cheap for the usual
/// |d| < 1.5 L; `round` is a libm call on baseline x86-64).
#[inline]
pub(crate) fn min_image(d: f64, l: f64) -> f64 {
    let h = 0.5 * l;
    if d > h {
        if d <= 3.0 * h {
            d - l
        } else {
            d - l * (d / l).round()
        }
    } else if d < -h {
        if d >= -3.0 * h {
            d + l
        } else {
            d - l * (d / l).round()
        }
    } else {
        d
    }
}

fn check_cell(cell: Cell) -> Result<(), String> {
    if cell.iter().all(|l| l.is_finite() && *l > 0.0) {
        Ok(())
    } else {
        Err(format!("cell sides must be finite and > 0, got {cell:?}"))
    }
}

/// Real-space cutoff from a bound on the tail Σ_{|p|>rc} g(|p|), g the envelope of eq 29,
/// over the shifted lattice {d + r_γ} for every shift d. The tail is even and periodic in d,
/// so d is sampled on a grid over [0, L/2]³ with covering radius δ; for a sample d₀ every
/// image p of a shift within δ has |p| ≥ |p₀| − δ, so it is counted as g(|p₀| − δ) at
/// radius |p₀| + δ (radial bins of width λ/8, λ = 1/(2ξ²r) the decay length). rc is the
/// smallest radius whose binned tail is below `budget` for all samples; never below 2 so
/// every overlap correction is included.
fn real_cutoff(cell: Cell, xi: f64, budget: f64) -> f64 {
    let mut rmax = 2.0f64.max(1.0 / xi);
    while real_envelope(xi, rmax) > budget * 1e-6 {
        rmax *= 1.05;
    }
    let lam = 1.0 / (2.0 * xi * xi * rmax);
    let mut s = 2.0 * lam;
    let m = loop {
        let m = cell.map(|l| ((0.5 * l / s).ceil() as usize).max(1));
        if (m[0] + 1) * (m[1] + 1) * (m[2] + 1) <= 4096 {
            break m;
        }
        s *= 1.25;
    };
    let sp = [0, 1, 2].map(|i| 0.5 * cell[i] / m[i] as f64);
    let delta = 0.5 * (sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2]).sqrt();
    let bw = lam / 8.0;
    let nb = ((rmax + delta) / bw).ceil() as usize + 2;
    // Non-increasing envelope on bin lower edges.
    let mut gm = vec![0.0f64; nb];
    for b in (0..nb).rev() {
        let g = real_envelope(xi, (b as f64 * bw).max(1e-3));
        gm[b] = if b + 1 < nb { g.max(gm[b + 1]) } else { g };
    }
    let mut cmax = vec![0.0f64; nb];
    let mut hist = vec![0.0f64; nb];
    let rng = |c: f64, l: f64| ((-rmax - c) / l).ceil() as i64..=((rmax - c) / l).floor() as i64;
    for i0 in 0..=m[0] {
        for i1 in 0..=m[1] {
            for i2 in 0..=m[2] {
                let d = [i0 as f64 * sp[0], i1 as f64 * sp[1], i2 as f64 * sp[2]];
                hist.iter_mut().for_each(|h| *h = 0.0);
                for n1 in rng(d[0], cell[0]) {
                    let x = d[0] + n1 as f64 * cell[0];
                    for n2 in rng(d[1], cell[1]) {
                        let y = d[1] + n2 as f64 * cell[1];
                        let xy2 = x * x + y * y;
                        if xy2 > rmax * rmax {
                            continue;
                        }
                        for n3 in rng(d[2], cell[2]) {
                            let z = d[2] + n3 as f64 * cell[2];
                            let r = (xy2 + z * z).sqrt();
                            if r <= rmax {
                                let lo = ((r - delta).max(0.0) / bw) as usize;
                                let at = (((r + delta) / bw) as usize).min(nb - 1);
                                hist[at] += gm[lo];
                            }
                        }
                    }
                }
                let mut acc = 0.0;
                for b in (0..nb).rev() {
                    acc += hist[b];
                    cmax[b] = cmax[b].max(acc);
                }
            }
        }
    }
    let bstar = (0..nb).rev().find(|&b| cmax[b] >= budget).map_or(0, |b| b + 1);
    (bstar as f64 * bw).max(2.0)
}

/// Reciprocal cutoff: Σ_{|k|>kc} envelope of eq 30 over the reciprocal lattice below `budget`.
/// Returns kc and the full list (m, |k|) of k ≠ 0 with |k| ≤ kc.
type KList = Vec<([i64; 3], f64)>;
fn recip_cutoff(cell: Cell, xi: f64, vol: f64, budget: f64) -> (f64, KList) {
    let mut kmax = 2.0 * xi;
    while recip_envelope(xi, vol, kmax) > budget * 1e-8 {
        kmax *= 1.1;
    }
    let b: Vec<f64> = cell.iter().map(|l| 2.0 * PI / l).collect();
    let mm: Vec<i64> = b.iter().map(|bi| (kmax / bi).floor() as i64).collect();
    let mut all = Vec::new();
    for m1 in -mm[0]..=mm[0] {
        for m2 in -mm[1]..=mm[1] {
            for m3 in -mm[2]..=mm[2] {
                if m1 == 0 && m2 == 0 && m3 == 0 {
                    continue;
                }
                let k = ((m1 as f64 * b[0]).powi(2) + (m2 as f64 * b[1]).powi(2) + (m3 as f64 * b[2]).powi(2)).sqrt();
                if k <= kmax {
                    all.push(([m1, m2, m3], k));
                }
            }
        }
    }
    let pts: Vec<(f64, f64)> = all.iter().map(|&(_, k)| (k, recip_envelope(xi, vol, k))).collect();
    let kc = tail_cutoff(pts, budget);
    all.retain(|&(_, k)| k <= kc);
    (kc, all)
}

/// Assemble the symmetric 2N × 2N in-plane mobility from a self block and a pair function.
pub(crate) fn assemble(
    pos: &[[f64; 2]],
    self_b: [[f64; 2]; 2],
    mut pair: impl FnMut(f64, f64) -> [[f64; 2]; 2],
) -> Vec<f64> {
    let n = pos.len();
    let w = 2 * n;
    let mut m = vec![0.0; w * w];
    for i in 0..n {
        for (a, row) in self_b.iter().enumerate() {
            for (b, v) in row.iter().enumerate() {
                m[(2 * i + a) * w + 2 * i + b] = *v;
            }
        }
        for j in i + 1..n {
            let p = pair(pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]);
            for (a, row) in p.iter().enumerate() {
                for (b, v) in row.iter().enumerate() {
                    m[(2 * i + a) * w + 2 * j + b] = *v;
                    m[(2 * j + b) * w + 2 * i + a] = *v;
                }
            }
        }
    }
    m
}
