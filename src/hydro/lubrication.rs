//! Two-sphere lubrication for equal spheres (λ = 1): exact Jeffrey & Onishi (1984) resistance
//! scalars X^A, Y^A, the far-field two-body part (inverse two-sphere RPY) and the correction
//! R2B − R2B∞ added to the far-field resistance (Durlofsky, Brady & Bossis 1987).
//!
//! Units: radius a = 1, s = centre distance, gap ξ = s − 2, t = 2/s, resistance in 6πμa.
//! Equation numbers: thesis appendix eqs 32–50 as corrected in docs/MODEL.md (§Near field,
//! §Corrections to the printed thesis): eq 35 uses 2^(−m)(1+λ)^(−m) f_m, eq 42 f8 starts with 279λ², eq 44 has
//! the 1/375 (so g3 = 0 for Y^A at λ = 1). With a1 = a2 the prefactor −½(1+λ) of eqs 35, 41 is −1.
//!
//! Accuracy (measured; see the tests):
//! * Series: [`N_TERMS`] = 400 terms. Against a 1600-term sum the truncation error peaks near
//!   contact: the contact constants are off by −3.0e-7 (X11), −6.3e-7 (X12), −2.0e-7 (Y11) and
//!   −2.1e-7 (Y12) absolute; relative, the worst is 1.2e-7 (Y12A, ξ ≈ 5e-4), X stays below 3.3e-9.
//!   s = 2.01: < 5e-8 absolute; s ≥ 2.1: < 1e-15. Contact sums X11+X12 and Y11+Y12: 3.2e-7 and
//!   2e-9. The exact bispherical X of `checks.json` confirm this (X12A at s = 2.0001 is 6.4e-7 off).
//! * No near-contact switch: the singular terms (1/ξ, ln ξ, ξ ln ξ) are closed forms and the
//!   residual series converges absolutely at t = 1 (terms O(m⁻³)), so it is used down to ξ = 0
//!   ([`XI_FLOOR`] only avoids ∞). The near-contact forms of docs/MODEL.md §Near field
//!   ([`Lubrication::near_contact`]) differ from it by 3.4e-8 (ξ = 1e-6), 3.8e-7 (1e-5),
//!   1.2e-6 (3e-5) and 4.4e-6 (1e-4) relative (Y11A worst; error O(ξ)), so a switch to them would
//!   have to sit below ξ ≈ 2.5e-5 to keep 1e-6.
//! * Table: [`Lubrication::exact`] interpolates the four residual sums with cubic Hermite (exact
//!   values and slopes) on [`TABLE_INTERVALS`] = 1024 uniform intervals in t ∈ [0, 1], which
//!   covers every s ≥ 2. Max relative error against [`Lubrication::exact_series`], 200 000 points
//!   each: 6.4e-12 on (2 + 1e-4, 4], 2e-13 for gaps 1e-12…1e-4, 2e-14 on (4, 1000].
//! * Cost (release, x86-64): `new()` ≈ 8 ms (≈ 20 ms as wasm32 under node), `exact()` ≈ 30–45 ns
//!   (wasm ≈ 60–80 ns), `exact_series()` ≈ 0.5 µs.

/// Residual-series terms kept (f_m for m ≤ N_TERMS). See the module doc for the measured error.
pub const N_TERMS: usize = 400;
/// Uniform cubic-Hermite intervals in t = 2/s ∈ [0, 1] for the tabulated residual sums.
pub const TABLE_INTERVALS: usize = 1024;
/// Smallest gap evaluated; `s − 2` below this is raised to it (the caller clamps much earlier).
pub const XI_FLOOR: f64 = 1e-12;

/// X^A g-coefficients at λ = 1 (thesis eq 37): g1 = 2λ²/(1+λ)³, g2 = λ(1+7λ+λ²)/(5(1+λ)³),
/// g3 = (1+18λ−29λ²+18λ³+λ⁴)/(42(1+λ)³).
pub const XA_G: [f64; 3] = [0.25, 9.0 / 40.0, 3.0 / 112.0];
/// Y^A g2 at λ = 1 (eq 43): 4λ(2+λ+2λ²)/(15(1+λ)³); g3 (corrected eq 44) is 0 at λ = 1.
pub const YA_G2: f64 = 1.0 / 6.0;

