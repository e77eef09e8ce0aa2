//! Terminal velocities of torque-free spheres (docs/MODEL.md §Rotation): eq 52 at the FT level,
//! (U, ω)_m = (u∞, 0)_m + R_mm⁻¹ ((F, 0)_m + R_mf (u∞, 0)_f), with R = M∞⁻¹ + Σ(R2B − R2B∞) over
//! the 3N degrees of freedom (U_x, U_z, ω_y) of every sphere, formed explicitly (the reference path:
//! dense inverse and Cholesky, O(N³)).
use super::{dense_fits, Hydro, Inertia, TABLE_EWALD_TOLERANCE};
use crate::error::{Error, Result};
use crate::hydro::config::{FarField, Gas, Hydrodynamics};
use crate::hydro::dense;
use crate::hydro::rotation::{self, pair_blocks, Block3, Rotation};
use crate::neighbors;

/// The mobile spheres' translational and angular velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotating {
    pub velocities: Vec<[f64; 2]>,
    pub omega: Vec<f64>,
}

impl Hydro {
    /// The rotational sums for this cell, at the far field's tolerance (the table's Ewald
    /// tolerance for the pair table and the spectral sum).
    fn rotation(&self) -> &Rotation {
        self.rotation.get_or_init(|| {
            let tol = match self.config.far_field {
                FarField::Direct { tolerance } => tolerance,
                _ => TABLE_EWALD_TOLERANCE,
            };
            Rotation::new(self.cell, tol)
        })
    }

    /// The tier's FT far-field mobility of all spheres (mobile first, then fixed), 3N × 3N
    /// row-major in (U_x, U_z, ω) per sphere: M∞ with its rotational couplings, or
    /// diag(1, 1, 3/4) for free-draining.
    pub fn ft_mobility_matrix(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check(mobile, fixed, &Gas::None)?;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        self.ft_far_field(&pos)
    }

    fn ft_far_field(&self, pos: &[[f64; 2]]) -> Result<Vec<f64>> {
        dense_fits(pos.len())?;
        let (n, w) = (pos.len(), 3 * pos.len());
        let m2 = self.far_field(pos)?;
        let mut m = vec![0.0; w * w];
        for i in 0..n {
            for j in 0..n {
                for a in 0..2 {
                    for b in 0..2 {
                        m[(3 * i + a) * w + 3 * j + b] = m2[(2 * i + a) * 2 * n + 2 * j + b];
                    }
                }
            }
        }
        if self.config.tier == Hydrodynamics::FreeDraining {
            (0..n).for_each(|i| m[(3 * i + 2) * w + 3 * i + 2] = 0.75);
            return Ok(m);
        }
        let ew = &self.rotation().ewald;
        for i in 0..n {
            m[(3 * i + 2) * w + 3 * i + 2] = ew.self_rotation();
            for j in i + 1..n {
                let c = ew.pair(pos[i][0] - pos[j][0], pos[i][1] - pos[j][1]);
                for a in 0..2 {
                    // ω_i per F_j and U_j per T_i; ω_j per F_i and U_i per T_j are their negatives
                    m[(3 * i + 2) * w + 3 * j + a] = c[a];
                    m[(3 * j + a) * w + 3 * i + 2] = c[a];
                    m[(3 * j + 2) * w + 3 * i + a] = -c[a];
                    m[(3 * i + a) * w + 3 * j + 2] = -c[a];
                }
                m[(3 * i + 2) * w + 3 * j + 2] = c[2];
                m[(3 * j + 2) * w + 3 * i + 2] = c[2];
            }
        }
        Ok(m)
    }

    /// The tier's FT resistance of all spheres (mobile first, then fixed), 3N × 3N: diag(1, 1, 4/3),
    /// M∞⁻¹, or M∞⁻¹ + Σ(R2B − R2B∞) with the FT pair functions over every pair image within the
    /// cutoff (and each sphere's own images when `self_image_lubrication` is on).
    pub fn ft_resistance_matrix(&self, mobile: &[[f64; 2]], fixed: &[[f64; 2]]) -> Result<Vec<f64>> {
        self.check(mobile, fixed, &Gas::None)?;
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let w = 3 * pos.len();
        let m = self.ft_far_field(&pos)?;
        if self.config.tier == Hydrodynamics::FreeDraining {
            return Ok(m.iter().map(|&v| if v == 0.0 { 0.0 } else { 1.0 / v }).collect());
        }
        let mut r = dense::spd_inverse(&m, w).ok_or_else(|| self.not_pd(mobile, fixed))?;
        if self.lub.is_some() {
            for (i, j, b) in self.ft_lubrication(&pos)? {
                for (a, row) in b.iter().enumerate() {
                    for (c, v) in row.iter().enumerate() {
                        r[(3 * i + a) * w + 3 * j + c] += v;
                    }
                }
            }
        }
        Ok(r)
    }

