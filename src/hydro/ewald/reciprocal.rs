//! Reciprocal-space part of the Ewald sum (thesis eq 30): the lattice of wave vectors k ≠ 0 up
//! to a cutoff chosen from a bound on the truncated tail, the scalar M⁽²⁾(k)/V, and its
//! y-collapsed in-plane coefficients, so that a pair costs one short double sum of cosines.

use super::PI;
use crate::cell::Cell;

/// The reciprocal lattice of one cell and ξ, reduced for sums over in-plane separations.
#[derive(Clone, Debug)]
pub(super) struct Reciprocal {
    /// Reciprocal cutoff (|k| ≤ kc).
    pub(super) kc: f64,
    /// Half-space reciprocal list (kx, ky, kz, c), c = M⁽²⁾ scalar / V (eq 30), k ≠ 0, |k| ≤ kc.
    pub(super) kvecs: Vec<[f64; 4]>,
    /// y-collapsed in-plane reciprocal coefficients on (|m1|, |m3|), row length m3len[m1]:
    /// xx, zz multiply cos(k1 dx) cos(k3 dz); xz multiplies sin(k1 dx) sin(k3 dz).
    pub(super) m3max: usize,
    pub(super) m3len: Vec<usize>,
    cxx: Vec<f64>,
    czz: Vec<f64>,
    cxz: Vec<f64>,
}

/// Reciprocal envelope: |M⁽²⁾ᵢⱼ(k)|/V ≤ (6π/Vk²)(1 + k²/3)(1 + k²/4ξ² + k⁴/8ξ⁴) e^{−k²/4ξ²}.
pub(super) fn recip_envelope(xi: f64, vol: f64, k: f64) -> f64 {
    let k2 = k * k;
    let y = k2 / (4.0 * xi * xi);
    6.0 * PI / (vol * k2) * (1.0 + k2 / 3.0) * (1.0 + y + 2.0 * y * y) * (-y).exp()
}

/// M⁽²⁾ scalar of eq 30 divided by V: (6π/Vk²)(1 − k²/3)(1 + k²/4ξ² + k⁴/8ξ⁴) e^{−k²/4ξ²}.
pub(super) fn recip_scalar(xi: f64, vol: f64, k2: f64) -> f64 {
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

impl Reciprocal {
    /// The wave vectors of `cell` whose truncated tail of eq 30 is below `budget`, with their
    /// M⁽²⁾ scalars and the y-collapsed in-plane coefficients.
    pub(super) fn new(cell: &Cell, xi: f64, vol: f64, budget: f64) -> Reciprocal {
        let [l1, l2, l3] = cell.l;
        let (kc, kall) = recip_cutoff(cell, xi, vol, budget);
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
        Reciprocal { kc, kvecs, m3max, m3len, cxx, czz, cxz }
    }

    /// Reciprocal sum (1/V) Σ_{k≠0} cos(k·d) M⁽²⁾(k) (eq 30) for d = (dx, 0, dz), using the
    /// y-collapsed coefficients. Returns [xx, xz, zz].
    pub(super) fn inplane(&self, cell: &Cell, dx: f64, dz: f64, buf: &mut Vec<f64>) -> [f64; 3] {
        let n3 = self.m3max + 1;
        buf.clear();
        buf.resize(2 * n3, 0.0);
        let (cz, sz) = buf.split_at_mut(n3);
        let (s3, c3) = (2.0 * PI * dz / cell.l[2]).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        for m in 0..n3 {
            cz[m] = c;
            sz[m] = s;
            (c, s) = (c * c3 - s * s3, s * c3 + c * s3);
        }
        let (s1, c1) = (2.0 * PI * dx / cell.l[0]).sin_cos();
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

/// Reciprocal cutoff: Σ_{|k|>kc} envelope of eq 30 over the reciprocal lattice below `budget`.
/// Returns kc and the full list (m, |k|) of k ≠ 0 with |k| ≤ kc.
type KList = Vec<([i64; 3], f64)>;
fn recip_cutoff(cell: &Cell, xi: f64, vol: f64, budget: f64) -> (f64, KList) {
    let mut kmax = 2.0 * xi;
    while recip_envelope(xi, vol, kmax) > budget * 1e-8 {
        kmax *= 1.1;
    }
    let b: Vec<f64> = cell.l.iter().map(|l| 2.0 * PI / l).collect();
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