/// Near-contact constants quoted in docs/MODEL.md §Near field: X11A, −X12A, Y11A, −Y12A minus their singular terms.
pub const MODEL_CONTACT_CONSTANTS: [f64; 4] = [0.9953609, 0.3502195, 0.998324, 0.273663];

/// Two-sphere resistance scalars for equal spheres at centre distance s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairScalars {
    pub x11: f64,
    pub x12: f64,
    pub y11: f64,
    pub y12: f64,
}

impl std::ops::Sub for PairScalars {
    type Output = PairScalars;
    fn sub(self, o: PairScalars) -> PairScalars {
        PairScalars { x11: self.x11 - o.x11, x12: self.x12 - o.x12, y11: self.y11 - o.y11, y12: self.y12 - o.y12 }
    }
}

/// Highest multipole order n kept in the recurrences for `m_max` terms: 48 + m_max/8.
/// Measured for m_max = 200…800 against n ≤ m_max/2 + 60: no f_m/4^m changes by more than
/// 1.1e-19 (higher multipoles enter f_m only with weights below round-off).
pub fn multipole_limit(m_max: usize) -> usize {
    (48 + m_max / 8).min(m_max + 1)
}

/// Row storage for the λ = 1 collapsed recurrences (see [`xa_f_scaled`]): row L = s + k holds
/// the entries (P, V, Q) of h_{s,k} for s = 0..=nl; rows are offset by 2 so that L − 2 < 0
/// reads zeros, and entries never written (s > L) are zero.
struct Rows {
    w: usize,
    d: Vec<[f64; 3]>,
}

impl Rows {
    fn new(m_max: usize, nl: usize) -> Self {
        Rows { w: nl + 1, d: vec![[0.0; 3]; (m_max + 4) * (nl + 1)] }
    }
    /// Entries s = 1..=len of row `l1 − back`.
    fn row(&self, l1: usize, back: usize, len: usize) -> &[[f64; 3]] {
        let o = (l1 + 2 - back) * self.w + 1;
        &self.d[o..o + len]
    }
    fn set(&mut self, n: usize, k: usize, v: [f64; 3]) {
        self.d[(n + k + 2) * self.w + n] = v;
    }
    fn entry(&self, n: usize, k: usize) -> [f64; 3] {
        self.d[(n + k + 2) * self.w + n]
    }
}

/// Σ_i f(c_i, r1_i, r0_i, r2_i) over equal-length slices, 4 independent accumulators.
#[inline(always)]
fn sum4<const C: usize, const K: usize>(
    c: &[[f64; C]],
    r: [&[[f64; 3]]; 3],
    f: impl Fn(&[f64; C], &[f64; 3], &[f64; 3], &[f64; 3]) -> [f64; K],
) -> [f64; K] {
    let mut acc = [[0.0f64; K]; 4];
    let it = c.chunks_exact(4).zip(r[0].chunks_exact(4)).zip(r[1].chunks_exact(4)).zip(r[2].chunks_exact(4));
    for (((c, a), b), d) in it {
        for l in 0..4 {
            let v = f(&c[l], &a[l], &b[l], &d[l]);
            for (x, y) in acc[l].iter_mut().zip(v) {
                *x += y;
            }
        }
    }
    let tail = c.len() / 4 * 4;
    for i in tail..c.len() {
        let v = f(&c[i], &r[0][i], &r[1][i], &r[2][i]);
        for (x, y) in acc[0].iter_mut().zip(v) {
            *x += y;
        }
    }
    std::array::from_fn(|j| (acc[0][j] + acc[1][j]) + (acc[2][j] + acc[3][j]))
}

