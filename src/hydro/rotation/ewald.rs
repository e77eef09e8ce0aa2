//! The rotational part of the periodic far-field mobility (docs/MODEL.md §Rotation): the Ewald
//! sums of the RPY rotlet and rotation–rotation couplings for the monolayer's rotation about y.
//!
//! Units as `pair.rs`: mobilities 1 (translation) and 3/4 (rotation) for a lone sphere; torque in
//! 6πμa², angular velocity in U/a. In free space (r = x_i − x_j ≥ 2)
//!   ω_i = (3/4) F_j × r/r³ = −(3/4) F_j × ∇(1/r),   U_i = (3/4) T_j × r/r³,
//!   ω_i = (3/8) ∇∇(1/r) · T_j   (= −(3/8)(I − 3 r̂r̂) T_j / r³),
//! so the periodic couplings are those of the Coulomb lattice sum φ(r) = Σ_γ 1/|r + r_γ| with the
//! k = 0 term left out, as the periodic Stokeslet is (Beenakker 1986): the rotlet is half the curl of
//! the Stokeslet, and its Fourier coefficients are the Coulomb field's. The rotation–rotation
//! coupling is a quarter of the curl of the curl, whose Fourier coefficients (I − k̂k̂) differ from
//! the Coulomb Hessian's (−k̂k̂) by I: a lattice of delta functions less its mean, so it adds
//! −(3/8)(4π/V) = −3π/(2V) to every ω–T entry. With the splitting ξ (standard Ewald):
//!   ∇φ = Σ_γ −ρ (erfc(ξρ)/ρ³ + 2ξ e^{−ξ²ρ²}/(√π ρ²)) − (4π/V) Σ_{k≠0} k e^{−k²/4ξ²}/k² sin(k·r),
//!   ∂y∂y φ = Σ_γ [f″ ρ̂y² + f′/ρ (1 − ρ̂y²)] − (4π/V) Σ_{k≠0} ky² e^{−k²/4ξ²}/k² cos(k·r),
//! f(ρ) = erfc(ξρ)/ρ, ρ = r + r_γ; the self term drops γ = 0 and adds the limit 4ξ³/(3√π) of
//! −∂y∂y erf(ξr)/r. Images closer than 2 (overlapping spheres) take the RPY overlap forms
//! (Wajnryb et al. 2013): ω = (3/8)(ρ − 3ρ²/8) F × ρ̂ and
//! ω = (3/4)[(1 − 27ρ/32 + 5ρ³/64) I + (9ρ/32 − 3ρ³/64) ρ̂ρ̂] T, continuous at ρ = 2.
use crate::cell::{min_image, Cell};
use crate::hydro::ewald::erfc;
use std::f64::consts::PI;

const SQRT_PI: f64 = 1.772_453_850_905_516;

/// Ewald sums of the rotational couplings for one cell.
#[derive(Clone, Debug)]
pub struct RotationEwald {
    cell: Cell,
    xi: f64,
    rc: f64,
    /// Half-space wave vectors (kx, ky, kz) with 2 (4π/V) e^{−k²/4ξ²}/k².
    kvecs: Vec<[f64; 4]>,
    /// The same folded over ky at r_y = 0: (kx, kz, Σ c, Σ c ky²).
    kfold: Vec<[f64; 4]>,
    /// The y-images n2 ≠ 0 of a column at in-plane distance ρ, tabulated on ρ = i·[`FOLD_STEP`]:
    /// (Σ f′/r, Σ [f″ ρ̂y² + f′/r (1 − ρ̂y²)]), interpolated by 4-point Lagrange.
    fold: Vec<[f64; 2]>,
    self_ww: f64,
}

/// Spacing of the folded y-image table (radii): interpolation error ~1e-11 (tested against the
/// image-by-image sum).
pub const FOLD_STEP: f64 = 0.01;

impl RotationEwald {
    /// Sums to absolute tolerance `tol` per entry with ξ = `xi_factor` √π / V^(1/3).
    pub fn new(cell: Cell, tol: f64) -> RotationEwald {
        Self::with_xi_factor(cell, tol, 1.0)
    }

