//! Two-sphere resistance of torque-free equal spheres (λ = 1) at centre distance s: the
//! Jeffrey & Onishi (1984) scalars Y^B, X^C, Y^C beside X^A, Y^A, their far-field two-body part
//! (the inverse of the two-sphere FT RPY mobility) and the pair's blocks in the monolayer's
//! degrees of freedom (docs/MODEL.md §Rotation).
//!
//! Scalars in Kim & Karrila's scaling: A in 6πμa, B in 4πμa², C in 8πμa³, e = (x2 − x1)/|x2 − x1|:
//! F1 = A11 U1 + A12 U2 + B̃11 Ω1 + B̃12 Ω2, T1 = B11 U1 + B12 U2 + C11 Ω1 + C12 Ω2, with
//! A = X^A ee + Y^A (I − ee), B_ij = Y^B ε_ijk e_k, C = X^C ee + Y^C (I − ee), B̃_αβ = B_βαᵀ;
//! equal spheres: Y^B_22 = −Y^B_11, Y^B_21 = −Y^B_12, the others symmetric.
//!
//! Y^B, Y^C: the residual-series form of the X^A, Y^A functions (`lubrication.rs`), with t = 2/s,
//! L = ln((s+2)/(s−2)), w = 1 − t², the near-contact coefficients g of JO eqs 5.6, 7.10 at λ = 1
//! and q_m = 4/(m m₁), m₁ = m − 2 (m₁ = −2 at m = 2):
//!   Y11B = g2 L + g3 (w L + 2t) + Σ_odd c_m t^m,       g2 = −1/4, g3 = −1/8,
//!  −Y12B = −g2 ln w − g3 w ln w + Σ_even c_m t^m,
//!   Y11C = 1 − g2 ln w − g3 w ln w + Σ_even c_m t^m,   g2 = 1/5, g3 = 47/250,
//!   Y12C = g4 L + g5 (w L + 2t) + Σ_odd c_m t^m,       g4 = 1/20, g5 = 31/500,
//! c_m = f_m/4^m − 2g/m + g' q_m with f_m of [`y_recurrence`] (Y^B: 2Q, Y^C: Q).
//! X^C: exact (Jeffery 1915): with cosh α = s/2, counter-rotating spheres see a no-slip midplane
//! and co-rotating ones a free-slip one, X11C − X12C = sinh³α Σ_{n≥1} csch³(nα) and
//! X11C + X12C = sinh³α Σ_{n≥1} (−1)^{n+1} csch³(nα) (ζ(3) and 3ζ(3)/4 at contact).
use crate::hydro::lubrication::{in_plane_block, multipole_limit, y_recurrence, Lubrication, N_TERMS, XI_FLOOR};

/// The rotational scalars of one pair (Kim & Karrila's scaling, see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationScalars {
    pub yb11: f64,
    pub yb12: f64,
    pub xc11: f64,
    pub xc12: f64,
    pub yc11: f64,
    pub yc12: f64,
}

/// All scalars of a torque-free pair: X^A, Y^A and the rotational ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FtScalars {
    pub xa11: f64,
    pub xa12: f64,
    pub ya11: f64,
    pub ya12: f64,
    pub rot: RotationScalars,
}

impl std::ops::Sub for FtScalars {
    type Output = FtScalars;
    fn sub(self, o: FtScalars) -> FtScalars {
        let (r, q) = (self.rot, o.rot);
        FtScalars {
            xa11: self.xa11 - o.xa11,
            xa12: self.xa12 - o.xa12,
            ya11: self.ya11 - o.ya11,
            ya12: self.ya12 - o.ya12,
            rot: RotationScalars {
                yb11: r.yb11 - q.yb11,
                yb12: r.yb12 - q.yb12,
                xc11: r.xc11 - q.xc11,
                xc12: r.xc12 - q.xc12,
                yc11: r.yc11 - q.yc11,
                yc12: r.yc12 - q.yc12,
            },
        }
    }
}