/// Shared driver: `coef(n, s, b)` gives the coefficients for (n, s) with binomial weight b
/// (`binom_y` selects C(n+s, n+1) instead of C(n+s, n)); `step` sums one entry h_{n,k};
/// `start` is (P, V, Q)_{1,0,0}. Returns (P, V, Q) of h_{1,k}, k = 0..=m_max.
fn collapsed_recurrence<const C: usize>(
    m_max: usize,
    n_max: usize,
    coef: impl Fn(f64, f64, f64) -> [f64; C],
    binom_y: bool,
    start: [f64; 3],
    step: impl Fn(&[[f64; C]], [&[[f64; 3]]; 3]) -> [f64; 3],
) -> Vec<[f64; 3]> {
    let nl = n_max.max(1);
    let w = nl + 1;
    let mut c = vec![[0.0; C]; w * w];
    for n in 1..=nl {
        let nf = n as f64;
        // b = C(n+s, n)/2^(n+s) (X^A) or C(n+s, n+1)/2^(n+s) (Y^A), updated in s
        let mut b = 0.5f64.powi(n as i32);
        for s in 1..=nl {
            let sf = s as f64;
            b *= match (binom_y, s) {
                (false, _) => (nf + sf) / (2.0 * sf),
                (true, 1) => 0.5,
                (true, _) => (nf + sf) / (2.0 * (sf - 1.0)),
            };
            c[n * w + s] = coef(nf, sf, b);
        }
    }
    let mut h = Rows::new(m_max, nl);
    h.set(1, 0, start);
    let mut out = Vec::with_capacity(m_max + 1);
    out.push(start);
    for k in 1..=m_max {
        // h_{n,k} is read later only through rows L = n + k ≤ m_max + 1.
        for n in 1..=k.min(m_max + 1 - k).min(nl) {
            let l1 = k + 1 - n;
            let len = l1.min(nl);
            let rows = [h.row(l1, 0, len), h.row(l1, 1, len), h.row(l1, 2, len)];
            let v = step(&c[n * w + 1..n * w + 1 + len], rows);
            h.set(n, k, v);
        }
        out.push(h.entry(1, k));
    }
    out
}

/// X^A coefficients f_m(1)/4^m = 2^(−m)(1+λ)^(−m) f_m(λ) at λ = 1, m = 0..=m_max (thesis eq 36
/// lists m ≤ 11), with multipoles n ≤ `n_max`.
///
/// Jeffrey & Onishi (1984) X^A recurrences, P_{1,0,0} = V_{1,0,0} = 1:
/// P_{n,p,q} = Σ_{s=1}^{q} C(n+s,n) [ n(2n+1)(2ns−n−s+2)/(2(n+1)(2s−1)(n+s)) P_{s,q−s,p−n+1}
///            − n(2n−1)/(2(n+1)) P_{s,q−s,p−n−1} − n(4n²−1)/(2(n+1)(2s+1)) V_{s,q−s−2,p−n+1} ],
/// V_{n,p,q} = P_{n,p,q} − 2n/((n+1)(2n+3)) Σ_{s=1}^{q} C(n+s,n) P_{s,q−s,p−n−1},
/// f_k(λ) = 2^k Σ_q P_{1,k−q,q} λ^q.
/// At λ = 1 only H_{n,k} = Σ_{p+q=k} P_{n,p,q} is needed, and summing the recurrence over
/// p + q = k maps (q−s, p−n±1) one-to-one onto all index pairs of the lower order, so the same
/// recurrence closes on H_{n,k} (exact, no approximation; O(m_max² n_max) work). Stored scaled,
/// h = H/2^k, so f_k(1)/4^k = h_{1,k} and C(n+s,n)/2^(n+s) ≤ 1 keeps all numbers in range.
pub fn xa_f_scaled(m_max: usize, n_max: usize) -> Vec<f64> {
    // factors 2 and 1/2: order shifts of the scaled h (orders k+1−n−s and k−1−n−s)
    let coef = |n: f64, s: f64, b: f64| {
        [
            2.0 * b * n * (2.0 * n + 1.0) * (2.0 * n * s - n - s + 2.0) / (2.0 * (n + 1.0) * (2.0 * s - 1.0) * (n + s)),
            0.5 * b * n * (2.0 * n - 1.0) / (2.0 * (n + 1.0)),
            0.5 * b * n * (4.0 * n * n - 1.0) / (2.0 * (n + 1.0) * (2.0 * s + 1.0)),
            0.5 * b * 2.0 * n / ((n + 1.0) * (2.0 * n + 3.0)),
        ]
    };
    let step = |c: &[[f64; 4]], r: [&[[f64; 3]]; 3]| {
        let [sp, sv] = sum4(c, r, |c, r1, _, r2| [c[0] * r1[0] - c[1] * r2[0] - c[2] * r2[1], c[3] * r2[0]]);
        [sp, sp - sv, 0.0]
    };
    collapsed_recurrence(m_max, n_max, coef, false, [1.0, 1.0, 0.0], step).iter().map(|h| h[0]).collect()
}

