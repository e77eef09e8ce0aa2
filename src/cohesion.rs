//! Lennard-Jones-like cohesion between cohesive spheres (thesis §2.3, eqs 9–15, with the
//! constants as corrected in docs/MODEL.md §Cohesion).
//!
//! V = a/S^m − b/S^n with S = r − 2 the surface separation; F = dV/dS (F > 0 attractive). With
//! r = (m+1)/(n+1) and R = r^((m+1)/(m−n)) (the exponent whose parentheses the OCR lost):
//! a = (n+1)/(m(m−n)) F_max S_F0^(m+1) R, b = (n+1)/(n(m−n)) F_max S_F0^(n+1) R.
//! Writing x = S/S_F0 and C = (n+1)/(m−n) R, this is F = C F_max (x^−(n+1) − x^−(m+1)), which is
//! how it is evaluated (no huge or tiny powers of S).
//!
//! Rules:
//! - Repulsion is neglected: F = 0 for S < S_F0 (the potential minimum), and so for overlapping
//!   spheres (S < 0); lubrication and collisions keep spheres apart (thesis §2.3).
//! - F = 0 beyond [`Cohesion::range`], where F has fallen to `cutoff_fraction · F_max`.
//! - Mixed pairs: attraction acts only between two cohesive spheres (the thesis's "gray" spheres
//!   are highly cohesive); a cohesive–non-cohesive pair does not attract. Fixed spheres are passed
//!   as non-cohesive unless the scene says otherwise.
//! - A sphere's own periodic images exert no net in-plane force (they come in ± pairs): skipped.
//!
//! Units: radius 1, forces in 6πμa u_t (the buoyant weight is 1).
use crate::error::{Error, Result};

/// Default `F(range) / F_max`: the truncation drops at most 0.1 % of the peak force.
pub const DEFAULT_CUTOFF_FRACTION: f64 = 1e-3;
/// Longest accepted interaction range (surface separation, radii); longer ranges make the
/// neighbour search unaffordable, so [`Cohesion::new`] rejects them.
pub const MAX_RANGE: f64 = 100.0;

/// Lennard-Jones-like attraction V = a/S^m − b/S^n (thesis eqs 9–15, docs/MODEL.md §Cohesion).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CohesionParams {
    /// Repulsive exponent (m > n).
    pub m: f64,
    /// Attractive exponent (n > 0); low exponents reach far.
    pub n: f64,
    /// Separation of zero force (the potential minimum).
    pub s_f0: f64,
    /// Peak attractive force, reached at [`Cohesion::s_at_fmax`].
    pub f_max: f64,
}

/// Validated cohesion law with its constants and interaction range.
#[derive(Clone, Copy, Debug)]
pub struct Cohesion {
    p: CohesionParams,
    /// C = (n+1)/(m−n) · r^((m+1)/(m−n)).
    c: f64,
    fraction: f64,
    range: f64,
}

fn check(field: &str, v: f64, ok: bool, what: &str) -> Result<()> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::invalid(format!("cohesion.{field}"), format!("{what}, got {v}")))
    }
}

impl Cohesion {
    /// The law with the default truncation [`DEFAULT_CUTOFF_FRACTION`].
    pub fn new(p: CohesionParams) -> Result<Cohesion> {
        Self::with_cutoff_fraction(p, DEFAULT_CUTOFF_FRACTION)
    }