    /// As [`RotationEwald::new`] with another splitting (any ξ gives the same sums to `tol`).
    pub fn with_xi_factor(cell: Cell, tol: f64, xi_factor: f64) -> RotationEwald {
        let [l1, l2, l3] = cell.l;
        let vol = l1 * l2 * l3;
        let xi = xi_factor * SQRT_PI / vol.cbrt();
        // Real space: the largest term's envelope below tol/100 (the image count grows as ρ²).
        let env = |r: f64| {
            let x = xi * r;
            2.0 * erfc(x) / (r * r * r)
                + 2.0 * xi / SQRT_PI * (-x * x).exp() * (2.0 / (r * r) + 2.0 * xi * xi + 1.0 / r)
        };
        let mut rc = 2.0;
        while env(rc) > tol * 1e-2 {
            rc *= 1.05;
        }
        // Reciprocal space: (4π/V) e^{−k²/4ξ²} max(1, 1/k) below tol/100.
        let mut kc = 0.1;
        while 4.0 * PI / vol * (-kc * kc / (4.0 * xi * xi)).exp() * (1.0f64).max(1.0 / kc) > tol * 1e-2 {
            kc *= 1.05;
        }
        let (d1, d2, d3) = (2.0 * PI / l1, 2.0 * PI / l2, 2.0 * PI / l3);
        let (m1, m2, m3) = ((kc / d1) as i64, (kc / d2) as i64, (kc / d3) as i64);
        let mut kvecs = Vec::new();
        for a in 0..=m1 {
            for b in -m2..=m2 {
                for c in -m3..=m3 {
                    // half space: first nonzero index positive
                    let first = if a != 0 {
                        a
                    } else if b != 0 {
                        b
                    } else {
                        c
                    };
                    if first <= 0 {
                        continue;
                    }
                    let k = [a as f64 * d1, b as f64 * d2, c as f64 * d3];
                    let k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
                    if k2 > kc * kc {
                        continue;
                    }
                    kvecs.push([k[0], k[1], k[2], 2.0 * 4.0 * PI / vol * (-k2 / (4.0 * xi * xi)).exp() / k2]);
                }
            }
        }
        let mut kfold: Vec<[f64; 4]> = Vec::new();
        for k in &kvecs {
            // r_y = 0: the phase is kx x + kz z; ±ky and the half space fold onto (kx, kz)
            let (kx, kz) = if k[0] < 0.0 || (k[0] == 0.0 && k[2] < 0.0) { (-k[0], -k[2]) } else { (k[0], k[2]) };
            match kfold.iter_mut().find(|f| f[0] == kx && f[1] == kz) {
                Some(f) => {
                    f[2] += k[3];
                    f[3] += k[3] * k[1] * k[1];
                }
                None => kfold.push([kx, kz, k[3], k[3] * k[1] * k[1]]),
            }
        }
        let nodes = (rc / FOLD_STEP).ceil() as usize + 3;
        let fold = (0..nodes).map(|i| y_images(xi, rc, l2, i as f64 * FOLD_STEP)).collect();
        let mut e = RotationEwald { cell, xi, rc, kvecs, kfold, fold, self_ww: 0.0 };
        let (_, h, dw) = e.sums(0.0, 0.0, true);
        let hyy = h + 4.0 * xi * xi * xi / (3.0 * SQRT_PI);
        e.self_ww = 0.75 + 0.375 * hyy - 1.5 * PI / vol + dw;
        e
    }

    /// ω of a sphere under a unit torque on itself (3/4 plus its images).
    pub fn self_rotation(&self) -> f64 {
        self.self_ww
    }

    /// The couplings of sphere i with sphere j ≠ i at in-plane separation (dx, dz) = x_i − x_j:
    /// [ω_i per F_x,j, ω_i per F_z,j, ω_i per T_j]. U_i per T_j is (−first, −second) (the
    /// mobility is symmetric and the rotlet odd).
    pub fn pair(&self, dx: f64, dz: f64) -> [f64; 3] {
        let dx = min_image(dx, self.cell.l[0]);
        let dz = min_image(dz, self.cell.l[2]);
        self.couplings(self.sums_folded(dx, dz))
    }