/// Y^A coefficients f_m(1)/4^m at λ = 1, m = 0..=m_max (thesis eq 42 lists m ≤ 11).
///
/// Jeffrey & Onishi (1984) Y^A recurrences, P_{1,0,0} = V_{1,0,0} = 1, Q_{1,0,0} = 0:
/// P_{n,p,q} = Σ_{s=1}^{q} C(n+s,n+1) [ (2n+1)/(2(n+1)) (3(n+s) − (ns+1)(2ns−s−n+2))/(s(n+s)(2s−1))
///            P_{s,q−s,p−n+1} + n(2n−1)/(2(n+1)) P_{s,q−s,p−n−1}
///            + n(4n²−1)/(2(n+1)(2s+1)) V_{s,q−s−2,p−n+1} − 2(4n²−1)/(3(n+1)) Q_{s,q−s−1,p−n+1} ],
/// V_{n,p,q} = P_{n,p,q} + 2n/((n+1)(2n+3)) Σ_s C(n+s,n+1) P_{s,q−s,p−n−1},
/// Q_{n,p,q} = Σ_s C(n+s,n+1) [ s/(n+1) Q_{s,q−s−1,p−n} − 3/(2ns(n+1)) P_{s,q−s,p−n} ].
/// Collapsed to λ = 1 and scaled exactly as in [`xa_f_scaled`].
pub fn ya_f_scaled(m_max: usize, n_max: usize) -> Vec<f64> {
    y_recurrence(m_max, n_max, [1.0, 1.0, 0.0]).iter().map(|h| h[0]).collect()
}

/// The Y^A recurrence of [`ya_f_scaled`] from the start (P, V, Q)_{1,0,0}, collapsed to λ = 1:
/// (P, V, Q) of h_{1,k}. Y^A and Y^B start from (1, 1, 0), Y^C from (0, 0, 1) (Jeffrey & Onishi
/// 1984 §§4, 5, 7: Y^B's f_k = 2^(k+1) Σ_q Q_{1,k−q,q}, Y^C's f_k = 2^k Σ_q Q_{1,k−q,q}).
pub fn y_recurrence(m_max: usize, n_max: usize, start: [f64; 3]) -> Vec<[f64; 3]> {
    let coef = |n: f64, s: f64, b: f64| {
        [
            2.0 * b * (2.0 * n + 1.0) / (2.0 * (n + 1.0))
                * (3.0 * (n + s) - (n * s + 1.0) * (2.0 * n * s - s - n + 2.0))
                / (s * (n + s) * (2.0 * s - 1.0)),
            0.5 * b * n * (2.0 * n - 1.0) / (2.0 * (n + 1.0)),
            0.5 * b * n * (4.0 * n * n - 1.0) / (2.0 * (n + 1.0) * (2.0 * s + 1.0)),
            b * 2.0 * (4.0 * n * n - 1.0) / (3.0 * (n + 1.0)),
            0.5 * b * 2.0 * n / ((n + 1.0) * (2.0 * n + 3.0)),
            0.5 * b * s / (n + 1.0),
            b * 3.0 / (2.0 * n * s * (n + 1.0)),
            0.0,
        ]
    };
    let step = |c: &[[f64; 8]], r: [&[[f64; 3]]; 3]| {
        let [sp, sv, sq] = sum4(c, r, |c, r1, r0, r2| {
            [c[0] * r1[0] + c[1] * r2[0] + c[2] * r2[1] - c[3] * r0[2], c[4] * r2[0], c[5] * r2[2] - c[6] * r0[0]]
        });
        [sp, sp + sv, sq]
    };
    collapsed_recurrence(m_max, n_max, coef, true, start, step)
}

/// Far-field two-body resistance: inverse of the two-sphere RPY mobility (thesis eqs 45–50):
/// x12a = 3/(2s) − 1/s³, y12a = 3/(4s) + 1/(2s³), X11∞ = 1/(1 − x12a²), X12∞ = −x12a/(1 − x12a²),
/// likewise Y.
pub fn far_field_two_body(s: f64) -> PairScalars {
    let s3 = s * s * s;
    let xm = 1.5 / s - 1.0 / s3;
    let ym = 0.75 / s + 0.5 / s3;
    let (dx, dy) = (1.0 / (1.0 - xm * xm), 1.0 / (1.0 - ym * ym));
    PairScalars { x11: dx, x12: -xm * dx, y11: dy, y12: -ym * dy }
}