    /// The law truncated where F falls to `fraction · F_max` (0 < fraction < 1). Validates:
    /// finite, 0 < n < m ≤ 24, 0 < S_F0 ≤ 1, 0 ≤ F_max ≤ 1000, range ≤ [`MAX_RANGE`].
    pub fn with_cutoff_fraction(p: CohesionParams, fraction: f64) -> Result<Cohesion> {
        check("m", p.m, p.m > 0.0 && p.m <= 24.0, "must be in (0, 24]")?;
        check("n", p.n, p.n > 0.0 && p.n < p.m, "must be positive and smaller than m")?;
        check("s_f0", p.s_f0, p.s_f0 > 0.0 && p.s_f0 <= 1.0, "must be in (0, 1]")?;
        check("f_max", p.f_max, (0.0..=1000.0).contains(&p.f_max), "must be in [0, 1000]")?;
        check("cutoff_fraction", fraction, fraction > 0.0 && fraction < 1.0, "must be in (0, 1)")?;
        let (m, n) = (p.m, p.n);
        let c = (n + 1.0) / (m - n) * ((m + 1.0) / (n + 1.0)).powf((m + 1.0) / (m - n));
        check("n", c, c > 0.0, "too close to m (the constants overflow)")?;
        let mut co = Cohesion { p, c, fraction, range: 0.0 };
        if p.f_max > 0.0 {
            co.range = p.s_f0 * co.x_range();
            if co.range.is_nan() || co.range > MAX_RANGE {
                return Err(Error::invalid(
                    "cohesion.n",
                    format!("interaction range {:.3e} exceeds {MAX_RANGE} radii (low exponents reach far)", co.range),
                ));
            }
        }
        Ok(co)
    }

    pub fn params(&self) -> CohesionParams {
        self.p
    }

    pub fn cutoff_fraction(&self) -> f64 {
        self.fraction
    }

    /// a = (n+1)/(m(m−n)) F_max S_F0^(m+1) r^((m+1)/(m−n)) (thesis eq 14 as corrected in docs/MODEL.md §Cohesion).
    pub fn a(&self) -> f64 {
        self.c * self.p.f_max * self.p.s_f0.powf(self.p.m + 1.0) / self.p.m
    }

    /// b = (n+1)/(n(m−n)) F_max S_F0^(n+1) r^((m+1)/(m−n)) (thesis eq 15 as corrected in docs/MODEL.md §Cohesion).
    pub fn b(&self) -> f64 {
        self.c * self.p.f_max * self.p.s_f0.powf(self.p.n + 1.0) / self.p.n
    }

    /// Untruncated potential V(S) = a/S^m − b/S^n (thesis eq 9), for S > 0.
    pub fn potential(&self, s: f64) -> f64 {
        let x = s / self.p.s_f0;
        self.c * self.p.f_max * self.p.s_f0 * (x.powf(-self.p.m) / self.p.m - x.powf(-self.p.n) / self.p.n)
    }

    /// g(x) = F/F_max at x = S/S_F0, untruncated.
    fn g(&self, x: f64) -> f64 {
        self.c * (x.powf(-(self.p.n + 1.0)) - x.powf(-(self.p.m + 1.0)))
    }

    /// Untruncated F(S) = dV/dS = −a m/S^(m+1) + b n/S^(n+1) (thesis eq 10), for S > 0.
    pub fn force_untruncated(&self, s: f64) -> f64 {
        self.p.f_max * self.g(s / self.p.s_f0)
    }

    /// Attractive force magnitude F(S) = dV/dS = −a m/S^(m+1) + b n/S^(n+1) (thesis eq 10,
    /// F > 0 attractive); 0 for S < S_F0 (repulsion neglected, thesis §2.3; includes overlap
    /// S < 0) and 0 beyond [`Self::range`].
    pub fn force(&self, s: f64) -> f64 {
        if s >= self.p.s_f0 && s <= self.range {
            self.force_untruncated(s)
        } else {
            0.0
        }
    }

    /// Separation of the peak force, S_F0 · r^(1/(m−n)), r = (m+1)/(n+1) (thesis eq 12).
    pub fn s_at_fmax(&self) -> f64 {
        self.p.s_f0 * self.x_max()
    }

    fn x_max(&self) -> f64 {
        ((self.p.m + 1.0) / (self.p.n + 1.0)).powf(1.0 / (self.p.m - self.p.n))
    }