    /// FT lubrication blocks R2B − R2B∞ per pair image (s < cutoff, gap clamped at ξ_min) and the
    /// own-image block of every sphere when that is on.
    fn ft_lubrication(&self, pos: &[[f64; 2]]) -> Result<Vec<(usize, usize, Block3)>> {
        let mut out = Vec::new();
        for (i, j, [b11, b12, b21, b22]) in self.ft_pair_images(pos)? {
            out.extend([(i, i, b11), (i, j, b12), (j, i, b21), (j, j, b22)]);
        }
        if self.config.self_image_lubrication {
            let own = self.ft_own_image();
            out.extend((0..pos.len()).map(|k| (k, k, own)));
        }
        Ok(out)
    }

    /// The pairs (i < j) within the cutoff, one entry per image, with their blocks
    /// [11, 12, 21, 22] of R2B − R2B∞.
    fn ft_pair_images(&self, pos: &[[f64; 2]]) -> Result<Vec<(usize, usize, [Block3; 4])>> {
        let lub = self.lub.as_ref().expect("full tier");
        let rot = &self.rotation().lubrication;
        let s_min = 2.0 + self.config.xi_min;
        let mut out = Vec::new();
        for p in neighbors::pairs_within(&self.cell, pos, self.config.cutoff)? {
            let s = p.distance();
            if s < super::MIN_SEPARATION {
                return Err(Error::NotPositiveDefinite { closest: (p.i, p.j), distance: s });
            }
            let sc = s.max(s_min);
            let c = rotation::exact(lub, rot, sc) - rotation::far_field_two_body(sc);
            out.push((p.i, p.j, pair_blocks(&c, p.d.map(|x| x / s))));
        }
        Ok(out)
    }

    /// Own-image FT block: for each lattice vector g ≠ 0 within the cutoff, the image moves and
    /// turns with the sphere, so its pair adds (11 + 12) of R2B − R2B∞ along ĝ. Translation as
    /// the F level (exact sums at contact), rotation at s ≥ 2 + ξ_min.
    fn ft_own_image(&self) -> Block3 {
        let lub = self.lub.as_ref().expect("full tier");
        let rot = &self.rotation().lubrication;
        let mut out = [[0.0; 3]; 3];
        for (g, r) in super::own_images(&self.cell, self.config.cutoff) {
            let s = r.max(2.0);
            let s_rot = s.max(2.0 + self.config.xi_min);
            let mut c = rotation::exact(lub, rot, s_rot) - rotation::far_field_two_body(s_rot);
            // translation: exact (11 + 12) at s, contact included, less the FT far field's
            let (x, y) = lub.pair_sums(s);
            let inf = rotation::far_field_two_body(s);
            (c.xa11, c.ya11) = (x - inf.xa11 - inf.xa12, y - inf.ya11 - inf.ya12);
            (c.xa12, c.ya12) = (0.0, 0.0);
            // Y^B couples U and ω through ±ĝ, which cancel over the images ±g
            (c.rot.yb11, c.rot.yb12) = (0.0, 0.0);
            let [b11, b12, ..] = pair_blocks(&c, g.map(|v| v / r));
            for a in 0..3 {
                for b in 0..3 {
                    out[a][b] += b11[a][b] + b12[a][b];
                }
            }
        }
        out
    }

    /// Terminal translational and angular velocities of torque-free mobile spheres under
    /// `forces`, the fixed spheres held (U = 0, ω = 0), gas u∞ = (0, `gas`(x)) without vorticity.
    pub fn solve_rotating(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
    ) -> Result<Rotating> {
        Ok(self.solve_rotating_general(mobile, fixed, forces, gas, None, false)?.0)
    }

    /// [`Hydro::solve_rotating`] and the mobile block R_mm (3N_m × 3N_m) it solved with, for the
    /// steppers that relax on R itself (exponential, RK4): R is formed once a step.
    pub fn solve_rotating_with_resistance(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
    ) -> Result<(Rotating, Vec<f64>)> {
        let (r, rmm) = self.solve_rotating_general(mobile, fixed, forces, gas, None, true)?;
        Ok((r, rmm.unwrap_or_default()))
    }

    /// One backward-Euler step at the FT level (docs/MODEL.md §Rotation): eq 52 with the drag
    /// c = St/h on each mobile sphere's translations and 2c/5 on its rotation (the moment of
    /// inertia 2ma²/5), and the forces F + c (U − u∞), torques (2c/5) ω.
    pub fn solve_rotating_implicit(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        inertia: Inertia<'_>,
        omega: &[f64],
    ) -> Result<Rotating> {
        if !(inertia.coefficient.is_finite() && inertia.coefficient > 0.0) {
            return Err(Error::invalid("inertia", "St/h must be positive and finite"));
        }
        if inertia.velocities.len() != mobile.len() || omega.len() != mobile.len() {
            return Err(Error::invalid("velocities", "needs one velocity and angular velocity per mobile sphere"));
        }
        Ok(self.solve_rotating_general(mobile, fixed, forces, gas, Some((inertia, omega)), false)?.0)
    }