/// Residual-series terms of Y^B and Y^C. Their residuals fall off as m⁻³, so the truncation error
/// is largest at contact; against 1600 terms it is 4.5e-7 (Y^B), 8.1e-7 (Y11C) and 3.5e-7 (Y12C)
/// absolute there at 800 terms (4.2e-6 at 400), built in ≈ 35 ms natively.
pub const ROTATION_TERMS: usize = 2 * N_TERMS;

/// Near-contact coefficients at λ = 1: Y^B (g2, g3), Y11C (g2, g3), Y12C (g4, g5).
pub const YB_G: [f64; 2] = [-0.25, -0.125];
pub const YC_G: [f64; 4] = [0.2, 47.0 / 250.0, 0.05, 31.0 / 500.0];

/// q_m = 4/(m m₁), m₁ = m − 2, m₁ = −2 at m = 2.
fn q(m: usize) -> f64 {
    let mf = m as f64;
    4.0 / (mf * if m == 2 { -2.0 } else { mf - 2.0 })
}

/// The exact rotational scalars (precomputed series coefficients) with X^A, Y^A from
/// [`Lubrication`].
#[derive(Clone, Debug)]
pub struct RotationLubrication {
    /// Residual coefficients c_m, m = 0..=N: Y^B (odd m: 11, even m: 12), Y^C (even: 11, odd: 12).
    cb: Vec<f64>,
    cc: Vec<f64>,
}

impl Default for RotationLubrication {
    fn default() -> Self {
        Self::new()
    }
}

impl RotationLubrication {
    /// Coefficients for m ≤ [`ROTATION_TERMS`].
    pub fn new() -> Self {
        Self::with_terms(ROTATION_TERMS)
    }

    /// Same with another truncation (for convergence checks).
    pub fn with_terms(n: usize) -> Self {
        let nl = multipole_limit(n);
        let hb = y_recurrence(n, nl, [1.0, 1.0, 0.0]);
        let hc = y_recurrence(n, nl, [0.0, 0.0, 1.0]);
        let [b2, b3] = YB_G;
        let [c2, c3, c4, c5] = YC_G;
        let mut cb = vec![0.0; n + 1];
        let mut cc = vec![0.0; n + 1];
        for m in 1..=n {
            let mf = m as f64;
            cb[m] = 2.0 * hb[m][2] - 2.0 * b2 / mf + b3 * q(m);
            let (g, g1) = if m % 2 == 0 { (c2, c3) } else { (c4, c5) };
            cc[m] = hc[m][2] - 2.0 * g / mf + g1 * q(m);
        }
        RotationLubrication { cb, cc }
    }

    /// f_m(1)/4^m of Y^B (index m; odd m give Y11B, even m −Y12B).
    pub fn yb_coefficients(&self) -> Vec<f64> {
        let [g2, g3] = YB_G;
        (0..self.cb.len()).map(|m| if m == 0 { 0.0 } else { self.cb[m] + 2.0 * g2 / m as f64 - g3 * q(m) }).collect()
    }

    /// f_m(1)/4^m of Y^C (index m; even m give Y11C, odd m Y12C).
    pub fn yc_coefficients(&self) -> Vec<f64> {
        let [c2, c3, c4, c5] = YC_G;
        (0..self.cc.len())
            .map(|m| {
                let (g, g1) = if m % 2 == 0 { (c2, c3) } else { (c4, c5) };
                if m == 0 {
                    1.0
                } else {
                    self.cc[m] + 2.0 * g / m as f64 - g1 * q(m)
                }
            })
            .collect()
    }

    /// Σ c_m t^m over even and odd m separately (Horner in t²), c_0 excluded.
    fn split_sum(c: &[f64], t: f64) -> (f64, f64) {
        let tau = t * t;
        let (mut even, mut odd) = (0.0, 0.0);
        for m in (1..c.len()).rev() {
            if m % 2 == 0 {
                even = even * tau + c[m];
            } else {
                odd = odd * tau + c[m];
            }
        }
        // even holds Σ c_{2i} τ^{i−1}, odd Σ c_{2i+1} τ^i
        (even * tau, odd * t)
    }

