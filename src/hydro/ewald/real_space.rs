//! Real-space part of the Ewald sum (thesis eq 29): the screened kernel M⁽¹⁾(r) with the RPY
//! overlap correction for images closer than r = 2, its sum over the images of an in-plane
//! separation, and the real-space cutoff chosen from a bound on the truncated tail.

use super::erfc::{erf, erf_over_x_series, erfc, erfc_fast};
use super::{Ewald, SQRT_PI, TWO_OVER_SQRT_PI};
use crate::cell::Cell;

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
/// r ≥ 2: M⁽¹⁾ of eq 29. r < 2: overlap RPY − D (eq 29 plus the overlap correction, docs/MODEL.md §Far field).
#[inline]
pub(super) fn real_ab(xi: f64, r: f64) -> (f64, f64) {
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

impl Ewald {
    /// Real-space sum (eq 29 + overlap correction) over images of the in-plane separation
    /// (dx, 0, dz) within the cutoff. Returns [xx, xz, zz].
    pub(super) fn real_inplane(&self, dx: f64, dz: f64, skip_origin: bool) -> [f64; 3] {
        real_inplane_sum(&self.cell, self.xi, self.rc, dx, dz, skip_origin)
    }
}

/// Real-space sum (eq 29 + overlap correction) over the images within `rc` of the in-plane
/// separation (dx, 0, dz), grouped in y-columns (n2 and −n2 give the same in-plane block).
/// `skip_origin` drops the γ = 0 term at zero separation (the self block). Returns [xx, xz, zz].
pub(super) fn real_inplane_sum(cell: &Cell, xi: f64, rc: f64, dx: f64, dz: f64, skip_origin: bool) -> [f64; 3] {
    let [l1, _, l3] = cell.l;
    let rc2 = rc * rc;
    let (mut xx, mut xz, mut zz) = (0.0, 0.0, 0.0);
    let n1lo = ((-rc - dx) / l1).ceil() as i64;
    let n1hi = ((rc - dx) / l1).floor() as i64;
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
            let (sa, sb) = y_column(xi, cell.l[1], rc, rho2, skip_origin);
            xx += sa + sb * x * x;
            zz += sa + sb * z * z;
            xz += sb * x * z;
        }
    }
    [xx, xz, zz]
}

/// The y-images n2 L2 (|r| ≤ rc) of one in-plane image at squared distance ρ²: the in-plane
/// block is sa δ + sb (dx, dz)(dx, dz)ᵀ. The γ = 0 term at ρ = 0 counts only without `skip_origin`.
#[inline]
pub(super) fn y_column(xi: f64, l2: f64, rc: f64, rho2: f64, skip_origin: bool) -> (f64, f64) {
    let nmax = ((rc * rc - rho2).max(0.0).sqrt() / l2).floor() as i64;
    let (mut sa, mut sb) = (0.0, 0.0);
    for n2 in 0..=nmax {
        let y = n2 as f64 * l2;
        let r2 = rho2 + y * y;
        let wgt = if n2 == 0 { 1.0 } else { 2.0 };
        if r2 == 0.0 {
            if !skip_origin {
                sa += real_ab(xi, 0.0).0;
            }
            continue;
        }
        let (a, b) = real_ab(xi, r2.sqrt());
        sa += wgt * a;
        sb += wgt * b / r2;
    }
    (sa, sb)
}

/// Real-space cutoff from a bound on the tail Σ_{|p|>rc} g(|p|), g the envelope of eq 29,
/// over the shifted lattice {d + r_γ} for every shift d. The tail is even and periodic in d,
/// so d is sampled on a grid over [0, L/2]³ with covering radius δ; for a sample d₀ every
/// image p of a shift within δ has |p| ≥ |p₀| − δ, so it is counted as g(|p₀| − δ) at
/// radius |p₀| + δ (radial bins of width λ/8, λ = 1/(2ξ²r) the decay length). rc is the
/// smallest radius whose binned tail is below `budget` for all samples; never below 2 so
/// every overlap correction is included.
pub(super) fn real_cutoff(cell: &Cell, xi: f64, budget: f64) -> f64 {
    let mut rmax = 2.0f64.max(1.0 / xi);
    while real_envelope(xi, rmax) > budget * 1e-6 {
        rmax *= 1.05;
    }
    let lam = 1.0 / (2.0 * xi * xi * rmax);
    let mut s = 2.0 * lam;
    let m = loop {
        let m = cell.l.map(|l| ((0.5 * l / s).ceil() as usize).max(1));
        if (m[0] + 1) * (m[1] + 1) * (m[2] + 1) <= 4096 {
            break m;
        }
        s *= 1.25;
    };
    let sp = [0, 1, 2].map(|i| 0.5 * cell.l[i] / m[i] as f64);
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
                for n1 in rng(d[0], cell.l[0]) {
                    let x = d[0] + n1 as f64 * cell.l[0];
                    for n2 in rng(d[1], cell.l[1]) {
                        let y = d[1] + n2 as f64 * cell.l[1];
                        let xy2 = x * x + y * y;
                        if xy2 > rmax * rmax {
                            continue;
                        }
                        for n3 in rng(d[2], cell.l[2]) {
                            let z = d[2] + n3 as f64 * cell.l[2];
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