/// In-plane (x, z) part of X e eᵀ + Y (I − e eᵀ) for the 3-D unit separation e = (ex, ey, ez):
/// `[[xx, xz], [zx, zz]]` (thesis eq 32). For e along y this is Y·I.
pub fn in_plane_block(x: f64, y: f64, e: [f64; 3]) -> [[f64; 2]; 2] {
    let (ex, ez) = (e[0], e[2]);
    let d = x - y;
    let off = d * ex * ez; // one value for both: the block is exactly symmetric
    [[y + d * ex * ex, off], [off, y + d * ez * ez]]
}

/// Adds one pair (one image) to a dense row-major `n × n` in-plane resistance matrix ordered
/// x1, z1, x2, z2, …: the 11 block of `c` to spheres i and j (22 = 11 for equal spheres), the
/// 12 block to (i, j) and (j, i). Requires i ≠ j (own images: [`Lubrication::own_image_diagonal`]).
pub fn add_pair_blocks(mat: &mut [f64], n: usize, i: usize, j: usize, c: PairScalars, e: [f64; 3]) {
    debug_assert!(i != j && mat.len() == n * n);
    let b11 = in_plane_block(c.x11, c.y11, e);
    let b12 = in_plane_block(c.x12, c.y12, e);
    for a in 0..2 {
        for b in 0..2 {
            mat[(2 * i + a) * n + 2 * i + b] += b11[a][b];
            mat[(2 * j + a) * n + 2 * j + b] += b11[a][b];
            mat[(2 * i + a) * n + 2 * j + b] += b12[a][b];
            mat[(2 * j + a) * n + 2 * i + b] += b12[a][b];
        }
    }
}

/// Exact two-body resistance (Jeffrey & Onishi 1984) for equal spheres; precomputed once.
#[derive(Clone, Debug)]
pub struct Lubrication {
    /// Residual coefficients c_m (m = 0..=N): X^A, f_m/4^m − g1 − 2g2/m + 4g3/(m m1) (eq 34, 35, 38).
    cx: Vec<f64>,
    /// Residual coefficients c_m of Y^A, f_m/4^m − 2g2/m (eqs 40, 41; g3 = 0).
    cy: Vec<f64>,
    /// Per node t_i = i/N: 4 residual sums [X even, X odd, Y even, Y odd], then h·d/dt of each.
    table: Vec<[f64; 8]>,
}

impl Default for Lubrication {
    fn default() -> Self {
        Self::new()
    }
}

impl Lubrication {
    /// Precompute f_m (m ≤ [`N_TERMS`]) and the residual table ([`TABLE_INTERVALS`]).
    pub fn new() -> Self {
        Self::with_params(N_TERMS, TABLE_INTERVALS)
    }

    /// Same with other truncation / table sizes (for convergence checks).
    pub fn with_params(n_terms: usize, table_intervals: usize) -> Self {
        let nl = multipole_limit(n_terms);
        let fx = xa_f_scaled(n_terms, nl);
        let fy = ya_f_scaled(n_terms, nl);
        let [g1, g2, g3] = XA_G;
        let mut cx = vec![0.0; n_terms + 1];
        let mut cy = vec![0.0; n_terms + 1];
        for m in 1..=n_terms {
            let mf = m as f64;
            let m1 = if m == 2 { -2.0 } else { mf - 2.0 }; // eq 38
            cx[m] = fx[m] - g1 - 2.0 * g2 / mf + 4.0 * g3 / (mf * m1);
            cy[m] = fy[m] - 2.0 * YA_G2 / mf;
        }
        let mut lub = Lubrication { cx, cy, table: Vec::new() };
        let nt = table_intervals.max(1);
        let h = 1.0 / nt as f64;
        lub.table = (0..=nt)
            .map(|i| {
                let (v, d) = lub.residuals_series(i as f64 * h);
                [v[0], v[1], v[2], v[3], h * d[0], h * d[1], h * d[2], h * d[3]]
            })
            .collect();
        lub
    }

    /// Number of residual-series terms in use.
    pub fn n_terms(&self) -> usize {
        self.cx.len() - 1
    }

    /// f_m(1)/4^m for X^A (index m), as used by the series.
    pub fn xa_coefficients(&self) -> Vec<f64> {
        self.residual_to_f(&self.cx, true)
    }