    /// Y^B, X^C, Y^C at centre distance s (s − 2 raised to [`XI_FLOOR`]).
    pub fn exact(&self, s: f64) -> RotationScalars {
        let xi = (s - 2.0).max(XI_FLOOR);
        let s = 2.0 + xi;
        let t = 2.0 / s;
        let w = xi * (4.0 + xi) / (s * s);
        let lw = w.ln();
        let l = ((4.0 + xi) / xi).ln();
        let (be, bo) = Self::split_sum(&self.cb, t);
        let (ce, co) = Self::split_sum(&self.cc, t);
        let [b2, b3] = YB_G;
        let [c2, c3, c4, c5] = YC_G;
        let (xc11, xc12) = axial_rotation(xi);
        RotationScalars {
            yb11: b2 * l + b3 * (w * l + 2.0 * t) + bo,
            yb12: -(-b2 * lw - b3 * w * lw + be),
            xc11,
            xc12,
            yc11: 1.0 - c2 * lw - c3 * w * lw + ce,
            yc12: c4 * l + c5 * (w * l + 2.0 * t) + co,
        }
    }
}

/// X11C, X12C of two equal spheres at gap ξ = s − 2, exactly (module doc): with
/// S(α) = Σ_{n≥1} csch³(nα), X11C − X12C = sinh³α S(α) and X11C + X12C = sinh³α (S(α) − 2 S(2α)).
pub fn axial_rotation(xi: f64) -> (f64, f64) {
    let sh = 0.5 * (xi * (4.0 + xi)).sqrt(); // sinh α, cosh α = 1 + ξ/2
    let alpha = sh.asinh();
    let (all, even) = (csch3_sum(alpha), csch3_sum(2.0 * alpha));
    let sh3 = sh * sh * sh;
    let (counter, co) = (sh3 * all, sh3 * (all - 2.0 * even));
    (0.5 * (counter + co), 0.5 * (co - counter))
}

/// S(α) = Σ_{n≥1} csch³(nα): term by term while nα ≤ 13.5 (later terms below 1e-17 of the
/// first) for α ≥ 0.05; below, the terms with nα < 2 and the Euler–Maclaurin tail
/// ∫_X^∞ csch³/α + g(X)/2 − α g′(X)/12 + α³ g‴(X)/720 at X = Mα ≥ 2 (remainder O(α⁵ g⁽⁵⁾),
/// below 1e-12 of S), with ∫_X^∞ csch³ = ½ coth X csch X + ½ ln tanh(X/2).
fn csch3_sum(alpha: f64) -> f64 {
    let g = |x: f64| x.sinh().powi(-3);
    if alpha >= 0.05 {
        return (1..).map(|n| n as f64 * alpha).take_while(|&x| x <= 13.5).map(g).sum();
    }
    let m = (2.0 / alpha).ceil() as usize;
    let head: f64 = (1..m).map(|n| g(n as f64 * alpha)).sum();
    let x = m as f64 * alpha;
    let (c, k) = (1.0 / x.sinh(), 1.0 / x.tanh());
    let c3 = c * c * c;
    let integral = 0.5 * k * c + 0.5 * (0.5 * x).tanh().ln();
    let d1 = -3.0 * c3 * k;
    let d3 = -27.0 * c3 * k * k * k - 33.0 * c3 * c * c * k;
    head + integral / alpha + 0.5 * c3 - alpha * d1 / 12.0 + alpha.powi(3) * d3 / 720.0
}