    /// [`RotationEwald::pair`] summed image by image and over every wave vector (the reference
    /// the folded sums are tested against).
    pub fn pair_image_by_image(&self, dx: f64, dz: f64) -> [f64; 3] {
        let dx = min_image(dx, self.cell.l[0]);
        let dz = min_image(dz, self.cell.l[2]);
        self.couplings(self.sums(dx, dz, false))
    }

    fn couplings(&self, (g, h, dw): ([f64; 2], f64, f64)) -> [f64; 3] {
        let vol = self.cell.l.iter().product::<f64>();
        // ω_y = (3/4)(F_x g_z − F_z g_x) with g = ∇φ
        [0.75 * g[1], -0.75 * g[0], 0.375 * h - 1.5 * PI / vol + dw]
    }

    /// (∇φ as [x, z] with the overlap corrections folded in, ∂y∂y φ, the ω–T overlap
    /// correction) at in-plane separation (dx, 0, dz); `skip_origin` leaves γ = 0 out.
    fn sums(&self, dx: f64, dz: f64, skip_origin: bool) -> ([f64; 2], f64, f64) {
        let [l1, l2, l3] = self.cell.l;
        let (xi, rc) = (self.xi, self.rc);
        let range = |c: f64, l: f64| ((-rc - c) / l).ceil() as i64..=((rc - c) / l).floor() as i64;
        let (mut g, mut h, mut dw) = ([0.0; 2], 0.0, 0.0);
        for n1 in range(dx, l1) {
            let x = dx + n1 as f64 * l1;
            for n2 in range(0.0, l2) {
                let y = n2 as f64 * l2;
                for n3 in range(dz, l3) {
                    let z = dz + n3 as f64 * l3;
                    let r2 = x * x + y * y + z * z;
                    if r2 > rc * rc || (skip_origin && n1 == 0 && n2 == 0 && n3 == 0) || r2 == 0.0 {
                        continue;
                    }
                    let (r, ey2) = (r2.sqrt(), y * y / r2);
                    let (radial, hyy) = image_terms(xi, r, ey2); // ∇f = (f′/ρ) ρ
                    g[0] += radial * x;
                    g[1] += radial * z;
                    h += hyy;
                    if r < 2.0 {
                        let (cg, cw) = overlap(r, ey2);
                        g[0] += cg * x;
                        g[1] += cg * z;
                        dw += cw;
                    }
                }
            }
        }
        for k in &self.kvecs {
            let ph = k[0] * dx + k[2] * dz;
            let (sn, cs) = ph.sin_cos();
            g[0] -= k[3] * k[0] * sn;
            g[1] -= k[3] * k[2] * sn;
            h -= k[3] * k[1] * k[1] * cs;
        }
        (g, h, dw)
    }
}

/// One real-space image's terms at 3-D distance r with ρ̂y² = `ey2`: (f′/r, f″ ρ̂y² + f′/r (1 − ρ̂y²)).
#[inline]
fn image_terms(xi: f64, r: f64, ey2: f64) -> (f64, f64) {
    let r2 = r * r;
    let u = xi * r;
    let (ec, ex) = (erfc(u), 2.0 * xi / SQRT_PI * (-u * u).exp());
    let f1 = -ec / r2 - ex / r;
    let f2 = 2.0 * ec / (r2 * r) + ex * (2.0 / r2 + 2.0 * xi * xi);
    (f1 / r, f2 * ey2 + f1 / r * (1.0 - ey2))
}

/// The y-images n2 ≠ 0 (within `rc`) of a column at in-plane distance ρ: their sums of
/// [`image_terms`] (both ±n2).
fn y_images(xi: f64, rc: f64, l2: f64, rho: f64) -> [f64; 2] {
    let mut out = [0.0; 2];
    let mut n = 1;
    loop {
        let y = n as f64 * l2;
        let r2 = rho * rho + y * y;
        if r2 > rc * rc {
            return out;
        }
        let (a, b) = image_terms(xi, r2.sqrt(), y * y / r2);
        out[0] += 2.0 * a;
        out[1] += 2.0 * b;
        n += 1;
    }
}