    /// f_m(1)/4^m for Y^A (index m).
    pub fn ya_coefficients(&self) -> Vec<f64> {
        self.residual_to_f(&self.cy, false)
    }

    fn residual_to_f(&self, c: &[f64], x: bool) -> Vec<f64> {
        let [g1, g2, g3] = XA_G;
        let mut f = vec![1.0];
        for (m, cm) in c.iter().enumerate().skip(1) {
            let mf = m as f64;
            let m1 = if m == 2 { -2.0 } else { mf - 2.0 };
            f.push(if x { cm + g1 + 2.0 * g2 / mf - 4.0 * g3 / (mf * m1) } else { cm + 2.0 * YA_G2 / mf });
        }
        f
    }

    /// Residual sums [Σ_even c^X t^m, Σ_odd c^X t^m, Σ_even c^Y t^m, Σ_odd c^Y t^m] and their
    /// t-derivatives, by Horner in τ = t² over all kept terms (full-precision path).
    pub fn residuals_series(&self, t: f64) -> ([f64; 4], [f64; 4]) {
        let tau = t * t;
        let n = self.n_terms();
        // E_j(τ) = Σ_i c_{2i+odd} τ^i, c_0 excluded; the four Horner chains run interleaved.
        let coef = |j: usize, i: usize| -> f64 {
            let m = 2 * i + j % 2;
            let c = if j < 2 { &self.cx } else { &self.cy };
            if m == 0 || m > n {
                0.0
            } else {
                c[m]
            }
        };
        let (mut e, mut de) = ([0.0f64; 4], [0.0f64; 4]);
        for i in (0..=n / 2).rev() {
            for j in 0..4 {
                de[j] = de[j] * tau + e[j];
                e[j] = e[j] * tau + coef(j, i);
            }
        }
        let val = [e[0], t * e[1], e[2], t * e[3]];
        let der = [2.0 * t * de[0], e[1] + 2.0 * tau * de[1], 2.0 * t * de[2], e[3] + 2.0 * tau * de[3]];
        (val, der)
    }

    /// Residual sums from the cubic-Hermite table.
    fn residuals_table(&self, t: f64) -> [f64; 4] {
        let nt = self.table.len() - 1;
        let u = t.clamp(0.0, 1.0) * nt as f64;
        let i = (u as usize).min(nt - 1);
        let th = u - i as f64;
        let (a, b) = (&self.table[i], &self.table[i + 1]);
        let om = 1.0 - th;
        let h00 = (1.0 + 2.0 * th) * om * om;
        let h10 = th * om * om;
        let h01 = th * th * (3.0 - 2.0 * th);
        let h11 = -th * th * om;
        std::array::from_fn(|j| h00 * a[j] + h10 * a[j + 4] + h01 * b[j] + h11 * b[j + 4])
    }

    /// X11A, X12A, Y11A, Y12A from the residual sums r (thesis eqs 34, 35, 40, 41, corrected):
    /// X11A = g1/(1−t²) − g2 ln(1−t²) − g3 (1−t²) ln(1−t²) + 1 − g1 + Σ_even,
    /// −X12A = g1 t/(1−t²) + g2 L + g3 (1−t²) L + 2 g3 t + Σ_odd, L = ln((s+2)/(s−2)),
    /// Y11A = −g2 ln(1−t²) + 1 + Σ_even, −Y12A = g2 L + Σ_odd.
    fn assemble(s: f64, r: [f64; 4]) -> PairScalars {
        let xi = (s - 2.0).max(XI_FLOOR);
        let s = 2.0 + xi;
        let t = 2.0 / s;
        let w = xi * (4.0 + xi) / (s * s); // 1 − t², free of cancellation
        let lw = w.ln();
        let l = ((4.0 + xi) / xi).ln();
        let [g1, g2, g3] = XA_G;
        PairScalars {
            x11: g1 / w - g2 * lw - g3 * w * lw + 1.0 - g1 + r[0],
            x12: -(g1 * t / w + g2 * l + g3 * w * l + 2.0 * g3 * t + r[1]),
            y11: -YA_G2 * lw + 1.0 + r[2],
            y12: -(YA_G2 * l + r[3]),
        }
    }

    /// Exact two-body scalars X11A, X12A (< 0), Y11A, Y12A (< 0) at centre distance s > 2,
    /// O(1): closed-form singular terms plus tabulated residual sums.
    pub fn exact(&self, s: f64) -> PairScalars {
        debug_assert!(!s.is_nan());
        Self::assemble(s, self.residuals_table(2.0 / s.max(2.0)))
    }