    /// x = S/S_F0 > x_max where g(x) = fraction, by bisection in log x. g decreases beyond x_max
    /// and g(x) < C x^−(n+1), so x_hi = (C/fraction)^(1/(n+1)) brackets the root.
    fn x_range(&self) -> f64 {
        let (mut lo, mut hi) = (self.x_max().ln(), (self.c / self.fraction).powf(1.0 / (self.p.n + 1.0)).ln());
        if hi <= lo {
            return self.x_max();
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.g(mid.exp()) > self.fraction {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-15 {
                break;
            }
        }
        hi.exp()
    }

    /// Surface separation beyond which F < cutoff_fraction · F_max (default 1e-3); neighbour
    /// searches must reach [`Self::cutoff`]. Low exponents reach far: (1, 0.5, 0.05, 20) gives
    /// F(S = 1) ≈ 1.65 and a range of ≈ 21.68; (2, 1, 0.05, 5) ≈ 4.08; (4, 2, 0.05, 5) ≈ 0.875.
    /// 0 when F_max = 0.
    pub fn range(&self) -> f64 {
        self.range
    }

    /// Centre-distance cutoff = 2 + range().
    pub fn cutoff(&self) -> f64 {
        2.0 + self.range
    }

    /// 3-D force on sphere i from sphere j, d = x_j − x_i (pointing to j): attractive, along d̂.
    pub fn pair_force3(&self, d: [f64; 3]) -> [f64; 3] {
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let f = self.force(r - 2.0);
        if f == 0.0 || r == 0.0 {
            return [0.0; 3];
        }
        let k = f / r;
        [k * d[0], k * d[1], k * d[2]]
    }

    /// In-plane components [fx, fz] of [`Self::pair_force3`]. The y-component is dropped: summed
    /// over the ± y-images it cancels by symmetry (see [`Self::pair_force_y_images`]).
    pub fn pair_force(&self, d: [f64; 3]) -> [f64; 2] {
        let f = self.pair_force3(d);
        [f[0], f[2]]
    }

    /// In-plane force on i from j and all of j's y-images n_y·L2 (|n_y L2| < cutoff), given the
    /// in-plane separation d = [dx, dz] (one x/z image; the caller sums those).
    pub fn pair_force_y_images(&self, d: [f64; 2], l2: f64) -> [f64; 2] {
        let mut f = [0.0; 2];
        let k = y_image_count(l2, self.cutoff());
        for ny in -k..=k {
            let g = self.pair_force([d[0], ny as f64 * l2, d[1]]);
            f[0] += g[0];
            f[1] += g[1];
        }
        f
    }
}

/// Largest |n_y| with |n_y L2| < cutoff.
fn y_image_count(l2: f64, cutoff: f64) -> i64 {
    assert!(l2 > 0.0 && l2.is_finite(), "cell side L2 must be positive, got {l2}");
    if cutoff.is_nan() || cutoff <= 0.0 {
        return 0;
    }
    let k = (cutoff / l2).ceil() as i64;
    if k as f64 * l2 < cutoff {
        k
    } else {
        k - 1
    }
}

/// Adds cohesion forces to `forces` (in-plane [fx, fz]) for neighbour pairs (i, j, d3), d3 the
/// 3-D separation from i to j including its periodic (and y-) image offset: +F to i, −F to j
/// (Newton's third law). Mixing rule: only pairs with `cohesive[i] && cohesive[j]` attract; pairs
/// with i == j (a sphere's own images) are skipped. Panics if an index is out of bounds.
pub fn add_forces(
    c: &Cohesion,
    cohesive: &[bool],
    pairs: impl IntoIterator<Item = (usize, usize, [f64; 3])>,
    forces: &mut [[f64; 2]],
) {
    for (i, j, d) in pairs {
        if i == j || !(cohesive[i] && cohesive[j]) {
            continue;
        }
        let f = c.pair_force(d);
        forces[i][0] += f[0];
        forces[i][1] += f[1];
        forces[j][0] -= f[0];
        forces[j][1] -= f[1];
    }
}