/// The far-field two-body resistance of torque-free spheres: the inverse of the two-sphere FT RPY
/// mobility (docs/MODEL.md §Rotation). Axial translation and axial rotation decouple (X^A∞ as
/// the F level, X11C∞ = 1/(1 − s⁻⁶), X12C∞ = −s⁻³/(1 − s⁻⁶)); the transverse translation couples
/// with the rotation about the third axis, two 2 × 2 modes (U1 + U2, Ω1 − Ω2) and (U1 − U2, Ω1 + Ω2)
/// in units with mobilities 1 (translation) and 3/4 (rotation): [[1 ± y, ±b], [±b, 3/4 ∓ c]] with
/// y = 3/(4s) + 1/(2s³), b = 3/(4s²), c = −3/(8s³).
pub fn far_field_two_body(s: f64) -> FtScalars {
    let a = crate::hydro::lubrication::far_field_two_body(s);
    let s3 = s * s * s;
    let (y, b, c) = (0.75 / s + 0.5 / s3, 0.75 / (s * s), -0.375 / s3);
    let inv = |m: [f64; 3]| {
        let det = m[0] * m[2] - m[1] * m[1];
        [m[2] / det, -m[1] / det, m[0] / det]
    };
    let r1 = inv([1.0 + y, b, 0.75 - c]); // (U1 + U2, Ω1 − Ω2)
    let r2 = inv([1.0 - y, -b, 0.75 + c]); // (U1 − U2, Ω1 + Ω2)
    let x6 = 1.0 / (s3 * s3);
    FtScalars {
        xa11: a.x11,
        xa12: a.x12,
        ya11: 0.5 * (r1[0] + r2[0]),
        ya12: 0.5 * (r1[0] - r2[0]),
        rot: RotationScalars {
            // T1 from U1, U2 is −(2/3) Y^B in these units (e along z, U along x)
            yb11: -1.5 * 0.5 * (r1[1] + r2[1]),
            yb12: -1.5 * 0.5 * (r1[1] - r2[1]),
            xc11: 1.0 / (1.0 - x6),
            xc12: -(1.0 / s3) / (1.0 - x6),
            // torque from rotation is (4/3) Y^C in these units
            yc11: 0.75 * 0.5 * (r1[2] + r2[2]),
            yc12: 0.75 * 0.5 * (r2[2] - r1[2]),
        },
    }
}

/// The exact pair and its correction R2B − R2B∞ at centre distance s.
pub fn exact(lub: &Lubrication, rot: &RotationLubrication, s: f64) -> FtScalars {
    let a = lub.exact(s);
    FtScalars { xa11: a.x11, xa12: a.x12, ya11: a.y11, ya12: a.y12, rot: rot.exact(s) }
}

/// A 3 × 3 block in the monolayer's degrees of freedom (U_x, U_z, ω_y), generalized forces
/// (F_x, F_z, T_y) in units 6πμa, 6πμa² (so a lone sphere's resistance is diag(1, 1, 4/3)).
pub type Block3 = [[f64; 3]; 3];

/// The pair's blocks [11, 12, 21, 22] of the 3 × 3 resistance for scalars `c` along the 3-D unit
/// vector e from sphere 1 to sphere 2: the A part in plane, T_y = (2/3) Y^B (e_x U_z − e_z U_x),
/// F = (2/3) Y^B_βα (−e_z, e_x) ω, and (4/3)(X^C e_y² + Y^C (1 − e_y²)) between the rotations.
pub fn pair_blocks(c: &FtScalars, e: [f64; 3]) -> [Block3; 4] {
    let r = &c.rot;
    let a11 = in_plane_block(c.xa11, c.ya11, e);
    let a12 = in_plane_block(c.xa12, c.ya12, e);
    let ey2 = e[1] * e[1];
    let cc = |x: f64, y: f64| 4.0 / 3.0 * (x * ey2 + y * (1.0 - ey2));
    let lever = [-e[2], e[0]];
    // (alpha, beta): Y^B_αβ for T_α from U_β, Y^B_βα for F_α from Ω_β
    let yb = |al: usize, be: usize| match (al, be) {
        (1, 1) => r.yb11,
        (2, 2) => -r.yb11,
        (1, 2) => r.yb12,
        _ => -r.yb12,
    };
    let block = |al: usize, be: usize, a: [[f64; 2]; 2], w: f64| -> Block3 {
        let mut b = [[0.0; 3]; 3];
        for i in 0..2 {
            b[i][..2].copy_from_slice(&a[i]);
            b[2][i] = 2.0 / 3.0 * yb(al, be) * lever[i];
            b[i][2] = 2.0 / 3.0 * yb(be, al) * lever[i];
        }
        b[2][2] = w;
        b
    };
    [
        block(1, 1, a11, cc(r.xc11, r.yc11)),
        block(1, 2, a12, cc(r.xc12, r.yc12)),
        block(2, 1, a12, cc(r.xc12, r.yc12)),
        block(2, 2, a11, cc(r.xc11, r.yc11)),
    ]
}