    /// Same as [`Self::exact`] with the residual series summed term by term (reference path).
    pub fn exact_series(&self, s: f64) -> PairScalars {
        Self::assemble(s, self.residuals_series(2.0 / s.max(2.0)).0)
    }

    /// Lubrication correction R2B − R2B∞ (DBB 1987; docs/MODEL.md §Near field).
    pub fn correction(&self, s: f64) -> PairScalars {
        self.exact(s) - far_field_two_body(s)
    }

    /// (X11A + X12A, Y11A + Y12A) for s ≥ 2, contact included: the resistance of a pair
    /// translating rigidly together. The singular terms cancel analytically:
    /// X11+X12 = g1/(1+t) − g2 ln (1+t)² − g3 (1−t²) ln (1+t)² − 2 g3 t + 1 − g1 + Σ_even − Σ_odd,
    /// Y11+Y12 = 1 − 2 g2 ln(1+t) + Σ_even − Σ_odd.
    pub fn pair_sums(&self, s: f64) -> (f64, f64) {
        let t = 2.0 / s.max(2.0);
        let r = self.residuals_table(t);
        let [g1, g2, g3] = XA_G;
        let lp = 2.0 * (1.0 + t).ln();
        let x = g1 / (1.0 + t) - g2 * lp - g3 * (1.0 - t * t) * lp - 2.0 * g3 * t + 1.0 - g1 + r[0] - r[1];
        let y = 1.0 - YA_G2 * lp + r[2] - r[3];
        (x, y)
    }

    /// Contact constants of the near-contact forms from the series at t = 1:
    /// [A11X, A12X, A11Y, A12Y] with X11A = 1/(4ξ) + (9/40) ln(1/ξ) + (3/112) ξ ln(1/ξ) + A11X,
    /// −X12A = same singular terms + A12X, Y11A = (1/6) ln(1/ξ) + A11Y, −Y12A = (1/6) ln(1/ξ) + A12Y.
    pub fn contact_constants(&self) -> [f64; 4] {
        let r = self.residuals_series(1.0).0;
        let [g1, g2, g3] = XA_G;
        let l4 = 4f64.ln();
        [1.0 - g1 / 4.0 + r[0], g1 / 4.0 + g2 * l4 + 2.0 * g3 + r[1], 1.0 + r[2], YA_G2 * l4 + r[3]]
    }

    /// Near-contact forms (docs/MODEL.md §Near field, accurate to O(ξ ln ξ)) with [`Self::contact_constants`].
    /// Not used by [`Self::exact`]; for checks.
    pub fn near_contact(&self, s: f64) -> PairScalars {
        let xi = (s - 2.0).max(XI_FLOOR);
        let a = self.contact_constants();
        let li = -xi.ln();
        let [g1, g2, g3] = XA_G;
        let sx = g1 / xi + g2 * li + g3 * xi * li;
        PairScalars { x11: sx + a[0], x12: -(sx + a[1]), y11: YA_G2 * li + a[2], y12: -(YA_G2 * li + a[3]) }
    }

    /// Lubrication of a sphere with its own y-images (period `l2`, image distance |n_y| l2),
    /// added to each in-plane diagonal entry: Σ over n_y ≠ 0 with |n_y| l2 < `cutoff` of
    /// [(Y11A + Y12A) − (Y11∞ + Y12∞)](|n_y| l2). The image moves with the sphere, so the pair
    /// force is (11 + 12)·U; e ∥ y, so the in-plane part is the Y (transverse) scalar. For
    /// l2 = 2 (touching images, only n_y = ±1 inside cutoff 4) this is 2 × 0.0290089 = 0.058018.
    /// `l2 < 2` (overlapping images) is evaluated at contact.
    pub fn own_image_diagonal(&self, l2: f64, cutoff: f64) -> f64 {
        assert!(l2 > 0.0, "own_image_diagonal: l2 must be positive");
        let mut sum = 0.0;
        let mut k = 1;
        while (k as f64) * l2 < cutoff {
            let s = (k as f64 * l2).max(2.0);
            let ff = far_field_two_body(s);
            sum += 2.0 * (self.pair_sums(s).1 - (ff.y11 + ff.y12));
            k += 1;
        }
        sum
    }
}