    fn solve_rotating_general(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        forces: &[[f64; 2]],
        gas: &Gas,
        inertia: Option<(Inertia<'_>, &[f64])>,
        keep_rmm: bool,
    ) -> Result<(Rotating, Option<Vec<f64>>)> {
        self.check(mobile, fixed, gas)?;
        if forces.len() != mobile.len() {
            return Err(Error::invalid("forces", "needs one force per mobile sphere"));
        }
        if let Some(i) = forces.iter().position(|f| !(f[0].is_finite() && f[1].is_finite())) {
            return Err(Error::invalid(format!("forces[{i}]"), "must be finite"));
        }
        let r = self.ft_resistance_matrix(mobile, fixed)?;
        let (nm3, n) = (3 * mobile.len(), 3 * (mobile.len() + fixed.len()));
        let (um, uf) = (self.gas3(mobile, gas), self.gas3(fixed, gas));
        let mut b: Vec<f64> = forces.iter().flat_map(|f| [f[0], f[1], 0.0]).collect();
        for (row, bi) in b.iter_mut().enumerate() {
            *bi += r[row * n + nm3..(row + 1) * n].iter().zip(&uf).map(|(a, u)| a * u).sum::<f64>();
        }
        let mut rmm: Vec<f64> = (0..nm3).flat_map(|row| r[row * n..row * n + nm3].to_vec()).collect();
        let kept = keep_rmm.then(|| rmm.clone());
        if let Some((i, omega)) = inertia {
            let c = i.coefficient;
            for k in 0..mobile.len() {
                let drag = [c, c, 0.4 * c];
                let state = [i.velocities[k][0] - um[3 * k], i.velocities[k][1] - um[3 * k + 1], omega[k]];
                for a in 0..3 {
                    rmm[(3 * k + a) * nm3 + 3 * k + a] += drag[a];
                    b[3 * k + a] += drag[a] * state[a];
                }
            }
        }
        if !dense::cholesky(&mut rmm, nm3) {
            return Err(self.not_pd(mobile, fixed));
        }
        dense::cholesky_solve(&rmm, nm3, &mut b);
        b.iter_mut().zip(&um).for_each(|(a, u)| *a += u);
        if b.iter().any(|v| !v.is_finite()) {
            return Err(self.not_pd(mobile, fixed));
        }
        let rotating = Rotating {
            velocities: b.chunks_exact(3).map(|c| [c[0], c[1]]).collect(),
            omega: b.chunks_exact(3).map(|c| c[2]).collect(),
        };
        Ok((rotating, kept))
    }

    /// (0, u(x), 0) per sphere: the gas at the FT level (no vorticity).
    fn gas3(&self, pts: &[[f64; 2]], gas: &Gas) -> Vec<f64> {
        pts.iter().flat_map(|p| [0.0, gas.velocity(self.cell.wrap(*p)[0], &self.cell), 0.0]).collect()
    }

    /// [`Hydro::fixed_film_force`] at the FT level: the vertical force of the FT films between
    /// mobile and fixed spheres on the mobile ones, summed, −B_mm (V − u∞, ω)_m + B_mf (u∞, 0)_f per
    /// pair image, for mobile velocities `v` and angular velocities `omega` over the step.
    pub fn ft_fixed_film_force(
        &self,
        mobile: &[[f64; 2]],
        fixed: &[[f64; 2]],
        v: &[[f64; 2]],
        omega: &[f64],
        gas: &Gas,
    ) -> Result<f64> {
        if self.lub.is_none() || fixed.is_empty() {
            return Ok(0.0);
        }
        let nm = mobile.len();
        let pos: Vec<[f64; 2]> = mobile.iter().chain(fixed).copied().collect();
        let u = self.gas3(&pos, gas);
        let mut force = 0.0;
        for (i, j, [b11, b12, b21, b22]) in self.ft_pair_images(&pos)? {
            let (m, f, own, cross) = match (i < nm, j < nm) {
                (true, false) => (i, j, b11, b12),
                (false, true) => (j, i, b22, b21),
                _ => continue,
            };
            let rel = [v[m][0] - u[3 * m], v[m][1] - u[3 * m + 1], omega[m]];
            force += -(0..3).map(|k| own[1][k] * rel[k]).sum::<f64>() + cross[1][1] * u[3 * f + 1];
        }
        Ok(force)
    }
}