impl RotationEwald {
    /// [`RotationEwald::sums`] for distinct spheres, fast: per (n1, n3) column the n2 = 0 image
    /// directly and the others from the folded table; the reciprocal sum folded over ky; the
    /// overlap corrections of images closer than 2 image by image.
    fn sums_folded(&self, dx: f64, dz: f64) -> ([f64; 2], f64, f64) {
        let [l1, l2, l3] = self.cell.l;
        let (xi, rc) = (self.xi, self.rc);
        let range = |c: f64, l: f64| ((-rc - c) / l).ceil() as i64..=((rc - c) / l).floor() as i64;
        let (mut g, mut h, mut dw) = ([0.0; 2], 0.0, 0.0);
        for n1 in range(dx, l1) {
            let x = dx + n1 as f64 * l1;
            for n3 in range(dz, l3) {
                let z = dz + n3 as f64 * l3;
                let rho2 = x * x + z * z;
                if rho2 > rc * rc {
                    continue;
                }
                let rho = rho2.sqrt();
                let [fa, fb] = self.folded(rho);
                let (a, b) = if rho > 0.0 { image_terms(xi, rho, 0.0) } else { (0.0, 0.0) };
                g[0] += (a + fa) * x;
                g[1] += (a + fa) * z;
                h += b + fb;
                if rho < 2.0 {
                    // overlap corrections, image by image (overlapping spheres only)
                    let mut n2 = 0i64;
                    loop {
                        let y = n2 as f64 * l2;
                        let r2 = rho2 + y * y;
                        if r2 >= 4.0 {
                            break;
                        }
                        let mult = if n2 == 0 { 1.0 } else { 2.0 };
                        if r2 > 0.0 {
                            let (cg, cw) = overlap(r2.sqrt(), y * y / r2);
                            g[0] += mult * cg * x;
                            g[1] += mult * cg * z;
                            dw += mult * cw;
                        }
                        n2 += 1;
                    }
                }
            }
        }
        for k in &self.kfold {
            let (sn, cs) = (k[0] * dx + k[1] * dz).sin_cos();
            g[0] -= k[2] * k[0] * sn;
            g[1] -= k[2] * k[1] * sn;
            h -= k[3] * cs;
        }
        (g, h, dw)
    }

    /// The folded y-image sums at in-plane distance ρ (4-point Lagrange in the table).
    fn folded(&self, rho: f64) -> [f64; 2] {
        let u = rho / FOLD_STEP;
        let i = (u.floor() as usize).clamp(1, self.fold.len() - 3);
        let t = u - i as f64;
        let w = [
            -t * (t - 1.0) * (t - 2.0) / 6.0,
            (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0,
            -(t + 1.0) * t * (t - 2.0) / 2.0,
            (t + 1.0) * t * (t - 1.0) / 6.0,
        ];
        let f = &self.fold[i - 1..i + 3];
        [0, 1].map(|c| w[0] * f[0][c] + w[1] * f[1][c] + w[2] * f[2][c] + w[3] * f[3][c])
    }
}

/// One image's overlap correction at r < 2 (overlap − far, docs/MODEL.md §Rotation): the change of
/// ∇φ per unit separation vector, −(4/3) Δc / r, and of the ω–T entry.
fn overlap(r: f64, ey2: f64) -> (f64, f64) {
    let r2 = r * r;
    let dc = 0.375 * (r - 0.375 * r2) - 0.75 / r2;
    let over = 0.75 * ((1.0 - 27.0 * r / 32.0 + 5.0 * r2 * r / 64.0) + (9.0 * r / 32.0 - 3.0 * r2 * r / 64.0) * ey2);
    (-4.0 / 3.0 * dc / r, over + 0.375 * (1.0 - 3.0 * ey2) / (r2 * r))
}
